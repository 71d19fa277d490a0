//! Beyond the paper: the exact tractrix end point, joint angles and the fixed-base arm.

use std::sync::Arc;

use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors::{invalid, run_err, Failure};
use crate::objects::{
    array2, core_err, core_settings, flat, py_settings, rotation3, Chain, ChainKind, FromCore,
    LinkStepSettings, Scene,
};
use crate::shared::Shared;
use crate::signals::Signals;
use crate::{dim, dims, input, Dim};

fn points<P: AsRef<[f64]>>(points: impl Iterator<Item = P>) -> Vec<f64> {
    points.flat_map(|p| p.as_ref().to_vec()).collect()
}

fn joints_2d(values: &[f64]) -> Vec<hypersnake2d::Point> {
    values
        .chunks_exact(2)
        .map(hypersnake2d::Point::from_slice)
        .collect()
}

fn joints_3d(values: &[f64]) -> Vec<hypersnake3d::Point> {
    values
        .chunks_exact(3)
        .map(hypersnake3d::Point::from_slice)
        .collect()
}

/// A one-dimensional real array of any length.
fn array_1d(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let array = input::float_array(value, name, "an array of shape (n,)")?;
    if array.ndim() != 1 {
        return Err(invalid(
            value.py(),
            format!("{name}: expected shape (n,), got shape {:?}", array.shape()),
        ));
    }
    Ok(array.readonly().as_array().iter().copied().collect())
}

// ---------------------------------------------------------------------------------------
// Exact tractrix

/// Where a follower ends when its anchor moves in a straight line: the end point of the
/// analytic tractrix, ``tan(theta_1/2) = tan(theta_0/2) exp(-s/l)`` with ``theta`` the angle
/// between the motion and the link (the step of ``follow="exact_tractrix"`` in free space).
///
/// Parameters
/// ----------
/// anchor_from, anchor_to : array_like
///     Shape (2,) or (3,) each: the anchor's start and end.
/// follower : array_like
///     The follower's start; the link length is ``|follower - anchor_from|``.
///
/// Returns
/// -------
/// numpy.ndarray
///     float64, shape (dim,).
///
/// Examples
/// --------
/// >>> import hypersnake as hs, numpy as np
/// >>> end = hs.tractrix_end([0, 0], [2, 0], [0, 1])
/// >>> bool(np.allclose(end, [2 - np.tanh(2), 1 / np.cosh(2)], atol=1e-12))
/// True
#[pyfunction]
fn tractrix_end<'py>(
    anchor_from: &Bound<'py, PyAny>,
    anchor_to: &Bound<'py, PyAny>,
    follower: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let py = anchor_from.py();
    let a0 = input::any_point(anchor_from, "anchor_from")?;
    let a1 = input::vector(anchor_to, "anchor_to", a0.len())?;
    let q = input::vector(follower, "follower", a0.len())?;
    let end: Vec<f64> = if a0.len() == 2 {
        use hypersnake2d as hs;
        hs::kinematics::tractrix_end(
            &hs::Point::from_slice(&a0),
            &hs::Point::from_slice(&a1),
            &hs::Point::from_slice(&q),
        )
        .map_err(|e| core_err(py, &e))?
        .coords
        .as_slice()
        .to_vec()
    } else {
        use hypersnake3d as hs;
        hs::kinematics::tractrix_end(
            &hs::Point::from_slice(&a0),
            &hs::Point::from_slice(&a1),
            &hs::Point::from_slice(&q),
        )
        .map_err(|e| core_err(py, &e))?
        .coords
        .as_slice()
        .to_vec()
    };
    Ok(flat(py, &end))
}

// ---------------------------------------------------------------------------------------
// Joint angles

type AnglesKind = Dim<hypersnake2d::kinematics::JointAngles, hypersnake3d::kinematics::JointAngles>;

/// A 2D base frame: an angle in radians (``None``: 0).
fn base_2d(base: Option<&Bound<'_, PyAny>>) -> PyResult<hypersnake2d::Rotation> {
    let Some(base) = base else {
        return Ok(hypersnake2d::Rotation::identity());
    };
    let angle = input::real(base, "base")?;
    if !angle.is_finite() {
        return Err(invalid(
            base.py(),
            format!("base: is {angle}, expected a finite angle"),
        ));
    }
    Ok(hypersnake2d::Rotation::new(angle))
}

/// A 3D base frame: a quaternion ``[w, x, y, z]`` or a rotation matrix (``None``: identity).
fn base_3d(base: Option<&Bound<'_, PyAny>>) -> PyResult<hypersnake3d::Rotation> {
    match base {
        None => Ok(hypersnake3d::Rotation::identity()),
        Some(base) => rotation3(base, "base"),
    }
}

