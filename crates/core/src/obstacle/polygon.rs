//! A simple polygon, not necessarily convex, taken as the area it bounds (2D only).

use super::boundary::{
    box_frame, distance_gauge, furthest_vertex, half_thinnest_wall, in_frame, in_world,
};
use super::checks::{check_point, invalid};
use super::shape::{AnyShape, Frame, Shape};
use super::{Obstacle, ObstacleKind, ShapeSpec};
use crate::error::Error;
use crate::math::parry::shape::Polyline;
use crate::math::{Aabb, Isometry, Point, Real, Vector};
use serde::{Deserialize, Serialize};

/// A polygon's parameters ([`ShapeSpec::Polygon`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolygonSpec {
    /// The vertices in order, either way round (the closing edge implied).
    #[serde(with = "super::coordinates::points")]
    pub vertices: Vec<Point>,
}

/// A simple polygon as an area, in the obstacle's frame (the world frame translated to the
/// polygon's bounding-box centre): its boundary as a closed, counter-clockwise polyline.
#[derive(Clone, Debug)]
pub(super) struct Polygon {
    pub(super) boundary: Polyline,
    /// The stand-in gauge's length `s`: half the polygon's thinnest part.
    inradius: Real,
}

impl Obstacle {
    /// The area bounded by a simple polygon: its `vertices` in order (either way round; the
    /// closing edge from the last back to the first is implied). At least three vertices, no
    /// two equal, no two edges crossing or touching except neighbours at their shared vertex
    /// (checked for the pairs of edges whose boxes meet, found by a BVH). Not convex in
    /// general: see [`Obstacle::is_convex`].
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point};
    /// // An L: the notch at the top right is outside.
    /// let l = Obstacle::polygon(vec![
    ///     Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 1.0),
    ///     Point::new(1.0, 1.0), Point::new(1.0, 2.0), Point::new(0.0, 2.0),
    /// ]).unwrap();
    /// assert!(l.contains(&Point::new(0.5, 1.5)) && l.contains(&Point::new(1.5, 0.5)));
    /// assert!(!l.contains(&Point::new(1.5, 1.5)));
    /// ```
    pub fn polygon(vertices: Vec<Point>) -> Result<Self, Error> {
        if vertices.len() < 3 {
            return Err(invalid(
                "vertices",
                vertices.len() as Real,
                "at least 3 vertices",
            ));
        }
        for vertex in &vertices {
            check_point(vertex, "vertices")?;
        }
        let n = vertices.len();
        let edge = |i: usize| (vertices[i], vertices[(i + 1) % n]);
        // Only edges whose boxes meet can meet (or share a vertex): a BVH over the edges finds
        // those pairs, so that checking 100,000 vertices takes milliseconds, not a minute. The
        // pairs are tested in the order of the plain double loop, so the first offending edge
        // is the same.
        let boxes: Vec<Aabb> = (0..n)
            .map(|i| {
                let (a, b) = edge(i);
                Aabb::new(a.inf(&b), a.sup(&b))
            })
            .collect();
        let bvh = crate::math::parry::partitioning::Bvh::from_leaves(
            crate::math::parry::partitioning::BvhBuildStrategy::Binned,
            &boxes,
        );
        let mut candidates = Vec::new();
        for i in 0..n {
            candidates.clear();
            candidates.extend(
                bvh.intersect_aabb(&boxes[i])
                    .map(|j| j as usize)
                    .filter(|&j| j > i),
            );
            candidates.sort_unstable();
            for &j in &candidates {
                if vertices[i] == vertices[j] {
                    return Err(invalid("vertices", j as Real, "distinct vertices"));
                }
                let neighbours = j == i + 1 || (i == 0 && j == n - 1);
                if !neighbours && segments_meet(edge(i), edge(j)) {
                    return Err(invalid(
                        "vertices",
                        j as Real,
                        "a simple polygon (this edge meets an earlier one)",
                    ));
                }
            }
        }
        let (centre, mut local, scale) = box_frame(&vertices);
        let area: Real = (0..n)
            .map(|i| {
                let (a, b) = (local[i], local[(i + 1) % n]);
                a.x * b.y - a.y * b.x
            })
            .sum::<Real>()
            / 2.0;
        if area.is_nan() || area.abs() <= 1e-12 * scale * scale {
            return Err(invalid("vertices", area, "a polygon enclosing an area"));
        }
        if area < 0.0 {
            local.reverse();
        }
        let indices = (0..n as u32).map(|i| [i, (i + 1) % n as u32]).collect();
        let boundary = Polyline::new(local, Some(indices));
        let inradius = polygon_half_thickness(&boundary, scale);
        Ok(Self::from_shape(
            Isometry::from(centre.coords),
            AnyShape::Polygon(Box::new(Polygon { boundary, inradius })),
            inradius,
            ShapeSpec::Polygon(PolygonSpec { vertices }),
        ))
    }
}

