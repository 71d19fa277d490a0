//! A rectangle (2D) or box (3D).

use super::checks::{check_pose, check_positive};
use super::rotation::{exact, rotation_fields, with_rotation_fields, RotationFields};
use super::shape::{AnyShape, Shape};
use super::{Obstacle, ObstacleKind, ShapeSpec};
use crate::error::Error;
use crate::math::parry::shape::{Cuboid, Shape as _, SupportMap};
use crate::math::{Aabb, Isometry, Point, Real, Vector, DIM};
use serde::{Deserialize, Serialize};

/// A cuboid's parameters ([`ShapeSpec::Cuboid`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CuboidSpec {
    /// The centre.
    #[serde(with = "super::coordinates::point")]
    pub centre: Point,
    /// The half-extents along the cuboid's own axes.
    #[serde(with = "super::coordinates::vector")]
    pub half_extents: Vector,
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

impl CuboidSpec {
    pub(super) fn build(&self) -> Result<Obstacle, Error> {
        let pose = Isometry::from_parts(self.centre.coords.into(), rotation_fields!(self).build()?);
        Obstacle::cuboid(pose, self.half_extents)
    }
}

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
            ShapeSpec::Cuboid(with_rotation_fields!(
                CuboidSpec {
                    centre: pose.translation.vector.into(),
                    half_extents,
                },
                exact(&pose.rotation)
            )),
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
