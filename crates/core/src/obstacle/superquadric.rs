//! The paper's superellipse (2D) or superellipsoid (3D) as an obstacle shape. Its maths, in
//! closed form and in the world frame, is `crate::superquadric`'s: this file only answers the
//! shape's questions with it.

use super::rotation::{exact, rotation_fields, with_rotation_fields, RotationFields};
use super::shape::{AnyShape, Frame, Shape};
use super::{Obstacle, ObstacleKind, ShapeSpec};
use crate::error::Error;
use crate::math::parry::shape::SupportMap;
use crate::math::{Aabb, Exponents, Isometry, Point, Real, Vector};
use crate::superquadric::Superquadric;
use serde::{Deserialize, Serialize};

/// A superquadric's parameters ([`ShapeSpec::Superquadric`]), the paper's eq. (8).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuperquadricSpec {
    /// The centre.
    #[serde(with = "super::coordinates::point")]
    pub centre: Point,
    /// The semi-axes along its own axes.
    #[serde(with = "super::coordinates::vector")]
    pub semi_axes: Vector,
    /// `[eps]` in 2D, `[eps1, eps2]` in 3D, each in (0, 1].
    pub exponents: Exponents,
    // The rotation of its axes: at most one of these (none: the world's axes).
    /// 2D: the rotation angle in radians, counter-clockwise.
    #[cfg(feature = "dim2")]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<Real>,
    /// 2D: the rotation as a unit complex number `[cos, sin]`, taken as it is (norm 1 to
    /// 1e-12): what a spec made from a [`Rotation`](crate::math::Rotation) keeps.
    #[cfg(feature = "dim2")]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit_complex: Option<[Real; 2]>,
    /// 3D: the rotation as a quaternion `[w, x, y, z]`, normalised when built.
    #[cfg(feature = "dim3")]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quaternion: Option<[Real; 4]>,
    /// 3D: the rotation as Euler angles `[roll, pitch, yaw]` in radians (nalgebra's
    /// convention, `R = Rz(yaw) Ry(pitch) Rx(roll)`).
    #[cfg(feature = "dim3")]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub euler: Option<[Real; 3]>,
    /// 3D: the rotation as a unit quaternion `[w, x, y, z]`, taken as it is (norm 1 to
    /// 1e-12): what a spec made from a [`Rotation`](crate::math::Rotation) keeps.
    #[cfg(feature = "dim3")]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit_quaternion: Option<[Real; 4]>,
}

impl SuperquadricSpec {
    pub(super) fn build(&self) -> Result<Obstacle, Error> {
        let pose = Isometry::from_parts(self.centre.coords.into(), rotation_fields!(self).build()?);
        Superquadric::new(pose, self.semi_axes, self.exponents).map(Obstacle::from)
    }

    /// The exact spec of a superquadric (its rotation as a unit rotation).
    pub(super) fn of(superquadric: &Superquadric) -> Self {
        with_rotation_fields!(
            SuperquadricSpec {
                centre: superquadric.centre(),
                semi_axes: *superquadric.semi_axes(),
                exponents: *superquadric.exponents(),
            },
            exact(&superquadric.pose().rotation)
        )
    }
}

impl From<Superquadric> for Obstacle {
    fn from(superquadric: Superquadric) -> Self {
        let inradius = superquadric.inradius();
        let spec = ShapeSpec::Superquadric(SuperquadricSpec::of(&superquadric));
        Self::from_shape(
            *superquadric.pose(),
            AnyShape::Superquadric(superquadric),
            inradius,
            spec,
        )
    }
}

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
