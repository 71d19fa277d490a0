//! Obstacles, scenes, chains, settings and step reports.

use std::sync::Arc;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

use crate::errors::{invalid, to_py_err, Failure};
use crate::shapes::{CoreObstacle, Obstacle, Spec};
use crate::{dim, dims, input, Dim};

/// The core superquadric of either dimension.
pub type ObstacleKind = Dim<hypersnake2d::Superquadric, hypersnake3d::Superquadric>;
/// The core scene of either dimension.
pub type SceneKind = Dim<hypersnake2d::Scene, hypersnake3d::Scene>;
/// The core chain of either dimension.
pub type ChainKind = Dim<hypersnake2d::Chain, hypersnake3d::Chain>;

/// A core error of either dimension, as a Python exception.
pub fn core_err<E>(py: Python<'_>, error: &E) -> PyErr
where
    for<'a> Failure: From<&'a E>,
{
    to_py_err(py, Failure::from(error), None)
}

pub(crate) fn flat<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, values)
}

/// `(rows, cols)` float64 array from row-major values.
pub fn array2<'py>(py: Python<'py>, values: Vec<f64>, cols: usize) -> Bound<'py, PyArray2<f64>> {
    let rows = values.len().checked_div(cols).unwrap_or(0);
    Array2::from_shape_vec((rows, cols), values)
        .expect("row-major values of a whole number of rows")
        .into_pyarray(py)
}

/// Puts a core value of either crate into its [`Dim`].
pub trait FromCore<T> {
    fn from_core(value: T) -> Self;
}

macro_rules! impl_from_core {
    ($kind:ty, $two:ty, $three:ty) => {
        impl FromCore<$two> for $kind {
            fn from_core(value: $two) -> Self {
                Dim::D2(value)
            }
        }
        impl FromCore<$three> for $kind {
            fn from_core(value: $three) -> Self {
                Dim::D3(value)
            }
        }
    };
}
impl_from_core!(
    ObstacleKind,
    hypersnake2d::Superquadric,
    hypersnake3d::Superquadric
);
impl_from_core!(SceneKind, hypersnake2d::Scene, hypersnake3d::Scene);
impl_from_core!(ChainKind, hypersnake2d::Chain, hypersnake3d::Chain);

// ---------------------------------------------------------------------------------------
// Obstacles

/// The parts every obstacle is rebuilt from, bit for bit: centre, semi-axes, exponents and the
/// raw rotation (a unit complex number `[re, im]` in 2D, a unit quaternion `[w, x, y, z]` in 3D).
fn obstacle_state(obstacle: &ObstacleKind) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    dim!(obstacle, o => (
        o.centre().coords.iter().copied().collect(),
        o.semi_axes().iter().copied().collect(),
        o.exponents().to_vec(),
        RawRotation::raw(&o.pose().rotation),
    ))
}

/// A rotation's own numbers: `[re, im]` of a unit complex number, `[w, x, y, z]` of a unit
/// quaternion.
pub(crate) trait RawRotation {
    fn raw(&self) -> Vec<f64>;
    /// The rotation of these numbers, taken as they are (no normalising).
    fn from_raw(raw: &[f64]) -> Self;
}

impl RawRotation for hypersnake2d::Rotation {
    fn raw(&self) -> Vec<f64> {
        vec![self.re, self.im]
    }
    fn from_raw(raw: &[f64]) -> Self {
        Self::new_unchecked(nalgebra::Complex::new(raw[0], raw[1]))
    }
}

impl RawRotation for hypersnake3d::Rotation {
    fn raw(&self) -> Vec<f64> {
        let q = self.coords;
        vec![q[3], q[0], q[1], q[2]]
    }
    fn from_raw(raw: &[f64]) -> Self {
        Self::new_unchecked(nalgebra::Quaternion::new(raw[0], raw[1], raw[2], raw[3]))
    }
}

fn obstacle_reduce<'py>(py: Python<'py>, obstacle: &ObstacleKind) -> PyResult<Bound<'py, PyTuple>> {
    let restore = py
        .import("hypersnake._core")?
        .getattr("_restore_obstacle")?;
    let (centre, semi_axes, exponents, rotation) = obstacle_state(obstacle);
    PyTuple::new(
        py,
        [
            restore,
            (centre, semi_axes, exponents, rotation)
                .into_pyobject(py)?
                .into_any(),
        ],
    )
}

/// Rebuilds an obstacle from [`obstacle_state`] (used by pickling).
#[pyfunction]
#[pyo3(name = "_restore_obstacle")]
pub fn restore_obstacle(
    py: Python<'_>,
    centre: Vec<f64>,
    semi_axes: Vec<f64>,
    exponents: Vec<f64>,
    rotation: Vec<f64>,
) -> PyResult<Py<PyAny>> {
    let bad = || invalid(py, "_restore_obstacle: inconsistent obstacle state");
    match (
        centre.len(),
        semi_axes.len(),
        exponents.len(),
        rotation.len(),
    ) {
        (2, 2, 1, 2) => {
            use hypersnake2d as hs;
            let rotation =
                hs::Rotation::new_unchecked(nalgebra::Complex::new(rotation[0], rotation[1]));
            let pose =
                hs::Isometry::from_parts(hs::Vector::from_column_slice(&centre).into(), rotation);
            let inner = hs::Superquadric::new(
                pose,
                hs::Vector::from_column_slice(&semi_axes),
                [exponents[0]],
            )
            .map_err(|e| core_err(py, &e))?;
            Obstacle::object(py, Dim::D2(inner.into()), Arc::new(Spec::Superquadric))
        }
        (3, 3, 2, 4) => {
            use hypersnake3d as hs;
            let q = nalgebra::Quaternion::new(rotation[0], rotation[1], rotation[2], rotation[3]);
            let pose = hs::Isometry::from_parts(
                hs::Vector::from_column_slice(&centre).into(),
                hs::Rotation::new_unchecked(q),
            );
            let inner = hs::Superquadric::new(
                pose,
                hs::Vector::from_column_slice(&semi_axes),
                [exponents[0], exponents[1]],
            )
            .map_err(|e| core_err(py, &e))?;
            Obstacle::object(py, Dim::D3(inner.into()), Arc::new(Spec::Superquadric))
        }
        _ => Err(bad()),
    }
}

