//! The parameters an obstacle was made from ([`Spec`]), the core obstacle built from them, and
//! the pickle restorer of the shape classes.

use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{invalid, to_py_err, Failure};
use crate::kinds::CoreObstacle;
use crate::obstacle::rotation::RawRotation;
use crate::obstacle::Obstacle;
use crate::output::flat_points;
use crate::{dim, input, Dim};

/// The parameters an obstacle was made from (flat row-major arrays for point lists). The
/// dimension is the core obstacle's.
#[derive(Clone, Debug, PartialEq)]
pub enum Spec {
    /// A superellipse or superellipsoid: the core keeps all its parameters.
    Superquadric,
    Ball {
        centre: Vec<f64>,
        radius: f64,
    },
    Cuboid {
        centre: Vec<f64>,
        half_extents: Vec<f64>,
        /// The raw rotation: `[re, im]` (2D) or `[w, x, y, z]` (3D).
        rotation: Vec<f64>,
    },
    Capsule {
        start: Vec<f64>,
        end: Vec<f64>,
        radius: f64,
    },
    Cylinder {
        start: Vec<f64>,
        end: Vec<f64>,
        radius: f64,
    },
    ConvexPolytope {
        points: Vec<f64>,
    },
    TriangleMesh {
        vertices: Vec<f64>,
        triangles: Vec<u32>,
    },
    /// 2D only: a simple polygon's vertices in order.
    Polygon {
        vertices: Vec<f64>,
    },
}

/// The common arms of [`Spec::of_core`]: a core spec of either dimension (`hs` in scope) as
/// the Python one, the dimension's own arms after the common ones.
macro_rules! of_core_spec {
    ($obstacle:expr, $($own:pat => $value:expr),* $(,)?) => {{
        match $obstacle.spec() {
            S::Superquadric(_) => Spec::Superquadric,
            S::Ball(ball) => Spec::Ball {
                centre: ball.centre.coords.iter().copied().collect(),
                radius: ball.radius,
            },
            S::Cuboid(cuboid) => Spec::Cuboid {
                centre: cuboid.centre.coords.iter().copied().collect(),
                half_extents: cuboid.half_extents.iter().copied().collect(),
                rotation: $obstacle.pose().rotation.raw(),
            },
            S::Capsule(axis) => Spec::Capsule {
                start: axis.start.coords.iter().copied().collect(),
                end: axis.end.coords.iter().copied().collect(),
                radius: axis.radius,
            },
            S::ConvexPolytope(polytope) => Spec::ConvexPolytope {
                points: flat_points(&polytope.points),
            },
            $($own => $value,)*
        }
    }};
}

impl Spec {
    /// The parameters of a core obstacle, read from the spec the core keeps (a cuboid's
    /// rotation from its pose, as [`RawRotation`] stores it).
    pub fn of_core(obstacle: &CoreObstacle) -> Spec {
        match obstacle {
            Dim::D2(o) => dim!(2 => {
                use hs::obstacle::ShapeSpec as S;
                of_core_spec!(o, S::Polygon(polygon) => Spec::Polygon {
                    vertices: flat_points(&polygon.vertices),
                })
            }),
            Dim::D3(o) => dim!(3 => {
                use hs::obstacle::ShapeSpec as S;
                of_core_spec!(o,
                    S::Cylinder(axis) => Spec::Cylinder {
                        start: axis.start.coords.iter().copied().collect(),
                        end: axis.end.coords.iter().copied().collect(),
                        radius: axis.radius,
                    },
                    S::TriangleMesh(mesh) => Spec::TriangleMesh {
                        vertices: flat_points(&mesh.vertices),
                        triangles: mesh.triangles.iter().flatten().copied().collect(),
                    },
                )
            }),
        }
    }
}

/// The shapes both dimensions have, built from a spec by the core crate `hs` in scope.
macro_rules! build_common {
    ($spec:expr) => {{
        let point = |v: &[f64]| hs::Point::from_slice(v);
        match $spec {
            Spec::Ball { centre, radius } => Some(hs::Obstacle::ball(point(centre), *radius)),
            Spec::Cuboid {
                centre,
                half_extents,
                rotation,
            } => Some(hs::Obstacle::cuboid(
                hs::Isometry::from_parts(
                    hs::Vector::from_column_slice(centre).into(),
                    <hs::Rotation as RawRotation>::from_raw(rotation),
                ),
                hs::Vector::from_column_slice(half_extents),
            )),
            Spec::Capsule { start, end, radius } => {
                Some(hs::Obstacle::capsule(point(start), point(end), *radius))
            }
            Spec::ConvexPolytope { points } => {
                Some(hs::Obstacle::convex_polytope(&input::points(points)))
            }
            _ => None,
        }
    }};
}

