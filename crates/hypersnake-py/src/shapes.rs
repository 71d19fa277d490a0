//! Every obstacle shape: the base class `Obstacle` (the core's `Obstacle` of either dimension,
//! with the parameters it was made from) and its subclasses `Ball`, `Cuboid`, `Capsule`,
//! `Cylinder`, `ConvexPolytope`, `TriangleMesh` and `Polygon` (the superquadric classes, in `objects.rs`,
//! extend it too).
//!
//! The core obstacle does not keep every parameter it was made from (a capsule keeps its centre,
//! rotation and half-height, not its end points; a hull keeps its vertices about their mean), so
//! each Python obstacle carries a [`Spec`] beside it: the parameters as given. Properties, `repr`
//! and pickling read the spec; pickling rebuilds the obstacle from it through the same
//! constructor, so that a round trip gives the same obstacle bit for bit.

use std::sync::Arc;

use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::{invalid, to_py_err, Failure};
use crate::objects::{array2, flat, rotation3, RawRotation, Superellipse, Superellipsoid};
use crate::{dim, input, Dim};

/// The core obstacle of either dimension.
pub type CoreObstacle = Dim<hypersnake2d::Obstacle, hypersnake3d::Obstacle>;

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

/// Points as one row-major list of numbers.
fn flat_points<const D: usize>(points: &[nalgebra::Point<f64, D>]) -> Vec<f64> {
    points
        .iter()
        .flat_map(|p| p.coords.iter().copied())
        .collect()
}

impl Spec {
    /// The parameters of a core obstacle, read from the spec the core keeps (a cuboid's
    /// rotation from its pose, as [`RawRotation`] stores it).
    pub fn of_core(obstacle: &CoreObstacle) -> Spec {
        match obstacle {
            Dim::D2(o) => {
                use hs::obstacle::ShapeSpec as S;
                use hypersnake2d as hs;
                of_core_spec!(o, S::Polygon(polygon) => Spec::Polygon {
                    vertices: flat_points(&polygon.vertices),
                })
            }
            Dim::D3(o) => {
                use hs::obstacle::ShapeSpec as S;
                use hypersnake3d as hs;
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
            }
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
                let points: Vec<hs::Point> = points.chunks_exact(hs::DIM).map(point).collect();
                Some(hs::Obstacle::convex_polytope(&points))
            }
            _ => None,
        }
    }};
}

/// Builds the core obstacle of `spec` in dimension `dim` (not for superquadrics).
pub fn build(dim: usize, spec: &Spec) -> Result<CoreObstacle, Failure> {
    if dim == 2 {
        use hypersnake2d as hs;
        let built = match (build_common!(spec), spec) {
            (Some(result), _) => result,
            (None, Spec::Polygon { vertices }) => hs::Obstacle::polygon(
                vertices
                    .chunks_exact(2)
                    .map(hs::Point::from_slice)
                    .collect(),
            ),
            (None, _) => {
                return Err(Failure::invalid(format!(
                    "{}: a 3D shape, not available in 2D",
                    spec_class(spec)
                )))
            }
        };
        built.map(Dim::D2).map_err(|e| Failure::from(&e))
    } else {
        use hypersnake3d as hs;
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
                    vertices
                        .chunks_exact(3)
                        .map(hs::Point::from_slice)
                        .collect(),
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
        built.map(Dim::D3).map_err(|e| Failure::from(&e))
    }
}

/// The Python class name of a spec's shape.
fn spec_class(spec: &Spec) -> &'static str {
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

/// `[1, 2.5]` for a list of numbers (Rust's shortest round-trip formatting).
fn list(values: &[f64]) -> String {
    let parts: Vec<String> = values.iter().map(|v| format!("{v}")).collect();
    format!("[{}]", parts.join(", "))
}

/// `[[1, 2], [3, 4]]` for row-major values with `cols` columns; beyond 1,000 numbers the first
/// and last three rows and the count, as numpy summarises a long array (a repr of a
/// 100,000-vertex polygon stays a line).
fn rows(values: &[f64], cols: usize) -> String {
    // As numpy: whole up to 1,000 numbers (a repr that `eval` reads back), else summarised.
    const SHOWN_NUMBERS: usize = 1000;
    let all: Vec<&[f64]> = values.chunks_exact(cols).collect();
    if values.len() <= SHOWN_NUMBERS {
        let parts: Vec<String> = all.into_iter().map(list).collect();
        return format!("[{}]", parts.join(", "));
    }
    let head: Vec<String> = all[..3].iter().map(|row| list(row)).collect();
    let tail: Vec<String> = all[all.len() - 3..].iter().map(|row| list(row)).collect();
    format!(
        "[{}, ..., {}] ({} rows)",
        head.join(", "),
        tail.join(", "),
        all.len()
    )
}

// ---------------------------------------------------------------------------------------
// The base class

