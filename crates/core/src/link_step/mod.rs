//! One link step: the follower point of a link, solved from the point in front of it.
//!
//! With `a` the anchor (the point in front, already moved), `q` the follower's old position and
//! `l` the link length, the step solves (paper eq. 6)
//!
//! ```text
//! minimise |x - q|^2   subject to   |x - a| = l,   g_j(x) >= 1 for every obstacle j.
//! ```
//!
//! Writing `x = a + l u` with `|u| = 1` and `d = (q - a)/|q - a|`, the objective is
//! `l^2 + |q - a|^2 - 2 l |q - a| u.d`: the answer is the unit direction `u` nearest in angle to
//! `d` whose point is outside every obstacle. When `d` itself is clear, `x = a + l d`: the
//! discrete tractrix, in closed form. Otherwise the nearest clear direction lies at the end of
//! a great-circle arc from `d` that runs through blocked directions only, so the solver
//!
//! 1. walks such arcs out of the blocked set (`first_exit`): along an arc, a projected Newton
//!    step on the most violated constraint `g_j = 1`, safeguarded by a certified step
//!    (`g_j` is 1/inradius-Lipschitz, so `(1 - g_j) inradius / l` radians never leave
//!    obstacle `j`) and closed by a bracketed root refinement, whose blocked stretch is
//!    certified by the gauge's convexity on the chord between its ends (`uncertified_before_exit`);
//!    the exit must clear every obstacle at once, which handles wedges between overlapping
//!    obstacles;
//! 2. in 2D takes the nearer of the two exits (clockwise and counter-clockwise; the way out of
//!    the most violated obstacle walked first, the other walk stopped at its exit): exact;
//! 3. in 3D descends from the walk that leaves the most violated obstacle steepest: the arc's
//!    direction moves by a safeguarded secant iteration on the stationarity condition
//!    `dE/dpsi = 0` of the exit angle `E(psi)` (the Lagrange condition: `d` lies in the plane of
//!    `u` and the active constraint's gradient), found by implicit differentiation at the
//!    exit point; then certifies that no clear direction lies nearer `d` than the answer
//!    (`cap_certificate`: the cap of nearer directions covered by patches, each proved blocked
//!    by one constraint), or finds one there and descends again from it (`search3`): exact,
//!    as in 2D.
//!
//! When an arc walk does not converge within its iteration budget, a sequential second-order
//! cone program (clarabel) solves the same step from the best point found
//! ([`LinkStepStatus::Fallback`]).

mod arc;
mod bend_limit;
mod body_model;
mod body_probe;
#[cfg(feature = "dim3")]
mod cap_certificate;
mod joint_model;
#[cfg(feature = "dim3")]
mod mesh_patch;
mod model;
#[cfg(feature = "dim3")]
mod one_cover;
mod outcome;
#[cfg(feature = "dim2")]
mod search2;
#[cfg(feature = "dim3")]
mod search3;
mod settings;
pub(crate) mod socp;
#[cfg(test)]
mod tests;
mod walk;

pub(crate) use bend_limit::BendLimit;
pub use outcome::{Contacts, LinkStepOutcome, LinkStepStatus};
pub use settings::{Clearance, LinkStepSettings};

use crate::error::Error;
use crate::math::{Point, Real, Vector};
use crate::obstacle::Obstacle;
use crate::scene::{NearCache, Scene};
use arc::GAUGE_TOLERANCE;
use bend_limit::BendLimited;
#[cfg(feature = "dim3")]
use cap_certificate::CapRule;
use joint_model::JointModel;
use model::ArcModel;
use socp::solve_link_step_socp;
use std::cell::Cell;
use walk::most_violated;

