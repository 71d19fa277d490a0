//! Exact Euclidean distance between a segment (a link of the body) and an obstacle, by parry's
//! GJK on the obstacle's support map ([`Obstacle`] implements parry's `SupportMap`; a mesh is
//! taken facet by facet).
//!
//! GJK stops at a relative accuracy of about 5e-8; the distance handed back is instead a
//! *certified lower bound*: for the unit normal `n` GJK ends with, the gap between the segment
//! and the obstacle's supporting plane, `min(n . start, n . end) - h(n)` with `h` the support
//! function. Any unit `n` gives a lower bound of the distance, and GJK's `n` makes it tight, so
//! a segment reported at distance `>= r` really is.

use crate::math::parry::query::gjk::{self, CSOPoint, GJKResult, VoronoiSimplex};
use crate::math::parry::shape::{Segment, SupportMap};
use crate::math::{Aabb, Isometry, Point, Real, Vector};
use crate::obstacle::Obstacle;

/// The distance between a segment and an obstacle, as [`segment_distance`] finds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SegmentDistance {
    /// Farther than the `max_distance` asked about (no witness computed).
    Beyond,
    /// Apart, at a distance of at least `distance` (a certified lower bound, within about
    /// 5e-8 relative of the true distance).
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
    /// # use hypersnake2d::{segment_distance, Obstacle, Point, SegmentDistance};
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
/// # use hypersnake2d::{segment_distance, Obstacle, Point, SegmentDistance, Superquadric};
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
    let found = gjk_segment_distance(
        obstacle,
        |normal| obstacle.local_support_value(normal),
        &local_start,
        &local_end,
        max_distance,
    );
    to_world(found, pose)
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
/// # use hypersnake2d::{segment_meets, Obstacle, Point};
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

/// The smallest gauge along the segment and where it is (0 at `start`, 1 at `end`): golden
/// section on the convex gauge, to 1e-13 of the segment, stopping early once below 1.
pub(crate) fn smallest_gauge_on_segment(
    obstacle: &Obstacle,
    start: &Point,
    end: &Point,
) -> (Real, Real) {
    let span = end - start;
    let gauge = |t: Real| obstacle.gauge(&(start + span * t));
    let (at_start, at_end) = (gauge(0.0), gauge(1.0));
    if at_start < 1.0 || at_end < 1.0 {
        return if at_start <= at_end {
            (at_start, 0.0)
        } else {
            (at_end, 1.0)
        };
    }
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut low, mut high) = (0.0, 1.0);
    let mut a = high - ratio * (high - low);
    let mut b = low + ratio * (high - low);
    let (mut gauge_a, mut gauge_b) = (gauge(a), gauge(b));
    while high - low > 1e-13 && gauge_a.min(gauge_b) >= 1.0 {
        if gauge_a < gauge_b {
            high = b;
            (b, gauge_b) = (a, gauge_a);
            a = high - ratio * (high - low);
            gauge_a = gauge(a);
        } else {
            low = a;
            (a, gauge_a) = (b, gauge_b);
            b = low + ratio * (high - low);
            gauge_b = gauge(b);
        }
    }
    let (mut best, mut at) = if gauge_a < gauge_b {
        (gauge_a, a)
    } else {
        (gauge_b, b)
    };
    for (value, t) in [(at_start, 0.0), (at_end, 1.0)] {
        if value < best {
            (best, at) = (value, t);
        }
    }
    (best, at)
}
