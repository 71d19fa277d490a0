//! A rectangle (2D) or box (3D).

use super::checks::{check_pose, check_positive};
use super::shape::{AnyShape, Shape};
use super::{Obstacle, ObstacleKind};
use crate::error::Error;
use crate::math::parry::shape::{Cuboid, Shape as _, SupportMap};
use crate::math::{Aabb, Isometry, Point, Real, Vector, DIM};

impl Obstacle {
    /// A rectangle (2D) or box (3D): its pose (centre and rotation) and half-extents along
    /// its own axes.
    ///
    /// ```
    /// # use hypersnake2d::{Isometry, Obstacle, Point, Vector};
    /// let wall = Obstacle::cuboid(Isometry::translation(0.0, 2.0), Vector::new(3.0, 0.1)).unwrap();
    /// assert!(wall.contains(&Point::new(2.9, 2.05)));
    /// assert!(!wall.contains(&Point::new(0.0, 2.2)));
    /// ```
    pub fn cuboid(pose: Isometry, half_extents: Vector) -> Result<Self, Error> {
        check_pose(&pose)?;
        for value in half_extents.iter() {
            check_positive(*value, "half_extents")?;
        }
        Ok(Self::from_shape(
            pose,
            AnyShape::Cuboid(Cuboid::new(half_extents)),
            half_extents.min(),
        ))
    }
}

impl Shape for Cuboid {
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::Cuboid
    }

    fn aabb(&self, pose: &Isometry) -> Aabb {
        self.compute_aabb(pose)
    }

    /// `max_i |x_i| / h_i`.
    #[inline]
    fn local_gauge(&self, local: &Vector) -> (Real, Vector) {
        let mut best = (0.0, Vector::zeros());
        for i in 0..DIM {
            let value = local[i].abs() / self.half_extents[i];
            if value > best.0 {
                let mut gradient = Vector::zeros();
                gradient[i] = (1.0 / self.half_extents[i]).copysign(local[i]);
                best = (value, gradient);
            }
        }
        best
    }

    #[inline]
    fn support_point(&self, direction: &Vector) -> Point {
        self.local_support_point(direction)
    }

    fn same_as(&self, other: &AnyShape) -> bool {
        matches!(other, AnyShape::Cuboid(other) if other == self)
    }
}
