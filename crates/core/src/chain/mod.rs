//! A chain of links and its step: the head moves, then every link follows the one in front.

use crate::error::Error;
use crate::link_step::{
    Clearance, LinkStepOutcome, LinkStepSettings, LinkStepSolver, LinkStepStatus,
};
use crate::math::{Point, Real, Vector, DIM};
use crate::scene::{NearCache, Scene};
use crate::tractrix::Follow;

mod guard;
mod link_rule;

pub(crate) use guard::Guard;
use guard::{shrinkable, GuardRecord};
pub(crate) use link_rule::{contact_count, LinkRule};

/// What one chain step did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepReport {
    /// Links that touch an obstacle after the step (whole body: the segment; paper's rule: the
    /// follower point).
    pub links_in_contact: u32,
    /// The smallest clearance of any link over the obstacles near it (infinity when no obstacle
    /// is near the body): in whole-body mode a segment's distance minus the body radius, with
    /// the paper's rule `g - 1` of a follower joint.
    #[cfg_attr(
        feature = "serde",
        serde(with = "crate::serde_impls::infinity_as_null")
    )]
    pub min_clearance: Real,
    /// Newton and bracketing iterations over all links.
    pub iterations: u32,
    /// Links solved by the clarabel fallback.
    pub fallbacks: u32,
    /// How many sub-steps the step was split into (1: not split) so that no link's motion
    /// in one sub-step could carry it through an obstacle; see [`Chain::with_max_substeps`].
    pub substeps: u32,
}

/// A body of `n` rigid links joining `n + 1` joints, head (joint 0) first.
///
/// ```
/// # use hypersnake2d::{Chain, Point, Scene, Vector};
/// let mut chain = Chain::straight(Point::origin(), -Vector::x(), 5.0, 30).unwrap();
/// let scene = Scene::default();
/// chain.step(&scene, &Point::new(0.05, 0.0)).unwrap();
/// assert_eq!(chain.positions().len(), 31);
/// assert!((chain.positions()[30].x - (-4.95)).abs() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct Chain {
    positions: Vec<Point>,
    next_positions: Vec<Point>,
    lengths: Vec<Real>,
    link_contacts: Vec<u8>,
    // Each link's broad-phase cache. Exact whatever the chain does (a cache answers only
    // queries inside the region it was filled for, from the scene it was filled from), so
    // nothing that moves the chain or changes its settings needs to reset it.
    near: Vec<NearCache>,
    solver: LinkStepSolver,
    follow: Follow,
    max_substeps: u32,
    // The shortest link, for the head-scale check of every step.
    shortest_length: Real,
    // Joint limits: cosines of the largest bend at each joint behind the first link (one value
    // for all joints, or one per joint); empty when there are none. `max_bend` keeps the angles
    // as given: the arccosine of a cosine need not give them back to the bit.
    bend_limits: Vec<Real>,
    max_bend: Vec<Real>,
    // The chain as it was before the step being made, for a split step to start again from
    // and for a failed one to return to.
    step_start: Vec<Point>,
    step_start_contacts: Vec<u8>,
    steps_taken: usize,
    // The tunnelling guard: what each link's flagged moves were at the levels of splitting
    // tried so far in this step (see `GuardRecord`), the steps begun (keying the records),
    // and the obstacles near a sweep.
    guard: Vec<GuardRecord>,
    steps_begun: u64,
    sweep_near: Vec<u32>,
}

/// The default bound on sub-steps per step.
const DEFAULT_MAX_SUBSTEPS: u32 = 1024;

/// What one unsplit (sub-)step found: its report, or that a link's motion may have carried it
/// through an obstacle in a way that splitting can shrink (the sub-step then stopped there).
enum Advance {
    Done(StepReport),
    Split,
}

fn check_point(field: &'static str, index: usize, point: &Point) -> Result<(), Error> {
    match point.coords.iter().find(|value| !value.is_finite()) {
        Some(value) => Err(Error::NonFinite {
            field,
            index,
            value: *value,
        }),
        None => Ok(()),
    }
}

