//! Exact Euclidean distance between a segment (a link of the body) and an obstacle, by parry's
//! GJK on the obstacle's support map ([`Obstacle`] implements parry's `SupportMap`; a mesh is
//! taken facet by facet).
//!
//! The distance handed back is a *certified lower bound*: for a unit normal `n`, the gap
//! between the segment and the obstacle's supporting plane, `min(n . start, n . end) - h(n)`
//! with `h` the support function. Any unit `n` gives a lower bound of the distance, and a
//! nearly optimal `n` makes it tight, so a segment reported at distance `>= r` really is.
//!
//! GJK stops once its bounds agree to about 5e-8, but the normal it ends with can be further
//! off than that suggests: on the paper's 3D scene its bound fell 9.4e-7 below the true
//! distance of 0.1 (`tests/whole_body.rs`' reference). For superquadrics and balls, whose
//! support point moves smoothly with the direction, GJK's normal is therefore polished by the
//! warm iteration below ([`warm_segment_distance`]: a surface point gives an upper bound, and
//! the normal is refined until the bounds agree to 1e-12), which the whole-body walk also uses
//! on its own, started from the normal of the probe before. A capsule's distance is the
//! distance to its axis less its radius, in closed form.

use crate::math::parry::query::gjk::{self, CSOPoint, GJKResult, VoronoiSimplex};
use crate::math::parry::shape::{Segment, SupportMap};
use crate::math::{Aabb, Isometry, Point, Real, Vector};
use crate::obstacle::Obstacle;

/// The distance between a segment and an obstacle, as [`segment_distance`] finds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SegmentDistance {
    /// Farther than the `max_distance` asked about (no witness computed).
    Beyond,
    /// Apart, at a distance of at least `distance` (a certified lower bound: within 1e-12
    /// relative of the true distance for superquadrics and balls, exact to rounding for
    /// capsules (a closed form), and, where GJK's answer could not be polished or for other
    /// shapes, within GJK's accuracy, about 5e-8 relative and at times more).
    Apart {
        /// The certified lower bound of the distance.
        distance: Real,
        /// Unit normal from the obstacle towards the segment, in world coordinates.
        normal: Vector,
        /// Where on the segment the closest point lies: 0 at `start`, 1 at `end`.
        witness: Real,
    },
    /// The segment touches or enters the obstacle.
    Intersecting,
}

impl SegmentDistance {
    /// The distance if the segment is apart (infinity beyond `max_distance`, zero if
    /// intersecting).
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point, query::{segment_distance, SegmentDistance}};
    /// let disc = Obstacle::ball(Point::origin(), 1.0).unwrap();
    /// let far = segment_distance(&disc, &Point::new(5.0, -1.0), &Point::new(5.0, 1.0), 1.0);
    /// assert_eq!(far, SegmentDistance::Beyond);
    /// assert_eq!(far.distance(), f64::INFINITY);
    /// ```
    pub fn distance(&self) -> Real {
        match self {
            SegmentDistance::Beyond => Real::INFINITY,
            SegmentDistance::Apart { distance, .. } => *distance,
            SegmentDistance::Intersecting => 0.0,
        }
    }
}

/// The Euclidean distance from the segment `start`–`end` to `obstacle`, or
/// [`SegmentDistance::Beyond`] when it exceeds `max_distance` (pass `f64::INFINITY` to always
/// get it). A segment of zero length is a point.
///
/// ```
/// # use hypersnake2d::{Obstacle, Point, Superquadric, query::{segment_distance, SegmentDistance}};
/// let disc: Obstacle = Superquadric::superellipse(Point::origin(), 0.0, [1.0, 1.0], 1.0).unwrap().into();
/// // A segment passing 2 above the centre of the unit disc: distance 1, closest at its middle.
/// let found = segment_distance(&disc, &Point::new(-3.0, 2.0), &Point::new(3.0, 2.0), f64::INFINITY);
/// let SegmentDistance::Apart { distance, witness, .. } = found else { panic!() };
/// assert!((distance - 1.0).abs() < 1e-9 && distance <= 1.0);
/// assert!((witness - 0.5).abs() < 1e-6);
/// let through = segment_distance(&disc, &Point::new(-3.0, 0.5), &Point::new(3.0, 0.5), 1.0);
/// assert_eq!(through, SegmentDistance::Intersecting);
/// ```
pub fn segment_distance(
    obstacle: &Obstacle,
    start: &Point,
    end: &Point,
    max_distance: Real,
) -> SegmentDistance {
    // Work in the obstacle's frame: the obstacle's pose drops out of GJK.
    let pose = obstacle.pose();
    let local_start = pose.inverse_transform_point(start);
    let local_end = pose.inverse_transform_point(end);
    if !obstacle.is_convex() {
        return boundary_segment_distance(obstacle, &local_start, &local_end, max_distance);
    }
    if let Some(capsule) = obstacle.as_capsule() {
        let found = capsule_segment_distance(capsule, &local_start, &local_end, max_distance);
        return to_world(found, pose);
    }
    let found = gjk_segment_distance(
        obstacle,
        |normal| obstacle.local_support_value(normal),
        &local_start,
        &local_end,
        max_distance,
    );
    let polished = match found {
        SegmentDistance::Apart { normal, .. } if obstacle.has_smooth_support() => {
            warm_obstacle_distance(obstacle, &local_start, &local_end, max_distance, normal)
                .map_or(found, |(polished, _, _)| polished)
        }
        _ => found,
    };
    to_world(polished, pose)
}

