//! A closed, consistently oriented triangle mesh, taken as the solid it bounds (3D only).

use super::boundary::{
    box_frame, distance_gauge, furthest_vertex, half_thinnest_wall, in_frame, in_world,
};
use super::checks::{check_point, invalid};
use super::shape::{AnyShape, Frame, Shape};
use super::{Obstacle, ObstacleKind, ShapeSpec};
use crate::error::Error;
use crate::math::parry::shape::{Shape as _, TriMesh, TriMeshFlags};
use crate::math::{Aabb, Isometry, Point, Real, Vector};
use serde::{Deserialize, Serialize};

/// A triangle mesh's parameters ([`ShapeSpec::TriangleMesh`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TriangleMeshSpec {
    /// The vertices.
    #[serde(with = "super::coordinates::points")]
    pub vertices: Vec<Point>,
    /// Three vertex indices per triangle, as given (before any turning outward).
    pub triangles: Vec<[u32; 3]>,
}

/// A closed triangle mesh as a solid, in the obstacle's frame (which is the world frame
/// translated to the mesh's bounding-box centre).
#[derive(Clone, Debug)]
pub(super) struct TriangleMesh {
    pub(super) mesh: TriMesh,
    /// The stand-in gauge's length `s`: half the mesh's thinnest wall.
    inradius: Real,
}

impl Obstacle {
    /// The solid bounded by a closed triangle mesh: `vertices` and `triangles` (indices into
    /// `vertices`). Every edge must be shared by exactly two triangles that run it in opposite
    /// directions (a closed, consistently wound surface); a mesh wound inward is turned
    /// outward. Not convex: see [`Obstacle::is_convex`].
    ///
    /// ```
    /// # use hypersnake3d::{Obstacle, Point};
    /// // A tetrahedron.
    /// let vertices = vec![
    ///     Point::new(0.0, 0.0, 0.0), Point::new(1.0, 0.0, 0.0),
    ///     Point::new(0.0, 1.0, 0.0), Point::new(0.0, 0.0, 1.0),
    /// ];
    /// let triangles = vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    /// let solid = Obstacle::triangle_mesh(vertices, triangles).unwrap();
    /// assert!(solid.contains(&Point::new(0.1, 0.1, 0.1)));
    /// assert!(!solid.contains(&Point::new(0.5, 0.5, 0.5)));
    /// ```
    pub fn triangle_mesh(vertices: Vec<Point>, triangles: Vec<[u32; 3]>) -> Result<Self, Error> {
        if vertices.len() < 4 || triangles.len() < 4 {
            return Err(invalid(
                "triangles",
                triangles.len() as Real,
                "a closed mesh (at least 4 vertices and 4 triangles)",
            ));
        }
        for vertex in &vertices {
            check_point(vertex, "vertices")?;
        }
        let spec = TriangleMeshSpec {
            vertices: vertices.clone(),
            triangles: triangles.clone(),
        };
        let mut triangles = triangles;
        let count = vertices.len() as u32;
        for triangle in &triangles {
            for &index in triangle {
                if index >= count {
                    return Err(invalid(
                        "triangles",
                        index as Real,
                        "vertex indices below the number of vertices",
                    ));
                }
            }
            if triangle[0] == triangle[1]
                || triangle[1] == triangle[2]
                || triangle[0] == triangle[2]
            {
                return Err(invalid(
                    "triangles",
                    triangle[0] as Real,
                    "three distinct vertices per triangle",
                ));
            }
        }
        // Closed and consistently wound: every directed edge once, and its reverse once.
        let mut edges: Vec<(u32, u32)> = triangles
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .collect();
        edges.sort_unstable();
        let repeated = edges.windows(2).any(|pair| pair[0] == pair[1]);
        let unmatched = edges
            .iter()
            .filter(|(a, b)| edges.binary_search(&(*b, *a)).is_err())
            .count();
        if repeated || unmatched > 0 {
            return Err(invalid(
                "triangles",
                unmatched as Real,
                "a closed, consistently wound surface (edges without an opposite twin counted)",
            ));
        }
        let (centre, local, scale) = box_frame(&vertices);
        let volume: Real = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| local[i as usize].coords);
                a.dot(&b.cross(&c))
            })
            .sum::<Real>()
            / 6.0;
        if volume.is_nan() || volume.abs() <= 1e-12 * scale * scale * scale {
            return Err(invalid("vertices", volume, "a mesh enclosing a volume"));
        }
        if volume < 0.0 {
            for triangle in &mut triangles {
                triangle.swap(1, 2);
            }
        }
        let mesh = TriMesh::with_flags(local, triangles, TriMeshFlags::ORIENTED)
            .map_err(|_| invalid("triangles", 0.0, "a valid triangle mesh"))?;
        let inradius = mesh_half_thickness(&mesh, scale);
        Ok(Self::from_shape(
            Isometry::from(centre.coords),
            AnyShape::TriangleMesh(Box::new(TriangleMesh { mesh, inradius })),
            inradius,
            ShapeSpec::TriangleMesh(spec),
        ))
    }
}

/// Half the thinnest wall of a mesh: ray casts inward from every facet centre (along its
/// normal) and every vertex (along its pseudo-normal).
fn mesh_half_thickness(mesh: &TriMesh, scale: Real) -> Real {
    let facets = (0..mesh.indices().len() as u32).filter_map(|index| {
        let triangle = mesh.triangle(index);
        triangle
            .normal()
            .map(|normal| (triangle.center(), normal.into_inner()))
    });
    let vertices = mesh
        .pseudo_normals()
        .into_iter()
        .flat_map(|pseudo_normals| {
            mesh.vertices()
                .iter()
                .copied()
                .zip(pseudo_normals.vertices_pseudo_normal.iter().copied())
        });
    half_thinnest_wall(mesh, facets.chain(vertices), scale)
}

impl TriangleMesh {
    /// The stand-in gauge `1 + sd / s` at a point of the frame (`boundary::distance_gauge`),
    /// inside and outside told by parry's pseudo-normals.
    #[inline]
    fn distance_gauge(&self, local: &Vector) -> (Real, Option<Vector>) {
        use crate::math::parry::query::PointQueryWithLocation;
        let mesh = &self.mesh;
        distance_gauge(
            Point::from(*local),
            self.inradius,
            &mesh.local_aabb(),
            |local| mesh.project_local_point_and_get_location(&local, false),
            |(triangle, _)| mesh.triangle(triangle).normal(),
        )
    }
}

impl Shape for TriangleMesh {
    fn kind(&self) -> ObstacleKind {
        ObstacleKind::TriangleMesh
    }

    fn is_convex(&self) -> bool {
        false
    }

    fn aabb(&self, pose: &Isometry) -> Aabb {
        self.mesh.compute_aabb(pose)
    }

    fn local_gauge(&self, local: &Vector) -> (Real, Vector) {
        in_frame(self.distance_gauge(local), self.inradius)
    }

    fn gauge_and_gradient(&self, frame: &Frame, point: &Point) -> (Real, Vector) {
        in_world(self.distance_gauge(&frame.local_point(point)), frame)
    }

    fn support_point(&self, direction: &Vector) -> Point {
        furthest_vertex(self.mesh.vertices(), direction)
    }

    fn same_as(&self, other: &AnyShape) -> bool {
        matches!(other, AnyShape::TriangleMesh(other)
            if other.mesh.vertices() == self.mesh.vertices()
                && other.mesh.indices() == self.mesh.indices())
    }
}
