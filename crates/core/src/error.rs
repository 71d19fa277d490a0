//! The one error type of the crate: each variant says what was wrong and where.

use crate::trajectory::Trajectory;

/// Everything that can be wrong with an input, or impossible about a prescribed motion.
///
/// "Did not converge" is not an error: a link step that needed the fallback solver says so in
/// its [`LinkStepStatus`](crate::link_step::LinkStepStatus). `Err` is for invalid input and for motions
/// that no body can perform.
///
/// ```
/// # use hypersnake2d::{Error, Superquadric};
/// let err = Superquadric::superellipse([0.0, 0.0].into(), 0.0, [1.0, 1.0], 1.5).unwrap_err();
/// assert!(matches!(err, Error::InvalidObstacle { field: "exponents", .. }));
/// assert!(err.to_string().contains("exponents"));
/// ```
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An obstacle parameter is out of range (semi-axes must be positive and finite, exponents
    /// in (0, 1], the pose finite).
    #[error("{}field `{field}` is {value:?}, expected {expected}", obstacle_prefix(*.obstacle))]
    InvalidObstacle {
        /// Index of the obstacle in its scene, when it is known.
        obstacle: Option<usize>,
        /// The offending field.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What the field must be.
        expected: &'static str,
    },
    /// A link length is not positive and finite (two consecutive chain points coincide, say),
    /// or does not match the distance between its joints.
    #[error(
        "link {link}: length {value} must be positive, finite and the distance between its joints"
    )]
    InvalidLinkLength {
        /// Index of the link, from 0 at the head.
        link: usize,
        /// The offending length.
        value: f64,
    },
    /// A value that must be finite is NaN or infinite.
    #[error("{field}[{index}] is {value}, expected a finite number")]
    NonFinite {
        /// The argument or field, e.g. `"head path"` or `"chain points"`.
        field: &'static str,
        /// The index of the point (step for a head path, joint for a chain).
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A count or size is out of range (no links, an empty head path, too few points).
    #[error("{field}: {reason}")]
    InvalidSize {
        /// The argument.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A solver setting is out of range.
    #[error("setting `{field}` is {value}, expected {expected}")]
    InvalidSetting {
        /// The setting.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// A joint of the initial chain lies inside an obstacle.
    #[error("initial chain: joint {joint} lies inside obstacle {obstacle} (gauge {gauge:.6} < 1)")]
    JointInsideObstacle {
        /// Index of the joint, from 0 at the head.
        joint: usize,
        /// Index of the obstacle.
        obstacle: usize,
        /// The obstacle's gauge at the joint (< 1 inside).
        gauge: f64,
    },
    /// The prescribed head position lies inside an obstacle: the motion is impossible.
    #[error(
        "step {step}: the head path point lies inside obstacle {obstacle} (gauge {gauge:.6} < 1)"
    )]
    HeadInsideObstacle {
        /// The step, from 1 for the first head-path point.
        step: usize,
        /// Index of the obstacle.
        obstacle: usize,
        /// The obstacle's gauge at the head (< 1 inside).
        gauge: f64,
    },
    /// Every direction of a link is blocked: the joint in front sits in a pocket smaller than
    /// the link.
    #[error(
        "step {step}, link {link}: every direction is blocked by obstacles {obstacles:?} (the joint in front sits in a pocket smaller than the link)"
    )]
    InfeasibleLinkStep {
        /// The step, from 1 for the first head-path point.
        step: usize,
        /// Index of the link, from 0 at the head.
        link: usize,
        /// The obstacles that meet the link's sphere of reach.
        obstacles: Vec<usize>,
    },
    /// A link step whose solver and fallback both ran out of iterations (report it: it is a bug
    /// or a pathological scene).
    #[error(
        "step {step}, link {link}: the link-step solver did not converge, nor did its fallback"
    )]
    LinkStepUnconverged {
        /// The step, from 1 for the first head-path point.
        step: usize,
        /// Index of the link, from 0 at the head.
        link: usize,
    },
    /// Whole-body mode: a link of the initial chain passes closer to an obstacle than the body
    /// radius (distance 0: it touches or crosses it).
    #[error("initial chain: link {link} passes {distance:.6e} from obstacle {obstacle}, closer than the body radius {radius}")]
    LinkTooClose {
        /// Index of the link, from 0 at the head.
        link: usize,
        /// Index of the obstacle.
        obstacle: usize,
        /// The segment's distance to the obstacle.
        distance: f64,
        /// The body radius.
        radius: f64,
    },
    /// Whole-body mode: the prescribed head position is closer to an obstacle than the body
    /// radius, so the first link cannot keep its distance.
    #[error("step {step}: the head path point is {distance:.6e} from obstacle {obstacle}, closer than the body radius {radius}")]
    HeadTooClose {
        /// The step, from 1 for the first head-path point.
        step: usize,
        /// Index of the obstacle.
        obstacle: usize,
        /// The head's distance to the obstacle.
        distance: f64,
        /// The body radius.
        radius: f64,
    },
    /// A head-path point so far from the origin, for links this short, that double precision
    /// cannot keep the link lengths (coordinates beyond 1e12 times the shortest link).
    #[error("step {step}: head path coordinate {coordinate:e} is too large for links of length {length:e} (at most 1e12 times the shortest link)")]
    HeadOutOfScale {
        /// The step, from 1 for the first head-path point.
        step: usize,
        /// The offending coordinate.
        coordinate: f64,
        /// The shortest link length.
        length: f64,
    },
    /// Clear directions exist for the link, but none within the joint limit: obstacles and the
    /// limit cannot both hold at this joint.
    #[error("step {step}, joint {joint}: no clear direction of link {link} bends by at most {max_bend:.6} rad (the obstacles and the joint limit cannot both hold)")]
    BendLimitInfeasible {
        /// The step, from 1 for the first head-path point.
        step: usize,
        /// The joint whose limit cannot be kept (from 0 at the head).
        joint: usize,
        /// The link behind that joint.
        link: usize,
        /// The joint's limit (radians).
        max_bend: f64,
    },
    /// A scene file could not be read.
    #[error("scene file: {0}")]
    SceneFile(String),
    /// The head's straight move from one head position to the next passes through an
    /// obstacle although both positions are clear (a head path sampled too coarsely past a
    /// thin wall): no body can follow it without entering the obstacle. Found when the step is
    /// split into sub-steps (see [`Chain::with_max_substeps`](crate::Chain::with_max_substeps)).
    #[error("step {step}: the head's move of {jump:e} from its previous position passes through obstacle {obstacle}, although both ends are clear (sample the head path more finely)")]
    HeadMoveCrossesObstacle {
        /// The step, from 1 for the first head-path point.
        step: usize,
        /// The obstacle the move passes through.
        obstacle: usize,
        /// The length of the head's move.
        jump: f64,
    },
    /// A reach target so far from the arm, for links this short, that double precision cannot
    /// keep the link lengths (coordinates beyond 1e12 times the shortest link).
    #[error("reach {step}: target coordinate {coordinate:e} is too large for links of length {length:e} (at most 1e12 times the shortest link)")]
    TargetOutOfScale {
        /// The reach, from 1 for the arm's first target.
        step: usize,
        /// The offending coordinate.
        coordinate: f64,
        /// The shortest link length.
        length: f64,
    },
    /// A result too large to hold in memory: checked before anything is allocated, so that
    /// the caller gets this error rather than an aborted process.
    #[error(
        "{field}: the result would take {bytes:.3e} bytes ({detail}), more than can be allocated"
    )]
    TooLarge {
        /// The argument whose size asks for it.
        field: &'static str,
        /// The bytes it would take.
        bytes: f64,
        /// What would be allocated.
        detail: String,
    },
    /// The caller's stop check asked a run to stop (in Python: Ctrl-C). A simulation hands
    /// back the steps completed before it; a chain step or reach interrupted midway is undone.
    #[error("step {step}: interrupted")]
    Interrupted {
        /// The step that was under way, from 1.
        step: usize,
    },
}

