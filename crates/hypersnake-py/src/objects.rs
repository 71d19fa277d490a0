//! Obstacles, scenes, chains, settings and step reports.

use std::sync::Arc;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

use crate::errors::{invalid, to_py_err, Failure};
use crate::shapes::{CoreObstacle, Obstacle, Spec};
use crate::shared::Shared;
use crate::signals::Signals;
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
    // The rotation is taken as it is (bit for bit), so it must be a unit one: a pickle made by
    // hand with another would give a wrong gauge, not an error.
    let norm = rotation.iter().map(|v| v * v).sum::<f64>().sqrt();
    if (norm - 1.0).abs() > 1e-12 || norm.is_nan() {
        return Err(invalid(
            py,
            format!(
                "_restore_obstacle: rotation {rotation:?} is not a unit rotation (norm {norm})"
            ),
        ));
    }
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
/// ``|x'/a1|^(2/eps) + |y'/a2|^(2/eps) <= 1`` in its own frame.
///
/// Parameters
/// ----------
/// centre : array_like
///     Shape (2,).
/// semi_axes : array_like
///     Shape (2,): ``[a1, a2]``, positive.
/// exponent : float
///     eps in (0, 1]: 1 is an ellipse, small values give a rounded rectangle.
/// angle : float
///     The rotation about ``centre``, radians.
///
/// Raises
/// ------
/// InvalidInputError
///     Naming the parameter that is out of range.
///
/// Examples
/// --------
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
        #[pyo3(from_py_with = input::exponent)] exponent: f64,
        #[pyo3(from_py_with = input::angle)] angle: f64,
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
/// ``(|x'/a1|^(2/eps1) + |y'/a2|^(2/eps1))^(eps1/eps2) + |z'/a3|^(2/eps2) <= 1`` in its own frame.
///
/// Parameters
/// ----------
/// centre : array_like
///     Shape (3,).
/// semi_axes : array_like
///     Shape (3,): ``[a1, a2, a3]``, positive.
/// exponents : array_like
///     ``[eps1, eps2]``, each in (0, 1].
/// rotation : array_like, optional
///     A quaternion ``[w, x, y, z]`` (normalised) or a 3x3 rotation matrix; ``None``: no
///     rotation.
///
/// Raises
/// ------
/// InvalidInputError
///     Naming the parameter that is out of range.
///
/// Examples
/// --------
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

