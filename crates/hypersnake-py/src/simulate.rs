//! `simulate` and `simulate_batch`: whole head paths, one or many, without the GIL.

use std::sync::Arc;

use pyo3::prelude::*;
use pyo3::types::PySequence;
use rayon::prelude::*;

use crate::chain::Chain;
use crate::errors::{core_err, invalid, run_err, Failure, Kind};
use crate::kinds::{ChainKind, SceneKind};
use crate::scene::Scene;
use crate::settings::{core_settings, LinkStepSettings};
use crate::signals::{flag_stop, Signals, SIGNAL_INTERVAL};
use crate::trajectory::{raw_trajectory_of, RawTrajectory, Trajectory};
use crate::{dim, dims, input};

/// One simulation, extracted from Python and ready to run without the GIL.
pub(crate) struct Job {
    pub(crate) scene: Arc<SceneKind>,
    pub(crate) chain: ChainKind,
    pub(crate) path: Vec<f64>,
    // Threads to run the body on (`simulate_with`); 1 in batches, which run jobs in parallel.
    pub(crate) threads: usize,
}

/// A finished job: its trajectory, or the failure and the steps completed before it (boxed:
/// the failure is the rare, large case).
pub(crate) type JobResult = Result<RawTrajectory, Box<(Failure, RawTrajectory)>>;

impl Job {
    fn new(
        py: Python<'_>,
        scene: &Bound<'_, Scene>,
        chain: &Bound<'_, Chain>,
        path: &Bound<'_, PyAny>,
        settings: Option<&Bound<'_, LinkStepSettings>>,
        prefix: &str,
    ) -> PyResult<Self> {
        let scene = Arc::clone(&scene.get().inner);
        let chain = chain.get().snapshot(py)?;
        if scene.dim() != chain.inner.dim() {
            return Err(invalid(
                py,
                format!(
                    "{prefix}scene: is {}D, the chain is {}D",
                    scene.dim(),
                    chain.inner.dim()
                ),
            ));
        }
        let (path, _) = input::matrix(
            path,
            &format!("{prefix}path"),
            None,
            Some(chain.inner.dim()),
        )?;
        // The snapshot is the job's own copy (one copy: a chain of 10^7 links is a gigabyte).
        let mut inner = chain.inner;
        if let Some(settings) = settings {
            let s = *settings.get();
            inner = dim!(inner, c => c
                .with_settings(core_settings!(s))
                .map(InDim)
                .map_err(|e| core_err(py, &e))?);
        }
        Ok(Self {
            scene,
            chain: inner,
            path,
            threads: 1,
        })
    }

    /// Runs the simulation, asking `stop` between pieces of work (see
    /// `simulate_interruptible`). A failure's step counts from the run's first step
    /// (`path[step - 1]`), as the core's `simulate` numbers it.
    fn run(self, stop: &mut dyn FnMut(usize) -> bool) -> JobResult {
        let Job {
            scene,
            mut chain,
            path,
            threads,
        } = self;
        dims!((&mut chain, &*scene), (c, s) => {
            let lengths = c.lengths().to_vec();
            let path: Vec<hs::Point> = input::points(&path);
            let options = hs::SimulateOptions { threads, ..hs::SimulateOptions::default() };
            match c.step_along_with(s, &path, &options, stop) {
                Ok(trajectory) => Ok(raw_trajectory_of!(trajectory, lengths)),
                Err(failure) => Err(Box::new((
                    Failure::from(&failure.error).on_path(),
                    raw_trajectory_of!(failure.completed, lengths),
                ))),
            }
        }, _ => unreachable!("dimensions are checked when the job is made"))
    }
}

/// The Python result of a job: its trajectory, or its exception carrying the steps completed
/// (`raised`: what the signal handlers raised, if the run was interrupted).
fn finish(py: Python<'_>, result: JobResult, raised: Option<PyErr>) -> Result<Trajectory, PyErr> {
    match result {
        Ok(raw) => Ok(Trajectory::from_raw(py, raw)?),
        Err(boxed) => {
            let (failure, raw) = *boxed;
            let partial = Py::new(py, Trajectory::from_raw(py, raw)?)?.into_any();
            Err(run_err(py, failure, Some(partial), raised))
        }
    }
}

