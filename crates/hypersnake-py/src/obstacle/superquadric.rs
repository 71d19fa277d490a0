//! The superquadric classes, `Superellipse` (2D) and `Superellipsoid` (3D): the paper's eq. (8),
//! kept whole by the core (no spec of their own), pickled through their centre, semi-axes,
//! exponents and raw rotation.

use std::sync::Arc;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors::{core_err, invalid};
use crate::kinds::{CoreObstacle, ObstacleKind};
use crate::obstacle::rotation::{rotation3, RawRotation};
use crate::obstacle::spec::Spec;
use crate::obstacle::Obstacle;
use crate::output::{flat, reduce, restorer};
use crate::{by_dim, dim, input, Dim};

/// The parts every obstacle is rebuilt from, bit for bit: centre, semi-axes, exponents and the
/// raw rotation (a unit complex number `[re, im]` in 2D, a unit quaternion `[w, x, y, z]` in 3D).
fn obstacle_state(obstacle: &ObstacleKind) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    dim!(obstacle, o => (
        o.centre().coords.iter().copied().collect(),
        o.semi_axes().iter().copied().collect(),
        o.exponents().to_vec(),
        RawRotation::raw(&o.pose().rotation),
    ))
}

fn obstacle_reduce<'py>(py: Python<'py>, obstacle: &ObstacleKind) -> PyResult<Bound<'py, PyTuple>> {
    reduce(restorer(py, "_restore_obstacle")?, obstacle_state(obstacle))
}

/// Rebuilds an obstacle from [`obstacle_state`] (used by pickling).
#[pyfunction]
#[pyo3(name = "_restore_obstacle")]
pub fn restore_obstacle(
    py: Python<'_>,
    centre: Vec<f64>,
    semi_axes: Vec<f64>,
    exponents: Vec<f64>,
    rotation: Vec<f64>,
) -> PyResult<Py<PyAny>> {
    let bad = || invalid(py, "_restore_obstacle: inconsistent obstacle state");
    // The rotation is taken as it is (bit for bit), so it must be a unit one: a pickle made by
    // hand with another would give a wrong gauge, not an error.
    let norm = rotation.iter().map(|v| v * v).sum::<f64>().sqrt();
    if (norm - 1.0).abs() > 1e-12 || norm.is_nan() {
        return Err(invalid(
            py,
            format!(
                "_restore_obstacle: rotation {rotation:?} is not a unit rotation (norm {norm})"
            ),
        ));
    }
    let dim = match (
        centre.len(),
        semi_axes.len(),
        exponents.len(),
        rotation.len(),
    ) {
        (2, 2, 1, 2) => 2,
        (3, 3, 2, 4) => 3,
        _ => return Err(bad()),
    };
    by_dim!(dim => {
        let pose = hs::Isometry::from_parts(
            hs::Vector::from_column_slice(&centre).into(),
            <hs::Rotation as RawRotation>::from_raw(&rotation),
        );
        let exponents =
            hs::math::Exponents::try_from(exponents.as_slice()).expect("lengths checked");
        let inner = hs::Superquadric::new(pose, hs::Vector::from_column_slice(&semi_axes), exponents)
            .map_err(|e| core_err(py, &e))?;
        Obstacle::object(py, InDim(inner.into()), Arc::new(Spec::Superquadric))
    })
}

/// A superellipse obstacle (2D), the paper's eq. (8):
/// ``|x'/a1|^(2/eps) + |y'/a2|^(2/eps) <= 1`` in its own frame.
///
/// Parameters
/// ----------
/// centre : array_like
///     Shape (2,).
/// semi_axes : array_like
///     Shape (2,): ``[a1, a2]``, positive.
/// exponent : float
///     eps in (0, 1]: 1 is an ellipse, small values give a rounded rectangle.
/// angle : float
///     The rotation about ``centre``, radians.
///
/// Raises
/// ------
/// InvalidInputError
///     Naming the parameter that is out of range.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> block = hs.Superellipse(centre=[3.0, 0.0], semi_axes=[1.0, 0.5], exponent=0.2, angle=0.3)
/// >>> block.contains([3.0, 0.1]), round(float(block.gauge([[5.0, 0.0]])[0]), 3) > 1
/// (True, True)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
#[derive(Clone)]
pub struct Superellipse {
    pub inner: dim!(type 2 Superquadric),
}