/// An obstacle of any shape, in 2D or 3D: the base class of :class:`Superellipse`,
/// :class:`Superellipsoid`, :class:`Ball`, :class:`Cuboid`, :class:`Capsule`,
/// :class:`Cylinder`, :class:`ConvexPolytope`, :class:`TriangleMesh` and :class:`Polygon`. Not
/// made directly;
/// every obstacle is immutable, picklable (bit for bit), compared by value with ``==``, and
/// any mix of them of one dimension makes a :class:`Scene`.
///
/// Every obstacle answers the questions the link step asks (the same clearance constraint
/// for every shape):
///
/// - :meth:`gauge`: ``g`` < 1 inside, 1 on the surface, > 1 outside. For a convex shape about
///   its ``centre`` this is the Minkowski gauge (``g(c + t (x - c)) = t g(x)``, in closed form
///   per shape); a triangle mesh or a polygon, not convex, has ``g = 1 + sd / inradius``
///   instead, with ``sd`` the signed distance to its surface (negative inside);
/// - :attr:`inradius`: ``1 / inradius`` bounds the gauge's gradient;
/// - :meth:`support`: the support function ``h(n) = max n . x`` over the obstacle (what GJK
///   measures the whole-body clearance with);
/// - :attr:`bounds`: an axis-aligned box holding it.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> shapes = [hs.Ball([0, 0], 1.0), hs.Cuboid([3, 0], [0.5, 1.0]), hs.Superellipse([6, 0], [1, 1], 0.5)]
/// >>> all(isinstance(s, hs.Obstacle) for s in shapes), [s.kind for s in shapes]
/// (True, ['ball', 'cuboid', 'superquadric'])
/// >>> len(hs.Scene(shapes))
/// 3
#[pyclass(subclass, frozen, module = "hypersnake._core")]
pub struct Obstacle {
    pub core: Arc<CoreObstacle>,
    pub spec: Arc<Spec>,
}

impl Obstacle {
    fn gauges(&self, points: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
        let (values, _) = input::matrix(points, name, None, Some(self.core.dim()))?;
        let py = points.py();
        dim!(&*self.core, o => input::map_rows(py, &values, hs::DIM, |p| o.gauge(&hs::Point::from_slice(p))))
    }

    fn kind_name(&self) -> &'static str {
        dim!(&*self.core, o => o.kind().name())
    }

    /// The Python object for a core obstacle and its spec: an instance of the right subclass.
    pub fn object(py: Python<'_>, core: CoreObstacle, spec: Arc<Spec>) -> PyResult<Py<PyAny>> {
        let superquadric = match &core {
            Dim::D2(o) if *spec == Spec::Superquadric => o.as_superquadric().copied().map(Dim::D2),
            Dim::D3(o) if *spec == Spec::Superquadric => o.as_superquadric().copied().map(Dim::D3),
            _ => None,
        };
        let base = PyClassInitializer::from(Obstacle {
            core: Arc::new(core),
            spec: Arc::clone(&spec),
        });
        Ok(match (&*spec, superquadric) {
            (Spec::Superquadric, Some(Dim::D2(inner))) => {
                Py::new(py, base.add_subclass(Superellipse { inner }))?.into_any()
            }
            (Spec::Superquadric, Some(Dim::D3(inner))) => {
                Py::new(py, base.add_subclass(Superellipsoid { inner }))?.into_any()
            }
            (Spec::Superquadric, None) => {
                return Err(invalid(py, "inconsistent obstacle: not a superquadric"))
            }
            (Spec::Ball { .. }, _) => Py::new(py, base.add_subclass(Ball))?.into_any(),
            (Spec::Cuboid { .. }, _) => Py::new(py, base.add_subclass(Cuboid))?.into_any(),
            (Spec::Capsule { .. }, _) => Py::new(py, base.add_subclass(Capsule))?.into_any(),
            (Spec::Cylinder { .. }, _) => Py::new(py, base.add_subclass(Cylinder))?.into_any(),
            (Spec::ConvexPolytope { .. }, _) => {
                Py::new(py, base.add_subclass(ConvexPolytope))?.into_any()
            }
            (Spec::TriangleMesh { .. }, _) => {
                Py::new(py, base.add_subclass(TriangleMesh))?.into_any()
            }
            (Spec::Polygon { .. }, _) => Py::new(py, base.add_subclass(Polygon))?.into_any(),
        })
    }

    /// The base of a new shape built from `spec` in `dim`, or the error naming the field.
    fn init(py: Python<'_>, dim: usize, spec: Spec) -> PyResult<PyClassInitializer<Obstacle>> {
        let core = build(dim, &spec).map_err(|failure| to_py_err(py, failure, None))?;
        Ok(PyClassInitializer::from(Obstacle {
            core: Arc::new(core),
            spec: Arc::new(spec),
        }))
    }
}

#[pymethods]
impl Obstacle {
    /// 2 or 3.
    #[getter]
    fn dim(&self) -> usize {
        self.core.dim()
    }