/// A chain as joint angles: the head position, a base frame, the link lengths and the angles of
/// each link relative to the frame in front of it.
///
/// Link ``i`` points from joint ``i - 1`` to joint ``i``; its frame has that direction as first
/// axis, and the base frame stands in front of link 1.
///
/// - 2D: one angle per link, in (-pi, pi]: ``angles[0]`` is link 1's heading relative to the
///   base angle (with ``base=None``, its absolute heading), ``angles[i]`` the angle of link
///   ``i + 1`` relative to link ``i``, counter-clockwise positive.
/// - 3D: two angles per link, ``angles[i] = [bend, plane]``: in the frame in front, the link
///   direction is ``(cos bend, sin bend cos plane, sin bend sin plane)``, bend in [0, pi],
///   plane in (-pi, pi]; frames are carried by the minimal rotation between consecutive links
///   (parallel transport, no twist).
///
/// :meth:`positions` is the forward kinematics; the round trip holds to rounding (1e-12).
///
/// Parameters
/// ----------
/// head : array_like
///     Shape (2,) or (3,): joint 0; its length sets the dimension.
/// lengths : array_like
///     Shape (n,): the link lengths, positive.
/// angles : array_like
///     Shape (n,) in 2D, (n, 2) in 3D.
/// base : float or array_like, optional
///     2D: an angle in radians; 3D: a quaternion ``[w, x, y, z]`` or a rotation matrix
///     (``None``: no rotation).
///
/// Examples
/// --------
/// >>> import hypersnake as hs, numpy as np
/// >>> ja = hs.JointAngles.from_positions([[0, 0], [1, 0], [1, 1]])
/// >>> np.round(ja.angles, 12).tolist()
/// [0.0, 1.570796326795]
/// >>> bool(np.allclose(ja.positions(), [[0, 0], [1, 0], [1, 1]], atol=1e-15))
/// True
#[pyclass(frozen, module = "hypersnake._core")]
pub struct JointAngles {
    inner: AnglesKind,
}

#[pymethods]
impl JointAngles {
    /// From the head position (its shape gives the dimension), the link lengths (n,), the
    /// angles ((n,) in 2D, (n, 2) in 3D) and the base frame.
    #[new]
    #[pyo3(signature = (head, lengths, angles, base = None))]
    fn new(
        head: &Bound<'_, PyAny>,
        lengths: &Bound<'_, PyAny>,
        angles: &Bound<'_, PyAny>,
        base: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let py = head.py();
        let head = input::any_point(head, "head")?;
        let lengths = array_1d(lengths, "lengths")?;
        let inner = if head.len() == 2 {
            use hypersnake2d as hs;
            let angles = array_1d(angles, "angles")?;
            AnglesKind::D2(
                hs::kinematics::JointAngles::new(
                    hs::Point::from_slice(&head),
                    base_2d(base)?,
                    lengths,
                    angles,
                )
                .map_err(|e| core_err(py, &e))?,
            )
        } else {
            use hypersnake3d as hs;
            let (angles, _) = input::matrix(angles, "angles", Some(lengths.len()), Some(2))?;
            AnglesKind::D3(
                hs::kinematics::JointAngles::new(
                    hs::Point::from_slice(&head),
                    base_3d(base)?,
                    lengths,
                    angles,
                )
                .map_err(|e| core_err(py, &e))?,
            )
        };
        Ok(Self { inner })
    }

    /// The joint angles of a chain's joints.
    ///
    /// Parameters
    /// ----------
    /// points : array_like
    ///     Shape (n + 1, 2) or (n + 1, 3), head first; the lengths are the joints' distances,
    ///     which must be positive.
    /// base : float or array_like, optional
    ///     The base frame, as for the constructor.
    ///
    /// Returns
    /// -------
    /// JointAngles
    #[staticmethod]
    #[pyo3(signature = (points, base = None))]
    fn from_positions(
        points: &Bound<'_, PyAny>,
        base: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let py = points.py();
        let (values, dim) = input::matrix(points, "points", None, None)?;
        let inner = if dim == 2 {
            AnglesKind::D2(
                hypersnake2d::kinematics::JointAngles::from_positions(
                    &joints_2d(&values),
                    &base_2d(base)?,
                )
                .map_err(|e| core_err(py, &e))?,
            )
        } else {
            AnglesKind::D3(
                hypersnake3d::kinematics::JointAngles::from_positions(
                    &joints_3d(&values),
                    &base_3d(base)?,
                )
                .map_err(|e| core_err(py, &e))?,
            )
        };
        Ok(Self { inner })
    }

