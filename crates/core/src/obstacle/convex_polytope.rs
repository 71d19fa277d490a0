//! The convex hull of a set of points: a convex polygon (2D) or polyhedron (3D).

use super::checks::{check_point, invalid};
use super::shape::{AnyShape, Frame, Shape};
use super::{Obstacle, ObstacleKind, ShapeSpec};
use crate::error::Error;
use crate::math::parry::shape::{Shape as _, SupportMap};
use crate::math::{Aabb, Isometry, Point, Real, Vector, DIM};
use serde::{Deserialize, Serialize};

/// A convex polytope's parameters ([`ShapeSpec::ConvexPolytope`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConvexPolytopeSpec {
    /// The points whose convex hull it is (at least DIM + 1, not all on one line or plane).
    #[serde(with = "super::coordinates::points")]
    pub points: Vec<Point>,
}

#[cfg(feature = "dim2")]
use crate::math::parry::shape::ConvexPolygon as ParryPolytope;
#[cfg(feature = "dim3")]
use crate::math::parry::shape::ConvexPolyhedron as ParryPolytope;

/// A convex polytope about its centre (the mean of its hull's vertices): parry's hull in the
/// obstacle's frame and its facets as planes `n . x = d` with `d > 0`.
#[derive(Clone, Debug)]
pub(super) struct ConvexPolytope {
    pub(super) hull: ParryPolytope,
    // (unit outward normal / offset): the gauge is the largest `n . x / d`.
    scaled_normals: Vec<Vector>,
}

impl Obstacle {
    /// The convex hull of `points` (at least `DIM + 1` of them, not all on one line or
    /// plane), about the mean of the hull's vertices.
    ///
    /// ```
    /// # use hypersnake2d::{Obstacle, Point};
    /// let triangle = Obstacle::convex_polytope(&[
    ///     Point::new(0.0, 0.0), Point::new(3.0, 0.0), Point::new(0.0, 3.0), Point::new(0.5, 0.5),
    /// ]).unwrap();
    /// assert!(triangle.contains(&Point::new(1.0, 1.0)));
    /// assert!(!triangle.contains(&Point::new(2.0, 2.0)));
    /// ```
    pub fn convex_polytope(points: &[Point]) -> Result<Self, Error> {
        if points.len() <= DIM {
            return Err(invalid(
                "points",
                points.len() as Real,
                "at least DIM + 1 points",
            ));
        }
        for point in points {
            check_point(point, "points")?;
        }
        // parry's hull asserts (panics) on points that coincide after rounding (a triangle
        // far from the origin) or whose squared distances underflow (a spread of 1e-300):
        // such points span no solid at double precision, and are refused first. The hull is
        // then taken of the points centred and scaled to a unit spread, where its tolerances
        // are meaningful.
        let lower = points.iter().fold(points[0], |m, p| m.inf(p));
        let upper = points.iter().fold(points[0], |m, p| m.sup(p));
        let spread = (upper - lower).max();
        let magnitude = lower.coords.amax().max(upper.coords.amax());
        if !(spread > 1e-150 && spread > 1e-10 * magnitude) {
            return Err(invalid(
                "points",
                spread,
                "points that span a solid in double precision: their spread (the value here) over 1e-150 and over 1e-10 of their coordinates",
            ));
        }
        let middle = nalgebra::center(&lower, &upper);
        let unit: Vec<Point> = points
            .iter()
            .map(|p| Point::from((p - middle) / spread))
            .collect();
        let unit_hull = ParryPolytope::from_convex_hull(&unit)
            .ok_or_else(|| invalid("points", points.len() as Real, "points spanning a solid"))?;
        // The hull's vertices are copies of scaled input points: take back the points given.
        let bits = |p: &Point| -> [u64; DIM] { std::array::from_fn(|i| p[i].to_bits()) };
        let given: std::collections::HashMap<[u64; DIM], usize> = unit
            .iter()
            .enumerate()
            .map(|(index, p)| (bits(p), index))
            .collect();
        let vertices: Vec<Point> = unit_hull
            .points()
            .iter()
            .map(|v| {
                given
                    .get(&bits(v))
                    .map_or(middle + v.coords * spread, |&k| points[k])
            })
            .collect();
        let centre = Point::from(
            vertices
                .iter()
                .fold(Vector::zeros(), |sum, vertex| sum + vertex.coords)
                / vertices.len() as Real,
        );
        let local: Vec<Point> = vertices.iter().map(|v| Point::from(v - centre)).collect();
        let hull = ParryPolytope::from_convex_hull(&local)
            .ok_or_else(|| invalid("points", points.len() as Real, "points spanning a solid"))?;
        let planes = facet_planes(&hull);
        let extent = local.iter().map(|v| v.coords.norm()).fold(0.0, Real::max);
        let inradius = planes
            .iter()
            .map(|(_, offset)| *offset)
            .fold(Real::INFINITY, Real::min);
        if inradius.is_nan() || inradius <= 1e-9 * extent {
            return Err(invalid("points", inradius, "points spanning a solid"));
        }
        let scaled_normals = planes
            .iter()
            .map(|(normal, offset)| normal / *offset)
            .collect();
        Ok(Self::from_shape(
            Isometry::from(centre.coords),
            AnyShape::ConvexPolytope(Box::new(ConvexPolytope {
                hull,
                scaled_normals,
            })),
            inradius,
            ShapeSpec::ConvexPolytope(ConvexPolytopeSpec {
                points: points.to_vec(),
            }),
        ))
    }
}

/// Each facet of a hull about the origin as (unit outward normal, offset > 0).
#[cfg(feature = "dim2")]
fn facet_planes(hull: &ParryPolytope) -> Vec<(Vector, Real)> {
    hull.points()
        .iter()
        .zip(hull.normals())
        .map(|(point, normal)| (normal.into_inner(), normal.dot(&point.coords)))
        .collect()
}

#[cfg(feature = "dim3")]
fn facet_planes(hull: &ParryPolytope) -> Vec<(Vector, Real)> {
    let adjacent = hull.vertices_adj_to_face();
    hull.faces()
        .iter()
        .map(|face| {
            let vertex = hull.points()[adjacent[face.first_vertex_or_edge as usize] as usize];
            let normal = face.normal.into_inner();
            (normal, normal.dot(&vertex.coords))
        })
        .collect()
}

impl Shape for ConvexPolytope {
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::ConvexPolytope
    }

    fn aabb(&self, pose: &Isometry) -> Aabb {
        self.hull.compute_aabb(pose)
    }

    /// The largest `n . x / d` over the facets (0 where all are negative: at the centre).
    #[inline]
    fn local_gauge(&self, local: &Vector) -> (Real, Vector) {
        let mut best = (Real::NEG_INFINITY, Vector::zeros());
        for scaled_normal in &self.scaled_normals {
            let value = scaled_normal.dot(local);
            if value > best.0 {
                best = (value, *scaled_normal);
            }
        }
        if best.0 <= 0.0 {
            (0.0, Vector::zeros())
        } else {
            best
        }
    }

    /// Not symmetric about its centre: the larger gauge of the two ways.
    #[inline]
    fn gauge_of_direction(&self, frame: &Frame, direction: &Vector) -> Real {
        let local = frame.local_vector(direction);
        self.local_gauge(&local).0.max(self.local_gauge(&-local).0)
    }

    #[inline]
    fn support_point(&self, direction: &Vector) -> Point {
        self.hull.local_support_point(direction)
    }

    fn same_as(&self, other: &AnyShape) -> bool {
        matches!(other, AnyShape::ConvexPolytope(other) if other.hull.points() == self.hull.points())
    }
}
