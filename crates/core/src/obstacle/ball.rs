//! A disc (2D) or ball (3D).

use super::checks::{check_point, check_positive};
use super::{Obstacle, Shape};
use crate::error::Error;
use crate::math::parry::shape::Ball;
use crate::math::{Isometry, Point, Real};

impl Obstacle {
    /// A disc (2D) or ball (3D) of `radius` about `centre`.
    ///
    /// ```
    /// # use hypersnake2d::{Error, Obstacle, Point};
    /// assert!(Obstacle::ball(Point::origin(), 1.0).is_ok());
    /// let err = Obstacle::ball(Point::origin(), -1.0).unwrap_err();
    /// assert!(matches!(err, Error::InvalidObstacle { field: "radius", .. }));
    /// ```
    pub fn ball(centre: Point, radius: Real) -> Result<Self, Error> {
        check_point(&centre, "centre")?;
        check_positive(radius, "radius")?;
        Ok(Self::from_shape(
            Isometry::from(centre.coords),
            Shape::Ball(Ball::new(radius)),
            radius,
        ))
    }
}
