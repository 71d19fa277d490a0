//! `TriangleMesh`: the solid bounded by a closed triangle mesh (3D), and its indices read in.

use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::errors::invalid;
use crate::input;
use crate::obstacle::spec::Spec;
use crate::obstacle::{field, Obstacle};
use crate::output::array2;

/// Triangle indices: an integer array of shape (m, 3), each in [0, 2**32).
fn triangle_indices(value: &Bound<'_, PyAny>) -> PyResult<Vec<u32>> {
    let py = value.py();
    let describe = |detail: String| {
        invalid(
            py,
            format!("triangles: expected an integer array of shape (m, 3), {detail}"),
        )
    };
    let array = input::as_array(value, describe)?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u") {
        let dtype = array.getattr("dtype")?.str()?.to_string();
        return Err(describe(format!("got dtype {dtype}")));
    }
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if shape.len() != 2 || shape[1] != 3 {
        return Err(describe(format!("got shape {shape:?}")));
    }
    let wide = array.call_method1("astype", ("int64",))?;
    let wide = wide.cast_into::<numpy::PyArrayDyn<i64>>()?;
    let values: Vec<i64> = wide.readonly().as_array().iter().copied().collect();
    values
        .iter()
        .enumerate()
        .map(|(k, &v)| {
            u32::try_from(v).map_err(|_| {
                describe(format!(
                    "triangles[{}, {}] is {v} (indices are in [0, number of vertices))",
                    k / 3,
                    k % 3
                ))
            })
        })
        .collect()
}

/// The solid bounded by a closed triangle mesh (3D only).
///
/// Every edge must be shared by exactly two triangles running it in opposite directions (a
/// closed, consistently wound surface); a mesh wound inward is turned outward. It need not be
/// convex: its gauge is ``1 + sd / inradius`` with ``sd`` the signed distance to the surface
/// (negative inside), and the link step's direction is then clear but not always the nearest
/// clear one. :meth:`from_file` reads one from an STL, OBJ or PLY file.
///
/// Parameters
/// ----------
/// vertices : array_like
///     Shape (n, 3).
/// triangles : array_like
///     Integers, shape (m, 3): indices into ``vertices``.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> tetrahedron = hs.TriangleMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
/// ...                               [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
/// >>> tetrahedron.contains([0.1, 0.1, 0.1]), tetrahedron.contains([0.5, 0.5, 0.5])
/// (True, False)
#[pyclass(extends = Obstacle, frozen, module = "hypersnake._core")]
pub struct TriangleMesh;

#[pymethods]
impl TriangleMesh {
    #[new]
    fn new(
        vertices: &Bound<'_, PyAny>,
        triangles: &Bound<'_, PyAny>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let py = vertices.py();
        let (vertices, _) = input::matrix(vertices, "vertices", None, Some(3))?;
        let triangles = triangle_indices(triangles)?;
        let spec = Spec::TriangleMesh {
            vertices,
            triangles,
        };
        Ok(Obstacle::init(py, 3, spec)?.add_subclass(TriangleMesh))
    }

    /// Reads a closed triangle mesh from a file (STL, OBJ, PLY and the other formats trimesh
    /// reads, the optional extra ``hypersnake[mesh]``), the vertices a format repeats per facet
    /// (STL) merged.
    ///
    /// Parameters
    /// ----------
    /// path : path-like
    ///     The mesh file.
    ///
    /// Returns
    /// -------
    /// TriangleMesh
    ///
    /// Raises
    /// ------
    /// ImportError
    ///     Without trimesh, naming the extra to install.
    /// InvalidInputError
    ///     Naming the file when it cannot be read as one closed mesh.
    #[staticmethod]
    fn from_file<'py>(path: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        path.py()
            .import("hypersnake._meshes")?
            .call_method1("read_mesh", (path,))
    }

    /// The vertices as given, shape (n, 3).
    #[getter]
    fn vertices<'py>(slf: &Bound<'py, Self>) -> Bound<'py, PyArray2<f64>> {
        field!(slf, TriangleMesh { vertices } => array2(slf.py(), vertices.clone(), 3))
    }

    /// The triangles as given (before any turning outward), int64 of shape (m, 3).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.TriangleMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
    /// ...                 [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]).triangles.shape
    /// (4, 3)
    #[getter]
    fn triangles<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let values: Vec<i64> = field!(slf, TriangleMesh { triangles } => triangles.iter().map(|&t| i64::from(t)).collect());
        let rows = values.len() / 3;
        Ok(numpy::ndarray::Array2::from_shape_vec((rows, 3), values)
            .expect("whole triangles")
            .into_pyarray(slf.py()))
    }
}
