//! A disc (2D) or ball (3D).

use super::checks::{check_point, check_positive};
use super::shape::{AnyShape, Shape};
use super::{Obstacle, ObstacleKind, ShapeSpec};
use crate::error::Error;
use crate::math::parry::shape::{Ball, Shape as _, SupportMap};
use crate::math::{Aabb, Isometry, Point, Real, Vector};
use serde::{Deserialize, Serialize};

/// A ball's parameters ([`ShapeSpec::Ball`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallSpec {
    /// The centre.
    #[serde(with = "super::coordinates::point")]
    pub centre: Point,
    /// The radius.
    pub radius: Real,
}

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
            AnyShape::Ball(Ball::new(radius)),
            radius,
            ShapeSpec::Ball(BallSpec { centre, radius }),
        ))
    }
}

impl Shape for Ball {
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::Ball
    }

    fn aabb(&self, pose: &Isometry) -> Aabb {
        self.compute_aabb(pose)
    }

    /// `|x| / r`.
    #[inline]
    fn local_gauge(&self, local: &Vector) -> (Real, Vector) {
        let norm = local.norm();
        if norm > 0.0 {
            (norm / self.radius, local / (norm * self.radius))
        } else {
            (0.0, Vector::zeros())
        }
    }

    #[inline]
    fn support_point(&self, direction: &Vector) -> Point {
        self.local_support_point(direction)
    }

    /// `|n| r`: parry's support point divides by `|n|`, NaN for n = 0, and 0 where `|n|`
    /// overflows.
    #[inline]
    fn support_value(&self, direction: &Vector) -> Real {
        self.smooth_support(direction).0
    }

    #[inline]
    fn has_smooth_support(&self) -> bool {
        true
    }

    #[inline]
    fn smooth_support(&self, direction: &Vector) -> (Real, Vector) {
        let mut norm = direction.norm();
        if !(norm.is_finite() && norm > 0.0) {
            // Squared, the components over- or underflowed: scaled by the largest.
            let largest = direction.amax();
            if largest > 0.0 && largest.is_finite() {
                norm = largest * (direction / largest).norm();
            }
        }
        let point = if norm > 0.0 {
            direction * (self.radius / norm)
        } else {
            Vector::zeros()
        };
        (norm * self.radius, point)
    }

    #[inline]
    fn smooth_gauge(&self, local: &Vector) -> (Real, Vector) {
        self.local_gauge(local)
    }

    fn same_as(&self, other: &AnyShape) -> bool {
        matches!(other, AnyShape::Ball(other) if other == self)
    }
}
