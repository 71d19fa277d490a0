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
//! 3. in 3D samples `search_directions` arcs around `d`, keeps the shortest exit, and refines
//!    the arc's direction by a safeguarded secant iteration on the stationarity condition
//!    `dE/dpsi = 0` of the exit angle `E(psi)` (the Lagrange condition: `d` lies in the plane of
//!    `u` and the active constraint's gradient), found by implicit differentiation at the
//!    exit point.
//!
//! When an arc walk does not converge within its iteration budget, a sequential second-order
//! cone program (clarabel) solves the same step from the best point found
//! ([`LinkStepStatus::Fallback`]).

use crate::error::Error;
use crate::link_step_socp::solve_link_step_socp;
use crate::math::parry::bounding_volume::BoundingVolume;
use crate::math::Aabb;
use crate::math::{Point, Real, Vector};
use crate::obstacle::Obstacle;
use crate::scene::{NearCache, Scene};
use crate::segment_distance::{
    segment_distance, smallest_gauge_on_segment, warm_segment_distance, SegmentDistance,
};
use std::cell::Cell;
use std::f64::consts::FRAC_PI_2;

/// Which part of the body must keep clear of the obstacles.
///
/// ```
/// # use hypersnake2d::{Clearance, LinkStepSettings};
/// assert_eq!(LinkStepSettings::default().clearance, Clearance::Body);
/// assert_eq!(LinkStepSettings::paper().clearance, Clearance::Joints);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Clearance {
    /// Every link, as a capsule of radius `body_radius` about its segment, keeps out of every
    /// obstacle: the Euclidean distance from each segment to each obstacle is at least the
    /// radius (parry's GJK on the obstacle's support map). The default.
    #[default]
    Body,
    /// Only the joints keep out (gauge `>= 1`); the segments between them may cut corners.
    /// The paper's rule, kept to reproduce the paper.
    Joints,
}

/// Settings of the link-step solver: one flat struct, checked by [`LinkStepSettings::validate`]
/// when a solver is made from it.
///
/// ```
/// # use hypersnake2d::{Clearance, LinkStepSettings};
/// let settings = LinkStepSettings { body_radius: 0.05, ..LinkStepSettings::default() };
/// assert!(settings.validate().is_ok());
/// assert!(LinkStepSettings { angle_tolerance: 0.0, ..settings }.validate().is_err());
/// // A radius means nothing when only the joints are checked.
/// assert!(LinkStepSettings { clearance: Clearance::Joints, ..settings }.validate().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkStepSettings {
    /// Width (radians) below which an arc's exit bracket counts as converged. Default 1e-12.
    pub angle_tolerance: Real,
    /// Iterations allowed to one arc walk, and to the 3D direction refinement, before the
    /// fallback solver takes over. Default 500.
    pub max_iterations: u32,
    /// 3D only: how many arc directions around `d` the global search samples (at least 4).
    /// More directions make a far-side minimum less likely to be missed. Default 16.
    pub search_directions: u32,
    /// An obstacle whose clearance `g - 1` at the solution is below this counts as a contact.
    /// Default 1e-9.
    pub contact_tolerance: Real,
    /// Whether a walk that does not converge is handed to the clarabel fallback (otherwise the
    /// step reports [`LinkStepStatus::Unconverged`]). Default true. Joints mode only: the
    /// fallback's cone program has no segment distance.
    pub fallback: bool,
    /// What must keep clear: every link ([`Clearance::Body`], the default) or only the joints
    /// ([`Clearance::Joints`], the paper's rule).
    pub clearance: Clearance,
    /// The body's radius `r` (links are capsules): each segment keeps a distance `>= r` from
    /// every obstacle. A finite number `>= 0`, and 0 in joints mode. Default 0.
    pub body_radius: Real,
}

impl Default for LinkStepSettings {
    fn default() -> Self {
        Self {
            angle_tolerance: 1e-12,
            max_iterations: 500,
            search_directions: 16,
            contact_tolerance: 1e-9,
            fallback: true,
            clearance: Clearance::Body,
            body_radius: 0.0,
        }
    }
}

impl LinkStepSettings {
    /// The paper's rule: only the joints keep out of the obstacles (the defaults otherwise).
    ///
    /// ```
    /// # use hypersnake2d::{Clearance, LinkStepSettings};
    /// let paper = LinkStepSettings::paper();
    /// assert_eq!((paper.clearance, paper.body_radius), (Clearance::Joints, 0.0));
    /// ```
    pub fn paper() -> Self {
        Self {
            clearance: Clearance::Joints,
            ..Self::default()
        }
    }

    /// Checks every field; the error names the first that is out of range.
    pub fn validate(&self) -> Result<(), Error> {
        let invalid = |field, value: Real, expected| {
            Err(Error::InvalidSetting {
                field,
                value,
                expected,
            })
        };
        if !(self.angle_tolerance > 0.0 && self.angle_tolerance < 1e-3) {
            return invalid(
                "angle_tolerance",
                self.angle_tolerance,
                "a number in (0, 1e-3)",
            );
        }
        if self.max_iterations < 1 {
            return invalid("max_iterations", self.max_iterations as Real, "at least 1");
        }
        if self.search_directions < 4 {
            return invalid(
                "search_directions",
                self.search_directions as Real,
                "at least 4",
            );
        }
        if !(self.contact_tolerance >= 0.0 && self.contact_tolerance.is_finite()) {
            return invalid(
                "contact_tolerance",
                self.contact_tolerance,
                "a finite number >= 0",
            );
        }
        if !(self.body_radius >= 0.0 && self.body_radius.is_finite()) {
            return invalid("body_radius", self.body_radius, "a finite number >= 0");
        }
        if self.clearance == Clearance::Joints && self.body_radius != 0.0 {
            return invalid(
                "body_radius",
                self.body_radius,
                "0 when clearance is Joints (only Body clearance has a radius)",
            );
        }
        Ok(())
    }
}

/// What a link step found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LinkStepStatus {
    /// The free (tractrix) point is clear of every obstacle: closed form.
    Free,
    /// The free point is blocked; the solution touches one or more obstacles.
    Contact,
    /// The arc walk did not converge and the clarabel fallback solved the step.
    Fallback,
    /// Every direction is blocked: no point at distance `l` from the anchor is clear.
    Infeasible,
    /// Neither the walk nor the fallback converged (the output position is the free point).
    Unconverged,
}

/// Up to four obstacles in contact with a link's end point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Contacts {
    indices: [u32; 4],
    // Two bytes each, though neither passes 255, so that the struct has no padding: with
    // padding, an outcome was built on the stack and copied out by loads wider than the
    // stores that wrote it, which stall.
    count: u16,
    overflow: u16,
}

impl Contacts {
    fn push(&mut self, index: u32) {
        if (self.count as usize) < self.indices.len() {
            self.indices[self.count as usize] = index;
            self.count += 1;
        } else if self.overflow < u8::MAX as u16 {
            self.overflow += 1;
        }
    }

    /// How many obstacles are in contact (including any beyond the four kept).
    pub fn len(&self) -> usize {
        self.count as usize + self.overflow as usize
    }

    /// Whether no obstacle is in contact.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The indices of (up to four of) the obstacles in contact, ascending.
    pub fn indices(&self) -> &[u32] {
        &self.indices[..self.count as usize]
    }
}

/// The result of one link step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkStepOutcome {
    /// The follower's new position (`|position - anchor| = length`).
    pub position: Point,
    /// What happened.
    pub status: LinkStepStatus,
    /// The obstacles whose clearance at `position` is below the contact tolerance.
    pub contacts: Contacts,
    /// The smallest clearance over the obstacles near the link (infinity if none): in whole-body
    /// mode the segment's distance minus the body radius, with the paper's rule `g - 1` of the
    /// end point.
    pub clearance: Real,
    /// Newton and bracketing iterations spent (0 for a free step).
    pub iterations: u32,
    /// Whether the link ended on its joint limit (bent by the largest angle allowed).
    pub at_bend_limit: bool,
}

/// The link-step solver: settings plus reusable scratch storage, so that a step allocates
/// nothing once the storage has grown.
///
/// ```
/// # use hypersnake2d::{LinkStepSolver, LinkStepSettings, LinkStepStatus, Point, Scene, Superquadric, Vector};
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
}

/// A great-circle arc of the link's sphere of reach: `a + l (cos t d + sin t v)`.
#[derive(Clone, Debug)]
struct Arc {
    anchor: Point,
    length: Real,
    start: Vector,
    turn: Vector,
    /// The last `(t, sin t, cos t)` worked out: a walk asks for the point, the velocity and
    /// the direction at the same angle in turn, and `sin_cos` was a tenth of a step's time.
    last_sin_cos: Cell<(Real, Real, Real)>,
}

impl Arc {
    fn new(anchor: Point, length: Real, start: Vector, turn: Vector) -> Self {
        Self {
            anchor,
            length,
            start,
            turn,
            last_sin_cos: Cell::new((0.0, 0.0, 1.0)),
        }
    }

    #[inline]
    fn sin_cos(&self, t: Real) -> (Real, Real) {
        let (at, sin, cos) = self.last_sin_cos.get();
        if at == t {
            return (sin, cos);
        }
        let (sin, cos) = t.sin_cos();
        self.last_sin_cos.set((t, sin, cos));
        (sin, cos)
    }

    #[inline]
    fn direction(&self, t: Real) -> Vector {
        let (sin, cos) = self.sin_cos(t);
        self.start * cos + self.turn * sin
    }

    #[inline]
    fn point(&self, t: Real) -> Point {
        self.anchor + self.direction(t) * self.length
    }

    #[inline]
    fn velocity(&self, t: Real) -> Vector {
        let (sin, cos) = self.sin_cos(t);
        (self.turn * cos - self.start * sin) * self.length
    }
}

/// A certified exit in the form of a coarse one ([`ArcModel::first_exit_coarse`]): certified
/// blocked up to the exit itself.
#[cfg_attr(feature = "dim2", allow(dead_code))]
fn as_coarse(exit: Exit) -> (Exit, Real) {
    let t = match exit {
        Exit::Clear { t, .. } => t,
        _ => 0.0,
    };
    (exit, t)
}

/// Where an arc walk ended.
#[derive(Clone, Copy, Debug)]
// 2D needs only the angle; the 3D refinement differentiates the exit's obstacle.
#[cfg_attr(feature = "dim2", allow(dead_code))]
enum Exit {
    /// Clear of every obstacle at angle `t`; `obstacle` is the one left last.
    Clear { t: Real, obstacle: u32 },
    /// Still blocked at the cut-off angle.
    Blocked,
    /// The iteration budget ran out.
    Unconverged,
}

/// The widest clear gap (radians) that a Newton jump may pass over uncertified. Far below the
/// accuracy anyone asks of a link direction, and what makes the jump cheap near an exit.
const JUMP_TOLERANCE: Real = 1e-9;

/// Gauge values within this of 1 count as on the surface (clear): a walk that grazes a surface
/// from inside would otherwise creep along it by vanishing certified steps.
const GAUGE_TOLERANCE: Real = 1e-12;

/// The widest stretch (radians) next to an exit that may be left uncertified: the exit found
/// is never further than this from the true first exit.
const EXIT_CERTIFICATE: Real = 1e-8;

/// 3D: the sampled arcs' exits are bracketed only this closely (radians). The samples choose
/// the basins to refine and the refinement's first step, which need no more; a seed's exit is
/// sharpened to `EXIT_CERTIFICATE` before it is refined. Saves the last certification steps
/// and the Newton polish of every sampled walk. (On 8,000 cases of the brute-force test,
/// 1e-3 and 1e-4 miss the same 12 as certified samples do; 1e-2 misses 14.)
#[cfg(feature = "dim3")]
const COARSE_CERTIFICATE: Real = 1e-3;

/// A clear end this close to the surface counts as converged for the grazing check.
const GRAZING_GAUGE: Real = 1e-9;

/// The 3D direction refinement stops when its step in psi is below this (radians).
const JOINT_REFINE_TOLERANCE: Real = 1e-10;

/// 3D: sampled arcs are walked up to this multiple of the steepest arc's exit.
#[cfg(feature = "dim3")]
const SAMPLE_SLACK: Real = 1.6;

