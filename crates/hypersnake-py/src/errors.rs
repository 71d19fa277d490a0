//! The package's exception classes and the one mapping from the core's `Error` enum to them.
//!
//! The classes are made at import time with Python's `type(name, bases, dict)`, because
//! `InvalidInputError` has two bases (`HypersnakeError` and `ValueError`), which
//! `create_exception!` cannot express. Every class carries the attributes `step`, `link`,
//! `obstacle`, `obstacles`, `joint` and `partial` (class defaults `None`), set per instance
//! when the error is raised.

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// Which Python class an error maps to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Anything not covered below (the core's enum is `#[non_exhaustive]`).
    Base,
    /// Invalid input: parameters, shapes, values, scene files.
    InvalidInput,
    /// The prescribed head position lies inside an obstacle.
    HeadInsideObstacle,
    /// Every direction of a link is blocked.
    InfeasibleLinkStep,
    /// The link-step solver and its fallback did not converge.
    Solver,
    /// A result too large to allocate.
    TooLarge,
    /// The caller's stop check (Ctrl-C) ended the run.
    Interrupted,
}

/// A core error with the dimension taken out: what class, what message, where.
#[derive(Clone, Debug)]
pub struct Failure {
    pub kind: Kind,
    pub message: String,
    pub step: Option<usize>,
    pub link: Option<usize>,
    pub obstacle: Option<usize>,
    pub obstacles: Option<Vec<usize>>,
    pub joint: Option<usize>,
}

impl Failure {
    /// An invalid-input failure with only a message.
    pub fn invalid(message: impl Into<String>) -> Self {
        Self {
            kind: Kind::InvalidInput,
            message: message.into(),
            step: None,
            link: None,
            obstacle: None,
            obstacles: None,
            joint: None,
        }
    }

    /// The same failure, its step number shifted by `offset` (a chain restored from a pickle
    /// counts its steps from where the original had got to).
    pub fn shifted(mut self, offset: usize) -> Self {
        if offset > 0 {
            if let Some(step) = self.step.as_mut() {
                let old = *step;
                *step = step.saturating_add(offset);
                self.message =
                    self.message
                        .replacen(&format!("step {old}"), &format!("step {}", *step), 1);
            }
        }
        self
    }
}

impl Failure {
    /// The same failure of a run over a head path, its message naming the path point of its
    /// step too ("step 5001 (path[5000])"): steps count from 1, a path's points from 0.
    pub fn on_path(mut self) -> Self {
        if let Some(step) = self.step.filter(|step| *step >= 1) {
            self.message = self.message.replacen(
                &format!("step {step}"),
                &format!("step {step} (path[{}])", step - 1),
                1,
            );
        }
        self
    }
}