/// [`segment_distance`] for an obstacle whose support point moves smoothly with the direction
/// (a superquadric or a ball), iterated from `normal_guess` (world frame, from the obstacle
/// towards the segment: the normal found for a nearby segment) or else from the direction of
/// the segment's middle; with the distance, the upper bound found (infinite when beyond
/// `max_distance`) and the normal that certifies it (world frame). Certified as GJK's answer
/// is (module docs), and tighter: the two bounds agree to `RELATIVE_ACCURACY` (near a touch,
/// `ABSOLUTE_ACCURACY` of the segment's length), where GJK's agree to 4.7e-8. [`Unsettled`]
/// where the iteration does not settle within a few steps, the segment may meet the obstacle,
/// or the obstacle is of another kind: GJK, or the gauge along the segment, then decides.
///
/// In a whole-body walk each probe's segment is close to one already measured, and this
/// settles most probes in one to three iterations (a support point and one or two gauges
/// each) where GJK, whose convergence on a curved surface is linear, takes about 35 support
/// points (on the benches' superquadrics).
pub(crate) fn warm_segment_distance(
    obstacle: &Obstacle,
    start: &Point,
    end: &Point,
    max_distance: Real,
    normal_guess: Option<&Vector>,
) -> Result<(SegmentDistance, Real, Vector), Unsettled> {
    let pose = obstacle.pose();
    if let Some(capsule) = obstacle.as_capsule() {
        let local_start = pose.inverse_transform_point(start);
        let local_end = pose.inverse_transform_point(end);
        let found = capsule_segment_distance(capsule, &local_start, &local_end, max_distance);
        let normal = match found {
            SegmentDistance::Apart { normal, .. } => pose.rotation * normal,
            _ => Vector::zeros(),
        };
        return Ok((to_world(found, pose), found.distance(), normal));
    }
    if !obstacle.has_smooth_support() {
        return Err(Unsettled { may_meet: false });
    }
    let local_start = pose.inverse_transform_point(start);
    let local_end = pose.inverse_transform_point(end);
    let start_normal = match normal_guess {
        Some(normal) => pose.inverse_transform_vector(normal),
        None => nalgebra::center(&local_start, &local_end).coords,
    };
    let (found, upper, normal) = warm_obstacle_distance(
        obstacle,
        &local_start,
        &local_end,
        max_distance,
        start_normal,
    )?;
    Ok((to_world(found, pose), upper, pose.rotation * normal))
}

/// [`warm_local_distance`] on a smooth obstacle, in its frame.
fn warm_obstacle_distance(
    obstacle: &Obstacle,
    local_start: &Point,
    local_end: &Point,
    max_distance: Real,
    start_normal: Vector,
) -> Result<(SegmentDistance, Real, Vector), Unsettled> {
    warm_local_distance(
        |normal| obstacle.local_smooth_support(normal),
        |point| obstacle.local_smooth_gauge(point),
        local_start,
        local_end,
        max_distance,
        start_normal,
    )
}