/// 3D: Newton steps allowed to the wedge-corner solve, and the step (radians) at which it has
/// converged.
#[cfg(feature = "dim3")]
const CORNER_STEPS: usize = 12;
#[cfg(feature = "dim3")]
const CORNER_TOLERANCE: Real = 1e-13;

/// Samples that check the last, uncertified stretch before a grazing exit.
const GRAZING_SAMPLES: usize = 16;

/// How far along the arc from angle `t` (either way) the point stays inside `obstacle`, given
/// its gauge there: the gauge is a norm about the centre, so
/// `g(x(t + s)) <= g(x(t)) + g(chord)` and the chord `l((cos s - 1) u + sin s w)` has gauge at
/// most `l (s G + s^2 U / 2)` with `G`, `U` (bounds on) the gauges of the unit tangent `w` and
/// radius `u`.
/// The 1/inradius Lipschitz bound is taken too, whichever reaches further.
#[inline]
fn certified_reach(obstacle: &Obstacle, arc: &Arc, t: Real, gauge: Real) -> Real {
    let slack = 1.0 - gauge;
    if slack <= 0.0 {
        return 0.0;
    }
    let per_length = slack / arc.length;
    let lipschitz = per_length * obstacle.inradius();
    // Upper bounds on the two gauges keep the reach certified (a smaller reach) at a fraction
    // of the cost of the exact ones.
    let tangent = obstacle.gauge_of_direction_bound(&(arc.velocity(t) / arc.length));
    let radial = obstacle.gauge_of_direction_bound(&arc.direction(t));
    // Positive root of (U/2) s^2 + G s - slack/l = 0, in the cancellation-free form.
    let quadratic =
        2.0 * per_length / (tangent + (tangent * tangent + 2.0 * radial * per_length).sqrt());
    lipschitz.max(quadratic)
}

/// Whether the arc between two points inside `obstacle`, `angle` apart, stays inside: the gauge
/// is convex, so on the chord it is at most the larger end value, and every point of the arc
/// lies within the sagitta `l (1 - cos(angle/2))` of the chord, which can raise the gauge by at
/// most sagitta / inradius.
#[inline]
fn chord_certified(
    obstacle: &Obstacle,
    length: Real,
    gauge_start: Real,
    gauge_end: Real,
    angle: Real,
) -> bool {
    let sagitta = 2.0 * length * (0.25 * angle).sin().powi(2);
    // The chord argument needs convexity: on a mesh only certified reaches advance a walk.
    obstacle.is_convex()
        && angle <= std::f64::consts::PI
        && gauge_start.max(gauge_end) + sagitta / obstacle.inradius() < 1.0 - GAUGE_TOLERANCE
}

/// How far before its outside end the arc is certified to stay inside `obstacle`, between a
/// point inside (gauge `gauge_inside < 1`) and one on or outside its surface
/// (`gauge_outside >= 1`), `angle` apart: the uncertified stretch (radians) at the outside end,
/// or infinity when this argument certifies nothing.
///
/// The argument, with `h = angle / 2` and `d` the angle still to go to the outside end: the
/// arc's point is the chord's point at parameter `lambda` (seen from the anchor), with
/// `1 - lambda >= sin d / (2 sin h)`, pushed out from it by at most `2 l tan h sin(d / 2)`.
/// The gauge is convex, so at the chord's point it is at most
/// `g_out - (1 - lambda)(g_out - g_in)`, and moving by `v` raises it by at most
/// `|v| / inradius`. So the arc's point is inside wherever
/// `sin(d / 2) ((g_out - g_in) / tan h - 2 (l / inradius) tan h) > g_out - 1`. Where the
/// plain certified reach closes a bracket around a transversal exit only geometrically (each
/// step a fixed fraction of what is left), this leaves uncertified only about
/// `(g_out - 1) / slope`, so the bracket closes as fast as Newton's method brings the outside
/// end onto the surface.
#[inline]
fn uncertified_before_exit(
    obstacle: &Obstacle,
    length: Real,
    gauge_inside: Real,
    gauge_outside: Real,
    angle: Real,
) -> Real {
    if !(obstacle.is_convex() && angle > 0.0 && angle < FRAC_PI_2 && gauge_inside < 1.0) {
        return Real::INFINITY;
    }
    let tan_half = (0.5 * angle).tan();
    let margin =
        (gauge_outside - gauge_inside) / tan_half - 2.0 * (length / obstacle.inradius()) * tan_half;
    // Rounding in the gauges is covered by GAUGE_TOLERANCE.
    let sine = ((gauge_outside - 1.0).max(0.0) + GAUGE_TOLERANCE) / margin;
    if margin > 0.0 && sine < 1.0 {
        2.0 * sine.asin()
    } else {
        Real::INFINITY
    }
}

/// The most violated candidate at a point: (index, gauge, gradient, certified angular step).
type Violation = (u32, Real, Vector, Real);

/// The most violated candidate at a point: (index, gauge, gradient), or None when clear;
/// candidate `known_clear` is taken as clear there without evaluating it (`u32::MAX`: none).
#[inline]
fn most_violated(
    obstacles: &[Obstacle],
    candidates: &[u32],
    point: &Point,
    length: Real,
    known_clear: u32,
) -> Option<(u32, Real, Vector, Real)> {
    let mut best: Option<(u32, Real, Vector, Real)> = None;
    for &index in candidates {
        if index == known_clear {
            continue;
        }
        let obstacle = &obstacles[index as usize];
        if !obstacle.aabb().contains_local_point(point) {
            continue;
        }
        let (gauge, gradient) = obstacle.gauge_and_gradient(point);
        if gauge < 1.0 - GAUGE_TOLERANCE {
            // Certified angular step: obstacle `index` still blocks the arc for this long.
            let certified = (1.0 - gauge) * obstacle.inradius() / length;
            if best.is_none_or(|b| certified > b.3) {
                best = Some((index, gauge, gradient, certified));
            }
        }
    }
    best
}

/// [`most_violated`], and the gauge and gradient of candidate `of` at the same point (from
/// the same pass; evaluated on its own if `of` is not a candidate).
#[inline]
fn most_violated_and_gauge(
    obstacles: &[Obstacle],
    candidates: &[u32],
    point: &Point,
    length: Real,
    of: u32,
) -> (Option<Violation>, (Real, Vector)) {
    let mut best: Option<Violation> = None;
    let mut gauge_of = None;
    for &index in candidates {
        let obstacle = &obstacles[index as usize];
        if index != of && !obstacle.aabb().contains_local_point(point) {
            continue;
        }
        let (gauge, gradient) = obstacle.gauge_and_gradient(point);
        if index == of {
            gauge_of = Some((gauge, gradient));
        }
        if gauge < 1.0 - GAUGE_TOLERANCE {
            let certified = (1.0 - gauge) * obstacle.inradius() / length;
            if best.is_none_or(|b| certified > b.3) {
                best = Some((index, gauge, gradient, certified));
            }
        }
    }
    let gauge_of = gauge_of.unwrap_or_else(|| obstacles[of as usize].gauge_and_gradient(point));
    (best, gauge_of)
}

/// What the direction search needs to know of the constraints: where an arc from the free
/// direction first clears them, and the gradient (with respect to the link's end point) of
/// the constraint active at an exit. One implementation per [`Clearance`] rule.
trait ArcModel {
    /// The first angle along `arc` (from 0) at which the link is clear, up to `t_max`.
    fn first_exit(&self, arc: &Arc, t_max: Real, iterations: &mut u32) -> Exit;
    /// [`first_exit`](Self::first_exit) with a guess of the exit angle (the exit of a nearby
    /// arc): a model may try it as its first jump, which saves most of a walk when the guess
    /// is good. Only a hint: the answer is the certified first exit either way.
    #[cfg_attr(feature = "dim2", allow(dead_code))]
    fn first_exit_near(&self, arc: &Arc, t_max: Real, _hint: Real, iterations: &mut u32) -> Exit {
        self.first_exit(arc, t_max, iterations)
    }
    /// 3D: [`first_exit`](Self::first_exit) for a sampled arc, where a coarse exit will do:
    /// the exit and the angle before which the arc is certified blocked; the first exit lies
    /// between them. The default is the certified first exit itself (both angles equal).
    #[cfg_attr(feature = "dim2", allow(dead_code))]
    fn first_exit_coarse(&self, arc: &Arc, t_max: Real, iterations: &mut u32) -> (Exit, Real) {
        as_coarse(self.first_exit(arc, t_max, iterations))
    }
    /// 3D: the certified first exit of `arc`, from a coarse one of
    /// [`first_exit_coarse`](Self::first_exit_coarse) (`exit`, clear, and `blocked_before`),
    /// for about the price of the certification left undone.
    #[cfg_attr(feature = "dim2", allow(dead_code))]
    fn sharpen_exit(
        &self,
        _arc: &Arc,
        _t_max: Real,
        exit: Exit,
        _blocked_before: Real,
        _iterations: &mut u32,
    ) -> Exit {
        exit
    }
    /// The gradient of obstacle `obstacle`'s constraint at angle `t` of `arc`, with respect to
    /// the end point (only its direction matters).
    #[cfg_attr(feature = "dim2", allow(dead_code))]
    fn exit_gradient(&self, obstacle: u32, arc: &Arc, t: Real) -> Vector;
    /// 3D: the value of obstacle `obstacle`'s constraint at angle `t` of `arc` (zero on its
    /// surface, positive outside) and its gradient with respect to the end point, for the
    /// wedge-corner solve; None where the model has no such smooth value (the default).
    #[cfg_attr(feature = "dim2", allow(dead_code))]
    fn constraint(&self, _obstacle: u32, _arc: &Arc, _t: Real) -> Option<(Real, Vector)> {
        None
    }
    /// A gradient whose tangential part points out of the blocked set at the free point: 3D
    /// starts its sampled arcs there, 2D walks that way first.
    fn escape_gradient(&self, free_point: &Point) -> Option<Vector>;
    /// 3D: how exactly the direction refinement must place the minimum: (the accuracy of the
    /// exit angle, the step in psi below which it stops).
    #[cfg_attr(feature = "dim2", allow(dead_code))]
    fn refine_accuracy(&self) -> (Real, Real);
}

/// The paper's rule: the link's end point keeps out (gauge `>= 1`).
struct JointModel<'a> {
    solver: &'a LinkStepSolver,
    obstacles: &'a [Obstacle],
    /// The free direction and the most violated candidate at the free point: where every arc
    /// of the search starts, so every walk's first iteration would evaluate it again.
    start: Vector,
    at_start: Option<Violation>,
    /// The last walk's exit and the exited obstacle's gradient there: the direction search
    /// asks for that gradient next, and the walk has just worked it out.
    last_exit: Cell<Option<KnownGradient>>,
}

/// An obstacle's gradient at angle `t` of the arc from `start` turning towards `turn`.
#[derive(Clone, Copy, Debug)]
struct KnownGradient {
    start: Vector,
    turn: Vector,
    t: Real,
    obstacle: u32,
    gradient: Vector,
}

impl JointModel<'_> {
    fn remember(&self, arc: &Arc, (exit, gradient): (Exit, Option<Vector>)) -> Exit {
        if let (Exit::Clear { t, obstacle }, Some(gradient)) = (exit, gradient) {
            self.last_exit.set(Some(KnownGradient {
                start: arc.start,
                turn: arc.turn,
                t,
                obstacle,
                gradient,
            }));
        }
        exit
    }
}