    /// The joint angles of ``chain``, keeping its exact link lengths.
    ///
    /// Parameters
    /// ----------
    /// chain : Chain
    /// base : float or array_like, optional
    ///     The base frame, as for the constructor.
    ///
    /// Returns
    /// -------
    /// JointAngles
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.JointAngles.from_chain(hs.Chain.straight([0, 0, 0], [0, 0, -1], 2.0, 2)).angles.shape
    /// (2, 2)
    #[staticmethod]
    #[pyo3(signature = (chain, base = None))]
    fn from_chain(chain: &Bound<'_, Chain>, base: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let py = chain.py();
        let chain = chain.get().snapshot(py)?;
        let inner = match &chain.inner {
            Dim::D2(c) => AnglesKind::D2(
                hypersnake2d::kinematics::JointAngles::from_chain(c, &base_2d(base)?)
                    .map_err(|e| core_err(py, &e))?,
            ),
            Dim::D3(c) => AnglesKind::D3(
                hypersnake3d::kinematics::JointAngles::from_chain(c, &base_3d(base)?)
                    .map_err(|e| core_err(py, &e))?,
            ),
        };
        Ok(Self { inner })
    }

    /// 2 or 3.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// The number of links.
    #[getter]
    fn links(&self) -> usize {
        dim!(&self.inner, a => a.lengths().len())
    }

    /// The head position, shape (dim,).
    #[getter]
    fn head<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        dim!(&self.inner, a => flat(py, a.head().coords.as_slice()))
    }

    /// The base frame: an angle (2D) or a quaternion ``[w, x, y, z]`` (3D).
    #[getter]
    fn base<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(match &self.inner {
            Dim::D2(a) => a.base().angle().into_pyobject(py)?.into_any(),
            Dim::D3(a) => {
                let q = a.base().coords;
                flat(py, &[q[3], q[0], q[1], q[2]]).into_any()
            }
        })
    }

    /// The link lengths from the head, shape (n,).
    #[getter]
    fn lengths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        dim!(&self.inner, a => flat(py, a.lengths()))
    }

    /// The angles: shape (n,) in 2D, (n, 2) ``[bend, plane]`` rows in 3D.
    #[getter]
    fn angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        match &self.inner {
            Dim::D2(a) => flat(py, a.angles()).into_any(),
            Dim::D3(a) => array2(py, a.angles().to_vec(), 2).into_any(),
        }
    }

    /// Forward kinematics: the joints, head first, shape (n + 1, dim).
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let (values, dim) = dim!(&self.inner, a => (
            points(a.positions().iter().map(|p| p.coords.as_slice().to_vec())),
            hs::DIM,
        ));
        array2(py, values, dim)
    }

    /// The link frames as rotation matrices, shape (n, dim, dim): the first column of
    /// ``frames()[i]`` is link ``i + 1``'s direction.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.JointAngles([0, 0], [1.0], [0.0]).frames().tolist()
    /// [[[1.0, -0.0], [0.0, 1.0]]]
    fn frames<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let (values, n, dim) = dim!(&self.inner, a => {
            let frames = a.frames();
            let values: Vec<f64> = frames
                .iter()
                .flat_map(|f| {
                    let m = f.to_rotation_matrix().into_inner();
                    (0..hs::DIM).flat_map(move |r| (0..hs::DIM).map(move |c| m[(r, c)])).collect::<Vec<f64>>()
                })
                .collect();
            (values, frames.len(), hs::DIM)
        });
        let array = Array3::from_shape_vec((n, dim, dim), values)
            .map_err(|e| invalid(py, format!("frames: {e}")))?;
        Ok(array.into_pyarray(py))
    }

    /// The chain with these joints and exactly these lengths.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.JointAngles([0, 0], [1.0, 2.0], [0.0, 0.0]).to_chain().positions[-1].tolist()
    /// [3.0, 0.0]
    #[pyo3(signature = (settings = None))]
    fn to_chain(
        &self,
        py: Python<'_>,
        settings: Option<&Bound<'_, LinkStepSettings>>,
    ) -> PyResult<Chain> {
        let inner = dim!(&self.inner, a => {
            let mut chain = a.to_chain().map_err(|e| core_err(py, &e))?;
            if let Some(settings) = settings {
                let s = *settings.get();
                chain = chain.with_settings(core_settings!(s)).map_err(|e| core_err(py, &e))?;
            }
            <ChainKind as FromCore<hs::Chain>>::from_core(chain)
        });
        Ok(Chain::new(inner, 0))
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        if let Dim::D2(a) = &self.inner {
            // The base angle, turned back into a rotation, may be an ulp off the one stored:
            // the rotation itself, for a copy bit for bit.
            let restore = py
                .import("hypersnake._core")?
                .getattr("_restore_joint_angles_2d")?;
            let base = a.base();
            let args = (
                self.head(py),
                self.lengths(py),
                self.angles(py),
                (base.re, base.im),
            )
                .into_pyobject(py)?
                .into_any();
            return PyTuple::new(py, [restore, args]);
        }
        let class = py.get_type::<JointAngles>().into_any();
        let args = (
            self.head(py),
            self.lengths(py),
            self.angles(py),
            self.base(py)?,
        )
            .into_pyobject(py)?
            .into_any();
        PyTuple::new(py, [class, args])
    }

    fn __repr__(&self) -> String {
        format!(
            "<JointAngles dim={} links={}>",
            self.inner.dim(),
            self.links()
        )
    }
}

