#![doc = include_str!("../../../README.md")]

/// The 2D library (superellipses): `hypersnake2d`.
pub use hypersnake2d as dim2;
/// The 3D library (superellipsoids): `hypersnake3d`.
pub use hypersnake3d as dim3;
