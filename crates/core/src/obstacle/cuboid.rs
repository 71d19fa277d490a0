//! A rectangle (2D) or box (3D).

use super::checks::{check_pose, check_positive};
use super::{Obstacle, Shape};
use crate::error::Error;
use crate::math::parry::shape::Cuboid;
use crate::math::{Isometry, Vector};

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
            Shape::Cuboid(Cuboid::new(half_extents)),
            half_extents.min(),
        ))
    }
}