// ---------------------------------------------------------------------------------------
// Fixed base

type ArmKind =
    Dim<hypersnake2d::kinematics::FixedBaseChain, hypersnake3d::kinematics::FixedBaseChain>;

const STATUS_NAMES: [&str; 3] = ["reached", "out_of_reach", "not_converged"];

/// What one reach of a :class:`FixedBaseChain` did.
///
/// - ``status``: ``"reached"`` (the head is within the tolerance), ``"out_of_reach"`` (the
///   target is further from the base than the total length; the arm ends stretched towards
///   it) or ``"not_converged"`` (within the length, but the passes stalled or ran out:
///   obstacles in the way, or a target at the edge of the workspace);
/// - ``head_error``: the head's distance from the target after the last pass;
/// - ``passes``: forward-and-backward passes made;
/// - ``min_clearance``: the smallest ``g - 1`` of any joint near an obstacle after the last
///   pass (inf if none);
/// - ``iterations``, ``fallbacks``: link-step solver work over all passes.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> hs.ReachReport("reached", 0.0, 3).reached
/// True
#[pyclass(frozen, eq, module = "hypersnake._core")]
#[derive(Clone, Debug, PartialEq)]
pub struct ReachReport {
    /// ``"reached"``, ``"out_of_reach"`` or ``"not_converged"``.
    #[pyo3(get)]
    pub status: &'static str,
    /// The head's distance from the target.
    #[pyo3(get)]
    pub head_error: f64,
    /// Passes made.
    #[pyo3(get)]
    pub passes: u32,
    /// The smallest joint clearance ``g - 1`` after the last pass.
    #[pyo3(get)]
    pub min_clearance: f64,
    /// Link-step solver iterations over all passes.
    #[pyo3(get)]
    pub iterations: u32,
    /// Link steps solved by the clarabel fallback.
    #[pyo3(get)]
    pub fallbacks: u32,
}

macro_rules! py_reach_report {
    ($r:expr) => {
        ReachReport {
            status: STATUS_NAMES[match $r.status {
                hs::kinematics::ReachStatus::Reached => 0,
                hs::kinematics::ReachStatus::OutOfReach => 1,
                hs::kinematics::ReachStatus::NotConverged => 2,
            }],
            head_error: $r.head_error,
            passes: $r.passes,
            min_clearance: $r.min_clearance,
            iterations: $r.iterations,
            fallbacks: $r.fallbacks,
        }
    };
}

#[pymethods]
impl ReachReport {
    #[new]
    #[pyo3(signature = (status, head_error, passes, min_clearance = f64::INFINITY, iterations = 0, fallbacks = 0))]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = input::status)] status: String,
        #[pyo3(from_py_with = input::head_error)] head_error: f64,
        #[pyo3(from_py_with = input::passes)] passes: u32,
        #[pyo3(from_py_with = input::min_clearance)] min_clearance: f64,
        #[pyo3(from_py_with = input::iterations)] iterations: u32,
        #[pyo3(from_py_with = input::fallbacks)] fallbacks: u32,
    ) -> PyResult<Self> {
        let Some(status) = STATUS_NAMES.iter().find(|name| **name == status.as_str()) else {
            return Err(invalid(
                py,
                format!("status: is {status:?}, expected one of {STATUS_NAMES:?}"),
            ));
        };
        Ok(Self {
            status,
            head_error,
            passes,
            min_clearance,
            iterations,
            fallbacks,
        })
    }

    /// Whether the head got within the tolerance.
    #[getter]
    fn reached(&self) -> bool {
        self.status == STATUS_NAMES[0]
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let class = py.get_type::<ReachReport>().into_any();
        let args = (
            self.status,
            self.head_error,
            self.passes,
            self.min_clearance,
            self.iterations,
            self.fallbacks,
        )
            .into_pyobject(py)?
            .into_any();
        PyTuple::new(py, [class, args])
    }

    fn __repr__(&self) -> String {
        format!(
            "ReachReport(status={:?}, head_error={:e}, passes={}, min_clearance={}, iterations={}, fallbacks={})",
            self.status, self.head_error, self.passes, self.min_clearance, self.iterations, self.fallbacks
        )
    }
}