/// The one mapping from a core `Error` (of either dimension) to a [`Failure`]: written once,
/// expanded by [`dim!`](crate::dim) for the `Error` of each core crate (distinct types compiled
/// from the same source).
macro_rules! impl_from_core_error {
    ($core:ident) => {
        impl From<&$core::Error> for Failure {
            fn from(error: &$core::Error) -> Self {
                use $core::Error as E;
                let mut failure = Failure {
                    kind: Kind::InvalidInput,
                    message: error.to_string(),
                    step: None,
                    link: None,
                    obstacle: None,
                    obstacles: None,
                    joint: None,
                };
                match error {
                    E::InvalidObstacle { obstacle, .. } => failure.obstacle = *obstacle,
                    E::InvalidLinkLength { link, .. } => failure.link = Some(*link),
                    E::NonFinite { .. }
                    | E::InvalidSize { .. }
                    | E::InvalidSetting { .. }
                    | E::SceneFile(_) => {}
                    E::JointInsideObstacle {
                        joint, obstacle, ..
                    } => {
                        failure.joint = Some(*joint);
                        failure.obstacle = Some(*obstacle);
                    }
                    E::HeadInsideObstacle { step, obstacle, .. } => {
                        failure.kind = Kind::HeadInsideObstacle;
                        failure.step = Some(*step);
                        failure.obstacle = Some(*obstacle);
                    }
                    E::InfeasibleLinkStep {
                        step,
                        link,
                        obstacles,
                    } => {
                        failure.kind = Kind::InfeasibleLinkStep;
                        failure.step = Some(*step);
                        failure.link = Some(*link);
                        failure.obstacle = obstacles.first().copied();
                        failure.obstacles = Some(obstacles.clone());
                    }
                    E::LinkStepUnconverged { step, link } => {
                        failure.kind = Kind::Solver;
                        failure.step = Some(*step);
                        failure.link = Some(*link);
                    }
                    E::LinkTooClose { link, obstacle, .. } => {
                        failure.link = Some(*link);
                        failure.obstacle = Some(*obstacle);
                    }
                    E::HeadTooClose { step, obstacle, .. } => {
                        failure.kind = Kind::HeadInsideObstacle;
                        failure.step = Some(*step);
                        failure.obstacle = Some(*obstacle);
                    }
                    E::HeadOutOfScale { step, .. } | E::TargetOutOfScale { step, .. } => {
                        failure.step = Some(*step)
                    }
                    E::HeadMoveCrossesObstacle { step, obstacle, .. } => {
                        failure.kind = Kind::HeadInsideObstacle;
                        failure.step = Some(*step);
                        failure.obstacle = Some(*obstacle);
                    }
                    E::TooLarge { .. } => failure.kind = Kind::TooLarge,
                    E::Interrupted { step } => {
                        failure.kind = Kind::Interrupted;
                        failure.step = Some(*step);
                    }
                    E::BendLimitInfeasible {
                        step, joint, link, ..
                    } => {
                        failure.kind = Kind::InfeasibleLinkStep;
                        failure.step = Some(*step);
                        failure.joint = Some(*joint);
                        failure.link = Some(*link);
                    }
                    #[allow(unreachable_patterns)]
                    _ => failure.kind = Kind::Base,
                }
                failure
            }
        }
    };
}

crate::dim!(items impl_from_core_error);

/// The exception classes, made once per interpreter.
pub struct Classes {
    pub base: Py<PyType>,
    pub invalid_input: Py<PyType>,
    pub head_inside: Py<PyType>,
    pub infeasible: Py<PyType>,
    pub solver: Py<PyType>,
    pub too_large: Py<PyType>,
    pub interrupted: Py<PyType>,
}

static CLASSES: PyOnceLock<Classes> = PyOnceLock::new();

const BASE_DOC: &str = "Base class of every error the package raises.

Attributes (``None`` where they do not apply):

- ``step``: the step (1 for the first head-path point) at which the simulation stopped;
- ``link``: the link (0 at the head);
- ``obstacle``: the obstacle involved (the first of ``obstacles`` for an infeasible step);
- ``obstacles``: all the obstacles involved, for an infeasible link step;
- ``joint``: the joint (0 at the head) of an initial chain that lies inside an obstacle;
- ``partial``: the :class:`Trajectory` of the steps completed before the error;
- ``job``: the index of the failed job, for :func:`simulate_batch`.

>>> import hypersnake as hs
>>> try:
...     hs.Superellipse([0, 0], [1, 1], exponent=2.0)
... except hs.HypersnakeError as error:
...     print(type(error).__name__, isinstance(error, ValueError))
InvalidInputError True
";

const INVALID_DOC: &str =
    "Invalid input: a parameter out of range, an array of the wrong shape, dtype or
with non-finite values, an initial chain inside an obstacle, a bad scene file.
Also a ``ValueError``. The message names the argument and what was expected.

>>> import hypersnake as hs
>>> try:
...     hs.Chain.from_points([[0.0, 0.0, 0.0, 0.0]])
... except hs.InvalidInputError as error:
...     print('points' in str(error))
True
";

const HEAD_DOC: &str =
    "The prescribed head position of step ``step`` lies inside obstacle ``obstacle``:
the motion is impossible. ``partial`` holds the steps completed before it.