/// A superellipse obstacle (2D), the paper's eq. (8):
/// ``|x'/a1|^(2/eps) + |y'/a2|^(2/eps) <= 1`` in its own frame, turned by ``angle`` (radians)
/// about ``centre``. ``exponent`` (eps) is in (0, 1]: 1 is an ellipse, small values give a
/// rounded rectangle.
///
/// >>> import hypersnake as hs
/// >>> block = hs.Superellipse(centre=[3.0, 0.0], semi_axes=[1.0, 0.5], exponent=0.2, angle=0.3)
/// >>> block.contains([3.0, 0.1]), round(float(block.gauge([[5.0, 0.0]])[0]), 3) > 1
/// (True, True)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
#[derive(Clone)]
pub struct Superellipse {
    pub inner: hypersnake2d::Superquadric,
}

#[pymethods]
impl Superellipse {
    #[new]
    #[pyo3(signature = (centre, semi_axes, exponent, angle = 0.0))]
    fn new(
        centre: &Bound<'_, PyAny>,
        semi_axes: &Bound<'_, PyAny>,
        exponent: f64,
        angle: f64,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = centre.py();
        let centre = input::vector(centre, "centre", 2)?;
        let semi_axes = input::vector(semi_axes, "semi_axes", 2)?;
        let inner = hypersnake2d::Superquadric::superellipse(
            hypersnake2d::Point::from_slice(&centre),
            angle,
            [semi_axes[0], semi_axes[1]],
            exponent,
        )
        .map_err(|e| core_err(py, &e))?;
        Ok(superquadric_base(Dim::D2(inner.into())).add_subclass(Self { inner }))
    }

    /// The semi-axes ``[a1, a2]``, shape (2,).
    #[getter]
    fn semi_axes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        flat(py, self.inner.semi_axes().as_slice())
    }

    /// The exponent eps in (0, 1].
    #[getter]
    fn exponent(&self) -> f64 {
        self.inner.exponents()[0]
    }

    /// The rotation angle in radians.
    #[getter]
    fn angle(&self) -> f64 {
        self.inner.pose().rotation.angle()
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        obstacle_reduce(py, &Dim::D2(self.inner))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Superellipse>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        let c = self.inner.centre();
        let a = self.inner.semi_axes();
        format!(
            "Superellipse(centre=[{}, {}], semi_axes=[{}, {}], exponent={}, angle={})",
            c.x,
            c.y,
            a.x,
            a.y,
            self.exponent(),
            self.angle()
        )
    }
}

/// Reads a 3D rotation: a quaternion ``[w, x, y, z]`` (normalised) or a 3x3 rotation matrix.
pub(crate) fn rotation3(value: &Bound<'_, PyAny>, name: &str) -> PyResult<hypersnake3d::Rotation> {
    let py = value.py();
    let expected = "a quaternion [w, x, y, z] (shape (4,)) or a rotation matrix (shape (3, 3))";
    let array = input::float_array(value, name, expected)?;
    let shape = array.shape().to_vec();
    let values: Vec<f64> = array.readonly().as_array().iter().copied().collect();
    if values.iter().any(|v| !v.is_finite()) {
        return Err(invalid(
            py,
            format!("{name}: expected {expected} of finite numbers"),
        ));
    }
    match shape.as_slice() {
        [4] => {
            let q = nalgebra::Quaternion::new(values[0], values[1], values[2], values[3]);
            let norm = q.norm();
            if norm.is_nan() || norm <= 1e-12 {
                return Err(invalid(
                    py,
                    format!("{name}: expected a non-zero quaternion [w, x, y, z], got norm {norm}"),
                ));
            }
            // A quaternion that is already unit (to rounding) is kept bit for bit, so that a
            // rotation read back from an obstacle rebuilds the same obstacle.
            if (norm - 1.0).abs() <= 4.0 * f64::EPSILON {
                Ok(nalgebra::UnitQuaternion::new_unchecked(q))
            } else {
                Ok(nalgebra::UnitQuaternion::new_normalize(q))
            }
        }
        [3, 3] => {
            let m = nalgebra::Matrix3::from_row_slice(&values);
            let orthogonality = (m.transpose() * m - nalgebra::Matrix3::identity())
                .abs()
                .max();
            if orthogonality > 1e-9 || m.determinant() <= 0.0 {
                return Err(invalid(
                    py,
                    format!(
                        "{name}: expected a rotation matrix (orthonormal, determinant +1); |R^T R - I| = {orthogonality:.3e}, det = {:.6}",
                        m.determinant()
                    ),
                ));
            }
            Ok(nalgebra::UnitQuaternion::from_rotation_matrix(
                &nalgebra::Rotation3::from_matrix_unchecked(m),
            ))
        }
        _ => Err(invalid(
            py,
            format!("{name}: expected {expected}, got shape {shape:?}"),
        )),
    }
}