/// A chain whose tail joint is anchored at a base (a manipulator): the head reaches for targets
/// by forward and backward passes, as FABRIK does, each link solved by the link step so that
/// obstacles hold in both passes.
///
/// A pass puts the head on the target and lets every link follow from the head (the tail leaves
/// the base), then puts the tail back on the base and lets every link follow from the tail.
/// After every pass the tail is on the base, the lengths are exact and every joint is clear.
/// :meth:`reach` repeats passes until the head is within ``tolerance`` of the target, the passes
/// stall, or ``max_passes`` are spent, and says which in its :class:`ReachReport`.
///
/// Parameters
/// ----------
/// chain : Chain
///     Its joints, lengths, settings and joint limits; the base is its tail.
/// tolerance : float
///     Distance from the target at which the head counts as there.
/// max_passes : int
///     Passes allowed per target.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> arm = hs.FixedBaseChain(hs.Chain.straight([3, 0], [-1, 0], 3.0, 3))
/// >>> report = arm.reach(hs.Scene([], dim=2), [1.0, 2.0])
/// >>> report.status, bool(report.head_error <= 1e-9), arm.positions[-1].tolist()
/// ('reached', True, [0.0, 0.0])
/// >>> arm.reach(hs.Scene([], dim=2), [5.0, 0.0]).status
/// 'out_of_reach'
#[pyclass(frozen, module = "hypersnake._core")]
pub struct FixedBaseChain {
    /// Shared by the Python threads that use the arm (see `shared.rs`).
    state: Shared<ArmState>,
}

#[derive(Clone)]
struct ArmState {
    inner: ArmKind,
    /// Targets reached for before this object was restored from a pickle.
    offset: usize,
}

impl ArmState {
    fn steps_total(&self) -> usize {
        self.offset
            .saturating_add(dim!(&self.inner, a => a.steps_taken()))
    }
}

impl FixedBaseChain {
    fn new_arm(inner: ArmKind, offset: usize) -> Self {
        Self {
            state: Shared::new(ArmState { inner, offset }),
        }
    }

    fn read<R>(&self, py: Python<'_>, read: impl FnOnce(&ArmState) -> R) -> PyResult<R> {
        self.state.read(py, "arm", read)
    }

    fn make(
        py: Python<'_>,
        chain: &ChainKind,
        tolerance: f64,
        max_passes: u32,
    ) -> PyResult<ArmKind> {
        Ok(dim!(chain, c => {
            let settings = hs::kinematics::ReachSettings { tolerance, max_passes };
            ArmKind::from(
                hs::kinematics::FixedBaseChain::new(c)
                    .and_then(|arm| arm.with_reach_settings(settings))
                    .map_err(|e| core_err(py, &e))?,
            )
        }))
    }

    fn scene_target(
        &self,
        py: Python<'_>,
        scene: &Bound<'_, Scene>,
        target: &Bound<'_, PyAny>,
    ) -> PyResult<(Arc<crate::objects::SceneKind>, Vec<f64>)> {
        let scene = Arc::clone(&scene.get().inner);
        let dim = self.dim(py)?;
        if scene.dim() != dim {
            return Err(invalid(
                py,
                format!("scene: is {}D, the arm is {dim}D", scene.dim()),
            ));
        }
        Ok((scene, input::vector(target, "target", dim)?))
    }
}

impl From<hypersnake2d::kinematics::FixedBaseChain> for ArmKind {
    fn from(value: hypersnake2d::kinematics::FixedBaseChain) -> Self {
        Dim::D2(value)
    }
}

impl From<hypersnake3d::kinematics::FixedBaseChain> for ArmKind {
    fn from(value: hypersnake3d::kinematics::FixedBaseChain) -> Self {
        Dim::D3(value)
    }
}

#[pymethods]
impl FixedBaseChain {
    #[new]
    #[pyo3(signature = (chain, tolerance = 1e-9, max_passes = 1000))]
    fn new(
        #[pyo3(from_py_with = input::chain)] chain: Bound<'_, Chain>,
        #[pyo3(from_py_with = input::tolerance)] tolerance: f64,
        #[pyo3(from_py_with = input::max_passes)] max_passes: u32,
    ) -> PyResult<Self> {
        let py = chain.py();
        let state = chain.get().snapshot(py)?;
        let inner = Self::make(py, &state.inner, tolerance, max_passes)?;
        Ok(Self::new_arm(inner, 0))
    }