    /// The shape's name: ``"superquadric"``, ``"ball"``, ``"cuboid"``, ``"capsule"``,
    /// ``"cylinder"``, ``"convex_polytope"``, ``"triangle_mesh"`` or ``"polygon"`` (as scene
    /// files spell it).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Capsule([0, 0], [1, 0], 0.2).kind
    /// 'capsule'
    #[getter]
    fn kind(&self) -> &'static str {
        self.kind_name()
    }

    /// The centre (the origin of the obstacle's frame, which the gauge scales about), shape
    /// (dim,): a ball's or box's centre, the midpoint of a capsule's or cylinder's axis, the
    /// mean of a polytope's vertices, the centre of a mesh's bounding box.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Capsule([0, 0], [2, 0], 0.5).centre
    /// array([1., 0.])
    #[getter]
    fn centre<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        dim!(&*self.core, o => flat(py, o.centre().coords.as_slice()))
    }

    /// The rotation of the obstacle's frame as a (dim, dim) matrix (columns: its axes in
    /// world coordinates). A capsule's or cylinder's axis is its frame's y axis.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> import numpy as np
    /// >>> hs.Cuboid([0, 0], [1, 1], angle=np.pi / 2).rotation_matrix.round(12) + 0.0
    /// array([[ 0., -1.],
    ///        [ 1.,  0.]])
    #[getter]
    fn rotation_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let (values, dim) = dim!(&*self.core, o => {
            let m = o.pose().rotation.to_rotation_matrix().into_inner();
            let values: Vec<f64> = (0..hs::DIM)
                .flat_map(|r| (0..hs::DIM).map(move |c| m[(r, c)]))
                .collect();
            (values, hs::DIM)
        });
        array2(py, values, dim)
    }

    /// A length ``r`` with ``|grad g| <= 1 / r``: for a convex shape the radius of a ball
    /// about the centre that lies inside it; for a mesh the half-thickness of its thinnest
    /// wall.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Cuboid([0, 0, 0], [1.0, 0.25, 2.0]).inradius
    /// 0.25
    #[getter]
    fn inradius(&self) -> f64 {
        dim!(&*self.core, o => o.inradius())
    }

    /// Whether the shape is convex (every shape but :class:`TriangleMesh`).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Ball([0, 0, 0], 1.0).is_convex
    /// True
    #[getter]
    fn is_convex(&self) -> bool {
        dim!(&*self.core, o => o.is_convex())
    }

    /// An axis-aligned box holding the obstacle: ``[lower, upper]``, shape (2, dim).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Ball([1, 0], 0.5).bounds
    /// array([[ 0.5, -0.5],
    ///        [ 1.5,  0.5]])
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let (values, dim) = dim!(&*self.core, o => {
            let aabb = o.aabb();
            let values: Vec<f64> = aabb.mins.iter().chain(aabb.maxs.iter()).copied().collect();
            (values, hs::DIM)
        });
        array2(py, values, dim)
    }

    /// The gauge at each point: < 1 inside, 1 on the surface, > 1 outside (see the class docs).
    ///
    /// Parameters
    /// ----------
    /// points : array_like
    ///     Shape (n, dim).
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     float64, shape (n,).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Ball([0, 0], 2.0).gauge([[3.0, 4.0], [1.0, 0.0]])
    /// array([2.5, 0.5])
    fn gauge<'py>(&self, points: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(self.gauges(points, "points")?.into_pyarray(points.py()))
    }

    /// The clearance ``g - 1`` at each point: negative inside, 0 on the surface.
    ///
    /// Parameters
    /// ----------
    /// points : array_like
    ///     Shape (n, dim).
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     float64, shape (n,).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Ball([0, 0], 2.0).clearance([[3.0, 4.0]])
    /// array([1.5])
    fn clearance<'py>(&self, points: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let gauges: Vec<f64> = self
            .gauges(points, "points")?
            .into_iter()
            .map(|g| g - 1.0)
            .collect();
        Ok(gauges.into_pyarray(points.py()))
    }

    /// Whether ``point`` lies strictly inside (``g < 1``).
    ///
    /// Parameters
    /// ----------
    /// point : array_like
    ///     Shape (dim,).
    ///
    /// Returns
    /// -------
    /// bool
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Cuboid([0, 0], [1.0, 0.5]).contains([0.9, 0.4])
    /// True
    fn contains(&self, point: &Bound<'_, PyAny>) -> PyResult<bool> {
        let values = input::vector(point, "point", self.core.dim())?;
        Ok(dim!(&*self.core, o => o.contains(&hs::Point::from_slice(&values))))
    }

    /// The support function ``h(n) = max { n . x : x in the obstacle }`` for each direction. For a
    /// mesh, that of its convex hull.
    ///
    /// Parameters
    /// ----------
    /// directions : array_like
    ///     Shape (n, dim), any lengths.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     float64, shape (n,).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Capsule([0, 0], [4, 0], 0.5).support([[1.0, 0.0], [0.0, 2.0]])
    /// array([4.5, 1. ])
    fn support<'py>(&self, directions: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (values, _) = input::matrix(directions, "directions", None, Some(self.core.dim()))?;
        let py = directions.py();
        let out = dim!(&*self.core, o => input::map_rows(py, &values, hs::DIM,
            |d| o.support_function(&hs::Vector::from_column_slice(d))))?;
        Ok(out.into_pyarray(directions.py()))
    }

    /// Where the ray from :attr:`centre` along each direction leaves the obstacle: points of gauge
    /// 1. Convex shapes only (a mesh raises :class:`InvalidInputError`: draw its triangles).
    ///
    /// Parameters
    /// ----------
    /// directions : array_like
    ///     Shape (n, dim), non-zero.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     float64, shape (n, dim).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Cuboid([0, 0], [2.0, 1.0]).surface_points([[1.0, 1.0], [0.0, -3.0]])
    /// array([[ 1.,  1.],
    ///        [ 0., -1.]])
    fn surface_points<'py>(
        &self,
        directions: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let py = directions.py();
        let dim = self.core.dim();
        if !dim!(&*self.core, o => o.is_convex()) {
            return Err(invalid(
                py,
                "surface_points: a triangle mesh is not star-shaped about a centre; draw its vertices and triangles",
            ));
        }
        let (values, _) = input::matrix(directions, "directions", None, Some(dim))?;
        let mut out = Vec::with_capacity(values.len());
        for (k, d) in values.chunks_exact(dim).enumerate() {
            let point: Option<Vec<f64>> = dim!(&*self.core, o => o
                .surface_point(&hs::Vector::from_column_slice(d))
                .map(|p| p.coords.iter().copied().collect()));
            match point {
                Some(p) => out.extend(p),
                None => {
                    return Err(invalid(
                        py,
                        format!("directions[{k}]: expected a non-zero direction"),
                    ))
                }
            }
        }
        Ok(array2(py, out, dim))
    }

    /// The obstacle's boundary, for drawing: parry's own tessellation of its ball, box, capsule or
    /// cylinder, the convex hull parry computes for a polytope, a polygon's or mesh's own vertices,
    /// and the paper's parametric form for a superquadric; in world coordinates.
    ///
    /// Parameters
    /// ----------
    /// resolution : int
    ///     Points a full turn (3 to 4096) for the curved shapes.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray or (numpy.ndarray, numpy.ndarray)
    ///     2D: the vertices of a closed polygon, counter-clockwise, float64 (m, 2). 3D:
    ///     ``(vertices, triangles)``, float64 (m, 3) and int64 (k, 3).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> disc = hs.Ball([1.0, 0.0], 0.5)
    /// >>> outline = disc.boundary(32)
    /// >>> outline.shape, bool(abs(disc.gauge(outline) - 1).max() < 1e-12)
    /// ((32, 2), True)
    /// >>> vertices, triangles = hs.Cuboid([0, 0, 0], [1, 2, 3]).boundary()
    /// >>> vertices.shape, triangles.shape
    /// ((8, 3), (12, 3))
    #[pyo3(signature = (resolution = 64))]
    fn boundary<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = input::resolution)] resolution: u32,
    ) -> PyResult<Bound<'py, PyAny>> {
        crate::boundary::boundary(py, &self.core, &self.spec, resolution)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        let Ok(other) = other.cast::<Obstacle>() else {
            return false;
        };
        let other = other.get();
        *self.spec == *other.spec
            && match (&*self.core, &*other.core) {
                (Dim::D2(a), Dim::D2(b)) => a == b,
                (Dim::D3(a), Dim::D3(b)) => a == b,
                _ => false,
            }
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let restore = py.import("hypersnake._core")?.getattr("_restore_shape")?;
        let dim = self.core.dim();
        let state = PyDict::new(py);
        match &*self.spec {
            Spec::Superquadric => {
                return Err(invalid(py, "a superquadric pickles through its own class"))
            }
            Spec::Ball { centre, radius } => {
                state.set_item("centre", centre.clone())?;
                state.set_item("radius", *radius)?;
            }
            Spec::Cuboid {
                centre,
                half_extents,
                rotation,
            } => {
                state.set_item("centre", centre.clone())?;
                state.set_item("half_extents", half_extents.clone())?;
                state.set_item("rotation", rotation.clone())?;
            }
            Spec::Capsule { start, end, radius } | Spec::Cylinder { start, end, radius } => {
                state.set_item("start", start.clone())?;
                state.set_item("end", end.clone())?;
                state.set_item("radius", *radius)?;
            }
            Spec::ConvexPolytope { points } => state.set_item("points", points.clone())?,
            Spec::TriangleMesh {
                vertices,
                triangles,
            } => {
                state.set_item("vertices", vertices.clone())?;
                state.set_item("triangles", triangles.clone())?;
            }
            Spec::Polygon { vertices } => state.set_item("vertices", vertices.clone())?,
        }
        let args = (spec_class(&self.spec), dim, state)
            .into_pyobject(py)?
            .into_any();
        PyTuple::new(py, [restore, args])
    }

    fn __repr__(&self) -> String {
        let dim = self.core.dim();
        match &*self.spec {
            Spec::Superquadric => format!("<{} obstacle>", self.kind_name()),
            Spec::Ball { centre, radius } => {
                format!("Ball(centre={}, radius={radius})", list(centre))
            }
            Spec::Cuboid {
                centre,
                half_extents,
                rotation,
            } => {
                let turn = if dim == 2 {
                    format!("angle={}", rotation[1].atan2(rotation[0]))
                } else {
                    format!("rotation={}", list(rotation))
                };
                format!(
                    "Cuboid(centre={}, half_extents={}, {turn})",
                    list(centre),
                    list(half_extents)
                )
            }
            Spec::Capsule { start, end, radius } => format!(
                "Capsule(start={}, end={}, radius={radius})",
                list(start),
                list(end)
            ),
            Spec::Cylinder { start, end, radius } => format!(
                "Cylinder(start={}, end={}, radius={radius})",
                list(start),
                list(end)
            ),
            Spec::ConvexPolytope { points } => {
                format!("ConvexPolytope(points={})", rows(points, dim))
            }
            Spec::TriangleMesh {
                vertices,
                triangles,
            } => format!(
                "<TriangleMesh with {} vertices and {} triangles, centre={}>",
                vertices.len() / 3,
                triangles.len() / 3,
                list(
                    &dim!(&*self.core, o => o.centre().coords.iter().copied().collect::<Vec<f64>>())
                )
            ),
            Spec::Polygon { vertices } => format!("Polygon(vertices={})", rows(vertices, 2)),
        }
    }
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

