//! `Ball`: a disc (2D) or ball (3D).

use pyo3::prelude::*;

use crate::input;
use crate::obstacle::spec::Spec;
use crate::obstacle::{field, Obstacle};

/// A disc (2D) or ball (3D). Its gauge is ``|x - c| / r``.
///
/// Parameters
/// ----------
/// centre : array_like
///     Shape (2,) or (3,); its length sets the dimension.
/// radius : float
///     Positive.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> post = hs.Ball(centre=[2.0, 0.0], radius=0.5)
/// >>> post.contains([2.2, 0.0]), post.gauge([[3.0, 0.0]])
/// (True, array([2.]))
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct Ball;

#[pymethods]
impl Ball {
    #[new]
    fn new(
        centre: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::radius)] radius: f64,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = centre.py();
        let centre = input::any_point(centre, "centre")?;
        let dim = centre.len();
        Ok(Obstacle::init(py, dim, Spec::Ball { centre, radius })?.add_subclass(Ball))
    }

    /// The radius.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Ball([0, 0, 0], 1.5).radius
    /// 1.5
    #[getter]
    fn radius(slf: &Bound<'_, Self>) -> f64 {
        field!(slf, Ball { radius } => *radius)
    }
}