/// The link-step solver: settings plus reusable scratch storage, so that a step allocates
/// nothing once the storage has grown.
///
/// ```
/// # use hypersnake2d::{LinkStepSettings, Point, Scene, Superquadric, Vector, link_step::{LinkStepSolver, LinkStepStatus}};
/// let scene = Scene::new(vec![Superquadric::superellipse(Point::new(0.0, -1.0), 0.0, [0.5, 0.5], 1.0).unwrap()]);
/// let mut solver = LinkStepSolver::new(LinkStepSettings::default()).unwrap();
/// // The anchor is at the origin, the follower was straight below it: the free point (0, -1)
/// // is inside the disc, so the follower slides round to its rim.
/// let outcome = solver
///     .solve(&scene, &Point::origin(), &Point::new(0.0, -1.2), 1.0, &-Vector::y())
///     .unwrap();
/// assert_eq!(outcome.status, LinkStepStatus::Contact);
/// assert!((outcome.position.coords.norm() - 1.0).abs() < 1e-12);
/// assert!(scene.obstacles()[0].gauge(&outcome.position) >= 1.0 - 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct LinkStepSolver {
    settings: LinkStepSettings,
    candidates: Vec<u32>,
    scratch: SearchScratch,
    /// Clearances at or above this need not be exact: a bound at least as large is reported
    /// instead (a chain sets the smallest clearance of its step so far, which such a link
    /// cannot lower). Infinite (every clearance exact) unless set.
    clearance_cutoff: Real,
}

/// The direction search's reusable storage: 3D keeps the cap certificate's tables.
#[cfg(feature = "dim3")]
type SearchScratch = cap_certificate::CapScratch;
#[cfg(feature = "dim2")]
type SearchScratch = NoScratch;

/// 2D: the direction search keeps nothing between steps.
#[cfg(feature = "dim2")]
#[derive(Clone, Copy, Debug, Default)]
struct NoScratch;

/// What the direction search needs of a rule: its arcs' exits and, in 3D, the cap
/// certificate's constraint values.
#[cfg(feature = "dim2")]
trait SearchModel: ArcModel {}
#[cfg(feature = "dim2")]
impl<T: ArcModel> SearchModel for T {}
#[cfg(feature = "dim3")]
trait SearchModel: ArcModel + CapRule {}
#[cfg(feature = "dim3")]
impl<T: ArcModel + CapRule> SearchModel for T {}

/// The input checks of [`LinkStepSolver::solve`]: finite points, a positive finite length and a
/// finite, non-zero fallback direction; the error names the argument.
#[inline]
pub(super) fn check_step_input(
    anchor: &Point,
    old_position: &Point,
    length: Real,
    previous_direction: &Vector,
) -> Result<(), Error> {
    let check = |field, values: &[Real]| {
        for value in values {
            if !value.is_finite() {
                return Err(Error::NonFinite {
                    field,
                    index: 0,
                    value: *value,
                });
            }
        }
        Ok(())
    };
    check("anchor", anchor.coords.as_slice())?;
    check("old_position", old_position.coords.as_slice())?;
    check("previous_direction", previous_direction.as_slice())?;
    if !(length > 0.0 && length.is_finite()) {
        return Err(Error::InvalidLinkLength {
            link: 0,
            value: length,
        });
    }
    // A norm is the square root of the squared norm, which is 0 or infinite exactly when the
    // norm is: the same tests without the roots.
    let squared = previous_direction.norm_squared();
    if squared == 0.0 {
        return Err(Error::InvalidSize {
            field: "previous_direction",
            reason: String::from("must be non-zero"),
        });
    }
    // Beyond ~1e154 a squared norm overflows: say so rather than solve with an infinity.
    if !squared.is_finite() {
        return Err(Error::InvalidSize {
            field: "previous_direction",
            reason: String::from("is so long (beyond ~1e154) that its norm overflows"),
        });
    }
    if !(old_position - anchor).norm_squared().is_finite() {
        return Err(Error::InvalidSize {
            field: "old_position",
            reason: String::from(
                "lies so far from the anchor (beyond ~1e154) that their distance overflows",
            ),
        });
    }
    Ok(())
}

