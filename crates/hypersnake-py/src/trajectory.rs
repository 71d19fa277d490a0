//! `Trajectory`: the result of a simulation, every joint at every step and what each step did.

use numpy::ndarray::{Array2, Array3};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors::invalid;
use crate::output::{reduce, results};

/// A trajectory of either dimension with the dimension taken out, ready for numpy.
#[derive(Clone)]
pub struct RawTrajectory {
    pub(crate) dim: usize,
    pub(crate) links: usize,
    pub(crate) positions: Vec<f64>,
    pub(crate) lengths: Vec<f64>,
    pub(crate) links_in_contact: Vec<u32>,
    pub(crate) min_clearance: Vec<f64>,
    pub(crate) iterations: Vec<u32>,
    pub(crate) fallbacks: Vec<u32>,
    pub(crate) link_contacts: Vec<u8>,
}

impl RawTrajectory {
    /// Steps recorded.
    pub(crate) fn steps(&self) -> usize {
        self.links_in_contact.len()
    }

    /// Appends the steps of `next`, which starts where this one ends (its row 0 is this one's
    /// last row, and is dropped).
    pub(crate) fn extend(&mut self, next: RawTrajectory) {
        let row = (self.links + 1) * self.dim;
        self.positions.extend_from_slice(&next.positions[row..]);
        self.links_in_contact.extend(next.links_in_contact);
        self.min_clearance.extend(next.min_clearance);
        self.iterations.extend(next.iterations);
        self.fallbacks.extend(next.fallbacks);
        self.link_contacts.extend(next.link_contacts);
    }

    /// Keeps the first `steps` steps.
    pub(crate) fn truncate(&mut self, steps: usize) {
        self.positions
            .truncate((steps + 1) * (self.links + 1) * self.dim);
        self.links_in_contact.truncate(steps);
        self.min_clearance.truncate(steps);
        self.iterations.truncate(steps);
        self.fallbacks.truncate(steps);
        self.link_contacts.truncate(steps * self.links);
    }
}

macro_rules! raw_trajectory {
    ($trajectory:expr, $lengths:expr) => {{
        let trajectory: hs::Trajectory = $trajectory;
        let links = trajectory.links();
        let (positions, reports, link_contacts) = trajectory.into_parts();
        RawTrajectory {
            dim: hs::DIM,
            links,
            positions,
            lengths: $lengths.to_vec(),
            links_in_contact: reports.iter().map(|r| r.links_in_contact).collect(),
            min_clearance: reports.iter().map(|r| r.min_clearance).collect(),
            iterations: reports.iter().map(|r| r.iterations).collect(),
            fallbacks: reports.iter().map(|r| r.fallbacks).collect(),
            link_contacts,
        }
    }};
}
pub(crate) use raw_trajectory as raw_trajectory_of;

/// The result of :func:`simulate`: every joint at every step and what each step did.
///
/// Its arrays are handed over from Rust without a copy. Save it with :meth:`save` (``.npz``,
/// read back by :meth:`load`), or turn it into an :class:`xarray.Dataset` with
/// :meth:`to_xarray`. Picklable.
///
/// Parameters
/// ----------
/// positions : array_like
///     Shape (steps + 1, links + 1, dim): every joint at every step, row 0 the chain before the
///     first head move.
/// lengths : array_like
///     Shape (links,): the link lengths.
/// links_in_contact, iterations, fallbacks : array_like
///     Shape (steps,), unsigned integers: per step, the links touching an obstacle, the solver's
///     iterations and the links solved by the fallback.
/// min_clearance : array_like
///     Shape (steps,): per step, the smallest clearance the solver reported (inf where nothing
///     is near the body).
/// link_contacts : array_like
///     Shape (steps, links), uint8: obstacles touching each link's follower after each step.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 2)
/// >>> result = hs.simulate(hs.Scene([], dim=2), chain, [[0.1, 0], [0.2, 0]])
/// >>> result.positions.shape, result.steps, result.min_clearance.dtype
/// ((3, 3, 2), 2, dtype('float64'))
#[pyclass(frozen, module = "hypersnake._core")]
pub struct Trajectory {
    /// float64 (steps + 1, links + 1, dim): every joint at every step.
    #[pyo3(get)]
    pub(crate) positions: Py<PyArray3<f64>>,
    /// float64 (links,): the link lengths.
    #[pyo3(get)]
    lengths: Py<PyArray1<f64>>,
    /// uint32 (steps,): links touching an obstacle after each step.
    #[pyo3(get)]
    links_in_contact: Py<PyArray1<u32>>,
    /// float64 (steps,): the smallest clearance ``g - 1`` of any joint after each step.
    #[pyo3(get)]
    min_clearance: Py<PyArray1<f64>>,
    /// uint32 (steps,): solver iterations of each step.
    #[pyo3(get)]
    iterations: Py<PyArray1<u32>>,
    /// uint32 (steps,): links solved by the fallback in each step.
    #[pyo3(get)]
    fallbacks: Py<PyArray1<u32>>,
    /// uint8 (steps, links): obstacles touching each link's follower after each step.
    #[pyo3(get)]
    link_contacts: Py<PyArray2<u8>>,
    steps: usize,
    links: usize,
    dim: usize,
}