// ---------------------------------------------------------------------------------------
// Reading parameters

/// The raw rotation of a 2D angle, which must be finite.
fn rotation2(py: Python<'_>, angle: f64) -> PyResult<Vec<f64>> {
    if !angle.is_finite() {
        return Err(invalid(
            py,
            format!("angle: is {angle}, expected a finite number (radians)"),
        ));
    }
    Ok(hypersnake2d::Rotation::new(angle).raw())
}

/// Triangle indices: an integer array of shape (m, 3), each in [0, 2**32).
fn triangle_indices(value: &Bound<'_, PyAny>) -> PyResult<Vec<u32>> {
    let py = value.py();
    let describe = |detail: String| {
        invalid(
            py,
            format!("triangles: expected an integer array of shape (m, 3), {detail}"),
        )
    };
    let array = py
        .import("numpy")?
        .call_method1("asarray", (value,))
        .map_err(|error| match input::passed_through(py, error) {
            Ok(error) => input::with_cause(
                py,
                describe(format!("could not read it as an array ({error})")),
                error,
            ),
            Err(interrupt) => interrupt,
        })?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u") {
        let dtype = array.getattr("dtype")?.str()?.to_string();
        return Err(describe(format!("got dtype {dtype}")));
    }
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if shape.len() != 2 || shape[1] != 3 {
        return Err(describe(format!("got shape {shape:?}")));
    }
    let wide = array.call_method1("astype", ("int64",))?;
    let wide = wide.cast_into::<numpy::PyArrayDyn<i64>>()?;
    let values: Vec<i64> = wide.readonly().as_array().iter().copied().collect();
    values
        .iter()
        .enumerate()
        .map(|(k, &v)| {
            u32::try_from(v).map_err(|_| {
                describe(format!(
                    "triangles[{}, {}] is {v} (indices are in [0, number of vertices))",
                    k / 3,
                    k % 3
                ))
            })
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// The shapes

/// Reads a spec's field, which the class guarantees.
macro_rules! field {
    ($slf:expr, $variant:ident { $($name:ident),* } => $value:expr) => {
        match &*$slf.as_super().get().spec {
            Spec::$variant { $($name,)* .. } => $value,
            _ => unreachable!(concat!("a ", stringify!($variant), " holds its own spec")),
        }
    };
}

/// A disc (2D) or ball (3D). Its gauge is ``|x - c| / r``.
///
/// Parameters
/// ----------
/// centre : array_like
///     Shape (2,) or (3,); its length sets the dimension.
/// radius : float
///     Positive.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> post = hs.Ball(centre=[2.0, 0.0], radius=0.5)
/// >>> post.contains([2.2, 0.0]), post.gauge([[3.0, 0.0]])
/// (True, array([2.]))
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct Ball;

#[pymethods]
impl Ball {
    #[new]
    fn new(
        centre: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::radius)] radius: f64,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = centre.py();
        let centre = input::any_point(centre, "centre")?;
        let dim = centre.len();
        Ok(Obstacle::init(py, dim, Spec::Ball { centre, radius })?.add_subclass(Ball))
    }

    /// The radius.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Ball([0, 0, 0], 1.5).radius
    /// 1.5
    #[getter]
    fn radius(slf: &Bound<'_, Self>) -> f64 {
        field!(slf, Ball { radius } => *radius)
    }
}