impl ArcModel for JointModel<'_> {
    fn first_exit(&self, arc: &Arc, t_max: Real, iterations: &mut u32) -> Exit {
        let start = (arc.start == self.start).then_some(self.at_start);
        let found = self
            .solver
            .first_exit(self.obstacles, arc, t_max, start, None, iterations);
        self.remember(arc, found)
    }

    fn first_exit_near(&self, arc: &Arc, t_max: Real, hint: Real, iterations: &mut u32) -> Exit {
        let start = (arc.start == self.start).then_some(self.at_start);
        let found =
            self.solver
                .first_exit(self.obstacles, arc, t_max, start, Some(hint), iterations);
        self.remember(arc, found)
    }

    #[cfg(feature = "dim3")]
    fn first_exit_coarse(&self, arc: &Arc, t_max: Real, iterations: &mut u32) -> (Exit, Real) {
        let start = (arc.start == self.start).then_some(self.at_start);
        let (exit, gradient, blocked_before) = self.solver.walk(
            self.obstacles,
            arc,
            t_max,
            start,
            None,
            0.0,
            COARSE_CERTIFICATE,
            iterations,
        );
        (self.remember(arc, (exit, gradient)), blocked_before)
    }

    #[cfg(feature = "dim3")]
    fn sharpen_exit(
        &self,
        arc: &Arc,
        t_max: Real,
        exit: Exit,
        blocked_before: Real,
        iterations: &mut u32,
    ) -> Exit {
        let Exit::Clear {
            t,
            obstacle: coarse_obstacle,
        } = exit
        else {
            return exit;
        };
        if blocked_before >= t {
            return exit;
        }
        // The walk resumes where the certificate ends and jumps straight to the clear end: the
        // stretch left in between is bracketed and refined as any exit is.
        let start = (arc.start == self.start && blocked_before == 0.0).then_some(self.at_start);
        let (exit, gradient, _) = self.solver.walk(
            self.obstacles,
            arc,
            t_max,
            start,
            Some(t),
            blocked_before,
            EXIT_CERTIFICATE,
            iterations,
        );
        // Clear already where the certificate ends: that is the exit. The obstacle left is
        // taken to be the coarse walk's last (the one bracketed there, unless the walk passed
        // an earlier bracket on; then only the refinement's first slope is off).
        let exit = match exit {
            Exit::Clear {
                t,
                obstacle: u32::MAX,
            } => Exit::Clear {
                t,
                obstacle: coarse_obstacle,
            },
            other => other,
        };
        self.remember(arc, (exit, gradient))
    }

    fn exit_gradient(&self, obstacle: u32, arc: &Arc, t: Real) -> Vector {
        if let Some(known) = self.last_exit.get() {
            let same_arc = known.start == arc.start && known.turn == arc.turn;
            if same_arc && known.t == t && known.obstacle == obstacle {
                return known.gradient;
            }
        }
        match self.obstacles.get(obstacle as usize) {
            Some(obstacle) => obstacle.gauge_and_gradient(&arc.point(t)).1,
            None => Vector::zeros(),
        }
    }

    fn constraint(&self, obstacle: u32, arc: &Arc, t: Real) -> Option<(Real, Vector)> {
        let (gauge, gradient) = self
            .obstacles
            .get(obstacle as usize)?
            .gauge_and_gradient(&arc.point(t));
        Some((gauge - 1.0, gradient))
    }

    fn escape_gradient(&self, _free_point: &Point) -> Option<Vector> {
        // The search asks at the free point, where `at_start` was worked out.
        self.at_start.map(|(_, _, gradient, _)| gradient)
    }

    fn refine_accuracy(&self) -> (Real, Real) {
        (
            self.solver.settings.angle_tolerance * 10.0,
            JOINT_REFINE_TOLERANCE,
        )
    }
}

/// How one obstacle stands to the link segment from the anchor to a trial end point, in
/// whole-body mode: `gap` is the distance minus the body radius (negative: blocked).
#[derive(Clone, Copy, Debug)]
enum BodyProbe {
    /// Clear, with a certified gap `>= 0` and the gradient of the distance with respect to the
    /// end point (the unit normal times the witness's place on the segment).
    Clear { gap: Real, gradient: Vector },
    /// Clear by more than was asked about (no gap computed).
    Far,
    /// Blocked: `gap < 0` bounds the true gap from above, so `-gap / l` radians of the arc are
    /// certified blocked; the gradient is known where the segment is apart from the obstacle.
    Blocked { gap: Real, gradient: Option<Vector> },
}

/// Whole-body rule: the segment from the anchor to the end point keeps a Euclidean distance
/// `>= radius` from every obstacle.
///
/// For one convex obstacle `O` and an anchor outside `O + B(r)`, the blocked directions are
/// those whose segment meets the convex set `O + B(r)`: the cone from the anchor over a convex
/// set, so a geodesically convex set of directions. Along any arc from the free direction, an
/// obstacle therefore blocks one interval: a point blocked by obstacle `j` and a later one
/// clear of it bracket `j`'s only exit, and everything before a blocked point is blocked by it.
/// The walk exits the obstacles one at a time (each at most once), each exit by a bracketed
/// Newton iteration from the clear side.
struct BodyModel<'a> {
    obstacles: &'a [Obstacle],
    candidates: &'a [u32],
    anchor: Point,
    radius: Real,
    settings: &'a LinkStepSettings,
    /// The normals of the last few distances found (obstacle, end point, normal), the oldest
    /// replaced: a probe starts its warm distance iteration from the normal found for the
    /// nearest end point on the same obstacle (a walk's last probe, or the arcs' common start).
    normals: Cell<[Option<(u32, Point, Vector)>; NORMALS_KEPT]>,
}

/// How many recent normals a whole-body step keeps to start its distances from.
const NORMALS_KEPT: usize = 4;

/// GJK's relative accuracy (parry stops at about 5e-8): a gap this small, relative to the body
/// radius, is as close to the surface as the distance can tell.
const BODY_GAP_NOISE: Real = 1e-7;

/// Gaps below this, relative to the link length, count as touching: GJK's own accuracy near a
/// touch.
const BODY_GAP_FLOOR: Real = 1e-9;

/// The exit bracket's width (radians) accepted in whole-body mode: GJK's distances are
/// accurate to about 5e-8 relative, so a tighter bracket buys nothing.
const BODY_ANGLE_TOLERANCE: Real = 1e-10;

/// A clear end within GJK's noise of the surface is taken as the exit once the bracket is this
/// narrow (radians); wider, the exit could lie well before it (a grazing arc), so bisect on.
const BODY_NOISY_WIDTH: Real = 1e-7;

/// The first uncertified step (radians) when looking for the clear end of a blocked stretch.
const BODY_FIRST_STEP: Real = 0.02;

impl BodyModel<'_> {
    /// Obstacle `index` against the segment to `end`; distances beyond `radius + within` are
    /// reported [`BodyProbe::Far`].
    fn probe(&self, index: u32, end: &Point, within: Real) -> BodyProbe {
        let obstacle = &self.obstacles[index as usize];
        let reach = self.radius + within;
        let segment_box = Aabb::new(self.anchor.inf(end), self.anchor.sup(end));
        if !segment_box
            .loosened(reach.min(1e300))
            .intersects(&obstacle.aabb())
        {
            return BodyProbe::Far;
        }
        // An end point inside is blocked, certified by its depth, without GJK (which would
        // have to enclose the origin to say so, and then find the same depth).
        let end_gauge = obstacle.gauge(end);
        if end_gauge < 1.0 - GAUGE_TOLERANCE {
            return BodyProbe::Blocked {
                gap: -(self.radius + (1.0 - end_gauge) * obstacle.inradius()),
                gradient: None,
            };
        }
        let guess = self.normal_near(index, end);
        // Iterated from a nearby segment's normal, most probes of a walk settle in a few
        // support points; where not, a segment that enters the obstacle is told by its gauge
        // at once, and GJK (polished by the same iteration) decides the rest. The warm
        // iteration's upper bound certifies a blocked gap; a lower bound does so only to its
        // accuracy.
        let mut deepest = None;
        let mut upper = None;
        let found = match warm_segment_distance(obstacle, &self.anchor, end, reach, guess.as_ref())
        {
            Ok((found, bound, normal)) => {
                upper = Some(bound);
                self.keep_normal(index, end, normal);
                found
            }
            Err(unsettled) => {
                if unsettled.may_meet && obstacle.is_convex() {
                    let (gauge, witness) = smallest_gauge_on_segment(obstacle, &self.anchor, end);
                    if gauge < 1.0 {
                        let depth = (1.0 - gauge) * obstacle.inradius();
                        return BodyProbe::Blocked {
                            gap: -(self.radius + depth).max(Real::MIN_POSITIVE),
                            gradient: None,
                        };
                    }
                    deepest = Some((gauge, witness));
                }
                segment_distance(obstacle, &self.anchor, end, reach)
            }
        };
        match found {
            SegmentDistance::Beyond => BodyProbe::Far,
            SegmentDistance::Apart {
                distance,
                normal,
                witness,
            } => {
                if upper.is_none() {
                    self.keep_normal(index, end, normal);
                }
                let gap = distance - self.radius;
                let gradient = normal * witness;
                if gap >= 0.0 {
                    BodyProbe::Clear { gap, gradient }
                } else {
                    let certain = upper.map(|bound| bound - self.radius).filter(|g| *g < 0.0);
                    BodyProbe::Blocked {
                        gap: certain.unwrap_or(gap),
                        gradient: Some(gradient),
                    }
                }
            }
            SegmentDistance::Intersecting if !obstacle.is_convex() => {
                // A mesh: the segment meets a facet or lies inside. Only its end points'
                // depths are certified (the gauge along the segment is not convex).
                let depth = [self.anchor, *end]
                    .iter()
                    .map(|point| (1.0 - obstacle.gauge(point)) * obstacle.inradius())
                    .fold(0.0, Real::max);
                BodyProbe::Blocked {
                    gap: -(self.radius + depth).max(Real::MIN_POSITIVE),
                    gradient: None,
                }
            }
            SegmentDistance::Intersecting => {
                // The deepest point of the segment bounds its penetration depth from below (a
                // translation that frees the segment frees that point): a certified gap.
                let (gauge, witness) = deepest
                    .unwrap_or_else(|| smallest_gauge_on_segment(obstacle, &self.anchor, end));
                if gauge < 1.0 {
                    let depth = (1.0 - gauge) * obstacle.inradius();
                    return BodyProbe::Blocked {
                        gap: -(self.radius + depth).max(Real::MIN_POSITIVE),
                        gradient: None,
                    };
                }
                // Touching (GJK calls pairs a few 1e-8 apart intersecting): the distance grows
                // along the surface normal at the touch.
                let touch = self.anchor + (end - self.anchor) * witness;
                let normal = obstacle.gauge_and_gradient(&touch).1;
                let norm = normal.norm();
                let gradient = if norm > 0.0 {
                    normal * (witness / norm)
                } else {
                    Vector::zeros()
                };
                if self.radius == 0.0 {
                    BodyProbe::Clear { gap: 0.0, gradient }
                } else {
                    BodyProbe::Blocked {
                        gap: -self.radius,
                        gradient: Some(gradient),
                    }
                }
            }
        }
    }

    /// The certified distance of obstacle `index` from the segment to `end` (zero where they
    /// meet): from the normal the walk found nearest `end` when there is one, so that an
    /// outcome reports the clearance its walk certified, else GJK's (polished).
    fn distance(&self, index: u32, end: &Point) -> Real {
        let obstacle = &self.obstacles[index as usize];
        let guess = self.normal_near(index, end);
        match warm_segment_distance(obstacle, &self.anchor, end, Real::INFINITY, guess.as_ref()) {
            Ok((found, _, _)) => found.distance(),
            Err(_) => segment_distance(obstacle, &self.anchor, end, Real::INFINITY).distance(),
        }
    }

    /// Keeps the normal found for obstacle `index` and the segment to `end`, replacing the
    /// oldest.
    fn keep_normal(&self, index: u32, end: &Point, normal: Vector) {
        let mut normals = self.normals.get();
        normals.rotate_right(1);
        normals[0] = Some((index, *end, normal));
        self.normals.set(normals);
    }

    /// The normal kept for obstacle `index` whose segment's end lies nearest `end`.
    fn normal_near(&self, index: u32, end: &Point) -> Option<Vector> {
        self.normals
            .get()
            .into_iter()
            .flatten()
            .filter(|(kept, _, _)| *kept == index)
            .min_by(|a, b| {
                (a.1 - end)
                    .norm_squared()
                    .total_cmp(&(b.1 - end).norm_squared())
            })
            .map(|(_, _, normal)| normal)
    }

    /// The candidate that blocks the segment to `end` furthest (most negative gap), if any.
    fn most_blocking(&self, end: &Point) -> Option<(u32, Real, Option<Vector>)> {
        let mut worst: Option<(u32, Real, Option<Vector>)> = None;
        for &index in self.candidates {
            if let BodyProbe::Blocked { gap, gradient } = self.probe(index, end, 0.0) {
                if worst.is_none_or(|w| gap < w.1) {
                    worst = Some((index, gap, gradient));
                }
            }
        }
        worst
    }

    /// The exit of obstacle `index` along `arc` after `t`, where it blocks: a clear bracket end
    /// found by certified and Newton steps, then closed in by Newton from the clear side
    /// (safeguarded by bisection). `Ok(None)`: still blocked at `t_max`.
    #[allow(clippy::too_many_arguments)]
    fn exit_of(
        &self,
        index: u32,
        arc: &Arc,
        t: Real,
        gap: Real,
        gradient: Option<Vector>,
        t_max: Real,
        budget: &mut u32,
        iterations: &mut u32,
    ) -> Result<Option<Real>, ()> {
        let length = arc.length;
        let tolerance = self.settings.angle_tolerance;
        let t_end = t_max + tolerance;
        let (mut low, mut low_gap, mut low_gradient) = (t, gap, gradient);
        // 1. A point clear of the obstacle: every blocked probe moves the low end up. Where
        //    neither the certified reach nor Newton says how far (a segment through the obstacle
        //    with both ends outside), the steps grow geometrically.
        let mut growing = BODY_FIRST_STEP;
        let (mut high, mut high_gap, mut high_gradient) = loop {
            if *budget == 0 {
                return Err(());
            }
            *budget -= 1;
            *iterations += 1;
            let certified = -low_gap / length;
            let newton = low_gradient
                .map(|g| g.dot(&arc.velocity(low)))
                .filter(|slope| *slope > 0.0)
                .map_or(0.0, |slope| -low_gap / slope * 1.01 + tolerance);
            let step = certified.max(newton).max(growing);
            growing = 2.0 * step;
            if low >= t_end {
                return Ok(None);
            }
            let probe = (low + step).min(t_end);
            match self.probe(index, &arc.point(probe), Real::INFINITY) {
                BodyProbe::Blocked { gap, gradient } => {
                    (low, low_gap, low_gradient) = (probe, gap, gradient);
                    if probe >= t_end {
                        return Ok(None);
                    }
                }
                BodyProbe::Clear { gap, gradient } => break (probe, gap, gradient),
                // Only a GJK that ran out of iterations reports an unlimited query far.
                BodyProbe::Far => break (probe, Real::INFINITY, Vector::zeros()),
            }
        };
        // 2. Close in on the exit from the clear side. GJK cannot tell a gap much below its
        //    relative accuracy from a touch (it may call such a pair intersecting), so a clear
        //    end that close to the surface is the exit.
        let gap_noise = BODY_GAP_NOISE * self.radius + BODY_GAP_FLOOR * length;
        let tolerance = tolerance.max(BODY_ANGLE_TOLERANCE);
        // Newton from the clear side, shortened so that it lands clear: the distance's gradient
        // comes from GJK's witness, a few per cent off, and a step past the exit only tells
        // that the exit is nearer. Each overshoot halves the damping.
        let mut damping = 0.95;
        loop {
            let width = high - low;
            let slope = high_gradient.dot(&arc.velocity(high));
            let newton = if slope > 0.0 {
                high_gap / slope
            } else {
                Real::INFINITY
            };
            let noisy = high_gap <= gap_noise && width <= BODY_NOISY_WIDTH;
            if width <= tolerance || newton <= tolerance || noisy {
                return Ok(Some(high));
            }
            if *budget == 0 {
                return Err(());
            }
            *budget -= 1;
            *iterations += 1;
            // Bisect when Newton leaves the bracket or has overshot again and again.
            let newton_probe = damping > 0.1 && newton < width;
            let probe = if newton_probe {
                high - damping * newton
            } else {
                0.5 * (low + high)
            };
            match self.probe(index, &arc.point(probe), Real::INFINITY) {
                BodyProbe::Blocked { .. } => {
                    low = probe;
                    if newton_probe {
                        damping *= 0.5;
                    } else {
                        damping = 0.95;
                    }
                }
                BodyProbe::Clear { gap, gradient } => {
                    (high, high_gap, high_gradient) = (probe, gap, gradient);
                    damping = (2.0 * damping).min(0.95);
                }
                BodyProbe::Far => {
                    (high, high_gap, high_gradient) = (probe, Real::INFINITY, Vector::zeros());
                }
            }
        }
    }
}

