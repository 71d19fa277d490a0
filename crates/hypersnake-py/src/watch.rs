//! `simulate(..., progress=..., callback=...)`: the same run as `simulate`, made in chunks of
//! steps so that Python can look in between.
//!
//! Each chunk runs in Rust without the GIL, with the same stop check as `simulate` (Ctrl-C
//! polled every few milliseconds of work, [`Signals`], one for the whole run); between chunks
//! the GIL is taken back to advance the progress bar and call the per-step callback for every
//! step of the chunk. The chain carries over from chunk to chunk (with its broad-phase
//! caches; `Chain::continue_along` after the first; with `threads`, their wavefront forms), so the result is bit for bit that of one
//! `simulate` call, and so are a failure's step and message. Chunks grow or shrink towards about `CHUNK_SECONDS` of work each,
//! starting from one step, so that a slow run reports often and a fast one pays for few GIL
//! round trips. The whole trajectory is reserved before the first chunk: a run too large to
//! hold fails at once, as `simulate` does.

use std::time::Instant;

use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;

use crate::errors::{run_err, to_py_err, Failure, Kind};
use crate::kinds::ChainKind;
use crate::signals::Signals;
use crate::simulate::Job;
use crate::trajectory::{raw_trajectory_of, RawTrajectory, Trajectory};
use crate::{dim, dims, input};

/// The time one chunk of Rust work aims at, in seconds.
const CHUNK_SECONDS: f64 = 0.05;

/// Steps `[from, to)` of the job's path, run on its chain and asking `stop` between pieces of
/// work: the chunk's trajectory (its row 0 the chain before the chunk), or the failure
/// (numbered as the whole run's, from `path[0]`) and the chunk's completed steps.
fn run_chunk(
    job: &mut Job,
    from: usize,
    to: usize,
    stop: &mut dyn FnMut(usize) -> bool,
) -> Result<RawTrajectory, Box<(Failure, RawTrajectory)>> {
    let Job {
        scene,
        chain,
        path,
        threads,
    } = job;
    dims!((chain, &**scene), (c, s) => {
        let options = hs::SimulateOptions { threads: *threads, ..hs::SimulateOptions::default() };
        let lengths = c.lengths().to_vec();
        let path: Vec<hs::Point> = input::points(&path[from * hs::DIM..to * hs::DIM]);
        // The first chunk checks the chain and the path as `simulate` does; the others go on
        // from the body the run has made.
        let result = if from == 0 {
            c.step_along_with(s, &path, &options, stop)
        } else {
            c.continue_along_with(s, &path, from, &options, stop)
        };
        match result {
            Ok(trajectory) => Ok(raw_trajectory_of!(trajectory, lengths)),
            Err(failure) => Err(Box::new((
                Failure::from(&failure.error).on_path(),
                raw_trajectory_of!(failure.completed, lengths),
            ))),
        }
    }, _ => unreachable!("dimensions are checked when the job is made"))
}

/// The body after step `k` of a trajectory, shape (links + 1, dim).
fn body_after<'py>(py: Python<'py>, raw: &RawTrajectory, k: usize) -> Bound<'py, PyAny> {
    let row = (raw.links + 1) * raw.dim;
    let values = raw.positions[k * row..(k + 1) * row].to_vec();
    Array2::from_shape_vec((raw.links + 1, raw.dim), values)
        .expect("a whole body")
        .into_pyarray(py)
        .into_any()
}

