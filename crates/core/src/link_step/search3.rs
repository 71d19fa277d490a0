//! The 3D direction search: a local descent from the steepest way out, then the certificate
//! that no clear direction lies nearer (or a nearer clear direction to descend from again).
//!
//! 1. The certified walk along the arc from `d` that leaves the most violated obstacle
//!    steepest finds a first exit.
//! 2. [`refine_direction`](LinkStepSolver::refine_direction) moves the arc's azimuth `psi` to a
//!    local minimum of the exit angle `E(psi)` (a safeguarded secant on `E'(psi) = 0`, the
//!    Lagrange condition; a wedge's corner by Newton on both constraints), each probe an exit
//!    near the last one.
//! 3. [`certify_cap`] proves every direction within the answer's angle (less
//!    [`CapRule::cap_tolerance`]) blocked, or hands back a clear direction inside: the walk
//!    along its arc from `d` exits no later, and the descent starts again from there. Each
//!    round lowers the answer's angle by more than the tolerance, so the rounds end.

use super::arc::{Exit, CORNER_STEPS, CORNER_TOLERANCE};
use super::cap_certificate::{certify_cap, CapVerdict, PolarFrame, CLEAR_MARGIN};
use super::model::ArcModel;
use super::one_cover::certify_by_one;
use super::{LinkStepSolver, Search, SearchModel, SearchScratch};
use crate::math::{Point, Real, Vector};

/// Patches one certificate may judge before the step gives up (reported unconverged).
const CAP_BUDGET: usize = 50_000;

/// Certificate rounds a step may take (each lowers the answer's angle, or halves the bracket
/// about it).
const MAX_ROUNDS: usize = 200;

/// A descent that lowers the answer's angle by less than this many cap tolerances starts the
/// bisection.
const STALL: Real = 64.0;

/// A descent whose gain is more than this share of the one before starts the bisection.
const SLOW_DESCENT: Real = 0.3;

/// How much further below the answer each cap of the bisection reaches, at least.
const GALLOP: Real = 4.0;

/// The polish stops once `|E'(psi)|` is below this times `sin(t)` (about the distance of the
/// free direction from the plane of the link and the normal).
const POLISH_TOLERANCE: Real = 1e-14;

/// A second constraint whose value at an answer is below this is near enough for the corner
/// to be tried.
const CORNER_NEAR: Real = 1e-6;

/// Secant steps the polish may take.
const POLISH_STEPS: usize = 12;

/// The azimuth step of the descent's first probes (the spacing of 16 sampled arcs).
const DESCENT_SPACING: Real = std::f64::consts::TAU / 16.0;

/// A local minimum of the exit angle: the arc's azimuth, the exit angle along it and the
/// obstacle left last there.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    psi: Real,
    t: Real,
    obstacle: u32,
}

/// One probe of the descent: the exit angle `t` of the arc at azimuth `psi`, the slope
/// `E'(psi)` there and the obstacle left last.
#[derive(Clone, Copy, Debug)]
struct Probe {
    psi: Real,
    t: Real,
    slope: Real,
    obstacle: u32,
}

impl Probe {
    fn candidate(&self) -> Candidate {
        Candidate {
            psi: self.psi,
            t: self.t,
            obstacle: self.obstacle,
        }
    }
}

/// An end of the descent's Illinois bracket: its probe and the slope the secant weighs it
/// with (halved each time the other end moves twice in a row).
#[derive(Clone, Copy, Debug)]
struct BracketEnd {
    probe: Probe,
    weighted: Real,
}

impl BracketEnd {
    fn at(probe: Probe) -> Self {
        Self {
            probe,
            weighted: probe.slope,
        }
    }
}

