//! Rotations in and out: a rotation's own numbers (as specs and pickles keep them), a 2D angle,
//! a 3D quaternion or rotation matrix as Python gives them.

use numpy::{PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::errors::invalid;
use crate::input;

/// A rotation's own numbers: `[re, im]` of a unit complex number, `[w, x, y, z]` of a unit
/// quaternion.
pub(crate) trait RawRotation {
    fn raw(&self) -> Vec<f64>;
    /// The rotation of these numbers, taken as they are (no normalising).
    fn from_raw(raw: &[f64]) -> Self;
}

impl RawRotation for nalgebra::UnitComplex<f64> {
    fn raw(&self) -> Vec<f64> {
        vec![self.re, self.im]
    }
    fn from_raw(raw: &[f64]) -> Self {
        Self::new_unchecked(nalgebra::Complex::new(raw[0], raw[1]))
    }
}

impl RawRotation for nalgebra::UnitQuaternion<f64> {
    fn raw(&self) -> Vec<f64> {
        let q = self.coords;
        vec![q[3], q[0], q[1], q[2]]
    }
    fn from_raw(raw: &[f64]) -> Self {
        Self::new_unchecked(nalgebra::Quaternion::new(raw[0], raw[1], raw[2], raw[3]))
    }
}

/// The raw rotation of a 2D angle, which must be finite.
pub(crate) fn rotation2(py: Python<'_>, angle: f64) -> PyResult<Vec<f64>> {
    if !angle.is_finite() {
        return Err(invalid(
            py,
            format!("angle: is {angle}, expected a finite number (radians)"),
        ));
    }
    Ok(nalgebra::UnitComplex::new(angle).raw())
}

/// Reads a 3D rotation: a quaternion ``[w, x, y, z]`` (normalised) or a 3x3 rotation matrix.
pub(crate) fn rotation3(
    value: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<nalgebra::UnitQuaternion<f64>> {
    let py = value.py();
    let expected = "a quaternion [w, x, y, z] (shape (4,)) or a rotation matrix (shape (3, 3))";
    let array = input::float_array(value, name, expected)?;
    let shape = array.shape().to_vec();
    let values: Vec<f64> = array.readonly().as_array().iter().copied().collect();
    if values.iter().any(|v| !v.is_finite()) {
        return Err(invalid(
            py,
            format!("{name}: expected {expected} of finite numbers"),
        ));
    }
    match shape.as_slice() {
        [4] => {
            let q = nalgebra::Quaternion::new(values[0], values[1], values[2], values[3]);
            let norm = q.norm();
            if norm.is_nan() || norm <= 1e-12 {
                return Err(invalid(
                    py,
                    format!("{name}: expected a non-zero quaternion [w, x, y, z], got norm {norm}"),
                ));
            }
            // A quaternion that is already unit (to rounding) is kept bit for bit, so that a
            // rotation read back from an obstacle rebuilds the same obstacle.
            if (norm - 1.0).abs() <= 4.0 * f64::EPSILON {
                Ok(nalgebra::UnitQuaternion::new_unchecked(q))
            } else {
                Ok(nalgebra::UnitQuaternion::new_normalize(q))
            }
        }
        [3, 3] => {
            let m = nalgebra::Matrix3::from_row_slice(&values);
            let orthogonality = (m.transpose() * m - nalgebra::Matrix3::identity())
                .abs()
                .max();
            if orthogonality > 1e-9 || m.determinant() <= 0.0 {
                return Err(invalid(
                    py,
                    format!(
                        "{name}: expected a rotation matrix (orthonormal, determinant +1); |R^T R - I| = {orthogonality:.3e}, det = {:.6}",
                        m.determinant()
                    ),
                ));
            }
            Ok(nalgebra::UnitQuaternion::from_rotation_matrix(
                &nalgebra::Rotation3::from_matrix_unchecked(m),
            ))
        }
        _ => Err(invalid(
            py,
            format!("{name}: expected {expected}, got shape {shape:?}"),
        )),
    }
}
