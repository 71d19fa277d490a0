//! # hypersnake
//!
//! Obstacle-avoiding follow-the-leader motion of hyper-redundant snake robots, actuated
//! endoscopes, ropes and strands of hair, after Menon & Ghosal, *Obstacle avoidance for
//! hyper-redundant snake robots and one dimensional flexible bodies using optimization*.
//!
//! A body is a chain of joints `p_0` (the head) … `p_n` joined by rigid links of lengths
//! `l_1 … l_n`. The head follows a prescribed path; at every step each follower point solves,
//! in order from the head,
//!
//! ```text
//! minimise |x - q|^2   subject to   |x - a| = l_i,   g_j(x) >= 1 for every obstacle j,
//! ```
//!
//! with `a` the joint in front (already moved) and `q` the follower's old position. Without
//! obstacles the answer is the discrete tractrix `x = a + l (q - a)/|q - a|`, which makes the
//! motion die down along the body; with them, the follower slides to the nearest clear point
//! of its sphere of reach. Obstacles are superellipses (2D) and superellipsoids (3D), the
//! paper's eq. (8), evaluated through their gauge `g` (see [`Superquadric`]); the per-link solve
//! is described in [`LinkStepSolver`]. Cost is O(n) per step; a parry BVH keeps obstacles far
//! from the body (almost) free.
//!
//! That is the paper's rule ([`LinkStepSettings::paper`]): only the joints keep clear. By
//! default the whole body does ([`Clearance::Body`]): every link is a capsule of radius
//! [`LinkStepSettings::body_radius`] whose segment keeps that distance from every obstacle,
//! measured exactly by parry's GJK on the obstacle's support map ([`segment_distance`]).
//! Beyond the paper too: sub-steps against tunnelling ([`Chain::with_max_substeps`]), joint
//! limits ([`Chain::with_max_bend`]), the exact tractrix step ([`Follow::ExactTractrix`]), a
//! fixed base ([`FixedBaseChain`]) and joint angles ([`JointAngles`]).
//!
//! This crate is compiled twice from one source: `hypersnake2d` and `hypersnake3d` (the
//! `hypersnake` crate re-exports both as `dim2` and `dim3`). The names are the same in both;
//! only [`Point`], [`Vector`], [`Rotation`] and the obstacle constructors differ.
//!
//! ```
//! use hypersnake2d::{simulate, Chain, Point, Scene, Superquadric, Vector};
//!
//! // A rounded square in the way of a body that turns a corner.
//! let block = Superquadric::superellipse(Point::new(1.5, 1.0), 0.0, [0.6, 0.6], 0.3)?;
//! let scene = Scene::new(vec![block]);
//! let mut chain = Chain::straight(Point::origin(), -Vector::x(), 3.0, 20)?;
//! // The head goes 2 along +x, then 2 up.
//! let path: Vec<Point> = (1..=40)
//!     .map(|k| if k <= 20 { Point::new(0.1 * k as f64, 0.0) } else { Point::new(2.1, 0.1 * (k - 20) as f64) })
//!     .collect();
//! let trajectory = simulate(&scene, &mut chain, &path)?;
//! assert!(trajectory.reports().iter().all(|r| r.min_clearance >= -1e-9));
//! assert!(trajectory.max_link_length_error(chain.lengths()) < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod chain;
mod error;
mod fixed_base;
mod head_path;
mod joint_angles;
mod link_step;
pub mod math;
pub mod obstacle;
mod paper_scenes;
#[cfg(test)]
mod random_geometry;
mod scene;
mod scene_file;
mod segment_distance;
#[cfg(feature = "serde")]
mod serde_impls;
mod superquadric;
mod tractrix;
mod trajectory;

pub use chain::{Chain, StepReport};
pub use error::{Error, SimulationError};
pub use fixed_base::{FixedBaseChain, ReachReport, ReachSettings, ReachStatus};
pub use head_path::rounded_polyline;
pub use joint_angles::{JointAngles, ANGLES_PER_LINK};
pub use link_step::socp::solve_link_step_socp;
pub use link_step::{
    Clearance, Contacts, LinkStepOutcome, LinkStepSettings, LinkStepSolver, LinkStepStatus,
};
pub use math::{Aabb, Exponents, Isometry, Point, Real, Rotation, Vector, DIM};
pub use obstacle::{Obstacle, ObstacleKind};
pub use paper_scenes::{paper_experiment, Experiment};
pub use scene::Scene;
pub use segment_distance::{segment_distance, segment_meets, SegmentDistance};
pub use superquadric::Superquadric;
pub use tractrix::{tractrix_end, Follow};
pub use trajectory::{simulate, Trajectory};

/// The superquadric of this dimension under its usual name.
#[cfg(feature = "dim2")]
pub type Superellipse = Superquadric;
/// The superquadric of this dimension under its usual name.
#[cfg(feature = "dim3")]
pub type Superellipsoid = Superquadric;
pub use scene_file::*;