/// A rectangle (2D) or box (3D). Its gauge is ``max_i |(R^T (x - c))_i| / h_i``.
///
/// Parameters
/// ----------
/// centre : array_like
///     Shape (2,) or (3,); its length sets the dimension.
/// half_extents : array_like
///     Shape (dim,): the half-widths along the box's own axes, positive.
/// angle : float, optional
///     2D: the rotation in radians.
/// rotation : array_like, optional
///     3D: a quaternion ``[w, x, y, z]`` or a 3x3 rotation matrix, as for
///     :class:`Superellipsoid` (``None``: no rotation).
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> wall = hs.Cuboid(centre=[0.0, 2.0], half_extents=[3.0, 0.1], angle=0.0)
/// >>> wall.contains([2.9, 2.05]), wall.contains([0.0, 2.2])
/// (True, False)
/// >>> hs.Cuboid([0, 0, 0], [1, 2, 3], rotation=[1, 0, 0, 0]).half_extents
/// array([1., 2., 3.])
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct Cuboid;

#[pymethods]
impl Cuboid {
    #[new]
    #[pyo3(signature = (centre, half_extents, angle = None, rotation = None))]
    fn new(
        centre: &Bound<'_, PyAny>,
        half_extents: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::optional_angle)] angle: Option<f64>,
        rotation: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = centre.py();
        let centre = input::any_point(centre, "centre")?;
        let dim = centre.len();
        let half_extents = input::vector(half_extents, "half_extents", dim)?;
        let rotation = rotation.filter(|r| !r.is_none());
        let rotation = if dim == 2 {
            if rotation.is_some() {
                return Err(invalid(
                    py,
                    "rotation: a 3D rotation for a 2D cuboid; give angle (radians)",
                ));
            }
            rotation2(py, angle.unwrap_or(0.0))?
        } else {
            if angle.is_some() {
                return Err(invalid(
                    py,
                    "angle: a 2D rotation for a 3D cuboid; give rotation (a quaternion [w, x, y, z] or a 3x3 matrix)",
                ));
            }
            match rotation {
                Some(value) => rotation3(value, "rotation")?.raw(),
                None => hypersnake3d::Rotation::identity().raw(),
            }
        };
        let spec = Spec::Cuboid {
            centre,
            half_extents,
            rotation,
        };
        Ok(Obstacle::init(py, dim, spec)?.add_subclass(Cuboid))
    }

    /// The half-extents along the cuboid's own axes, shape (dim,).
    #[getter]
    fn half_extents<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        field!(slf, Cuboid { half_extents } => flat(slf.py(), half_extents))
    }

    /// 2D: the rotation angle in radians (``None`` in 3D).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> round(hs.Cuboid([0, 0], [1, 1], angle=0.5).angle, 12)
    /// 0.5
    #[getter]
    fn angle(slf: &Bound<'_, Self>) -> Option<f64> {
        field!(slf, Cuboid { rotation } => (rotation.len() == 2).then(|| rotation[1].atan2(rotation[0])))
    }

    /// 3D: the rotation as a unit quaternion ``[w, x, y, z]``, shape (4,) (``None`` in 2D).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Cuboid([0, 0, 0], [1, 1, 1]).quaternion
    /// array([1., 0., 0., 0.])
    #[getter]
    fn quaternion<'py>(slf: &Bound<'py, Self>) -> Option<Bound<'py, PyArray1<f64>>> {
        field!(slf, Cuboid { rotation } => (rotation.len() == 4).then(|| flat(slf.py(), rotation)))
    }

    /// The corners, shape (4, 2) counter-clockwise in 2D or (8, 3) in 3D (corner ``k`` has
    /// sign ``+`` on axis ``i`` where bit ``i`` of ``k`` is set).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Cuboid([0, 0], [2.0, 1.0]).corners
    /// array([[-2., -1.],
    ///        [ 2., -1.],
    ///        [ 2.,  1.],
    ///        [-2.,  1.]])
    #[getter]
    fn corners<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        let base = slf.as_super().get();
        let (values, dim) = dim!(&*base.core, o => {
            let half: Vec<f64> = field!(slf, Cuboid { half_extents } => half_extents.clone());
            let count = 1usize << hs::DIM;
            let order: Vec<usize> = if hs::DIM == 2 { vec![0, 1, 3, 2] } else { (0..count).collect() };
            let values: Vec<f64> = order
                .into_iter()
                .flat_map(|k| {
                    let local = hs::Vector::from_fn(|i, _| {
                        if k & (1 << i) == 0 { -half[i] } else { half[i] }
                    });
                    let world = o.pose() * hs::Point::from(local);
                    world.coords.iter().copied().collect::<Vec<f64>>()
                })
                .collect();
            (values, hs::DIM)
        });
        array2(slf.py(), values, dim)
    }
}