/// Settings of the link-step solver: one flat set of fields, checked when made (the same
/// fields, and defaults, as Rust's ``LinkStepSettings``). Immutable, compared by value.
///
/// Parameters
/// ----------
/// angle_tolerance : float
///     How near (radians) the answer's angle from the free direction comes to the least
///     angle of any clear direction: exits along an arc are certified to it, and in 3D the
///     cap of directions within the answer's angle less this (at least 1e-9) is certified
///     blocked. Default 1e-10.
/// max_iterations : int
///     Iterations of one arc walk before the fallback takes over.
/// search_directions : int
///     Accepted (at least 4) but without effect: the 3D search certifies its answer instead
///     of sampling directions.
/// contact_tolerance : float
///     Clearance below which an obstacle counts as a contact.
/// fallback : bool
///     Whether an unconverged walk is handed to the clarabel SOCP fallback (joints mode only).
/// clearance : {"body", "joints"}
///     What keeps clear of the obstacles: ``"body"`` (every link, as a capsule of radius
///     ``body_radius`` about its segment; the default) or ``"joints"`` (only the joints, the
///     paper's rule: segments may cut corners).
/// body_radius : float
///     The capsules' radius, a finite number >= 0 (and 0 in joints mode).
///
/// Raises
/// ------
/// InvalidInputError
///     Naming the setting that is out of range.
///
/// Examples
/// --------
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
    /// At least 4; without effect (the 3D search certifies its answer instead of sampling).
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
        clearance = default_clearance().to_string(),
        body_radius = core_defaults().body_radius,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = input::angle_tolerance)] angle_tolerance: f64,
        #[pyo3(from_py_with = input::max_iterations)] max_iterations: u32,
        #[pyo3(from_py_with = input::search_directions)] search_directions: u32,
        #[pyo3(from_py_with = input::contact_tolerance)] contact_tolerance: f64,
        #[pyo3(from_py_with = input::fallback)] fallback: bool,
        #[pyo3(from_py_with = input::clearance)] clearance: String,
        #[pyo3(from_py_with = input::body_radius)] body_radius: f64,
    ) -> PyResult<Self> {
        let Some(clearance) = CLEARANCE_NAMES
            .iter()
            .find(|name| **name == clearance.as_str())
        else {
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
    /// Examples
    /// --------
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
/// Examples
/// --------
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
        #[pyo3(from_py_with = input::min_clearance)] min_clearance: f64,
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
        crate::run::results(slf.py())?
            .call_method1("scene_html", (slf,))?
            .extract()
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
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> chain = hs.Chain.straight(head=[0, 0], direction=[-1, 0], length=5.0, links=30)
/// >>> chain.links, chain.dim, chain.positions.shape
/// (30, 2, (31, 2))
#[pyclass(frozen, module = "hypersnake._core")]
pub struct Chain {
    /// Shared by the Python threads that use the chain: a step takes it out while it runs,
    /// and everything else waits for it meanwhile (see `shared.rs`).
    state: Shared<ChainState>,
}

/// What a Python chain holds.
#[derive(Clone)]
pub struct ChainState {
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
    pub fn new(inner: ChainKind, offset: usize) -> Self {
        Self {
            state: Shared::new(ChainState { inner, offset }),
        }
    }

    /// Runs `read` on the chain's state, once no step of another thread has it.
    pub fn read<R>(&self, py: Python<'_>, read: impl FnOnce(&ChainState) -> R) -> PyResult<R> {
        self.state.read(py, "chain", read)
    }

    /// A copy of the chain's state, once no step of another thread has it.
    pub fn snapshot(&self, py: Python<'_>) -> PyResult<ChainState> {
        self.read(py, ChainState::clone)
    }

    /// A chain through these joints with exactly these lengths (as a pickle saved them: the
    /// lengths of a stepped chain differ from its joints' distances in the last bits, and a
    /// restored chain must go on as the original does).
    pub(crate) fn rebuild(
        py: Python<'_>,
        points: &[f64],
        dim: usize,
        lengths: &[f64],
    ) -> PyResult<ChainKind> {
        macro_rules! exact {
            () => {{
                let joints: Vec<hs::Point> = points
                    .chunks_exact(hs::DIM)
                    .map(hs::Point::from_slice)
                    .collect();
                hs::Chain::from_points_and_lengths(joints, lengths.to_vec())
                    .map(ChainKind::from_core)
                    .map_err(|e| core_err(py, &e))
            }};
        }
        if dim == 2 {
            use hypersnake2d as hs;
            exact!()
        } else {
            use hypersnake3d as hs;
            exact!()
        }
    }
}

impl ChainState {
    pub fn steps_total(&self) -> usize {
        self.offset
            .saturating_add(dim!(&self.inner, c => c.steps_taken()))
    }
}

#[pymethods]
impl Chain {
    /// A straight chain of ``links`` equal links from ``head`` along ``direction``.
    ///
    /// Parameters
    /// ----------
    /// head : array_like
    ///     Shape (2,) or (3,): joint 0; its length sets the dimension.
    /// direction : array_like
    ///     From the head towards the tail (any non-zero length).
    /// length : float
    ///     The body's whole length.
    /// links : int
    ///     The number of links (at least 1).
    /// settings : LinkStepSettings, optional
    ///     The link-step settings (default ``LinkStepSettings()``).
    /// follow : {"projection", "exact_tractrix"}
    ///     How each follower moves: ``"projection"`` (the paper's rule, to the clear point nearest
    ///     its old position) or ``"exact_tractrix"`` (to the clear point nearest the end of the
    ///     analytic tractrix of its anchor's straight motion over the step: exact in free space
    ///     for the first link at any step size; for the others it takes each anchor's motion over
    ///     a step as straight).
    ///
    /// Returns
    /// -------
    /// Chain
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Chain.straight([0, 0, 0], [0, 0, -2], 3.0, 3).positions[-1]
    /// array([ 0.,  0., -3.])
    #[staticmethod]
    #[pyo3(signature = (head, direction, length, links, settings = None, follow = String::from("projection")),
           text_signature = "(head, direction, length, links, settings=None, follow='projection')")]
    fn straight(
        head: &Bound<'_, PyAny>,
        direction: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::length)] length: f64,
        links: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::optional_settings)] settings: Option<
            Bound<'_, LinkStepSettings>,
        >,
        #[pyo3(from_py_with = input::follow)] follow: String,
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
        let chain = with_follow(py, chain, &follow)?;
        Ok(Self::new(with_settings(py, chain, settings.as_ref())?, 0))
    }

    /// A chain through the given joints, head first; each link's length is the distance between
    /// its joints, which must be positive, or, with ``lengths``, exactly those lengths: a state
    /// of a run, ``result.positions[k]`` with ``result.lengths``, continues bit for bit as the
    /// run did.
    ///
    /// Parameters
    /// ----------
    /// points : array_like
    ///     Shape (links + 1, 2) or (links + 1, 3).
    /// settings : LinkStepSettings, optional
    ///     The link-step settings (default ``LinkStepSettings()``).
    /// follow : {"projection", "exact_tractrix"}
    ///     As for :meth:`straight`.
    /// lengths : array_like, optional
    ///     Shape (links,): the links' lengths, each within 1e-9 (relative) of its joints'
    ///     distance; by default the distances themselves.
    ///
    /// Returns
    /// -------
    /// Chain
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Chain.from_points([[0, 0], [-1, 0], [-1, -2]]).lengths
    /// array([1., 2.])
    #[staticmethod]
    #[pyo3(signature = (points, settings = None, follow = String::from("projection"), lengths = None),
           text_signature = "(points, settings=None, follow='projection', lengths=None)")]
    fn from_points(
        points: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::optional_settings)] settings: Option<
            Bound<'_, LinkStepSettings>,
        >,
        #[pyo3(from_py_with = input::follow)] follow: String,
        lengths: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let py = points.py();
        let (values, dim) = input::matrix(points, "points", None, None)?;
        let chain: ChainKind = match lengths {
            Some(lengths) => {
                let count = (values.len() / dim).saturating_sub(1);
                let lengths = input::vector(lengths, "lengths", count)?;
                Chain::rebuild(py, &values, dim, &lengths)?
            }
            None if dim == 2 => {
                use hypersnake2d as hs;
                let joints = values
                    .chunks_exact(hs::DIM)
                    .map(hs::Point::from_slice)
                    .collect();
                ChainKind::from_core(hs::Chain::from_points(joints).map_err(|e| core_err(py, &e))?)
            }
            None => {
                use hypersnake3d as hs;
                let joints = values
                    .chunks_exact(hs::DIM)
                    .map(hs::Point::from_slice)
                    .collect();
                ChainKind::from_core(hs::Chain::from_points(joints).map_err(|e| core_err(py, &e))?)
            }
        };
        let chain = with_follow(py, chain, &follow)?;
        Ok(Self::new(with_settings(py, chain, settings.as_ref())?, 0))
    }

    /// 2 or 3.
    #[getter]
    fn dim(&self, py: Python<'_>) -> PyResult<usize> {
        self.read(py, |s| s.inner.dim())
    }

    /// The number of links.
    #[getter]
    fn links(&self, py: Python<'_>) -> PyResult<usize> {
        self.read(py, |s| dim!(&s.inner, c => c.links()))
    }

    /// The joints, head first: a new float64 array of shape (links + 1, dim).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (values, dim) = self.read(py, |s| {
            dim!(&s.inner, c => (
                c.positions().iter().flat_map(|p| p.coords.iter().copied()).collect::<Vec<f64>>(),
                hs::DIM,
            ))
        })?;
        Ok(array2(py, values, dim))
    }

    /// The link lengths from the head, shape (links,).
    #[getter]
    fn lengths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.read(py, |s| dim!(&s.inner, c => flat(py, c.lengths())))
    }

    /// Steps taken since the chain was made.
    #[getter]
    fn steps_taken(&self, py: Python<'_>) -> PyResult<usize> {
        self.read(py, ChainState::steps_total)
    }

    /// The link-step settings in force.
    #[getter]
    fn settings(&self, py: Python<'_>) -> PyResult<LinkStepSettings> {
        self.read(py, |s| dim!(&s.inner, c => py_settings!(c.settings())))
    }

    /// How the followers move: ``"projection"`` or ``"exact_tractrix"`` (see :meth:`straight`).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Chain.straight([0, 0], [-1, 0], 1.0, 2, follow="exact_tractrix").follow
    /// 'exact_tractrix'
    #[getter]
    fn follow(&self, py: Python<'_>) -> PyResult<&'static str> {
        self.read(py, |s| follow_name(&s.inner))
    }

    /// The same chain with joint limits: the largest bend between consecutive links.
    ///
    /// Each link step then keeps the obstacles and the limit together; where clear directions
    /// exist but none within the limit, the step raises :class:`InfeasibleLinkStepError` with
    /// ``.step`` and ``.joint``.
    ///
    /// Parameters
    /// ----------
    /// max_bend : float or sequence of float
    ///     Radians in [0, pi]: one number for every joint, or one per joint between two links
    ///     (``links - 1`` values); an empty list removes the limits.
    ///
    /// Returns
    /// -------
    /// Chain
    ///     A new chain; this one is unchanged.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs, numpy as np
    /// >>> chain = hs.Chain.straight([0, 0], [-1, 0], 2.0, 10).with_max_bend(0.2)
    /// >>> path = [[0.0, 0.05 * k] for k in range(1, 21)]        # a sharp turn
    /// >>> p = hs.simulate(hs.Scene([], dim=2), chain, path).positions[-1]
    /// >>> links = np.diff(p, axis=0)
    /// >>> bends = np.arccos(np.clip(np.sum(links[1:] * links[:-1], axis=1) / 0.04, -1, 1))
    /// >>> bool(bends.max() <= 0.2 + 1e-9), chain.max_bend
    /// (True, [0.2])
    fn with_max_bend(&self, py: Python<'_>, max_bend: &Bound<'_, PyAny>) -> PyResult<Chain> {
        let angles: Vec<f64> =
            if max_bend.cast::<pyo3::types::PyString>().is_err() && max_bend.try_iter().is_ok() {
                input::reals(max_bend, "max_bend")?
            } else {
                vec![input::real(max_bend, "max_bend")?]
            };
        let state = self.snapshot(py)?;
        let inner = dim!(state.inner, c => c
            .with_max_bend(&angles)
            .map(<ChainKind as FromCore<hs::Chain>>::from_core)
            .map_err(|e| core_err(py, &e)))?;
        Ok(Chain::new(inner, state.offset))
    }

    /// The joint limits (radians; empty: none), see ``with_max_bend``.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Chain.straight([0, 0], [-1, 0], 1.0, 4).max_bend
    /// []
    #[getter]
    fn max_bend(&self, py: Python<'_>) -> PyResult<Vec<f64>> {
        self.read(py, |s| dim!(&s.inner, c => c.max_bend()))
    }

    /// The same chain with at most ``max_substeps`` sub-steps per step.
    ///
    /// A step in which a joint would move further than the thinnest obstacle near the body is
    /// thick is made again as 2, 4, 8, ... sub-steps, so that no joint jumps and no link sweeps
    /// across a thin obstacle; ``StepReport.substeps`` says how many were made. A head that
    /// jumps across an obstacle between two clear head positions raises
    /// :class:`HeadInsideObstacleError` naming the step and the jump.
    ///
    /// Parameters
    /// ----------
    /// max_substeps : int
    ///     At least 1 (1 turns splitting off); the default is 1024.
    ///
    /// Returns
    /// -------
    /// Chain
    ///     A new chain; this one is unchanged.
    ///
    /// Examples
    /// --------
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
        let state = self.snapshot(py)?;
        let inner = dim!(state.inner, c => c
            .with_max_substeps(max_substeps)
            .map(<ChainKind as FromCore<hs::Chain>>::from_core)
            .map_err(|e| core_err(py, &e)))?;
        Ok(Chain::new(inner, state.offset))
    }

    /// The bound on sub-steps per step, see ``with_max_substeps``.
    #[getter]
    fn max_substeps(&self, py: Python<'_>) -> PyResult<u32> {
        self.read(py, |s| dim!(&s.inner, c => c.max_substeps()))
    }

    /// For the last step, the number of obstacles touching each link's follower point,
    /// uint8 of shape (links,).
    #[getter]
    fn link_contacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u8>>> {
        self.read(
            py,
            |s| dim!(&s.inner, c => PyArray1::from_slice(py, c.link_contacts())),
        )
    }

    /// One step: moves the head to ``head``, then every link follows the one in front. The GIL is
    /// released while the step is solved (other threads using this chain wait for the step),
    /// and Ctrl-C stops it.
    ///
    /// Parameters
    /// ----------
    /// scene : Scene
    ///     The obstacles.
    /// head : array_like
    ///     Shape (dim,): the head's new position.
    ///
    /// Returns
    /// -------
    /// StepReport
    ///
    /// Raises
    /// ------
    /// HeadInsideObstacleError, InfeasibleLinkStepError, SolverError, InvalidInputError
    ///     When the step cannot be made; the chain is then left as it was.
    /// Interrupted
    ///     On Ctrl-C (the step is undone).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> chain = hs.Chain.straight([0, 0], [-1, 0], 5.0, 30)
    /// >>> chain.step(hs.Scene([], dim=2), [0.05, 0]).iterations
    /// 0
    fn step(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = input::scene)] scene: Bound<'_, Scene>,
        head: &Bound<'_, PyAny>,
    ) -> PyResult<StepReport> {
        let scene = Arc::clone(&scene.get().inner);
        let dim = self.dim(py)?;
        let head = input::vector(head, "head", dim)?;
        let mut signals = Signals::new(py);
        let mut taken = self.state.take(py, "chain")?;
        let offset = taken.offset;
        let state = &mut *taken;
        let result: Result<StepReport, Failure> = py.detach(|| {
            let stop = &mut |done| signals.stop(done);
            dims!((&mut state.inner, &*scene), (c, s) => c
                .step_interruptible(s, &hs::Point::from_slice(&head), stop)
                .map(|r| py_report!(r))
                .map_err(|e| Failure::from(&e).shifted(offset)),
            _ => Err(Failure::invalid(format!("scene: is {}D, the chain is {dim}D", scene.dim()))))
        });
        drop(taken);
        result.map_err(|failure| crate::errors::run_err(py, failure, None, signals.raised))
    }

    /// Checks that no joint lies inside an obstacle of ``scene``.
    ///
    /// Parameters
    /// ----------
    /// scene : Scene
    ///
    /// Raises
    /// ------
    /// InvalidInputError
    ///     With ``joint`` and ``obstacle``, if a joint lies inside an obstacle.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Chain.straight([0, 0], [-1, 0], 1.0, 2).check_clear(hs.Scene([], dim=2))
    fn check_clear(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = input::scene)] scene: Bound<'_, Scene>,
    ) -> PyResult<()> {
        let scene_inner = &*scene.get().inner;
        self.read(py, |s| {
            dims!((&s.inner, scene_inner), (c, sc) => c.check_clear(sc).map_err(|e| core_err(py, &e)),
                _ => Err(invalid(py, format!("scene: is {}D, the chain is {}D", scene_inner.dim(), s.inner.dim()))))
        })?
    }

    /// An independent copy.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 2)
    /// >>> chain.copy().positions.shape
    /// (3, 2)
    fn copy(&self, py: Python<'_>) -> PyResult<Self> {
        let state = self.snapshot(py)?;
        Ok(Self::new(state.inner, state.offset))
    }

    fn __copy__(&self, py: Python<'_>) -> PyResult<Self> {
        self.copy(py)
    }

    #[pyo3(signature = (memo = None))]
    fn __deepcopy__(&self, py: Python<'_>, memo: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let _ = memo;
        self.copy(py)
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let restore = py.import("hypersnake._core")?.getattr("_restore_chain")?;
        let state = self.snapshot(py)?;
        let (points, lengths, dim) = dim!(&state.inner, c => (
            c.positions().iter().flat_map(|p| p.coords.iter().copied()).collect::<Vec<f64>>(),
            c.lengths().to_vec(),
            hs::DIM,
        ));
        let args = (
            array2(py, points, dim),
            flat(py, &lengths),
            dim!(&state.inner, c => py_settings!(c.settings())),
            state.steps_total(),
            follow_name(&state.inner),
            dim!(&state.inner, c => c.max_bend()),
            dim!(&state.inner, c => c.max_substeps()),
        )
            .into_pyobject(py)?
            .into_any();
        PyTuple::new(py, [restore, args])
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        self.read(py, |s| {
            format!(
                "<Chain dim={} links={} steps_taken={} follow={}>",
                s.inner.dim(),
                dim!(&s.inner, c => c.links()),
                s.steps_total(),
                follow_name(&s.inner)
            )
        })
    }
}