/// Builds the core obstacle of `spec` in dimension `dim` (not for superquadrics).
pub fn build(dim: usize, spec: &Spec) -> Result<CoreObstacle, Failure> {
    if dim == 2 {
        dim!(2 => {
        let built = match (build_common!(spec), spec) {
            (Some(result), _) => result,
            (None, Spec::Polygon { vertices }) => hs::Obstacle::polygon(input::points(vertices)),
            (None, _) => {
                return Err(Failure::invalid(format!(
                    "{}: a 3D shape, not available in 2D",
                    spec_class(spec)
                )))
            }
        };
        built.map(InDim).map_err(|e| Failure::from(&e))
        })
    } else {
        dim!(3 => {
        let built = match build_common!(spec) {
            Some(result) => result,
            None => match spec {
                Spec::Cylinder { start, end, radius } => hs::Obstacle::cylinder(
                    hs::Point::from_slice(start),
                    hs::Point::from_slice(end),
                    *radius,
                ),
                Spec::TriangleMesh {
                    vertices,
                    triangles,
                } => hs::Obstacle::triangle_mesh(
                    input::points(vertices),
                    triangles
                        .chunks_exact(3)
                        .map(|t| [t[0], t[1], t[2]])
                        .collect(),
                ),
                Spec::Polygon { .. } => {
                    return Err(Failure::invalid(
                        "Polygon: a 2D shape (in 3D, a closed TriangleMesh)",
                    ))
                }
                _ => {
                    return Err(Failure::invalid(
                        "a superquadric is made by Superellipsoid, not from a spec",
                    ))
                }
            },
        };
        built.map(InDim).map_err(|e| Failure::from(&e))
        })
    }
}

/// The Python class name of a spec's shape.
pub(crate) fn spec_class(spec: &Spec) -> &'static str {
    match spec {
        Spec::Superquadric => "Superellipse",
        Spec::Ball { .. } => "Ball",
        Spec::Cuboid { .. } => "Cuboid",
        Spec::Capsule { .. } => "Capsule",
        Spec::Cylinder { .. } => "Cylinder",
        Spec::ConvexPolytope { .. } => "ConvexPolytope",
        Spec::TriangleMesh { .. } => "TriangleMesh",
        Spec::Polygon { .. } => "Polygon",
    }
}

/// The Python parameters of core obstacles (a scene file's, the paper's).
pub fn core_specs(obstacles: &[CoreObstacle]) -> Vec<Arc<Spec>> {
    obstacles
        .iter()
        .map(|o| Arc::new(Spec::of_core(o)))
        .collect()
}

/// Rebuilds a shape from its class name, dimension and parameters (used by pickling).
#[pyfunction]
#[pyo3(name = "_restore_shape")]
pub fn restore_shape(
    py: Python<'_>,
    class_name: &str,
    dim: usize,
    state: &Bound<'_, PyDict>,
) -> PyResult<Py<PyAny>> {
    let bad = || {
        invalid(
            py,
            format!("_restore_shape: inconsistent state of a {class_name}"),
        )
    };
    let get = |name: &str| -> PyResult<Bound<'_, PyAny>> { state.get_item(name)?.ok_or_else(bad) };
    let numbers = |name: &str| -> PyResult<Vec<f64>> { get(name)?.extract().map_err(|_| bad()) };
    let number = |name: &str| -> PyResult<f64> { get(name)?.extract().map_err(|_| bad()) };
    let spec = match class_name {
        "Ball" => Spec::Ball {
            centre: numbers("centre")?,
            radius: number("radius")?,
        },
        "Cuboid" => Spec::Cuboid {
            centre: numbers("centre")?,
            half_extents: numbers("half_extents")?,
            rotation: numbers("rotation")?,
        },
        "Capsule" => Spec::Capsule {
            start: numbers("start")?,
            end: numbers("end")?,
            radius: number("radius")?,
        },
        "Cylinder" => Spec::Cylinder {
            start: numbers("start")?,
            end: numbers("end")?,
            radius: number("radius")?,
        },
        "ConvexPolytope" => Spec::ConvexPolytope {
            points: numbers("points")?,
        },
        "TriangleMesh" => Spec::TriangleMesh {
            vertices: numbers("vertices")?,
            triangles: get("triangles")?.extract().map_err(|_| bad())?,
        },
        "Polygon" => Spec::Polygon {
            vertices: numbers("vertices")?,
        },
        _ => return Err(bad()),
    };
    let lengths_ok = match &spec {
        Spec::Ball { centre, .. } => centre.len() == dim,
        Spec::Cuboid {
            centre,
            half_extents,
            rotation,
        } => centre.len() == dim && half_extents.len() == dim && rotation.len() == 2 * dim - 2,
        Spec::Capsule { start, end, .. } | Spec::Cylinder { start, end, .. } => {
            start.len() == dim && end.len() == dim
        }
        Spec::ConvexPolytope { points } => points.len() % dim == 0,
        Spec::TriangleMesh {
            vertices,
            triangles,
        } => vertices.len() % 3 == 0 && triangles.len() % 3 == 0,
        Spec::Polygon { vertices } => dim == 2 && vertices.len() % 2 == 0,
        Spec::Superquadric => false,
    };
    if !(dim == 2 || dim == 3) || !lengths_ok {
        return Err(bad());
    }
    let core = build(dim, &spec).map_err(|failure| to_py_err(py, failure, None))?;
    Obstacle::object(py, core, Arc::new(spec))
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(restore_shape, module)?)?;
    Ok(())
}
