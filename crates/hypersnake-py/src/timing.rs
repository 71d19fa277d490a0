//! Helpers of the overhead benchmark and the parity tests: the Rust-side paper runs.

use std::time::Instant;

use numpy::PyArray3;
use pyo3::prelude::*;

use crate::by_dim;
use crate::errors::{core_err, invalid};
use crate::trajectory::{raw_trajectory_of, RawTrajectory, Trajectory};

/// Benchmark helper: seconds taken by ``repeats`` runs of the Rust ``simulate`` on the paper
/// experiment of dimension ``dim``, timed in Rust around the call alone (a fresh copy of the
/// chain each run, made outside the timed region).
#[pyfunction]
#[pyo3(name = "_rust_simulate_seconds")]
fn rust_simulate_seconds(py: Python<'_>, dim: usize, repeats: usize) -> PyResult<Vec<f64>> {
    check_dim(py, dim)?;
    Ok(py.detach(|| {
        by_dim!(dim => {
            let experiment = hs::paper_scenes::paper_experiment();
            let mut times = Vec::with_capacity(repeats);
            for _ in 0..repeats {
                let mut chain = experiment.chain.clone();
                let start = Instant::now();
                let trajectory = chain.step_along(&experiment.scene, &experiment.path);
                times.push(start.elapsed().as_secs_f64());
                std::hint::black_box(trajectory.is_ok());
            }
            times
        })
    }))
}

/// An error unless `dim` is 2 or 3.
fn check_dim(py: Python<'_>, dim: usize) -> PyResult<()> {
    match dim {
        2 | 3 => Ok(()),
        _ => Err(invalid(py, format!("dim: expected 2 or 3, got {dim}"))),
    }
}

/// Test helper: the positions of the paper experiment of dimension ``dim`` computed entirely
/// in Rust (``paper_experiment()`` then ``simulate``), as a float64 array.
#[pyfunction]
#[pyo3(name = "_rust_paper_positions")]
fn rust_paper_positions(py: Python<'_>, dim: usize) -> PyResult<Bound<'_, PyArray3<f64>>> {
    check_dim(py, dim)?;
    let raw = by_dim!(dim => {
        let mut experiment = hs::paper_scenes::paper_experiment();
        let lengths = experiment.chain.lengths().to_vec();
        let trajectory = (experiment.chain)
            .step_along(&experiment.scene, &experiment.path)
            .map_err(|e| core_err(py, &e.error))?;
        raw_trajectory_of!(trajectory, lengths)
    });
    let trajectory = Trajectory::from_raw(py, raw)?;
    Ok(trajectory.positions.bind(py).clone())
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(rust_simulate_seconds, module)?)?;
    module.add_function(wrap_pyfunction!(rust_paper_positions, module)?)?;
    Ok(())
}