/// The points within ``radius`` of the segment from ``start`` to ``end``: a stadium in 2D, a
/// capsule in 3D (``start == end`` gives a ball). The obstacle of choice for a rod, a pipe or
/// another body of the same kind.
///
/// Parameters
/// ----------
/// start, end : array_like
///     Shape (2,) or (3,) each: the ends of the axis.
/// radius : float
///     Positive.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> rod = hs.Capsule(start=[0.0, 0.0], end=[4.0, 0.0], radius=0.5)
/// >>> rod.contains([4.4, 0.0]), float(rod.gauge([[2.0, 1.0]])[0])
/// (True, 2.0)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct Capsule;

#[pymethods]
impl Capsule {
    #[new]
    fn new(
        start: &Bound<'_, PyAny>,
        end: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::radius)] radius: f64,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = start.py();
        let start = input::any_point(start, "start")?;
        let dim = start.len();
        let end = input::vector(end, "end", dim)?;
        Ok(Obstacle::init(py, dim, Spec::Capsule { start, end, radius })?.add_subclass(Capsule))
    }

    /// One end of the axis, shape (dim,).
    #[getter]
    fn start<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        field!(slf, Capsule { start } => flat(slf.py(), start))
    }

    /// The other end of the axis, shape (dim,).
    #[getter]
    fn end<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        field!(slf, Capsule { end } => flat(slf.py(), end))
    }

    /// The radius about the axis.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Capsule([0, 0, 0], [0, 0, 1], 0.25).radius
    /// 0.25
    #[getter]
    fn radius(slf: &Bound<'_, Self>) -> f64 {
        field!(slf, Capsule { radius } => *radius)
    }
}