/// A capsule's distance in closed form, in its frame: the distance between the segment and the
/// capsule's axis, less its radius (exact to rounding; GJK's bound on the rounded shape fell up
/// to 5e-8 short of it, which a body touching the capsule took for a blocked start).
fn capsule_segment_distance(
    capsule: &crate::math::parry::shape::Capsule,
    local_start: &Point,
    local_end: &Point,
    max_distance: Real,
) -> SegmentDistance {
    use crate::math::parry::query::closest_points::closest_points_segment_segment_with_locations_nD;
    use crate::math::parry::shape::SegmentPointLocation;
    let (a, b) = (&capsule.segment.a, &capsule.segment.b);
    let (on_link, on_axis) =
        closest_points_segment_segment_with_locations_nD((local_start, local_end), (a, b));
    let parameter = |location: SegmentPointLocation| match location {
        SegmentPointLocation::OnVertex(0) => 0.0,
        SegmentPointLocation::OnVertex(_) => 1.0,
        SegmentPointLocation::OnEdge([_, to_end]) => to_end,
    };
    let (witness, along_axis) = (parameter(on_link), parameter(on_axis));
    let link_point = local_start + (local_end - local_start) * witness;
    let axis_point = a + (b - a) * along_axis;
    let between = link_point - axis_point;
    let centre_distance = between.norm();
    let distance = centre_distance - capsule.radius;
    if distance.is_nan() || distance <= 0.0 {
        SegmentDistance::Intersecting
    } else if distance > max_distance {
        SegmentDistance::Beyond
    } else {
        SegmentDistance::Apart {
            distance,
            normal: between / centre_distance,
            witness,
        }
    }
}

fn to_world(found: SegmentDistance, pose: &Isometry) -> SegmentDistance {
    match found {
        SegmentDistance::Apart {
            distance,
            normal,
            witness,
        } => SegmentDistance::Apart {
            distance,
            normal: pose.rotation * normal,
            witness,
        },
        other => other,
    }
}

/// A closed mesh (3D) or polygon (2D) as a solid: the segment keeps out of it when it keeps
/// out of every facet or edge (convex, so GJK's certified bound holds for each) and does not
/// lie wholly inside. parry's distance to the whole boundary (a best-first walk of its BVH)
/// first bounds which parts can be nearest.
fn boundary_segment_distance(
    obstacle: &Obstacle,
    local_start: &Point,
    local_end: &Point,
    max_distance: Real,
) -> SegmentDistance {
    use crate::math::parry::bounding_volume::BoundingVolume;
    use crate::math::parry::query;
    #[cfg(feature = "dim3")]
    let Some(boundary) = obstacle.as_mesh() else {
        return SegmentDistance::Beyond;
    };
    #[cfg(feature = "dim2")]
    let Some(boundary) = obstacle.as_polygon() else {
        return SegmentDistance::Beyond;
    };
    let inside = || obstacle.contains(&(obstacle.pose() * local_start));
    let segment = Segment::new(*local_start, *local_end);
    let identity = Isometry::identity();
    let surface =
        query::distance(&identity, &segment, &identity, boundary).unwrap_or(Real::INFINITY);
    // GJK's relative accuracy is ~5e-8: the slack keeps every part that could be nearest.
    let reach = (surface * (1.0 + 1e-6) + 1e-12 * obstacle.inradius()).min(max_distance.min(1e300));
    if surface > max_distance {
        return if inside() {
            SegmentDistance::Intersecting
        } else {
            SegmentDistance::Beyond
        };
    }
    let query_box =
        Aabb::new(local_start.inf(local_end), local_start.sup(local_end)).loosened(reach);
    let mut nearest = SegmentDistance::Beyond;
    for index in boundary.bvh().intersect_aabb(&query_box) {
        #[cfg(feature = "dim3")]
        let part = boundary.triangle(index);
        #[cfg(feature = "dim3")]
        let corners = [part.a, part.b, part.c];
        #[cfg(feature = "dim2")]
        let part = boundary.segment(index);
        #[cfg(feature = "dim2")]
        let corners = [part.a, part.b];
        let support = |normal: &Vector| {
            corners
                .iter()
                .map(|vertex| normal.dot(&vertex.coords))
                .fold(Real::NEG_INFINITY, Real::max)
        };
        let found = gjk_segment_distance(&part, support, local_start, local_end, max_distance);
        if found == SegmentDistance::Intersecting {
            return found;
        }
        if found.distance() < nearest.distance() {
            nearest = found;
        }
    }
    // No part is met: the segment is wholly inside or wholly outside; its start decides.
    if inside() {
        return SegmentDistance::Intersecting;
    }
    to_world(nearest, obstacle.pose())
}

/// Why [`warm_segment_distance`] gave up: `may_meet` when its last lower bound was negative
/// (the segment may enter the obstacle: its gauge along the segment tells at once).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Unsettled {
    pub(crate) may_meet: bool,
}