impl LinkStepSolver {
    /// 3D: the nearest clear direction to `start` (module docs).
    pub(super) fn search(
        &self,
        model: &impl SearchModel,
        anchor: &Point,
        length: Real,
        start: &Vector,
        iterations: &mut u32,
        scratch: &mut SearchScratch,
    ) -> Search {
        use std::f64::consts::PI;
        if let Some(direction) = out_of_ball(model, anchor, length, start) {
            *iterations += 1;
            return Search::Found(direction);
        }
        let frame = PolarFrame::new(*anchor, length, *start);
        // The steepest way out of the most violated obstacle.
        let free_point = anchor + start * length;
        let escape = model
            .escape_gradient(&free_point)
            .map(|gradient| gradient - start * start.dot(&gradient))
            .filter(|tangential| tangential.norm() > 0.0)
            .map_or(0.0, |tangential| frame.azimuth(&tangential));
        // The descent from the certified first exit of the arc at `psi`, walked up to `t_max`.
        let descend = |psi: Real, t_max: Real, beat: Real, iterations: &mut u32| match model
            .first_exit(&frame.arc(psi), t_max, iterations)
        {
            Exit::Clear { t, obstacle } => {
                let refined = self.refine_direction(
                    model,
                    &frame,
                    Candidate { psi, t, obstacle },
                    beat,
                    iterations,
                );
                let (refined_t, refined_psi) = (refined.t, refined.psi);
                let refined = (refined_t < t).then(|| {
                    // The obstacle left last at the refined exit, for the certificate's hint.
                    let obstacle = match model.first_exit_near(
                        &frame.arc(refined_psi),
                        (refined_t + 1e-9).min(PI),
                        refined_t,
                        iterations,
                    ) {
                        Exit::Clear { obstacle, .. } => obstacle,
                        _ => obstacle,
                    };
                    Candidate {
                        psi: refined_psi,
                        t: refined_t,
                        obstacle,
                    }
                });
                let found = refined.unwrap_or(Candidate { psi, t, obstacle });
                Ok(Some(self.polish(model, &frame, found, iterations)))
            }
            Exit::Blocked => Ok(None),
            Exit::Unconverged => Err(()),
        };
        let mut best = match descend(escape, PI, Real::INFINITY, iterations) {
            Ok(found) => found,
            Err(()) => return Search::Unconverged(None),
        };
        // Every direction nearer than this is certified blocked.
        let mut blocked_within: Real = 0.0;
        let tolerance = model.cap_tolerance();
        let mut bisecting = false;
        let mut settled = false;
        // How far below the answer the bisection's next cap reaches at least (it gallops down
        // from the answer, as the nearest direction is most often just below it), and the last
        // descent's gain.
        let mut gallop = 0.0;
        let mut last_gain = Real::INFINITY;
        for _ in 0..MAX_ROUNDS {
            let (target, psi, hint) = match best {
                Some(b) if bisecting => (
                    (b.t - gallop).max(0.5 * (blocked_within + b.t)),
                    b.psi,
                    model.constraint_of(b.obstacle),
                ),
                Some(b) => (b.t - tolerance, b.psi, model.constraint_of(b.obstacle)),
                None => (PI, escape, 0),
            };
            if best.is_some_and(|b| b.t - blocked_within <= tolerance) {
                settled = true;
                break;
            }
            // Where one obstacle alone holds the cap its certificate is cheap.
            let by_one =
                best.is_some() && certify_by_one(model, &frame, target, psi, hint, scratch);
            *iterations += scratch.evaluations as u32;
            let verdict = if by_one {
                CapVerdict::Blocked
            } else {
                let verdict = certify_cap(model, &frame, target, psi, hint, CAP_BUDGET, scratch);
                *iterations += scratch.patches as u32;
                verdict
            };
            gallop *= GALLOP;
            let clear = match verdict {
                CapVerdict::Blocked => {
                    blocked_within = target;
                    if bisecting {
                        continue;
                    }
                    settled = true;
                    break;
                }
                CapVerdict::ClearAt(direction) => direction,
                CapVerdict::Exhausted => {
                    let direction = best.map(|b| frame.arc(b.psi).direction(b.t));
                    return Search::Unconverged(direction);
                }
            };
            // Clear within the cap: the arc through it exits no later than its angle.
            let psi = frame.azimuth(&clear);
            let theta = frame.polar_angle(&clear);
            if bisecting {
                // The bracket's clear end moves in to the exit of the arc through it.
                let t_max = (theta + 1e-9).min(PI);
                match model.first_exit(&frame.arc(psi), t_max, iterations) {
                    Exit::Clear { t, obstacle } if t < target => {
                        best = Some(Candidate { psi, t, obstacle })
                    }
                    // Clear only to the rule's noise: the bracket is as narrow as it can be.
                    Exit::Clear { t, obstacle } => {
                        if best.is_none_or(|b| t < b.t) {
                            best = Some(Candidate { psi, t, obstacle });
                        }
                        settled = true;
                        break;
                    }
                    // Clear only to the rule's noise (whole body: GJK's), and blocked for the
                    // walk: the answer stands.
                    Exit::Blocked => {
                        settled = true;
                        break;
                    }
                    // The walk ran out of iterations: the certificate's clear direction is
                    // itself the bracket's new clear end.
                    Exit::Unconverged => {
                        best = Some(Candidate {
                            psi,
                            t: theta,
                            obstacle: best.map_or(0, |b| b.obstacle),
                        })
                    }
                }
                continue;
            }
            let beat = best.map_or(Real::INFINITY, |b| b.t);
            let found = match descend(psi, (theta + 1e-9).min(PI), beat, iterations) {
                Ok(Some(found)) => found,
                // Clear only to the rule's noise (whole body: GJK's), and blocked for the walk:
                // the answer found so far stands.
                Ok(None) if best.is_some() => {
                    settled = true;
                    break;
                }
                Ok(None) => {
                    return Search::Unconverged(None);
                }
                // The walk ran out of iterations: the certificate's clear direction is itself
                // nearer than the answer, and the next certificate starts from it.
                Err(()) => Candidate {
                    psi,
                    t: theta,
                    obstacle: best.map_or(0, |b| b.obstacle),
                },
            };
            if let Some(b) = best {
                if found.t >= b.t {
                    // Within the tolerance of the answer (a near tie): it stands.
                    settled = true;
                    break;
                }
                // A descent that barely improves (polar coordinates about `d` degenerate near
                // its antipode, where every arc meets), or whose gains shrink slowly (it creeps
                // along a valley, each restart a fixed share nearer): bisect the angle from now
                // on, from caps just below the answer.
                let gain = b.t - found.t;
                bisecting = gain < STALL * tolerance || gain > SLOW_DESCENT * last_gain;
                gallop = gain.max(GALLOP * tolerance);
                last_gain = gain;
            }
            best = Some(found);
        }
        match (settled, best) {
            (false, best) => Search::Unconverged(best.map(|b| frame.arc(b.psi).direction(b.t))),
            (true, Some(b)) => Search::Found(frame.arc(b.psi).direction(b.t)),
            (true, None) => Search::Infeasible,
        }
    }