impl Chain {
    /// A straight chain of `links` equal links from `head` along `direction` (any non-zero
    /// length), `total_length` long.
    pub fn straight(
        head: Point,
        direction: Vector,
        total_length: Real,
        links: usize,
    ) -> Result<Self, Error> {
        check_point("head", 0, &head)?;
        if links == 0 {
            return Err(Error::InvalidSize {
                field: "links",
                reason: String::from("a chain needs at least one link"),
            });
        }
        if !(total_length > 0.0 && total_length.is_finite()) {
            return Err(Error::InvalidLinkLength {
                link: 0,
                value: total_length,
            });
        }
        // Scaled by its largest component first: the norm of a tiny (1e-160) or huge (1e200)
        // direction would underflow or overflow, though its direction is plain.
        let largest = direction.amax();
        if !(largest > 0.0 && largest.is_finite()) {
            return Err(Error::InvalidSize {
                field: "direction",
                reason: format!("must be finite and non-zero, got largest component {largest}"),
            });
        }
        let unit = (direction / largest).normalize();
        let length = total_length / links as Real;
        let points = (0..=links)
            .map(|k| head + unit * (length * k as Real))
            .collect();
        Self::from_points_and_lengths(points, vec![length; links])
    }

    /// A chain through these joints, head first; each link's length is the distance between
    /// its joints, which must be positive.
    ///
    /// ```
    /// # use hypersnake2d::{Chain, Point};
    /// let chain = Chain::from_points(vec![Point::new(0.0, 0.0), Point::new(-1.0, 0.0), Point::new(-1.0, -2.0)]).unwrap();
    /// assert_eq!(chain.lengths(), &[1.0, 2.0]);
    /// assert!(Chain::from_points(vec![Point::origin(), Point::origin()]).is_err());
    /// ```
    pub fn from_points(points: Vec<Point>) -> Result<Self, Error> {
        for (index, point) in points.iter().enumerate() {
            check_point("chain points", index, point)?;
        }
        if points.len() < 2 {
            return Err(Error::InvalidSize {
                field: "chain points",
                reason: format!("a chain needs at least 2 points, got {}", points.len()),
            });
        }
        let lengths = points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
        Self::from_points_and_lengths(points, lengths)
    }

    /// A chain through these joints with these exact link lengths (for restoring a saved
    /// chain bit for bit: lengths recomputed from stepped joints differ in the last bits).
    /// Each length must be positive and within 1e-9 (relative) of its joints' distance, or
    /// within the rounding of their coordinates (a short link far from the origin).
    ///
    /// ```
    /// # use hypersnake2d::{Chain, Point};
    /// let points = vec![Point::new(0.0, 0.0), Point::new(-1.0, 0.0)];
    /// assert!(Chain::from_points_and_lengths(points.clone(), vec![1.0]).is_ok());
    /// assert!(Chain::from_points_and_lengths(points, vec![1.1]).is_err());
    /// ```
    pub fn from_points_and_lengths(points: Vec<Point>, lengths: Vec<Real>) -> Result<Self, Error> {
        for (index, point) in points.iter().enumerate() {
            check_point("chain points", index, point)?;
        }
        if points.len() < 2 || points.len() != lengths.len() + 1 {
            return Err(Error::InvalidSize {
                field: "chain points",
                reason: format!(
                    "need at least 2 points and one more point than lengths, got {} points and {} lengths",
                    points.len(),
                    lengths.len()
                ),
            });
        }
        for (link, &value) in lengths.iter().enumerate() {
            let (a, b) = (points[link], points[link + 1]);
            let distance = (b - a).norm();
            // Each coordinate is rounded to half an ulp of its magnitude: far from the origin
            // that is more than 1e-9 of a short link (0.15 at 1e7: 1.9e-9 / 0.15).
            // Beyond 1e12 lengths from the origin (as for a head, `HeadOutOfScale`) the
            // rounding swamps the length: no such link can be kept.
            let magnitude = a.coords.amax().max(b.coords.amax());
            let rounding = 4.0 * Real::EPSILON * magnitude;
            if !(value > 0.0
                && value.is_finite()
                && magnitude <= 1e12 * value
                && (distance - value).abs() <= 1e-9 * value + rounding)
            {
                return Err(Error::InvalidLinkLength { link, value });
            }
        }
        let shortest_length = lengths.iter().copied().fold(Real::INFINITY, Real::min);
        Ok(Self {
            next_positions: points.clone(),
            step_start: points.clone(),
            link_contacts: vec![0; lengths.len()],
            near: vec![NearCache::default(); lengths.len()],
            step_start_contacts: vec![0; lengths.len()],
            // Filled at the first flagged move: a body that never meets a thin obstacle (a long
            // one in free space) does not pay for it.
            guard: Vec::new(),
            steps_begun: 0,
            sweep_near: Vec::with_capacity(16),
            positions: points,
            lengths,
            solver: LinkStepSolver::new(LinkStepSettings::default())?,
            follow: Follow::default(),
            max_substeps: DEFAULT_MAX_SUBSTEPS,
            shortest_length,
            bend_limits: Vec::new(),
            max_bend: Vec::new(),
            steps_taken: 0,
        })
    }

