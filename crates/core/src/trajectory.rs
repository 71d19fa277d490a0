//! A whole head path: every joint at every step, plus what each step did.

use crate::chain::{Chain, StepReport};
use crate::error::{Error, SimulationError};
use crate::math::{Point, Real, DIM};
use crate::scene::Scene;

/// Every joint position at every step, stored flat so that it crosses to numpy without a copy.
///
/// `positions()` is row-major `(steps + 1) x (links + 1) x DIM`: step 0 is the chain before the
/// first head move.
///
/// ```
/// # use hypersnake2d::{simulate, Chain, Point, Scene, Vector};
/// let chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 2).unwrap();
/// let path = [Point::new(0.1, 0.0), Point::new(0.2, 0.0)];
/// let trajectory = simulate(&Scene::default(), &chain, &path).unwrap();
/// assert_eq!(trajectory.steps(), 2);
/// assert_eq!(trajectory.positions().len(), 3 * 3 * 2);
/// assert_eq!(trajectory.joint(2, 0), path[1]);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    links: usize,
    positions: Vec<Real>,
    reports: Vec<StepReport>,
    link_contacts: Vec<u8>,
}

impl Trajectory {
    /// A trajectory holding only the chain's present configuration, with room for `steps`.
    ///
    /// Fails with [`Error::TooLarge`] (naming `field`, the argument whose length asked for
    /// it) when that room cannot be allocated: the sizes are checked, and the memory
    /// reserved, before anything is stored, so that a path too long for the chain is an error
    /// and not an aborted process.
    ///
    /// ```
    /// # use hypersnake2d::{Chain, Error, Point, Trajectory, Vector};
    /// let chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 1000).unwrap();
    /// let err = Trajectory::starting_from(&chain, usize::MAX / 4, "head path").unwrap_err();
    /// assert!(matches!(err, Error::TooLarge { field: "head path", .. }));
    /// assert_eq!(Trajectory::starting_from(&chain, 10, "head path").unwrap().steps(), 0);
    /// ```
    pub fn starting_from(chain: &Chain, steps: usize, field: &'static str) -> Result<Self, Error> {
        let joints = chain.links() + 1;
        let rows = steps.saturating_add(1);
        let too_large = || {
            let values = rows as f64 * joints as f64 * DIM as f64;
            let bytes = values * std::mem::size_of::<Real>() as f64
                + steps as f64 * (std::mem::size_of::<StepReport>() + chain.links()) as f64;
            Error::TooLarge {
                field,
                bytes,
                detail: format!(
                    "{rows} x {joints} x {DIM} positions for {steps} steps of {} links",
                    chain.links()
                ),
            }
        };
        let values = rows
            .checked_mul(joints)
            .and_then(|n| n.checked_mul(DIM))
            .ok_or_else(too_large)?;
        let contacts = steps.checked_mul(chain.links()).ok_or_else(too_large)?;
        let mut positions = Vec::new();
        let mut reports = Vec::new();
        let mut link_contacts = Vec::new();
        positions
            .try_reserve_exact(values)
            .and_then(|()| reports.try_reserve_exact(steps))
            .and_then(|()| link_contacts.try_reserve_exact(contacts))
            .map_err(|_| too_large())?;
        for point in chain.positions() {
            positions.extend_from_slice(point.coords.as_slice());
        }
        Ok(Self {
            links: chain.links(),
            positions,
            reports,
            link_contacts,
        })
    }

    /// A trajectory holding only the chain's present configuration (the `completed` part of a
    /// run that could not start).
    pub(crate) fn start_only(chain: &Chain) -> Self {
        Self {
            links: chain.links(),
            positions: chain
                .positions()
                .iter()
                .flat_map(|point| point.coords.iter().copied())
                .collect(),
            reports: Vec::new(),
            link_contacts: Vec::new(),
        }
    }

