//! `Chain`: a body of rigid links, stepped by the link step; its pickle restorer.

use std::sync::Arc;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors::{core_err, invalid, to_py_err, Failure};
use crate::kinds::ChainKind;
use crate::output::{array2, flat, flat_points, points_array, reduce, restorer};
use crate::report::{py_report, StepReport};
use crate::scene::Scene;
use crate::settings::{core_settings, py_settings, LinkStepSettings};
use crate::shared::Shared;
use crate::signals::Signals;
use crate::{by_dim, dim, dims, input};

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

pub(crate) fn with_settings(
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
        .map(InDim)
        .map_err(|e| core_err(py, &e)))
}

/// The follow rules by their Python names.
pub(crate) const FOLLOW_NAMES: [&str; 2] = ["projection", "exact_tractrix"];

/// The chain moving its followers by the rule named `follow` (see `FOLLOW_NAMES`).
pub(crate) fn with_follow(py: Python<'_>, chain: ChainKind, follow: &str) -> PyResult<ChainKind> {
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
    Ok(dim!(chain, c => InDim(c.with_follow(if exact {
        hs::kinematics::Follow::ExactTractrix
    } else {
        hs::kinematics::Follow::Projection
    }))))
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
        by_dim!(dim => hs::Chain::from_points_and_lengths(input::points(points), lengths.to_vec())
            .map(InDim)
            .map_err(|e| core_err(py, &e)))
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
        let chain: ChainKind = by_dim!(head.len() => InDim(
            hs::Chain::straight(
                hs::Point::from_slice(&head),
                hs::Vector::from_column_slice(&direction),
                length,
                links,
            )
            .map_err(|e| core_err(py, &e))?,
        ));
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
            None => by_dim!(dim => InDim(
                hs::Chain::from_points(input::points(&values)).map_err(|e| core_err(py, &e))?
            )),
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
        // The array is made after the read: no Python object is made while the chain's lock is
        // held (that could let another thread run Python and wait on the lock with the GIL).
        let (values, dim) = self.read(
            py,
            |s| dim!(&s.inner, c => (flat_points(c.positions()), hs::DIM)),
        )?;
        Ok(array2(py, values, dim))
    }

    /// The link lengths from the head, shape (links,).
    #[getter]
    fn lengths<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        // Copied out under the lock and made into an array after it: making a Python object
        // can run other Python code, which could wait on this chain while holding the GIL.
        let lengths = self.read(py, |s| dim!(&s.inner, c => c.lengths().to_vec()))?;
        Ok(flat(py, &lengths))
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
            .map(InDim)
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
            .map(InDim)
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
        // As `lengths`: the array made after the lock.
        let contacts = self.read(py, |s| dim!(&s.inner, c => c.link_contacts().to_vec()))?;
        Ok(PyArray1::from_vec(py, contacts))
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
        // The failure made into a Python exception after the lock (see `lengths`).
        let checked = self.read(py, |s| {
            dims!((&s.inner, scene_inner), (c, sc) => c.check_clear(sc).map_err(|e| Failure::from(&e)),
                _ => Err(Failure::invalid(format!("scene: is {}D, the chain is {}D", scene_inner.dim(), s.inner.dim()))))
        })?;
        checked.map_err(|failure| to_py_err(py, failure, None))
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
        let state = self.snapshot(py)?;
        let (points, lengths, settings, max_bend, max_substeps) = dim!(&state.inner, c => (
            points_array(py, c.positions()),
            flat(py, c.lengths()),
            py_settings!(c.settings()),
            c.max_bend(),
            c.max_substeps(),
        ));
        let args = (
            points,
            lengths,
            settings,
            state.steps_total(),
            follow_name(&state.inner),
            max_bend,
            max_substeps,
        );
        reduce(restorer(py, "_restore_chain")?, args)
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
        .map(InDim)
        .map_err(|e| core_err(py, &e)))?;
    Ok(Chain::new(inner, steps_taken))
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<Chain>()?;
    module.add_function(wrap_pyfunction!(restore_chain, module)?)?;
    Ok(())
}