    /// The same chain, solving its link steps with these settings.
    pub fn with_settings(mut self, settings: LinkStepSettings) -> Result<Self, Error> {
        self.solver = LinkStepSolver::new(settings)?;
        Ok(self)
    }

    /// The link-step settings in force.
    pub fn settings(&self) -> &LinkStepSettings {
        self.solver.settings()
    }

    /// The same chain, moving its followers by this rule ([`Follow::Projection`], the paper's,
    /// by default).
    ///
    /// ```
    /// # use hypersnake2d::{Chain, Point, Scene, kinematics::Follow};
    /// // One link dragged 2 along +x in a single step: the exact tractrix lands on the
    /// // analytic curve (s - tanh s, sech s), the projection does not.
    /// let start = vec![Point::origin(), Point::new(0.0, 1.0)];
    /// let mut exact = Chain::from_points(start.clone()).unwrap().with_follow(Follow::ExactTractrix);
    /// let mut projected = Chain::from_points(start).unwrap();
    /// let head = Point::new(2.0, 0.0);
    /// exact.step(&Scene::default(), &head).unwrap();
    /// projected.step(&Scene::default(), &head).unwrap();
    /// let analytic = Point::new(2.0 - 2f64.tanh(), 1.0 / 2f64.cosh());
    /// assert!((exact.positions()[1] - analytic).norm() < 1e-12);
    /// assert!((projected.positions()[1] - analytic).norm() > 0.1);
    /// ```
    pub fn with_follow(mut self, follow: Follow) -> Self {
        self.follow = follow;
        self
    }

    /// How the followers move (see [`Follow`]).
    pub fn follow(&self) -> Follow {
        self.follow
    }

