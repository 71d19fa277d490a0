//! `Obstacle.boundary`: an obstacle's boundary for drawing, from parry's own tessellations
//! (`to_polyline` in 2D, `to_trimesh` in 3D) of its shapes, the convex hull parry computes
//! for a polytope, a polygon's or mesh's own vertices, and the parametric form of the paper's
//! eq. (8) for a superquadric; posed in the world.

use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;

use crate::errors::invalid;
use crate::kinds::CoreObstacle;
use crate::obstacle::spec::Spec;
use crate::output::flat_points;
use crate::{dim, input, Dim};

/// `sgn(v) |v|^e`.
fn signed_power(value: f64, exponent: f64) -> f64 {
    value.signum() * value.abs().powf(exponent)
}

/// Row-major points of `dim` coordinates as a (n, dim) array.
fn rows<'py>(py: Python<'py>, values: Vec<f64>, dim: usize) -> Bound<'py, PyAny> {
    Array2::from_shape_vec((values.len() / dim, dim), values)
        .expect("whole rows")
        .into_pyarray(py)
        .into_any()
}

/// Triangles as an int64 (m, 3) array.
fn triangles<'py>(py: Python<'py>, triangles: &[[u32; 3]]) -> Bound<'py, PyAny> {
    let values: Vec<i64> = triangles.iter().flatten().map(|&i| i64::from(i)).collect();
    Array2::from_shape_vec((triangles.len(), 3), values)
        .expect("whole triangles")
        .into_pyarray(py)
        .into_any()
}

/// The boundary of `core` (made from `spec`) with `resolution` subdivisions of a full turn:
/// 2D, the vertices of a closed polygon, counter-clockwise, (m, 2); 3D, `(vertices (m, 3),
/// triangles (k, 3))`.
pub fn boundary<'py>(
    py: Python<'py>,
    core: &CoreObstacle,
    spec: &Spec,
    resolution: u32,
) -> PyResult<Bound<'py, PyAny>> {
    if !(3..=4096).contains(&resolution) {
        return Err(invalid(
            py,
            format!("resolution: is {resolution}, expected 3 to 4096"),
        ));
    }
    match core {
        Dim::D2(o) => dim!(2 => {
            use hs::math::parry::shape::{Ball, Capsule, ConvexPolygon, Cuboid};
            let pose = *o.pose();
            let posed = |local: Vec<hs::Point>| -> Vec<hs::Point> {
                local.iter().map(|p| pose * p).collect()
            };
            let outline: Vec<hs::Point> = match spec {
                Spec::Superquadric => {
                    let q = o.as_superquadric().expect("a superquadric spec");
                    let (a, eps) = (q.semi_axes(), q.exponents()[0]);
                    posed(
                        (0..resolution)
                            .map(|k| {
                                let t =
                                    std::f64::consts::TAU * f64::from(k) / f64::from(resolution);
                                hs::Point::new(
                                    a[0] * signed_power(t.cos(), eps),
                                    a[1] * signed_power(t.sin(), eps),
                                )
                            })
                            .collect(),
                    )
                }
                Spec::Ball { centre, radius } => Ball::new(*radius)
                    .to_polyline(resolution)
                    .iter()
                    .map(|p| p + hs::Vector::from_column_slice(centre))
                    .collect(),
                Spec::Cuboid { half_extents, .. } => {
                    posed(Cuboid::new(hs::Vector::from_column_slice(half_extents)).to_polyline())
                }
                Spec::Capsule { start, end, radius } => Capsule::new(
                    hs::Point::from_slice(start),
                    hs::Point::from_slice(end),
                    *radius,
                )
                .to_polyline(resolution.div_ceil(2).max(2)),
                Spec::ConvexPolytope { points } => {
                    ConvexPolygon::from_convex_hull(&input::points(points))
                        .map(|hull| hull.points().to_vec())
                        .ok_or_else(|| invalid(py, "points: no convex hull (collinear points)"))?
                }
                Spec::Polygon { vertices } => input::points(vertices),
                Spec::Cylinder { .. } | Spec::TriangleMesh { .. } => {
                    return Err(invalid(py, "a 3D shape in a 2D obstacle"))
                }
            };
            Ok(rows(py, flat_points(&outline), 2))
        }),
        Dim::D3(o) => dim!(3 => {
            use hs::math::parry::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder};
            let pose = *o.pose();
            let posed = |(local, faces): (Vec<hs::Point>, Vec<[u32; 3]>)| {
                (local.iter().map(|p| pose * p).collect::<Vec<_>>(), faces)
            };
            let (vertices, faces): (Vec<hs::Point>, Vec<[u32; 3]>) = match spec {
                Spec::Superquadric => {
                    let q = o.as_superquadric().expect("a superquadric spec");
                    posed(superquadric_mesh(q.semi_axes(), q.exponents(), resolution))
                }
                Spec::Ball { radius, .. } => {
                    posed(Ball::new(*radius).to_trimesh(resolution, resolution / 2 + 1))
                }
                Spec::Cuboid { half_extents, .. } => {
                    posed(Cuboid::new(hs::Vector::from_column_slice(half_extents)).to_trimesh())
                }
                Spec::Capsule { start, end, radius } => Capsule::new(
                    hs::Point::from_slice(start),
                    hs::Point::from_slice(end),
                    *radius,
                )
                .to_trimesh(resolution, (resolution / 2 + 1) & !1),
                Spec::Cylinder { start, end, radius } => {
                    let half_height =
                        0.5 * (hs::Point::from_slice(end) - hs::Point::from_slice(start)).norm();
                    posed(Cylinder::new(half_height, *radius).to_trimesh(resolution))
                }
                Spec::ConvexPolytope { points } => {
                    ConvexPolyhedron::from_convex_hull(&input::points(points))
                        .map(|hull| hull.to_trimesh())
                        .ok_or_else(|| invalid(py, "points: no convex hull (coplanar points)"))?
                }
                Spec::TriangleMesh {
                    vertices,
                    triangles: faces,
                } => (
                    input::points(vertices),
                    faces.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
                ),
                Spec::Polygon { .. } => return Err(invalid(py, "a 2D shape in a 3D obstacle")),
            };
            Ok((rows(py, flat_points(&vertices), 3), triangles(py, &faces))
                .into_pyobject(py)?
                .into_any())
        }),
    }
}

