//! A fixed-base chain (a manipulator): the tail joint is anchored and the head reaches for
//! targets by forward and backward passes, as FABRIK does, each link solved by the link step so
//! that obstacles (and whatever else the link-step settings constrain) hold in both passes.
//!
//! One pass is a forward sweep (the head is put on the target and every link follows from the
//! head, the tail leaving the base) and a backward sweep (the tail is put back on the base and
//! every link follows from the tail). Each link's follower moves to the clear point of its
//! sphere of reach nearest where it was: in free space exactly FABRIK's rule. After every
//! pass the tail is on the base, every link has its length and every joint is clear; the head
//! is where the backward sweep left it, and the passes repeat until it is within the tolerance
//! of the target, they stall, or the budget runs out.

use crate::chain::{check_head_clear, Chain};
use crate::error::Error;
use crate::link_step::{LinkStepSettings, LinkStepSolver, LinkStepStatus};
use crate::math::{Point, Real, Vector};
use crate::scene::Scene;

/// Settings of [`FixedBaseChain::reach`].
///
/// ```
/// # use hypersnake2d::kinematics::ReachSettings;
/// let settings = ReachSettings { tolerance: 1e-6, ..ReachSettings::default() };
/// assert!(settings.validate().is_ok());
/// assert!(ReachSettings { max_passes: 0, ..settings }.validate().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachSettings {
    /// Distance from the target at which the head counts as there. Default 1e-9.
    pub tolerance: Real,
    /// Passes (forward and backward sweeps) allowed per target. Default 1000.
    pub max_passes: u32,
}

impl Default for ReachSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_passes: 1000,
        }
    }
}

impl ReachSettings {
    /// Checks every field; the error names the first that is out of range.
    pub fn validate(&self) -> Result<(), Error> {
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return Err(Error::InvalidSetting {
                field: "tolerance",
                value: self.tolerance,
                expected: "a positive finite distance",
            });
        }
        if self.max_passes < 1 {
            return Err(Error::InvalidSetting {
                field: "max_passes",
                value: self.max_passes as Real,
                expected: "at least 1",
            });
        }
        Ok(())
    }
}

/// How a reach for a target ended. Only [`Reached`](Self::Reached) means the head is within
/// the tolerance; the others leave the arm at its best effort and say why it fell short.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ReachStatus {
    /// The head is within the tolerance of the target.
    Reached,
    /// The target is further from the base than the arm's total length (plus the tolerance):
    /// no pose reaches it; the arm ends stretched towards it.
    OutOfReach,
    /// The target is within the total length but the passes stalled or ran out of budget
    /// before the head got there: obstacles (or link-step constraints) are in the way, or the
    /// target is at the edge of the workspace, where passes converge slowly.
    NotConverged,
}

/// What one reach did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachReport {
    /// Whether the head got there, and if not why.
    pub status: ReachStatus,
    /// The head's distance from the target after the last pass.
    pub head_error: Real,
    /// Passes made (each a forward and a backward sweep).
    pub passes: u32,
    /// The smallest clearance `g - 1` of any joint after the last pass, over the obstacles
    /// near it (infinity when none is near).
    pub min_clearance: Real,
    /// Link-step solver iterations over all passes.
    pub iterations: u32,
    /// Link steps solved by the clarabel fallback over all passes.
    pub fallbacks: u32,
}

/// A chain whose tail joint is anchored at a base: a manipulator whose head reaches for
/// targets (see the notes at the top of `fixed_base.rs`).
///
/// ```
/// # use hypersnake2d::{Chain, Point, Scene, Vector, kinematics::{FixedBaseChain, ReachStatus}};
/// // Three links of 1 from the base at the origin, head at (3, 0).
/// let chain = Chain::straight(Point::new(3.0, 0.0), -Vector::x(), 3.0, 3).unwrap();
/// let mut arm = FixedBaseChain::new(&chain).unwrap();
/// let report = arm.reach(&Scene::default(), &Point::new(1.0, 2.0)).unwrap();
/// assert_eq!(report.status, ReachStatus::Reached);
/// assert!((arm.positions()[0] - Point::new(1.0, 2.0)).norm() <= 1e-9);
/// assert_eq!(arm.positions()[3], Point::origin());
/// let far = arm.reach(&Scene::default(), &Point::new(5.0, 0.0)).unwrap();
/// assert_eq!(far.status, ReachStatus::OutOfReach);
/// assert!((far.head_error - 2.0).abs() < 1e-6);
/// ```
#[derive(Clone, Debug)]
pub struct FixedBaseChain {
    positions: Vec<Point>,
    saved: Vec<Point>,
    lengths: Vec<Real>,
    base: Point,
    solver: LinkStepSolver,
    settings: ReachSettings,
    max_bend: Vec<Real>,
    steps_taken: usize,
}