/// A superellipsoid obstacle (3D), the paper's eq. (8):
/// ``(|x'/a1|^(2/eps1) + |y'/a2|^(2/eps1))^(eps1/eps2) + |z'/a3|^(2/eps2) <= 1`` in its own
/// frame. ``rotation`` is a quaternion ``[w, x, y, z]`` or a 3x3 rotation matrix (``None``: no
/// rotation); exponents ``[eps1, eps2]`` are each in (0, 1].
///
/// >>> import hypersnake as hs
/// >>> cylinder = hs.Superellipsoid([0, 0, 5], [1, 1, 3], [1.0, 0.1])
/// >>> cylinder.contains([0.0, 0.9, 7.5])
/// True
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
#[derive(Clone)]
pub struct Superellipsoid {
    pub inner: hypersnake3d::Superquadric,
}

#[pymethods]
impl Superellipsoid {
    #[new]
    #[pyo3(signature = (centre, semi_axes, exponents, rotation = None))]
    fn new(
        centre: &Bound<'_, PyAny>,
        semi_axes: &Bound<'_, PyAny>,
        exponents: &Bound<'_, PyAny>,
        rotation: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = centre.py();
        let centre = input::vector(centre, "centre", 3)?;
        let semi_axes = input::vector(semi_axes, "semi_axes", 3)?;
        let exponents = input::vector(exponents, "exponents", 2)?;
        let rotation = match rotation {
            Some(value) if !value.is_none() => rotation3(value, "rotation")?,
            _ => hypersnake3d::Rotation::identity(),
        };
        let inner = hypersnake3d::Superquadric::superellipsoid(
            hypersnake3d::Point::from_slice(&centre),
            rotation,
            [semi_axes[0], semi_axes[1], semi_axes[2]],
            [exponents[0], exponents[1]],
        )
        .map_err(|e| core_err(py, &e))?;
        Ok(superquadric_base(Dim::D3(inner.into())).add_subclass(Self { inner }))
    }

    /// The semi-axes ``[a1, a2, a3]``, shape (3,).
    #[getter]
    fn semi_axes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        flat(py, self.inner.semi_axes().as_slice())
    }

    /// The exponents ``[eps1, eps2]``, shape (2,).
    #[getter]
    fn exponents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        flat(py, self.inner.exponents())
    }

    /// The rotation as a unit quaternion ``[w, x, y, z]``, shape (4,).
    #[getter]
    fn quaternion<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let q = self.inner.pose().rotation.coords;
        flat(py, &[q[3], q[0], q[1], q[2]])
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        obstacle_reduce(py, &Dim::D3(self.inner))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Superellipsoid>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        let c = self.inner.centre();
        let a = self.inner.semi_axes();
        let e = self.inner.exponents();
        let q = self.inner.pose().rotation.coords;
        format!(
            "Superellipsoid(centre=[{}, {}, {}], semi_axes=[{}, {}, {}], exponents=[{}, {}], rotation=[{}, {}, {}, {}])",
            c.x, c.y, c.z, a.x, a.y, a.z, e[0], e[1], q[3], q[0], q[1], q[2]
        )
    }
}

/// The base part of a superquadric's Python object.
fn superquadric_base(core: CoreObstacle) -> PyClassInitializer<Obstacle> {
    PyClassInitializer::from(Obstacle {
        core: Arc::new(core),
        spec: Arc::new(Spec::Superquadric),
    })
}

// ---------------------------------------------------------------------------------------
// Settings and reports

/// Settings of the link-step solver (the same fields, and defaults, as Rust's
/// ``LinkStepSettings``).
///
/// - ``angle_tolerance``: width (radians) below which an arc's exit bracket is converged;
/// - ``max_iterations``: iterations of one arc walk before the fallback takes over;
/// - ``search_directions``: 3D only, arcs sampled around the free direction (at least 4);
/// - ``contact_tolerance``: clearance below which an obstacle counts as a contact;
/// - ``fallback``: whether an unconverged walk is handed to the clarabel SOCP fallback
///   (joints mode only);
/// - ``clearance``: what keeps clear of the obstacles: ``"body"`` (every link, as a capsule of
///   radius ``body_radius`` about its segment; the default) or ``"joints"`` (only the joints,
///   the paper's rule: segments may cut corners);
/// - ``body_radius``: the capsules' radius, a finite number >= 0 (and 0 in joints mode).
///
/// >>> import hypersnake as hs
/// >>> hs.LinkStepSettings(search_directions=16).search_directions
/// 16
/// >>> hs.LinkStepSettings(body_radius=0.05).clearance, hs.LinkStepSettings.paper().clearance
/// ('body', 'joints')
#[pyclass(frozen, eq, module = "hypersnake._core")]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkStepSettings {
    /// Width (radians) below which an arc's exit bracket counts as converged.
    #[pyo3(get)]
    pub angle_tolerance: f64,
    /// Iterations allowed to one arc walk before the fallback takes over.
    #[pyo3(get)]
    pub max_iterations: u32,
    /// 3D only: how many arc directions around the free direction are sampled.
    #[pyo3(get)]
    pub search_directions: u32,
    /// An obstacle whose clearance at the solution is below this counts as a contact.
    #[pyo3(get)]
    pub contact_tolerance: f64,
    /// Whether an unconverged walk is handed to the clarabel fallback.
    #[pyo3(get)]
    pub fallback: bool,
    /// ``"body"`` (every link keeps clear) or ``"joints"`` (only the joints: the paper's rule).
    #[pyo3(get)]
    pub clearance: &'static str,
    /// The body's radius: each link keeps this distance from every obstacle (body mode).
    #[pyo3(get)]
    pub body_radius: f64,
}

/// The clearance modes by their Python names.
const CLEARANCE_NAMES: [&str; 2] = ["body", "joints"];

