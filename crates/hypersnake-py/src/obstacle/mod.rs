//! Every obstacle shape: the base class `Obstacle` (the core's `Obstacle` of either dimension,
//! with the parameters it was made from) and its subclasses `Ball`, `Cuboid`, `Capsule`,
//! `Cylinder`, `ConvexPolytope`, `TriangleMesh` and `Polygon` (the superquadric classes, in `superquadric.rs`,
//! extend it too), one file a shape (`axis.rs`: the capsule and the cylinder).
//!
//! The core obstacle does not keep every parameter it was made from (a capsule keeps its centre,
//! rotation and half-height, not its end points; a hull keeps its vertices about their mean), so
//! each Python obstacle carries a [`Spec`] beside it: the parameters as given. Properties, `repr`
//! and pickling read the spec; pickling rebuilds the obstacle from it through the same
//! constructor, so that a round trip gives the same obstacle bit for bit.

use std::sync::Arc;

use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::{invalid, to_py_err};
use crate::kinds::CoreObstacle;
use crate::obstacle::spec::{build, spec_class, Spec};
use crate::obstacle::superquadric::{Superellipse, Superellipsoid};
use crate::output::{array2, flat, reduce, restorer};
use crate::{dim, input, Dim};

pub mod axis;
pub mod ball;
pub mod convex_polytope;
pub mod cuboid;
pub mod polygon;
pub mod rotation;
pub mod spec;
pub mod superquadric;
pub mod triangle_mesh;

pub use axis::{Capsule, Cylinder};
pub use ball::Ball;
pub use convex_polytope::ConvexPolytope;
pub use cuboid::Cuboid;
pub use polygon::Polygon;
pub use triangle_mesh::TriangleMesh;

/// `[1, 2.5]` for a list of numbers (Rust's shortest round-trip formatting).
pub(crate) fn list(values: &[f64]) -> String {
    let parts: Vec<String> = values.iter().map(|v| format!("{v}")).collect();
    format!("[{}]", parts.join(", "))
}

/// `[[1, 2], [3, 4]]` for row-major values with `cols` columns; beyond 1,000 numbers the first
/// and last three rows and the count, as numpy summarises a long array (a repr of a
/// 100,000-vertex polygon stays a line).
pub(crate) fn rows(values: &[f64], cols: usize) -> String {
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
        let restore = restorer(py, "_restore_shape")?;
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
        reduce(restore, (spec_class(&self.spec), dim, state))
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

/// Reads a spec's field, which the class guarantees.
macro_rules! field {
    ($slf:expr, $variant:ident { $($name:ident),* } => $value:expr) => {
        match &*$slf.as_super().get().spec {
            Spec::$variant { $($name,)* .. } => $value,
            _ => unreachable!(concat!("a ", stringify!($variant), " holds its own spec")),
        }
    };
}
pub(crate) use field;

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<Obstacle>()?;
    spec::register(module)?;
    superquadric::register(module)?;
    module.add_class::<Ball>()?;
    module.add_class::<Cuboid>()?;
    module.add_class::<Capsule>()?;
    module.add_class::<Cylinder>()?;
    module.add_class::<ConvexPolytope>()?;
    module.add_class::<TriangleMesh>()?;
    module.add_class::<Polygon>()?;
    Ok(())
}