/// The relative accuracy at which the warm iteration accepts a distance. parry's GJK stops at
/// `sqrt(10 eps)` = 4.7e-8 (`gjk::eps_tol`), but a body pressed against an obstacle has its
/// anchor within far less than that of the radius: a looser bound would call the directions
/// that keep the anchor nearest blocked, which are clear.
const RELATIVE_ACCURACY: Real = 1e-12;

/// The absolute accuracy, relative to the segment's length, accepted of a distance near a
/// touch, where the two bounds agree only to about the support value's rounding.
const ABSOLUTE_ACCURACY: Real = 1e-13;

/// The warm iteration makes the normal perpendicular to the segment when the support point's
/// nearest segment point is further than this (as a fraction of the segment) from either end,
/// or the normal is within `PERPENDICULAR_SNAP` (radians) of perpendicular already. Closer to
/// an end the answer may be nearest at that end, with a normal leaning along the segment.
const NEAR_END: Real = 0.05;
/// See `NEAR_END`.
const PERPENDICULAR_SNAP: Real = 1e-2;

/// The finite-difference step (radians) for the slope in the warm iteration's Newton step.
#[cfg(feature = "dim3")]
const SLOPE_STEP: Real = 1e-7;

/// Steps the warm iteration takes before handing over to GJK.
const WARM_ITERATIONS: usize = 8;