/// Runs a whole head path and returns the :class:`Trajectory`.
///
/// The chain itself is not moved (the simulation runs on a copy; its final configuration is
/// ``result.positions[-1]``). The GIL is released while the simulation runs. With ``progress``
/// or ``callback`` the run is made in chunks of steps, the GIL released during each, and Python
/// looks in between: the result is the same, bit for bit.
///
/// Parameters
/// ----------
/// scene : Scene
///     The obstacles.
/// chain : Chain
///     The body before the first step.
/// path : array_like
///     Shape (steps, dim): ``path[k]`` is the head's position after step ``k + 1``.
/// settings : LinkStepSettings, optional
///     Overrides the chain's settings for this run.
/// progress : bool or dict, optional
///     ``True`` shows a tqdm progress bar (a widget in a notebook); a dict of tqdm options
///     (``desc``, ``delay``, ``file``, ...) shows one made with them.
/// callback : callable, optional
///     ``callback(step, body)`` for every step, in order, with the step number (from 1) and the
///     body after it (float64, shape (links + 1, dim)). Returning ``False`` stops the run there
///     (the trajectory so far is returned); an exception it raises stops the run and is raised
///     with the completed steps as its ``partial`` attribute.
/// threads : int, optional
///     Threads to run the one body on (at least 1; default 1): a wavefront over steps and
///     links, with exactly the serial result, error and partial trajectory. Bodies of fewer
///     than 2,000 links, where threads do not pay, run serially.
///
/// Returns
/// -------
/// Trajectory
///
/// Raises
/// ------
/// HeadInsideObstacleError, InfeasibleLinkStepError, SolverError
///     When a step cannot be made; ``.partial`` is the trajectory of the steps completed before
///     it, ``.step`` the failing step (counted from 1: ``path[step - 1]``).
/// TooLargeError
///     When the trajectory would not fit in memory (checked before the run).
/// Interrupted
///     On Ctrl-C, within milliseconds (with ``progress`` or ``callback`` too), carrying the
///     steps completed in ``.partial`` (a callback may not have seen the last of them).
/// InvalidInputError
///     Naming the argument that is wrong.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> scene, chain, path = hs.paper_experiment_2d()
/// >>> result = hs.simulate(scene, chain, path)
/// >>> result.positions.shape, int(result.links_in_contact.max()) > 0
/// ((541, 31, 2), True)
/// >>> tails = []
/// >>> _ = hs.simulate(scene, chain, path[:10], callback=lambda step, body: tails.append(body[-1]))
/// >>> len(tails)
/// 10
#[pyfunction]
#[pyo3(signature = (scene, chain, path, settings = None, *, progress = None, callback = None, threads = 1))]
// The Python signature's arguments, one each.
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    #[pyo3(from_py_with = input::scene)] scene: Bound<'_, Scene>,
    #[pyo3(from_py_with = input::chain)] chain: Bound<'_, Chain>,
    path: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = input::optional_settings)] settings: Option<Bound<'_, LinkStepSettings>>,
    progress: Option<&Bound<'_, PyAny>>,
    callback: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = input::threads)] threads: usize,
) -> PyResult<Trajectory> {
    if threads == 0 {
        return Err(invalid(py, "threads: expected at least 1, got 0"));
    }
    let mut job = Job::new(py, &scene, &chain, path, settings.as_ref(), "")?;
    job.threads = threads;
    let callback = match callback.filter(|c| !c.is_none()) {
        Some(callback) if !callback.is_callable() => {
            return Err(invalid(
                py,
                format!(
                    "callback: expected a callable or None, got {}",
                    callback.get_type().name()?
                ),
            ))
        }
        callback => callback.cloned(),
    };
    let bar = match progress {
        Some(progress) if !progress.is_none() => {
            let steps = job.path.len() / job.scene.dim();
            let bar = py
                .import("hypersnake._progress")?
                .call_method1("progress_bar", (progress, steps))?;
            (!bar.is_none()).then_some(bar)
        }
        _ => None,
    };
    if bar.is_some() || callback.is_some() {
        return crate::watch::simulate_watched(py, job, bar, callback);
    }
    let mut signals = Signals::new(py);
    let result = py.detach(|| job.run(&mut |done| signals.stop(done)));
    finish(py, result, signals.raised)
}