impl ArcModel for BodyModel<'_> {
    fn first_exit(&self, arc: &Arc, t_max: Real, iterations: &mut u32) -> Exit {
        let mut budget = self.settings.max_iterations;
        let mut t = 0.0;
        let mut last = u32::MAX;
        // Each obstacle is exited at most once; the bound only guards against rounding.
        for _ in 0..2 * self.candidates.len() + 2 {
            let Some((index, gap, gradient)) = self.most_blocking(&arc.point(t)) else {
                return Exit::Clear { t, obstacle: last };
            };
            *iterations += 1;
            last = index;
            match self.exit_of(index, arc, t, gap, gradient, t_max, &mut budget, iterations) {
                Err(()) => return Exit::Unconverged,
                Ok(None) => return Exit::Blocked,
                Ok(Some(exit)) => t = exit,
            }
        }
        Exit::Unconverged
    }

    fn exit_gradient(&self, obstacle: u32, arc: &Arc, t: Real) -> Vector {
        if obstacle as usize >= self.obstacles.len() {
            return Vector::zeros();
        }
        match self.probe(obstacle, &arc.point(t), Real::INFINITY) {
            BodyProbe::Clear { gradient, .. } => gradient,
            BodyProbe::Blocked {
                gradient: Some(gradient),
                ..
            } => gradient,
            _ => Vector::zeros(),
        }
    }

    fn refine_accuracy(&self) -> (Real, Real) {
        // GJK's distances carry ~5e-8 relative noise: exit angles are no finer than ~1e-9.
        (
            (self.settings.angle_tolerance * 10.0).max(1e-9),
            JOINT_REFINE_TOLERANCE.max(1e-8),
        )
    }

    fn escape_gradient(&self, free_point: &Point) -> Option<Vector> {
        let (index, _, gradient) = self.most_blocking(free_point)?;
        Some(gradient.unwrap_or_else(|| {
            self.obstacles[index as usize]
                .gauge_and_gradient(free_point)
                .1
        }))
    }
}

/// A joint limit on the link being solved: its direction `u` must stay within `max_bend` of
/// `axis` (the direction of the link in front), `u . axis >= cos(max_bend)`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BendLimit {
    pub(crate) axis: Vector,
    pub(crate) cos_max: Real,
}

impl BendLimit {
    fn allows(&self, direction: &Vector) -> bool {
        direction.dot(&self.axis) >= self.cos_max
    }
}

/// The exit "obstacle" index that stands for the joint limit.
const BEND_LIMIT: u32 = u32::MAX - 1;

/// A model with a joint limit on top: the directions within the cone form one interval of any
/// arc (the cone is convex), so the first clear direction of an arc is the inner model's first
/// exit after the arc enters the cone, if it comes before the arc leaves it.
struct BendLimited<'a, M: ArcModel> {
    inner: &'a M,
    limit: BendLimit,
    free_direction: Vector,
}

impl<M: ArcModel> ArcModel for BendLimited<'_, M> {
    fn first_exit(&self, arc: &Arc, t_max: Real, iterations: &mut u32) -> Exit {
        use std::f64::consts::TAU;
        // u(t) . axis = R cos(t - phi): inside the cone on |t - phi| <= delta. On the half
        // circle [0, pi] that is one interval, or two when the cone is wider than a
        // hemisphere (max_bend > pi/2, a cone that is not convex).
        let along = arc.start.dot(&self.limit.axis);
        let across = arc.turn.dot(&self.limit.axis);
        let amplitude = along.hypot(across);
        let mut intervals = [(0.0, Real::INFINITY); 2];
        let count = if self.limit.cos_max <= -amplitude {
            1
        } else if self.limit.cos_max > amplitude {
            0
        } else {
            let phi = across.atan2(along);
            let delta = (self.limit.cos_max / amplitude).clamp(-1.0, 1.0).acos();
            let mut count = 0;
            for shift in [-TAU, 0.0, TAU] {
                let (enter, leave) = (phi - delta + shift, phi + delta + shift);
                if leave >= 0.0 && enter <= t_max && count < 2 {
                    intervals[count] = (enter.max(0.0), leave);
                    count += 1;
                }
            }
            count
        };
        for &(enter, leave) in &intervals[..count] {
            let shifted = Arc::new(
                arc.anchor,
                arc.length,
                arc.direction(enter),
                arc.velocity(enter) / arc.length,
            );
            let end = t_max.min(leave) - enter;
            match self.inner.first_exit(&shifted, end, iterations) {
                Exit::Clear { t, obstacle } if enter + t <= leave + 1e-12 => {
                    return if t == 0.0 && enter > 0.0 {
                        Exit::Clear {
                            t: enter,
                            obstacle: BEND_LIMIT,
                        }
                    } else {
                        Exit::Clear {
                            t: enter + t,
                            obstacle,
                        }
                    };
                }
                Exit::Unconverged => return Exit::Unconverged,
                _ => {}
            }
        }
        Exit::Blocked
    }

    fn exit_gradient(&self, obstacle: u32, arc: &Arc, t: Real) -> Vector {
        if obstacle == BEND_LIMIT {
            self.limit.axis
        } else {
            self.inner.exit_gradient(obstacle, arc, t)
        }
    }

    fn escape_gradient(&self, free_point: &Point) -> Option<Vector> {
        if !self.limit.allows(&self.free_direction) {
            return Some(self.limit.axis);
        }
        self.inner.escape_gradient(free_point)
    }

    fn refine_accuracy(&self) -> (Real, Real) {
        self.inner.refine_accuracy()
    }
}

