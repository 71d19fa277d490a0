//! The certified arc walk of the paper's rule: from a blocked direction along an arc to the
//! first direction clear of every candidate.

use super::arc::{
    certified_reach, chord_certified, uncertified_before_exit, Arc, Exit, GAUGE_TOLERANCE,
    GRAZING_GAUGE, GRAZING_SAMPLES, JUMP_TOLERANCE,
};
use super::LinkStepSolver;
use crate::math::{Point, Real, Vector};
use crate::obstacle::Obstacle;
use std::f64::consts::FRAC_PI_2;

/// The candidate violated most at a point: the one that certifies the longest step along
/// an arc before it can let the point out.
#[derive(Clone, Copy, Debug)]
pub(super) struct Violation {
    /// The obstacle (an index into the scene).
    pub(super) obstacle: u32,
    /// Its gauge at the point (below 1).
    pub(super) gauge: Real,
    /// Its gauge's gradient there.
    pub(super) gradient: Vector,
    /// The angle (radians) along any arc through the point that it certainly still blocks.
    pub(super) certified_step: Real,
}

/// The most violated candidate at a point, or None when clear; candidate `known_clear`, if
/// given, is taken as clear there without evaluating it.
#[inline]
pub(super) fn most_violated(
    obstacles: &[Obstacle],
    candidates: &[u32],
    point: &Point,
    length: Real,
    known_clear: Option<u32>,
) -> Option<Violation> {
    let mut best: Option<Violation> = None;
    for &index in candidates {
        if Some(index) == known_clear {
            continue;
        }
        let obstacle = &obstacles[index as usize];
        if !obstacle.aabb().contains_local_point(point) {
            continue;
        }
        let (gauge, gradient) = obstacle.gauge_and_gradient(point);
        keep_most_violated(&mut best, obstacle, index, gauge, gradient, length);
    }
    best
}

/// Takes candidate `index` (`obstacle`, with this gauge and gradient at the point) as `best`
/// when it blocks the point and certifies a longer step than `best` does.
#[inline]
fn keep_most_violated(
    best: &mut Option<Violation>,
    obstacle: &Obstacle,
    index: u32,
    gauge: Real,
    gradient: Vector,
    length: Real,
) {
    if gauge < 1.0 - GAUGE_TOLERANCE {
        // Certified angular step: obstacle `index` still blocks the arc for this long.
        let certified = (1.0 - gauge) * obstacle.inradius() / length;
        if best.is_none_or(|b| certified > b.certified_step) {
            *best = Some(Violation {
                obstacle: index,
                gauge,
                gradient,
                certified_step: certified,
            });
        }
    }
}

/// [`most_violated`], and the gauge and gradient of candidate `of` at the same point (from
/// the same pass; evaluated on its own if `of` is not a candidate).
#[inline]
pub(super) fn most_violated_and_gauge(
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
        keep_most_violated(&mut best, obstacle, index, gauge, gradient, length);
    }
    let gauge_of = gauge_of.unwrap_or_else(|| obstacles[of as usize].gauge_and_gradient(point));
    (best, gauge_of)
}

impl LinkStepSolver {
    /// Walks along `arc` from `t = 0` to the first angle at which the point clears every
    /// candidate, giving up at `t_max`; with a clear exit, the gradient there of the obstacle
    /// left last when the walk has it.
    ///
    /// Invariant: every angle in `[0, t)` is certified blocked. A step advances `t` either by a
    /// certified reach (a bound on the gauge along the arc, see [`certified_reach`]) or by a
    /// Newton jump whose landing point is itself blocked and whose certified reach backwards
    /// meets the certified reach forwards (up to `JUMP_TOLERANCE`): so no clear gap wider than
    /// that is ever jumped over.
    pub(super) fn first_exit(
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
            // Exits reach the accuracy asked: no clear stretch wider than the angle tolerance
            // is left uncertified before one.
            self.settings.angle_tolerance,
            iterations,
        );
        (exit, gradient)
    }

    /// [`first_exit`](Self::first_exit) from angle `from` (the arc is certified blocked before
    /// it), with each obstacle's exit bracketed to `certificate` radians: also returns the
    /// angle before which the arc is certified blocked (the exit itself).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn walk(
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
                        Some((at, index, _)) if at == t => Some(index),
                        _ => None,
                    };
                    let point = arc.point(t);
                    (
                        most_violated(obstacles, candidates, &point, arc.length, known_clear),
                        None,
                    )
                }
            };
            let Some(Violation {
                obstacle: index,
                gauge,
                gradient,
                ..
            }) = violated
            else {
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
                        || blocker.is_some_and(|other| {
                            let reach = certified_reach(
                                &obstacles[other.obstacle as usize],
                                arc,
                                trial,
                                other.gauge,
                            );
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
    /// answer is never more than that angle from the true first exit. The exit is then settled
    /// onto the surface and counts as certified (the angle returned is the exit).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn refine_exit(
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
                // Certified, but the clear end may still sit up to `certificate` past the
                // surface: settle it. Only clear points are ever taken, so the certificate
                // still holds.
                let (exit, gradient) = settle_onto_surface(
                    obstacle,
                    arc,
                    (inside, gauge),
                    (outside, outside_gauge, outside_gradient),
                    tolerance,
                );
                return Some((exit, gradient, exit));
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
                    // Where the gauge creeps to 1 its slope is small, and the clear end may sit
                    // well past the surface even so: settle it (1 in 2,000 random 2D steps
                    // stopped 4e-9 rad late without this).
                    None => {
                        let (exit, gradient) = settle_onto_surface(
                            obstacle,
                            arc,
                            (inside, gauge),
                            (outside, outside_gauge, outside_gradient),
                            tolerance,
                        );
                        return Some((exit, gradient, exit));
                    }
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
                                + 0.25 * certificate;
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

/// Moves the clear end `(t, gauge, gradient)` of an exit bracket onto the surface: Newton from
/// it, then regula falsi against the blocked end `(t, gauge)` once a probe lands blocked, until
/// the step is below `tolerance`. Only clear points are taken.
fn settle_onto_surface(
    obstacle: &Obstacle,
    arc: &Arc,
    blocked_end: (Real, Real),
    clear_end: (Real, Real, Vector),
    tolerance: Real,
) -> (Real, Vector) {
    let (inside, _) = blocked_end;
    let mut blocked = blocked_end;
    let (mut outside, mut outside_gauge, mut outside_gradient) = clear_end;
    for _ in 0..SETTLE_STEPS {
        let slope = outside_gradient.dot(&arc.velocity(outside));
        let candidate = if blocked.0 == inside && slope > 0.0 {
            outside - (outside_gauge - 1.0) / slope
        } else {
            blocked.0 + (1.0 - blocked.1) * (outside - blocked.0) / (outside_gauge - blocked.1)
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
    (outside, outside_gradient)
}

/// Newton and regula-falsi steps that settle an exit onto the surface.
const SETTLE_STEPS: usize = 6;