/// Whether `error` is one of the package's exceptions (bad input of one job, not a failure of
/// Python itself).
fn is_package_error(py: Python<'_>, error: &PyErr) -> bool {
    crate::errors::classes(py).is_ok_and(|classes| error.is_instance(py, classes.base.bind(py)))
}

/// Job `k` of `simulate_batch`, checked: `(scene, chain, path[, settings])`.
fn prepare_job(py: Python<'_>, k: usize, item: &Bound<'_, PyAny>) -> PyResult<Job> {
    let shape_error = || {
        invalid(
            py,
            format!("jobs[{k}]: expected a tuple (scene, chain, path) or (scene, chain, path, settings)"),
        )
    };
    let sequence = item.cast::<PySequence>().map_err(|_| shape_error())?;
    let len = sequence.len()?;
    if !(len == 3 || len == 4) {
        return Err(shape_error());
    }
    let scene = sequence.get_item(0)?;
    let scene = scene
        .cast::<Scene>()
        .map_err(|_| invalid(py, format!("jobs[{k}][0]: expected a Scene")))?;
    let chain = sequence.get_item(1)?;
    let chain = chain
        .cast::<Chain>()
        .map_err(|_| invalid(py, format!("jobs[{k}][1]: expected a Chain")))?;
    let path = sequence.get_item(2)?;
    let settings = if len == 4 {
        Some(sequence.get_item(3)?)
    } else {
        None
    };
    let settings = match settings.as_ref().filter(|s| !s.is_none()) {
        Some(s) => Some(s.cast::<LinkStepSettings>().map_err(|_| {
            invalid(
                py,
                format!("jobs[{k}][3]: expected a LinkStepSettings or None"),
            )
        })?),
        None => None,
    };
    Job::new(py, scene, chain, &path, settings, &format!("jobs[{k}]."))
}