    /// Polishes a local minimum of the exit angle to stationarity (the Lagrange condition
    /// `E'(psi) = 0`, which puts the free direction, the link and the obstacle's normal in one
    /// plane): secant steps on `E'` from the candidate and a probe beside it, each probe an exit
    /// near the last. Stops at a kink (the exit changes obstacle: a wedge's corner is left as
    /// the refinement found it) and keeps the most stationary probe that is no later.
    fn polish(
        &self,
        model: &impl SearchModel,
        frame: &PolarFrame,
        candidate: Candidate,
        iterations: &mut u32,
    ) -> Candidate {
        use std::f64::consts::PI;
        let slope = |probe: &Candidate| {
            let arc = frame.arc(probe.psi);
            let gradient = model.exit_gradient(probe.obstacle, &arc, probe.t);
            let sideways = frame.horizontal(probe.psi + std::f64::consts::FRAC_PI_2)
                * (arc.length * probe.t.sin());
            let along = gradient.dot(&arc.velocity(probe.t));
            if along > 0.0 {
                -gradient.dot(&sideways) / along
            } else {
                Real::NAN
            }
        };
        let exit = |psi: Real, hint: Real, iterations: &mut u32| match model.first_exit_near(
            &frame.arc(psi),
            (1.5 * hint + 0.01).min(PI),
            hint,
            iterations,
        ) {
            Exit::Clear { t, obstacle } => Some(Candidate { psi, t, obstacle }),
            _ => None,
        };
        // E'(psi) to this, relative to sin(t), leaves the plane by about 1e-12.
        let tolerance = POLISH_TOLERANCE * candidate.t.sin().max(1e-3);
        let mut best = (candidate, slope(&candidate));
        if best.1.is_nan() || best.1.abs() <= tolerance {
            return candidate;
        }
        let mut a = best;
        let step = (1e-6 * best.1.signum()).clamp(-1e-6, 1e-6);
        let Some(first) = exit(candidate.psi - step, candidate.t, iterations) else {
            return candidate;
        };
        let mut b = (first, slope(&first));
        for _ in 0..POLISH_STEPS {
            let keep = b.0.t <= best.0.t + 1e-15 && b.1.abs() < best.1.abs();
            if keep {
                best = b;
            }
            if b.0.obstacle != a.0.obstacle || b.1.is_nan() || b.1.abs() <= tolerance {
                break;
            }
            let secant = b.0.psi - b.1 * (b.0.psi - a.0.psi) / (b.1 - a.1);
            if !secant.is_finite() || (secant - b.0.psi).abs() < 1e-15 {
                break;
            }
            let Some(next) = exit(secant, b.0.t, iterations) else {
                break;
            };
            a = b;
            b = (next, slope(&next));
        }
        if b.0.t <= best.0.t + 1e-15 && b.1.abs() < best.1.abs() {
            best = b;
        }
        self.onto_corner(model, frame, best.0, iterations)
    }