/// The input checks of [`LinkStepSolver::solve`]: finite points, a positive finite length and a
/// finite, non-zero fallback direction; the error names the argument.
#[inline]
fn check_step_input(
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
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> &LinkStepSettings {
        &self.settings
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
    /// # use hypersnake2d::{LinkStepSettings, LinkStepSolver, LinkStepStatus, Point, Scene, Vector};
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
            // The free check and the free outcome's clearance from one gauge per candidate.
            let mut clearance = Real::INFINITY;
            let mut clear = true;
            for &index in &self.candidates {
                let gauge = obstacles[index as usize].gauge(&free_point);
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
        if self.settings.clearance == Clearance::Body {
            return self.solve_body(scene, anchor, length, &start, limit.copied());
        }
        let free_point = anchor + start * length;
        let obstacles = scene.obstacles();
        let limit = limit.copied();
        let mut iterations = 0;
        let model = JointModel {
            solver: self,
            obstacles,
            start,
            at_start: most_violated(obstacles, &self.candidates, &free_point, length, u32::MAX),
            last_exit: Cell::new(None),
        };
        let found = self.search_limited(&model, limit, anchor, length, &start, &mut iterations);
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
    fn search_limited(
        &self,
        model: &impl ArcModel,
        limit: Option<BendLimit>,
        anchor: &Point,
        length: Real,
        start: &Vector,
        iterations: &mut u32,
    ) -> Search {
        match limit {
            Some(limit) => {
                let limited = BendLimited {
                    inner: model,
                    limit,
                    free_direction: *start,
                };
                self.search(&limited, anchor, length, start, iterations)
            }
            None => self.search(model, anchor, length, start, iterations),
        }
    }

    /// Whole-body mode: the segment from the anchor, not only its end point, keeps clear.
    fn solve_body(
        &mut self,
        scene: &Scene,
        anchor: &Point,
        length: Real,
        start: &Vector,
        limit: Option<BendLimit>,
    ) -> LinkStepOutcome {
        let radius = self.settings.body_radius;
        let free_point = anchor + start * length;
        // The candidates are those near the capsule (`length + radius`), found by the caller.
        let model = BodyModel {
            obstacles: scene.obstacles(),
            candidates: &self.candidates,
            anchor: *anchor,
            radius,
            settings: &self.settings,
            normals: Cell::new([None; NORMALS_KEPT]),
        };
        let within_limit = limit.is_none_or(|l| l.allows(start));
        if within_limit && model.most_blocking(&free_point).is_none() {
            return self.body_outcome(&model, free_point, LinkStepStatus::Free, 0);
        }
        let mut iterations = 0;
        let mut found = self.search_limited(&model, limit, anchor, length, start, &mut iterations);
        if matches!(found, Search::Infeasible) && radius > 0.0 {
            // An anchor at the radius to within GJK's noise (pressed against an obstacle by the
            // link behind): the certified distance of a segment nearest at the anchor can dip
            // below the radius for every direction, and nothing looks clear. Search again with
            // the radius lowered by the noise; the outcome still reports the gap against the
            // true radius (at worst about -noise).
            let noise = BODY_GAP_NOISE * radius + BODY_GAP_FLOOR * length;
            let anchor_gap = model
                .candidates
                .iter()
                .map(|&index| {
                    let obstacle = &model.obstacles[index as usize];
                    segment_distance(obstacle, anchor, anchor, radius + noise).distance() - radius
                })
                .fold(Real::INFINITY, Real::min);
            if anchor_gap.abs() <= noise {
                let lowered = BodyModel {
                    radius: (radius - 2.0 * noise).max(0.0),
                    normals: Cell::new(model.normals.get()),
                    ..model
                };
                found =
                    self.search_limited(&lowered, limit, anchor, length, start, &mut iterations);
            }
        }
        let (position, status) = match found {
            Search::Found(direction) => (anchor + direction * length, LinkStepStatus::Contact),
            Search::Infeasible => (free_point, LinkStepStatus::Infeasible),
            Search::Unconverged(_) => (free_point, LinkStepStatus::Unconverged),
        };
        self.body_outcome(&model, position, status, iterations)
    }

    /// The outcome in whole-body mode: clearance is the smallest gap (distance minus radius)
    /// of the segment to the obstacles near it.
    fn body_outcome(
        &self,
        model: &BodyModel<'_>,
        position: Point,
        status: LinkStepStatus,
        iterations: u32,
    ) -> LinkStepOutcome {
        let gaps = model
            .candidates
            .iter()
            .map(|&index| (index, model.distance(index, &position) - model.radius));
        self.collect_outcome(position, status, iterations, gaps)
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

    /// Walks along `arc` from `t = 0` to the first angle at which the point clears every
    /// candidate, giving up at `t_max`; with a clear exit, the gradient there of the obstacle
    /// left last when the walk has it.
    ///
    /// Invariant: every angle in `[0, t)` is certified blocked. A step advances `t` either by a
    /// certified reach (a bound on the gauge along the arc, see [`certified_reach`]) or by a
    /// Newton jump whose landing point is itself blocked and whose certified reach backwards
    /// meets the certified reach forwards (up to `JUMP_TOLERANCE`): so no clear gap wider than
    /// that is ever jumped over.
    fn first_exit(
        &self,
        obstacles: &[Obstacle],
        arc: &Arc,
        t_max: Real,
        at_start: Option<Option<Violation>>,
        hint: Option<Real>,
        iterations: &mut u32,
    ) -> (Exit, Option<Vector>) {
        let (exit, gradient, _) = self.walk(
            obstacles,
            arc,
            t_max,
            at_start,
            hint,
            0.0,
            EXIT_CERTIFICATE,
            iterations,
        );
        (exit, gradient)
    }

    /// [`first_exit`](Self::first_exit) from angle `from` (the arc is certified blocked before
    /// it), with each obstacle's exit bracketed to `certificate` radians: also returns the
    /// angle before which the arc is certified blocked, which is the exit itself when
    /// `certificate` is `EXIT_CERTIFICATE` and otherwise may lie up to `certificate` before the
    /// exit, or before an earlier obstacle's bracket that the walk passed on (a later obstacle
    /// covering its clear end).
    #[allow(clippy::too_many_arguments)]
    fn walk(
        &self,
        obstacles: &[Obstacle],
        arc: &Arc,
        t_max: Real,
        at_start: Option<Option<Violation>>,
        mut hint: Option<Real>,
        from: Real,
        certificate: Real,
        iterations: &mut u32,
    ) -> (Exit, Option<Vector>, Real) {
        let candidates = &self.candidates[..];
        let mut budget = self.settings.max_iterations;
        let mut t = from;
        // Where the first bracket left uncertified began.
        let mut first_gap = Real::INFINITY;
        let mut last = u32::MAX;
        // The most violated candidate at a Newton jump's landing point and, when worked out,
        // its certified reach there: the next iteration starts at that point when the jump is
        // taken, and would otherwise evaluate the same gauges again.
        let mut landing: Option<(Real, Option<Violation>, Option<Real>)> =
            at_start.map(|violated| (0.0, violated, None));
        // The obstacle just exited and where: clear there, so not evaluated there again (with
        // one candidate, the exit is the answer without another gauge).
        let mut exited: Option<(Real, u32, Vector)> = None;
        loop {
            if budget == 0 {
                return (Exit::Unconverged, None, 0.0);
            }
            budget -= 1;
            *iterations += 1;
            let (violated, known_reach) = match landing.take() {
                Some((at, violated, reach)) if at == t => (violated, reach),
                _ => {
                    let known_clear = match exited {
                        Some((at, index, _)) if at == t => index,
                        _ => u32::MAX,
                    };
                    let point = arc.point(t);
                    (
                        most_violated(obstacles, candidates, &point, arc.length, known_clear),
                        None,
                    )
                }
            };
            let Some((index, gauge, gradient, _)) = violated else {
                let gradient = exited
                    .filter(|&(at, index, _)| at == t && index == last)
                    .map(|(_, _, gradient)| gradient);
                return (
                    Exit::Clear { t, obstacle: last },
                    gradient,
                    first_gap.min(t),
                );
            };
            last = index;
            let obstacle = &obstacles[index as usize];
            // Worked out once: the test below of whether a jump moved `next` compares with it.
            let reached =
                t + known_reach.unwrap_or_else(|| certified_reach(obstacle, arc, t, gauge));
            let mut next = reached;
            // Both brackets below are refined from `reached`, the end of the certified reach
            // (a bracket is refined only while `next` is still there).
            let mut refine = |clear_end| {
                let found = self.refine_exit(
                    obstacle,
                    arc,
                    reached,
                    clear_end,
                    certificate,
                    &mut budget,
                    iterations,
                );
                found.map(|(exit, gradient, blocked_before)| {
                    if blocked_before < exit {
                        first_gap = first_gap.min(blocked_before);
                    }
                    (exit, gradient)
                })
            };
            let slope = gradient.dot(&arc.velocity(t));
            // The first jump goes to the hint, if it lies ahead: any landing point is handled
            // (and certified) the same way as a Newton point.
            let jump = match hint.take() {
                Some(guess) if guess > next => Some(guess),
                _ if slope > 0.0 => Some(t + (1.0 - gauge) / slope),
                _ => None,
            };
            if let Some(newton) = jump {
                if newton > next {
                    let trial = newton.min(t_max + self.settings.angle_tolerance);
                    let trial_point = arc.point(trial);
                    // One pass over the candidates gives both this obstacle's gauge at the
                    // landing point and the most violated candidate there.
                    let (blocker, (trial_gauge, trial_gradient)) = most_violated_and_gauge(
                        obstacles,
                        candidates,
                        &trial_point,
                        arc.length,
                        index,
                    );
                    // A jump is certified when the landing point is blocked (by any obstacle)
                    // and that obstacle's reach backwards meets the reach forwards.
                    let mut blocker_reach = None;
                    let certified_jump = (trial_gauge < 1.0
                        && chord_certified(obstacle, arc.length, gauge, trial_gauge, trial - t))
                        || blocker.is_some_and(|(other, other_gauge, _, _)| {
                            let other = &obstacles[other as usize];
                            let reach = certified_reach(other, arc, trial, other_gauge);
                            blocker_reach = Some(reach);
                            trial - reach <= next + JUMP_TOLERANCE
                        });
                    landing = Some((trial, blocker, blocker_reach));
                    if certified_jump {
                        next = trial;
                    } else if trial_gauge >= 1.0 {
                        let clear_end = (trial, trial_gauge, trial_gradient);
                        let Some((exit, exit_gradient)) = refine(clear_end) else {
                            return (Exit::Unconverged, None, 0.0);
                        };
                        next = exit;
                        exited = Some((exit, index, exit_gradient));
                    }
                }
            }
            if next == reached {
                // No Newton jump (the arc runs along the surface, or Newton undershot): probe
                // as far as the chord certificate can reach from this depth.
                let slack = 1.0 - gauge;
                let reach = 4.0
                    * (slack * obstacle.inradius() / (4.0 * arc.length))
                        .sqrt()
                        .min(1.0)
                        .asin();
                let probe = t + reach
                    .min(FRAC_PI_2)
                    .min(t_max + self.settings.angle_tolerance - t);
                if probe > next {
                    let (probe_gauge, probe_gradient) =
                        obstacle.gauge_and_gradient(&arc.point(probe));
                    if probe_gauge < 1.0 {
                        if chord_certified(obstacle, arc.length, gauge, probe_gauge, probe - t) {
                            next = probe;
                        }
                    } else {
                        let clear_end = (probe, probe_gauge, probe_gradient);
                        let Some((exit, exit_gradient)) = refine(clear_end) else {
                            return (Exit::Unconverged, None, 0.0);
                        };
                        next = exit;
                        exited = Some((exit, index, exit_gradient));
                    }
                }
            }
            if next > t_max {
                return (Exit::Blocked, None, 0.0);
            }
            // Guarantee progress where the certified reach underflows.
            t = next.max(t + self.settings.angle_tolerance);
        }
    }

    /// The first exit of `obstacle` along the arc in `(inside, outside]`, where `[0, inside]`
    /// is certified blocked and `outside` is clear of the obstacle; `clear_end` is `outside`
    /// with the obstacle's gauge and gradient there. Returns the exit, the obstacle's gradient
    /// there and the angle before which the arc is certified blocked.
    ///
    /// The clear end moves in by Newton steps (any clear point before it keeps the first exit
    /// in the bracket), converging fast from the outside; the blocked end moves out by certified
    /// reaches and certified Newton jumps. The exit is accepted once the stretch not yet
    /// certified is narrower than `certificate`: a clear gap could hide only there, so the
    /// answer is never more than that angle from the true first exit. With `EXIT_CERTIFICATE`
    /// the exit is then settled onto the surface and counts as certified (the angle returned is
    /// the exit); with a coarser certificate it is returned as it stands, with the blocked end.
    #[allow(clippy::too_many_arguments)]
    fn refine_exit(
        &self,
        obstacle: &Obstacle,
        arc: &Arc,
        mut inside: Real,
        clear_end: (Real, Real, Vector),
        certificate: Real,
        budget: &mut u32,
        iterations: &mut u32,
    ) -> Option<(Real, Vector, Real)> {
        let tolerance = self.settings.angle_tolerance;
        // The clear end comes with its gauge and gradient: the caller has just evaluated them.
        let (mut outside, mut outside_gauge, mut outside_gradient) = clear_end;
        // The gauge, gradient and certified reach at a probe that becomes the blocked end:
        // the next iteration starts there.
        let mut known: Option<(Real, Real, Vector, Real)> = None;
        loop {
            if outside - inside <= tolerance {
                return Some((outside, outside_gradient, outside));
            }
            if *budget == 0 {
                return None;
            }
            *budget -= 1;
            *iterations += 1;
            let (gauge, gradient, reach) = match known.take() {
                Some((at, gauge, gradient, reach)) if at == inside => {
                    (gauge, gradient, Some(reach))
                }
                _ => {
                    let (gauge, gradient) = obstacle.gauge_and_gradient(&arc.point(inside));
                    (gauge, gradient, None)
                }
            };
            if gauge >= 1.0 - GAUGE_TOLERANCE {
                return Some((inside, gradient, inside));
            }
            let reach = reach.unwrap_or_else(|| certified_reach(obstacle, arc, inside, gauge));
            let uncertified = uncertified_before_exit(
                obstacle,
                arc.length,
                gauge,
                outside_gauge,
                outside - inside,
            );
            let certified = (inside + reach).max(outside - uncertified).min(outside);
            if outside - certified <= certificate {
                if certificate > EXIT_CERTIFICATE {
                    return Some((outside, outside_gradient, certified));
                }
                // Certified, but the clear end may still sit up to EXIT_CERTIFICATE past the
                // surface: settle it by Newton from it, then regula falsi once a probe lands
                // blocked. Only clear points are ever taken, so the certificate still holds.
                let mut blocked = (inside, gauge);
                for _ in 0..6 {
                    let slope = outside_gradient.dot(&arc.velocity(outside));
                    let candidate = if blocked.0 == inside && slope > 0.0 {
                        outside - (outside_gauge - 1.0) / slope
                    } else {
                        blocked.0
                            + (1.0 - blocked.1) * (outside - blocked.0)
                                / (outside_gauge - blocked.1)
                    };
                    if !(candidate > blocked.0 && outside - candidate > tolerance) {
                        break;
                    }
                    let (gauge, gradient) = obstacle.gauge_and_gradient(&arc.point(candidate));
                    if gauge >= 1.0 {
                        outside = candidate;
                        (outside_gauge, outside_gradient) = (gauge, gradient);
                    } else {
                        blocked = (candidate, gauge);
                    }
                }
                return Some((outside, outside_gradient, outside));
            }
            if outside_gauge - 1.0 <= GRAZING_GAUGE {
                // The clear end sits on the surface but the blocked end cannot be certified up
                // to it (a grazing exit: the gauge creeps to 1). Sample the stretch in between:
                // a clear sample is an earlier exit to refine; none means we accept this one.
                let stretch = outside - certified;
                let mut earlier = None;
                for k in 1..GRAZING_SAMPLES {
                    let sample = certified + stretch * k as Real / GRAZING_SAMPLES as Real;
                    let (sample_gauge, sample_gradient) =
                        obstacle.gauge_and_gradient(&arc.point(sample));
                    if sample_gauge >= 1.0 {
                        earlier = Some((sample, sample_gauge, sample_gradient));
                        break;
                    }
                }
                *iterations += 1;
                match earlier {
                    None => return Some((outside, outside_gradient, outside)),
                    Some((sample, sample_gauge, sample_gradient)) => {
                        outside = sample;
                        outside_gauge = sample_gauge;
                        outside_gradient = sample_gradient;
                        inside = certified;
                        continue;
                    }
                }
            }
            // Probe from the clear end: Newton where it lands in the bracket, else bisection.
            let outside_slope = outside_gradient.dot(&arc.velocity(outside));
            let newton = outside - (outside_gauge - 1.0) / outside_slope;
            let probe = if outside_slope > 0.0 && newton > certified && newton < outside {
                newton
            } else {
                0.5 * (certified + outside)
            };
            let (probe_gauge, probe_gradient) = obstacle.gauge_and_gradient(&arc.point(probe));
            if probe_gauge >= 1.0 {
                outside = probe;
                outside_gauge = probe_gauge;
                outside_gradient = probe_gradient;
                if probe == newton && uncertified.is_finite() {
                    // Newton from the clear end converges, and the chord certificate applies
                    // to this bracket: it closes as the clear end settles, without Newton
                    // from the blocked end.
                    known = Some((inside, gauge, gradient, reach));
                    continue;
                }
            } else {
                let probe_reach = certified_reach(obstacle, arc, probe, probe_gauge);
                if probe - probe_reach <= certified + JUMP_TOLERANCE
                    || chord_certified(obstacle, arc.length, gauge, probe_gauge, probe - inside)
                {
                    inside = probe;
                    known = Some((probe, probe_gauge, probe_gradient, probe_reach));
                    continue;
                }
            }
            // Newton from the blocked end, kept only where certified.
            let slope = gradient.dot(&arc.velocity(inside));
            let newton = if slope > 0.0 {
                inside + (1.0 - gauge) / slope
            } else {
                Real::INFINITY
            };
            // The gauge is known at `evaluated`, not at `certified` (only certified to stay
            // below 1 up to it): the chord certificate below runs from there.
            let evaluated = inside;
            inside = certified;
            if newton > certified && newton < outside {
                let (trial_gauge, trial_gradient) = obstacle.gauge_and_gradient(&arc.point(newton));
                if trial_gauge >= 1.0 {
                    outside = newton;
                    outside_gauge = trial_gauge;
                    outside_gradient = trial_gradient;
                } else {
                    let trial_reach = certified_reach(obstacle, arc, newton, trial_gauge);
                    if newton - trial_reach <= certified + JUMP_TOLERANCE
                        || chord_certified(
                            obstacle,
                            arc.length,
                            gauge,
                            trial_gauge,
                            newton - evaluated,
                        )
                    {
                        inside = newton;
                        known = Some((newton, trial_gauge, trial_gradient, trial_reach));
                    } else {
                        // Where the gauge is concave along the arc, Newton from the blocked
                        // end lands just short of the exit, too near the surface to certify,
                        // and the blocked end would creep by tiny certified reaches. A point a
                        // little past the next Newton step is then clear: it closes the bracket
                        // from outside, and `uncertified_before_exit` certifies what is left.
                        let trial_slope = trial_gradient.dot(&arc.velocity(newton));
                        if trial_slope > 0.0 {
                            let beyond = newton
                                + 2.0 * (1.0 - trial_gauge) / trial_slope
                                + 0.25 * EXIT_CERTIFICATE;
                            if beyond < outside {
                                let (beyond_gauge, beyond_gradient) =
                                    obstacle.gauge_and_gradient(&arc.point(beyond));
                                if beyond_gauge >= 1.0 {
                                    outside = beyond;
                                    outside_gauge = beyond_gauge;
                                    outside_gradient = beyond_gradient;
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}

/// The result of the constrained search for the nearest clear direction.
enum Search {
    Found(Vector),
    Infeasible,
    /// Not converged; the best clear direction seen, if any.
    Unconverged(Option<Vector>),
}

#[cfg(feature = "dim2")]
impl LinkStepSolver {
    /// 2D: the two arcs from `d`, clockwise and counter-clockwise; the nearer exit wins. Exact.
    fn search(
        &self,
        model: &impl ArcModel,
        anchor: &Point,
        length: Real,
        start: &Vector,
        iterations: &mut u32,
    ) -> Search {
        let mut perpendicular = Vector::new(-start.y, start.x);
        // First the way out of the most violated obstacle (its gauge rising): that exit is
        // usually the nearer (three steps in four of the one-obstacle bench set), and the other
        // walk then stops at it, which costs less than walking on to its own exit.
        if model
            .escape_gradient(&(anchor + start * length))
            .is_some_and(|gradient| gradient.dot(&perpendicular) < 0.0)
        {
            perpendicular = -perpendicular;
        }
        let mut best: Option<(Real, Vector)> = None;
        let mut unconverged = false;
        for turn in [perpendicular, -perpendicular] {
            let arc = Arc::new(*anchor, length, *start, turn);
            let t_max = best.map_or(std::f64::consts::PI, |b| b.0);
            match model.first_exit(&arc, t_max, iterations) {
                Exit::Clear { t, .. } => {
                    if best.is_none_or(|b| t < b.0) {
                        best = Some((t, arc.direction(t)));
                    }
                }
                Exit::Blocked => {}
                Exit::Unconverged => unconverged = true,
            }
        }
        match (best, unconverged) {
            (Some((_, direction)), false) => Search::Found(direction),
            (None, false) => Search::Infeasible,
            (best, true) => Search::Unconverged(best.map(|b| b.1)),
        }
    }
}

#[cfg(feature = "dim3")]
impl LinkStepSolver {
    /// 3D: sample arcs around `d`, keep the shortest exit, refine its direction.
    fn search(
        &self,
        model: &impl ArcModel,
        anchor: &Point,
        length: Real,
        start: &Vector,
        iterations: &mut u32,
    ) -> Search {
        use std::f64::consts::{PI, TAU};
        const MAX_SAMPLES: usize = 256;
        // An orthonormal basis (first, second) of the plane perpendicular to d.
        let least = start.iamin();
        let first = start.cross(&Vector::ith(least, 1.0)).normalize();
        let second = start.cross(&first);
        let turn_at = |psi: Real| {
            let (sin, cos) = psi.sin_cos();
            first * cos + second * sin
        };
        let arc_at = |psi: Real| Arc::new(*anchor, length, *start, turn_at(psi));
        // Start the sampling at the steepest way out of the most violated obstacle.
        let free_point = anchor + start * length;
        let offset = match model.escape_gradient(&free_point) {
            Some(gradient) => {
                let tangential = gradient - start * start.dot(&gradient);
                if tangential.norm() > 1e-12 * gradient.norm() {
                    tangential.dot(&second).atan2(tangential.dot(&first))
                } else {
                    0.0
                }
            }
            None => 0.0,
        };
        // 1. The steepest way out, walked: in a body's usual contact (a shallow penetration of
        //    one obstacle) its exit is close to the answer, and it bounds how far the other
        //    sampled arcs need walking.
        let mut directions = (self.settings.search_directions as usize).min(MAX_SAMPLES / 8);
        let mut spacing = TAU / directions as Real;
        let mut unconverged = false;
        let mut exits = [Real::INFINITY; MAX_SAMPLES];
        let mut obstacles_at = [u32::MAX; MAX_SAMPLES];
        // The samples' exits are coarse (COARSE_CERTIFICATE): certified blocked before these.
        let mut blocked_before = [0.0; MAX_SAMPLES];
        match model.first_exit_coarse(&arc_at(offset), PI, iterations) {
            (Exit::Clear { t, obstacle }, before) => {
                exits[0] = t;
                obstacles_at[0] = obstacle;
                blocked_before[0] = before;
            }
            (Exit::Blocked, _) => {}
            (Exit::Unconverged, _) => unconverged = true,
        }
        // 2. Global: the other sampled arcs, each walked only as far as could matter (a
        //    basin whose sample exits a little later than the best may still refine lower).
        for attempt in 0..2 {
            let cutoff = if exits[0].is_finite() {
                (SAMPLE_SLACK * exits[0] + 1e-3).min(PI)
            } else {
                PI
            };
            // Looking harder (nothing clear at first) is done with certified walks, the steepest
            // arc's again too: an infeasible step must not rest on a coarse certificate.
            let first_sample = if attempt == 0 { 1 } else { 0 };
            for k in first_sample..directions {
                let psi = offset + spacing * k as Real;
                let walked = if attempt == 0 {
                    model.first_exit_coarse(&arc_at(psi), cutoff, iterations)
                } else {
                    as_coarse(model.first_exit(&arc_at(psi), cutoff, iterations))
                };
                match walked {
                    (Exit::Clear { t, obstacle }, before) => {
                        exits[k] = t;
                        obstacles_at[k] = obstacle;
                        blocked_before[k] = before;
                    }
                    (Exit::Blocked, _) => {}
                    (Exit::Unconverged, _) => unconverged = true,
                }
            }
            let found = exits[..directions].iter().any(|t| t.is_finite());
            if found || unconverged || attempt == 1 {
                break;
            }
            // Nothing clear: look harder before calling the step infeasible.
            directions = (directions * 8).min(MAX_SAMPLES);
            spacing = TAU / directions as Real;
        }
        // 3. Refine the three lowest sampled local minima, each from its sample with E''
        //    estimated from its neighbours.
        let mut seeds = [usize::MAX; 3];
        for k in 0..directions {
            let here = exits[k];
            let before = exits[(k + directions - 1) % directions];
            let after = exits[(k + 1) % directions];
            if !(here.is_finite() && here <= before && here <= after) {
                continue;
            }
            let mut slot = k;
            for seed in seeds.iter_mut() {
                if *seed == usize::MAX || exits[slot] < exits[*seed] {
                    std::mem::swap(seed, &mut slot);
                    if slot == usize::MAX {
                        break;
                    }
                }
            }
        }
        let mut best: Option<(Real, Real)> = None;
        for &seed in seeds.iter().filter(|&&k| k != usize::MAX) {
            let psi = offset + spacing * seed as Real;
            // The refinement starts from a certified exit.
            if blocked_before[seed] < exits[seed] {
                let coarse = Exit::Clear {
                    t: exits[seed],
                    obstacle: obstacles_at[seed],
                };
                match model.sharpen_exit(&arc_at(psi), PI, coarse, blocked_before[seed], iterations)
                {
                    Exit::Clear { t, obstacle } => {
                        exits[seed] = t;
                        obstacles_at[seed] = obstacle;
                    }
                    Exit::Blocked => continue,
                    Exit::Unconverged => {
                        unconverged = true;
                        continue;
                    }
                }
            }
            let (before, after) = (
                (seed + directions - 1) % directions,
                (seed + 1) % directions,
            );
            let curvature =
                (exits[before] - 2.0 * exits[seed] + exits[after]) / (spacing * spacing);
            let (t, psi) = self.refine_direction(
                model,
                &arc_at,
                &second,
                &first,
                (exits[seed], psi, obstacles_at[seed]),
                spacing,
                if curvature.is_finite() {
                    curvature
                } else {
                    0.0
                },
                // Seeds come lowest first: a later one is refined only if it may beat the best.
                best.map_or(Real::INFINITY, |b| b.0),
                iterations,
            );
            if best.is_none_or(|b| t < b.0) {
                best = Some((t, psi));
            }
        }
        let Some((best_t, best_psi)) = best else {
            return if unconverged {
                Search::Unconverged(None)
            } else {
                Search::Infeasible
            };
        };
        let direction = arc_at(best_psi).direction(best_t);
        if unconverged {
            Search::Unconverged(Some(direction))
        } else {
            Search::Found(direction)
        }
    }

    /// Minimises the exit angle `E(psi)` near a sampled arc: a bracketed secant (Illinois)
    /// iteration on `E'(psi) = 0`, with `E'` from implicit differentiation at each exit,
    /// `E'(psi) = -(grad g . dx/dpsi) / (grad g . dx/dt)`. The bracket is found by stepping
    /// downhill with growing steps; where `E` has a kink (two obstacles exchanging the exit, a
    /// wedge) the sign change of `E'` is still bracketed and the iteration closes on it.
    ///
    /// `beat` is the lowest exit found so far (infinite for the first seed): the basin is given
    /// up once the tangent at the current point, at the start and on the way down, stays above
    /// that over what is left of the basin (`E(psi) - |E'(psi)|` times the distance to the
    /// neighbouring sample, which is higher). That is a bound where `E` is convex; it need not
    /// be, but on 8,000 cases of the brute-force test the search misses the same 12 cases with
    /// it as without. (The tangents at a bracket's two ends, where they meet, made that 20.)
    #[allow(clippy::too_many_arguments)]
    fn refine_direction(
        &self,
        model: &impl ArcModel,
        arc_at: &dyn Fn(Real) -> Arc,
        second: &Vector,
        first: &Vector,
        start: (Real, Real, u32),
        spacing: Real,
        curvature: Real,
        beat: Real,
        iterations: &mut u32,
    ) -> (Real, Real) {
        use std::f64::consts::PI;
        let slope_at = |t: Real, psi: Real, obstacle: u32| -> Real {
            let arc = arc_at(psi);
            let gradient = model.exit_gradient(obstacle, &arc, t);
            let (sin_psi, cos_psi) = psi.sin_cos();
            let sideways = (second * cos_psi - first * sin_psi) * (arc.length * t.sin());
            let along = gradient.dot(&arc.velocity(t));
            if along > 0.0 {
                -gradient.dot(&sideways) / along
            } else {
                0.0
            }
        };
        // (psi, exit angle, slope) of a probe, or None where the arc does not clear.
        let (t0, psi0, obstacle0) = start;
        // Probes whose exit lies far beyond the start's are of no use: stop walking them.
        let cutoff = (1.5 * t0 + 0.01).min(PI);
        // (psi, exit angle, slope, obstacle left last) of a probe.
        let probe = |psi: Real,
                     hint: Real,
                     iterations: &mut u32|
         -> Option<(Real, Real, Real, u32)> {
            match model.first_exit_near(&arc_at(psi), cutoff, hint, iterations) {
                Exit::Clear { t, obstacle } => Some((psi, t, slope_at(t, psi, obstacle), obstacle)),
                _ => None,
            }
        };
        let mut best = (psi0, t0);
        let mut a = (psi0, t0, slope_at(t0, psi0, obstacle0), obstacle0);
        // E(psi) - E* <= |E'| |psi - psi*|: stop once that bound is below the accuracy asked.
        let (accuracy, refine_tolerance) = model.refine_accuracy();
        if a.2.abs() * spacing < accuracy {
            return (t0, psi0);
        }
        if t0 - a.2.abs() * spacing >= beat {
            return (t0, psi0);
        }
        // Bracket a sign change of E' by stepping downhill, doubling the step until a probe
        // fails (no exit within the cut-off, or no descent: E jumps there), then bisecting
        // towards the failure, which is where the minimum sits when E is discontinuous.
        let direction = -a.2.signum();
        // With E'' estimated, the first step goes a little past the minimum of the parabola
        // (so that the probe brackets it); without, small and doubling.
        let mut step = if curvature > 0.0 {
            (1.5 * a.2.abs() / curvature).clamp(spacing / 64.0, spacing)
        } else {
            spacing / 32.0
        };
        let mut failure: Option<Real> = None; // distance from a.0 to the nearest failed probe
        let mut bracket = None;
        for _ in 0..60 {
            // As at the start: the tangent over what is left of the basin.
            if beat.is_finite() && a.1 - a.2.abs() * (spacing - (a.0 - psi0).abs()) >= beat {
                break;
            }
            if let Some(limit) = failure {
                if limit < refine_tolerance || a.2.abs() * limit < accuracy {
                    break;
                }
                step = 0.5 * limit;
            }
            let psi = a.0 + direction * step;
            // Downhill the exit comes earlier: the current one is a guess just beyond it.
            match probe(psi, a.1, iterations) {
                Some(b) if b.2.signum() != a.2.signum() => {
                    if b.1 < best.1 {
                        best = (b.0, b.1);
                    }
                    bracket = Some((a, b));
                    break;
                }
                Some(b) if b.1 < a.1 => {
                    if b.1 < best.1 {
                        best = (b.0, b.1);
                    }
                    // The secant of E' estimates E'': step a little past its zero when it is
                    // convex there, else double the step.
                    let curvature = (b.2 - a.2) / (b.0 - a.0);
                    a = b;
                    match failure.as_mut() {
                        Some(limit) => *limit -= step,
                        None if curvature > 0.0 => {
                            step = (1.5 * a.2.abs() / curvature).clamp(0.5 * step, spacing);
                        }
                        None => step = (2.0 * step).min(spacing),
                    }
                }
                _ => failure = Some(step),
            }
        }
        let Some((low, high)) = bracket else {
            return (best.1, best.0);
        };
        // Illinois iteration on E' within the bracket: (psi, weighted slope, true slope, exit
        // angle, obstacle left last).
        let mut low = (low.0, low.2, low.2, low.1, low.3);
        let mut high = (high.0, high.2, high.2, high.1, high.3);
        let mut side = 0i8;
        let mut corner_tried = false;
        for _ in 0..self.settings.max_iterations.min(60) {
            let width = (high.0 - low.0).abs();
            if width < refine_tolerance || low.2.abs().min(high.2.abs()) * width < accuracy {
                break;
            }
            // A wedge: the ends leave different obstacles, so E has a kink in between, where
            // the secant only creeps. Solve for the corner (both surfaces on the sphere) by
            // Newton, and keep it where walks just either side of it bracket E' = 0.
            if !corner_tried && low.4 != high.4 {
                corner_tried = true;
                let ends = ((low.0, low.3, low.4), (high.0, high.3, high.4));
                if let Some(psi) = corner(model, arc_at, second, first, ends, iterations) {
                    let toward_high = (high.0 - low.0).signum();
                    let step = 0.25 * refine_tolerance * toward_high;
                    let inside = |x: Real| {
                        (x - low.0) * toward_high > 0.0 && (high.0 - x) * toward_high > 0.0
                    };
                    if inside(psi - step) && inside(psi + step) {
                        let guess = low.3.max(high.3);
                        let before = probe(psi - step, guess, iterations);
                        let after = probe(psi + step, guess, iterations);
                        for c in [before, after].into_iter().flatten() {
                            if c.1 < best.1 {
                                best = (c.0, c.1);
                            }
                        }
                        // Walked probes bracket E' = 0 whether or not they confirm the
                        // corner: keep the first sign change along low, before, after, high.
                        let mut previous = low;
                        for c in [before, after].into_iter().flatten() {
                            let c = (c.0, c.2, c.2, c.1, c.3);
                            if c.2.signum() == low.2.signum() {
                                previous = c;
                            } else {
                                high = c;
                                break;
                            }
                        }
                        low = previous;
                        // Both on one side: E jumps near the corner (the later obstacle covers
                        // the earlier one's exit on one side), not at it. Search outwards from
                        // the corner by growing steps, towards the end the probes are not on.
                        let near_high = (high.0 - psi).abs() <= 2.0 * step.abs();
                        let near_low = (low.0 - psi).abs() <= 2.0 * step.abs();
                        if near_high != near_low {
                            let away = if near_high { -toward_high } else { toward_high };
                            let far = if near_high { low.0 } else { high.0 };
                            let mut offset = 1e-8;
                            while offset < (far - psi).abs() {
                                let Some(c) = probe(psi + away * offset, guess, iterations) else {
                                    break;
                                };
                                if c.1 < best.1 {
                                    best = (c.0, c.1);
                                }
                                let c = (c.0, c.2, c.2, c.1, c.3);
                                let on_high = c.2.signum() == high.2.signum();
                                match (near_high, on_high) {
                                    (true, true) => high = c,
                                    (true, false) => {
                                        low = c;
                                        break;
                                    }
                                    (false, false) => low = c,
                                    (false, true) => {
                                        high = c;
                                        break;
                                    }
                                }
                                offset *= 10.0;
                            }
                        }
                        side = 0;
                        continue;
                    }
                }
            }
            // Once the corner has been tried, ends that leave different obstacles enclose a
            // kink or a jump of E, where secants on E' creep: bisect.
            let secant = if corner_tried && low.4 != high.4 {
                Real::NAN
            } else {
                low.0 - low.1 * (high.0 - low.0) / (high.1 - low.1)
            };
            let (left, right) = (low.0.min(high.0), low.0.max(high.0));
            let margin = 0.05 * width;
            let psi = if !(secant.is_finite() && secant > left && secant < right) {
                0.5 * (low.0 + high.0)
            } else if secant < left + margin {
                // The secant hugs an end: that end is nearly the zero. Twice as far from it
                // brackets the zero tightly, where a midpoint would only halve the bracket.
                left + 2.0 * (secant - left)
            } else if secant > right - margin {
                right - 2.0 * (right - secant)
            } else {
                secant
            };
            // Near a minimum E lies below its chord: the chord's value is a guess just beyond.
            let guess = low.3 + (high.3 - low.3) * (psi - low.0) / (high.0 - low.0);
            let Some(c) = probe(psi, guess, iterations) else {
                break;
            };
            if c.1 < best.1 {
                best = (c.0, c.1);
            }
            if c.2.signum() == low.2.signum() {
                low = (c.0, c.2, c.2, c.1, c.3);
                if side == -1 {
                    high.1 *= 0.5;
                }
                side = -1;
            } else {
                high = (c.0, c.2, c.2, c.1, c.3);
                if side == 1 {
                    low.1 *= 0.5;
                }
                side = 1;
            }
        }
        (best.1, best.0)
    }
}

/// 3D: the direction where two constraints are active at once on the sphere of reach (a
/// wedge's corner), by Newton's method on `(psi, t)` from two exits `(psi, t, obstacle)` that
/// leave different obstacles: `psi` of the corner, or None when the model has no constraint
/// values or Newton does not settle.
#[cfg(feature = "dim3")]
fn corner(
    model: &impl ArcModel,
    arc_at: &dyn Fn(Real) -> Arc,
    second: &Vector,
    first: &Vector,
    ends: ((Real, Real, u32), (Real, Real, u32)),
    iterations: &mut u32,
) -> Option<Real> {
    let ((psi_a, t_a, a), (psi_b, t_b, b)) = ends;
    // Where E jumps (the later obstacle covers the earlier one's exit on one side), the
    // corner lies on the lower branch: start from the lower end, then from the midpoint.
    let lower = if t_a <= t_b {
        (psi_a, t_a)
    } else {
        (psi_b, t_b)
    };
    let middle = (0.5 * (psi_a + psi_b), 0.5 * (t_a + t_b));
    [lower, middle]
        .into_iter()
        .find_map(|start| corner_from(model, arc_at, second, first, (a, b), start, iterations))
}

/// [`corner`]'s Newton iteration on `(psi, t)` from `start`, for obstacles `a` and `b`.
#[cfg(feature = "dim3")]
fn corner_from(
    model: &impl ArcModel,
    arc_at: &dyn Fn(Real) -> Arc,
    second: &Vector,
    first: &Vector,
    (a, b): (u32, u32),
    start: (Real, Real),
    iterations: &mut u32,
) -> Option<Real> {
    let (mut psi, mut t) = start;
    for _ in 0..CORNER_STEPS {
        *iterations += 1;
        let arc = arc_at(psi);
        let (value_a, gradient_a) = model.constraint(a, &arc, t)?;
        let (value_b, gradient_b) = model.constraint(b, &arc, t)?;
        let along = arc.velocity(t);
        let (sin_psi, cos_psi) = psi.sin_cos();
        let sideways = (second * cos_psi - first * sin_psi) * (arc.length * t.sin());
        let (j11, j12) = (gradient_a.dot(&sideways), gradient_a.dot(&along));
        let (j21, j22) = (gradient_b.dot(&sideways), gradient_b.dot(&along));
        let determinant = j11 * j22 - j12 * j21;
        if determinant == 0.0 || determinant.is_nan() {
            return None;
        }
        let d_psi = (-value_a * j22 + value_b * j12) / determinant;
        let d_t = (-value_b * j11 + value_a * j21) / determinant;
        if !(d_psi.is_finite() && d_t.is_finite()) {
            return None;
        }
        psi += d_psi;
        t += d_t;
        if !(t > 0.0 && t < std::f64::consts::PI) {
            return None;
        }
        if d_psi.abs() <= CORNER_TOLERANCE && d_t.abs() <= CORNER_TOLERANCE {
            return Some(psi);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Isometry;
    use crate::random_geometry::{random_rotation, random_unit};
    use crate::Superquadric;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Random convex obstacles about the origin: superquadrics over the whole exponent range,
    /// balls, boxes, capsules and hulls.
    fn random_obstacle(rng: &mut ChaCha8Rng) -> Obstacle {
        random_obstacle_about(rng, &Point::origin())
    }

    /// [`random_obstacle`] about `point` instead of the origin.
    fn random_obstacle_about(rng: &mut ChaCha8Rng, point: &Point) -> Obstacle {
        let centre = point + Vector::from_fn(|_, _| rng.random_range(-0.5..0.5));
        match rng.random_range(0..5) {
            0 | 1 => {
                let semi_axes = Vector::from_fn(|_, _| rng.random_range(0.1..1.5));
                let exponents = [(); crate::math::DIM - 1].map(|_| rng.random_range(0.1..=1.0));
                let pose = Isometry::from_parts(centre.coords.into(), random_rotation(rng));
                Superquadric::new(pose, semi_axes, exponents)
                    .unwrap()
                    .into()
            }
            2 => Obstacle::ball(centre, rng.random_range(0.1..1.5)).unwrap(),
            3 => Obstacle::cuboid(
                Isometry::from_parts(centre.coords.into(), random_rotation(rng)),
                Vector::from_fn(|_, _| rng.random_range(0.1..1.5)),
            )
            .unwrap(),
            _ => {
                let end = centre + random_unit(rng) * rng.random_range(0.1..1.5);
                Obstacle::capsule(centre, end, rng.random_range(0.1..0.8)).unwrap()
            }
        }
    }

    #[test]
    fn the_direction_gauge_bound_is_an_upper_bound_within_a_factor_of_two() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..20_000 {
            let obstacle = random_obstacle(&mut rng);
            let direction = random_unit(&mut rng) * rng.random_range(1e-3..1e3);
            let exact = obstacle.gauge_of_direction(&direction);
            let bound = obstacle.gauge_of_direction_bound(&direction);
            assert!(
                bound >= exact * (1.0 - 1e-15),
                "{bound} < {exact} for {obstacle:?}"
            );
            assert!(
                bound <= 2.0 * exact,
                "{bound} > 2 x {exact} for {obstacle:?}"
            );
        }
    }

    /// A random arc of a random link's sphere of reach and one to four random obstacles, the
    /// first about the arc's start, the others along it: None unless the arc starts blocked and
    /// the anchor is clear.
    fn random_blocked_arc(rng: &mut ChaCha8Rng) -> Option<(Arc, Vec<Obstacle>)> {
        let length = rng.random_range(0.2..3.0);
        let start = random_unit(rng);
        let mut turn = random_unit(rng);
        turn -= start * start.dot(&turn);
        if turn.norm() < 1e-3 {
            return None;
        }
        let arc = Arc::new(Point::origin(), length, start, turn.normalize());
        let mut obstacles = vec![random_obstacle_about(rng, &arc.point(0.0))];
        for _ in 0..rng.random_range(0..=3) {
            let along = arc.point(rng.random_range(0.1..2.5));
            obstacles.push(random_obstacle_about(rng, &along));
        }
        let blocked = |point: &Point| obstacles.iter().any(|o| o.gauge(point) < 1.0);
        (blocked(&arc.point(0.0)) && !blocked(&arc.anchor)).then_some((arc, obstacles))
    }

    /// `first_exit` against dense sampling, on arcs from inside one obstacle past up to three
    /// more strewn along the arc (overlapping, or with gaps between them): the walk's exit is
    /// clear of every obstacle, no sampled point before it is clear (the walk jumps over no
    /// clear stretch), and the gradient it hands back is the exited obstacle's.
    #[test]
    fn the_first_exit_is_clear_and_no_clear_point_comes_before_it() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
        let mut walks = 0;
        while walks < 1_500 {
            let Some((arc, obstacles)) = random_blocked_arc(&mut rng) else {
                continue;
            };
            let blocked = |point: &Point| obstacles.iter().any(|o| o.gauge(point) < 1.0);
            solver.candidates = (0..obstacles.len() as u32).collect();
            let mut iterations = 0;
            let (exit, gradient) = solver.first_exit(
                &obstacles,
                &arc,
                std::f64::consts::PI,
                None,
                None,
                &mut iterations,
            );
            let Exit::Clear { t, obstacle } = exit else {
                continue;
            };
            walks += 1;
            let exit_point = arc.point(t);
            for (index, o) in obstacles.iter().enumerate() {
                let gauge = o.gauge(&exit_point);
                assert!(
                    gauge >= 1.0 - GAUGE_TOLERANCE,
                    "exit {t} inside obstacle {index} (gauge {gauge})"
                );
            }
            let samples = 20_000;
            for k in 0..samples {
                let s = t * k as Real / samples as Real;
                assert!(
                    blocked(&arc.point(s)),
                    "clear at {s}, before the exit {t}, of {obstacles:?}"
                );
            }
            if let Some(gradient) = gradient {
                let expected = obstacles[obstacle as usize]
                    .gauge_and_gradient(&exit_point)
                    .1;
                assert_eq!(gradient, expected, "the exit's gradient");
            }
        }
    }

    /// A walk with the samples' coarse certificate against the certified walk on the same arcs:
    /// the coarse exit is clear, the arc is blocked (densely sampled) before the angle it
    /// reports as certified, the certified exit lies between the two, and resuming from there
    /// with the coarse exit as the hint (what `sharpen_exit` does) gives the certified exit.
    #[cfg(feature = "dim3")]
    #[test]
    fn a_coarse_exit_brackets_the_certified_one_and_sharpens_to_it() {
        let mut rng = ChaCha8Rng::seed_from_u64(14);
        let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
        let (mut walks, mut coarse_gaps) = (0, 0);
        while walks < 1_500 {
            let Some((arc, obstacles)) = random_blocked_arc(&mut rng) else {
                continue;
            };
            let blocked = |point: &Point| obstacles.iter().any(|o| o.gauge(point) < 1.0);
            solver.candidates = (0..obstacles.len() as u32).collect();
            let pi = std::f64::consts::PI;
            let mut iterations = 0;
            let walk = |from: Real, hint: Option<Real>, certificate: Real, iterations: &mut u32| {
                solver.walk(
                    &obstacles,
                    &arc,
                    pi,
                    None,
                    hint,
                    from,
                    certificate,
                    iterations,
                )
            };
            let (certified, _, _) = walk(0.0, None, EXIT_CERTIFICATE, &mut iterations);
            let (coarse, _, blocked_before) = walk(0.0, None, COARSE_CERTIFICATE, &mut iterations);
            let (Exit::Clear { t: exact, .. }, Exit::Clear { t: rough, .. }) = (certified, coarse)
            else {
                continue;
            };
            walks += 1;
            if blocked_before < rough {
                coarse_gaps += 1;
            }
            assert!(
                obstacles
                    .iter()
                    .all(|o| o.gauge(&arc.point(rough)) >= 1.0 - GAUGE_TOLERANCE),
                "the coarse exit {rough} is blocked"
            );
            for k in 0..2_000 {
                let s = blocked_before * k as Real / 2_000.0;
                assert!(
                    blocked(&arc.point(s)),
                    "clear at {s}, before {blocked_before}"
                );
            }
            assert!(
                blocked_before <= exact && exact <= rough + EXIT_CERTIFICATE,
                "certified exit {exact} outside [{blocked_before}, {rough}]"
            );
            let (sharpened, _, _) = walk(
                blocked_before,
                Some(rough),
                EXIT_CERTIFICATE,
                &mut iterations,
            );
            let Exit::Clear { t: sharp, .. } = sharpened else {
                panic!("sharpening [{blocked_before}, {rough}] gave {sharpened:?}");
            };
            assert!(
                (sharp - exact).abs() <= 2.0 * EXIT_CERTIFICATE,
                "sharpened {sharp}, certified {exact}"
            );
        }
        // Most coarse walks stop short of the certified exit: the test sees real brackets.
        assert!(
            coarse_gaps > walks / 2,
            "{coarse_gaps} coarse brackets of {walks}"
        );
    }

    /// `uncertified_before_exit` against dense sampling: every sampled point of the arc from the
    /// inside end up to the uncertified stretch is inside the obstacle.
    #[test]
    fn the_exit_certificate_never_covers_a_clear_point() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let (mut certified, mut tried) = (0, 0);
        while certified < 3_000 {
            tried += 1;
            assert!(
                tried < 1_000_000,
                "too few certificates to test: {certified}"
            );
            let obstacle = random_obstacle(&mut rng);
            let length = rng.random_range(0.2..3.0);
            // An arc from a point inside the obstacle; the anchor anywhere outside.
            let inside_point =
                obstacle.centre() + random_unit(&mut rng) * rng.random_range(0.0..0.5);
            if obstacle.gauge(&inside_point) >= 1.0 {
                continue;
            }
            let start = random_unit(&mut rng);
            let anchor = inside_point - start * length;
            if obstacle.gauge(&anchor) < 1.0 {
                continue;
            }
            let mut turn = random_unit(&mut rng);
            turn -= start * start.dot(&turn);
            if turn.norm() < 1e-3 {
                continue;
            }
            let arc = Arc::new(anchor, length, start, turn.normalize());
            // The first sampled clear point, then points just around the exit.
            let samples = 400;
            let Some(k) = (1..=samples)
                .find(|&k| obstacle.gauge(&arc.point(k as Real * 1.5 / samples as Real)) >= 1.0)
            else {
                continue;
            };
            let outside = k as Real * 1.5 / samples as Real + rng.random_range(0.0..0.01);
            let gauge_outside = obstacle.gauge(&arc.point(outside));
            let inside = rng.random_range(0.0..outside);
            let gauge_inside = obstacle.gauge(&arc.point(inside));
            if gauge_inside >= 1.0 || gauge_outside < 1.0 {
                continue;
            }
            let uncertified = uncertified_before_exit(
                &obstacle,
                length,
                gauge_inside,
                gauge_outside,
                outside - inside,
            );
            let end = outside - uncertified;
            // Only a certificate that reaches past the inside end claims anything.
            if end <= inside || end.is_nan() {
                continue;
            }
            certified += 1;
            for j in 0..=1_000 {
                let t = inside + (end - inside) * j as Real / 1_000.0;
                let gauge = obstacle.gauge(&arc.point(t));
                assert!(
                    gauge < 1.0 + 1e-12,
                    "clear at {t} in [{inside}, {end}] (gauge {gauge}) of {obstacle:?}"
                );
            }
        }
    }
}