/// What one sweep of the link steps did.
#[derive(Default)]
struct Sweep {
    min_clearance: Real,
    iterations: u32,
    fallbacks: u32,
}

impl FixedBaseChain {
    /// The arm with this chain's joints, lengths, link-step settings and joint limits
    /// ([`Chain::with_max_bend`], enforced in both sweeps), anchored where the chain's tail is.
    pub fn new(chain: &Chain) -> Result<Self, Error> {
        let positions = chain.positions().to_vec();
        Ok(Self {
            base: positions[positions.len() - 1],
            saved: positions.clone(),
            positions,
            lengths: chain.lengths().to_vec(),
            solver: LinkStepSolver::new(*chain.settings())?,
            settings: ReachSettings::default(),
            max_bend: chain.max_bend(),
            steps_taken: 0,
        })
    }

    /// The same arm with these reach settings, after checking them.
    pub fn with_reach_settings(mut self, settings: ReachSettings) -> Result<Self, Error> {
        settings.validate()?;
        self.settings = settings;
        Ok(self)
    }

    /// The reach settings in force.
    pub fn reach_settings(&self) -> &ReachSettings {
        &self.settings
    }

    /// The link-step settings in force.
    pub fn settings(&self) -> &LinkStepSettings {
        self.solver.settings()
    }

    /// The joints, head first; the last is the base.
    pub fn positions(&self) -> &[Point] {
        &self.positions
    }

    /// The link lengths, from the head.
    pub fn lengths(&self) -> &[Real] {
        &self.lengths
    }

    /// Where the tail is anchored.
    pub fn base(&self) -> &Point {
        &self.base
    }

    /// The sum of the link lengths: the radius of the workspace.
    pub fn total_length(&self) -> Real {
        self.lengths.iter().sum()
    }

    /// Targets reached for (successfully or not) since the arm was made.
    pub fn steps_taken(&self) -> usize {
        self.steps_taken
    }

    /// The joint limits, as given to the chain it was made from ([`Chain::max_bend`]).
    pub fn max_bend(&self) -> &[Real] {
        &self.max_bend
    }

    /// The arm as a free chain, with the same joints, lengths, link-step settings and joint
    /// limits.
    pub fn to_chain(&self) -> Result<Chain, Error> {
        Chain::from_points_and_lengths(self.positions.clone(), self.lengths.clone())?
            .with_settings(*self.solver.settings())?
            .with_max_bend(&self.max_bend)
    }

