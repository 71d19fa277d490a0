//! A solid circular cylinder (3D only).

use super::axis::{radial, rotation_onto_y, AxisSpec};
use super::checks::{check_point, check_positive, invalid};
use super::shape::{AnyShape, Shape};
use super::{Obstacle, ObstacleKind, ShapeSpec};
use crate::error::Error;
use crate::math::parry::shape::{Cylinder, Shape as _, SupportMap};
use crate::math::{Aabb, Isometry, Point, Real, Vector};

impl Obstacle {
    /// A solid circular cylinder whose axis runs from `start` to `end` (the centres of its
    /// flat ends), of `radius`.
    ///
    /// ```
    /// # use hypersnake3d::{Obstacle, Point};
    /// let pillar = Obstacle::cylinder(Point::new(0.0, 0.0, 0.0), Point::new(0.0, 0.0, 3.0), 0.5).unwrap();
    /// assert!(pillar.contains(&Point::new(0.4, 0.0, 2.9)));
    /// assert!(!pillar.contains(&Point::new(0.4, 0.0, 3.1)));
    /// ```
    pub fn cylinder(start: Point, end: Point, radius: Real) -> Result<Self, Error> {
        check_point(&start, "start")?;
        check_point(&end, "end")?;
        check_positive(radius, "radius")?;
        let axis = end - start;
        let half_height = 0.5 * axis.norm();
        check_positive(half_height, "end")
            .map_err(|_| invalid("end", half_height * 2.0, "a point apart from start"))?;
        let pose = Isometry::from_parts(
            nalgebra::center(&start, &end).coords.into(),
            rotation_onto_y(&axis),
        );
        Ok(Self::from_shape(
            pose,
            AnyShape::Cylinder(Cylinder::new(half_height, radius)),
            half_height.min(radius),
            ShapeSpec::Cylinder(AxisSpec { start, end, radius }),
        ))
    }
}

impl Shape for Cylinder {
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::Cylinder
    }

    fn aabb(&self, pose: &Isometry) -> Aabb {
        self.compute_aabb(pose)
    }

    /// The larger of the distance from the axis over the radius and the height over the
    /// half-height.
    #[inline]
    fn local_gauge(&self, local: &Vector) -> (Real, Vector) {
        let (distance, away) = radial(local);
        let across = distance / self.radius;
        let along = local.y.abs() / self.half_height;
        if across >= along {
            (across, away / self.radius)
        } else {
            (
                along,
                Vector::y() * (1.0 / self.half_height).copysign(local.y),
            )
        }
    }

    #[inline]
    fn support_point(&self, direction: &Vector) -> Point {
        self.local_support_point(direction)
    }

    fn same_as(&self, other: &AnyShape) -> bool {
        matches!(other, AnyShape::Cylinder(other) if other == self)
    }
}
