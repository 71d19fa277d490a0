//! `rounded_polyline`: head paths through corners.

use numpy::PyArray2;
use pyo3::prelude::*;

use crate::errors::{core_err, invalid};
use crate::output::points_array;
use crate::{by_dim, input};

/// A head path: the polyline through ``corners``, each interior corner rounded by an arc of
/// ``radius``, sampled every ``spacing`` of arc length.
///
/// Parameters
/// ----------
/// corners : array_like
///     Shape (k, dim): the polyline's corners, the first where the head starts.
/// radius : float
///     The radius of the arcs that round the interior corners (shrunk to fit short sides).
/// spacing : float
///     The arc length between head positions.
/// steps : int
///     The most head positions to give.
///
/// Returns
/// -------
/// numpy.ndarray
///     float64, shape (at most steps, dim), starting one spacing from ``corners[0]``.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> hs.rounded_polyline([[0, 0], [2, 0], [2, 2]], 0.5, 0.1, 10)[-1]
/// array([1., 0.])
#[pyfunction]
fn rounded_polyline<'py>(
    py: Python<'py>,
    corners: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = input::radius)] radius: f64,
    #[pyo3(from_py_with = input::spacing)] spacing: f64,
    #[pyo3(from_py_with = input::path_steps)] steps: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (values, dim) = input::matrix(corners, "corners", None, None)?;
    let steps = steps.min(polyline_sample_bound(&values, dim, spacing));
    if steps > MAX_PATH_POINTS {
        return Err(invalid(
            py,
            format!(
                "steps: the curve would give {steps} points, expected at most {MAX_PATH_POINTS}"
            ),
        ));
    }
    Ok(by_dim!(dim => points_array(
        py,
        &hs::rounded_polyline(&input::points(&values), radius, spacing, steps)
            .map_err(|e| core_err(py, &e))?,
    )))
}

/// The most head positions `rounded_polyline` makes (a guard against allocations that cannot
/// succeed).
const MAX_PATH_POINTS: usize = 100_000_000;

/// An upper bound on the samples a rounded polyline can give (its corners' polyline is at
/// least as long as the rounded curve), so that an absurd `steps` never reaches an allocation.
fn polyline_sample_bound(values: &[f64], dim: usize, spacing: f64) -> usize {
    if !(spacing > 0.0 && spacing.is_finite()) {
        return usize::MAX;
    }
    let corners: Vec<&[f64]> = values.chunks_exact(dim).collect();
    let length: f64 = corners
        .windows(2)
        .map(|w| {
            w[0].iter()
                .zip(w[1])
                .map(|(a, b)| (b - a) * (b - a))
                .sum::<f64>()
                .sqrt()
        })
        .sum();
    let bound = (length / spacing).floor() + 2.0;
    if bound.is_finite() && bound < usize::MAX as f64 {
        bound as usize
    } else {
        usize::MAX
    }
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(rounded_polyline, module)?)?;
    Ok(())
}