/// [`warm_segment_distance`] in the shape's frame, from its support function and point
/// (`support`) and its gauge and gradient (`gauge`): the distance, the upper bound found and
/// the normal of the lower bound.
///
/// Any unit normal `n` certifies the lower bound `min(n . start, n . end) - h(n)`; a surface
/// point `o` certifies the upper bound `|p - o|` to its nearest segment point `p`. The answer
/// is accepted once they agree to `RELATIVE_ACCURACY` or, near a touch, to
/// `ABSOLUTE_ACCURACY` of the segment's length: the iteration only decides how soon. Each step
/// takes `o` `lower` below the segment's point nearest the support point, along `n` (onto the
/// supporting plane), and then onto the surface from the centre, which stays tight where the
/// support point does not (on a nearly flat face it runs far for a small turn of the normal).
/// The next normal:
/// - nearest at an inner point of the segment, the answer's normal is perpendicular to the
///   segment: imposed exactly (the lower bound is first-order in the normal's part along the
///   segment, which the gap shows only faintly near a touch), then a Newton step along the
///   circle of such normals (3D; in 2D there are only two);
/// - nearest at an end (the distance of a point), the surface normal at `o`, a contraction by
///   about distance / radius of curvature (fast near a touch and on flat faces, none near a
///   rounded corner), relaxed by a secant estimate of its slope along the last step.
fn warm_local_distance(
    support: impl Fn(&Vector) -> (Real, Vector),
    gauge: impl Fn(&Vector) -> (Real, Vector),
    local_start: &Point,
    local_end: &Point,
    max_distance: Real,
    start_normal: Vector,
) -> Result<(SegmentDistance, Real, Vector), Unsettled> {
    let span = local_end - local_start;
    let span_squared = span.norm_squared();
    let along = span.try_normalize(1e-300).unwrap_or_else(Vector::zeros);
    let nearest = |point: &Vector| {
        if span_squared > 0.0 {
            ((point - local_start.coords).dot(&span) / span_squared).clamp(0.0, 1.0)
        } else {
            0.0
        }
    };
    let on_segment = |witness: Real| local_start.coords + span * witness;
    // The lower bound at a unit normal, and the segment's point nearest the support point:
    // where it lies (0 at the start, 1 at the end) and the gap `p - o` to it.
    let evaluate = |normal: &Vector| {
        let (value, point) = support(normal);
        let lower = normal
            .dot(&local_start.coords)
            .min(normal.dot(&local_end.coords))
            - value;
        let witness = nearest(&point);
        (lower, witness, on_segment(witness) - point)
    };
    let tolerance_floor = ABSOLUTE_ACCURACY * span_squared.sqrt()
        + 64.0 * Real::EPSILON * local_start.coords.norm().max(local_end.coords.norm());
    let mut unsettled = Unsettled { may_meet: false };
    let mut normal = start_normal.try_normalize(1e-300).ok_or(unsettled)?;
    let mut last_misfit = Real::INFINITY;
    // The last relaxed step at an end and its weight.
    let mut last_step: Option<(Vector, Real)> = None;
    for iteration in 0..WARM_ITERATIONS {
        let (lower, support_witness, gap) = evaluate(&normal);
        if lower > max_distance {
            return Ok((SegmentDistance::Beyond, Real::INFINITY, normal));
        }
        // The surface point below the support point's foot on the segment, and next to an end
        // below the end as well (a nearest end whose support point falls just inside it).
        let (mut upper, mut witness) = (gap.norm(), support_witness);
        // The better of the surface points below (its distance, the surface normal there and
        // the foot it came from).
        let mut below_best: Option<(Real, Vector, Real)> = None;
        let end = support_witness.round();
        let near_end = (support_witness - end).abs() < NEAR_END;
        for foot in [support_witness, end]
            .into_iter()
            .take(1 + near_end as usize)
        {
            let below = on_segment(foot) - normal * lower;
            let (scale, gradient) = gauge(&below);
            if !(scale > 0.0 && scale.is_finite()) {
                continue;
            }
            let surface = below / scale;
            let other = nearest(&surface);
            let distance = (on_segment(other) - surface).norm();
            if distance < upper {
                (upper, witness) = (distance, other);
            }
            // The gauge's gradient is the same all along the ray: the normal at `surface`.
            if below_best.is_none_or(|(best, _, _)| distance < best) {
                below_best = Some((distance, gradient, foot));
            }
        }
        if lower > 0.0 && upper - lower <= RELATIVE_ACCURACY * upper + tolerance_floor {
            let found = SegmentDistance::Apart {
                distance: lower,
                normal,
                witness,
            };
            return Ok((found, upper, normal));
        }
        unsettled = Unsettled {
            may_meet: lower < 0.0,
        };
        // The bounds close at least this fast when the iteration works: otherwise GJK is
        // quicker.
        let misfit = (upper - lower) / upper;
        if iteration >= 2 && (misfit.is_nan() || misfit > 0.5 * last_misfit) {
            return Err(unsettled);
        }
        last_misfit = misfit;
        let Some((_, surface_normal, foot)) = below_best else {
            return Err(unsettled);
        };
        let off = along.dot(&normal);
        let inner = foot > 0.0 && foot < 1.0;
        let well_inside = (foot - 0.5).abs() < 0.5 - NEAR_END;
        let at_end = !(inner && (well_inside || off.abs() < PERPENDICULAR_SNAP));
        normal = if !at_end {
            if off.abs() > 1e-12 {
                (normal - along * off).try_normalize(1e-300)
            } else {
                perpendicular_step(&evaluate, &normal, &along, &gap)
                    .filter(|step| step.norm() < 0.5)
                    .and_then(|step| (normal + step).try_normalize(1e-300))
            }
        } else {
            // The plain update `n -> F(n)` (the surface normal below) contracts by about
            // distance / radius of curvature, which near a rounded corner is no contraction:
            // a secant estimate of `F'` along the last step relaxes it to `n + w (F(n) - n)`
            // with `w = 1 / (1 - F')`, exact where `F` is linear along the step.
            let step = surface_normal.try_normalize(1e-300).ok_or(unsettled)? - normal;
            let relaxation = match last_step {
                Some((previous, weight)) => {
                    let slope_less_one =
                        (step - previous).dot(&previous) / (weight * previous.norm_squared());
                    if slope_less_one < -0.01 {
                        (-1.0 / slope_less_one).min(20.0)
                    } else {
                        1.0
                    }
                }
                None => 1.0,
            };
            last_step = Some((step, relaxation));
            (normal + step * relaxation).try_normalize(1e-300)
        }
        .ok_or(unsettled)?;
        if !at_end {
            last_step = None;
        }
    }
    Err(unsettled)
}

/// Newton's step (a tangent vector at `normal`) on the normals perpendicular to the segment
/// (direction `along`, perpendicular to `normal`): none in 2D, where there are only two.
#[cfg(feature = "dim2")]
fn perpendicular_step(
    _evaluate: &impl Fn(&Vector) -> (Real, Real, Vector),
    _normal: &Vector,
    _along: &Vector,
    _gap: &Vector,
) -> Option<Vector> {
    None
}

