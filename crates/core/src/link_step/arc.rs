//! Great-circle arcs of a link's sphere of reach, how a walk along one ends, and the certified
//! bounds that let a walk advance: how far a point stays inside an obstacle along the arc.

use crate::math::{Point, Real, Vector};
use crate::obstacle::Obstacle;
use std::cell::Cell;
use std::f64::consts::FRAC_PI_2;

/// A great-circle arc of the link's sphere of reach: `a + l (cos t d + sin t v)`.
#[derive(Clone, Debug)]
pub(super) struct Arc {
    pub(super) anchor: Point,
    pub(super) length: Real,
    pub(super) start: Vector,
    pub(super) turn: Vector,
    /// The last `(t, sin t, cos t)` worked out: a walk asks for the point, the velocity and
    /// the direction at the same angle in turn, and `sin_cos` was a tenth of a step's time.
    pub(super) last_sin_cos: Cell<(Real, Real, Real)>,
}

impl Arc {
    pub(super) fn new(anchor: Point, length: Real, start: Vector, turn: Vector) -> Self {
        Self {
            anchor,
            length,
            start,
            turn,
            last_sin_cos: Cell::new((0.0, 0.0, 1.0)),
        }
    }

    #[inline]
    pub(super) fn sin_cos(&self, t: Real) -> (Real, Real) {
        let (at, sin, cos) = self.last_sin_cos.get();
        if at == t {
            return (sin, cos);
        }
        let (sin, cos) = t.sin_cos();
        self.last_sin_cos.set((t, sin, cos));
        (sin, cos)
    }

    #[inline]
    pub(super) fn direction(&self, t: Real) -> Vector {
        let (sin, cos) = self.sin_cos(t);
        self.start * cos + self.turn * sin
    }

    #[inline]
    pub(super) fn point(&self, t: Real) -> Point {
        self.anchor + self.direction(t) * self.length
    }

    #[inline]
    pub(super) fn velocity(&self, t: Real) -> Vector {
        let (sin, cos) = self.sin_cos(t);
        (self.turn * cos - self.start * sin) * self.length
    }
}

/// Where an arc walk ended.
#[derive(Clone, Copy, Debug)]
// 2D needs only the angle; the 3D refinement differentiates the exit's obstacle.
#[cfg_attr(feature = "dim2", allow(dead_code))]
pub(super) enum Exit {
    /// Clear of every obstacle at angle `t`; `obstacle` is the one left last.
    Clear { t: Real, obstacle: u32 },
    /// Still blocked at the cut-off angle.
    Blocked,
    /// The iteration budget ran out.
    Unconverged,
}

/// The widest clear gap (radians) that a Newton jump may pass over uncertified. Far below the
/// accuracy anyone asks of a link direction, and what makes the jump cheap near an exit.
pub(super) const JUMP_TOLERANCE: Real = 1e-9;

/// Gauge values within this of 1 count as on the surface (clear): a walk that grazes a surface
/// from inside would otherwise creep along it by vanishing certified steps.
pub(super) const GAUGE_TOLERANCE: Real = 1e-12;

/// A clear end this close to the surface counts as converged for the grazing check.
pub(super) const GRAZING_GAUGE: Real = 1e-9;

/// The 3D direction refinement stops when its step in psi is below this (radians).
pub(super) const JOINT_REFINE_TOLERANCE: Real = 1e-10;

/// 3D: Newton steps allowed to the wedge-corner solve, and the step (radians) at which it has
/// converged.
#[cfg(feature = "dim3")]
pub(super) const CORNER_STEPS: usize = 12;
#[cfg(feature = "dim3")]
pub(super) const CORNER_TOLERANCE: Real = 1e-13;

/// Samples that check the last, uncertified stretch before a grazing exit.
pub(super) const GRAZING_SAMPLES: usize = 16;

/// How far along the arc from angle `t` (either way) the point stays inside `obstacle`, given
/// its gauge there: the gauge is a norm about the centre, so
/// `g(x(t + s)) <= g(x(t)) + g(chord)` and the chord `l((cos s - 1) u + sin s w)` has gauge at
/// most `l (s G + s^2 U / 2)` with `G`, `U` (bounds on) the gauges of the unit tangent `w` and
/// radius `u`.
/// The 1/inradius Lipschitz bound is taken too, whichever reaches further.
#[inline]
pub(super) fn certified_reach(obstacle: &Obstacle, arc: &Arc, t: Real, gauge: Real) -> Real {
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
pub(super) fn chord_certified(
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
pub(super) fn uncertified_before_exit(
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
