//! `Scene`: the obstacles of a simulation, and its queries (clearance, segments, scene files).

use std::sync::Arc;

use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;

use crate::output::reduce;
use pyo3::types::{PyList, PyTuple};

use crate::chain::Chain;
use crate::errors::invalid;
use crate::kinds::{CoreObstacle, SceneKind};
use crate::obstacle::spec::Spec;
use crate::obstacle::Obstacle;
use crate::{dim, dims, input, Dim};

/// The obstacles of a simulation: any mix of :class:`Obstacle` shapes of one dimension.
///
/// Immutable; picklable; shared without a copy by every simulation that uses it; compared by
/// value. In a notebook it shows a summary of itself.
///
/// Parameters
/// ----------
/// obstacles : iterable of Obstacle, optional
///     2D: :class:`Superellipse`, :class:`Ball`, :class:`Cuboid`, :class:`Capsule`,
///     :class:`ConvexPolytope`, :class:`Polygon`; 3D: :class:`Superellipsoid`, :class:`Ball`,
///     :class:`Cuboid`, :class:`Capsule`, :class:`Cylinder`, :class:`ConvexPolytope`,
///     :class:`TriangleMesh`.
/// dim : {2, 3}, optional
///     Needed for an empty scene; else it must agree with the obstacles.
///
/// Raises
/// ------
/// InvalidInputError
///     For a mix of dimensions, or an item that is no obstacle.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> scene = hs.Scene([hs.Superellipse([2, 0], [0.5, 0.5], 1.0), hs.Ball([0, 3], 0.5)])
/// >>> scene.dim, len(scene), len(hs.Scene([], dim=3))
/// (2, 2, 0)
/// >>> names = [type(o).__name__ for o in scene.obstacles]
/// >>> names
/// ['Superellipse', 'Ball']
#[pyclass(frozen, module = "hypersnake._core")]
pub struct Scene {
    pub inner: Arc<SceneKind>,
    /// The parameters of each obstacle, in order (see `obstacle::spec::Spec`).
    pub specs: Arc<Vec<Arc<Spec>>>,
}

impl Scene {
    /// A scene of core obstacles with their specs.
    pub fn from_parts(inner: SceneKind, specs: Vec<Arc<Spec>>) -> Self {
        Self {
            inner: Arc::new(inner),
            specs: Arc::new(specs),
        }
    }

    /// The core obstacles, each of its dimension.
    pub fn core_obstacles(&self) -> Vec<CoreObstacle> {
        dim!(&*self.inner, s => s.obstacles().iter().cloned().map(InDim).collect())
    }
}

/// `$each` for every segment `starts[k]`-`ends[k]` as a numpy array: an expression of the core
/// scene `$s` and the segment's ends `$a`, `$b` (with `hs` the dimension's crate), the GIL
/// released (and Ctrl-C polled) when there are many segments (`input::map_rows`).
macro_rules! per_segment {
    ($py:expr, $scene:expr, $starts:expr, $ends:expr, |$s:ident, $a:ident, $b:ident| $each:expr) => {{
        let py = $py;
        let scene: &SceneKind = $scene;
        let rows = segments(scene, $starts, $ends)?;
        dim!(scene, $s => input::map_rows(py, &rows, 2 * hs::DIM, |row| {
            let ($a, $b) = (
                hs::Point::from_slice(&row[..hs::DIM]),
                hs::Point::from_slice(&row[hs::DIM..]),
            );
            $each
        }))?
        .into_pyarray(py)
    }};
}

