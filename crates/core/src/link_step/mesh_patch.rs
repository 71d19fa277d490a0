//! 3D: patches of the cap certificate against a triangle mesh, which has no convex gauge: the
//! patch's corners' hull, or their segments, against the facets near them (GJK), second order in
//! the patch's size.

use super::cap_certificate::{PatchShape, CLEAR_MARGIN};
use crate::math::{Point, Real, Vector};
use crate::obstacle::Obstacle;

/// Whether a mesh, which holds every corner of the patch, holds the whole patch: the patch lies
/// within its bulge of the hull of its corners (module docs), so when that hull keeps further
/// than the bulge from the mesh's surface the patch never crosses it. Second order in the
/// patch's size where the Lipschitz bound is first order: near a contact, where the margin is
/// the cap's tolerance, the Lipschitz bound alone needs millions of patches.
pub(super) fn mesh_holds_patch(obstacle: &Obstacle, shape: &PatchShape) -> bool {
    use crate::math::parry::bounding_volume::{Aabb, BoundingVolume};
    use crate::math::parry::query::details::distance_support_map_support_map;
    use crate::math::Isometry;
    let Some(boundary) = obstacle.as_mesh() else {
        return false;
    };
    let pose = obstacle.pose();
    let hull = CornerHull(
        shape
            .corners
            .map(|corner| pose.inverse_transform_point(&corner)),
    );
    // GJK's relative accuracy is ~5e-8 (as in the whole-body distance), hence the slack.
    let needed =
        (shape.radial + shape.horizontal) * (1.0 + 1e-6) + CLEAR_MARGIN * obstacle.inradius();
    let [a, b, c, d] = hull.0;
    let reach = Aabb::new(a.inf(&b).inf(&c).inf(&d), a.sup(&b).sup(&c).sup(&d)).loosened(needed);
    let identity = Isometry::identity();
    // A facet inside the hull (a cavity's) is at distance zero from it, so it fails too.
    let holds = boundary.bvh().intersect_aabb(&reach).all(|facet| {
        let triangle = boundary.triangle(facet);
        distance_support_map_support_map(&identity, &hull, &triangle) * (1.0 - 1e-6) > needed
    });
    holds
}

/// Whether every segment from `anchor` to a point of the patch comes nearer than `reach`
/// to a mesh (the whole-body rule's cover of a non-convex obstacle): the distance to one facet
/// is convex, so when the patch's corners, pulled in along their segments to where the
/// segment to the first corner passes nearest the mesh, are all within `reach` less the
/// pulled-in bulge of that facet, so is every point between them. Second order in the patch's
/// size, as [`mesh_holds_patch`] is for the joints rule.
pub(super) fn mesh_reaches_patch(
    obstacle: &Obstacle,
    anchor: &Point,
    reach: Real,
    shape: &PatchShape,
) -> bool {
    use crate::math::parry::bounding_volume::{Aabb, BoundingVolume};
    use crate::math::parry::query::details::distance_support_map_support_map;
    use crate::math::parry::query::{PointQuery, Ray, RayCast};
    use crate::math::parry::shape::Segment;
    use crate::math::Isometry;
    let Some(boundary) = obstacle.as_mesh() else {
        return false;
    };
    if reach.is_nan() || reach <= 0.0 {
        return false;
    }
    let pose = obstacle.pose();
    let start = pose.inverse_transform_point(anchor);
    let corners = shape
        .corners
        .map(|corner| pose.inverse_transform_point(&corner));
    let first = Segment::new(start, corners[0]);
    let identity = Isometry::identity();
    let near = Aabb::new(start.inf(&corners[0]), start.sup(&corners[0])).loosened(reach);
    let Some((distance, facet)) = boundary
        .bvh()
        .intersect_aabb(&near)
        .map(|facet| {
            let triangle = boundary.triangle(facet);
            (
                distance_support_map_support_map(&identity, &first, &triangle),
                facet,
            )
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
    else {
        return false;
    };
    if distance.is_nan() || distance >= reach {
        return false;
    }
    let triangle = boundary.triangle(facet);
    // Where along the first segment it passes nearest the facet: a crossing by a ray cast,
    // else the parameter of the nearest point found by sampling the segment's distance (convex
    // in the parameter) with a golden-section search.
    let span = corners[0] - start;
    let ray = Ray::new(start, span);
    let along = match triangle.cast_local_ray(&ray, 1.0, true) {
        Some(toi) => toi,
        None => {
            let at = |s: Real| triangle.distance_to_local_point(&(start + span * s), true);
            let (mut low, mut high) = (0.0, 1.0);
            let ratio = 0.5 * (5.0_f64.sqrt() - 1.0);
            for _ in 0..60 {
                let a = high - ratio * (high - low);
                let b = low + ratio * (high - low);
                if at(a) <= at(b) {
                    high = b;
                } else {
                    low = a;
                }
            }
            0.5 * (low + high)
        }
    };
    let bulge = along * (shape.radial + shape.horizontal) * (1.0 + 1e-6);
    corners.iter().all(|corner| {
        let pulled = start + (corner - start) * along;
        triangle.distance_to_local_point(&pulled, true) + bulge < reach
    })
}

/// The convex hull of a patch's four corner points, as GJK sees it.
struct CornerHull([Point; 4]);

impl crate::math::parry::shape::SupportMap for CornerHull {
    fn local_support_point(&self, direction: &Vector) -> Point {
        let mut best = self.0[0];
        for corner in &self.0[1..] {
            if corner.coords.dot(direction) > best.coords.dot(direction) {
                best = *corner;
            }
        }
        best
    }
}