/// The array, made read-only: a result is not to be written over by accident (a caller who
/// wants to change it copies it).
fn read_only<'py, T>(array: Bound<'py, T>) -> PyResult<Bound<'py, T>>
where
    Bound<'py, T>: std::ops::Deref<Target = Bound<'py, PyAny>>,
{
    array.call_method1("setflags", (false,))?;
    Ok(array)
}

impl Trajectory {
    pub(crate) fn from_raw(py: Python<'_>, raw: RawTrajectory) -> PyResult<Self> {
        let steps = raw.links_in_contact.len();
        let shape = (steps + 1, raw.links + 1, raw.dim);
        let positions = Array3::from_shape_vec(shape, raw.positions)
            .expect("a trajectory holds (steps + 1) x (links + 1) x dim positions")
            .into_pyarray(py);
        let link_contacts = Array2::from_shape_vec((steps, raw.links), raw.link_contacts)
            .expect("a trajectory holds steps x links contact counts")
            .into_pyarray(py);
        Ok(Self {
            positions: read_only(positions)?.unbind(),
            lengths: read_only(raw.lengths.into_pyarray(py))?.unbind(),
            links_in_contact: read_only(raw.links_in_contact.into_pyarray(py))?.unbind(),
            min_clearance: read_only(raw.min_clearance.into_pyarray(py))?.unbind(),
            iterations: read_only(raw.iterations.into_pyarray(py))?.unbind(),
            fallbacks: read_only(raw.fallbacks.into_pyarray(py))?.unbind(),
            link_contacts: read_only(link_contacts)?.unbind(),
            steps,
            links: raw.links,
            dim: raw.dim,
        })
    }
}

fn contiguous<'py>(
    value: &Bound<'py, PyAny>,
    name: &str,
    dtype: &str,
    shape: &[Option<usize>],
) -> PyResult<Bound<'py, PyAny>> {
    let py = value.py();
    let expected: Vec<String> = shape
        .iter()
        .map(|s| s.map_or(String::from("n"), |v| v.to_string()))
        .collect();
    let expected = format!("an array of shape ({})", expected.join(", "));
    let np = py.import("numpy")?;
    let raw = np
        .call_method1("asarray", (value,))
        .map_err(|e| invalid(py, format!("{name}: expected {expected} of {dtype} ({e})")))?;
    let kind: String = raw.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u" | "f") {
        return Err(invalid(
            py,
            format!(
                "{name}: expected {expected} of {dtype}, got dtype {}",
                raw.getattr("dtype")?.str()?
            ),
        ));
    }
    // A copy, whatever was given: the trajectory owns its arrays (read-only), and a caller
    // who goes on writing into the one they passed changes nothing in it.
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("dtype", dtype)?;
    kwargs.set_item("order", "C")?;
    kwargs.set_item("copy", true)?;
    let array = np
        .call_method("array", (&raw,), Some(&kwargs))
        .map_err(|e| invalid(py, format!("{name}: expected {expected} of {dtype} ({e})")))?;
    // `ascontiguousarray` casts unsafely (-1 to 4294967295 in uint32, 1.5 to 1): counts must
    // survive the cast. (Floats are checked for finiteness by the caller.)
    let kept = dtype == "float64"
        || np
            .call_method1("array_equal", (&array, &raw))?
            .extract::<bool>()?;
    if !kept {
        return Err(invalid(
            py,
            format!("{name}: expected {expected} of {dtype}, got values that {dtype} cannot hold"),
        ));
    }
    let actual: Vec<usize> = array.getattr("shape")?.extract()?;
    let matches = actual.len() == shape.len()
        && actual
            .iter()
            .zip(shape)
            .all(|(a, s)| s.is_none_or(|s| *a == s));
    if !matches {
        return Err(invalid(
            py,
            format!("{name}: expected {expected}, got shape {actual:?}"),
        ));
    }
    Ok(array)
}