impl LinkStepSolver {
    /// A solver with these settings, after checking them.
    pub fn new(settings: LinkStepSettings) -> Result<Self, Error> {
        settings.validate()?;
        Ok(Self {
            settings,
            candidates: Vec::with_capacity(16),
            clearance_cutoff: Real::INFINITY,
            #[cfg(feature = "dim3")]
            scratch: SearchScratch::reserved(),
            #[cfg(feature = "dim2")]
            scratch: SearchScratch::default(),
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> &LinkStepSettings {
        &self.settings
    }

    /// Reports clearances at or above `cutoff` as bounds (at least as large) rather than
    /// exactly, for the next steps: an obstacle near the link but certainly clear by more than
    /// the cutoff then costs no gauge or distance. A chain passes the smallest clearance of its
    /// step so far, which such an obstacle cannot lower, so its step's smallest clearance stays
    /// exact. `Real::INFINITY` (the default) makes every clearance exact.
    ///
    /// ```
    /// # use hypersnake2d::{link_step::LinkStepSolver, LinkStepSettings, Point, Scene, Superquadric, Vector};
    /// let scene = Scene::new(vec![Superquadric::superellipse(Point::new(0.0, -1.6), 0.0, [0.5, 0.5], 1.0).unwrap()]);
    /// let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
    /// let (anchor, old) = (Point::origin(), Point::new(0.0, -1.2));
    /// let exact = solver.solve(&scene, &anchor, &old, 1.0, &-Vector::y()).unwrap().clearance;
    /// solver.set_clearance_cutoff(0.0);
    /// let bound = solver.solve(&scene, &anchor, &old, 1.0, &-Vector::y()).unwrap().clearance;
    /// assert!(bound >= 0.0 && bound <= exact);
    /// ```
    pub fn set_clearance_cutoff(&mut self, cutoff: Real) {
        self.clearance_cutoff = cutoff;
    }

    /// The obstacles the last step looked at (those whose bounding box meets the link's ball
    /// of reach), ascending.
    pub fn nearby_obstacles(&self) -> &[u32] {
        &self.candidates
    }

    /// Solves one link step after checking its input: finite points, a positive finite
    /// length, and a fallback direction (used when `old_position == anchor`) that is finite
    /// and non-zero.
    // Inlined into the caller's loop, as the closed form it mostly is.
    #[inline]
    pub fn solve(
        &mut self,
        scene: &Scene,
        anchor: &Point,
        old_position: &Point,
        length: Real,
        previous_direction: &Vector,
    ) -> Result<LinkStepOutcome, Error> {
        check_step_input(anchor, old_position, length, previous_direction)?;
        // Not through `solve_unchecked`, which stays out of line for the chain's rare use.
        Ok(self.solve_limited(
            scene,
            anchor,
            old_position,
            length,
            previous_direction,
            None,
            None,
        ))
    }

    /// [`solve`](Self::solve) with a joint limit: the link's direction must stay within
    /// `max_bend` radians (in `[0, pi]`) of `axis` (the direction of the link in front, from
    /// its anchor to this link's anchor; any non-zero length). The answer is the direction
    /// nearest the free one that satisfies the obstacles and the limit together;
    /// [`LinkStepOutcome::at_bend_limit`] says whether the limit is active. With a limit the
    /// clarabel fallback is not used.
    ///
    /// ```
    /// # use hypersnake2d::{LinkStepSettings, Point, Scene, Vector, link_step::{LinkStepSolver, LinkStepStatus}};
    /// let mut solver = LinkStepSolver::new(LinkStepSettings::default()).unwrap();
    /// // The link in front points along +x; this link's free direction is straight up (a 90
    /// // degree bend), but the joint allows 30 degrees.
    /// let outcome = solver
    ///     .solve_with_bend_limit(&Scene::default(), &Point::origin(), &Point::new(0.0, 2.0), 1.0,
    ///         &Vector::y(), &Vector::x(), 30f64.to_radians())
    ///     .unwrap();
    /// assert!(outcome.at_bend_limit);
    /// assert!((outcome.position - Point::new(30f64.to_radians().cos(), 30f64.to_radians().sin())).norm() < 1e-9);
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn solve_with_bend_limit(
        &mut self,
        scene: &Scene,
        anchor: &Point,
        old_position: &Point,
        length: Real,
        previous_direction: &Vector,
        axis: &Vector,
        max_bend: Real,
    ) -> Result<LinkStepOutcome, Error> {
        check_step_input(anchor, old_position, length, previous_direction)?;
        let norm = axis.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(Error::InvalidSize {
                field: "axis",
                reason: String::from("must be finite and non-zero"),
            });
        }
        if !(0.0..=std::f64::consts::PI).contains(&max_bend) {
            return Err(Error::InvalidSetting {
                field: "max_bend",
                value: max_bend,
                expected: "an angle in [0, pi] (radians)",
            });
        }
        let limit = BendLimit {
            axis: axis / norm,
            cos_max: max_bend.cos(),
        };
        Ok(self.solve_limited(
            scene,
            anchor,
            old_position,
            length,
            previous_direction,
            Some(&limit),
            None,
        ))
    }

    /// [`solve`](Self::solve) without the input checks, for callers that have made them.
    pub(crate) fn solve_unchecked(
        &mut self,
        scene: &Scene,
        anchor: &Point,
        old_position: &Point,
        length: Real,
        previous_direction: &Vector,
    ) -> LinkStepOutcome {
        self.solve_limited(
            scene,
            anchor,
            old_position,
            length,
            previous_direction,
            None,
            None,
        )
    }

    /// [`solve_unchecked`](Self::solve_unchecked) with a joint limit on the link's direction,
    /// and the broad phase through `near` (the link's own cache) when given: the same answer.
    //
    // The free step is inlined into the caller (a chain's loop, `solve`); only a blocked step
    // calls the solver proper. The limit comes by reference: a limit copied by value, or an
    // outcome copied out of a callee's frame, was read back in wider words than it was
    // written, and those stalled loads were most of a free step.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(crate) fn solve_limited(
        &mut self,
        scene: &Scene,
        anchor: &Point,
        old_position: &Point,
        length: Real,
        previous_direction: &Vector,
        limit: Option<&BendLimit>,
        near: Option<&mut NearCache>,
    ) -> LinkStepOutcome {
        let start = match self.free_step(
            scene,
            anchor,
            old_position,
            length,
            previous_direction,
            limit,
            near,
        ) {
            Ok(free) => return free,
            Err(start) => start,
        };
        let mut outcome = self.solve_limited_inner(scene, anchor, length, start, limit);
        // Every inner outcome has `at_bend_limit` false; only a contact can be on the limit.
        if let Some(limit) = limit {
            if outcome.status == LinkStepStatus::Contact {
                let direction = (outcome.position - anchor) / length;
                outcome.at_bend_limit = (direction.dot(&limit.axis) - limit.cos_max).abs() <= 1e-9;
            }
        }
        outcome
    }

    /// The broad phase (into `candidates`) and, with the paper's rule, the free check: the
    /// free outcome, or the free direction `d` to search from.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn free_step(
        &mut self,
        scene: &Scene,
        anchor: &Point,
        old_position: &Point,
        length: Real,
        previous_direction: &Vector,
        limit: Option<&BendLimit>,
        near: Option<&mut NearCache>,
    ) -> Result<LinkStepOutcome, Vector> {
        // The link's ball of reach: the segment's end in joints mode, the capsule in body mode.
        let reach = match self.settings.clearance {
            Clearance::Body => length + self.settings.body_radius,
            Clearance::Joints => length,
        };
        let offset = old_position - anchor;
        let distance = offset.norm();
        // q == a leaves the direction undefined: the link keeps the direction it had.
        let start = if distance > length * 1e-12 && distance.is_finite() {
            offset / distance
        } else {
            previous_direction.normalize()
        };
        let free_point = anchor + start * length;
        // The broad phase after the closed form, which it does not need: the square root and
        // the division, long in latency, then run alongside it.
        match near {
            Some(cache) => scene.obstacles_near_cached(anchor, reach, cache, &mut self.candidates),
            None => scene.obstacles_near(anchor, reach, &mut self.candidates),
        }
        let within_limit = limit.is_none_or(|l| l.allows(&start));
        if self.settings.clearance == Clearance::Body {
            // With nothing near, the whole-body step is free with infinite clearance, as
            // `solve_body` finds; anything near is its to check.
            return if within_limit && self.candidates.is_empty() {
                Ok(LinkStepOutcome {
                    position: free_point,
                    status: LinkStepStatus::Free,
                    contacts: Contacts::default(),
                    clearance: Real::INFINITY,
                    iterations: 0,
                    at_bend_limit: false,
                })
            } else {
                Err(start)
            };
        }
        let obstacles = scene.obstacles();
        if within_limit {
            // The free check and the free outcome's clearance from one gauge per candidate,
            // but none for a candidate whose box leaves the free point out (clear of it) while
            // a cheap floor of its gauge there keeps its clearance above the cutoff.
            let mut clearance = Real::INFINITY;
            let mut clear = true;
            // With no cutoff (every clearance exact) the floor could never stand in.
            let floors = self.clearance_cutoff < Real::INFINITY;
            for &index in &self.candidates {
                let obstacle = &obstacles[index as usize];
                if floors {
                    let floor = gauge_floor(obstacle, &free_point) - 1.0;
                    if floor >= self.clearance_cutoff {
                        clearance = clearance.min(floor);
                        continue;
                    }
                }
                let gauge = obstacle.gauge(&free_point);
                clear &= gauge >= 1.0 - GAUGE_TOLERANCE;
                clearance = clearance.min(gauge - 1.0);
            }
            if clear {
                return Ok(LinkStepOutcome {
                    position: free_point,
                    status: LinkStepStatus::Free,
                    contacts: Contacts::default(),
                    clearance,
                    iterations: 0,
                    at_bend_limit: false,
                });
            }
        }
        Err(start)
    }

