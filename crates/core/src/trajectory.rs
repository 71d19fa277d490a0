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
/// let mut chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 2).unwrap();
/// let path = [Point::new(0.1, 0.0), Point::new(0.2, 0.0)];
/// let trajectory = simulate(&Scene::default(), &mut chain, &path).unwrap();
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
    pub fn starting_from(chain: &Chain, steps: usize) -> Self {
        let joints = chain.links() + 1;
        let mut positions = Vec::with_capacity((steps + 1) * joints * DIM);
        for point in chain.positions() {
            positions.extend_from_slice(point.coords.as_slice());
        }
        Self {
            links: chain.links(),
            positions,
            reports: Vec::with_capacity(steps),
            link_contacts: Vec::with_capacity(steps * chain.links()),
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

    /// A trajectory of parts that fit together (the `serde` feature's reader checks them).
    #[cfg(feature = "serde")]
    pub(crate) fn from_parts(
        links: usize,
        positions: Vec<Real>,
        reports: Vec<StepReport>,
        link_contacts: Vec<u8>,
    ) -> Self {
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

/// Runs a whole head path: `path[k]` is the head's position after step `k + 1`.
///
/// Fails if the path is empty, if a joint of the initial chain is inside an obstacle, or at
/// the first step that cannot be made; the error hands back every step completed before it.
// The error carries the completed trajectory on purpose: a failed run keeps its work.
#[allow(clippy::result_large_err)]
pub fn simulate(
    scene: &Scene,
    chain: &mut Chain,
    path: &[Point],
) -> Result<Trajectory, SimulationError> {
    let mut trajectory = Trajectory::starting_from(chain, path.len());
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
    for head in path {
        match chain.step(scene, head) {
            Ok(report) => trajectory.record(chain, report),
            Err(error) => return Err(fail(error, trajectory)),
        }
    }
    Ok(trajectory)
}
