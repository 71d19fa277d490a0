//! # hypersnake
//!
//! Obstacle-avoiding follow-the-leader motion of hyper-redundant snake robots, actuated
//! endoscopes, ropes and strands of hair: the leading end follows a prescribed path, every
//! link follows the one in front (the tractrix), and no part of the body enters an obstacle.
//! After Menon & Ghosal, *Obstacle avoidance for hyper-redundant snake robots and one
//! dimensional flexible bodies using optimization*.
//!
//! This crate holds both dimensions: [`dim2`] (`hypersnake2d`: superellipses and the other
//! planar shapes) and [`dim3`] (`hypersnake3d`: superellipsoids and the other solids). The two
//! have the same names; only the points, vectors, rotations and a few shape constructors
//! differ. Each one's documentation describes the method and where everything is.
//!
//! ```
//! use hypersnake::dim2::{simulate, Chain, Point, Scene, Superquadric, Vector};
//!
//! // A rounded square (eps = 0.3) in the way of a body that turns a corner.
//! let block = Superquadric::superellipse(Point::new(1.5, 1.0), 0.0, [0.6, 0.6], 0.3)?;
//! let scene = Scene::new(vec![block]);
//! let chain = Chain::straight(Point::origin(), -Vector::x(), 3.0, 20)?;
//! let path = hypersnake::dim2::rounded_polyline(
//!     &[Point::new(0.0, 0.0), Point::new(2.1, 0.0), Point::new(2.1, 2.0)], 0.3, 0.1, 35)?;
//! let trajectory = simulate(&scene, &chain, &path)?;
//! assert!(trajectory.reports().iter().any(|report| report.links_in_contact > 0));
//! assert!(trajectory.max_link_length_error(chain.lengths()) < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The same in 3D:
//!
//! ```
//! use hypersnake::dim3::{simulate, Chain, Point, Rotation, Scene, Superquadric, Vector};
//!
//! let block = Superquadric::superellipsoid(
//!     Point::new(1.5, 0.0, 1.0), Rotation::identity(), [0.6, 0.6, 0.6], [0.3, 0.3])?;
//! let scene = Scene::new(vec![block]);
//! let chain = Chain::straight(Point::origin(), -Vector::x(), 3.0, 20)?;
//! let path = hypersnake::dim3::rounded_polyline(
//!     &[Point::new(0.0, 0.0, 0.0), Point::new(2.1, 0.0, 0.0), Point::new(2.1, 0.0, 2.0)],
//!     0.3, 0.1, 35)?;
//! let trajectory = simulate(&scene, &chain, &path)?;
//! assert!(trajectory.reports().iter().any(|report| report.links_in_contact > 0));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The `serde` feature adds `Serialize` and `Deserialize` to obstacles, scenes and
//! trajectories of both dimensions.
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