/// A solid circular cylinder (3D only).
///
/// Parameters
/// ----------
/// start, end : array_like
///     Shape (3,) each: the centres of its flat ends.
/// radius : float
///     Positive.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> pillar = hs.Cylinder(start=[0, 0, 0], end=[0, 0, 3], radius=0.5)
/// >>> pillar.contains([0.4, 0.0, 2.9]), pillar.contains([0.4, 0.0, 3.1])
/// (True, False)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct Cylinder;

#[pymethods]
impl Cylinder {
    #[new]
    fn new(
        start: &Bound<'_, PyAny>,
        end: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::radius)] radius: f64,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = start.py();
        let start = input::vector(start, "start", 3)
            .map_err(|e| invalid(py, format!("{} (a cylinder is 3D only)", e.value(py))))?;
        let end = input::vector(end, "end", 3)?;
        Ok(Obstacle::init(py, 3, Spec::Cylinder { start, end, radius })?.add_subclass(Cylinder))
    }

    /// The centre of one flat end, shape (3,).
    #[getter]
    fn start<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        field!(slf, Cylinder { start } => flat(slf.py(), start))
    }

    /// The centre of the other flat end, shape (3,).
    #[getter]
    fn end<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        field!(slf, Cylinder { end } => flat(slf.py(), end))
    }

    /// The radius.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Cylinder([0, 0, 0], [0, 0, 1], 0.25).radius
    /// 0.25
    #[getter]
    fn radius(slf: &Bound<'_, Self>) -> f64 {
        field!(slf, Cylinder { radius } => *radius)
    }
}

/// The convex hull of a point set: a convex polygon (2D) or polyhedron (3D). Its centre is the
/// mean of the hull's vertices.
///
/// Parameters
/// ----------
/// points : array_like
///     Shape (n, 2) or (n, 3): at least dim + 1 points not all on one line (2D) or plane (3D);
///     points inside the hull are allowed and ignored.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> triangle = hs.ConvexPolytope([[0, 0], [3, 0], [0, 3], [0.5, 0.5]])
/// >>> triangle.contains([1.0, 1.0]), triangle.contains([2.0, 2.0]), triangle.dim
/// (True, False, 2)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct ConvexPolytope;

#[pymethods]
impl ConvexPolytope {
    #[new]
    fn new(points: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let py = points.py();
        let (points, dim) = input::matrix(points, "points", None, None)?;
        Ok(Obstacle::init(py, dim, Spec::ConvexPolytope { points })?.add_subclass(ConvexPolytope))
    }

    /// The points as given, shape (n, dim).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.ConvexPolytope([[0, 0], [1, 0], [0, 1]]).points.shape
    /// (3, 2)
    #[getter]
    fn points<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        let dim = slf.as_super().get().core.dim();
        field!(slf, ConvexPolytope { points } => array2(slf.py(), points.clone(), dim))
    }
}