/// Converts between the Python settings and a core crate's `LinkStepSettings`.
macro_rules! core_settings {
    ($s:expr) => {
        hs::LinkStepSettings {
            angle_tolerance: $s.angle_tolerance,
            max_iterations: $s.max_iterations,
            search_directions: $s.search_directions,
            contact_tolerance: $s.contact_tolerance,
            fallback: $s.fallback,
            clearance: if $s.clearance == "joints" {
                hs::Clearance::Joints
            } else {
                hs::Clearance::Body
            },
            body_radius: $s.body_radius,
        }
    };
}
pub(crate) use core_settings;

macro_rules! py_settings {
    ($s:expr) => {
        $crate::objects::LinkStepSettings {
            angle_tolerance: $s.angle_tolerance,
            max_iterations: $s.max_iterations,
            search_directions: $s.search_directions,
            contact_tolerance: $s.contact_tolerance,
            fallback: $s.fallback,
            clearance: match $s.clearance {
                hs::Clearance::Body => "body",
                hs::Clearance::Joints => "joints",
            },
            body_radius: $s.body_radius,
        }
    };
}
pub(crate) use py_settings;

/// The Python name of the core's default clearance mode.
fn default_clearance() -> &'static str {
    use hypersnake2d as hs;
    py_settings!(core_defaults()).clearance
}

/// The core's default settings (the same in both dimensions).
fn core_defaults() -> hypersnake2d::LinkStepSettings {
    hypersnake2d::LinkStepSettings::default()
}

#[pymethods]
impl LinkStepSettings {
    #[new]
    #[pyo3(signature = (
        angle_tolerance = core_defaults().angle_tolerance,
        max_iterations = core_defaults().max_iterations,
        search_directions = core_defaults().search_directions,
        contact_tolerance = core_defaults().contact_tolerance,
        fallback = core_defaults().fallback,
        clearance = default_clearance(),
        body_radius = core_defaults().body_radius,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        angle_tolerance: f64,
        #[pyo3(from_py_with = input::max_iterations)] max_iterations: u32,
        #[pyo3(from_py_with = input::search_directions)] search_directions: u32,
        contact_tolerance: f64,
        fallback: bool,
        clearance: &str,
        body_radius: f64,
    ) -> PyResult<Self> {
        let Some(clearance) = CLEARANCE_NAMES.iter().find(|name| **name == clearance) else {
            return Err(invalid(
                py,
                format!("clearance: is {clearance:?}, expected one of {CLEARANCE_NAMES:?}"),
            ));
        };
        let settings = Self {
            angle_tolerance,
            max_iterations,
            search_directions,
            contact_tolerance,
            fallback,
            clearance,
            body_radius,
        };
        settings.check(py)?;
        Ok(settings)
    }

    /// The paper's rule: only the joints keep clear (the other fields at their defaults).
    ///
    /// >>> import hypersnake as hs
    /// >>> hs.LinkStepSettings.paper().body_radius
    /// 0.0
    #[staticmethod]
    fn paper() -> Self {
        use hypersnake2d as hs;
        py_settings!(hs::LinkStepSettings::paper())
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let class = py.get_type::<LinkStepSettings>().into_any();
        let args = (
            self.angle_tolerance,
            self.max_iterations,
            self.search_directions,
            self.contact_tolerance,
            self.fallback,
            self.clearance,
            self.body_radius,
        )
            .into_pyobject(py)?
            .into_any();
        PyTuple::new(py, [class, args])
    }

    fn __repr__(&self) -> String {
        format!(
            "LinkStepSettings(angle_tolerance={:e}, max_iterations={}, search_directions={}, contact_tolerance={:e}, fallback={}, clearance={:?}, body_radius={:?})",
            self.angle_tolerance,
            self.max_iterations,
            self.search_directions,
            self.contact_tolerance,
            if self.fallback { "True" } else { "False" },
            self.clearance,
            self.body_radius
        )
    }
}

impl LinkStepSettings {
    fn check(&self, py: Python<'_>) -> PyResult<()> {
        use hypersnake2d as hs;
        core_settings!(self)
            .validate()
            .map_err(|e| core_err(py, &e))
    }
}

/// What one chain step did.
///
/// >>> import hypersnake as hs
/// >>> chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 4)
/// >>> report = chain.step(hs.Scene([], dim=2), [0.1, 0.0])
/// >>> report.links_in_contact, report.min_clearance, report.substeps
/// (0, inf, 1)
#[pyclass(frozen, eq, module = "hypersnake._core")]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// Links whose follower point touches an obstacle after the step.
    #[pyo3(get)]
    pub links_in_contact: u32,
    /// The smallest clearance ``g - 1`` of any follower joint near an obstacle (inf if none).
    #[pyo3(get)]
    pub min_clearance: f64,
    /// Solver iterations over all links.
    #[pyo3(get)]
    pub iterations: u32,
    /// Links solved by the clarabel fallback.
    #[pyo3(get)]
    pub fallbacks: u32,
    /// How many sub-steps the step was split into against tunnelling (1: not split).
    #[pyo3(get)]
    pub substeps: u32,
}

#[pymethods]
impl StepReport {
    #[new]
    #[pyo3(signature = (links_in_contact = 0, min_clearance = f64::INFINITY, iterations = 0, fallbacks = 0, substeps = 1))]
    fn new(
        #[pyo3(from_py_with = input::links_in_contact)] links_in_contact: u32,
        min_clearance: f64,
        #[pyo3(from_py_with = input::iterations)] iterations: u32,
        #[pyo3(from_py_with = input::fallbacks)] fallbacks: u32,
        #[pyo3(from_py_with = input::substeps)] substeps: u32,
    ) -> Self {
        Self {
            links_in_contact,
            min_clearance,
            iterations,
            fallbacks,
            substeps,
        }
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let class = py.get_type::<StepReport>().into_any();
        let args = (
            self.links_in_contact,
            self.min_clearance,
            self.iterations,
            self.fallbacks,
            self.substeps,
        )
            .into_pyobject(py)?
            .into_any();
        PyTuple::new(py, [class, args])
    }