/// Newton's step (a tangent vector at `normal`) on the normals perpendicular to the segment
/// (direction `along`, perpendicular to `normal`), along the circle of them: it drives the
/// gap's part across the normal to zero, its slope by a finite difference.
#[cfg(feature = "dim3")]
fn perpendicular_step(
    evaluate: &impl Fn(&Vector) -> (Real, Real, Vector),
    normal: &Vector,
    along: &Vector,
    gap: &Vector,
) -> Option<Vector> {
    let around = along.cross(normal).try_normalize(1e-300)?;
    let here = around.dot(gap);
    let moved = (normal + around * SLOPE_STEP).normalize();
    let (_, _, moved_gap) = evaluate(&moved);
    let across = moved_gap - moved * moved.dot(&moved_gap);
    let slope = (around.dot(&across) - here) / SLOPE_STEP;
    let step = around * (-here / slope);
    step.iter().all(|x| x.is_finite()).then_some(step)
}

/// GJK between a convex shape (in its own frame) and a segment in that frame, with the
/// distance replaced by the certified bound `min(n . start, n . end) - h(n)` (module docs);
/// the normal is in the shape's frame.
fn gjk_segment_distance<S: SupportMap>(
    shape: &S,
    support_value: impl Fn(&Vector) -> Real,
    local_start: &Point,
    local_end: &Point,
    max_distance: Real,
) -> SegmentDistance {
    let segment = Segment::new(*local_start, *local_end);
    let identity = Isometry::identity();
    let middle = nalgebra::center(local_start, local_end);
    let initial = nalgebra::Unit::try_new(middle.coords, 1e-300).unwrap_or_else(Vector::x_axis);
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(CSOPoint::from_shapes(&identity, shape, &segment, &initial));
    match gjk::closest_points(&identity, shape, &segment, max_distance, true, &mut simplex) {
        GJKResult::ClosestPoints(_, on_segment, normal) => {
            let normal = normal.into_inner();
            let support = support_value(&normal);
            let distance = normal
                .dot(&local_start.coords)
                .min(normal.dot(&local_end.coords))
                - support;
            let span = local_end - local_start;
            let span_squared = span.norm_squared();
            let witness = if span_squared > 0.0 {
                ((on_segment - local_start).dot(&span) / span_squared).clamp(0.0, 1.0)
            } else {
                0.0
            };
            if distance > max_distance {
                return SegmentDistance::Beyond;
            }
            if distance < 0.0 {
                // Not certifiably apart: touching, to rounding.
                return SegmentDistance::Intersecting;
            }
            SegmentDistance::Apart {
                distance,
                normal,
                witness,
            }
        }
        GJKResult::NoIntersection(_) => SegmentDistance::Beyond,
        GJKResult::Intersection | GJKResult::Proximity(_) => SegmentDistance::Intersecting,
    }
}

/// Whether the segment `start`–`end` enters the obstacle: the gauge along a segment is convex
/// in the segment parameter, so its minimum (golden section to 1e-13 of the segment) decides.
/// Exact where GJK is not: near a touch GJK may call a pair that is a few 1e-8 apart
/// intersecting.
///
/// ```
/// # use hypersnake2d::{Obstacle, Point, query::segment_meets};
/// let disc = Obstacle::ball(Point::origin(), 1.0).unwrap();
/// assert!(segment_meets(&disc, &Point::new(-2.0, 0.999), &Point::new(2.0, 0.999)));
/// assert!(!segment_meets(&disc, &Point::new(-2.0, 1.0 + 1e-9), &Point::new(2.0, 1.0 + 1e-9)));
/// ```
pub fn segment_meets(obstacle: &Obstacle, start: &Point, end: &Point) -> bool {
    if !obstacle.is_convex() {
        return segment_distance(obstacle, start, end, 0.0) == SegmentDistance::Intersecting;
    }
    smallest_gauge_on_segment(obstacle, start, end).0 < 1.0
}

