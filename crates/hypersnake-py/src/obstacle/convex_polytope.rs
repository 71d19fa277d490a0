//! `ConvexPolytope`: the convex hull of a point set.

use numpy::PyArray2;
use pyo3::prelude::*;

use crate::input;
use crate::obstacle::spec::Spec;
use crate::obstacle::{field, Obstacle};
use crate::output::array2;

/// The convex hull of a point set: a convex polygon (2D) or polyhedron (3D). Its centre is the
/// mean of the hull's vertices.
///
/// Parameters
/// ----------
/// points : array_like
///     Shape (n, 2) or (n, 3): at least dim + 1 points not all on one line (2D) or plane (3D);
///     points inside the hull are allowed and ignored.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> triangle = hs.ConvexPolytope([[0, 0], [3, 0], [0, 3], [0.5, 0.5]])
/// >>> triangle.contains([1.0, 1.0]), triangle.contains([2.0, 2.0]), triangle.dim
/// (True, False, 2)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct ConvexPolytope;

#[pymethods]
impl ConvexPolytope {
    #[new]
    fn new(points: &Bound<'_, PyAny>) -> PyResult<PyClassInitializer<Self>> {
        let py = points.py();
        let (points, dim) = input::matrix(points, "points", None, None)?;
        Ok(Obstacle::init(py, dim, Spec::ConvexPolytope { points })?.add_subclass(ConvexPolytope))
    }

    /// The points as given, shape (n, dim).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.ConvexPolytope([[0, 0], [1, 0], [0, 1]]).points.shape
    /// (3, 2)
    #[getter]
    fn points<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        let dim = slf.as_super().get().core.dim();
        field!(slf, ConvexPolytope { points } => array2(slf.py(), points.clone(), dim))
    }
}
