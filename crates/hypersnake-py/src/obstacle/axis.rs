//! The shapes about an axis segment: `Capsule` (both dimensions) and `Cylinder` (3D), one
//! class each from [`axis_shape!`]: the same parameters and properties, their own docs.

use numpy::PyArray1;
use pyo3::prelude::*;

use crate::errors::invalid;
use crate::input;
use crate::obstacle::spec::Spec;
use crate::obstacle::{field, Obstacle};
use crate::output::flat;

/// A shape class of `start`, `end` and `radius` (its `Spec` variant of the same name): the
/// class docs, the docs of its three properties, and how its constructor reads `start` and
/// `end` into `(start, end, dim)`.
macro_rules! axis_shape {
    (
        $(#[doc = $class_doc:literal])*
        $class:ident,
        start: $(#[doc = $start_doc:literal])*,
        end: $(#[doc = $end_doc:literal])*,
        radius: $(#[doc = $radius_doc:literal])*,
        read: |$py:ident, $start:ident, $end:ident| $read:block
    ) => {
        $(#[doc = $class_doc])*
        #[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
        pub struct $class;

        #[pymethods]
        impl $class {
            #[new]
            fn new(
                $start: &Bound<'_, PyAny>,
                $end: &Bound<'_, PyAny>,
                #[pyo3(from_py_with = input::radius)] radius: f64,
            ) -> PyResult<PyClassInitializer<Self>> {
                let $py = $start.py();
                let (start, end, dim): (Vec<f64>, Vec<f64>, usize) = $read;
                let spec = Spec::$class { start, end, radius };
                Ok(Obstacle::init($py, dim, spec)?.add_subclass($class))
            }

            $(#[doc = $start_doc])*
            #[getter]
            fn start<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
                field!(slf, $class { start } => flat(slf.py(), start))
            }

            $(#[doc = $end_doc])*
            #[getter]
            fn end<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
                field!(slf, $class { end } => flat(slf.py(), end))
            }

            $(#[doc = $radius_doc])*
            #[getter]
            fn radius(slf: &Bound<'_, Self>) -> f64 {
                field!(slf, $class { radius } => *radius)
            }
        }
    };
}

axis_shape! {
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
    Capsule,
    start: /// One end of the axis, shape (dim,).
    ,
    end: /// The other end of the axis, shape (dim,).
    ,
    radius:
    /// The radius about the axis.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Capsule([0, 0, 0], [0, 0, 1], 0.25).radius
    /// 0.25
    ,
    read: |py, start, end| {
        let start = input::any_point(start, "start")?;
        let dim = start.len();
        (start, input::vector(end, "end", dim)?, dim)
    }
}

axis_shape! {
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
    Cylinder,
    start: /// The centre of one flat end, shape (3,).
    ,
    end: /// The centre of the other flat end, shape (3,).
    ,
    radius:
    /// The radius.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Cylinder([0, 0, 0], [0, 0, 1], 0.25).radius
    /// 0.25
    ,
    read: |py, start, end| {
        let start = input::vector(start, "start", 3)
            .map_err(|e| invalid(py, format!("{} (a cylinder is 3D only)", e.value(py))))?;
        (start, input::vector(end, "end", 3)?, 3)
    }
}