    /// Where another constraint is nearly active at the answer (a wedge's corner the descent
    /// came within a hair of), the corner itself by Newton's method on both constraints, taken
    /// when it is clear and no later.
    fn onto_corner(
        &self,
        model: &impl SearchModel,
        frame: &PolarFrame,
        candidate: Candidate,
        iterations: &mut u32,
    ) -> Candidate {
        let value_at = |k: u32, psi: Real, t: Real| {
            let direction = frame.arc(psi).direction(t);
            model.value(k, &direction, &(frame.anchor + direction * frame.length))
        };
        let own = model.constraint_of(candidate.obstacle);
        let near = (0..model.constraint_count() as u32)
            .filter(|&k| k != own)
            .map(|k| (k, value_at(k, candidate.psi, candidate.t)))
            // One already touching (the corner reached, or a copy of the same obstacle) needs
            // no Newton.
            .filter(|&(_, value)| value > CLEAR_MARGIN && value < CORNER_NEAR)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let Some((other, _)) = near else {
            return candidate;
        };
        let pair = (candidate.obstacle, model.obstacle_of(other));
        let start = (candidate.psi, candidate.t);
        let found = corner_from(model, frame, pair, start, iterations);
        let Some((psi, t)) = found else {
            return candidate;
        };
        let clear =
            (0..model.constraint_count() as u32).all(|k| value_at(k, psi, t) >= -CLEAR_MARGIN);
        if clear && t <= candidate.t + 1e-15 {
            Candidate {
                psi,
                t,
                obstacle: candidate.obstacle,
            }
        } else {
            candidate
        }
    }

