//! The checks every shape constructor makes of its input, and the error they give.

use crate::error::Error;
use crate::math::{Isometry, Point, Real};

pub(super) fn invalid(field: &'static str, value: Real, expected: &'static str) -> Error {
    Error::InvalidObstacle {
        obstacle: None,
        field,
        value,
        expected,
    }
}

pub(super) fn check_point(point: &Point, field: &'static str) -> Result<(), Error> {
    match point.iter().find(|value| !value.is_finite()) {
        Some(value) => Err(invalid(field, *value, "a finite number")),
        None => Ok(()),
    }
}

pub(super) fn check_positive(value: Real, field: &'static str) -> Result<(), Error> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, value, "a positive finite number"))
    }
}

pub(super) fn check_pose(pose: &Isometry) -> Result<(), Error> {
    check_point(&pose.translation.vector.into(), "centre")?;
    let matrix = pose.rotation.to_rotation_matrix().into_inner();
    match matrix.iter().find(|value| !value.is_finite()) {
        Some(value) => Err(invalid("rotation", *value, "a finite rotation")),
        None => Ok(()),
    }
}