#[pymethods]
impl Superellipse {
    #[new]
    #[pyo3(signature = (centre, semi_axes, exponent, angle = 0.0))]
    fn new(
        centre: &Bound<'_, PyAny>,
        semi_axes: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::exponent)] exponent: f64,
        #[pyo3(from_py_with = input::angle)] angle: f64,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = centre.py();
        let centre = input::vector(centre, "centre", 2)?;
        let semi_axes = input::vector(semi_axes, "semi_axes", 2)?;
        let inner = dim!(2 => hs::Superquadric::superellipse(
            hs::Point::from_slice(&centre),
            angle,
            [semi_axes[0], semi_axes[1]],
            exponent,
        ))
        .map_err(|e| core_err(py, &e))?;
        Ok(superquadric_base(Dim::D2(inner.into())).add_subclass(Self { inner }))
    }

    /// The semi-axes ``[a1, a2]``, shape (2,).
    #[getter]
    fn semi_axes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        flat(py, self.inner.semi_axes().as_slice())
    }

    /// The exponent eps in (0, 1].
    #[getter]
    fn exponent(&self) -> f64 {
        self.inner.exponents()[0]
    }

    /// The rotation angle in radians.
    #[getter]
    fn angle(&self) -> f64 {
        self.inner.pose().rotation.angle()
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        obstacle_reduce(py, &Dim::D2(self.inner))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Superellipse>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        let c = self.inner.centre();
        let a = self.inner.semi_axes();
        format!(
            "Superellipse(centre=[{}, {}], semi_axes=[{}, {}], exponent={}, angle={})",
            c.x,
            c.y,
            a.x,
            a.y,
            self.exponent(),
            self.angle()
        )
    }
}

/// A superellipsoid obstacle (3D), the paper's eq. (8):
/// ``(|x'/a1|^(2/eps1) + |y'/a2|^(2/eps1))^(eps1/eps2) + |z'/a3|^(2/eps2) <= 1`` in its own frame.
///
/// Parameters
/// ----------
/// centre : array_like
///     Shape (3,).
/// semi_axes : array_like
///     Shape (3,): ``[a1, a2, a3]``, positive.
/// exponents : array_like
///     ``[eps1, eps2]``, each in (0, 1].
/// rotation : array_like, optional
///     A quaternion ``[w, x, y, z]`` (normalised) or a 3x3 rotation matrix; ``None``: no
///     rotation.
///
/// Raises
/// ------
/// InvalidInputError
///     Naming the parameter that is out of range.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> cylinder = hs.Superellipsoid([0, 0, 5], [1, 1, 3], [1.0, 0.1])
/// >>> cylinder.contains([0.0, 0.9, 7.5])
/// True
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
#[derive(Clone)]
pub struct Superellipsoid {
    pub inner: dim!(type 3 Superquadric),
}

#[pymethods]
impl Superellipsoid {
    #[new]
    #[pyo3(signature = (centre, semi_axes, exponents, rotation = None))]
    fn new(
        centre: &Bound<'_, PyAny>,
        semi_axes: &Bound<'_, PyAny>,
        exponents: &Bound<'_, PyAny>,
        rotation: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = centre.py();
        let centre = input::vector(centre, "centre", 3)?;
        let semi_axes = input::vector(semi_axes, "semi_axes", 3)?;
        let exponents = input::vector(exponents, "exponents", 2)?;
        let rotation = match rotation {
            Some(value) if !value.is_none() => rotation3(value, "rotation")?,
            _ => nalgebra::UnitQuaternion::identity(),
        };
        let inner = dim!(3 => hs::Superquadric::superellipsoid(
            hs::Point::from_slice(&centre),
            rotation,
            [semi_axes[0], semi_axes[1], semi_axes[2]],
            [exponents[0], exponents[1]],
        ))
        .map_err(|e| core_err(py, &e))?;
        Ok(superquadric_base(Dim::D3(inner.into())).add_subclass(Self { inner }))
    }

    /// The semi-axes ``[a1, a2, a3]``, shape (3,).
    #[getter]
    fn semi_axes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        flat(py, self.inner.semi_axes().as_slice())
    }

    /// The exponents ``[eps1, eps2]``, shape (2,).
    #[getter]
    fn exponents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        flat(py, self.inner.exponents())
    }

    /// The rotation as a unit quaternion ``[w, x, y, z]``, shape (4,).
    #[getter]
    fn quaternion<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let q = self.inner.pose().rotation.coords;
        flat(py, &[q[3], q[0], q[1], q[2]])
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        obstacle_reduce(py, &Dim::D3(self.inner))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Superellipsoid>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        let c = self.inner.centre();
        let a = self.inner.semi_axes();
        let e = self.inner.exponents();
        let q = self.inner.pose().rotation.coords;
        format!(
            "Superellipsoid(centre=[{}, {}, {}], semi_axes=[{}, {}, {}], exponents=[{}, {}], rotation=[{}, {}, {}, {}])",
            c.x, c.y, c.z, a.x, a.y, a.z, e[0], e[1], q[3], q[0], q[1], q[2]
        )
    }
}

/// The base part of a superquadric's Python object.
fn superquadric_base(core: CoreObstacle) -> PyClassInitializer<Obstacle> {
    PyClassInitializer::from(Obstacle {
        core: Arc::new(core),
        spec: Arc::new(Spec::Superquadric),
    })
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<Superellipse>()?;
    module.add_class::<Superellipsoid>()?;
    module.add_function(wrap_pyfunction!(restore_obstacle, module)?)?;
    Ok(())
}