/// Whether two closed segments share a point (orientation tests, collinear overlaps included).
fn segments_meet((a, b): (Point, Point), (c, d): (Point, Point)) -> bool {
    let cross =
        |o: &Point, p: &Point, q: &Point| (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x);
    let within = |o: &Point, p: &Point, q: &Point| {
        q.x >= o.x.min(p.x) && q.x <= o.x.max(p.x) && q.y >= o.y.min(p.y) && q.y <= o.y.max(p.y)
    };
    let (d1, d2) = (cross(&c, &d, &a), cross(&c, &d, &b));
    let (d3, d4) = (cross(&a, &b, &c), cross(&a, &b, &d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && within(&c, &d, &a))
        || (d2 == 0.0 && within(&c, &d, &b))
        || (d3 == 0.0 && within(&a, &b, &c))
        || (d4 == 0.0 && within(&a, &b, &d))
}

/// Half the thinnest part of a polygon: ray casts inward from every edge's middle (along its
/// normal) and every vertex (along the bisector).
fn polygon_half_thickness(boundary: &Polyline, scale: Real) -> Real {
    let count = boundary.num_segments() as u32;
    let casts = (0..count)
        .filter_map(|index| {
            let segment = boundary.segment(index);
            let next = boundary.segment((index + 1) % count);
            let (normal, next_normal) = (segment.normal()?, next.normal()?);
            Some([
                (
                    nalgebra::center(&segment.a, &segment.b),
                    normal.into_inner(),
                ),
                (segment.b, normal.into_inner() + next_normal.into_inner()),
            ])
        })
        .flatten();
    half_thinnest_wall(boundary, casts, scale)
}

impl Polygon {
    /// The stand-in gauge `1 + sd / s` at a point of the frame (`boundary::distance_gauge`).
    #[inline]
    fn distance_gauge(&self, local: &Vector) -> (Real, Option<Vector>) {
        let boundary = &self.boundary;
        distance_gauge(
            Point::from(*local),
            self.inradius,
            &boundary.local_aabb(),
            |local| boundary.project_local_point_assuming_solid_interior_ccw(local),
            |(segment, _)| boundary.segment(segment).normal(),
        )
    }
}

impl Shape for Polygon {
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::Polygon
    }

    fn is_convex(&self) -> bool {
        false
    }

    fn aabb(&self, pose: &Isometry) -> Aabb {
        self.boundary.aabb(pose)
    }

    fn local_gauge(&self, local: &Vector) -> (Real, Vector) {
        in_frame(self.distance_gauge(local), self.inradius)
    }

    fn gauge_and_gradient(&self, frame: &Frame, point: &Point) -> (Real, Vector) {
        in_world(self.distance_gauge(&frame.local_point(point)), frame)
    }

    fn support_point(&self, direction: &Vector) -> Point {
        furthest_vertex(self.boundary.vertices(), direction)
    }

    fn same_as(&self, other: &AnyShape) -> bool {
        matches!(other, AnyShape::Polygon(other) if other.boundary.vertices() == self.boundary.vertices())
    }
}
