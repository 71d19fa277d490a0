//! `JointAngles`: a chain as joint angles (forward kinematics), and its pickle restorer.

use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::chain::Chain;
use crate::errors::{core_err, invalid};
use crate::kinds::AnglesKind;
use crate::obstacle::rotation::rotation3;
use crate::output::{array2, flat, points_array, reduce, restorer};
use crate::settings::{core_settings, LinkStepSettings};
use crate::{by_dim, dim, input, Dim};

/// A one-dimensional real array of any length.
fn array_1d(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let array = input::float_array(value, name, "an array of shape (n,)")?;
    if array.ndim() != 1 {
        return Err(invalid(
            value.py(),
            format!("{name}: expected shape (n,), got shape {:?}", array.shape()),
        ));
    }
    Ok(array.readonly().as_array().iter().copied().collect())
}

/// A base frame as Python gives it, read as the rotation of its dimension.
trait BaseFrame: Sized {
    /// `None`: no rotation.
    fn read(base: Option<&Bound<'_, PyAny>>) -> PyResult<Self>;
}

/// 2D: an angle in radians.
impl BaseFrame for nalgebra::UnitComplex<f64> {
    fn read(base: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let Some(base) = base else {
            return Ok(Self::identity());
        };
        let angle = input::real(base, "base")?;
        if !angle.is_finite() {
            return Err(invalid(
                base.py(),
                format!("base: is {angle}, expected a finite angle"),
            ));
        }
        Ok(Self::new(angle))
    }
}

/// 3D: a quaternion ``[w, x, y, z]`` or a rotation matrix.
impl BaseFrame for nalgebra::UnitQuaternion<f64> {
    fn read(base: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        match base {
            None => Ok(Self::identity()),
            Some(base) => rotation3(base, "base"),
        }
    }
}

/// A chain as joint angles: the head position, a base frame, the link lengths and the angles of
/// each link relative to the frame in front of it.
///
/// Link ``i`` points from joint ``i - 1`` to joint ``i``; its frame has that direction as first
/// axis, and the base frame stands in front of link 1.
///
/// - 2D: one angle per link, in (-pi, pi]: ``angles[0]`` is link 1's heading relative to the
///   base angle (with ``base=None``, its absolute heading), ``angles[i]`` the angle of link
///   ``i + 1`` relative to link ``i``, counter-clockwise positive.
/// - 3D: two angles per link, ``angles[i] = [bend, plane]``: in the frame in front, the link
///   direction is ``(cos bend, sin bend cos plane, sin bend sin plane)``, bend in [0, pi],
///   plane in (-pi, pi]; frames are carried by the minimal rotation between consecutive links
///   (parallel transport, no twist).
///
/// :meth:`positions` is the forward kinematics; the round trip holds to rounding (1e-12).
///
/// Parameters
/// ----------
/// head : array_like
///     Shape (2,) or (3,): joint 0; its length sets the dimension.
/// lengths : array_like
///     Shape (n,): the link lengths, positive.
/// angles : array_like
///     Shape (n,) in 2D, (n, 2) in 3D.
/// base : float or array_like, optional
///     2D: an angle in radians; 3D: a quaternion ``[w, x, y, z]`` or a rotation matrix
///     (``None``: no rotation).
///
/// Examples
/// --------
/// >>> import hypersnake as hs, numpy as np
/// >>> ja = hs.JointAngles.from_positions([[0, 0], [1, 0], [1, 1]])
/// >>> np.round(ja.angles, 12).tolist()
/// [0.0, 1.570796326795]
/// >>> bool(np.allclose(ja.positions(), [[0, 0], [1, 0], [1, 1]], atol=1e-15))
/// True
#[pyclass(frozen, module = "hypersnake._core")]
pub struct JointAngles {
    inner: AnglesKind,
}

#[pymethods]
impl JointAngles {
    /// From the head position (its shape gives the dimension), the link lengths (n,), the
    /// angles ((n,) in 2D, (n, 2) in 3D) and the base frame.
    #[new]
    #[pyo3(signature = (head, lengths, angles, base = None))]
    fn new(
        head: &Bound<'_, PyAny>,
        lengths: &Bound<'_, PyAny>,
        angles: &Bound<'_, PyAny>,
        base: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let py = head.py();
        let head = input::any_point(head, "head")?;
        let lengths = array_1d(lengths, "lengths")?;
        let inner = by_dim!(head.len() => {
            // One angle a link in 2D, two (bend, plane) in 3D.
            let angles = if hs::DIM == 2 {
                array_1d(angles, "angles")?
            } else {
                input::matrix(angles, "angles", Some(lengths.len()), Some(2))?.0
            };
            InDim(
                hs::kinematics::JointAngles::new(
                    hs::Point::from_slice(&head),
                    BaseFrame::read(base)?,
                    lengths,
                    angles,
                )
                .map_err(|e| core_err(py, &e))?,
            )
        });
        Ok(Self { inner })
    }