    fn __repr__(&self) -> String {
        format!(
            "StepReport(links_in_contact={}, min_clearance={}, iterations={}, fallbacks={}, substeps={})",
            self.links_in_contact, self.min_clearance, self.iterations, self.fallbacks, self.substeps
        )
    }
}

macro_rules! py_report {
    ($r:expr) => {
        $crate::objects::StepReport {
            links_in_contact: $r.links_in_contact,
            min_clearance: $r.min_clearance,
            iterations: $r.iterations,
            fallbacks: $r.fallbacks,
            substeps: $r.substeps,
        }
    };
}

// ---------------------------------------------------------------------------------------
// Scene

/// The obstacles of a simulation: any mix of :class:`Obstacle` shapes of one dimension
/// (:class:`Superellipse`, :class:`Ball`, :class:`Cuboid`, :class:`Capsule`,
/// :class:`ConvexPolytope`, :class:`Polygon` in 2D; :class:`Superellipsoid`, :class:`Ball`, :class:`Cuboid`,
/// :class:`Capsule`, :class:`Cylinder`, :class:`ConvexPolytope`, :class:`TriangleMesh` in 3D).
/// An empty scene needs ``dim=2`` or ``dim=3``. Immutable; picklable; shared without a copy by
/// every simulation that uses it.
///
/// >>> import hypersnake as hs
/// >>> scene = hs.Scene([hs.Superellipse([2, 0], [0.5, 0.5], 1.0), hs.Ball([0, 3], 0.5)])
/// >>> scene.dim, len(scene), len(hs.Scene([], dim=3))
/// (2, 2, 0)
/// >>> [type(o).__name__ for o in scene.obstacles]
/// ['Superellipse', 'Ball']
#[pyclass(frozen, module = "hypersnake._core")]
pub struct Scene {
    pub inner: Arc<SceneKind>,
    /// The parameters of each obstacle, in order (see `shapes::Spec`).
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
        match &*self.inner {
            Dim::D2(s) => s.obstacles().iter().cloned().map(Dim::D2).collect(),
            Dim::D3(s) => s.obstacles().iter().cloned().map(Dim::D3).collect(),
        }
    }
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
            let items = obstacles.try_iter().map_err(|_| {
                invalid(
                    py,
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
            Dim::D2(hypersnake2d::Scene::new(two))
        } else {
            Dim::D3(hypersnake3d::Scene::new(three))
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

    /// The smallest clearance ``g - 1`` over all obstacles at each of ``points`` (shape
    /// (n, dim)); inf for an empty scene.
    ///
    /// >>> import hypersnake as hs
    /// >>> hs.Scene([hs.Superellipse([0, 0], [1, 1], 1.0)]).clearance([[2.0, 0.0]])
    /// array([1.])
    fn clearance<'py>(&self, points: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let py = points.py();
        let (values, _) = input::matrix(points, "points", None, Some(self.inner.dim()))?;
        let scene = &*self.inner;
        let work = || -> Vec<f64> {
            dim!(scene, s => values
                .chunks_exact(hs::DIM)
                .map(|p| s.clearance(&hs::Point::from_slice(p)))
                .collect())
        };
        let out = input::detached_if_long(py, values.len(), work);
        Ok(out.into_pyarray(py))
    }

    /// ``(index, gauge)`` of the obstacle that contains ``point`` most deeply, or ``None``.
    ///
    /// >>> import hypersnake as hs
    /// >>> hs.Scene([hs.Superellipse([0, 0], [1, 1], 1.0)]).deepest_containing([0.5, 0])
    /// (0, 0.5)
    fn deepest_containing(&self, point: &Bound<'_, PyAny>) -> PyResult<Option<(usize, f64)>> {
        let values = input::vector(point, "point", self.inner.dim())?;
        Ok(dim!(&*self.inner, s => s.deepest_containing(&hs::Point::from_slice(&values))))
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let class = py.get_type::<Scene>().into_any();
        let args = (self.obstacles(py)?, self.inner.dim())
            .into_pyobject(py)?
            .into_any();
        PyTuple::new(py, [class, args])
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

// ---------------------------------------------------------------------------------------
// Chain

/// The most links a chain may have (a guard against allocations that cannot succeed).
pub const MAX_LINKS: usize = 10_000_000;

/// A body of ``links`` rigid links joining ``links + 1`` joints, head (joint 0) first.
///
/// Make one with :meth:`Chain.straight` or :meth:`Chain.from_points`; move it one step with
/// :meth:`step`, or a whole head path with :func:`simulate` (which leaves the chain as it
/// was). Picklable and copyable.
///
/// >>> import hypersnake as hs
/// >>> chain = hs.Chain.straight(head=[0, 0], direction=[-1, 0], length=5.0, links=30)
/// >>> chain.links, chain.dim, chain.positions.shape
/// (30, 2, (31, 2))
#[pyclass(module = "hypersnake._core")]
pub struct Chain {
    pub inner: ChainKind,
    /// Steps taken before this object was restored from a pickle.
    pub offset: usize,
}

fn with_settings(
    py: Python<'_>,
    chain: ChainKind,
    settings: Option<&Bound<'_, LinkStepSettings>>,
) -> PyResult<ChainKind> {
    let Some(settings) = settings else {
        return Ok(chain);
    };
    let s = *settings.get();
    dim!(chain, c => c
        .with_settings(core_settings!(s))
        .map(<ChainKind as FromCore<hs::Chain>>::from_core)
        .map_err(|e| core_err(py, &e)))
}

/// The follow rules by their Python names.
const FOLLOW_NAMES: [&str; 2] = ["projection", "exact_tractrix"];

/// The chain moving its followers by the rule named `follow` (see `FOLLOW_NAMES`).
fn with_follow(py: Python<'_>, chain: ChainKind, follow: &str) -> PyResult<ChainKind> {
    let exact = match follow {
        "projection" => false,
        "exact_tractrix" => true,
        other => {
            return Err(invalid(
                py,
                format!("follow: is {other:?}, expected one of {FOLLOW_NAMES:?}"),
            ))
        }
    };
    Ok(
        dim!(chain, c => ChainKind::from_core(c.with_follow(if exact {
            hs::kinematics::Follow::ExactTractrix
        } else {
            hs::kinematics::Follow::Projection
        }))),
    )
}

impl Chain {
    /// A chain through these joints whose lengths are `lengths`: from the points when their
    /// distances are those lengths bit for bit, else as a straight chain when it is one, else
    /// from the points (lengths then equal to rounding).
    pub(crate) fn rebuild(
        py: Python<'_>,
        points: &[f64],
        dim: usize,
        lengths: &[f64],
    ) -> PyResult<ChainKind> {
        macro_rules! attempt {
            () => {{
                let joints: Vec<hs::Point> = points
                    .chunks_exact(hs::DIM)
                    .map(hs::Point::from_slice)
                    .collect();
                let from_points =
                    hs::Chain::from_points(joints.clone()).map_err(|e| core_err(py, &e))?;
                if from_points.lengths() == lengths {
                    return Ok(ChainKind::from_core(from_points));
                }
                let n = lengths.len();
                if n >= 1 && lengths.iter().all(|l| *l == lengths[0]) {
                    for total in [lengths[0] * n as f64, lengths.iter().sum::<f64>()] {
                        if let Ok(straight) =
                            hs::Chain::straight(joints[0], joints[1] - joints[0], total, n)
                        {
                            if straight.lengths() == lengths
                                && straight.positions() == joints.as_slice()
                            {
                                return Ok(ChainKind::from_core(straight));
                            }
                        }
                    }
                }
                Ok(ChainKind::from_core(from_points))
            }};
        }
        if dim == 2 {
            use hypersnake2d as hs;
            attempt!()
        } else {
            use hypersnake3d as hs;
            attempt!()
        }
    }

    pub fn steps_total(&self) -> usize {
        self.offset + dim!(&self.inner, c => c.steps_taken())
    }
}

#[pymethods]
impl Chain {
    /// A straight chain of ``links`` equal links from ``head`` along ``direction`` (any
    /// non-zero length), ``length`` long in all. The dimension is that of ``head``.
    ///
    /// ``follow`` is how each follower moves: ``"projection"`` (the paper's rule, to the clear
    /// point nearest its old position) or ``"exact_tractrix"`` (to the clear point nearest the
    /// end of the analytic tractrix of its anchor's straight motion over the step: exact in
    /// free space for the first link at any step size; for the others it takes each anchor's
    /// motion over a step as straight).
    ///
    /// >>> import hypersnake as hs
    /// >>> hs.Chain.straight([0, 0, 0], [0, 0, -2], 3.0, 3).positions[-1]
    /// array([ 0.,  0., -3.])
    #[staticmethod]
    #[pyo3(signature = (head, direction, length, links, settings = None, follow = "projection"))]
    fn straight(
        head: &Bound<'_, PyAny>,
        direction: &Bound<'_, PyAny>,
        length: f64,
        links: &Bound<'_, PyAny>,
        settings: Option<&Bound<'_, LinkStepSettings>>,
        follow: &str,
    ) -> PyResult<Self> {
        let py = head.py();
        let head = input::any_point(head, "head")?;
        let direction = input::vector(direction, "direction", head.len())?;
        // A bool is no link count (Python takes True for 1).
        let links = input::count(links, "links", MAX_LINKS as u64)? as usize;
        let chain: ChainKind = if head.len() == 2 {
            use hypersnake2d as hs;
            ChainKind::from_core(
                hs::Chain::straight(
                    hs::Point::from_slice(&head),
                    hs::Vector::from_column_slice(&direction),
                    length,
                    links,
                )
                .map_err(|e| core_err(py, &e))?,
            )
        } else {
            use hypersnake3d as hs;
            ChainKind::from_core(
                hs::Chain::straight(
                    hs::Point::from_slice(&head),
                    hs::Vector::from_column_slice(&direction),
                    length,
                    links,
                )
                .map_err(|e| core_err(py, &e))?,
            )
        };
        let chain = with_follow(py, chain, follow)?;
        Ok(Self {
            inner: with_settings(py, chain, settings)?,
            offset: 0,
        })
    }

    /// A chain through ``points`` (shape (n + 1, 2) or (n + 1, 3)), head first; each link's
    /// length is the distance between its joints, which must be positive. ``follow`` as for
    /// :meth:`straight`.
    ///
    /// >>> import hypersnake as hs
    /// >>> hs.Chain.from_points([[0, 0], [-1, 0], [-1, -2]]).lengths
    /// array([1., 2.])
    #[staticmethod]
    #[pyo3(signature = (points, settings = None, follow = "projection"))]
    fn from_points(
        points: &Bound<'_, PyAny>,
        settings: Option<&Bound<'_, LinkStepSettings>>,
        follow: &str,
    ) -> PyResult<Self> {
        let py = points.py();
        let (values, dim) = input::matrix(points, "points", None, None)?;
        let chain: ChainKind = if dim == 2 {
            use hypersnake2d as hs;
            let joints = values
                .chunks_exact(hs::DIM)
                .map(hs::Point::from_slice)
                .collect();
            ChainKind::from_core(hs::Chain::from_points(joints).map_err(|e| core_err(py, &e))?)
        } else {
            use hypersnake3d as hs;
            let joints = values
                .chunks_exact(hs::DIM)
                .map(hs::Point::from_slice)
                .collect();
            ChainKind::from_core(hs::Chain::from_points(joints).map_err(|e| core_err(py, &e))?)
        };
        let chain = with_follow(py, chain, follow)?;
        Ok(Self {
            inner: with_settings(py, chain, settings)?,
            offset: 0,
        })
    }

    /// 2 or 3.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// The number of links.
    #[getter]
    fn links(&self) -> usize {
        dim!(&self.inner, c => c.links())
    }

    /// The joints, head first: a new float64 array of shape (links + 1, dim).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let (values, dim) = dim!(&self.inner, c => (
            c.positions().iter().flat_map(|p| p.coords.iter().copied()).collect::<Vec<f64>>(),
            hs::DIM,
        ));
        array2(py, values, dim)
    }

    /// The link lengths from the head, shape (links,).
    #[getter]
    fn lengths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        dim!(&self.inner, c => flat(py, c.lengths()))
    }

    /// Steps taken since the chain was made.
    #[getter]
    fn steps_taken(&self) -> usize {
        self.steps_total()
    }

    /// The link-step settings in force.
    #[getter]
    fn settings(&self) -> LinkStepSettings {
        dim!(&self.inner, c => py_settings!(c.settings()))
    }

    /// How the followers move: ``"projection"`` or ``"exact_tractrix"`` (see :meth:`straight`).
    ///
    /// >>> import hypersnake as hs
    /// >>> hs.Chain.straight([0, 0], [-1, 0], 1.0, 2, follow="exact_tractrix").follow
    /// 'exact_tractrix'
    #[getter]
    fn follow(&self) -> &'static str {
        let exact = dim!(&self.inner, c => c.follow() == hs::kinematics::Follow::ExactTractrix);
        FOLLOW_NAMES[usize::from(exact)]
    }

    /// The same chain with joint limits: the largest bend (radians, in [0, pi]) between
    /// consecutive links, one number for every joint or one per joint between two links
    /// (``links - 1`` values); an empty list removes them. Each link step then keeps the
    /// obstacles and the limit together; where clear directions exist but none within the
    /// limit, the step raises ``InfeasibleLinkStepError`` with ``.step`` and ``.joint``.
    ///
    /// >>> import hypersnake as hs, numpy as np
    /// >>> chain = hs.Chain.straight([0, 0], [-1, 0], 2.0, 10).with_max_bend(0.2)
    /// >>> path = [[0.0, 0.05 * k] for k in range(1, 21)]        # a sharp turn
    /// >>> p = hs.simulate(hs.Scene([], dim=2), chain, path).positions[-1]
    /// >>> links = np.diff(p, axis=0)
    /// >>> bends = np.arccos(np.clip(np.sum(links[1:] * links[:-1], axis=1) / 0.04, -1, 1))
    /// >>> bool(bends.max() <= 0.2 + 1e-9), chain.max_bend
    /// (True, [0.2])
    fn with_max_bend(&self, py: Python<'_>, max_bend: &Bound<'_, PyAny>) -> PyResult<Chain> {
        let angles: Vec<f64> = if let Ok(angle) = max_bend.extract::<f64>() {
            vec![angle]
        } else if let Ok(angles) = max_bend.extract::<Vec<f64>>() {
            angles
        } else {
            return Err(invalid(
                py,
                "max_bend: expected a number or a sequence of numbers (radians)",
            ));
        };
        let inner = dim!(self.inner.clone(), c => c
            .with_max_bend(&angles)
            .map(<ChainKind as FromCore<hs::Chain>>::from_core)
            .map_err(|e| core_err(py, &e)))?;
        Ok(Chain {
            inner,
            offset: self.offset,
        })
    }

    /// The joint limits (radians; empty: none), see ``with_max_bend``.
    ///
    /// >>> import hypersnake as hs
    /// >>> hs.Chain.straight([0, 0], [-1, 0], 1.0, 4).max_bend
    /// []
    #[getter]
    fn max_bend(&self) -> Vec<f64> {
        dim!(&self.inner, c => c.max_bend())
    }

    /// The same chain with at most ``max_substeps`` sub-steps per step (at least 1; 1 turns
    /// splitting off; default 1024). A step in which a joint would move further than the
    /// thinnest obstacle near the body is thick is made again as 2, 4, 8, ... sub-steps, so that
    /// no joint jumps and no link sweeps across a thin obstacle; ``StepReport.substeps`` says
    /// how many were made.
    ///
    /// >>> import hypersnake as hs
    /// >>> wall = hs.Superellipse([0.5, -0.5], [0.05, 1.0], 0.2)
    /// >>> chain = hs.Chain.from_points([[0, 0], [1, 0]], settings=hs.LinkStepSettings.paper())
    /// >>> chain.step(hs.Scene([wall]), [0.0, -2.2]).substeps > 1
    /// True
    /// >>> chain.with_max_substeps(1).max_substeps
    /// 1
    fn with_max_substeps(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = input::max_substeps)] max_substeps: u32,
    ) -> PyResult<Chain> {
        let inner = dim!(self.inner.clone(), c => c
            .with_max_substeps(max_substeps)
            .map(<ChainKind as FromCore<hs::Chain>>::from_core)
            .map_err(|e| core_err(py, &e)))?;
        Ok(Chain {
            inner,
            offset: self.offset,
        })
    }

    /// The bound on sub-steps per step, see ``with_max_substeps``.
    #[getter]
    fn max_substeps(&self) -> u32 {
        dim!(&self.inner, c => c.max_substeps())
    }

    /// For the last step, the number of obstacles touching each link's follower point,
    /// uint8 of shape (links,).
    #[getter]
    fn link_contacts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u8>> {
        dim!(&self.inner, c => PyArray1::from_slice(py, c.link_contacts()))
    }

    /// Moves the head to ``head`` (shape (dim,)), then every link follows the one in front;
    /// returns the step's :class:`StepReport`. On error the chain is left as it was. The GIL is
    /// released while the step is solved.
    ///
    /// >>> import hypersnake as hs
    /// >>> chain = hs.Chain.straight([0, 0], [-1, 0], 5.0, 30)
    /// >>> chain.step(hs.Scene([], dim=2), [0.05, 0]).iterations
    /// 0
    fn step(
        &mut self,
        py: Python<'_>,
        scene: &Bound<'_, Scene>,
        head: &Bound<'_, PyAny>,
    ) -> PyResult<StepReport> {
        let scene = Arc::clone(&scene.get().inner);
        let dim = self.inner.dim();
        let head = input::vector(head, "head", dim)?;
        let offset = self.offset;
        let chain = &mut self.inner;
        let result: Result<StepReport, Failure> = py.detach(|| {
            dims!((chain, &*scene), (c, s) => c
                .step(s, &hs::Point::from_slice(&head))
                .map(|r| py_report!(r))
                .map_err(|e| Failure::from(&e).shifted(offset)),
            _ => Err(Failure::invalid(format!("scene: is {}D, the chain is {dim}D", scene.dim()))))
        });
        result.map_err(|failure| to_py_err(py, failure, None))
    }

    /// Raises :class:`InvalidInputError` (with ``joint`` and ``obstacle``) if a joint lies
    /// inside an obstacle of ``scene``.
    ///
    /// >>> import hypersnake as hs
    /// >>> hs.Chain.straight([0, 0], [-1, 0], 1.0, 2).check_clear(hs.Scene([], dim=2))
    fn check_clear(&self, py: Python<'_>, scene: &Bound<'_, Scene>) -> PyResult<()> {
        dims!((&self.inner, &*scene.get().inner), (c, s) => c.check_clear(s).map_err(|e| core_err(py, &e)),
            _ => Err(invalid(py, format!("scene: is {}D, the chain is {}D", scene.get().inner.dim(), self.inner.dim()))))
    }

    /// An independent copy.
    ///
    /// >>> import hypersnake as hs
    /// >>> chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 2)
    /// >>> chain.copy().positions.shape
    /// (3, 2)
    fn copy(&self) -> Self {
        Self {
            inner: self.inner.clone(),
            offset: self.offset,
        }
    }

    fn __copy__(&self) -> Self {
        self.copy()
    }

    #[pyo3(signature = (memo = None))]
    fn __deepcopy__(&self, memo: Option<&Bound<'_, PyAny>>) -> Self {
        let _ = memo;
        self.copy()
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let restore = py.import("hypersnake._core")?.getattr("_restore_chain")?;
        let args = (
            self.positions(py),
            self.lengths(py),
            self.settings(),
            self.steps_total(),
            self.follow(),
            self.max_bend(),
            self.max_substeps(),
        )
            .into_pyobject(py)?
            .into_any();
        PyTuple::new(py, [restore, args])
    }

    fn __repr__(&self) -> String {
        format!(
            "<Chain dim={} links={} steps_taken={} follow={}>",
            self.inner.dim(),
            self.links(),
            self.steps_total(),
            self.follow()
        )
    }
}