/// Runs many independent simulations in parallel (rayon, without the GIL).
///
/// Parameters
/// ----------
/// jobs : iterable of tuples
///     Each ``(scene, chain, path)`` or ``(scene, chain, path, settings)``, as for
///     :func:`simulate`.
/// return_exceptions : bool
///     If a job fails (its input is invalid, or its run fails), by default the error of the
///     first failing job (in input order) is raised, with its index in ``.job``; with ``True``
///     the exception objects take the failed jobs' places in the returned list instead, and
///     every other job still runs.
///
/// Returns
/// -------
/// list of Trajectory
///     In input order (with ``return_exceptions``, exceptions in the failed jobs' places).
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> scene, chain, path = hs.paper_experiment_2d()
/// >>> results = hs.simulate_batch([(scene, chain, path[:100]), (scene, chain, path[:200])])
/// >>> [r.steps for r in results]
/// [100, 200]
#[pyfunction]
#[pyo3(signature = (jobs, return_exceptions = false))]
fn simulate_batch(
    py: Python<'_>,
    jobs: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = input::return_exceptions)] return_exceptions: bool,
) -> PyResult<Vec<Py<PyAny>>> {
    let items = jobs.try_iter().map_err(|error| {
        input::refused(
            py,
            error,
            "jobs: expected a sequence of (scene, chain, path[, settings]) tuples",
        )
    })?;
    // Each job checked on its own: a job with bad input (a `HypersnakeError`) fails like one
    // whose run fails (its index in `.job`, in its place with `return_exceptions`). Anything
    // else (the iterator's own error, an interrupt) stops the batch at once. Raising, only the
    // jobs before the first bad one run: a later one could not be the first failure.
    let (mut valid, mut places, mut finished) = (Vec::new(), Vec::new(), Vec::new());
    for (k, item) in items.enumerate() {
        match prepare_job(py, k, &item?) {
            Ok(job) => {
                valid.push(job);
                places.push(k);
                finished.push(None);
            }
            Err(error) if is_package_error(py, &error) => {
                finished.push(Some(Err(error)));
                if !return_exceptions {
                    break;
                }
            }
            Err(error) => return Err(error),
        }
    }
    let (results, raised) = run_jobs(py, valid);
    let interrupted = results
        .iter()
        .any(|result| matches!(result, Err(boxed) if boxed.0.kind == Kind::Interrupted));
    for (k, result) in places.into_iter().zip(results) {
        finished[k] = Some(finish(py, result, None));
    }
    let mut out = Vec::with_capacity(finished.len());
    let mut first_error = None;
    for (k, result) in finished.into_iter().enumerate() {
        match result.expect("every job is checked or run") {
            Ok(trajectory) => out.push(Py::new(py, trajectory)?.into_any()),
            Err(error) => {
                let value = error.value(py);
                value.setattr("job", k)?;
                if interrupted
                    && value
                        .is_instance(&crate::errors::classes(py)?.interrupted.bind(py).clone())?
                {
                    // The job's steps so far, as every other job's result is.
                    out.push(value.getattr("partial")?.unbind());
                } else if return_exceptions || interrupted {
                    out.push(value.clone().unbind().into_any());
                } else {
                    first_error.get_or_insert(error);
                    break;
                }
            }
        }
    }
    if interrupted {
        // Ctrl-C: every job's result so far (the finished ones whole) in `partial`.
        let error = crate::errors::to_py_err(
            py,
            Failure {
                kind: Kind::Interrupted,
                ..Failure::invalid(
                    "simulate_batch: interrupted; partial holds each job's steps so far",
                )
            },
            Some(pyo3::types::PyList::new(py, out)?.into_any().unbind()),
        );
        return Err(match raised {
            Some(raised) if !raised.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) => {
                raised
            }
            raised => {
                error.set_cause(py, raised);
                error
            }
        });
    }
    match first_error {
        Some(error) => Err(error),
        None => Ok(out),
    }
}

/// Runs the jobs in parallel (rayon, without the GIL). The calling thread, if it is the main
/// one, meanwhile runs the signal handlers every few milliseconds; when one raises, every job
/// stops at its next stop check and hands back its steps so far. Returns the results and
/// what the handler raised.
fn run_jobs(py: Python<'_>, jobs: Vec<Job>) -> (Vec<JobResult>, Option<PyErr>) {
    let mut signals = Signals::new(py);
    let cancel = std::sync::atomic::AtomicBool::new(false);
    if !signals.watches() {
        // No signals to watch from here: the main thread sees its own Ctrl-C.
        let results = py.detach(|| {
            jobs.into_par_iter()
                .map(|job| job.run(&mut |_| false))
                .collect()
        });
        return (results, None);
    }
    if jobs.len() == 1 {
        let job = jobs.into_iter().next().expect("one job");
        let result = py.detach(|| job.run(&mut |done| signals.stop(done)));
        return (vec![result], signals.raised);
    }
    let results = py.detach(|| {
        std::thread::scope(|scope| {
            let (sender, receiver) = std::sync::mpsc::channel();
            let cancel = &cancel;
            scope.spawn(move || {
                let results: Vec<JobResult> = jobs
                    .into_par_iter()
                    .map(|job| job.run(&mut flag_stop(cancel)))
                    .collect();
                let _ = sender.send(results);
            });
            loop {
                match receiver.recv_timeout(SIGNAL_INTERVAL) {
                    Ok(results) => break results,
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                        if signals.poll() {
                            cancel.store(true, std::sync::atomic::Ordering::Relaxed);
                        }
                    }
                    Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                        // The worker panicked: the scope re-raises its panic.
                        break Vec::new();
                    }
                }
            }
        })
    });
    (results, signals.raised)
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(simulate, module)?)?;
    module.add_function(wrap_pyfunction!(simulate_batch, module)?)?;
    Ok(())
}
