//! The whole-body rule as an [`ArcModel`]: the link's segment keeps a Euclidean distance of at
//! least the body radius from every obstacle.

use super::arc::{Arc, Exit, JOINT_REFINE_TOLERANCE};
use super::bend_limit::BendLimit;
use super::body_probe::BodyProbe;
#[cfg(feature = "dim3")]
use super::cap_certificate::{CapRule, PatchShape, CLEAR_MARGIN};
use super::joint_model::KnownGradient;
#[cfg(feature = "dim3")]
use super::mesh_patch::mesh_reaches_patch;
use super::model::ArcModel;
#[cfg(feature = "dim3")]
use super::one_cover::{DirectionCap, OneCover};
use super::outcome::{LinkStepOutcome, LinkStepStatus};
use super::settings::LinkStepSettings;
use super::{LinkStepSolver, Search, SearchScratch};
use crate::math::{Point, Real, Vector};
use crate::obstacle::Obstacle;
use crate::scene::Scene;
use crate::segment_distance::segment_distance;
#[cfg(feature = "dim3")]
use crate::segment_distance::smallest_gauge_on_segment;
use std::cell::Cell;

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
pub(super) struct BodyModel<'a> {
    pub(super) obstacles: &'a [Obstacle],
    pub(super) candidates: &'a [u32],
    pub(super) anchor: Point,
    #[cfg_attr(feature = "dim2", allow(dead_code))]
    pub(super) length: Real,
    pub(super) radius: Real,
    pub(super) settings: &'a LinkStepSettings,
    /// The normals of the last few distances found (obstacle, end point, normal), the oldest
    /// replaced: a probe starts its warm distance iteration from the normal found for the
    /// nearest end point on the same obstacle (a walk's last probe, or the arcs' common start).
    pub(super) normals: Cell<[Option<(u32, Point, Vector)>; NORMALS_KEPT]>,
    /// The last exit found and its obstacle's gradient there.
    pub(super) last_exit: Cell<Option<KnownGradient>>,
}

/// 3D: probes a nearby exit may spend getting back to a blocked point.
#[cfg(feature = "dim3")]
const NEARBY_BODY_STEPS: usize = 12;

/// How many recent normals a whole-body step keeps to start its distances from.
pub(super) const NORMALS_KEPT: usize = 4;

/// GJK's relative accuracy (parry stops at about 5e-8): a gap this small, relative to the body
/// radius, is as close to the surface as the distance can tell.
pub(super) const BODY_GAP_NOISE: Real = 1e-7;

/// Gaps below this, relative to the link length, count as touching: GJK's own accuracy near a
/// touch.
pub(super) const BODY_GAP_FLOOR: Real = 1e-9;

/// The exit bracket's width (radians) accepted in whole-body mode: GJK's distances are
/// accurate to about 5e-8 relative, so a tighter bracket buys nothing.
pub(super) const BODY_ANGLE_TOLERANCE: Real = 1e-10;

/// A clear end within GJK's noise of the surface is taken as the exit once the bracket is this
/// narrow (radians); wider, the exit could lie well before it (a grazing arc), so bisect on.
pub(super) const BODY_NOISY_WIDTH: Real = 1e-7;

/// The first uncertified step (radians) when looking for the clear end of a blocked stretch.
pub(super) const BODY_FIRST_STEP: Real = 0.02;

