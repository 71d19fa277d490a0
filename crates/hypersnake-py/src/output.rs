//! Values out: arrays for Python, and the package's pure-Python module of results.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use pyo3::BoundObject;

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

/// Points as a float64 array of shape (n, D).
pub(crate) fn points_array<'py, const D: usize>(
    py: Python<'py>,
    points: &[nalgebra::Point<f64, D>],
) -> Bound<'py, PyArray2<f64>> {
    array2(py, flat_points(points), D)
}

/// What `__reduce__` hands to pickle: `(rebuild, args)`, pickle calling `rebuild(*args)` to
/// make the object again (a class, or a restorer of [`restorer`]).
pub(crate) fn reduce<'py, A>(rebuild: Bound<'py, PyAny>, args: A) -> PyResult<Bound<'py, PyTuple>>
where
    A: IntoPyObject<'py>,
{
    let py = rebuild.py();
    let args = args
        .into_pyobject(py)
        .map_err(Into::into)?
        .into_bound()
        .into_any();
    PyTuple::new(py, [rebuild, args])
}

/// The extension's restorer function `name` (`_restore_chain`, ...), for [`reduce`].
pub(crate) fn restorer<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("hypersnake._core")?.getattr(name)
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