/// The smallest gauge along the segment and where it is (0 at `start`, 1 at `end`), to 1e-13
/// of the segment, stopping early once below 1. The gauge is convex along the segment, so its
/// derivative `grad g . (end - start)` rises through zero at the minimum: a bracketed secant
/// (Illinois) iteration on it, with bisection whenever the bracket fails to halve in two
/// steps.
pub(crate) fn smallest_gauge_on_segment(
    obstacle: &Obstacle,
    start: &Point,
    end: &Point,
) -> (Real, Real) {
    let span = end - start;
    let at = |t: Real| {
        let (gauge, gradient) = obstacle.gauge_and_gradient(&(start + span * t));
        (gauge, gradient.dot(&span))
    };
    let ((at_start, slope_start), (at_end, slope_end)) = (at(0.0), at(1.0));
    let mut best = if at_start <= at_end {
        (at_start, 0.0)
    } else {
        (at_end, 1.0)
    };
    // An end inside, or the gauge monotone along the whole segment: an end is the answer.
    if best.0 < 1.0 || !(slope_start < 0.0 && slope_end > 0.0) {
        return best;
    }
    let (mut low, mut low_slope, mut high, mut high_slope) = (0.0, slope_start, 1.0, slope_end);
    let (mut last_side, mut widths) = (0_i8, [1.0, 1.0]);
    while high - low > 1e-13 {
        let width = high - low;
        let secant = low - low_slope * width / (high_slope - low_slope);
        let t = if width > 0.5 * widths[0] || !(secant > low && secant < high) {
            0.5 * (low + high)
        } else {
            secant
        };
        widths = [widths[1], width];
        let (gauge, slope) = at(t);
        if gauge < best.0 {
            best = (gauge, t);
        }
        if gauge < 1.0 || slope == 0.0 {
            break;
        }
        // Illinois: halve the stale end's slope when the same end moves twice.
        if slope < 0.0 {
            (low, low_slope) = (t, slope);
            if last_side == -1 {
                high_slope *= 0.5;
            }
            last_side = -1;
        } else {
            (high, high_slope) = (t, slope);
            if last_side == 1 {
                low_slope *= 0.5;
            }
            last_side = 1;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random_geometry::{random_rotation, random_unit};
    use crate::Superquadric;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A superquadric over the whole exponent range, or (one in five) a ball.
    fn random_smooth_obstacle(rng: &mut ChaCha8Rng) -> Obstacle {
        let centre = Vector::from_fn(|_, _| rng.random_range(-1.0..1.0));
        if rng.random_range(0..5) == 0 {
            return Obstacle::ball(centre.into(), rng.random_range(0.1..1.5)).unwrap();
        }
        let semi_axes = Vector::from_fn(|_, _| rng.random_range(0.1..1.5));
        let exponents = [(); crate::math::DIM - 1].map(|_| rng.random_range(0.1..=1.0));
        let pose = Isometry::from_parts(centre.into(), random_rotation(rng));
        Superquadric::new(pose, semi_axes, exponents)
            .unwrap()
            .into()
    }

    /// A unit vector perpendicular to `normal`.
    fn random_perpendicular(rng: &mut ChaCha8Rng, normal: &Vector) -> Vector {
        loop {
            let v = random_unit(rng);
            let across = v - normal * normal.dot(&v);
            if across.norm() > 0.1 {
                return across.normalize();
            }
        }
    }

    /// Segments at a known distance `d` from a smooth convex obstacle: from the surface point
    /// `s` with unit outward normal `n`, the point `p = s + d n` is at distance `d` (the
    /// supporting plane at `s` separates), and so is any segment through `p` that stays on
    /// the far side of the plane through `p` parallel to it: one lying in that plane (nearest
    /// at its middle) or one leaving it outwards (nearest at its end `p`). The warm iteration,
    /// started from the true normal (perturbed by 1e-8 to 0.1 rad), from a random direction or
    /// from the segment's middle, must answer with certified bounds (`distance <= d <= upper`,
    /// to the construction's rounding) as tight as it promises (1e-12 relative, 1e-13 of the
    /// length near a touch), or say `Beyond` only beyond `max_distance`, or hand over; segments
    /// that cut into the obstacle
    /// (`d < 0`) must always be handed over. Started within 0.1 rad of the answer, at least
    /// three in four must settle (measured: 97% in 2D, 83% in 3D): that is its purpose.
    #[test]
    fn warm_distances_are_certified_and_tight() {
        let mut rng = ChaCha8Rng::seed_from_u64(20261214);
        let (mut settled, mut beyond, mut cases, mut worst) = (0, 0, 0, 0.0_f64);
        let (mut near_cases, mut near_settled) = (0, 0);
        for case in 0..40_000 {
            let obstacle = random_smooth_obstacle(&mut rng);
            let direction = random_unit(&mut rng);
            let centre = obstacle.centre();
            let surface = centre + direction / obstacle.gauge(&(centre + direction));
            let normal = obstacle.gauge_and_gradient(&surface).1.normalize();
            let cuts_in = case % 10 == 0;
            let d = if cuts_in {
                -(10f64).powf(rng.random_range(-6.0..-1.0))
            } else {
                (10f64).powf(rng.random_range(-9.0..0.0))
            };
            let point = surface + normal * d;
            let length = rng.random_range(0.1..2.0);
            let (start, end) = if cuts_in || rng.random_bool(0.5) {
                let along = random_perpendicular(&mut rng, &normal) * (0.5 * length);
                (point - along, point + along)
            } else {
                let away = loop {
                    let v = random_unit(&mut rng);
                    if v.dot(&normal) > 0.05 {
                        break v;
                    }
                };
                (point, point + away * length)
            };
            let (start, end) = if rng.random_bool(0.5) {
                (end, start)
            } else {
                (start, end)
            };
            let kind = rng.random_range(0..3);
            let near = kind == 2 && !cuts_in;
            let guess = match kind {
                0 => None,
                1 => Some(random_unit(&mut rng)),
                _ => {
                    let turn = (10f64).powf(rng.random_range(-8.0..-1.0));
                    Some((normal + random_perpendicular(&mut rng, &normal) * turn).normalize())
                }
            };
            near_cases += near as usize;
            let max_distance = if rng.random_bool(0.2) {
                d.abs() * rng.random_range(0.3..3.0)
            } else {
                Real::INFINITY
            };
            cases += 1;
            let found =
                warm_segment_distance(&obstacle, &start, &end, max_distance, guess.as_ref());
            let slack = 1e-12 * (1.0 + centre.coords.norm());
            match found {
                Ok((
                    SegmentDistance::Apart {
                        distance,
                        normal: found_normal,
                        witness,
                    },
                    upper,
                    _,
                )) => {
                    assert!(
                        !cuts_in,
                        "case {case}: a segment cutting in {d:e} called apart at {distance:e}"
                    );
                    assert!(
                        distance <= d + slack && upper >= d - slack,
                        "case {case}: {distance:e} <= {d:e} <= {upper:e} fails"
                    );
                    let allowed = RELATIVE_ACCURACY * d + ABSOLUTE_ACCURACY * length + slack;
                    assert!(
                        d - distance <= allowed,
                        "case {case}: {distance:e} is {:e} below {d:e}",
                        d - distance
                    );
                    assert!(
                        (found_normal.norm() - 1.0).abs() < 1e-12 && (0.0..=1.0).contains(&witness)
                    );
                    worst = worst
                        .max((d - distance) / (RELATIVE_ACCURACY * d + ABSOLUTE_ACCURACY * length));
                    settled += 1;
                    near_settled += near as usize;
                }
                Ok((SegmentDistance::Beyond, _, _)) => {
                    assert!(
                        !cuts_in && d > max_distance - slack,
                        "case {case}: Beyond {max_distance:e} at {d:e}"
                    );
                    beyond += 1;
                    near_settled += near as usize;
                }
                Ok((SegmentDistance::Intersecting, _, _)) => {
                    panic!("case {case}: the warm iteration never says intersecting")
                }
                Err(_) => {}
            }
        }
        println!(
            "{settled} settled, {beyond} beyond of {cases}; from a normal within 0.1 rad: \
             {near_settled} of {near_cases}; worst gap {worst:.3} of the allowed"
        );
        assert!(
            near_settled * 4 >= near_cases * 3,
            "{near_settled} of {near_cases} settled"
        );
    }

    /// The smallest gauge along a segment against 20,001 samples of it: never above the
    /// samples' minimum (beyond rounding), and below 1 whenever a sample is.
    #[test]
    fn the_smallest_gauge_on_a_segment_matches_dense_sampling() {
        let mut rng = ChaCha8Rng::seed_from_u64(1214);
        for case in 0..2_000 {
            let obstacle = random_smooth_obstacle(&mut rng);
            let middle = obstacle.centre() + random_unit(&mut rng) * rng.random_range(0.0..2.0);
            let half = random_unit(&mut rng) * rng.random_range(0.01..2.0);
            let (start, end) = (middle - half, middle + half);
            let (gauge, at) = smallest_gauge_on_segment(&obstacle, &start, &end);
            assert!((0.0..=1.0).contains(&at));
            assert!(
                (obstacle.gauge(&(start + (end - start) * at)) - gauge).abs()
                    <= 1e-12 * gauge.max(1.0)
            );
            let sampled = (0..=20_000)
                .map(|i| obstacle.gauge(&(start + (end - start) * (i as Real / 20_000.0))))
                .fold(Real::INFINITY, Real::min);
            if sampled < 1.0 {
                assert!(
                    gauge < 1.0,
                    "case {case}: a sample at gauge {sampled} but {gauge} found"
                );
            } else {
                assert!(
                    gauge <= sampled * (1.0 + 1e-12),
                    "case {case}: {gauge} above the samples' {sampled}"
                );
            }
        }
    }
}
