//! Values out: arrays for Python, and the package's pure-Python module of results.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

/// A float64 array of shape (n,).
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

/// Points as one row-major list of numbers (the inverse of [`crate::input::points`]).
pub(crate) fn flat_points<const D: usize>(points: &[nalgebra::Point<f64, D>]) -> Vec<f64> {
    points
        .iter()
        .flat_map(|p| p.coords.iter().copied())
        .collect()
}

/// The package's pure-Python module of results (files, xarray, HTML summaries).
pub(crate) fn results(py: Python<'_>) -> PyResult<Bound<'_, PyModule>> {
    py.import("hypersnake._results")
}