/// Runs `job` in chunks, with `bar` (an object with `update(n)` and `close()`, e.g. a tqdm
/// bar) advanced after each chunk and `callback(step, body)` called for every step; a callback
/// that returns `False` stops the run there (the trajectory so far is returned). An exception
/// raised by the callback or the bar is raised with the trajectory of the completed steps as
/// its `partial` attribute. Ctrl-C, whether seen by the stop check in a chunk or raised in the
/// callback, is an `Interrupted` carrying the completed steps, as from `simulate`; the
/// callback is not called for the steps of a chunk that Ctrl-C ended.
pub fn simulate_watched(
    py: Python<'_>,
    mut job: Job,
    bar: Option<Bound<'_, PyAny>>,
    callback: Option<Bound<'_, PyAny>>,
) -> PyResult<Trajectory> {
    let close = |bar: &Option<Bound<'_, PyAny>>| -> PyResult<()> {
        if let Some(bar) = bar {
            bar.call_method0("close")?;
        }
        Ok(())
    };
    let total = job.path.len() / job.scene.dim();
    let mut whole = match RawTrajectory::reserved(&job.chain, total) {
        Ok(whole) => whole,
        Err(boxed) => {
            close(&bar)?;
            let (failure, start) = *boxed;
            let partial = Py::new(py, Trajectory::from_raw(py, start)?)?.into_any();
            return Err(to_py_err(py, failure, Some(partial)));
        }
    };
    let partial = |whole: &RawTrajectory| -> PyResult<Py<PyAny>> {
        Ok(Py::new(py, Trajectory::from_raw(py, whole.clone())?)?.into_any())
    };
    // What Python raised in the bar or the callback, the trajectory cut to `steps`.
    let raised_in_python =
        |error: PyErr, whole: &mut RawTrajectory, steps: usize| -> PyResult<PyErr> {
            whole.truncate(steps);
            close(&bar)?;
            let partial = partial(whole)?;
            if error.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py)
                && !error.is_instance(py, crate::errors::classes(py)?.interrupted.bind(py))
            {
                let interrupted = dim!(2 => hs::Error::Interrupted { step: steps + 1 });
                return Ok(run_err(
                    py,
                    Failure::from(&interrupted).on_path(),
                    Some(partial),
                    Some(error),
                ));
            }
            error.value(py).setattr("partial", partial)?;
            Ok(error)
        };
    let mut signals = Signals::new(py);
    let (mut done, mut chunk) = (0, 1);
    loop {
        let to = (done + chunk).min(total);
        let started = Instant::now();
        let result = py.detach(|| run_chunk(&mut job, done, to, &mut |work| signals.stop(work)));
        let seconds = started.elapsed().as_secs_f64();
        let (piece, failure) = match result {
            Ok(piece) => (piece, None),
            Err(boxed) => {
                let (failure, piece) = *boxed;
                (piece, Some(failure))
            }
        };
        let first = done;
        let steps = piece.steps();
        whole.extend(piece);
        done += steps;
        if let Some(bar) = &bar {
            if let Err(error) = bar.call_method1("update", (steps,)) {
                return Err(raised_in_python(error, &mut whole, done)?);
            }
        }
        let interrupted = failure
            .as_ref()
            .is_some_and(|failure| failure.kind == Kind::Interrupted);
        if let Some(callback) = callback.as_ref().filter(|_| !interrupted) {
            for k in 1..=steps {
                let body = body_after(py, &whole, first + k);
                match callback.call1((first + k, body)) {
                    Ok(answer) if answer.is(pyo3::types::PyBool::new(py, false)) => {
                        whole.truncate(first + k);
                        close(&bar)?;
                        return Trajectory::from_raw(py, whole);
                    }
                    Ok(_) => {}
                    Err(error) => return Err(raised_in_python(error, &mut whole, first + k)?),
                }
            }
        }
        if let Some(failure) = failure {
            close(&bar)?;
            return Err(run_err(
                py,
                failure,
                Some(partial(&whole)?),
                signals.raised.take(),
            ));
        }
        if done >= total {
            break;
        }
        // Towards CHUNK_SECONDS a chunk: at most four times the last chunk, at least one step.
        let rate = steps as f64 / seconds.max(1e-9);
        chunk = ((rate * CHUNK_SECONDS) as usize).clamp(1, 4 * chunk.max(1));
    }
    close(&bar)?;
    Trajectory::from_raw(py, whole)
}

impl RawTrajectory {
    /// A trajectory of no steps (the chain as it stands) with room for the positions and
    /// contacts of `steps` more (the core's check and reservation), or the core's `TooLarge`
    /// failure and the trajectory of no steps. (The per-step reports, a few bytes a step, are
    /// smaller than the head path already in memory.)
    fn reserved(chain: &ChainKind, steps: usize) -> Result<Self, Box<(Failure, Self)>> {
        crate::dim!(chain, c => {
            let lengths = c.lengths().to_vec();
            match hs::Trajectory::starting_from(c, steps, "head path") {
                Ok(start) => Ok(raw_trajectory_of!(start, lengths)),
                Err(error) => {
                    let start = hs::Trajectory::starting_from(c, 0, "head path")
                        .expect("room for no steps");
                    Err(Box::new((Failure::from(&error), raw_trajectory_of!(start, lengths))))
                }
            }
        })
    }
}