#[pymethods]
impl Trajectory {
    /// Rebuilds a trajectory from its arrays (as pickling does); shapes are checked.
    #[new]
    #[pyo3(signature = (positions, lengths, links_in_contact, min_clearance, iterations, fallbacks, link_contacts))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        positions: &Bound<'_, PyAny>,
        lengths: &Bound<'_, PyAny>,
        links_in_contact: &Bound<'_, PyAny>,
        min_clearance: &Bound<'_, PyAny>,
        iterations: &Bound<'_, PyAny>,
        fallbacks: &Bound<'_, PyAny>,
        link_contacts: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let py = positions.py();
        let positions = contiguous(positions, "positions", "float64", &[None, None, None])?
            .cast_into::<PyArray3<f64>>()?;
        let shape = positions.shape().to_vec();
        let (steps, links, dim) = (
            shape[0].saturating_sub(1),
            shape[1].saturating_sub(1),
            shape[2],
        );
        if shape[0] == 0 || shape[1] < 2 || !(dim == 2 || dim == 3) {
            return Err(invalid(
                py,
                format!("positions: expected shape (steps + 1, links + 1, 2 or 3) with links >= 1, got {shape:?}"),
            ));
        }
        let finite =
            |array: &Bound<'_, PyAny>, name: &str, infinity_allowed: bool| -> PyResult<()> {
                // Contiguous float64 already (`contiguous`): read in place.
                let array = array.cast::<PyArrayDyn<f64>>()?.readonly();
                let values = array.as_slice()?;
                match values
                    .iter()
                    .position(|v| !(v.is_finite() || (infinity_allowed && *v == f64::INFINITY)))
                {
                    Some(index) => Err(invalid(
                        py,
                        format!(
                            "{name}: value {} at flat index {index} is not a finite number",
                            values[index]
                        ),
                    )),
                    None => Ok(()),
                }
            };
        finite(positions.as_any(), "positions", false)?;
        let per_step = |value, name, dtype| contiguous(value, name, dtype, &[Some(steps)]);
        let lengths = contiguous(lengths, "lengths", "float64", &[Some(links)])?;
        finite(&lengths, "lengths", false)?;
        let lengths = lengths.cast_into::<PyArray1<f64>>()?;
        if let Some((index, value)) = lengths
            .readonly()
            .as_array()
            .iter()
            .enumerate()
            .find(|(_, v)| **v <= 0.0)
        {
            return Err(invalid(
                py,
                format!("lengths: value {value} at index {index} is not positive"),
            ));
        }
        // A step with nothing near has infinite clearance; NaN is no clearance.
        let min_clearance = per_step(min_clearance, "min_clearance", "float64")?;
        finite(&min_clearance, "min_clearance", true)?;
        Ok(Self {
            lengths: read_only(lengths)?.unbind(),
            links_in_contact: read_only(
                per_step(links_in_contact, "links_in_contact", "uint32")?
                    .cast_into::<PyArray1<u32>>()?,
            )?
            .unbind(),
            min_clearance: read_only(min_clearance.cast_into::<PyArray1<f64>>()?)?.unbind(),
            iterations: read_only(
                per_step(iterations, "iterations", "uint32")?.cast_into::<PyArray1<u32>>()?,
            )?
            .unbind(),
            fallbacks: read_only(
                per_step(fallbacks, "fallbacks", "uint32")?.cast_into::<PyArray1<u32>>()?,
            )?
            .unbind(),
            link_contacts: read_only(
                contiguous(
                    link_contacts,
                    "link_contacts",
                    "uint8",
                    &[Some(steps), Some(links)],
                )?
                .cast_into::<PyArray2<u8>>()?,
            )?
            .unbind(),
            positions: read_only(positions)?.unbind(),
            steps,
            links,
            dim,
        })
    }

    /// Steps recorded (``positions.shape[0] - 1``).
    #[getter]
    fn steps(&self) -> usize {
        self.steps
    }

    /// Links of the chain.
    #[getter]
    fn links(&self) -> usize {
        self.links
    }

    /// 2 or 3.
    #[getter]
    fn dim(&self) -> usize {
        self.dim
    }

    /// The largest relative link-length error ``|len - l| / l`` over every link and step.
    ///
    /// Returns
    /// -------
    /// float
    ///     0 for a perfect body; NaN if a position was overwritten with NaN.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> scene, chain, path = hs.paper_experiment_2d()
    /// >>> hs.simulate(scene, chain, path[:50]).max_link_length_error() < 1e-12
    /// True
    fn max_link_length_error(&self, py: Python<'_>) -> f64 {
        let positions = self.positions.bind(py).readonly();
        let positions = positions.as_array();
        let lengths = self.lengths.bind(py).readonly();
        let lengths = lengths.as_array();
        let mut worst: f64 = 0.0;
        for step in positions.outer_iter() {
            for (link, &length) in lengths.iter().enumerate() {
                let a = step.row(link);
                let b = step.row(link + 1);
                let actual = a
                    .iter()
                    .zip(b.iter())
                    .map(|(x, y)| (y - x) * (y - x))
                    .sum::<f64>()
                    .sqrt();
                let error = (actual - length).abs() / length;
                // NaN (positions written over after the fact) must show, not vanish in `max`.
                if error.is_nan() || error > worst {
                    worst = error;
                }
                if worst.is_nan() {
                    return worst;
                }
            }
        }
        worst
    }

    /// Writes the trajectory to a NumPy ``.npz`` file, compressed (see :meth:`load`).
    ///
    /// The file holds one array per field of the trajectory, its format and the package version,
    /// and ``attrs`` as JSON: ``numpy.load`` reads it without pickles.
    ///
    /// Parameters
    /// ----------
    /// file : str, path-like or binary file
    ///     Where to write; NumPy appends ``.npz`` to a path without it.
    /// attrs : dict, optional
    ///     JSON-able values to keep with the trajectory (a seed, a scene's name, an error).
    ///
    /// Raises
    /// ------
    /// InvalidInputError
    ///     When ``attrs`` is not JSON-able.
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs, tempfile, os
    /// >>> scene, chain, path = hs.paper_experiment_2d()
    /// >>> result = hs.simulate(scene, chain, path[:20])
    /// >>> with tempfile.TemporaryDirectory() as d:
    /// ...     result.save(os.path.join(d, "run.npz"), attrs={"seed": 1})
    /// ...     again, attrs = hs.Trajectory.load(os.path.join(d, "run.npz"), attrs=True)
    /// >>> bool((again.positions == result.positions).all()), attrs
    /// (True, {'seed': 1})
    #[pyo3(signature = (file, *, attrs = None))]
    fn save(
        slf: &Bound<'_, Self>,
        file: &Bound<'_, PyAny>,
        attrs: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        results(slf.py())?.call_method1("save_trajectory", (slf, file, attrs))?;
        Ok(())
    }

    /// Reads a trajectory written by :meth:`save`.
    ///
    /// Parameters
    /// ----------
    /// file : str, path-like or binary file
    ///     The ``.npz`` file.
    /// attrs : bool
    ///     Whether to return the file's ``attrs`` too.
    ///
    /// Returns
    /// -------
    /// Trajectory, or (Trajectory, dict) with ``attrs=True``
    ///     The trajectory, bit for bit as saved.
    ///
    /// Raises
    /// ------
    /// InvalidInputError
    ///     When the file cannot be read or is not a hypersnake trajectory.
    #[staticmethod]
    #[pyo3(signature = (file, *, attrs = false))]
    fn load<'py>(file: &Bound<'py, PyAny>, attrs: bool) -> PyResult<Bound<'py, PyAny>> {
        results(file.py())?.call_method1("load_trajectory", (file, attrs))
    }

    /// The trajectory as an :class:`xarray.Dataset` (needs the optional ``xarray``).
    ///
    /// ``positions`` is over (``step``, ``joint``, ``axis``), step 0 the chain before the first
    /// move; the per-step reports (``links_in_contact``, ``min_clearance``, ``iterations``,
    /// ``fallbacks``, ``link_contacts``) are over ``move``, 1 to steps, the step each reports on;
    /// ``lengths`` over ``link``. Write it with ``to_zarr`` or ``to_netcdf``.
    ///
    /// Parameters
    /// ----------
    /// attrs : dict, optional
    ///     JSON-able values added to the dataset's ``attrs``.
    ///
    /// Returns
    /// -------
    /// xarray.Dataset
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> scene, chain, path = hs.paper_experiment_2d()
    /// >>> data = hs.simulate(scene, chain, path[:20]).to_xarray()
    /// >>> data["positions"].dims, data.sizes["move"]
    /// (('step', 'joint', 'axis'), 20)
    #[pyo3(signature = (*, attrs = None))]
    fn to_xarray<'py>(
        slf: &Bound<'py, Self>,
        attrs: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        results(slf.py())?.call_method1("trajectory_to_xarray", (slf, attrs))
    }

    fn _repr_html_(slf: &Bound<'_, Self>) -> PyResult<String> {
        results(slf.py())?
            .call_method1("trajectory_html", (slf,))?
            .extract()
    }

    fn __len__(&self) -> usize {
        self.steps
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(
            py.get_type::<Trajectory>().into_any(),
            (
                self.positions.clone_ref(py),
                self.lengths.clone_ref(py),
                self.links_in_contact.clone_ref(py),
                self.min_clearance.clone_ref(py),
                self.iterations.clone_ref(py),
                self.fallbacks.clone_ref(py),
                self.link_contacts.clone_ref(py),
            ),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "<Trajectory dim={} links={} steps={}>",
            self.dim, self.links, self.steps
        )
    }
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<Trajectory>()?;
    Ok(())
}
