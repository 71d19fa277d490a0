//! How one obstacle stands to a link's segment in whole-body mode: the probe that says clear,
//! far or blocked (with a certified gap), the floors that answer without a distance, and the
//! normals kept to start the next distance from.

use super::arc::GAUGE_TOLERANCE;
use super::body_model::BodyModel;
use crate::math::parry::bounding_volume::BoundingVolume;
use crate::math::{Aabb, Point, Real, Vector};
use crate::segment_distance::{
    segment_distance, smallest_gauge_on_segment, warm_segment_distance, SegmentDistance,
};

/// How one obstacle stands to the link segment from the anchor to a trial end point, in
/// whole-body mode: `gap` is the distance minus the body radius (negative: blocked).
#[derive(Clone, Copy, Debug)]
pub(super) enum BodyProbe {
    /// Clear, with a certified gap `>= 0` and the gradient of the distance with respect to the
    /// end point (the unit normal times the witness's place on the segment).
    Clear { gap: Real, gradient: Vector },
    /// Clear by more than was asked about (no gap computed).
    Far,
    /// Blocked: `gap < 0` bounds the true gap from above, so `-gap / l` radians of the arc are
    /// certified blocked; the gradient is known where the segment is apart from the obstacle.
    Blocked { gap: Real, gradient: Option<Vector> },
}