/// The solid bounded by a closed triangle mesh (3D only).
///
/// Every edge must be shared by exactly two triangles running it in opposite directions (a
/// closed, consistently wound surface); a mesh wound inward is turned outward. It need not be
/// convex: its gauge is ``1 + sd / inradius`` with ``sd`` the signed distance to the surface
/// (negative inside), and the link step's direction is then clear but not always the nearest
/// clear one. :meth:`from_file` reads one from an STL, OBJ or PLY file.
///
/// Parameters
/// ----------
/// vertices : array_like
///     Shape (n, 3).
/// triangles : array_like
///     Integers, shape (m, 3): indices into ``vertices``.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> tetrahedron = hs.TriangleMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
/// ...                               [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
/// >>> tetrahedron.contains([0.1, 0.1, 0.1]), tetrahedron.contains([0.5, 0.5, 0.5])
/// (True, False)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct TriangleMesh;

#[pymethods]
impl TriangleMesh {
    #[new]
    fn new(
        vertices: &Bound<'_, PyAny>,
        triangles: &Bound<'_, PyAny>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = vertices.py();
        let (vertices, _) = input::matrix(vertices, "vertices", None, Some(3))?;
        let triangles = triangle_indices(triangles)?;
        let spec = Spec::TriangleMesh {
            vertices,
            triangles,
        };
        Ok(Obstacle::init(py, 3, spec)?.add_subclass(TriangleMesh))
    }

    /// Reads a closed triangle mesh from a file (STL, OBJ, PLY and the other formats trimesh
    /// reads, the optional extra ``hypersnake[mesh]``), the vertices a format repeats per facet
    /// (STL) merged.
    ///
    /// Parameters
    /// ----------
    /// path : path-like
    ///     The mesh file.
    ///
    /// Returns
    /// -------
    /// TriangleMesh
    ///
    /// Raises
    /// ------
    /// ImportError
    ///     Without trimesh, naming the extra to install.
    /// InvalidInputError
    ///     Naming the file when it cannot be read as one closed mesh.
    #[staticmethod]
    fn from_file<'py>(path: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        path.py()
            .import("hypersnake._meshes")?
            .call_method1("read_mesh", (path,))
    }

    /// The vertices as given, shape (n, 3).
    #[getter]
    fn vertices<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        field!(slf, TriangleMesh { vertices } => array2(slf.py(), vertices.clone(), 3))
    }

    /// The triangles as given (before any turning outward), int64 of shape (m, 3).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.TriangleMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
    /// ...                 [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]).triangles.shape
    /// (4, 3)
    #[getter]
    fn triangles<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let values: Vec<i64> = field!(slf, TriangleMesh { triangles } => triangles.iter().map(|&t| i64::from(t)).collect());
        let rows = values.len() / 3;
        Ok(numpy::ndarray::Array2::from_shape_vec((rows, 3), values)
            .expect("whole triangles")
            .into_pyarray(slf.py()))
    }
}

/// The area bounded by a simple polygon (2D only), not necessarily convex (the 2D counterpart
/// of :class:`TriangleMesh`): its gauge is ``1 + sd / inradius`` with ``sd`` the signed
/// distance to the boundary (negative inside).
///
/// Parameters
/// ----------
/// vertices : array_like
///     Shape (n, 2), n >= 3, in order, either way round, the closing edge implied; no two edges
///     may cross or touch but neighbours at their shared vertex.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> l = hs.Polygon([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]])
/// >>> l.contains([0.5, 1.5]), l.contains([1.5, 0.5]), l.contains([1.5, 1.5]), l.is_convex
/// (True, True, False, False)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct Polygon;

#[pymethods]
impl Polygon {
    #[new]
    fn new(vertices: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let py = vertices.py();
        let (vertices, _) = input::matrix(vertices, "vertices", None, Some(2))?;
        Ok(Obstacle::init(py, 2, Spec::Polygon { vertices })?.add_subclass(Polygon))
    }

    /// The vertices as given, shape (n, 2).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Polygon([[0, 0], [1, 0], [0, 1]]).vertices.shape
    /// (3, 2)
    #[getter]
    fn vertices<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        field!(slf, Polygon { vertices } => array2(slf.py(), vertices.clone(), 2))
    }
}

/// The Python parameters of core obstacles (a scene file's, the paper's).
pub fn core_specs(obstacles: &[CoreObstacle]) -> Vec<Arc<Spec>> {
    obstacles
        .iter()
        .map(|o| Arc::new(Spec::of_core(o)))
        .collect()
}

pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<Obstacle>()?;
    module.add_class::<Ball>()?;
    module.add_class::<Cuboid>()?;
    module.add_class::<Capsule>()?;
    module.add_class::<Cylinder>()?;
    module.add_class::<ConvexPolytope>()?;
    module.add_class::<TriangleMesh>()?;
    module.add_class::<Polygon>()?;
    module.add_function(wrap_pyfunction!(restore_shape, module)?)?;
    Ok(())
}