/// A superellipsoid's surface (local frame) on a grid of `resolution` longitudes and
/// `resolution / 2` latitudes of the parametric form `x = a1 c(eta)^e2 c(w)^e1`,
/// `y = a2 c(eta)^e2 s(w)^e1`, `z = a3 s(eta)^e2` (signed powers), the poles shared.
fn superquadric_mesh(
    semi_axes: &nalgebra::Vector3<f64>,
    exponents: &[f64],
    resolution: u32,
) -> (Vec<nalgebra::Point3<f64>>, Vec<[u32; 3]>) {
    use std::f64::consts::{FRAC_PI_2, PI, TAU};
    let (e1, e2) = (exponents[0], exponents[1]);
    let (columns, rings) = (resolution, (resolution / 2).max(2));
    let point = |eta: f64, omega: f64| {
        let c = signed_power(eta.cos(), e2);
        nalgebra::Point3::new(
            semi_axes[0] * c * signed_power(omega.cos(), e1),
            semi_axes[1] * c * signed_power(omega.sin(), e1),
            semi_axes[2] * signed_power(eta.sin(), e2),
        )
    };
    let mut vertices = vec![point(-FRAC_PI_2, 0.0)];
    for ring in 1..rings {
        let eta = -FRAC_PI_2 + PI * f64::from(ring) / f64::from(rings);
        for column in 0..columns {
            vertices.push(point(eta, TAU * f64::from(column) / f64::from(columns)));
        }
    }
    vertices.push(point(FRAC_PI_2, 0.0));
    let top = vertices.len() as u32 - 1;
    let at = |ring: u32, column: u32| 1 + (ring - 1) * columns + column % columns;
    let mut faces = Vec::new();
    for column in 0..columns {
        faces.push([0, at(1, column + 1), at(1, column)]);
        faces.push([top, at(rings - 1, column), at(rings - 1, column + 1)]);
    }
    for ring in 1..rings - 1 {
        for column in 0..columns {
            let (a, b) = (at(ring, column), at(ring, column + 1));
            let (c, d) = (at(ring + 1, column), at(ring + 1, column + 1));
            faces.push([a, b, d]);
            faces.push([a, d, c]);
        }
    }
    (vertices, faces)
}