    /// 2 or 3.
    #[getter]
    fn dim(&self, py: Python<'_>) -> PyResult<usize> {
        self.read(py, |s| s.inner.dim())
    }

    /// The number of links.
    #[getter]
    fn links(&self, py: Python<'_>) -> PyResult<usize> {
        self.read(py, |s| dim!(&s.inner, a => a.lengths().len()))
    }

    /// The joints, head first (the last is the base): shape (links + 1, dim).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (values, dim) = self.read(py, |s| {
            dim!(&s.inner, a => (
                points(a.positions().iter().map(|p| p.coords.as_slice().to_vec())),
                hs::DIM,
            ))
        })?;
        Ok(array2(py, values, dim))
    }

    /// The link lengths from the head, shape (links,).
    #[getter]
    fn lengths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.read(py, |s| dim!(&s.inner, a => flat(py, a.lengths())))
    }

    /// Where the tail is anchored, shape (dim,).
    #[getter]
    fn base<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.read(
            py,
            |s| dim!(&s.inner, a => flat(py, a.base().coords.as_slice())),
        )
    }

    /// The sum of the link lengths: the radius of the workspace.
    #[getter]
    fn total_length(&self, py: Python<'_>) -> PyResult<f64> {
        self.read(py, |s| dim!(&s.inner, a => a.total_length()))
    }

    /// Distance from the target at which the head counts as there.
    #[getter]
    fn tolerance(&self, py: Python<'_>) -> PyResult<f64> {
        self.read(py, |s| dim!(&s.inner, a => a.reach_settings().tolerance))
    }

    /// Passes allowed per target.
    #[getter]
    fn max_passes(&self, py: Python<'_>) -> PyResult<u32> {
        self.read(py, |s| dim!(&s.inner, a => a.reach_settings().max_passes))
    }

    /// The joint limits (radians) of the chain the arm was made from, as given to
    /// :meth:`Chain.with_max_bend` (empty: none).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.FixedBaseChain(hs.Chain.straight([0, 4], [0, -1], 4.0, 8).with_max_bend(0.2)).max_bend
    /// [0.2]
    #[getter]
    fn max_bend(&self, py: Python<'_>) -> PyResult<Vec<f64>> {
        self.read(py, |s| dim!(&s.inner, a => a.max_bend().to_vec()))
    }

    /// The link-step settings in force.
    #[getter]
    fn settings(&self, py: Python<'_>) -> PyResult<LinkStepSettings> {
        self.read(py, |s| dim!(&s.inner, a => py_settings!(a.settings())))
    }

    /// Targets reached for since the arm was made.
    #[getter]
    fn steps_taken(&self, py: Python<'_>) -> PyResult<usize> {
        self.read(py, ArmState::steps_total)
    }

    /// Passes towards ``target`` until the head is there, the passes stall or the budget runs out.
    /// The GIL is released meanwhile (other threads using the arm wait), and Ctrl-C stops it.
    ///
    /// Parameters
    /// ----------
    /// scene : Scene
    /// target : array_like
    ///     Shape (dim,).
    ///
    /// Returns
    /// -------
    /// ReachReport
    ///
    /// Raises
    /// ------
    /// HeadInsideObstacleError
    ///     For a target inside an obstacle (the arm is left as it was).
    /// InvalidInputError
    ///     For a bad target or a base inside an obstacle.
    /// InfeasibleLinkStepError, SolverError
    ///     From the link steps.
    /// Interrupted
    ///     On Ctrl-C (the arm is left as it was).
    fn reach(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = input::scene)] scene: Bound<'_, Scene>,
        target: &Bound<'_, PyAny>,
    ) -> PyResult<ReachReport> {
        let (scene, target) = self.scene_target(py, &scene, target)?;
        let mut signals = Signals::new(py);
        let mut taken = self.state.take(py, "arm")?;
        let offset = taken.offset;
        let arm = &mut taken.inner;
        let result: Result<ReachReport, Failure> = py.detach(|| {
            let stop = &mut |done| signals.stop(done);
            dims!((arm, &*scene), (a, s) => a
                .reach_interruptible(s, &hs::Point::from_slice(&target), stop)
                .map(|r| py_reach_report!(r))
                .map_err(|e| Failure::from(&e).shifted(offset)),
            _ => unreachable!("dimensions checked above"))
        });
        drop(taken);
        result.map_err(|failure| run_err(py, failure, None, signals.raised))
    }

    /// One pass (a forward and a backward sweep) towards ``target``.
    ///
    /// Parameters
    /// ----------
    /// scene : Scene
    /// target : array_like
    ///     Shape (dim,).
    ///
    /// Returns
    /// -------
    /// float
    ///     The head's distance from the target afterwards.
    ///
    /// Raises
    /// ------
    /// HeadInsideObstacleError, InvalidInputError, InfeasibleLinkStepError, SolverError
    ///     As for :meth:`reach`.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> arm = hs.FixedBaseChain(hs.Chain.straight([2, 0], [-1, 0], 2.0, 2))
    /// >>> first = arm.reach_pass(hs.Scene([], dim=2), [0.0, 1.5])
    /// >>> bool(arm.reach_pass(hs.Scene([], dim=2), [0.0, 1.5]) < first)
    /// True
    fn reach_pass(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = input::scene)] scene: Bound<'_, Scene>,
        target: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        let (scene, target) = self.scene_target(py, &scene, target)?;
        let mut signals = Signals::new(py);
        let mut taken = self.state.take(py, "arm")?;
        let offset = taken.offset;
        let arm = &mut taken.inner;
        let result: Result<f64, Failure> = py.detach(|| {
            let stop = &mut |done| signals.stop(done);
            dims!((arm, &*scene), (a, s) => a
                .pass_interruptible(s, &hs::Point::from_slice(&target), stop)
                .map_err(|e| Failure::from(&e).shifted(offset)),
            _ => unreachable!("dimensions checked above"))
        });
        drop(taken);
        result.map_err(|failure| run_err(py, failure, None, signals.raised))
    }

    /// Reaches for each target in turn. Stops at the first error (raised, the arm left after the
    /// last target completed; an :class:`Interrupted` carries the ``(positions, reports)`` of the
    /// targets completed in ``partial``).
    ///
    /// Parameters
    /// ----------
    /// scene : Scene
    /// targets : array_like
    ///     Shape (k, dim).
    ///
    /// Returns
    /// -------
    /// positions : numpy.ndarray
    ///     float64, shape (k, links + 1, dim): the joints after each target.
    /// reports : list of ReachReport
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> arm = hs.FixedBaseChain(hs.Chain.straight([0, 2], [0, -1], 2.0, 4))
    /// >>> positions, reports = arm.reach_path(hs.Scene([], dim=2), [[1, 1], [1.5, 0.5]])
    /// >>> positions.shape, [r.status for r in reports]
    /// ((2, 5, 2), ['reached', 'reached'])
    fn reach_path<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = input::scene)] scene: Bound<'py, Scene>,
        targets: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray3<f64>>, Vec<ReachReport>)> {
        let dim = self.dim(py)?;
        let scene = Arc::clone(&scene.get().inner);
        if scene.dim() != dim {
            return Err(invalid(
                py,
                format!("scene: is {}D, the arm is {dim}D", scene.dim()),
            ));
        }
        let (targets, _) = input::matrix(targets, "targets", None, Some(dim))?;
        let joints = self.links(py)? + 1;
        let mut signals = Signals::new(py);
        let mut taken = self.state.take(py, "arm")?;
        let offset = taken.offset;
        let arm = &mut taken.inner;
        let (values, reports, failure) = py.detach(|| {
            let stop = &mut |done| signals.stop(done);
            dims!((arm, &*scene), (a, s) => {
                let mut values = Vec::new();
                let mut reports = Vec::new();
                let mut failure = None;
                for target in targets.chunks_exact(hs::DIM) {
                    match a.reach_interruptible(s, &hs::Point::from_slice(target), stop) {
                        Ok(report) => {
                            reports.push(py_reach_report!(report));
                            values.extend(a.positions().iter().flat_map(|p| p.coords.iter().copied()));
                        }
                        Err(e) => {
                            failure = Some(Failure::from(&e).shifted(offset));
                            break;
                        }
                    }
                }
                (values, reports, failure)
            },
            _ => unreachable!("dimensions checked above"))
        });
        drop(taken);
        let array = Array3::from_shape_vec((reports.len(), joints, dim), values)
            .map_err(|e| invalid(py, format!("positions: {e}")))?
            .into_pyarray(py);
        match failure {
            None => Ok((array, reports)),
            Some(failure) => {
                let partial = (array, reports).into_pyobject(py)?.into_any().unbind();
                let partial = (failure.kind == crate::errors::Kind::Interrupted).then_some(partial);
                Err(run_err(py, failure, partial, signals.raised))
            }
        }
    }

    /// The arm as a free :class:`Chain` (same joints, lengths, settings and joint limits).
    fn to_chain(&self, py: Python<'_>) -> PyResult<Chain> {
        let inner = self.read(py, |s| {
            dim!(&s.inner, a => a.to_chain().map(<ChainKind as FromCore<hs::Chain>>::from_core).map_err(|e| core_err(py, &e)))
        })??;
        Ok(Chain::new(inner, 0))
    }

    /// An independent copy.
    fn copy(&self, py: Python<'_>) -> PyResult<Self> {
        let state = self.read(py, ArmState::clone)?;
        Ok(Self::new_arm(state.inner, state.offset))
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
        let restore = py
            .import("hypersnake._core")?
            .getattr("_restore_fixed_base")?;
        let args = (
            self.positions(py)?,
            self.lengths(py)?,
            self.settings(py)?,
            self.tolerance(py)?,
            self.max_passes(py)?,
            self.steps_taken(py)?,
            self.max_bend(py)?,
        )
            .into_pyobject(py)?
            .into_any();
        PyTuple::new(py, [restore, args])
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        self.read(py, |s| {
            format!(
                "<FixedBaseChain dim={} links={} steps_taken={}>",
                s.inner.dim(),
                dim!(&s.inner, a => a.lengths().len()),
                s.steps_total()
            )
        })
    }
}