    /// A step that [`free_step`](Self::free_step) did not settle, from its candidates and free
    /// direction `start`.
    #[inline(never)]
    fn solve_limited_inner(
        &mut self,
        scene: &Scene,
        anchor: &Point,
        length: Real,
        start: Vector,
        limit: Option<&BendLimit>,
    ) -> LinkStepOutcome {
        // Taken out for the search (the rule's model borrows the solver), put back after.
        let mut scratch = std::mem::take(&mut self.scratch);
        let outcome = if self.settings.clearance == Clearance::Body {
            self.solve_body(scene, anchor, length, &start, limit.copied(), &mut scratch)
        } else {
            self.solve_joints(scene, anchor, length, start, limit.copied(), &mut scratch)
        };
        self.scratch = scratch;
        outcome
    }

    /// The paper's rule: only the end point keeps clear.
    fn solve_joints(
        &self,
        scene: &Scene,
        anchor: &Point,
        length: Real,
        start: Vector,
        limit: Option<BendLimit>,
        scratch: &mut SearchScratch,
    ) -> LinkStepOutcome {
        let free_point = anchor + start * length;
        let obstacles = scene.obstacles();
        let mut iterations = 0;
        let model = JointModel {
            solver: self,
            obstacles,
            start,
            at_start: most_violated(obstacles, &self.candidates, &free_point, length, None),
            last_exit: Cell::new(None),
        };
        let found = self.search_limited(
            &model,
            limit,
            anchor,
            length,
            &start,
            &mut iterations,
            scratch,
        );
        match found {
            Search::Found(direction) => {
                let position = anchor + direction * length;
                self.outcome(obstacles, position, LinkStepStatus::Contact, iterations)
            }
            Search::Infeasible => self.outcome(
                obstacles,
                free_point,
                LinkStepStatus::Infeasible,
                iterations,
            ),
            Search::Unconverged(best) => {
                // The cone program knows no joint limit: with one, no fallback.
                if self.settings.fallback && limit.is_none() {
                    if let Some(position) = solve_link_step_socp(
                        obstacles,
                        &self.candidates,
                        anchor,
                        length,
                        &start,
                        &best.unwrap_or(start),
                    ) {
                        return self.outcome(
                            obstacles,
                            position,
                            LinkStepStatus::Fallback,
                            iterations,
                        );
                    }
                }
                self.outcome(
                    obstacles,
                    free_point,
                    LinkStepStatus::Unconverged,
                    iterations,
                )
            }
        }
    }

