//! The rotation fields of the specs that take one (a superquadric's, a cuboid's): what they
//! may hold, and the rotation they make. Each of those specs has the fields itself, not
//! flattened from a shared struct, so that serde names a misspelt field of the spec rather
//! than the field it misses.

use super::checks::invalid;
use crate::error::Error;
use crate::math::{Real, Rotation};

/// The rotation fields of a spec: at most one given, none meaning no rotation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct RotationFields {
    #[cfg(feature = "dim2")]
    pub(super) angle: Option<Real>,
    #[cfg(feature = "dim2")]
    pub(super) unit_complex: Option<[Real; 2]>,
    #[cfg(feature = "dim3")]
    pub(super) quaternion: Option<[Real; 4]>,
    #[cfg(feature = "dim3")]
    pub(super) euler: Option<[Real; 3]>,
    #[cfg(feature = "dim3")]
    pub(super) unit_quaternion: Option<[Real; 4]>,
}

/// The spec fields of exactly `rotation`, in its unit form (`unit_complex` `[cos, sin]`,
/// `unit_quaternion` `[w, x, y, z]`): what an obstacle made from a [`Rotation`] keeps, so that
/// its spec rebuilds it bit for bit.
pub(super) fn exact(rotation: &Rotation) -> RotationFields {
    RotationFields {
        #[cfg(feature = "dim2")]
        unit_complex: Some([rotation.re, rotation.im]),
        #[cfg(feature = "dim3")]
        unit_quaternion: Some([rotation.w, rotation.i, rotation.j, rotation.k]),
        ..Default::default()
    }
}

/// Whether a unit form's numbers have norm 1 to 1e-12 (they are taken as they are).
fn check_unit(values: &[Real], field: &'static str, expected: &'static str) -> Result<(), Error> {
    let norm = values.iter().map(|v| v * v).sum::<Real>().sqrt();
    if (norm - 1.0).abs() <= 1e-12 {
        Ok(())
    } else {
        Err(invalid(field, norm, expected))
    }
}

impl RotationFields {
    /// The rotation, after checking the numbers; the error names the field.
    pub(super) fn build(&self) -> Result<Rotation, Error> {
        #[cfg(feature = "dim2")]
        {
            match (self.angle, self.unit_complex) {
                (Some(_), Some(_)) => Err(Error::InvalidSize {
                    field: "rotation",
                    reason: String::from("give `angle` or `unit_complex`, not both"),
                }),
                (_, Some(unit)) => {
                    check_unit(&unit, "unit_complex", "a unit complex number [cos, sin] (the value is its norm, 1 to 1e-12); give `angle` otherwise")?;
                    Ok(Rotation::new_unchecked(nalgebra::Complex::new(
                        unit[0], unit[1],
                    )))
                }
                (angle, None) => {
                    let angle = angle.unwrap_or(0.0);
                    if !angle.is_finite() {
                        return Err(invalid("angle", angle, "a finite number (radians)"));
                    }
                    Ok(Rotation::new(angle))
                }
            }
        }
        #[cfg(feature = "dim3")]
        {
            match (self.quaternion, self.euler, self.unit_quaternion) {
                (None, None, None) => Ok(Rotation::identity()),
                (Some([w, x, y, z]), None, None) => {
                    let q = nalgebra::Quaternion::new(w, x, y, z);
                    let norm = q.norm();
                    if !(norm.is_finite() && norm > 1e-12) {
                        return Err(invalid(
                            "quaternion",
                            norm,
                            "a finite non-zero quaternion [w, x, y, z] (the value is its norm)",
                        ));
                    }
                    Ok(Rotation::from_quaternion(q))
                }
                (None, Some(angles), None) => {
                    if let Some(value) = angles.iter().find(|v| !v.is_finite()) {
                        return Err(invalid("euler", *value, "three finite angles (radians)"));
                    }
                    let [roll, pitch, yaw] = angles;
                    Ok(Rotation::from_euler_angles(roll, pitch, yaw))
                }
                (None, None, Some(unit)) => {
                    check_unit(&unit, "unit_quaternion", "a unit quaternion [w, x, y, z] (the value is its norm, 1 to 1e-12); give `quaternion` to have one normalised")?;
                    let [w, x, y, z] = unit;
                    Ok(Rotation::new_unchecked(nalgebra::Quaternion::new(
                        w, x, y, z,
                    )))
                }
                _ => Err(Error::InvalidSize {
                    field: "rotation",
                    reason: String::from(
                        "give one of `quaternion`, `euler` and `unit_quaternion`, not several",
                    ),
                }),
            }
        }
    }
}

/// `rotation_fields!(spec)`: the [`RotationFields`] of a spec that has them.
macro_rules! rotation_fields {
    ($spec:expr) => {
        RotationFields {
            #[cfg(feature = "dim2")]
            angle: $spec.angle,
            #[cfg(feature = "dim2")]
            unit_complex: $spec.unit_complex,
            #[cfg(feature = "dim3")]
            quaternion: $spec.quaternion,
            #[cfg(feature = "dim3")]
            euler: $spec.euler,
            #[cfg(feature = "dim3")]
            unit_quaternion: $spec.unit_quaternion,
        }
    };
}
pub(super) use rotation_fields;

/// `with_rotation_fields!(Spec { other fields }, rotation_fields)`: the spec with those
/// rotation fields.
macro_rules! with_rotation_fields {
    ($spec:ident { $($field:ident $(: $value:expr)?),* $(,)? }, $rotation:expr) => {{
        let rotation = $rotation;
        $spec {
            $($field $(: $value)?,)*
            #[cfg(feature = "dim2")]
            angle: rotation.angle,
            #[cfg(feature = "dim2")]
            unit_complex: rotation.unit_complex,
            #[cfg(feature = "dim3")]
            quaternion: rotation.quaternion,
            #[cfg(feature = "dim3")]
            euler: rotation.euler,
            #[cfg(feature = "dim3")]
            unit_quaternion: rotation.unit_quaternion,
        }
    }};
}
pub(super) use with_rotation_fields;