    /// The same chain with at most `max_substeps` sub-steps per step (at least 1; 1 turns
    /// splitting off). Default 1024.
    ///
    /// Between two states every point of a link moves on a straight line. A step in which
    /// that motion of some link (with the paper's rule, of some joint) may reach deeper into
    /// an obstacle than half the obstacle's inradius (its half-thickness; plus half the body
    /// radius in whole-body mode) is made again as 2, 4, 8, ... sub-steps, the head moving
    /// along the straight line between its two positions, until no link's motion reaches that
    /// deep, or the bound on sub-steps is reached: no link passes through an obstacle between
    /// two states. Each link is judged by its own motion and the obstacles near it: one that
    /// moves less than an obstacle's inradius (plus the radius) cannot reach half-way into it;
    /// one that moves further is checked by a certified bound on the depth of its swept
    /// motion. A flagged move that does not shrink as the step is split (not by a quarter over
    /// two doublings) is the link step's answer jumping to another exit, which a finer head
    /// path makes as well: it splits the step no further. [`StepReport::substeps`] says how
    /// many sub-steps were made.
    ///
    /// ```
    /// # use hypersnake2d::{Chain, Point, Scene, Superquadric, Vector};
    /// // A wall 0.1 thick between the head and its follower; the head passes it in one step.
    /// let wall = Superquadric::superellipse(Point::new(0.5, -0.5), 0.0, [0.05, 1.0], 0.2).unwrap();
    /// let scene = Scene::new(vec![wall]);
    /// let mut chain = Chain::from_points(vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)]).unwrap();
    /// let report = chain.step(&scene, &Point::new(0.0, -2.2)).unwrap();
    /// assert!(report.substeps > 1);
    /// assert_eq!(Chain::from_points(vec![Point::origin(), Point::new(1.0, 0.0)]).unwrap()
    ///     .with_max_substeps(1).unwrap().max_substeps(), 1);
    /// ```
    pub fn with_max_substeps(mut self, max_substeps: u32) -> Result<Self, Error> {
        if max_substeps < 1 {
            return Err(Error::InvalidSetting {
                field: "max_substeps",
                value: max_substeps as Real,
                expected: "at least 1",
            });
        }
        self.max_substeps = max_substeps;
        Ok(self)
    }

    /// The same chain with joint limits: the largest bend (radians, in `[0, pi]`) between
    /// consecutive links, one value for every joint or one per joint between two links
    /// (`links - 1` values: joint 1 between links 1 and 2, ...); an empty slice removes them.
    ///
    /// Each link step then finds the direction nearest its free one that satisfies the
    /// obstacles and the limit together; where clear directions exist but none within the
    /// limit, the step fails with [`Error::BendLimitInfeasible`] naming the step and joint.
    ///
    /// ```
    /// # use hypersnake2d::{Chain, Point, Scene, Vector};
    /// let mut chain = Chain::straight(Point::origin(), -Vector::x(), 2.0, 10)
    ///     .unwrap()
    ///     .with_max_bend(&[0.2])
    ///     .unwrap();
    /// // A sharp turn of the head: every joint bends by at most 0.2 rad.
    /// for k in 1..=20 {
    ///     chain.step(&Scene::default(), &Point::new(0.0, 0.05 * k as f64)).unwrap();
    /// }
    /// let p = chain.positions();
    /// for j in 1..10 {
    ///     let (front, back) = (p[j - 1] - p[j], p[j] - p[j + 1]);
    ///     assert!(front.angle(&back) <= 0.2 + 1e-9);
    /// }
    /// ```
    pub fn with_max_bend(mut self, max_bend: &[Real]) -> Result<Self, Error> {
        let joints = self.lengths.len().saturating_sub(1);
        if max_bend.len() > 1 && max_bend.len() != joints {
            return Err(Error::InvalidSize {
                field: "max_bend",
                reason: format!(
                    "has {} values; give one, or one per joint between two links ({joints})",
                    max_bend.len()
                ),
            });
        }
        for (index, value) in max_bend.iter().enumerate() {
            if !(0.0..=std::f64::consts::PI).contains(value) {
                return Err(Error::InvalidSetting {
                    field: if index == 0 {
                        "max_bend"
                    } else {
                        "max_bend[i]"
                    },
                    value: *value,
                    expected: "an angle in [0, pi] (radians)",
                });
            }
        }
        self.bend_limits = max_bend.iter().map(|angle| angle.cos()).collect();
        self.max_bend = max_bend.to_vec();
        Ok(self)
    }

    /// The joint limits as given to [`Chain::with_max_bend`] (radians; empty: none).
    pub fn max_bend(&self) -> Vec<Real> {
        self.max_bend.clone()
    }

    /// The bound on sub-steps per step (see [`Chain::with_max_substeps`]).
    pub fn max_substeps(&self) -> u32 {
        self.max_substeps
    }

    /// The joints, head first.
    pub fn positions(&self) -> &[Point] {
        &self.positions
    }

    /// The link lengths, from the head.
    pub fn lengths(&self) -> &[Real] {
        &self.lengths
    }

