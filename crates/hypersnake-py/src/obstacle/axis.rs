//! The shapes about an axis segment: `Capsule` (both dimensions) and `Cylinder` (3D).

use numpy::PyArray1;
use pyo3::prelude::*;

use crate::errors::invalid;
use crate::input;
use crate::obstacle::spec::Spec;
use crate::obstacle::{field, Obstacle};
use crate::output::flat;

/// The points within ``radius`` of the segment from ``start`` to ``end``: a stadium in 2D, a
/// capsule in 3D (``start == end`` gives a ball). The obstacle of choice for a rod, a pipe or
/// another body of the same kind.
///
/// Parameters
/// ----------
/// start, end : array_like
///     Shape (2,) or (3,) each: the ends of the axis.
/// radius : float
///     Positive.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> rod = hs.Capsule(start=[0.0, 0.0], end=[4.0, 0.0], radius=0.5)
/// >>> rod.contains([4.4, 0.0]), float(rod.gauge([[2.0, 1.0]])[0])
/// (True, 2.0)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct Capsule;

#[pymethods]
impl Capsule {
    #[new]
    fn new(
        start: &Bound<'_, PyAny>,
        end: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::radius)] radius: f64,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = start.py();
        let start = input::any_point(start, "start")?;
        let dim = start.len();
        let end = input::vector(end, "end", dim)?;
        Ok(Obstacle::init(py, dim, Spec::Capsule { start, end, radius })?.add_subclass(Capsule))
    }

    /// One end of the axis, shape (dim,).
    #[getter]
    fn start<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        field!(slf, Capsule { start } => flat(slf.py(), start))
    }

    /// The other end of the axis, shape (dim,).
    #[getter]
    fn end<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        field!(slf, Capsule { end } => flat(slf.py(), end))
    }

    /// The radius about the axis.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Capsule([0, 0, 0], [0, 0, 1], 0.25).radius
    /// 0.25
    #[getter]
    fn radius(slf: &Bound<'_, Self>) -> f64 {
        field!(slf, Capsule { radius } => *radius)
    }
}

/// A solid circular cylinder (3D only).
///
/// Parameters
/// ----------
/// start, end : array_like
///     Shape (3,) each: the centres of its flat ends.
/// radius : float
///     Positive.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> pillar = hs.Cylinder(start=[0, 0, 0], end=[0, 0, 3], radius=0.5)
/// >>> pillar.contains([0.4, 0.0, 2.9]), pillar.contains([0.4, 0.0, 3.1])
/// (True, False)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct Cylinder;

#[pymethods]
impl Cylinder {
    #[new]
    fn new(
        start: &Bound<'_, PyAny>,
        end: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::radius)] radius: f64,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = start.py();
        let start = input::vector(start, "start", 3)
            .map_err(|e| invalid(py, format!("{} (a cylinder is 3D only)", e.value(py))))?;
        let end = input::vector(end, "end", 3)?;
        Ok(Obstacle::init(py, 3, Spec::Cylinder { start, end, radius })?.add_subclass(Cylinder))
    }

    /// The centre of one flat end, shape (3,).
    #[getter]
    fn start<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        field!(slf, Cylinder { start } => flat(slf.py(), start))
    }

    /// The centre of the other flat end, shape (3,).
    #[getter]
    fn end<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        field!(slf, Cylinder { end } => flat(slf.py(), end))
    }

    /// The radius.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Cylinder([0, 0, 0], [0, 0, 1], 0.25).radius
    /// 0.25
    #[getter]
    fn radius(slf: &Bound<'_, Self>) -> f64 {
        field!(slf, Cylinder { radius } => *radius)
    }
}