>>> import hypersnake as hs
>>> scene = hs.Scene([hs.Superellipse([2, 0], [0.5, 0.5], 1.0)])
>>> chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 4)
>>> try:
...     hs.simulate(scene, chain, [[0.1 * k, 0] for k in range(1, 31)])
... except hs.HeadInsideObstacleError as error:
...     print(error.step, error.obstacle, error.partial.steps)
16 0 15
";

const INFEASIBLE_DOC: &str =
    "Every direction of link ``link`` is blocked at step ``step``: the joint in front
sits in a pocket smaller than the link. ``obstacles`` lists the obstacles near the
link (``obstacle`` is the first); ``partial`` holds the steps completed before it.

>>> import hypersnake as hs
>>> issubclass(hs.InfeasibleLinkStepError, hs.HypersnakeError)
True
";

const SOLVER_DOC: &str =
    "The link-step solver and its fallback both ran out of iterations at step ``step``,
link ``link`` (a bug or a pathological scene: please report it). ``partial`` holds
the steps completed before it.

>>> import hypersnake as hs
>>> issubclass(hs.SolverError, hs.HypersnakeError)
True
";

const TOO_LARGE_DOC: &str =
    "A result too large to hold in memory (the trajectory of a long path for a long chain,
say): checked before anything is allocated. Also a ``MemoryError``. The message names the
argument and the bytes it would take.

>>> import hypersnake as hs
>>> chain = hs.Chain.straight([0, 0], [-1, 0], 1e5, 10_000_000)
>>> try:
...     hs.simulate(hs.Scene([], dim=2), chain, [[0.1 * k, 0.0] for k in range(1, 10_001)])
... except hs.TooLargeError as error:
...     print(isinstance(error, MemoryError), 'path' in str(error), error.partial.steps)
True True 0
";

const INTERRUPTED_DOC: &str =
    "Ctrl-C (a ``KeyboardInterrupt`` from the signal handler) stopped a simulation, a batch, a
chain step or a reach while it ran without the GIL. Also a ``KeyboardInterrupt`` (and not an
``Exception``, so that ``except Exception`` does not swallow it); the original interrupt is its
``__cause__``.

- ``partial``: for :func:`simulate`, the :class:`Trajectory` of the steps completed before the
  interrupt (``step`` is the one under way, undone); for :func:`simulate_batch`, a list with,
  for each job, its trajectory so far (complete for the jobs that had finished) or the
  exception of a job that had failed; for :meth:`FixedBaseChain.reach_path`, the pair
  ``(positions, reports)`` of the targets reached for before it;
- a chain step or reach that is interrupted is undone (the object is left as it was).

>>> import hypersnake as hs
>>> issubclass(hs.Interrupted, KeyboardInterrupt), issubclass(hs.Interrupted, Exception)
(True, False)
";

fn make_class<'py>(
    py: Python<'py>,
    name: &str,
    bases: Bound<'py, PyTuple>,
    doc: &str,
) -> PyResult<Py<PyType>> {
    let namespace = PyDict::new(py);
    namespace.set_item("__module__", "hypersnake._core")?;
    namespace.set_item("__doc__", doc)?;
    for attribute in [
        "step",
        "link",
        "obstacle",
        "obstacles",
        "joint",
        "partial",
        "job",
    ] {
        namespace.set_item(attribute, py.None())?;
    }
    let class = py
        .get_type::<PyType>()
        .call1((name, bases, namespace))?
        .cast_into::<PyType>()?;
    Ok(class.unbind())
}

