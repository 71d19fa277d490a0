//! `Polygon`: the area bounded by a simple polygon (2D).

use numpy::PyArray2;
use pyo3::prelude::*;

use crate::input;
use crate::obstacle::spec::Spec;
use crate::obstacle::{field, Obstacle};
use crate::output::array2;

/// The area bounded by a simple polygon (2D only), not necessarily convex (the 2D counterpart
/// of :class:`TriangleMesh`): its gauge is ``1 + sd / inradius`` with ``sd`` the signed
/// distance to the boundary (negative inside).
///
/// Parameters
/// ----------
/// vertices : array_like
///     Shape (n, 2), n >= 3, in order, either way round, the closing edge implied; no two edges
///     may cross or touch but neighbours at their shared vertex.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> l = hs.Polygon([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]])
/// >>> l.contains([0.5, 1.5]), l.contains([1.5, 0.5]), l.contains([1.5, 1.5]), l.is_convex
/// (True, True, False, False)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct Polygon;

#[pymethods]
impl Polygon {
    #[new]
    fn new(vertices: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let py = vertices.py();
        let (vertices, _) = input::matrix(vertices, "vertices", None, Some(2))?;
        Ok(Obstacle::init(py, 2, Spec::Polygon { vertices })?.add_subclass(Polygon))
    }

    /// The vertices as given, shape (n, 2).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Polygon([[0, 0], [1, 0], [0, 1]]).vertices.shape
    /// (3, 2)
    #[getter]
    fn vertices<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        field!(slf, Polygon { vertices } => array2(slf.py(), vertices.clone(), 2))
    }
}
