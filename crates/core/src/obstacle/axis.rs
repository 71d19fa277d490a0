//! What the shapes built about an axis (capsule, cylinder) share: their frame's y axis is the
//! axis.

use crate::math::{Point, Real, Rotation, Vector};
use serde::{Deserialize, Serialize};

/// The parameters of a shape about an axis ([`ShapeSpec::Capsule`](super::ShapeSpec::Capsule),
/// and the 3D `ShapeSpec::Cylinder`): the axis from `start` to `end`, and a radius.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSpec {
    /// One end of the axis.
    #[serde(with = "super::coordinates::point")]
    pub start: Point,
    /// The other end of the axis.
    #[serde(with = "super::coordinates::point")]
    pub end: Point,
    /// The radius about the axis.
    pub radius: Real,
}

/// The rotation that turns the local y axis (a capsule's or cylinder's axis) onto `axis`.
pub(super) fn rotation_onto_y(axis: &Vector) -> Rotation {
    #[cfg(feature = "dim2")]
    {
        Rotation::new((-axis.x).atan2(axis.y))
    }
    #[cfg(feature = "dim3")]
    {
        Rotation::rotation_between(&Vector::y(), axis)
            .unwrap_or_else(|| Rotation::from_axis_angle(&Vector::x_axis(), std::f64::consts::PI))
    }
}

/// The distance from the local y axis and the unit vector away from it (zero on the axis).
#[inline]
pub(super) fn radial(local: &Vector) -> (Real, Vector) {
    let mut off_axis = *local;
    off_axis[1] = 0.0;
    let squared = off_axis.norm_squared();
    let distance = if squared.is_finite() {
        squared.sqrt()
    } else {
        // Far off the axis the square overflows: the norm of the vector scaled to unit size.
        let largest = off_axis.amax();
        if largest.is_finite() {
            largest * (off_axis / largest).norm()
        } else {
            largest
        }
    };
    if distance > 0.0 {
        (distance, off_axis / distance)
    } else {
        (0.0, Vector::zeros())
    }
}