#[pymethods]
impl Scene {
    #[new]
    #[pyo3(signature = (obstacles = None, dim = None))]
    fn new(
        py: Python<'_>,
        obstacles: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = input::optional_dim)] dim: Option<usize>,
    ) -> PyResult<Self> {
        let mut two = Vec::new();
        let mut three = Vec::new();
        let mut specs = Vec::new();
        if let Some(obstacles) = obstacles.filter(|o| !o.is_none()) {
            let items = obstacles.try_iter().map_err(|error| {
                input::refused(
                    py,
                    error,
                    "obstacles: expected a sequence of obstacles (Superellipse, Ball, Cuboid, ...)",
                )
            })?;
            for (k, item) in items.enumerate() {
                let item = item?;
                let Ok(obstacle) = item.cast::<Obstacle>() else {
                    return Err(invalid(
                        py,
                        format!(
                            "obstacles[{k}]: expected an obstacle (Superellipse, Superellipsoid, Ball, Cuboid, Capsule, Cylinder, ConvexPolytope, TriangleMesh or Polygon), got {}",
                            item.get_type().name()?
                        ),
                    ));
                };
                let obstacle = obstacle.get();
                match &*obstacle.core {
                    Dim::D2(o) => two.push(o.clone()),
                    Dim::D3(o) => three.push(o.clone()),
                }
                specs.push(Arc::clone(&obstacle.spec));
                if !two.is_empty() && !three.is_empty() {
                    return Err(invalid(
                        py,
                        format!(
                            "obstacles[{k}]: a scene is all 2D obstacles or all 3D ones, not both"
                        ),
                    ));
                }
            }
        }
        let found = if !two.is_empty() {
            Some(2)
        } else if !three.is_empty() {
            Some(3)
        } else {
            None
        };
        let dim = match (found, dim) {
            (Some(f), Some(d)) if f != d => {
                return Err(invalid(
                    py,
                    format!("dim: is {d}, but the obstacles are {f}D"),
                ))
            }
            (Some(f), _) => f,
            (None, Some(d)) if d == 2 || d == 3 => d,
            (None, Some(d)) => return Err(invalid(py, format!("dim: expected 2 or 3, got {d}"))),
            (None, None) => {
                return Err(invalid(py, "dim: an empty scene needs dim=2 or dim=3"));
            }
        };
        let inner = if dim == 2 {
            dim!(2 => InDim(hs::Scene::new(two)))
        } else {
            dim!(3 => InDim(hs::Scene::new(three)))
        };
        Ok(Self::from_parts(inner, specs))
    }

    /// 2 or 3.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// The obstacles, in the order given (new Python objects of their own classes, equal to
    /// the originals).
    #[getter]
    fn obstacles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let objects: Vec<Py<PyAny>> = self
            .core_obstacles()
            .into_iter()
            .zip(self.specs.iter())
            .map(|(core, spec)| Obstacle::object(py, core, Arc::clone(spec)))
            .collect::<PyResult<_>>()?;
        PyList::new(py, objects)
    }

    fn __len__(&self) -> usize {
        dim!(&*self.inner, s => s.obstacles().len())
    }

    /// The smallest clearance ``g - 1`` over all obstacles at each point.
    ///
    /// Parameters
    /// ----------
    /// points : array_like
    ///     Shape (n, dim).
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     float64, shape (n,): negative inside an obstacle; inf for an empty scene.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Scene([hs.Superellipse([0, 0], [1, 1], 1.0)]).clearance([[2.0, 0.0]])
    /// array([1.])
    fn clearance<'py>(&self, points: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let py = points.py();
        let (values, _) = input::matrix(points, "points", None, Some(self.inner.dim()))?;
        let out = dim!(&*self.inner, s => input::map_rows(py, &values, hs::DIM,
            |p| s.clearance(&hs::Point::from_slice(p))))?;
        Ok(out.into_pyarray(py))
    }

    /// The obstacle that contains ``point`` most deeply (a point within 1e-12 of gauge 1 is
    /// on the surface, as the link step counts it).
    ///
    /// Parameters
    /// ----------
    /// point : array_like
    ///     Shape (dim,).
    ///
    /// Returns
    /// -------
    /// (int, float) or None
    ///     ``(index, gauge)`` of that obstacle, or ``None`` when the point is in none.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Scene([hs.Superellipse([0, 0], [1, 1], 1.0)]).deepest_containing([0.5, 0])
    /// (0, 0.5)
    fn deepest_containing(&self, point: &Bound<'_, PyAny>) -> PyResult<Option<(usize, f64)>> {
        let values = input::vector(point, "point", self.inner.dim())?;
        Ok(dim!(&*self.inner, s => s.deepest_containing(&hs::Point::from_slice(&values))))
    }

    /// The Euclidean distance from each segment ``starts[k]``-``ends[k]`` to the nearest obstacle
    /// of the scene: the core's segment distance (parry's GJK on the obstacle's support map, its
    /// normal refined), a certified lower bound, within 1e-12 relative for superquadrics and balls.
    ///
    /// Parameters
    /// ----------
    /// starts, ends : array_like
    ///     Shape (n, dim) each.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     float64, shape (n,): 0 where a segment touches or enters an obstacle (or is within
    ///     GJK's accuracy of one: see :meth:`segment_meets` for the exact test); inf for an empty
    ///     scene.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> disc = hs.Scene([hs.Ball([0.0, 0.0], 1.0)])
    /// >>> disc.segment_distance([[-2.0, 1.5], [-2.0, 0.5]], [[2.0, 1.5], [2.0, 0.5]]).round(12)
    /// array([0.5, 0. ])
    fn segment_distance<'py>(
        &self,
        starts: &Bound<'py, PyAny>,
        ends: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(per_segment!(
            starts.py(),
            &self.inner,
            starts,
            ends,
            |s, a, b| s
                .obstacles()
                .iter()
                .map(|o| hs::query::segment_distance(o, &a, &b, f64::INFINITY).distance())
                .fold(f64::INFINITY, f64::min)
        ))
    }

    /// Whether each segment ``starts[k]``-``ends[k]`` touches or enters an obstacle of the scene,
    /// exactly (the smallest gauge along the segment, to 1e-13 of it; for a mesh or a polygon, its
    /// facets).
    ///
    /// Parameters
    /// ----------
    /// starts, ends : array_like
    ///     Shape (n, dim) each.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     bool, shape (n,).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> disc = hs.Scene([hs.Ball([0.0, 0.0], 1.0)])
    /// >>> disc.segment_meets([[-2.0, 0.999], [-2.0, 1.001]], [[2.0, 0.999], [2.0, 1.001]])
    /// array([ True, False])
    fn segment_meets<'py>(
        &self,
        starts: &Bound<'py, PyAny>,
        ends: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        Ok(per_segment!(
            starts.py(),
            &self.inner,
            starts,
            ends,
            |s, a, b| {
                let (low, high) = (a.inf(&b), a.sup(&b));
                s.obstacles().iter().any(|o| {
                    let aabb = o.aabb();
                    (0..hs::DIM).all(|i| aabb.mins[i] <= high[i] && low[i] <= aabb.maxs[i])
                        && hs::query::segment_meets(o, &a, &b)
                })
            }
        ))
    }

    /// The text of the scene file (JSON) of this scene with an initial chain and a head path, as
    /// the core's ``SceneFile::to_json`` writes it; :func:`load_scene_file` reads it back.
    ///
    /// Every number is written so that it reads back bit for bit; a straight chain is written as
    /// one where that rebuilds it exactly, any other as its joints; the chain's settings, follow
    /// rule, joint limits and sub-step bound are written too. Rotations come back to rounding where
    /// no angle (2D) or unit quaternion (3D) reproduces them exactly.
    ///
    /// Parameters
    /// ----------
    /// chain : Chain
    ///     The body before the first step (of this scene's dimension).
    /// path : array_like
    ///     Shape (steps, dim): the head's position after each step.
    /// name : str, optional
    ///     The scene's name.
    ///
    /// Returns
    /// -------
    /// str
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs, json
    /// >>> scene = hs.Scene([hs.Ball([1.0, 0.5], 0.3)])
    /// >>> text = scene.to_json(hs.Chain.straight([0, 0], [-1, 0], 1.0, 4), [[0.1, 0.0]], name="one")
    /// >>> json.loads(text)["obstacles"]
    /// [{'shape': 'ball', 'centre': [1.0, 0.5], 'radius': 0.3}]
    /// >>> hs.parse_scene_file(text)[0] == scene
    /// True
    #[pyo3(signature = (chain, path, *, name = None))]
    fn to_json(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = input::chain)] chain: Bound<'_, Chain>,
        path: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::optional_name)] name: Option<String>,
    ) -> PyResult<String> {
        let (path, _) = input::matrix(path, "path", None, Some(self.inner.dim()))?;
        // The chain as it stands (a step of another thread finishes first).
        chain.get().read(py, |state| {
            crate::scene_json::scene_file_json(py, self, &state.inner, path, name)
        })?
    }

    fn _repr_html_(slf: &Bound<'_, Self>) -> PyResult<String> {
        crate::output::results(slf.py())?
            .call_method1("scene_html", (slf,))?
            .extract()
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(
            py.get_type::<Scene>().into_any(),
            (self.obstacles(py)?, self.inner.dim()),
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        let Ok(other) = other.cast::<Scene>() else {
            return false;
        };
        dims!((&*self.inner, &*other.get().inner), (a, b) => a.obstacles() == b.obstacles(), _ => false)
    }

    fn __repr__(&self) -> String {
        format!(
            "<Scene dim={} with {} obstacles>",
            self.inner.dim(),
            self.__len__()
        )
    }
}

/// The segments `starts[k]`-`ends[k]` (shapes (n, dim)), checked, as one flat array of rows
/// `[start, end]` (2 dim numbers a row).
fn segments(
    scene: &SceneKind,
    starts: &Bound<'_, PyAny>,
    ends: &Bound<'_, PyAny>,
) -> PyResult<Vec<f64>> {
    let dim = scene.dim();
    let (a, _) = input::matrix(starts, "starts", None, Some(dim))?;
    let (b, _) = input::matrix(ends, "ends", Some(a.len() / dim), Some(dim))?;
    Ok(a.chunks_exact(dim)
        .zip(b.chunks_exact(dim))
        .flat_map(|(a, b)| a.iter().chain(b).copied())
        .collect())
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<Scene>()?;
    Ok(())
}