    /// The number of links.
    pub fn links(&self) -> usize {
        self.lengths.len()
    }

    /// Steps taken since the chain was made.
    pub fn steps_taken(&self) -> usize {
        self.steps_taken
    }

    /// For the last step, the number of obstacles touching each link's follower point.
    pub fn link_contacts(&self) -> &[u8] {
        &self.link_contacts
    }

    /// Fails with [`Error::JointInsideObstacle`] if any joint lies inside an obstacle, and in
    /// whole-body mode with [`Error::LinkTooClose`] if a link passes closer to an obstacle than
    /// the body radius; both with the link step's tolerances (a joint within 1e-12 of gauge 1
    /// is on the surface; a link may end `2e-7 r + 2e-9 l` inside the radius), so that every
    /// state a run produces passes.
    pub fn check_clear(&self, scene: &Scene) -> Result<(), Error> {
        for (joint, point) in self.positions.iter().enumerate() {
            if let Some((obstacle, gauge)) = scene.deepest_containing(point) {
                return Err(Error::JointInsideObstacle {
                    joint,
                    obstacle,
                    gauge,
                });
            }
        }
        let settings = self.solver.settings();
        if settings.clearance == Clearance::Body {
            let radius = settings.body_radius;
            for (link, ends) in self.positions.windows(2).enumerate() {
                let length = self.lengths[link];
                if let Some((obstacle, distance)) =
                    scene.link_too_close(&ends[0], &ends[1], length, radius)
                {
                    return Err(Error::LinkTooClose {
                        link,
                        obstacle,
                        distance,
                        radius,
                    });
                }
            }
        }
        Ok(())
    }

    /// Moves the head to `head`, then solves every link in order from the head.
    ///
    /// On error the chain is left as it was before the step.
    pub fn step(&mut self, scene: &Scene, head: &Point) -> Result<StepReport, Error> {
        self.step_interruptible(scene, head, &mut |_| false)
    }

    /// [`step`](Self::step), asking `stop` at least every 64 link steps (and before each
    /// sub-step) whether to stop, with the link steps done since it was last asked; when it
    /// returns true the step is undone and fails with [`Error::Interrupted`]. See
    /// [`simulate_interruptible`](crate::simulate_interruptible).
    pub fn step_interruptible(
        &mut self,
        scene: &Scene,
        head: &Point,
        stop: &mut dyn FnMut(usize) -> bool,
    ) -> Result<StepReport, Error> {
        let step = self.steps_taken + 1;
        self.check_head(scene, head, &self.positions[0], step)?;
        self.step_start.copy_from_slice(&self.positions);
        self.step_start_contacts
            .copy_from_slice(&self.link_contacts);
        self.steps_begun += 1;
        let start_head = self.positions[0];
        let mut pieces = 1u32;
        let max_pieces = self.max_substeps;
        loop {
            let mut report = StepReport {
                min_clearance: Real::INFINITY,
                substeps: pieces,
                ..StepReport::default()
            };
            let mut split = false;
            for piece in 1..=pieces {
                let fraction = piece as Real / pieces as Real;
                let target = if piece == pieces {
                    *head
                } else {
                    start_head + (head - start_head) * fraction
                };
                if piece < pieces {
                    if let Some((obstacle, _)) = scene.deepest_containing(&target) {
                        // The straight line between the two head positions enters an
                        // obstacle: no sub-steps can follow it, and the whole step would
                        // carry the body through it.
                        self.restore_step_start();
                        return Err(Error::HeadMoveCrossesObstacle {
                            step,
                            obstacle,
                            jump: (head - start_head).norm(),
                        });
                    }
                }
                if stop(1 + self.lengths.len() % 64) {
                    self.restore_step_start();
                    return Err(Error::Interrupted { step });
                }
                let guarded = pieces < max_pieces;
                match self.advance(scene, &target, step, pieces, guarded, stop) {
                    Ok(Advance::Done(done)) => {
                        // Contacts and clearance describe the state after the step: the last
                        // sub-step's.
                        report.links_in_contact = done.links_in_contact;
                        report.min_clearance = done.min_clearance;
                        report.iterations += done.iterations;
                        report.fallbacks += done.fallbacks;
                    }
                    Ok(Advance::Split) => {
                        split = true;
                        break;
                    }
                    Err(error) => {
                        self.restore_step_start();
                        return Err(error);
                    }
                }
            }
            if !split {
                self.steps_taken = step;
                return Ok(report);
            }
            self.restore_step_start();
            pieces = (2 * pieces).min(max_pieces);
        }
    }

