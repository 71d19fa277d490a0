//! 3D: caps that one constraint blocks alone, certified without patches.
//!
//! Both work in the gnomonic projection onto the plane tangent to the sphere of directions at
//! the free direction `d` (the frame's axis): the cap of directions within `angle` of `d` is
//! the disc of radius `tan(angle)` about `d`, and great circles are lines. A polygon whose edges
//! touch that disc holds it; its vertices lie at `d + h`, `|h| = tan(angle) / cos(half gap)`.
//!
//! - [`certify_by_one`]: a set of directions that is geodesically convex (a cone from the
//!   anchor over a convex set) holds the cap when it holds such a polygon's vertices; with the
//!   paper's rule, a fan of flat triangles over the cap must also lie inside the obstacle.
//! - [`DirectionCap`]: a ball's blocked directions are a cap themselves, which the search uses
//!   in closed form.

use super::cap_certificate::{CapRule, CapScratch, PolarFrame, CLEAR_MARGIN, FLOOR};
use crate::math::{Real, Vector};

/// A spherical cap of directions: the unit vectors less than `radius` radians from `axis`.
#[derive(Clone, Copy, Debug)]
pub(super) struct DirectionCap {
    pub(super) axis: Vector,
    pub(super) radius: Real,
}

impl DirectionCap {
    /// The cap of directions `u` with `u . axis > cos_radius` (`axis` a unit vector).
    pub(super) fn from_cosine(axis: Vector, cos_radius: Real) -> Self {
        let cos_radius = cos_radius.clamp(-1.0, 1.0);
        // From both sine and cosine: an arc cosine alone loses digits near 0 and pi.
        let sin_radius = ((1.0 - cos_radius) * (1.0 + cos_radius)).sqrt();
        Self {
            axis,
            radius: sin_radius.atan2(cos_radius),
        }
    }
}

/// How one constraint alone can certify a cap ([`certify_by_one`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum OneCover {
    /// Its blocked directions form a geodesically convex set (the whole-body rule on a convex
    /// obstacle): the cap is blocked when its rim is, so a polygon about the rim whose
    /// vertices are blocked certifies it.
    Cone,
    /// The paper's rule on a convex obstacle `O`: a direction is blocked where the segment to
    /// its end point meets `O` (a geodesically convex set, `N`) and the end point is not
    /// beyond `O` (it lies in `conv(O + anchor)`, `Q`); so the cap is blocked when a polygon
    /// about its rim has its vertices' end points inside `O` (which puts them in `N`), and a
    /// polygon about the cap in the tangent plane at the free point lies inside `O` (its hull
    /// with the anchor, inside `Q`, holds the cap).
    ConeAndHull,
    /// Neither (a mesh, a joint limit): only patches certify.
    None,
}

/// Polygon edges about the rim one certificate by one constraint may try.
const ONE_COVER_BUDGET: usize = 256;

/// Tangent points of the first rim polygon (evenly spaced, one at the contact).
const ONE_COVER_SIDES: usize = 8;

/// Whether the cap of gnomonic radius `radius` lies in the hull of constraint `k`'s obstacle
/// and the anchor (`OneCover::ConeAndHull`'s `Q`): a fan of flat triangles from the axis to a
/// polygon about the cap's disc, pushed out from the anchor to the secant of their
/// circumradius (so that each lies beyond the sphere), with its corners inside the obstacle,
/// holds the cap in its hull with the anchor.
fn hull_holds_cap(
    rule: &impl CapRule,
    frame: &PolarFrame,
    radius: Real,
    contact_psi: Real,
    k: u32,
    scratch: &mut CapScratch,
) -> bool {
    use std::f64::consts::{PI, TAU};
    let reach = radius / (PI / ONE_COVER_SIDES as Real).cos();
    let corners: [Vector; ONE_COVER_SIDES] = std::array::from_fn(|side| {
        let psi = contact_psi + TAU * (side as Real + 0.5) / ONE_COVER_SIDES as Real;
        (frame.axis + frame.horizontal(psi) * reach).normalize()
    });
    // The fan is regular about the axis: every triangle's circumcircle has the radius of the
    // first's, whose centre is the normal of its plane.
    let normal = (corners[0] - frame.axis).cross(&(corners[1] - frame.axis));
    let cosine = normal.normalize().dot(&frame.axis).abs();
    if cosine <= 0.0 {
        return false;
    }
    let lift = frame.length / cosine;
    std::iter::once(frame.axis).chain(corners).all(|direction| {
        scratch.evaluations += 1;
        rule.hull_value(k, &(frame.anchor + direction * lift)) < -CLEAR_MARGIN
    })
}

/// Certifies every direction within `angle` (below a right angle) of the frame's axis blocked
/// by constraint `k` alone (`OneCover`), `contact_psi` being the azimuth of the answer's
/// contact: true if it does. Works in the gnomonic projection onto the plane tangent at the
/// axis, where the cap is the disc of radius `tan(angle)` and great circles are lines: a
/// polygon whose edges touch the disc at azimuths `phi_i` has its vertices at the middle
/// azimuths and radius `tan(angle) / cos(half the gap)`, so it holds the disc; where a
/// vertex is not blocked, a tangent point is added between (the vertices near the contact,
/// whose margin is the cap's tolerance, come within about the square of their spacing of the
/// rim).
pub(super) fn certify_by_one(
    rule: &impl CapRule,
    frame: &PolarFrame,
    angle: Real,
    contact_psi: Real,
    k: u32,
    scratch: &mut CapScratch,
) -> bool {
    use std::f64::consts::{FRAC_PI_2, TAU};
    // This certificate's own count: the step's iterations must not depend on what the solver
    // solved before (a run resumed from a state reports what the whole run did).
    scratch.evaluations = 0;
    let kind = rule.one_cover(k);
    if kind == OneCover::None || !(angle > 0.0 && angle < FRAC_PI_2 - 1e-3) {
        return false;
    }
    let radius = angle.tan();
    let gnomonic =
        |psi: Real, reach: Real| (frame.axis + frame.horizontal(psi) * reach).normalize();
    // Q: a fan of flat triangles over the cap, from the axis to a polygon about the rim,
    // pushed out from the anchor until each lies beyond the sphere (by the secant of its
    // circumradius): with the anchor, their hull holds the cap.
    if kind == OneCover::ConeAndHull
        && !hull_holds_cap(rule, frame, radius, contact_psi, k, scratch)
    {
        return false;
    }
    // N (or the convex cone itself): the polygon about the rim, refined where a vertex fails.
    let gap = TAU / ONE_COVER_SIDES as Real;
    let stack = &mut scratch.tangents;
    stack.clear();
    for side in 0..ONE_COVER_SIDES {
        let from = contact_psi + gap * side as Real;
        stack.push((from, from + gap));
    }
    let mut edges = 0;
    while let Some((from, to)) = stack.pop() {
        edges += 1;
        if edges > ONE_COVER_BUDGET {
            return false;
        }
        let half = 0.5 * (to - from);
        let psi = from + half;
        let direction = gnomonic(psi, radius / half.cos());
        let point = frame.anchor + direction * frame.length;
        scratch.evaluations += 1;
        if rule.value(k, &direction, &point) < -CLEAR_MARGIN {
            continue;
        }
        if half <= FLOOR {
            return false;
        }
        stack.push((from, psi));
        stack.push((psi, to));
    }
    true
}