    /// Appends the chain's configuration after a step and that step's report.
    pub fn record(&mut self, chain: &Chain, report: StepReport) {
        for point in chain.positions() {
            self.positions.extend_from_slice(point.coords.as_slice());
        }
        self.link_contacts.extend_from_slice(chain.link_contacts());
        self.reports.push(report);
    }

    /// Steps recorded (rows of `positions()` minus one).
    pub fn steps(&self) -> usize {
        self.reports.len()
    }

    /// Links of the chain.
    pub fn links(&self) -> usize {
        self.links
    }

    /// All positions, row-major `(steps + 1) x (links + 1) x DIM`.
    pub fn positions(&self) -> &[Real] {
        &self.positions
    }

    /// Joint `joint` (0 = head) after step `step` (0 = the start).
    pub fn joint(&self, step: usize, joint: usize) -> Point {
        let offset = (step * (self.links + 1) + joint) * DIM;
        Point::from_slice(&self.positions[offset..offset + DIM])
    }

    /// The report of each step (`reports()[k]` is for step `k + 1`).
    pub fn reports(&self) -> &[StepReport] {
        &self.reports
    }

    /// Obstacles touching each link's follower, row-major `steps x links`.
    pub fn link_contacts(&self) -> &[u8] {
        &self.link_contacts
    }

    /// The largest relative link-length error `|len - l| / l` over every link and step.
    pub fn max_link_length_error(&self, lengths: &[Real]) -> Real {
        let mut worst: Real = 0.0;
        for step in 0..=self.steps() {
            for (link, &length) in lengths.iter().enumerate() {
                let actual = (self.joint(step, link + 1) - self.joint(step, link)).norm();
                worst = worst.max((actual - length).abs() / length);
            }
        }
        worst
    }

    /// A trajectory from its flat parts, as [`into_parts`](Self::into_parts) gives them (they
    /// must fit together: the `serde` feature's reader checks them first).
    pub(crate) fn from_parts(
        links: usize,
        positions: Vec<Real>,
        reports: Vec<StepReport>,
        link_contacts: Vec<u8>,
    ) -> Self {
        debug_assert_eq!(positions.len(), (reports.len() + 1) * (links + 1) * DIM);
        debug_assert_eq!(link_contacts.len(), reports.len() * links);
        Self {
            links,
            positions,
            reports,
            link_contacts,
        }
    }

    /// Splits into the flat positions, the reports and the contact counts.
    pub fn into_parts(self) -> (Vec<Real>, Vec<StepReport>, Vec<u8>) {
        (self.positions, self.reports, self.link_contacts)
    }
}

/// Runs a whole head path from `chain`'s configuration and leaves `chain` as it is: `path[k]`
/// is the head's position after step `k + 1`, and the trajectory holds every step (its last row
/// is where the body ends). The Python package's `simulate` means the same;
/// [`Chain::step_along`] makes the same steps on the chain itself.
///
/// Fails if the path is empty, if a joint of the initial chain is inside an obstacle, if the
/// trajectory is too large to allocate ([`Error::TooLarge`]), or at the first step that cannot
/// be made; the error hands back every step completed before it. Its step counts from 1 for
/// `path[0]` whatever steps the chain took before (a head-path point's index is its step minus
/// one, and `completed.steps()` is the step minus one).
///
/// ```
/// # use hypersnake2d::{simulate, Chain, Point, Scene, Vector};
/// let chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 2).unwrap();
/// let path = [Point::new(0.1, 0.0), Point::new(0.2, 0.0)];
/// let trajectory = simulate(&Scene::default(), &chain, &path).unwrap();
/// assert_eq!(trajectory.joint(2, 0), path[1]);
/// // The chain itself has not moved.
/// assert_eq!(chain.positions()[0], Point::origin());
/// assert_eq!(chain.steps_taken(), 0);
/// ```
// The error carries the completed trajectory on purpose: a failed run keeps its work.
#[allow(clippy::result_large_err)]
pub fn simulate(
    scene: &Scene,
    chain: &Chain,
    path: &[Point],
) -> Result<Trajectory, SimulationError> {
    chain.clone().step_along(scene, path)
}

