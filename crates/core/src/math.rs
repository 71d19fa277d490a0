//! The vocabulary shared by every layer: one set of names, chosen by the `dim2` or `dim3`
//! feature, so that the same source serves the 2D crate and the 3D crate (as parry does).

#[cfg(all(feature = "dim2", feature = "dim3"))]
compile_error!("enable exactly one of the features `dim2` and `dim3`");
#[cfg(not(any(feature = "dim2", feature = "dim3")))]
compile_error!("enable one of the features `dim2` and `dim3`");

#[cfg(feature = "dim2")]
pub use parry2d_f64 as parry;
#[cfg(feature = "dim3")]
pub use parry3d_f64 as parry;

/// The scalar type: every computation is in double precision.
pub type Real = f64;

/// The dimension of space this crate is compiled for.
#[cfg(feature = "dim2")]
pub const DIM: usize = 2;
/// The dimension of space this crate is compiled for.
#[cfg(feature = "dim3")]
pub const DIM: usize = 3;

/// A displacement or direction.
pub type Vector = nalgebra::SVector<Real, DIM>;
/// A position.
pub type Point = nalgebra::Point<Real, DIM>;
/// A rotation: a unit complex number in 2D, a unit quaternion in 3D.
#[cfg(feature = "dim2")]
pub type Rotation = nalgebra::UnitComplex<Real>;
/// A rotation: a unit complex number in 2D, a unit quaternion in 3D.
#[cfg(feature = "dim3")]
pub type Rotation = nalgebra::UnitQuaternion<Real>;
/// A rigid pose: rotation then translation.
pub type Isometry = nalgebra::Isometry<Real, Rotation, DIM>;
/// The exponents of a superquadric: `[eps]` for a superellipse, `[eps1, eps2]` for a
/// superellipsoid (paper eq. 8).
#[cfg(feature = "dim2")]
pub type Exponents = [Real; 1];
/// The exponents of a superquadric: `[eps]` for a superellipse, `[eps1, eps2]` for a
/// superellipsoid (paper eq. 8).
#[cfg(feature = "dim3")]
pub type Exponents = [Real; 2];

pub use parry::bounding_volume::Aabb;