    /// The joint angles of a chain's joints.
    ///
    /// Parameters
    /// ----------
    /// points : array_like
    ///     Shape (n + 1, 2) or (n + 1, 3), head first; the lengths are the joints' distances,
    ///     which must be positive.
    /// base : float or array_like, optional
    ///     The base frame, as for the constructor.
    ///
    /// Returns
    /// -------
    /// JointAngles
    #[staticmethod]
    #[pyo3(signature = (points, base = None))]
    fn from_positions(
        points: &Bound<'_, PyAny>,
        base: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let py = points.py();
        let (values, dim) = input::matrix(points, "points", None, None)?;
        let inner = by_dim!(dim => InDim(
            hs::kinematics::JointAngles::from_positions(
                &input::points(&values),
                &BaseFrame::read(base)?,
            )
            .map_err(|e| core_err(py, &e))?,
        ));
        Ok(Self { inner })
    }

    /// The joint angles of ``chain``, keeping its exact link lengths.
    ///
    /// Parameters
    /// ----------
    /// chain : Chain
    /// base : float or array_like, optional
    ///     The base frame, as for the constructor.
    ///
    /// Returns
    /// -------
    /// JointAngles
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.JointAngles.from_chain(hs.Chain.straight([0, 0, 0], [0, 0, -1], 2.0, 2)).angles.shape
    /// (2, 2)
    #[staticmethod]
    #[pyo3(signature = (chain, base = None))]
    fn from_chain(chain: &Bound<'_, Chain>, base: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let py = chain.py();
        let chain = chain.get().snapshot(py)?;
        let inner = dim!(&chain.inner, c => InDim(
            hs::kinematics::JointAngles::from_chain(c, &BaseFrame::read(base)?)
                .map_err(|e| core_err(py, &e))?,
        ));
        Ok(Self { inner })
    }

    /// 2 or 3.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// The number of links.
    #[getter]
    fn links(&self) -> usize {
        dim!(&self.inner, a => a.lengths().len())
    }

    /// The head position, shape (dim,).
    #[getter]
    fn head<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        dim!(&self.inner, a => flat(py, a.head().coords.as_slice()))
    }

