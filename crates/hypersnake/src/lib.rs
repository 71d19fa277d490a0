//! # hypersnake
//!
//! Obstacle-avoiding follow-the-leader (tractrix) motion of hyper-redundant snake robots,
//! actuated endoscopes, ropes and strands of hair, after Menon & Ghosal, *Obstacle avoidance
//! for hyper-redundant snake robots and one dimensional flexible bodies using optimization*.
//! The head follows a prescribed path, every link follows the one in front, and no part of the
//! body enters an obstacle.
//!
//! This crate re-exports the 2D library ([`dim2`], the crate `hypersnake2d`) and the 3D library
//! ([`dim3`], the crate `hypersnake3d`); both have the same names, documented in each.
//!
//! ```
//! use hypersnake::dim2::{rounded_polyline, simulate, Chain, Point, Scene, Superquadric, Vector};
//!
//! // A rounded square (exponent 0.3) in the way of a body that turns a corner.
//! let block = Superquadric::superellipse(Point::new(1.5, 1.0), 0.0, [0.6, 0.6], 0.3)?;
//! let scene = Scene::new(vec![block]);
//! let mut chain = Chain::straight(Point::origin(), -Vector::x(), 3.0, 20)?;
//! let path = rounded_polyline(
//!     &[Point::new(0.0, 0.0), Point::new(2.1, 0.0), Point::new(2.1, 2.0)], 0.3, 0.1, 35)?;
//! let trajectory = simulate(&scene, &mut chain, &path)?;
//! assert!(trajectory.max_link_length_error(chain.lengths()) < 1e-12);
//! assert!(trajectory.reports().iter().all(|report| report.min_clearance >= -1e-9));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The user guide, the scene-file format and the guarantees (with the tests behind each) are
//! in the repository's `docs/` folder.

/// The 2D library (superellipses and parry's 2D shapes): `hypersnake2d`.
pub use hypersnake2d as dim2;
/// The 3D library (superellipsoids and parry's 3D shapes): `hypersnake3d`.
pub use hypersnake3d as dim3;

// The Rust examples of the front page and of the docs' pages run as doctests of this crate
// (`cargo test` only: these files are not part of the published crate).
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
mod readme {}
#[cfg(doctest)]
#[doc = include_str!("../../../docs/guide.md")]
mod guide {}
#[cfg(doctest)]
#[doc = include_str!("../../../docs/features.md")]
mod features {}