/// Rebuilds an arm from its joints, lengths, settings, reach settings, step count and joint
/// limits (used by pickling).
#[pyfunction]
#[pyo3(name = "_restore_fixed_base", signature = (points, lengths, settings, tolerance, max_passes, steps_taken, max_bend = None))]
#[allow(clippy::too_many_arguments)]
fn restore_fixed_base(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    lengths: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = input::settings)] settings: Bound<'_, LinkStepSettings>,
    #[pyo3(from_py_with = input::tolerance)] tolerance: f64,
    #[pyo3(from_py_with = input::max_passes)] max_passes: u32,
    #[pyo3(from_py_with = input::path_steps)] steps_taken: usize,
    max_bend: Option<&Bound<'_, PyAny>>,
) -> PyResult<FixedBaseChain> {
    let (values, dim) = input::matrix(points, "points", None, None)?;
    let lengths = input::reals(lengths, "lengths")?;
    let max_bend = match max_bend {
        Some(value) if !value.is_none() => input::reals(value, "max_bend")?,
        _ => Vec::new(),
    };
    let s = *settings.get();
    let chain = dim!(Chain::rebuild(py, &values, dim, &lengths)?, c => ChainKind::from_core(
        c.with_settings(core_settings!(s))
            .and_then(|c| c.with_max_bend(&max_bend))
            .map_err(|e| core_err(py, &e))?,
    ));
    Ok(FixedBaseChain::new_arm(
        FixedBaseChain::make(py, &chain, tolerance, max_passes)?,
        steps_taken,
    ))
}