    /// Minimises the exit angle `E(psi)` near the descent's first exit `start`: a bracketed
    /// secant (Illinois) iteration on `E'(psi) = 0`, with `E'` from implicit differentiation at
    /// each exit, `E'(psi) = -(grad g . dx/dpsi) / (grad g . dx/dt)`. The bracket is found by
    /// stepping downhill with growing steps; where `E` has a kink (two obstacles exchanging the
    /// exit, a wedge) the sign change of `E'` is still bracketed and the iteration closes on it.
    /// Returns the lowest exit seen.
    ///
    /// `beat` is the lowest exit found so far (infinite for the first seed): the basin is given
    /// up once the tangent at the current point, at the start and on the way down, stays above
    /// that over what is left of the basin (`E(psi) - |E'(psi)|` times the distance to the
    /// neighbouring sample, which is higher). That is a bound where `E` is convex; it need not
    /// be, but on 8,000 cases of the brute-force test the search misses the same 12 cases with
    /// it as without. (The tangents at a bracket's two ends, where they meet, made that 20.)
    fn refine_direction(
        &self,
        model: &impl ArcModel,
        frame: &PolarFrame,
        start: Candidate,
        beat: Real,
        iterations: &mut u32,
    ) -> Candidate {
        use std::f64::consts::PI;
        let spacing = DESCENT_SPACING;
        let slope_at = |t: Real, psi: Real, obstacle: u32| -> Real {
            let arc = frame.arc(psi);
            let gradient = model.exit_gradient(obstacle, &arc, t);
            let sideways = frame.turn(psi) * (arc.length * t.sin());
            let along = gradient.dot(&arc.velocity(t));
            if along > 0.0 {
                -gradient.dot(&sideways) / along
            } else {
                0.0
            }
        };
        // Probes whose exit lies far beyond the start's are of no use: stop walking them.
        let cutoff = (1.5 * start.t + 0.01).min(PI);
        // The exit of the arc at `psi` and the slope there, or None where the arc does not
        // clear.
        let probe = |psi: Real, hint: Real, iterations: &mut u32| -> Option<Probe> {
            match model.first_exit_near(&frame.arc(psi), cutoff, hint, iterations) {
                Exit::Clear { t, obstacle } => Some(Probe {
                    psi,
                    t,
                    slope: slope_at(t, psi, obstacle),
                    obstacle,
                }),
                _ => None,
            }
        };
        let mut best = start;
        let keep = |best: &mut Candidate, probe: &Probe| {
            if probe.t < best.t {
                *best = probe.candidate();
            }
        };
        let mut a = Probe {
            psi: start.psi,
            t: start.t,
            slope: slope_at(start.t, start.psi, start.obstacle),
            obstacle: start.obstacle,
        };
        // E(psi) - E* <= |E'| |psi - psi*|: stop once that bound is below the accuracy asked.
        let (accuracy, refine_tolerance) = model.refine_accuracy();
        if a.slope.abs() * spacing < accuracy {
            return start;
        }
        if start.t - a.slope.abs() * spacing >= beat {
            return start;
        }
        // Bracket a sign change of E' by stepping downhill, doubling the step until a probe
        // fails (no exit within the cut-off, or no descent: E jumps there), then bisecting
        // towards the failure, which is where the minimum sits when E is discontinuous.
        let direction = -a.slope.signum();
        let mut step = spacing / 32.0;
        let mut failure: Option<Real> = None; // distance from a.psi to the nearest failed probe
        let mut bracket = None;
        for _ in 0..60 {
            // As at the start: the tangent over what is left of the basin.
            if beat.is_finite()
                && a.t - a.slope.abs() * (spacing - (a.psi - start.psi).abs()) >= beat
            {
                break;
            }
            if let Some(limit) = failure {
                if limit < refine_tolerance || a.slope.abs() * limit < accuracy {
                    break;
                }
                step = 0.5 * limit;
            }
            let psi = a.psi + direction * step;
            // Downhill the exit comes earlier: the current one is a guess just beyond it.
            match probe(psi, a.t, iterations) {
                Some(b) if b.slope.signum() != a.slope.signum() => {
                    keep(&mut best, &b);
                    bracket = Some((a, b));
                    break;
                }
                Some(b) if b.t < a.t => {
                    keep(&mut best, &b);
                    // The secant of E' estimates E'': step a little past its zero when it is
                    // convex there, else double the step.
                    let curvature = (b.slope - a.slope) / (b.psi - a.psi);
                    a = b;
                    match failure.as_mut() {
                        Some(limit) => *limit -= step,
                        None if curvature > 0.0 => {
                            step = (1.5 * a.slope.abs() / curvature).clamp(0.5 * step, spacing);
                        }
                        None => step = (2.0 * step).min(spacing),
                    }
                }
                _ => failure = Some(step),
            }
        }
        let Some((low, high)) = bracket else {
            return best;
        };
        // Illinois iteration on E' within the bracket, each end with its weighted slope.
        let mut low = BracketEnd::at(low);
        let mut high = BracketEnd::at(high);
        let mut side = 0i8;
        let mut corner_tried = false;
        for _ in 0..self.settings.max_iterations.min(60) {
            let width = (high.probe.psi - low.probe.psi).abs();
            if width < refine_tolerance
                || low.probe.slope.abs().min(high.probe.slope.abs()) * width < accuracy
            {
                break;
            }
            // A wedge: the ends leave different obstacles, so E has a kink in between, where
            // the secant only creeps. Solve for the corner (both surfaces on the sphere) by
            // Newton, and keep it where walks just either side of it bracket E' = 0.
            if !corner_tried && low.probe.obstacle != high.probe.obstacle {
                corner_tried = true;
                if let Some(psi) = corner(model, frame, (&low.probe, &high.probe), iterations) {
                    let toward_high = (high.probe.psi - low.probe.psi).signum();
                    let step = 0.25 * refine_tolerance * toward_high;
                    let inside = |x: Real| {
                        (x - low.probe.psi) * toward_high > 0.0
                            && (high.probe.psi - x) * toward_high > 0.0
                    };
                    if inside(psi - step) && inside(psi + step) {
                        let guess = low.probe.t.max(high.probe.t);
                        let before = probe(psi - step, guess, iterations);
                        let after = probe(psi + step, guess, iterations);
                        for c in [before, after].iter().flatten() {
                            keep(&mut best, c);
                        }
                        // Walked probes bracket E' = 0 whether or not they confirm the
                        // corner: keep the first sign change along low, before, after, high.
                        let mut previous = low;
                        for c in [before, after].into_iter().flatten() {
                            if c.slope.signum() == low.probe.slope.signum() {
                                previous = BracketEnd::at(c);
                            } else {
                                high = BracketEnd::at(c);
                                break;
                            }
                        }
                        low = previous;
                        // Both on one side: E jumps near the corner (the later obstacle covers
                        // the earlier one's exit on one side), not at it. Search outwards from
                        // the corner by growing steps, towards the end the probes are not on.
                        let near_high = (high.probe.psi - psi).abs() <= 2.0 * step.abs();
                        let near_low = (low.probe.psi - psi).abs() <= 2.0 * step.abs();
                        if near_high != near_low {
                            let away = if near_high { -toward_high } else { toward_high };
                            let far = if near_high {
                                low.probe.psi
                            } else {
                                high.probe.psi
                            };
                            let mut offset = 1e-8;
                            while offset < (far - psi).abs() {
                                let Some(c) = probe(psi + away * offset, guess, iterations) else {
                                    break;
                                };
                                keep(&mut best, &c);
                                let on_high = c.slope.signum() == high.probe.slope.signum();
                                let c = BracketEnd::at(c);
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
            let secant = if corner_tried && low.probe.obstacle != high.probe.obstacle {
                Real::NAN
            } else {
                low.probe.psi
                    - low.weighted * (high.probe.psi - low.probe.psi)
                        / (high.weighted - low.weighted)
            };
            let (left, right) = (
                low.probe.psi.min(high.probe.psi),
                low.probe.psi.max(high.probe.psi),
            );
            let margin = 0.05 * width;
            let psi = if !(secant.is_finite() && secant > left && secant < right) {
                0.5 * (low.probe.psi + high.probe.psi)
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
            let guess = low.probe.t
                + (high.probe.t - low.probe.t) * (psi - low.probe.psi)
                    / (high.probe.psi - low.probe.psi);
            let Some(c) = probe(psi, guess, iterations) else {
                break;
            };
            keep(&mut best, &c);
            if c.slope.signum() == low.probe.slope.signum() {
                low = BracketEnd::at(c);
                if side == -1 {
                    high.weighted *= 0.5;
                }
                side = -1;
            } else {
                high = BracketEnd::at(c);
                if side == 1 {
                    low.weighted *= 0.5;
                }
                side = 1;
            }
        }
        best
    }
}

/// The nearest direction out of the blocked cap of a ball (`CapRule::blocked_cap`) that holds
/// the free direction `start`, when it is clear of every constraint: every nearer direction
/// lies in that cap, so it is the answer, certified without a search or patches. Where several
/// such caps hold `start`, the one whose rim lies furthest from it. None where no cap holds
/// `start`, where `start` is within about 1e-9 radians of its cap's axis (every direction on
/// the rim is then about as near), or where the rim's nearest direction is blocked by another
/// constraint.
fn out_of_ball(
    model: &impl SearchModel,
    anchor: &Point,
    length: Real,
    start: &Vector,
) -> Option<Vector> {
    let mut nearest: Option<(Real, Vector)> = None;
    for k in 0..model.constraint_count() as u32 {
        let Some(cap) = model.blocked_cap(k, anchor, length) else {
            continue;
        };
        let cosine = start.dot(&cap.axis);
        let sideways = start - cap.axis * cosine;
        let sine = sideways.norm();
        let to_rim = cap.radius - sine.atan2(cosine);
        if to_rim <= 0.0 {
            continue;
        }
        if sine < 1e-9 {
            return None;
        }
        if nearest.is_none_or(|(furthest, _)| to_rim > furthest) {
            let (sin_radius, cos_radius) = cap.radius.sin_cos();
            let direction = cap.axis * cos_radius + sideways * (sin_radius / sine);
            nearest = Some((to_rim, direction.normalize()));
        }
    }
    let (_, direction) = nearest?;
    let point = anchor + direction * length;
    (0..model.constraint_count() as u32)
        .all(|k| model.value(k, &direction, &point) >= -CLEAR_MARGIN)
        .then_some(direction)
}

/// 3D: the direction where two constraints are active at once on the sphere of reach (a
/// wedge's corner), by Newton's method on `(psi, t)` from two exits that leave different
/// obstacles: `psi` of the corner, or None when the model has no constraint values or Newton
/// does not settle.
fn corner(
    model: &impl ArcModel,
    frame: &PolarFrame,
    (a, b): (&Probe, &Probe),
    iterations: &mut u32,
) -> Option<Real> {
    // Where E jumps (the later obstacle covers the earlier one's exit on one side), the
    // corner lies on the lower branch: start from the lower end, then from the midpoint.
    let lower = if a.t <= b.t {
        (a.psi, a.t)
    } else {
        (b.psi, b.t)
    };
    let middle = (0.5 * (a.psi + b.psi), 0.5 * (a.t + b.t));
    [lower, middle]
        .into_iter()
        .find_map(|start| corner_from(model, frame, (a.obstacle, b.obstacle), start, iterations))
        .map(|(psi, _)| psi)
}

/// [`corner`]'s Newton iteration on `(psi, t)` from `start`, for obstacles `a` and `b`.
fn corner_from(
    model: &impl ArcModel,
    frame: &PolarFrame,
    (a, b): (u32, u32),
    start: (Real, Real),
    iterations: &mut u32,
) -> Option<(Real, Real)> {
    let (mut psi, mut t) = start;
    for _ in 0..CORNER_STEPS {
        *iterations += 1;
        let arc = frame.arc(psi);
        let (value_a, gradient_a) = model.constraint(a, &arc, t)?;
        let (value_b, gradient_b) = model.constraint(b, &arc, t)?;
        let along = arc.velocity(t);
        let sideways = frame.turn(psi) * (arc.length * t.sin());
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
            return Some((psi, t));
        }
    }
    None
}