/// [`simulate`], asking `stop` between pieces of work whether to stop: it is called at least
/// every 64 link steps with the link steps done since its last call (so that it can decide
/// from the work done, or from a clock, how often to look further: a signal, a flag, a
/// deadline). When it returns true the run ends with [`Error::Interrupted`] and the steps
/// completed before the one under way. `chain` is left as it is, as by [`simulate`];
/// [`Chain::step_along_interruptible`] steps the chain itself.
///
/// ```
/// # use hypersnake2d::{simulate_interruptible, Chain, Error, Point, Scene, Vector};
/// let chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 4).unwrap();
/// let path: Vec<Point> = (1..=100).map(|k| Point::new(0.01 * k as f64, 0.0)).collect();
/// let mut work = 0;
/// let stop = &mut |done: usize| { work += done; work > 40 };
/// let failure = simulate_interruptible(&Scene::default(), &chain, &path, stop).unwrap_err();
/// assert!(matches!(failure.error, Error::Interrupted { .. }));
/// assert_eq!(failure.error.step(), Some(failure.completed.steps() + 1));
/// assert_eq!(chain.steps_taken(), 0);
/// ```
#[allow(clippy::result_large_err)]
pub fn simulate_interruptible(
    scene: &Scene,
    chain: &Chain,
    path: &[Point],
    stop: &mut dyn FnMut(usize) -> bool,
) -> Result<Trajectory, SimulationError> {
    chain.clone().step_along_interruptible(scene, path, stop)
}

impl Chain {
    /// Steps the chain along a whole head path, as [`simulate`] runs it, and leaves it where
    /// the last completed step put it (after an error too): to go on from there, with its
    /// settings, limits and caches. The trajectory and the errors are [`simulate`]'s.
    ///
    /// ```
    /// # use hypersnake2d::{Chain, Point, Scene, Vector};
    /// let mut chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 2).unwrap();
    /// let trajectory = chain.step_along(&Scene::default(), &[Point::new(0.1, 0.0)]).unwrap();
    /// assert_eq!(chain.positions()[0], Point::new(0.1, 0.0));
    /// assert_eq!(chain.steps_taken(), trajectory.steps());
    /// ```
    // The error carries the completed trajectory on purpose: a failed run keeps its work.
    #[allow(clippy::result_large_err)]
    pub fn step_along(
        &mut self,
        scene: &Scene,
        path: &[Point],
    ) -> Result<Trajectory, SimulationError> {
        self.step_along_interruptible(scene, path, &mut |_| false)
    }

    /// [`Chain::step_along`], asking `stop` as [`simulate_interruptible`] does; when it says
    /// to stop, the step under way is undone and the chain is left after the steps completed.
    ///
    /// ```
    /// # use hypersnake2d::{Chain, Error, Point, Scene, Vector};
    /// let mut chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 4).unwrap();
    /// let path: Vec<Point> = (1..=100).map(|k| Point::new(0.01 * k as f64, 0.0)).collect();
    /// let mut work = 0;
    /// let stop = &mut |done: usize| { work += done; work > 40 };
    /// let failure = chain.step_along_interruptible(&Scene::default(), &path, stop).unwrap_err();
    /// assert!(matches!(failure.error, Error::Interrupted { .. }));
    /// assert_eq!(chain.steps_taken(), failure.completed.steps());
    /// ```
    #[allow(clippy::result_large_err)]
    pub fn step_along_interruptible(
        &mut self,
        scene: &Scene,
        path: &[Point],
        stop: &mut dyn FnMut(usize) -> bool,
    ) -> Result<Trajectory, SimulationError> {
        let trajectory = begin(scene, self, path)?;
        follow_path(scene, self, path, 0, stop, trajectory)
    }