    /// The base frame: an angle (2D) or a quaternion ``[w, x, y, z]`` (3D).
    #[getter]
    fn base<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(match &self.inner {
            Dim::D2(a) => a.base().angle().into_pyobject(py)?.into_any(),
            Dim::D3(a) => {
                let q = a.base().coords;
                flat(py, &[q[3], q[0], q[1], q[2]]).into_any()
            }
        })
    }

    /// The link lengths from the head, shape (n,).
    #[getter]
    fn lengths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        dim!(&self.inner, a => flat(py, a.lengths()))
    }

    /// The angles: shape (n,) in 2D, (n, 2) ``[bend, plane]`` rows in 3D.
    #[getter]
    fn angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        match &self.inner {
            Dim::D2(a) => flat(py, a.angles()).into_any(),
            Dim::D3(a) => array2(py, a.angles().to_vec(), 2).into_any(),
        }
    }

    /// Forward kinematics: the joints, head first, shape (n + 1, dim).
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        dim!(&self.inner, a => points_array(py, &a.positions()))
    }

    /// The link frames as rotation matrices, shape (n, dim, dim): the first column of
    /// ``frames()[i]`` is link ``i + 1``'s direction.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.JointAngles([0, 0], [1.0], [0.0]).frames().tolist()
    /// [[[1.0, -0.0], [0.0, 1.0]]]
    fn frames<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let (values, n, dim) = dim!(&self.inner, a => {
            let frames = a.frames();
            let values: Vec<f64> = frames
                .iter()
                .flat_map(|f| {
                    let m = f.to_rotation_matrix().into_inner();
                    (0..hs::DIM).flat_map(move |r| (0..hs::DIM).map(move |c| m[(r, c)])).collect::<Vec<f64>>()
                })
                .collect();
            (values, frames.len(), hs::DIM)
        });
        let array = Array3::from_shape_vec((n, dim, dim), values)
            .map_err(|e| invalid(py, format!("frames: {e}")))?;
        Ok(array.into_pyarray(py))
    }

    /// The chain with these joints and exactly these lengths.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.JointAngles([0, 0], [1.0, 2.0], [0.0, 0.0]).to_chain().positions[-1].tolist()
    /// [3.0, 0.0]
    #[pyo3(signature = (settings = None))]
    fn to_chain(
        &self,
        py: Python<'_>,
        settings: Option<&Bound<'_, LinkStepSettings>>,
    ) -> PyResult<Chain> {
        let inner = dim!(&self.inner, a => {
            let mut chain = a.to_chain().map_err(|e| core_err(py, &e))?;
            if let Some(settings) = settings {
                let s = *settings.get();
                chain = chain.with_settings(core_settings!(s)).map_err(|e| core_err(py, &e))?;
            }
            InDim(chain)
        });
        Ok(Chain::new(inner, 0))
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        if let Dim::D2(a) = &self.inner {
            // The base angle, turned back into a rotation, may be an ulp off the one stored:
            // the rotation itself, for a copy bit for bit.
            let base = a.base();
            let args = (
                self.head(py),
                self.lengths(py),
                self.angles(py),
                (base.re, base.im),
            );
            return reduce(restorer(py, "_restore_joint_angles_2d")?, args);
        }
        reduce(
            py.get_type::<JointAngles>().into_any(),
            (
                self.head(py),
                self.lengths(py),
                self.angles(py),
                self.base(py)?,
            ),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "<JointAngles dim={} links={}>",
            self.inner.dim(),
            self.links()
        )
    }
}

/// Rebuilds 2D joint angles with the base rotation `(cos, sin)` as stored (used by pickling).
#[pyfunction]
#[pyo3(name = "_restore_joint_angles_2d")]
fn restore_joint_angles_2d(
    head: &Bound<'_, PyAny>,
    lengths: &Bound<'_, PyAny>,
    angles: &Bound<'_, PyAny>,
    base: (f64, f64),
) -> PyResult<JointAngles> {
    let py = head.py();
    let (re, im) = base;
    if (re * re + im * im - 1.0).abs() > 1e-12 || re.is_nan() || im.is_nan() {
        return Err(invalid(
            py,
            format!("base: expected a unit complex number (cos, sin), got ({re}, {im})"),
        ));
    }
    let head = input::vector(head, "head", 2)?;
    let inner = dim!(2 => hs::kinematics::JointAngles::new(
        hs::Point::from_slice(&head),
        hs::Rotation::new_unchecked(nalgebra::Complex::new(re, im)),
        array_1d(lengths, "lengths")?,
        array_1d(angles, "angles")?,
    ))
    .map_err(|e| core_err(py, &e))?;
    Ok(JointAngles {
        inner: Dim::D2(inner),
    })
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<JointAngles>()?;
    module.add_function(wrap_pyfunction!(restore_joint_angles_2d, module)?)?;
    Ok(())
}