    /// The checks of a head position before step `step` moves the head there from
    /// `previous` (the head's position before the step).
    pub(crate) fn check_head(
        &self,
        scene: &Scene,
        head: &Point,
        previous: &Point,
        step: usize,
    ) -> Result<(), Error> {
        check_point("head path", step, head)?;
        // Beyond this, a + l u rounds l away: the chain would silently lose its link lengths;
        // and a jump this long would overflow the distances of the link steps.
        let shortest = self.shortest_length;
        let coordinate = head.coords.amax().max((head - previous).amax());
        if coordinate > 1e12 * shortest {
            return Err(Error::HeadOutOfScale {
                step,
                coordinate,
                length: shortest,
            });
        }
        check_head_clear(scene, self.solver.settings(), head, step)?;
        Ok(())
    }

    /// How a link of this chain is stepped (see [`LinkRule`]).
    pub(crate) fn link_rule(&self) -> LinkRule<'_> {
        LinkRule {
            lengths: &self.lengths,
            follow: self.follow,
            bend_limits: &self.bend_limits,
            max_bend: &self.max_bend,
        }
    }

    /// The link-step solver (its settings, and scratch storage to clone).
    pub(crate) fn solver(&self) -> &LinkStepSolver {
        &self.solver
    }

    /// The links' broad-phase caches, taken out for a wavefront to use (and
    /// [`put_near_caches`](Self::put_near_caches) back): exact whoever uses them.
    pub(crate) fn take_near_caches(&mut self) -> Vec<NearCache> {
        std::mem::take(&mut self.near)
    }

    /// See [`take_near_caches`](Self::take_near_caches).
    pub(crate) fn put_near_caches(&mut self, near: Vec<NearCache>) {
        debug_assert_eq!(near.len(), self.lengths.len());
        self.near = near;
    }

    /// Sets the chain to the state a run left after `steps` more steps: its joints (flat,
    /// `DIM` coordinates each) and, when given, the contacts of its last step.
    pub(crate) fn set_state(&mut self, joints: &[Real], contacts: Option<&[u8]>, steps: usize) {
        for (point, coordinates) in self.positions.iter_mut().zip(joints.chunks_exact(DIM)) {
            *point = Point::from_slice(coordinates);
        }
        if let Some(contacts) = contacts {
            self.link_contacts.copy_from_slice(contacts);
        }
        self.steps_taken += steps;
    }

    fn restore_step_start(&mut self) {
        self.positions.copy_from_slice(&self.step_start);
        self.link_contacts
            .copy_from_slice(&self.step_start_contacts);
    }

    /// One unsplit (sub-)step to `head` (one of `pieces` in its step), committed when done; on
    /// error the chain is as it was. `guarded`: a link whose motion may have carried it
    /// through an obstacle, by a move that splitting can shrink, stops the sub-step
    /// ([`Advance::Split`]).
    // The head was checked by `step` (a sub-step's head lies on the straight line between two
    // checked head positions, and is checked there).
    fn advance(
        &mut self,
        scene: &Scene,
        head: &Point,
        step: usize,
        pieces: u32,
        guarded: bool,
        stop: &mut dyn FnMut(usize) -> bool,
    ) -> Result<Advance, Error> {
        let mut report = StepReport {
            min_clearance: Real::INFINITY,
            substeps: 1,
            ..StepReport::default()
        };
        let rule = LinkRule {
            lengths: &self.lengths,
            follow: self.follow,
            bend_limits: &self.bend_limits,
            max_bend: &self.max_bend,
        };
        let guard = Guard::new(scene, self.solver.settings(), guarded);
        let mut anchor_moved_squared = (head - self.positions[0]).norm_squared();
        self.next_positions[0] = *head;
        // The anchor is the last link's answer: kept in registers rather than read back.
        let mut anchor = *head;
        for link in 0..rule.lengths.len() {
            // `step` undoes a failed advance, an interrupted one too.
            if link % 64 == 63 && stop(64) {
                return Err(Error::Interrupted { step });
            }
            let front_old = self.positions[link];
            let old_position = self.positions[link + 1];
            // Read only with a joint limit.
            let anchor_front = &self.next_positions[link.saturating_sub(1)];
            let outcome = rule.solve(
                &mut self.solver,
                &mut self.near[link],
                report.min_clearance,
                scene,
                link,
                &front_old,
                &old_position,
                &anchor,
                anchor_front,
            );
            match outcome.status {
                LinkStepStatus::Infeasible | LinkStepStatus::Unconverged => {
                    // The joints read back, not kept alive in registers for this cold path.
                    return Err(rule.failure(
                        &mut self.solver,
                        scene,
                        step,
                        link,
                        &self.positions[link],
                        &self.positions[link + 1],
                        &self.next_positions[link],
                        &self.next_positions[link.saturating_sub(1)],
                        outcome.status,
                    ));
                }
                LinkStepStatus::Fallback => report.fallbacks += 1,
                LinkStepStatus::Free | LinkStepStatus::Contact => {}
            }
            self.next_positions[link + 1] = outcome.position;
            let moved_squared = (outcome.position - old_position).norm_squared();
            if guard.may_matter(anchor_moved_squared, moved_squared) {
                if let Some(moved) = guard.certify(
                    scene,
                    [front_old, old_position],
                    [anchor, outcome.position],
                    &self.near[link],
                    &mut self.sweep_near,
                ) {
                    if self.guard.is_empty() {
                        self.guard = vec![GuardRecord::default(); rule.lengths.len()];
                    }
                    if shrinkable(&mut self.guard[link], self.steps_begun, pieces, moved) {
                        return Ok(Advance::Split);
                    }
                }
            }
            anchor_moved_squared = moved_squared;
            anchor = outcome.position;
            self.link_contacts[link] = contact_count(&outcome);
            report.add_link(&outcome);
        }
        self.solver.set_clearance_cutoff(Real::INFINITY);
        std::mem::swap(&mut self.positions, &mut self.next_positions);
        Ok(Advance::Done(report))
    }
}

