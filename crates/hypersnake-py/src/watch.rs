//! `simulate(..., progress=..., callback=...)`: the same run as `simulate`, made in chunks of
//! steps so that Python can look in between.
//!
//! Each chunk runs in Rust without the GIL; between chunks the GIL is taken back to advance the
//! progress bar, call the per-step callback for every step of the chunk, and poll for
//! Ctrl-C. The chain carries over from chunk to chunk (with its broad-phase caches), so the
//! result is bit for bit that of one `simulate` call. Chunks grow or shrink towards about
//! `CHUNK_SECONDS` of work each, starting from one step, so that a slow run reports often and a
//! fast one pays for few GIL round trips.

use std::time::Instant;

use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;

use crate::dims;
use crate::errors::{to_py_err, Failure};
use crate::objects::ChainKind;
use crate::run::{raw_trajectory_of, Job, RawTrajectory, Trajectory};

/// The time one chunk of Rust work aims at, in seconds.
const CHUNK_SECONDS: f64 = 0.05;

/// Steps `[from, to)` of the job's path, run on its chain: the chunk's trajectory (its row 0
/// the chain before the chunk), or the failure and the chunk's completed steps.
fn run_chunk(
    job: &mut Job,
    from: usize,
    to: usize,
) -> Result<RawTrajectory, Box<(Failure, RawTrajectory)>> {
    let Job {
        scene,
        chain,
        path,
        offset,
    } = job;
    dims!((chain, &**scene), (c, s) => {
        let lengths = c.lengths().to_vec();
        let path: Vec<hs::Point> = path[from * hs::DIM..to * hs::DIM]
            .chunks_exact(hs::DIM)
            .map(hs::Point::from_slice)
            .collect();
        match hs::simulate(s, c, &path) {
            Ok(trajectory) => Ok(raw_trajectory_of!(trajectory, lengths)),
            Err(failure) => Err(Box::new((
                Failure::from(&failure.error).shifted(*offset),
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
/// raised by the callback, or by Ctrl-C between chunks, is raised with the trajectory of the
/// completed steps as its `partial` attribute.
pub fn simulate_watched(
    py: Python<'_>,
    mut job: Job,
    bar: Option<Bound<'_, PyAny>>,
    callback: Option<Bound<'_, PyAny>>,
) -> PyResult<Trajectory> {
    let dim = job.scene.dim();
    let total = job.path.len() / dim;
    let mut whole: Option<RawTrajectory> = None;
    let (mut done, mut chunk) = (0, 1);
    let close = |bar: &Option<Bound<'_, PyAny>>| -> PyResult<()> {
        if let Some(bar) = bar {
            bar.call_method0("close")?;
        }
        Ok(())
    };
    let partial = |whole: &Option<RawTrajectory>, job: &Job| -> PyResult<Py<PyAny>> {
        let raw = match whole {
            Some(raw) => raw.clone(),
            None => RawTrajectory::starting_from(&job.chain),
        };
        Ok(Py::new(py, Trajectory::from_raw(py, raw))?.into_any())
    };
    // `simulate` with an empty path fails with its own error: let it, through one chunk.
    while done < total || whole.is_none() {
        let to = (done + chunk).min(total);
        let started = Instant::now();
        let result = py.detach(|| run_chunk(&mut job, done, to));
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
        match whole.as_mut() {
            Some(raw) => raw.extend(piece),
            None => whole = Some(piece),
        }
        done += steps;
        if let Some(bar) = &bar {
            bar.call_method1("update", (steps,))?;
        }
        if let Some(callback) = &callback {
            for k in 1..=steps {
                let body = body_after(py, whole.as_ref().expect("recorded"), first + k);
                match callback.call1((first + k, body)) {
                    Ok(answer) if answer.is(pyo3::types::PyBool::new(py, false)) => {
                        whole.as_mut().expect("recorded").truncate(first + k);
                        close(&bar)?;
                        return Ok(Trajectory::from_raw(py, whole.expect("recorded")));
                    }
                    Ok(_) => {}
                    Err(error) => {
                        whole.as_mut().expect("recorded").truncate(first + k);
                        close(&bar)?;
                        error.value(py).setattr("partial", partial(&whole, &job)?)?;
                        return Err(error);
                    }
                }
            }
        }
        if let Some(failure) = failure {
            close(&bar)?;
            return Err(to_py_err(py, failure, Some(partial(&whole, &job)?)));
        }
        if let Err(error) = py.check_signals() {
            close(&bar)?;
            error.value(py).setattr("partial", partial(&whole, &job)?)?;
            return Err(error);
        }
        // Towards CHUNK_SECONDS a chunk: at most four times the last chunk, at least one step.
        let rate = steps as f64 / seconds.max(1e-9);
        chunk = ((rate * CHUNK_SECONDS) as usize).clamp(1, 4 * chunk.max(1));
    }
    close(&bar)?;
    Ok(Trajectory::from_raw(
        py,
        whole.expect("at least one chunk ran"),
    ))
}

impl RawTrajectory {
    /// A trajectory of no steps: the chain as it stands.
    fn starting_from(chain: &ChainKind) -> Self {
        crate::dim!(chain, c => {
            let lengths = c.lengths().to_vec();
            raw_trajectory_of!(hs::Trajectory::starting_from(c, 0), lengths)
        })
    }
}
