//! `FixedBaseChain` (a manipulator whose tail is anchored) and its `ReachReport`.

use std::sync::Arc;

use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::chain::Chain;
use crate::errors::{core_err, invalid, run_err, Failure};
use crate::kinds::{ArmKind, ChainKind, SceneKind};
use crate::output::{array2, flat, flat_points, reduce, restorer};
use crate::scene::Scene;
use crate::settings::{core_settings, py_settings, LinkStepSettings};
use crate::shared::Shared;
use crate::signals::Signals;
use crate::{dim, dims, input};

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
        reduce(
            py.get_type::<ReachReport>().into_any(),
            (
                self.status,
                self.head_error,
                self.passes,
                self.min_clearance,
                self.iterations,
                self.fallbacks,
            ),
        )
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
            InDim(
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
    ) -> PyResult<(Arc<SceneKind>, Vec<f64>)> {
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

/// One reach of the arm towards a target: `$call`, an expression of the core arm `$a`, the core
/// scene `$s`, the target point `$t` and the stop check `$stop` (inside [`dims!`]), run on the
/// arm taken out for it, without the GIL and answering Ctrl-C; a failure's step counts the
/// steps taken before a pickle.
macro_rules! with_arm {
    ($self:ident, $py:ident, $scene:ident, $target:ident, |$a:ident, $s:ident, $t:ident, $stop:ident| $call:expr) => {{
        let (scene, target) = $self.scene_target($py, &$scene, $target)?;
        let mut signals = Signals::new($py);
        let mut taken = $self.state.take($py, "arm")?;
        let offset = taken.offset;
        let arm = &mut taken.inner;
        let result = $py.detach(|| {
            let $stop = &mut |done| signals.stop(done);
            dims!((arm, &*scene), ($a, $s) => {
                let $t = hs::Point::from_slice(&target);
                $call.map_err(|e| Failure::from(&e).shifted(offset))
            },
            _ => unreachable!("dimensions checked above"))
        });
        drop(taken);
        result.map_err(|failure| run_err($py, failure, None, signals.raised))
    }};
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
        // The array is made after the read, as `Chain.positions` does.
        let (values, dim) = self.read(
            py,
            |s| dim!(&s.inner, a => (flat_points(a.positions()), hs::DIM)),
        )?;
        Ok(array2(py, values, dim))
    }

    /// The link lengths from the head, shape (links,).
    #[getter]
    fn lengths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        // Copied out under the lock and made into an array after it (see `Chain.lengths`).
        let lengths = self.read(py, |s| dim!(&s.inner, a => a.lengths().to_vec()))?;
        Ok(flat(py, &lengths))
    }

    /// Where the tail is anchored, shape (dim,).
    #[getter]
    fn base<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let base = self.read(
            py,
            |s| dim!(&s.inner, a => a.base().coords.as_slice().to_vec()),
        )?;
        Ok(flat(py, &base))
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
        with_arm!(self, py, scene, target, |a, s, target, stop| a
            .reach_interruptible(s, &target, stop)
            .map(|r| py_reach_report!(r)))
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
        with_arm!(self, py, scene, target, |a, s, target, stop| a
            .pass_interruptible(s, &target, stop))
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
                            values.extend(flat_points(a.positions()));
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
        let inner = self.read(
            py,
            |s| dim!(&s.inner, a => a.to_chain().map(InDim).map_err(|e| core_err(py, &e))),
        )??;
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
        let args = (
            self.positions(py)?,
            self.lengths(py)?,
            self.settings(py)?,
            self.tolerance(py)?,
            self.max_passes(py)?,
            self.steps_taken(py)?,
            self.max_bend(py)?,
        );
        reduce(restorer(py, "_restore_fixed_base")?, args)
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
    let chain = dim!(Chain::rebuild(py, &values, dim, &lengths)?, c => InDim(
        c.with_settings(core_settings!(s))
            .and_then(|c| c.with_max_bend(&max_bend))
            .map_err(|e| core_err(py, &e))?,
    ));
    Ok(FixedBaseChain::new_arm(
        FixedBaseChain::make(py, &chain, tolerance, max_passes)?,
        steps_taken,
    ))
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<ReachReport>()?;
    module.add_class::<FixedBaseChain>()?;
    module.add_function(wrap_pyfunction!(restore_fixed_base, module)?)?;
    Ok(())
}