impl StepReport {
    /// Takes one link's outcome into the report of its (sub-)step (but for the fallbacks,
    /// which the caller counts as it reads the status).
    #[inline]
    pub(crate) fn add_link(&mut self, outcome: &LinkStepOutcome) {
        if !outcome.contacts.is_empty() {
            self.links_in_contact += 1;
        }
        self.min_clearance = self.min_clearance.min(outcome.clearance);
        self.iterations += outcome.iterations;
    }
}

/// A head position (or a fixed-base arm's target, where the head goes) is outside every
/// obstacle and, with a body radius, at least that far from each: the first link could not keep
/// clear of a head nearer than that.
pub(crate) fn check_head_clear(
    scene: &Scene,
    settings: &LinkStepSettings,
    head: &Point,
    step: usize,
) -> Result<(), Error> {
    if let Some((obstacle, gauge)) = scene.deepest_containing(head) {
        return Err(Error::HeadInsideObstacle {
            step,
            obstacle,
            gauge,
        });
    }
    if settings.clearance == Clearance::Body && settings.body_radius > 0.0 {
        let radius = settings.body_radius;
        if let Some((obstacle, distance)) = scene.segment_within(head, head, radius) {
            return Err(Error::HeadTooClose {
                step,
                obstacle,
                distance,
                radius,
            });
        }
    }
    Ok(())
}