/// Rebuilds a chain from its joints, lengths, settings, step count and follow rule (used by
/// pickling).
#[pyfunction]
#[pyo3(name = "_restore_chain", signature = (points, lengths, settings, steps_taken, follow = "projection", max_bend = Vec::new(), max_substeps = 1024))]
#[allow(clippy::too_many_arguments)]
pub fn restore_chain(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    lengths: Vec<f64>,
    settings: &Bound<'_, LinkStepSettings>,
    steps_taken: usize,
    follow: &str,
    max_bend: Vec<f64>,
    max_substeps: u32,
) -> PyResult<Chain> {
    let (values, dim) = input::matrix(points, "points", None, None)?;
    let inner = with_follow(py, Chain::rebuild(py, &values, dim, &lengths)?, follow)?;
    let inner = with_settings(py, inner, Some(settings))?;
    let inner = dim!(inner, c => c
        .with_max_bend(&max_bend)
        .and_then(|c| c.with_max_substeps(max_substeps))
        .map(<ChainKind as FromCore<hs::Chain>>::from_core)
        .map_err(|e| core_err(py, &e)))?;
    Ok(Chain {
        inner,
        offset: steps_taken,
    })
}

pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::shapes::register(module)?;
    module.add_class::<Superellipse>()?;
    module.add_class::<Superellipsoid>()?;
    module.add_class::<LinkStepSettings>()?;
    module.add_class::<StepReport>()?;
    module.add_class::<Scene>()?;
    module.add_class::<Chain>()?;
    module.add_function(wrap_pyfunction!(restore_obstacle, module)?)?;
    module.add_function(wrap_pyfunction!(restore_chain, module)?)?;
    Ok(())
}
