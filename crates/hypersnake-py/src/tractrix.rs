//! `tractrix_end`: the exact tractrix end point.

use numpy::PyArray1;
use pyo3::prelude::*;

use crate::errors::core_err;
use crate::output::flat;
use crate::{by_dim, input};

/// Where a follower ends when its anchor moves in a straight line: the end point of the
/// analytic tractrix, ``tan(theta_1/2) = tan(theta_0/2) exp(-s/l)`` with ``theta`` the angle
/// between the motion and the link (the step of ``follow="exact_tractrix"`` in free space).
///
/// Parameters
/// ----------
/// anchor_from, anchor_to : array_like
///     Shape (2,) or (3,) each: the anchor's start and end.
/// follower : array_like
///     The follower's start; the link length is ``|follower - anchor_from|``.
///
/// Returns
/// -------
/// numpy.ndarray
///     float64, shape (dim,).
///
/// Examples
/// --------
/// >>> import hypersnake as hs, numpy as np
/// >>> end = hs.tractrix_end([0, 0], [2, 0], [0, 1])
/// >>> bool(np.allclose(end, [2 - np.tanh(2), 1 / np.cosh(2)], atol=1e-12))
/// True
#[pyfunction]
fn tractrix_end<'py>(
    anchor_from: &Bound<'py, PyAny>,
    anchor_to: &Bound<'py, PyAny>,
    follower: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let py = anchor_from.py();
    let a0 = input::any_point(anchor_from, "anchor_from")?;
    let a1 = input::vector(anchor_to, "anchor_to", a0.len())?;
    let q = input::vector(follower, "follower", a0.len())?;
    let end: Vec<f64> = by_dim!(a0.len() => hs::kinematics::tractrix_end(
        &hs::Point::from_slice(&a0),
        &hs::Point::from_slice(&a1),
        &hs::Point::from_slice(&q),
    )
    .map_err(|e| core_err(py, &e))?
    .coords
    .as_slice()
    .to_vec());
    Ok(flat(py, &end))
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(tractrix_end, module)?)?;
    Ok(())
}
