//! What the two shapes that are not convex (the 3D triangle mesh, the 2D polygon) share: their
//! frame, their stand-in inradius and their stand-in gauge.

use super::shape::Frame;
use crate::math::{Aabb, Point, Real, Vector};

/// The frame of a mesh or polygon: the centre of its vertices' bounding box, the vertices
/// relative to it, and the box's largest extent (the scale of its tolerances).
pub(super) fn box_frame(vertices: &[Point]) -> (Point, Vec<Point>, Real) {
    let lower = vertices.iter().fold(vertices[0], |m, v| m.inf(v));
    let upper = vertices.iter().fold(vertices[0], |m, v| m.sup(v));
    let centre = nalgebra::center(&lower, &upper);
    let local = vertices.iter().map(|v| Point::from(v - centre)).collect();
    (centre, local, (upper - lower).max())
}

/// Half the shortest of the inward ray casts from boundary points `(origin, outward)` to the
/// far side of a closed boundary (half of `scale`, the boundary's extent, if none hits): the
/// stand-in inradius of a mesh or polygon. A sample, not a bound: a wall thinner between the
/// samples goes unseen.
pub(super) fn half_thinnest_wall(
    boundary: &impl crate::math::parry::query::RayCast,
    casts: impl Iterator<Item = (Point, Vector)>,
    scale: Real,
) -> Real {
    use crate::math::parry::query::Ray;
    // Start just inside, so that the cast does not stop at its own boundary point.
    let nudge = 1e-9 * scale;
    let thinnest = casts
        .filter_map(|(origin, outward)| {
            let inward = nalgebra::Unit::try_new(-outward, 1e-300)?.into_inner();
            let ray = Ray::new(origin + inward * nudge, inward);
            boundary
                .cast_local_ray(&ray, 2.0 * scale, false)
                .map(|toi| toi + nudge)
        })
        .fold(Real::INFINITY, Real::min);
    if thinnest.is_finite() {
        0.5 * thinnest
    } else {
        0.5 * scale
    }
}

/// Beyond ~1.3e154 (a coordinate in the obstacle's frame) a point's squared distance to a mesh
/// or polygon overflows in parry's projection, which then panics: points beyond this, a
/// margin below that, take `far_gauge`.
const FAR_COORDINATE: Real = 1e150;

/// The stand-in gauge `1 + sd / s` of a point of the frame so far out (a coordinate beyond
/// `FAR_COORDINATE`) that the obstacle is a point beside its distance: `sd = |local|`, off by
/// the obstacle's size, ~1e-140 relative at most for a sane obstacle; with the unit outward
/// direction (`None`: no gradient, at infinity). None nearer.
fn far_gauge(local: &Point, inradius: Real) -> Option<(Real, Option<Vector>)> {
    let largest = local.coords.amax();
    if largest <= FAR_COORDINATE || largest.is_nan() {
        return None;
    }
    if largest.is_infinite() {
        return Some((Real::INFINITY, None));
    }
    // The norm of the scaled vector: the plain norm squares past the largest double.
    let scaled = local.coords / largest;
    let scaled_norm = scaled.norm();
    Some((
        1.0 + largest * scaled_norm / inradius,
        Some(scaled / scaled_norm),
    ))
}

/// The stand-in gauge of a mesh or polygon, `1 + sd / s` with `s` its `inradius`, at a point
/// of its frame, from `project` (parry's projection of the point onto the boundary, with the
/// feature it lands on); with the gradient's direction, the unit vector from the nearest
/// boundary point outward (`facet_normal` of that feature on the boundary itself; `None` at
/// infinity, where there is no gradient). The gradient itself is that over `s`
/// ([`in_frame`], [`in_world`]). `bounds` is the boundary's box in the frame.
///
/// Far out, parry's answer needs two corrections: the features tie in distance to rounding
/// and the side the kept one's normal tells may be the far one (a point 1e20 from a unit
/// cube mesh came out inside), so a point outside the box is outside; and beyond
/// `FAR_COORDINATE` the projection squares past the largest double and panics, so
/// `far_gauge` answers instead.
pub(super) fn distance_gauge<Feature>(
    local: Point,
    inradius: Real,
    bounds: &Aabb,
    project: impl FnOnce(Point) -> (crate::math::parry::query::PointProjection, Feature),
    facet_normal: impl FnOnce(Feature) -> Option<nalgebra::Unit<Vector>>,
) -> (Real, Option<Vector>) {
    if let Some(far) = far_gauge(&local, inradius) {
        return far;
    }
    let (mut projection, feature) = project(local);
    projection.is_inside &= bounds.contains_local_point(&local);
    let offset = local - projection.point;
    let distance = offset.norm();
    let sign = if projection.is_inside { -1.0 } else { 1.0 };
    let unit = if distance > 1e-14 * inradius {
        offset * (sign / distance)
    } else {
        facet_normal(feature).map_or(Vector::zeros(), |n| n.into_inner())
    };
    (1.0 + sign * distance / inradius, Some(unit))
}

/// A [`distance_gauge`] with its gradient in the frame.
#[inline]
pub(super) fn in_frame((gauge, unit): (Real, Option<Vector>), inradius: Real) -> (Real, Vector) {
    (gauge, unit.map_or(Vector::zeros(), |unit| unit / inradius))
}

/// A [`distance_gauge`] with its gradient in the world frame.
#[inline]
pub(super) fn in_world((gauge, unit): (Real, Option<Vector>), frame: &Frame) -> (Real, Vector) {
    let gradient = unit.map_or(Vector::zeros(), |unit| {
        frame.rotation_matrix * unit / frame.inradius
    });
    (gauge, gradient)
}

/// The vertex furthest along `direction`: the support point of the boundary's convex hull.
pub(super) fn furthest_vertex(vertices: &[Point], direction: &Vector) -> Point {
    vertices
        .iter()
        .copied()
        .max_by(|a, b| {
            direction
                .dot(&a.coords)
                .total_cmp(&direction.dot(&b.coords))
        })
        .unwrap_or_else(Point::origin)
}
