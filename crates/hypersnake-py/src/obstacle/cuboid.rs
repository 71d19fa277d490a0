//! `Cuboid`: a rectangle (2D) or box (3D).

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::errors::invalid;
use crate::obstacle::rotation::{rotation2, rotation3, RawRotation};
use crate::obstacle::spec::Spec;
use crate::obstacle::{field, Obstacle};
use crate::output::{array2, flat};
use crate::{dim, input};

/// A rectangle (2D) or box (3D). Its gauge is ``max_i |(R^T (x - c))_i| / h_i``.
///
/// Parameters
/// ----------
/// centre : array_like
///     Shape (2,) or (3,); its length sets the dimension.
/// half_extents : array_like
///     Shape (dim,): the half-widths along the box's own axes, positive.
/// angle : float, optional
///     2D: the rotation in radians.
/// rotation : array_like, optional
///     3D: a quaternion ``[w, x, y, z]`` or a 3x3 rotation matrix, as for
///     :class:`Superellipsoid` (``None``: no rotation).
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> wall = hs.Cuboid(centre=[0.0, 2.0], half_extents=[3.0, 0.1], angle=0.0)
/// >>> wall.contains([2.9, 2.05]), wall.contains([0.0, 2.2])
/// (True, False)
/// >>> hs.Cuboid([0, 0, 0], [1, 2, 3], rotation=[1, 0, 0, 0]).half_extents
/// array([1., 2., 3.])
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct Cuboid;

#[pymethods]
impl Cuboid {
    #[new]
    #[pyo3(signature = (centre, half_extents, angle = None, rotation = None))]
    fn new(
        centre: &Bound<'_, PyAny>,
        half_extents: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = input::optional_angle)] angle: Option<f64>,
        rotation: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = centre.py();
        let centre = input::any_point(centre, "centre")?;
        let dim = centre.len();
        let half_extents = input::vector(half_extents, "half_extents", dim)?;
        let rotation = rotation.filter(|r| !r.is_none());
        let rotation = if dim == 2 {
            if rotation.is_some() {
                return Err(invalid(
                    py,
                    "rotation: a 3D rotation for a 2D cuboid; give angle (radians)",
                ));
            }
            rotation2(py, angle.unwrap_or(0.0))?
        } else {
            if angle.is_some() {
                return Err(invalid(
                    py,
                    "angle: a 2D rotation for a 3D cuboid; give rotation (a quaternion [w, x, y, z] or a 3x3 matrix)",
                ));
            }
            match rotation {
                Some(value) => rotation3(value, "rotation")?.raw(),
                None => nalgebra::UnitQuaternion::identity().raw(),
            }
        };
        let spec = Spec::Cuboid {
            centre,
            half_extents,
            rotation,
        };
        Ok(Obstacle::init(py, dim, spec)?.add_subclass(Cuboid))
    }

    /// The half-extents along the cuboid's own axes, shape (dim,).
    #[getter]
    fn half_extents<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray1<f64>> {
        field!(slf, Cuboid { half_extents } => flat(slf.py(), half_extents))
    }

    /// 2D: the rotation angle in radians (``None`` in 3D).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> round(hs.Cuboid([0, 0], [1, 1], angle=0.5).angle, 12)
    /// 0.5
    #[getter]
    fn angle(slf: &Bound<'_, Self>) -> Option<f64> {
        field!(slf, Cuboid { rotation } => (rotation.len() == 2).then(|| rotation[1].atan2(rotation[0])))
    }

    /// 3D: the rotation as a unit quaternion ``[w, x, y, z]``, shape (4,) (``None`` in 2D).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Cuboid([0, 0, 0], [1, 1, 1]).quaternion
    /// array([1., 0., 0., 0.])
    #[getter]
    fn quaternion<'py>(slf: &Bound<'py, Self>) -> Option<Bound<'py, PyArray1<f64>>> {
        field!(slf, Cuboid { rotation } => (rotation.len() == 4).then(|| flat(slf.py(), rotation)))
    }

    /// The corners, shape (4, 2) counter-clockwise in 2D or (8, 3) in 3D (corner ``k`` has
    /// sign ``+`` on axis ``i`` where bit ``i`` of ``k`` is set).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.Cuboid([0, 0], [2.0, 1.0]).corners
    /// array([[-2., -1.],
    ///        [ 2., -1.],
    ///        [ 2.,  1.],
    ///        [-2.,  1.]])
    #[getter]
    fn corners<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        let base = slf.as_super().get();
        let (values, dim) = dim!(&*base.core, o => {
            let half: Vec<f64> = field!(slf, Cuboid { half_extents } => half_extents.clone());
            let count = 1usize << hs::DIM;
            let order: Vec<usize> = if hs::DIM == 2 { vec![0, 1, 3, 2] } else { (0..count).collect() };
            let values: Vec<f64> = order
                .into_iter()
                .flat_map(|k| {
                    let local = hs::Vector::from_fn(|i, _| {
                        if k & (1 << i) == 0 { -half[i] } else { half[i] }
                    });
                    let world = o.pose() * hs::Point::from(local);
                    world.coords.iter().copied().collect::<Vec<f64>>()
                })
                .collect();
            (values, hs::DIM)
        });
        array2(slf.py(), values, dim)
    }
}