    /// The direction search over `model`, with the joint limit on top when there is one.
    #[allow(clippy::too_many_arguments)]
    fn search_limited(
        &self,
        model: &impl SearchModel,
        limit: Option<BendLimit>,
        anchor: &Point,
        length: Real,
        start: &Vector,
        iterations: &mut u32,
        scratch: &mut SearchScratch,
    ) -> Search {
        match limit {
            Some(limit) => {
                let limited = BendLimited {
                    inner: model,
                    limit,
                    free_direction: *start,
                };
                self.search(&limited, anchor, length, start, iterations, scratch)
            }
            None => self.search(model, anchor, length, start, iterations, scratch),
        }
    }

    /// The outcome from each candidate's clearance at the answer.
    fn collect_outcome(
        &self,
        position: Point,
        status: LinkStepStatus,
        iterations: u32,
        clearances: impl Iterator<Item = (u32, Real)>,
    ) -> LinkStepOutcome {
        let mut contacts = Contacts::default();
        let mut clearance = Real::INFINITY;
        for (index, value) in clearances {
            clearance = clearance.min(value);
            if value < self.settings.contact_tolerance && status != LinkStepStatus::Free {
                contacts.push(index);
            }
        }
        LinkStepOutcome {
            position,
            status,
            contacts,
            clearance,
            iterations,
            at_bend_limit: false,
        }
    }