/// The classes, made on first use.
pub fn classes(py: Python<'_>) -> PyResult<&'static Classes> {
    CLASSES.get_or_try_init(py, || {
        let exception = py.get_type::<pyo3::exceptions::PyException>();
        let value_error = py.get_type::<pyo3::exceptions::PyValueError>();
        let base = make_class(
            py,
            "HypersnakeError",
            PyTuple::new(py, [exception])?,
            BASE_DOC,
        )?;
        let base_bound = base.bind(py).clone();
        let invalid_input = make_class(
            py,
            "InvalidInputError",
            PyTuple::new(py, [base_bound.clone(), value_error])?,
            INVALID_DOC,
        )?;
        let single = |name, doc| make_class(py, name, PyTuple::new(py, [base_bound.clone()])?, doc);
        let memory_error = py.get_type::<pyo3::exceptions::PyMemoryError>();
        let keyboard = py.get_type::<pyo3::exceptions::PyKeyboardInterrupt>();
        Ok(Classes {
            too_large: make_class(
                py,
                "TooLargeError",
                PyTuple::new(py, [base_bound.clone(), memory_error])?,
                TOO_LARGE_DOC,
            )?,
            interrupted: make_class(
                py,
                "Interrupted",
                PyTuple::new(py, [keyboard])?,
                INTERRUPTED_DOC,
            )?,
            head_inside: single("HeadInsideObstacleError", HEAD_DOC)?,
            infeasible: single("InfeasibleLinkStepError", INFEASIBLE_DOC)?,
            solver: single("SolverError", SOLVER_DOC)?,
            invalid_input,
            base,
        })
    })
}

/// Adds the classes to the module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    let classes = classes(py)?;
    for class in [
        &classes.base,
        &classes.invalid_input,
        &classes.head_inside,
        &classes.infeasible,
        &classes.solver,
        &classes.too_large,
        &classes.interrupted,
    ] {
        let class = class.bind(py);
        module.add(class.name()?, class)?;
    }
    Ok(())
}

/// The Python exception for a failure, carrying `partial` (a `Trajectory`) when there is one.
pub fn to_py_err(py: Python<'_>, failure: Failure, partial: Option<Py<PyAny>>) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let classes = classes(py)?;
        let class = match failure.kind {
            Kind::Base => &classes.base,
            Kind::InvalidInput => &classes.invalid_input,
            Kind::HeadInsideObstacle => &classes.head_inside,
            Kind::InfeasibleLinkStep => &classes.infeasible,
            Kind::Solver => &classes.solver,
            Kind::TooLarge => &classes.too_large,
            Kind::Interrupted => &classes.interrupted,
        };
        let instance = class.bind(py).call1((failure.message.as_str(),))?;
        instance.setattr("step", failure.step)?;
        instance.setattr("link", failure.link)?;
        instance.setattr("obstacle", failure.obstacle)?;
        let obstacles = match &failure.obstacles {
            Some(list) => Some(PyTuple::new(py, list)?),
            None => None,
        };
        instance.setattr("obstacles", obstacles)?;
        instance.setattr("joint", failure.joint)?;
        instance.setattr("partial", partial)?;
        Ok(PyErr::from_value(instance))
    };
    build().unwrap_or_else(|error| error)
}

/// The Python exception for a failure of a run that the caller's stop check may have ended:
/// when the failure is an interrupt, `raised` is what the signal handler raised (checked
/// while the run went on), and the exception is an `Interrupted` carrying `partial` with that
/// interrupt as its cause, or, if the handler raised something other than a
/// `KeyboardInterrupt`, that very exception, with `partial` set on it where it takes
/// attributes.
pub fn run_err(
    py: Python<'_>,
    failure: Failure,
    partial: Option<Py<PyAny>>,
    raised: Option<PyErr>,
) -> PyErr {
    match (failure.kind, raised) {
        (Kind::Interrupted, Some(raised))
            if !raised.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) =>
        {
            let _ = raised.value(py).setattr("partial", partial);
            raised
        }
        (Kind::Interrupted, raised) => {
            let error = to_py_err(py, failure, partial);
            error.set_cause(py, raised);
            error
        }
        (_, _) => to_py_err(py, failure, partial),
    }
}

/// Shorthand: an `InvalidInputError` with this message.
pub fn invalid(py: Python<'_>, message: impl Into<String>) -> PyErr {
    to_py_err(py, Failure::invalid(message), None)
}

/// A core error of either dimension, as a Python exception.
pub fn core_err<E>(py: Python<'_>, error: &E) -> PyErr
where
    for<'a> Failure: From<&'a E>,
{
    to_py_err(py, Failure::from(error), None)
}
