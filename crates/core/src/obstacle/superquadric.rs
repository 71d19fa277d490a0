//! The paper's superellipse (2D) or superellipsoid (3D) as an obstacle shape. Its maths, in
//! closed form and in the world frame, is `crate::superquadric`'s: this file only answers the
//! shape's questions with it.

use super::shape::{AnyShape, Frame, Shape};
use super::ObstacleKind;
use crate::math::parry::shape::SupportMap;
use crate::math::{Aabb, Isometry, Point, Real, Vector};
use crate::superquadric::Superquadric;

impl Shape for Superquadric {
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::Superquadric
    }

    fn aabb(&self, _pose: &Isometry) -> Aabb {
        Superquadric::aabb(self)
    }

    #[inline]
    fn local_gauge(&self, local: &Vector) -> (Real, Vector) {
        self.local_gauge_and_gradient(local)
    }

    // The superquadric keeps its own pose: its world-frame forms are the hot path.
    #[inline]
    fn gauge_and_gradient(&self, _frame: &Frame, point: &Point) -> (Real, Vector) {
        Superquadric::gauge_and_gradient(self, point)
    }

    #[inline]
    fn gauge(&self, _frame: &Frame, point: &Point) -> Real {
        Superquadric::gauge(self, point)
    }

    #[inline]
    fn displacement_gauge(&self, _frame: &Frame, direction: &Vector) -> Option<Real> {
        Some(Superquadric::gauge_of_direction(self, direction))
    }

    #[inline]
    fn gauge_of_direction(&self, _frame: &Frame, direction: &Vector) -> Real {
        Superquadric::gauge_of_direction(self, direction)
    }

    /// No `powf`: see `Superquadric::gauge_of_direction_bound`.
    #[inline]
    fn gauge_of_direction_bound(&self, _frame: &Frame, direction: &Vector) -> Real {
        Superquadric::gauge_of_direction_bound(self, direction)
    }

    #[inline]
    fn support_point(&self, direction: &Vector) -> Point {
        SupportMap::local_support_point(self, direction)
    }

    #[inline]
    fn support_value(&self, direction: &Vector) -> Real {
        self.local_support(direction).0
    }

    #[inline]
    fn has_smooth_support(&self) -> bool {
        true
    }

    #[inline]
    fn smooth_support(&self, direction: &Vector) -> (Real, Vector) {
        self.local_support(direction)
    }

    #[inline]
    fn smooth_gauge(&self, local: &Vector) -> (Real, Vector) {
        self.local_gauge_and_gradient(local)
    }

    fn same_as(&self, other: &AnyShape) -> bool {
        matches!(other, AnyShape::Superquadric(other) if other == self)
    }
}