    fn check_target(&self, scene: &Scene, target: &Point, step: usize) -> Result<(), Error> {
        if let Some(value) = target.coords.iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                field: "target",
                index: step,
                value: *value,
            });
        }
        // Beyond this, a + l u rounds l away (the first link's anchor is the target), and
        // distances from the target overflow: no pose can be computed.
        let shortest = self.lengths.iter().copied().fold(Real::INFINITY, Real::min);
        let coordinate = target.coords.amax();
        if coordinate > 1e12 * shortest {
            return Err(Error::TargetOutOfScale {
                step,
                coordinate,
                length: shortest,
            });
        }
        check_head_clear(scene, self.solver.settings(), target, step)?;
        if let Some((obstacle, gauge)) = scene.deepest_containing(&self.base) {
            return Err(Error::JointInsideObstacle {
                joint: self.positions.len() - 1,
                obstacle,
                gauge,
            });
        }
        Ok(())
    }

    /// The joint limit between links `a` and `a + 1` (radians), if any.
    fn bend_limit(&self, a: usize) -> Option<Real> {
        (!self.max_bend.is_empty()).then(|| self.max_bend[a.min(self.max_bend.len() - 1)])
    }

    /// Solves link `link` with its anchor already moved; `from` is the follower's old position
    /// and `anchor_before` the anchor's; `limit` the direction of the link in front in this
    /// sweep (towards the anchor) and the joint limit there.
    fn follow(
        &mut self,
        scene: &Scene,
        (step, link): (usize, usize),
        [anchor, anchor_before, from]: [Point; 3],
        limit: Option<(Vector, usize, Real)>,
        sweep: &mut Sweep,
    ) -> Result<Point, Error> {
        let length = self.lengths[link];
        let previous = (from - anchor_before) / length;
        let outcome = match limit {
            None => self
                .solver
                .solve(scene, &anchor, &from, length, &previous)?,
            Some((axis, joint, max_bend)) => {
                let limited = self.solver.solve_with_bend_limit(
                    scene, &anchor, &from, length, &previous, &axis, max_bend,
                )?;
                if limited.status == LinkStepStatus::Infeasible
                    && self
                        .solver
                        .solve(scene, &anchor, &from, length, &previous)?
                        .status
                        != LinkStepStatus::Infeasible
                {
                    return Err(Error::BendLimitInfeasible {
                        step,
                        joint,
                        link,
                        max_bend,
                    });
                }
                limited
            }
        };
        match outcome.status {
            LinkStepStatus::Infeasible => {
                return Err(Error::InfeasibleLinkStep {
                    step,
                    link,
                    obstacles: self
                        .solver
                        .nearby_obstacles()
                        .iter()
                        .map(|&j| j as usize)
                        .collect(),
                })
            }
            LinkStepStatus::Unconverged => return Err(Error::LinkStepUnconverged { step, link }),
            LinkStepStatus::Fallback => sweep.fallbacks += 1,
            LinkStepStatus::Free | LinkStepStatus::Contact => {}
        }
        sweep.iterations += outcome.iterations;
        sweep.min_clearance = sweep.min_clearance.min(outcome.clearance);
        Ok(outcome.position)
    }

    fn sweeps(
        &mut self,
        scene: &Scene,
        target: &Point,
        step: usize,
        stop: &mut dyn FnMut(usize) -> bool,
    ) -> Result<Sweep, Error> {
        let n = self.lengths.len();
        if stop(1 + n % 64) {
            return Err(Error::Interrupted { step });
        }
        let mut forward = Sweep::default();
        let mut before = self.positions[0];
        self.positions[0] = *target;
        for link in 0..n {
            if link % 64 == 63 && stop(64) {
                return Err(Error::Interrupted { step });
            }
            let from = self.positions[link + 1];
            let moved = self.positions[link];
            let limit = match link {
                0 => None,
                _ => self
                    .bend_limit(link - 1)
                    .map(|bend| (moved - self.positions[link - 1], link, bend)),
            };
            self.positions[link + 1] = self.follow(
                scene,
                (step, link),
                [moved, before, from],
                limit,
                &mut forward,
            )?;
            before = from;
        }
        let mut backward = Sweep {
            min_clearance: Real::INFINITY,
            ..Sweep::default()
        };
        before = self.positions[n];
        self.positions[n] = self.base;
        for link in (0..n).rev() {
            if link % 64 == 63 && stop(64) {
                return Err(Error::Interrupted { step });
            }
            let from = self.positions[link];
            let moved = self.positions[link + 1];
            // Seen from the tail, the link in front is link + 1 (none for the base's link);
            // a bend is the same angle whichever way the links are walked.
            let limit = match link + 1 < n {
                false => None,
                true => self
                    .bend_limit(link)
                    .map(|bend| (moved - self.positions[link + 2], link + 1, bend)),
            };
            self.positions[link] = self.follow(
                scene,
                (step, link),
                [moved, before, from],
                limit,
                &mut backward,
            )?;
            before = from;
        }
        backward.iterations += forward.iterations;
        backward.fallbacks += forward.fallbacks;
        Ok(backward)
    }

    /// One pass towards `target` (a forward and a backward sweep); returns the head's distance
    /// from the target afterwards. [`reach`](Self::reach) repeats this; call it directly to
    /// watch the passes. Errors as for `reach`, except that the arm is left as it was before
    /// this pass.
    ///
    /// ```
    /// # use hypersnake2d::{Chain, Point, Scene, Vector, kinematics::FixedBaseChain};
    /// let chain = Chain::straight(Point::new(2.0, 0.0), -Vector::x(), 2.0, 2).unwrap();
    /// let mut arm = FixedBaseChain::new(&chain).unwrap();
    /// let first = arm.pass(&Scene::default(), &Point::new(0.0, 1.5)).unwrap();
    /// let second = arm.pass(&Scene::default(), &Point::new(0.0, 1.5)).unwrap();
    /// assert!(second < first);
    /// ```
    pub fn pass(&mut self, scene: &Scene, target: &Point) -> Result<Real, Error> {
        self.pass_interruptible(scene, target, &mut |_| false)
    }

    /// [`pass`](Self::pass), asking `stop` at least every 64 link steps whether to stop (see
    /// [`simulate_interruptible`](crate::simulate_interruptible)); an interrupted pass is undone
    /// and fails with [`Error::Interrupted`].
    pub fn pass_interruptible(
        &mut self,
        scene: &Scene,
        target: &Point,
        stop: &mut dyn FnMut(usize) -> bool,
    ) -> Result<Real, Error> {
        let step = self.steps_taken + 1;
        self.check_target(scene, target, step)?;
        self.saved.clone_from(&self.positions);
        match self.sweeps(scene, target, step, stop) {
            Ok(_) => Ok((self.positions[0] - target).norm()),
            Err(error) => {
                std::mem::swap(&mut self.positions, &mut self.saved);
                Err(error)
            }
        }
    }

    /// Passes towards `target` until the head is within the tolerance, the passes stall (no
    /// joint moves by more than a thousandth of the tolerance) or the budget runs out; the
    /// report says which ([`ReachStatus`]) and how far the head is.
    ///
    /// Fails, leaving the arm as it was, when the target is not finite or lies inside an
    /// obstacle ([`Error::HeadInsideObstacle`]) or, with a body radius, closer to one than the
    /// radius ([`Error::HeadTooClose`]), the base lies inside one
    /// ([`Error::JointInsideObstacle`]), or a link step is infeasible or unconverged.
    pub fn reach(&mut self, scene: &Scene, target: &Point) -> Result<ReachReport, Error> {
        self.reach_interruptible(scene, target, &mut |_| false)
    }

    /// [`reach`](Self::reach), asking `stop` at least every 64 link steps whether to stop (see
    /// [`simulate_interruptible`](crate::simulate_interruptible)); an interrupted reach leaves
    /// the arm as it was before it and fails with [`Error::Interrupted`].
    ///
    /// ```
    /// # use hypersnake2d::{kinematics::FixedBaseChain, Chain, Error, Point, Scene, Vector};
    /// let chain = Chain::straight(Point::new(3.0, 0.0), -Vector::x(), 3.0, 3).unwrap();
    /// let mut arm = FixedBaseChain::new(&chain).unwrap();
    /// let before = arm.positions().to_vec();
    /// let err = arm.reach_interruptible(&Scene::default(), &Point::new(1.0, 2.0), &mut |_| true);
    /// assert!(matches!(err, Err(Error::Interrupted { step: 1 })));
    /// assert_eq!(arm.positions(), &before[..]);
    /// ```
    pub fn reach_interruptible(
        &mut self,
        scene: &Scene,
        target: &Point,
        stop: &mut dyn FnMut(usize) -> bool,
    ) -> Result<ReachReport, Error> {
        let step = self.steps_taken + 1;
        self.check_target(scene, target, step)?;
        let start = self.positions.clone();
        let mut report = ReachReport {
            status: ReachStatus::NotConverged,
            head_error: (self.positions[0] - target).norm(),
            passes: 0,
            min_clearance: Real::INFINITY,
            iterations: 0,
            fallbacks: 0,
        };
        let stall = 1e-3 * self.settings.tolerance;
        while report.head_error > self.settings.tolerance
            && report.passes < self.settings.max_passes
        {
            self.saved.clone_from(&self.positions);
            let sweep = match self.sweeps(scene, target, step, stop) {
                Ok(sweep) => sweep,
                Err(error) => {
                    self.positions = start;
                    return Err(error);
                }
            };
            report.passes += 1;
            report.iterations += sweep.iterations;
            report.fallbacks += sweep.fallbacks;
            report.min_clearance = sweep.min_clearance;
            report.head_error = (self.positions[0] - target).norm();
            let moved = self
                .positions
                .iter()
                .zip(&self.saved)
                .map(|(a, b)| (a - b).norm())
                .fold(0.0, Real::max);
            if moved <= stall {
                break;
            }
        }
        report.status = if report.head_error <= self.settings.tolerance {
            ReachStatus::Reached
        } else if (target - self.base).norm() > self.total_length() + self.settings.tolerance {
            ReachStatus::OutOfReach
        } else {
            ReachStatus::NotConverged
        };
        self.steps_taken = step;
        Ok(report)
    }
}