/// The Python name of a chain's follow rule.
fn follow_name(chain: &ChainKind) -> &'static str {
    let exact = dim!(chain, c => c.follow() == hs::kinematics::Follow::ExactTractrix);
    FOLLOW_NAMES[usize::from(exact)]
}

/// Rebuilds a chain from its joints, lengths, settings, step count and follow rule (used by
/// pickling): bit for bit, lengths as saved.
#[pyfunction]
#[pyo3(name = "_restore_chain", signature = (points, lengths, settings, steps_taken, follow = String::from("projection"), max_bend = None, max_substeps = 1024),
       text_signature = "(points, lengths, settings, steps_taken, follow='projection', max_bend=None, max_substeps=1024)")]
#[allow(clippy::too_many_arguments)]
pub fn restore_chain(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    lengths: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = input::settings)] settings: Bound<'_, LinkStepSettings>,
    #[pyo3(from_py_with = input::path_steps)] steps_taken: usize,
    #[pyo3(from_py_with = input::follow)] follow: String,
    max_bend: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = input::max_substeps)] max_substeps: u32,
) -> PyResult<Chain> {
    let (values, dim) = input::matrix(points, "points", None, None)?;
    let lengths = input::reals(lengths, "lengths")?;
    let max_bend = match max_bend {
        Some(value) if !value.is_none() => input::reals(value, "max_bend")?,
        _ => Vec::new(),
    };
    let inner = with_follow(py, Chain::rebuild(py, &values, dim, &lengths)?, &follow)?;
    let inner = with_settings(py, inner, Some(&settings))?;
    let inner = dim!(inner, c => c
        .with_max_bend(&max_bend)
        .and_then(|c| c.with_max_substeps(max_substeps))
        .map(<ChainKind as FromCore<hs::Chain>>::from_core)
        .map_err(|e| core_err(py, &e)))?;
    Ok(Chain::new(inner, steps_taken))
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
