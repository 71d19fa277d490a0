//! A solid circular cylinder (3D only).

use super::axis::rotation_onto_y;
use super::checks::{check_point, check_positive, invalid};
use super::{Obstacle, Shape};
use crate::error::Error;
use crate::math::parry::shape::Cylinder;
use crate::math::{Isometry, Point, Real};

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
            Shape::Cylinder(Cylinder::new(half_height, radius)),
            half_height.min(radius),
        ))
    }
}
