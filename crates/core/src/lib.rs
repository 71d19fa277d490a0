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
//! is described in [`LinkStepSolver`](link_step::LinkStepSolver). Cost is O(n) per step; a parry BVH keeps obstacles far
//! from the body (almost) free.
//!
//! That is the paper's rule ([`LinkStepSettings::paper`]): only the joints keep clear. By
//! default the whole body does ([`Clearance::Body`]): every link is a capsule of radius
//! [`LinkStepSettings::body_radius`] whose segment keeps that distance from every obstacle,
//! measured exactly by parry's GJK on the obstacle's support map ([`query::segment_distance`]).
//! Beyond the paper too: sub-steps against tunnelling ([`Chain::with_max_substeps`]), joint
//! limits ([`Chain::with_max_bend`]), the exact tractrix step ([`kinematics::Follow::ExactTractrix`]),
//! a fixed base ([`kinematics::FixedBaseChain`]) and joint angles ([`kinematics::JointAngles`]).
//!
//! This crate is compiled twice from one source: `hypersnake2d` and `hypersnake3d` (the
//! `hypersnake` crate re-exports both as `dim2` and `dim3`). The names are the same in both;
//! only [`Point`], [`Vector`], [`Rotation`] and the obstacle constructors differ.
//!
//! # Where things are
//!
//! The crate root holds what a simulation needs: the [`math`] names, [`Obstacle`] and
//! [`Superquadric`], [`Scene`], [`Chain`], [`LinkStepSettings`] and [`Clearance`],
//! [`simulate`] (and [`simulate_interruptible`]; [`simulate_with`] on several threads), which
//! runs a head path from a chain and leaves the chain as it is (as the Python package's
//! `simulate` does), and its [`Trajectory`]; [`Chain::step_along`] (and
//! [`Chain::continue_along`], for a run in pieces) makes the same steps on the chain itself;
//! [`rounded_polyline`] for a head path, and the [`Error`]s. The modules hold the rest:
//!
//! - [`obstacle`]: every shape, its [`ShapeSpec`](obstacle::ShapeSpec) (what scene files and
//!   the Python package read and write) and its kind;
//! - [`link_step`]: the per-link solver and what a step hands back;
//! - [`chain`] and [`trajectory`]: a body's step and a whole head path;
//! - [`kinematics`]: the exact tractrix, joint angles, a fixed-base arm;
//! - [`query`]: a segment's distance to an obstacle;
//! - [`scene_file`]: the JSON scene files; [`paper_scenes`]: the paper's two experiments;
//! - [`reference`](mod@reference): the clarabel solve the link step is checked against.
//!
#![warn(missing_docs)]
#![cfg_attr(
    feature = "dim2",
    doc = r#"
```
use hypersnake2d::{simulate, Chain, Point, Scene, Superquadric, Vector};

// A rounded square in the way of a body that turns a corner.
let block = Superquadric::superellipse(Point::new(1.5, 1.0), 0.0, [0.6, 0.6], 0.3)?;
let scene = Scene::new(vec![block]);
let chain = Chain::straight(Point::origin(), -Vector::x(), 3.0, 20)?;
// The head goes 2 along +x, then 2 up.
let path: Vec<Point> = (1..=40)
    .map(|k| if k <= 20 { Point::new(0.1 * k as f64, 0.0) } else { Point::new(2.1, 0.1 * (k - 20) as f64) })
    .collect();
let trajectory = simulate(&scene, &chain, &path)?;
assert!(trajectory.reports().iter().all(|r| r.min_clearance >= -1e-9));
assert!(trajectory.max_link_length_error(chain.lengths()) < 1e-12);
# Ok::<(), Box<dyn std::error::Error>>(())
```
"#
)]
#![cfg_attr(
    feature = "dim3",
    doc = r#"
```
use hypersnake3d::{simulate, Chain, Point, Rotation, Scene, Superquadric, Vector};

// A rounded box in the way of a body that turns a corner upwards.
let block = Superquadric::superellipsoid(
    Point::new(1.5, 0.0, 1.0), Rotation::identity(), [0.6, 0.6, 0.6], [0.3, 0.3])?;
let scene = Scene::new(vec![block]);
let chain = Chain::straight(Point::origin(), -Vector::x(), 3.0, 20)?;
// The head goes 2 along +x, then 2 up.
let path: Vec<Point> = (1..=40)
    .map(|k| if k <= 20 { Point::new(0.1 * k as f64, 0.0, 0.0) } else { Point::new(2.1, 0.0, 0.1 * (k - 20) as f64) })
    .collect();
let trajectory = simulate(&scene, &chain, &path)?;
assert!(trajectory.reports().iter().all(|r| r.min_clearance >= -1e-9));
assert!(trajectory.max_link_length_error(chain.lengths()) < 1e-12);
# Ok::<(), Box<dyn std::error::Error>>(())
```
"#
)]

pub mod chain;
pub mod error;
mod fixed_base;
pub mod head_path;
mod joint_angles;
pub mod link_step;
pub mod math;
pub mod obstacle;
pub mod paper_scenes;
#[cfg(test)]
mod random_geometry;
pub mod scene;
pub mod scene_file;
mod segment_distance;
#[cfg(feature = "serde")]
mod serde_impls;
mod superquadric;
mod sweep_depth;
mod tolerance;
mod tractrix;
pub mod trajectory;
mod wavefront;

/// Kinematics beside the link step: the exact tractrix step ([`Follow`](kinematics::Follow),
/// [`tractrix_end`](kinematics::tractrix_end)), joint angles and forward kinematics
/// ([`JointAngles`](kinematics::JointAngles)), and a fixed-base arm that reaches for targets
/// ([`FixedBaseChain`](kinematics::FixedBaseChain)).
pub mod kinematics {
    pub use crate::fixed_base::{FixedBaseChain, ReachReport, ReachSettings, ReachStatus};
    pub use crate::joint_angles::{JointAngles, ANGLES_PER_LINK};
    pub use crate::tractrix::{tractrix_end, Follow};
}

/// Geometric queries on obstacles: the certified distance from a segment (a link) to an
/// obstacle, and whether a segment enters one.
pub mod query {
    pub use crate::segment_distance::{segment_distance, segment_meets, SegmentDistance};
}

/// Independent solvers the link step is checked and benchmarked against: the clarabel
/// sequential second-order-cone solve of a link step (also the link step's fallback).
pub mod reference {
    pub use crate::link_step::socp::solve_link_step_socp;
}

pub use chain::{Chain, StepReport};
pub use error::{Error, SimulationError};
pub use head_path::rounded_polyline;
pub use link_step::{Clearance, LinkStepSettings};
pub use math::{Isometry, Point, Real, Rotation, Vector, DIM};
pub use obstacle::{Obstacle, Superquadric};
pub use scene::Scene;
pub use trajectory::{simulate, simulate_interruptible, Trajectory};
pub use wavefront::{
    simulate_with, simulate_with_interruptible, SimulateOptions, PARALLEL_MIN_LINKS,
};

/// The superquadric of this dimension under its usual name.
#[cfg(feature = "dim2")]
pub type Superellipse = Superquadric;
/// The superquadric of this dimension under its usual name.
#[cfg(feature = "dim3")]
pub type Superellipsoid = Superquadric;
