//! The tolerances that decide whether a state is clear. The link step's answers are clear by
//! them, and every check of a state (the initial chain of a run, a head position, a sub-step's
//! head) uses the same ones, so that every state a run produces is accepted as the start of
//! another.

use crate::math::Real;

/// Gauge values within this of 1 count as on the surface, not inside: a joint at
/// `g >= 1 - GAUGE_TOLERANCE` is clear. (The link step's arc walks stop on the surface to
/// rounding: a joint in contact ends a few 1e-13 either side of `g = 1`.)
pub(crate) const GAUGE_TOLERANCE: Real = 1e-12;

/// Whole body: how far inside the body radius a link may end, per unit of radius and per unit
/// of link length. The link step counts a gap smaller than GJK's relative accuracy (1e-7 of the
/// radius, 1e-9 of the length) as touching, and where every direction looks blocked from an
/// anchor that close it solves again with the radius lowered by twice that, so that a link can
/// end up to twice that inside the radius.
pub(crate) const BODY_RADIUS_TOLERANCE: Real = 2e-7;
/// See [`BODY_RADIUS_TOLERANCE`].
pub(crate) const BODY_LENGTH_TOLERANCE: Real = 2e-9;

/// How far inside `radius` a link of `length` may lie and still count as clear.
#[inline]
pub(crate) fn body_tolerance(radius: Real, length: Real) -> Real {
    BODY_RADIUS_TOLERANCE * radius + BODY_LENGTH_TOLERANCE * length
}