/// Rebuilds 2D joint angles with the base rotation `(cos, sin)` as stored (used by pickling).
#[pyfunction]
#[pyo3(name = "_restore_joint_angles_2d")]
fn restore_joint_angles_2d(
    head: &Bound<'_, PyAny>,
    lengths: &Bound<'_, PyAny>,
    angles: &Bound<'_, PyAny>,
    base: (f64, f64),
) -> PyResult<JointAngles> {
    use hypersnake2d as hs;
    let py = head.py();
    let (re, im) = base;
    if (re * re + im * im - 1.0).abs() > 1e-12 || re.is_nan() || im.is_nan() {
        return Err(invalid(
            py,
            format!("base: expected a unit complex number (cos, sin), got ({re}, {im})"),
        ));
    }
    let head = input::vector(head, "head", 2)?;
    let inner = hs::kinematics::JointAngles::new(
        hs::Point::from_slice(&head),
        hs::Rotation::new_unchecked(nalgebra::Complex::new(re, im)),
        array_1d(lengths, "lengths")?,
        array_1d(angles, "angles")?,
    )
    .map_err(|e| core_err(py, &e))?;
    Ok(JointAngles {
        inner: AnglesKind::D2(inner),
    })
}

pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<JointAngles>()?;
    module.add_class::<ReachReport>()?;
    module.add_class::<FixedBaseChain>()?;
    module.add_function(wrap_pyfunction!(tractrix_end, module)?)?;
    module.add_function(wrap_pyfunction!(restore_fixed_base, module)?)?;
    module.add_function(wrap_pyfunction!(restore_joint_angles_2d, module)?)?;
    Ok(())
}