    /// The next piece of a run under way: the chain, which has followed the run's first `done`
    /// head positions, follows `path` (the run's head positions `done..done + path.len()`),
    /// asking `stop` as [`simulate_interruptible`] does. A long path run piece by piece this
    /// way (to look in between: a progress bar, a callback) gives the pieces of one run's
    /// trajectory, bit for bit, and the same failure. The chain is not checked again before
    /// the piece (its state is the run's own, kept clear by the steps to their tolerance, which
    /// a fresh initial chain's check does not grant); a failure's step counts from the run's
    /// first step (`done + 1` for `path[0]`), and `completed` holds the piece's steps before
    /// it. An empty `path` is an empty piece.
    ///
    /// ```
    /// # use hypersnake2d::{simulate, Chain, Obstacle, Point, Scene, Vector};
    /// let scene = Scene::new(vec![Obstacle::ball(Point::new(1.0, 0.3), 0.25).unwrap()]);
    /// let path: Vec<Point> = (1..=40).map(|k| Point::new(0.05 * k as f64, 0.0)).collect();
    /// let start = Chain::straight(Point::origin(), -Vector::x(), 1.0, 8).unwrap();
    /// let whole = simulate(&scene, &start, &path).unwrap();
    /// let mut chain = start.clone();
    /// let first = chain.step_along(&scene, &path[..15]).unwrap();
    /// let rest = chain.continue_along(&scene, &path[15..], 15, &mut |_| false).unwrap();
    /// let joined = [first.positions(), &rest.positions()[9 * 2..]].concat();
    /// assert_eq!(joined, whole.positions());
    /// ```
    #[allow(clippy::result_large_err)]
    pub fn continue_along(
        &mut self,
        scene: &Scene,
        path: &[Point],
        done: usize,
        stop: &mut dyn FnMut(usize) -> bool,
    ) -> Result<Trajectory, SimulationError> {
        match Trajectory::starting_from(self, path.len(), "head path") {
            Ok(trajectory) => follow_path(scene, self, path, done, stop, trajectory),
            Err(error) => Err(SimulationError {
                error,
                completed: Trajectory::start_only(self),
            }),
        }
    }
}

/// What every run checks before its first step (a path to follow, a chain clear of the
/// obstacles): the trajectory of the chain as it is, with room for the path.
#[allow(clippy::result_large_err)]
pub(crate) fn begin(
    scene: &Scene,
    chain: &Chain,
    path: &[Point],
) -> Result<Trajectory, SimulationError> {
    let trajectory = match Trajectory::starting_from(chain, path.len(), "head path") {
        Ok(trajectory) => trajectory,
        Err(error) => {
            return Err(SimulationError {
                error,
                completed: Trajectory::start_only(chain),
            })
        }
    };
    let fail = |error, trajectory| SimulationError {
        error,
        completed: trajectory,
    };
    if path.is_empty() {
        let error = Error::InvalidSize {
            field: "head path",
            reason: String::from("is empty; give at least one head position"),
        };
        return Err(fail(error, trajectory));
    }
    if let Err(error) = chain.check_clear(scene) {
        return Err(fail(error, trajectory));
    }
    Ok(trajectory)
}

/// The steps of a run along `path`, recorded into `trajectory`; `done` head positions of the
/// run came before `path[0]`.
#[allow(clippy::result_large_err)]
pub(crate) fn follow_path(
    scene: &Scene,
    chain: &mut Chain,
    path: &[Point],
    done: usize,
    stop: &mut dyn FnMut(usize) -> bool,
    mut trajectory: Trajectory,
) -> Result<Trajectory, SimulationError> {
    for (index, head) in path.iter().enumerate() {
        match chain.step_interruptible(scene, head, stop) {
            Ok(report) => trajectory.record(chain, report),
            Err(error) => {
                return Err(SimulationError {
                    error: error.at_step(done.saturating_add(index + 1)),
                    completed: trajectory,
                })
            }
        }
    }
    Ok(trajectory)
}