impl BodyModel<'_> {
    /// Obstacle `index` against the segment to `end`; distances beyond `radius + within` are
    /// reported [`BodyProbe::Far`].
    pub(super) fn probe(&self, index: u32, end: &Point, within: Real) -> BodyProbe {
        if self.boxes_apart(index, end, within) || self.gap_floor(index, end) > within {
            return BodyProbe::Far;
        }
        self.probe_close(index, end, within)
    }

    /// Whether the segment's box, loosened by the radius and `within`, misses obstacle
    /// `index`'s box: then its gap exceeds `within`.
    #[inline]
    fn boxes_apart(&self, index: u32, end: &Point, within: Real) -> bool {
        let reach = self.radius + within;
        let segment_box = Aabb::new(self.anchor.inf(end), self.anchor.sup(end));
        !segment_box
            .loosened(reach.min(1e300))
            .intersects(&self.obstacles[index as usize].aabb())
    }

    /// [`probe`](Self::probe) past its box test and gap floor.
    fn probe_close(&self, index: u32, end: &Point, within: Real) -> BodyProbe {
        let obstacle = &self.obstacles[index as usize];
        let reach = self.radius + within;
        // An end point inside is blocked, certified by its depth, without GJK (which would
        // have to enclose the origin to say so, and then find the same depth).
        let (end_gauge, end_gradient) = obstacle.gauge_and_gradient(end);
        if end_gauge < 1.0 - GAUGE_TOLERANCE {
            return BodyProbe::Blocked {
                gap: -(self.radius + (1.0 - end_gauge) * obstacle.inradius()),
                gradient: None,
            };
        }
        let guess = self.normal_near(index, end).or_else(|| {
            let span = end - self.anchor;
            if obstacle.is_convex() && end_gradient.dot(&span) <= 0.0 {
                return Some(end_gradient);
            }
            let (_, anchor_gradient) = obstacle.gauge_and_gradient(&self.anchor);
            (obstacle.is_convex() && anchor_gradient.dot(&span) >= 0.0).then_some(anchor_gradient)
        });
        // Iterated from a nearby segment's normal, most probes of a walk settle in a few
        // support points; where not, a segment that enters the obstacle is told by its gauge
        // at once, and GJK (polished by the same iteration) decides the rest. The warm
        // iteration's upper bound certifies a blocked gap; a lower bound does so only to its
        // accuracy.
        let mut deepest = None;
        let mut upper = None;
        let found = match warm_segment_distance(obstacle, &self.anchor, end, reach, guess.as_ref())
        {
            Ok((found, bound, normal)) => {
                upper = Some(bound);
                self.keep_normal(index, end, normal);
                found
            }
            Err(unsettled) => {
                if unsettled.may_meet && obstacle.is_convex() {
                    let (gauge, witness) = smallest_gauge_on_segment(obstacle, &self.anchor, end);
                    if gauge < 1.0 {
                        let depth = (1.0 - gauge) * obstacle.inradius();
                        return BodyProbe::Blocked {
                            gap: -(self.radius + depth).max(Real::MIN_POSITIVE),
                            gradient: None,
                        };
                    }
                    deepest = Some((gauge, witness));
                }
                segment_distance(obstacle, &self.anchor, end, reach)
            }
        };
        match found {
            SegmentDistance::Beyond => BodyProbe::Far,
            SegmentDistance::Apart {
                distance,
                normal,
                witness,
            } => {
                if upper.is_none() {
                    self.keep_normal(index, end, normal);
                }
                let gap = distance - self.radius;
                let gradient = normal * witness;
                if gap >= 0.0 {
                    BodyProbe::Clear { gap, gradient }
                } else {
                    let certain = upper.map(|bound| bound - self.radius).filter(|g| *g < 0.0);
                    BodyProbe::Blocked {
                        gap: certain.unwrap_or(gap),
                        gradient: Some(gradient),
                    }
                }
            }
            SegmentDistance::Intersecting if !obstacle.is_convex() => {
                // A mesh: the segment meets a facet or lies inside. Only its end points'
                // depths are certified (the gauge along the segment is not convex).
                let depth = [self.anchor, *end]
                    .iter()
                    .map(|point| (1.0 - obstacle.gauge(point)) * obstacle.inradius())
                    .fold(0.0, Real::max);
                BodyProbe::Blocked {
                    gap: -(self.radius + depth).max(Real::MIN_POSITIVE),
                    gradient: None,
                }
            }
            SegmentDistance::Intersecting => {
                // The deepest point of the segment bounds its penetration depth from below (a
                // translation that frees the segment frees that point): a certified gap.
                let (gauge, witness) = deepest
                    .unwrap_or_else(|| smallest_gauge_on_segment(obstacle, &self.anchor, end));
                if gauge < 1.0 {
                    let depth = (1.0 - gauge) * obstacle.inradius();
                    return BodyProbe::Blocked {
                        gap: -(self.radius + depth).max(Real::MIN_POSITIVE),
                        gradient: None,
                    };
                }
                // Touching (GJK calls pairs a few 1e-8 apart intersecting): the distance grows
                // along the surface normal at the touch.
                let touch = self.anchor + (end - self.anchor) * witness;
                let normal = obstacle.gauge_and_gradient(&touch).1;
                let norm = normal.norm();
                let gradient = if norm > 0.0 {
                    normal * (witness / norm)
                } else {
                    Vector::zeros()
                };
                if self.radius == 0.0 {
                    BodyProbe::Clear { gap: 0.0, gradient }
                } else {
                    BodyProbe::Blocked {
                        gap: -self.radius,
                        gradient: Some(gradient),
                    }
                }
            }
        }
    }

    /// A floor of the gap (distance less radius) of obstacle `index` from the segment to `end`,
    /// without a gauge or a `powf`, from the segment's point `p` nearest the obstacle's centre
    /// `c`: a superquadric keeps at least `min(n . a, n . b) - h(n)` from the segment for any
    /// unit `n` (`n = (p - c)/|p - c|` here, `h` bounded above by
    /// `Superquadric::support_ceiling`); another convex obstacle lies within the ball about its
    /// centre through its box's furthest corner, so the segment is at least `|p - c|` less that
    /// radius away; `-inf` for a mesh.
    #[inline]
    pub(super) fn gap_floor(&self, index: u32, end: &Point) -> Real {
        let obstacle = &self.obstacles[index as usize];
        if !obstacle.is_convex() {
            return Real::NEG_INFINITY;
        }
        let centre = obstacle.centre();
        let span = end - self.anchor;
        let along = span.norm_squared();
        let t = if along > 0.0 {
            ((centre - self.anchor).dot(&span) / along).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let offset = self.anchor + span * t - centre;
        let distance = offset.norm();
        if let Some(superquadric) = obstacle.as_superquadric() {
            if distance > 0.0 {
                let normal = offset / distance;
                let nearest = normal.dot(&self.anchor.coords).min(normal.dot(&end.coords));
                return nearest - superquadric.support_ceiling(&normal) - self.radius;
            }
        }
        let aabb = obstacle.aabb();
        let reach = (aabb.mins - centre)
            .abs()
            .sup(&(aabb.maxs - centre).abs())
            .norm();
        distance - reach - self.radius
    }

    /// The certified distance of obstacle `index` from the segment to `end` (zero where they
    /// meet), or infinity where it exceeds `max_distance`: from the normal the walk found
    /// nearest `end` when there is one, so that an outcome reports the clearance its walk
    /// certified, else GJK's (polished).
    pub(super) fn distance(&self, index: u32, end: &Point, max_distance: Real) -> Real {
        let obstacle = &self.obstacles[index as usize];
        let guess = self.normal_near(index, end);
        match warm_segment_distance(obstacle, &self.anchor, end, max_distance, guess.as_ref()) {
            Ok((found, _, _)) => found.distance(),
            Err(_) => segment_distance(obstacle, &self.anchor, end, max_distance).distance(),
        }
    }

    /// The free check and the free outcome's clearance at once: `None` when a candidate blocks
    /// the segment to `end`; else the smallest gap of the candidates, exact below `cutoff`
    /// (and 0), and for a candidate that stays further away a floor at or above it (its
    /// cheap floor, or the bound its distance query stopped at), so that each candidate costs
    /// one probe and none a second distance.
    pub(super) fn free_clearance(&self, end: &Point, cutoff: Real) -> Option<Real> {
        let within = cutoff.max(0.0);
        let mut clearance = Real::INFINITY;
        for &index in self.candidates {
            if self.boxes_apart(index, end, within) {
                clearance = clearance.min(within);
                continue;
            }
            let floor = self.gap_floor(index, end);
            if floor >= within {
                clearance = clearance.min(floor);
                continue;
            }
            match self.probe_close(index, end, within) {
                BodyProbe::Clear { gap, .. } => clearance = clearance.min(gap),
                BodyProbe::Far => clearance = clearance.min(floor.max(within)),
                BodyProbe::Blocked { .. } => return None,
            }
        }
        Some(clearance)
    }

    /// Keeps the normal found for obstacle `index` and the segment to `end`, replacing the
    /// oldest.
    pub(super) fn keep_normal(&self, index: u32, end: &Point, normal: Vector) {
        let mut normals = self.normals.get();
        normals.rotate_right(1);
        normals[0] = Some((index, *end, normal));
        self.normals.set(normals);
    }

    /// The normal kept for obstacle `index` whose segment's end lies nearest `end`.
    pub(super) fn normal_near(&self, index: u32, end: &Point) -> Option<Vector> {
        self.normals
            .get()
            .into_iter()
            .flatten()
            .filter(|(kept, _, _)| *kept == index)
            .min_by(|a, b| {
                (a.1 - end)
                    .norm_squared()
                    .total_cmp(&(b.1 - end).norm_squared())
            })
            .map(|(_, _, normal)| normal)
    }
}