/// The variants that name a step, as one pattern binding it (written once for `step` and
/// `at_step`).
macro_rules! with_step {
    ($step:ident) => {
        Error::HeadInsideObstacle { step: $step, .. }
            | Error::InfeasibleLinkStep { step: $step, .. }
            | Error::LinkStepUnconverged { step: $step, .. }
            | Error::HeadTooClose { step: $step, .. }
            | Error::HeadOutOfScale { step: $step, .. }
            | Error::BendLimitInfeasible { step: $step, .. }
            | Error::HeadMoveCrossesObstacle { step: $step, .. }
            | Error::TargetOutOfScale { step: $step, .. }
            | Error::Interrupted { step: $step }
    };
}

impl Error {
    /// The step this error names, if it names one.
    pub fn step(&self) -> Option<usize> {
        match self {
            with_step!(step) => Some(*step),
            _ => None,
        }
    }

    /// The same error with its step renumbered to `step` (a head-path point's index in the
    /// path's own terms is one less: a run's errors count from its own first step).
    pub(crate) fn at_step(mut self, new_step: usize) -> Self {
        match &mut self {
            with_step!(step) => *step = new_step,
            Error::NonFinite {
                field: "head path",
                index,
                ..
            } => *index = new_step - 1,
            _ => {}
        }
        self
    }
}

/// ", at path[k]" for an error of step `k + 1` of a run (steps count from 1, a path's points
/// from 0).
fn path_point(error: &Error) -> String {
    match error.step() {
        Some(step) if step >= 1 => format!("; the head was going to path[{}]", step - 1),
        _ => String::new(),
    }
}

fn obstacle_prefix(obstacle: Option<usize>) -> String {
    match obstacle {
        Some(index) => format!("obstacle {index}: "),
        None => String::from("obstacle: "),
    }
}

/// A simulation that stopped early: the error, and every step completed before it.
///
/// ```
/// # use hypersnake2d::{simulate, Chain, Point, Scene, Superquadric, Vector, Error};
/// let wall = Superquadric::superellipse([2.0, 0.0].into(), 0.0, [0.5, 0.5], 1.0).unwrap();
/// let scene = Scene::new(vec![wall]);
/// let chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 4).unwrap();
/// let path: Vec<Point> = (1..=30).map(|k| Point::new(0.1 * k as f64, 0.0)).collect();
/// let failure = simulate(&scene, &chain, &path).unwrap_err();
/// assert!(matches!(failure.error, Error::HeadInsideObstacle { step: 16, obstacle: 0, .. }));
/// assert_eq!(failure.completed.steps(), 15);
/// ```
#[derive(Debug, Clone, thiserror::Error)]
#[error("{error} ({} steps completed{})", completed.steps(), path_point(error))]
pub struct SimulationError {
    /// What went wrong, and where.
    #[source]
    pub error: Error,
    /// The trajectory up to the last completed step.
    pub completed: Trajectory,
}