impl BodyModel<'_> {
    /// Keeps the last exit found and its obstacle's gradient there: the direction search asks
    /// for that gradient next, and a nearby exit starts from that obstacle.
    fn remember(&self, arc: &Arc, t: Real, obstacle: u32, gradient: Vector) {
        self.last_exit.set(Some(KnownGradient {
            start: arc.start,
            turn: arc.turn,
            t,
            obstacle,
            gradient,
        }));
    }

    /// 3D: an exit of `arc` near `hint` (the exit of a nearby arc): Newton's method on the gap
    /// (distance less radius) of the obstacle left last at that exit, from the hint, taking
    /// iterates on either side while the segment stays apart from the obstacle (the gap is then
    /// a distance, smooth along the arc), until a clear iterate's step is below the tolerance;
    /// kept when no other candidate blocks there. Not certified (the cap certificate answers
    /// for the rest); None where it does not settle (the certified walk then answers).
    #[cfg(feature = "dim3")]
    fn nearby_exit(
        &self,
        arc: &Arc,
        t_max: Real,
        hint: Real,
        iterations: &mut u32,
    ) -> Option<Exit> {
        let active = self.last_exit.get()?.obstacle;
        if active as usize >= self.obstacles.len() {
            return None;
        }
        let tolerance = self.settings.angle_tolerance.max(BODY_ANGLE_TOLERANCE);
        let noise = self.gap_noise();
        let mut t = hint.min(t_max);
        let mut last_clear = None;
        for _ in 0..NEARBY_BODY_STEPS {
            *iterations += 1;
            let (gap, gradient) = match self.probe(active, &arc.point(t), Real::INFINITY) {
                BodyProbe::Clear { gap, gradient } => (gap, gradient),
                BodyProbe::Blocked {
                    gap,
                    gradient: Some(gradient),
                } => (gap, gradient),
                BodyProbe::Blocked {
                    gap,
                    gradient: None,
                } => {
                    // The segment meets the obstacle: no smooth gap here. The exit lies after
                    // this blocked point (before the last clear iterate, if there was one).
                    let mut budget = self.settings.max_iterations;
                    let (exit, gradient) = self
                        .exit_of(
                            active,
                            arc,
                            t,
                            gap,
                            None,
                            t_max,
                            &mut budget,
                            iterations,
                            last_clear,
                        )
                        .ok()??;
                    if self
                        .most_blocking_but(&arc.point(exit), Some(active))
                        .is_some()
                    {
                        return None;
                    }
                    self.remember(arc, exit, active, gradient);
                    return Some(Exit::Clear {
                        t: exit,
                        obstacle: active,
                    });
                }
                BodyProbe::Far => return None,
            };
            let slope = gradient.dot(&arc.velocity(t));
            if slope.is_nan() || slope <= 0.0 {
                return None;
            }
            let step = -gap / slope;
            // Settled: clear, with the end point out of the obstacle too (Newton from the
            // blocked side can land within the gauge's tolerance of the surface, inside).
            let settled = gap >= 0.0 && (step.abs() <= tolerance || gap <= noise);
            if settled && !self.strictly_apart(active, &arc.point(t)) {
                t += tolerance;
                continue;
            }
            if settled {
                if self
                    .most_blocking_but(&arc.point(t), Some(active))
                    .is_some()
                {
                    return None;
                }
                self.remember(arc, t, active, gradient);
                return Some(Exit::Clear {
                    t,
                    obstacle: active,
                });
            }
            if gap >= 0.0 {
                last_clear = Some((t, gap, gradient));
            }
            // From the blocked side, a little past Newton's landing point, to end clear.
            t += if gap < 0.0 { step + tolerance } else { step };
            if !(0.0..=t_max).contains(&t) {
                return None;
            }
        }
        None
    }

    /// Whether the segment to `end` keeps out of obstacle `index` by the letter of the rule
    /// where GJK's distance cannot tell (a touch): with no radius, its gauge never below 1
    /// along the segment (exact: the gauge is convex along it); with one, the end point out.
    #[cfg(feature = "dim3")]
    fn strictly_apart(&self, index: u32, end: &Point) -> bool {
        let obstacle = &self.obstacles[index as usize];
        if self.radius == 0.0 && obstacle.is_convex() {
            smallest_gauge_on_segment(obstacle, &self.anchor, end).0 >= 1.0
        } else {
            obstacle.gauge(end) >= 1.0
        }
    }

    /// GJK's noise in a gap (module constants): a gap within this of zero is not told apart
    /// from a touch.
    #[cfg(feature = "dim3")]
    pub(super) fn gap_noise(&self) -> Real {
        BODY_GAP_NOISE * self.radius + BODY_GAP_FLOOR * self.length()
    }

    /// The link length.
    #[cfg(feature = "dim3")]
    pub(super) fn length(&self) -> Real {
        self.length
    }

    /// The candidate that blocks the segment to `end` furthest (most negative gap), if any.
    pub(super) fn most_blocking(&self, end: &Point) -> Option<(u32, Real, Option<Vector>)> {
        self.most_blocking_but(end, None)
    }

    /// [`most_blocking`](Self::most_blocking) with candidate `known_clear`, if given, taken
    /// as clear without a probe.
    pub(super) fn most_blocking_but(
        &self,
        end: &Point,
        known_clear: Option<u32>,
    ) -> Option<(u32, Real, Option<Vector>)> {
        let mut worst: Option<(u32, Real, Option<Vector>)> = None;
        for &index in self.candidates {
            if Some(index) == known_clear {
                continue;
            }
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
    pub(super) fn exit_of(
        &self,
        index: u32,
        arc: &Arc,
        t: Real,
        gap: Real,
        gradient: Option<Vector>,
        t_max: Real,
        budget: &mut u32,
        iterations: &mut u32,
        known_clear: Option<(Real, Real, Vector)>,
    ) -> Result<Option<(Real, Vector)>, ()> {
        let length = arc.length;
        let tolerance = self.settings.angle_tolerance;
        let t_end = t_max + tolerance;
        let (mut low, mut low_gap, mut low_gradient) = (t, gap, gradient);
        let known_clear = known_clear.filter(|&(clear, _, _)| clear > t && clear <= t_end);
        // 1. A point clear of the obstacle: every blocked probe moves the low end up. Where
        //    neither the certified reach nor Newton says how far (a segment through the obstacle
        //    with both ends outside), the steps grow geometrically.
        let mut growing = BODY_FIRST_STEP;
        let (mut high, mut high_gap, mut high_gradient) = if let Some(clear) = known_clear {
            clear
        } else {
            loop {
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
                return Ok(Some((high, high_gradient)));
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
            match self.exit_of(
                index,
                arc,
                t,
                gap,
                gradient,
                t_max,
                &mut budget,
                iterations,
                None,
            ) {
                Err(()) => return Exit::Unconverged,
                Ok(None) => return Exit::Blocked,
                Ok(Some((exit, gradient))) => {
                    t = exit;
                    self.remember(arc, exit, index, gradient);
                }
            }
        }
        Exit::Unconverged
    }

    #[cfg(feature = "dim3")]
    fn first_exit_near(&self, arc: &Arc, t_max: Real, hint: Real, iterations: &mut u32) -> Exit {
        self.nearby_exit(arc, t_max, hint, iterations)
            .unwrap_or_else(|| self.first_exit(arc, t_max, iterations))
    }

    fn exit_gradient(&self, obstacle: u32, arc: &Arc, t: Real) -> Vector {
        if obstacle as usize >= self.obstacles.len() {
            return Vector::zeros();
        }
        if let Some(known) = self.last_exit.get() {
            let same_arc = known.start == arc.start && known.turn == arc.turn;
            if same_arc && known.t == t && known.obstacle == obstacle {
                return known.gradient;
            }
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

/// 3D: the whole-body rule for the cap certificate: constraint `k` is candidate `k`, its value
/// the segment's certified gap plus GJK's noise, over the link length (below zero only where
/// the segment certainly comes nearer than the radius). For a convex obstacle the blocked
/// directions form a geodesically convex set (the type's docs), so a patch is blocked when
/// its corners and the apex of its bulging edge are; a mesh's gap is 1-Lipschitz in the end
/// point, so the nearest corner's gap bounds it.
#[cfg(feature = "dim3")]
impl CapRule for BodyModel<'_> {
    fn constraint_count(&self) -> usize {
        self.candidates.len()
    }

    fn constraint_of(&self, obstacle: u32) -> u32 {
        self.candidates
            .iter()
            .position(|&index| index == obstacle)
            .unwrap_or(0) as u32
    }

    fn obstacle_of(&self, k: u32) -> u32 {
        self.candidates[k as usize]
    }

    fn may_block(&self, _k: u32, _point: &Point) -> bool {
        // The probe's own box test is the cheap one.
        true
    }

    fn value(&self, k: u32, _direction: &Vector, point: &Point) -> Real {
        let noise = self.gap_noise();
        match self.probe(self.candidates[k as usize], point, noise) {
            BodyProbe::Blocked { gap, .. } | BodyProbe::Clear { gap, .. } => {
                (gap + noise) / self.length()
            }
            BodyProbe::Far => Real::INFINITY,
        }
    }

    fn covers(&self, k: u32, shape: &PatchShape, worst: Real) -> Result<(), (Real, Real)> {
        let index = self.candidates[k as usize];
        let split = (shape.radial, shape.horizontal);
        let obstacle = &self.obstacles[index as usize];
        if !obstacle.is_convex() {
            // The margin the corners' values keep: GJK's noise and the clear margin.
            let reach = self.radius - self.gap_noise() - CLEAR_MARGIN * self.length();
            return if worst + shape.to_corner / shape.length < -CLEAR_MARGIN
                || mesh_reaches_patch(obstacle, &self.anchor, reach, shape)
            {
                Ok(())
            } else {
                Err(split)
            };
        }
        let Some(apex) = shape.apex() else {
            return Ok(());
        };
        let point = self.anchor + apex * shape.length;
        if self.value(k, &apex, &point) < -CLEAR_MARGIN {
            Ok(())
        } else {
            Err(split)
        }
    }

    fn one_cover(&self, k: u32) -> OneCover {
        let index = self.candidates[k as usize];
        if self.obstacles[index as usize].is_convex() {
            OneCover::Cone
        } else {
            OneCover::None
        }
    }

    fn hull_value(&self, _k: u32, _point: &Point) -> Real {
        Real::INFINITY
    }

    /// A ball of radius `R` about `c`, at distance `D` from the anchor: the segment comes
    /// nearer than `r` where it meets the ball of radius `R' = R + r` (here also plus half the
    /// contact tolerance, well within the cap tolerance). Along a ray at angle
    /// `alpha` from the unit vector `w` to `c`, that ball is entered at
    /// `D cos(alpha) - sqrt(R'^2 - D^2 sin(alpha)^2)`, which grows with `alpha`: the blocked
    /// directions are a cap about `w`, out to the tangent cone (`sin = R'/D`) where the
    /// tangent point lies within reach, else to where the end point meets the ball.
    fn blocked_cap(&self, k: u32, anchor: &Point, length: Real) -> Option<DirectionCap> {
        let index = self.candidates[k as usize];
        let (centre, radius) = self.obstacles[index as usize].as_ball()?;
        // Out by half the contact tolerance, inside the band the walk's exits land in: a link
        // that ends exactly at the radius would leave the next link's anchor where GJK cannot
        // tell it from touching, and one further out would no longer count as a contact.
        let half = 0.5 * self.settings.contact_tolerance;
        let margin = if half > 0.0 {
            half.min(self.gap_noise())
        } else {
            self.gap_noise()
        };
        let inflated = radius + self.radius + margin;
        let offset = centre - anchor;
        let distance = offset.norm();
        if distance <= inflated {
            return None;
        }
        let squared_tangent = (distance - inflated) * (distance + inflated);
        let cosine = if squared_tangent <= length * length {
            squared_tangent.sqrt() / distance
        } else {
            (length * length + squared_tangent) / (2.0 * length * distance)
        };
        Some(DirectionCap::from_cosine(offset / distance, cosine))
    }

    fn cap_tolerance(&self) -> Real {
        // The gap's slope in the direction is about the link length: an angle well above the
        // noise over it.
        (16.0 * self.gap_noise() / self.length() + 1e-10).max(self.settings.angle_tolerance)
    }
}

impl LinkStepSolver {
    /// Whole-body mode: the segment from the anchor, not only its end point, keeps clear.
    pub(super) fn solve_body(
        &self,
        scene: &Scene,
        anchor: &Point,
        length: Real,
        start: &Vector,
        limit: Option<BendLimit>,
        scratch: &mut SearchScratch,
    ) -> LinkStepOutcome {
        let radius = self.settings.body_radius;
        let free_point = anchor + start * length;
        // The candidates are those near the capsule (`length + radius`), found by the caller.
        let model = BodyModel {
            obstacles: scene.obstacles(),
            candidates: &self.candidates,
            anchor: *anchor,
            length,
            radius,
            settings: &self.settings,
            normals: Cell::new([None; NORMALS_KEPT]),
            last_exit: Cell::new(None),
        };
        let within_limit = limit.is_none_or(|l| l.allows(start));
        if within_limit {
            if let Some(clearance) = model.free_clearance(&free_point, self.clearance_cutoff) {
                return LinkStepOutcome {
                    position: free_point,
                    status: LinkStepStatus::Free,
                    contacts: Default::default(),
                    clearance,
                    iterations: 0,
                    at_bend_limit: false,
                };
            }
        }
        let mut iterations = 0;
        let mut found = self.search_limited(
            &model,
            limit,
            anchor,
            length,
            start,
            &mut iterations,
            scratch,
        );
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
                    last_exit: Cell::new(None),
                    ..model
                };
                found = self.search_limited(
                    &lowered,
                    limit,
                    anchor,
                    length,
                    start,
                    &mut iterations,
                    scratch,
                );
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
    pub(super) fn body_outcome(
        &self,
        model: &BodyModel<'_>,
        position: Point,
        status: LinkStepStatus,
        iterations: u32,
    ) -> LinkStepOutcome {
        // A candidate whose gap floor is at or above the cutoff cannot lower the smallest
        // clearance a chain keeps: its floor is reported, without a distance; nor one whose
        // distance query stops beyond the cutoff (the cutoff is reported then). Contacts are
        // gaps below the contact tolerance: those stay exact.
        let within = self
            .clearance_cutoff
            .max(self.settings.contact_tolerance)
            .max(0.0);
        let gaps = model.candidates.iter().map(|&index| {
            let floor = model.gap_floor(index, &position);
            if floor >= within {
                return (index, floor);
            }
            let distance = model.distance(index, &position, model.radius + within);
            if distance == Real::INFINITY && within < Real::INFINITY {
                (index, floor.max(within))
            } else {
                (index, distance - model.radius)
            }
        });
        self.collect_outcome(position, status, iterations, gaps)
    }
}