    fn outcome(
        &self,
        obstacles: &[Obstacle],
        position: Point,
        status: LinkStepStatus,
        iterations: u32,
    ) -> LinkStepOutcome {
        let clearances = self
            .candidates
            .iter()
            .map(|&index| (index, obstacles[index as usize].clearance(&position)));
        self.collect_outcome(position, status, iterations, clearances)
    }
}

/// A floor of `obstacle`'s gauge at a point, without its gauge: a superquadric's by the p-norm
/// inequalities (`Superquadric::gauge_floor`, no `powf`); another convex shape lies within the
/// ball about its centre through its box's furthest corner, so its gauge is at least the
/// distance from the centre over that radius; a mesh's or polygon's stand-in gauge `1 + sd / s`
/// is at least `1 + (distance to the box) / s` outside its box (inside, no floor: `-inf`).
#[inline]
fn gauge_floor(obstacle: &Obstacle, point: &Point) -> Real {
    if let Some(superquadric) = obstacle.as_superquadric() {
        return superquadric.gauge_floor(point);
    }
    let aabb = obstacle.aabb();
    if obstacle.is_convex() {
        let centre = obstacle.centre();
        let reach = (aabb.mins - centre)
            .abs()
            .sup(&(aabb.maxs - centre).abs())
            .norm();
        (point - centre).norm() / reach
    } else if aabb.contains_local_point(point) {
        Real::NEG_INFINITY
    } else {
        let outside = (aabb.mins - point)
            .sup(&(point - aabb.maxs))
            .sup(&Vector::zeros());
        1.0 + outside.norm() / obstacle.inradius()
    }
}

/// The result of the constrained search for the nearest clear direction.
pub(super) enum Search {
    Found(Vector),
    Infeasible,
    /// Not converged; the best clear direction seen, if any.
    Unconverged(Option<Vector>),
}
