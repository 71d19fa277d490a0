//! Whole simulations: `simulate`, `simulate_batch`, their `Trajectory`, the paper's
//! experiments, scene files and the Rust-side timing helper of the overhead benchmark.

use std::sync::Arc;
use std::time::Instant;

use numpy::ndarray::{Array2, Array3};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::{PySequence, PyTuple};
use rayon::prelude::*;

use crate::errors::{invalid, run_err, Failure, Kind};
use crate::objects::{
    array2, core_err, core_settings, Chain, ChainKind, FromCore, LinkStepSettings, Scene, SceneKind,
};
use crate::signals::{flag_stop, Signals, SIGNAL_INTERVAL};
use crate::{dim, dims, input};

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
    positions: Py<PyArray3<f64>>,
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
        let class = py.get_type::<Trajectory>().into_any();
        let args = (
            self.positions.clone_ref(py),
            self.lengths.clone_ref(py),
            self.links_in_contact.clone_ref(py),
            self.min_clearance.clone_ref(py),
            self.iterations.clone_ref(py),
            self.fallbacks.clone_ref(py),
            self.link_contacts.clone_ref(py),
        )
            .into_pyobject(py)?
            .into_any();
        PyTuple::new(py, [class, args])
    }

    fn __repr__(&self) -> String {
        format!(
            "<Trajectory dim={} links={} steps={}>",
            self.dim, self.links, self.steps
        )
    }
}

/// The package's pure-Python module of results (files, xarray, HTML summaries).
pub(crate) fn results(py: Python<'_>) -> PyResult<Bound<'_, PyModule>> {
    py.import("hypersnake._results")
}

/// One simulation, extracted from Python and ready to run without the GIL.
pub(crate) struct Job {
    pub(crate) scene: Arc<SceneKind>,
    pub(crate) chain: ChainKind,
    pub(crate) path: Vec<f64>,
    // Threads to run the body on (`simulate_with`); 1 in batches, which run jobs in parallel.
    pub(crate) threads: usize,
}

/// A finished job: its trajectory, or the failure and the steps completed before it (boxed:
/// the failure is the rare, large case).
type JobResult = Result<RawTrajectory, Box<(Failure, RawTrajectory)>>;

impl Job {
    fn new(
        py: Python<'_>,
        scene: &Bound<'_, Scene>,
        chain: &Bound<'_, Chain>,
        path: &Bound<'_, PyAny>,
        settings: Option<&Bound<'_, LinkStepSettings>>,
        prefix: &str,
    ) -> PyResult<Self> {
        let scene = Arc::clone(&scene.get().inner);
        let chain = chain.get().snapshot(py)?;
        if scene.dim() != chain.inner.dim() {
            return Err(invalid(
                py,
                format!(
                    "{prefix}scene: is {}D, the chain is {}D",
                    scene.dim(),
                    chain.inner.dim()
                ),
            ));
        }
        let (path, _) = input::matrix(
            path,
            &format!("{prefix}path"),
            None,
            Some(chain.inner.dim()),
        )?;
        // The snapshot is the job's own copy (one copy: a chain of 10^7 links is a gigabyte).
        let mut inner = chain.inner;
        if let Some(settings) = settings {
            let s = *settings.get();
            inner = dim!(inner, c => c
                .with_settings(core_settings!(s))
                .map(<ChainKind as FromCore<hs::Chain>>::from_core)
                .map_err(|e| core_err(py, &e))?);
        }
        Ok(Self {
            scene,
            chain: inner,
            path,
            threads: 1,
        })
    }

    /// Runs the simulation, asking `stop` between pieces of work (see
    /// `simulate_interruptible`). A failure's step counts from the run's first step
    /// (`path[step - 1]`), as the core's `simulate` numbers it.
    fn run(self, stop: &mut dyn FnMut(usize) -> bool) -> JobResult {
        let Job {
            scene,
            mut chain,
            path,
            threads,
        } = self;
        dims!((&mut chain, &*scene), (c, s) => {
            let lengths = c.lengths().to_vec();
            let path: Vec<hs::Point> = path.chunks_exact(hs::DIM).map(hs::Point::from_slice).collect();
            let options = hs::SimulateOptions { threads, ..hs::SimulateOptions::default() };
            match hs::simulate_with_interruptible(s, c, &path, &options, stop) {
                Ok(trajectory) => Ok(raw_trajectory!(trajectory, lengths)),
                Err(failure) => Err(Box::new((
                    Failure::from(&failure.error).on_path(),
                    raw_trajectory!(failure.completed, lengths),
                ))),
            }
        }, _ => unreachable!("dimensions are checked when the job is made"))
    }
}

/// The Python result of a job: its trajectory, or its exception carrying the steps completed
/// (`raised`: what the signal handlers raised, if the run was interrupted).
fn finish(py: Python<'_>, result: JobResult, raised: Option<PyErr>) -> Result<Trajectory, PyErr> {
    match result {
        Ok(raw) => Ok(Trajectory::from_raw(py, raw)?),
        Err(boxed) => {
            let (failure, raw) = *boxed;
            let partial = Py::new(py, Trajectory::from_raw(py, raw)?)?.into_any();
            Err(run_err(py, failure, Some(partial), raised))
        }
    }
}

/// Runs a whole head path and returns the :class:`Trajectory`.
///
/// The chain itself is not moved (the simulation runs on a copy; its final configuration is
/// ``result.positions[-1]``). The GIL is released while the simulation runs. With ``progress``
/// or ``callback`` the run is made in chunks of steps, the GIL released during each, and Python
/// looks in between: the result is the same, bit for bit.
///
/// Parameters
/// ----------
/// scene : Scene
///     The obstacles.
/// chain : Chain
///     The body before the first step.
/// path : array_like
///     Shape (steps, dim): ``path[k]`` is the head's position after step ``k + 1``.
/// settings : LinkStepSettings, optional
///     Overrides the chain's settings for this run.
/// progress : bool or dict, optional
///     ``True`` shows a tqdm progress bar (a widget in a notebook); a dict of tqdm options
///     (``desc``, ``delay``, ``file``, ...) shows one made with them.
/// callback : callable, optional
///     ``callback(step, body)`` for every step, in order, with the step number (from 1) and the
///     body after it (float64, shape (links + 1, dim)). Returning ``False`` stops the run there
///     (the trajectory so far is returned); an exception it raises stops the run and is raised
///     with the completed steps as its ``partial`` attribute.
/// threads : int, optional
///     Threads to run the one body on (at least 1; default 1): a wavefront over steps and
///     links, with exactly the serial result, error and partial trajectory. Bodies of fewer
///     than 2,000 links, where threads do not pay, run serially.
///
/// Returns
/// -------
/// Trajectory
///
/// Raises
/// ------
/// HeadInsideObstacleError, InfeasibleLinkStepError, SolverError
///     When a step cannot be made; ``.partial`` is the trajectory of the steps completed before
///     it, ``.step`` the failing step (counted from 1: ``path[step - 1]``).
/// TooLargeError
///     When the trajectory would not fit in memory (checked before the run).
/// Interrupted
///     On Ctrl-C, within milliseconds (with ``progress`` or ``callback`` too), carrying the
///     steps completed in ``.partial`` (a callback may not have seen the last of them).
/// InvalidInputError
///     Naming the argument that is wrong.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> scene, chain, path = hs.paper_experiment_2d()
/// >>> result = hs.simulate(scene, chain, path)
/// >>> result.positions.shape, int(result.links_in_contact.max()) > 0
/// ((541, 31, 2), True)
/// >>> tails = []
/// >>> _ = hs.simulate(scene, chain, path[:10], callback=lambda step, body: tails.append(body[-1]))
/// >>> len(tails)
/// 10
#[pyfunction]
#[pyo3(signature = (scene, chain, path, settings = None, *, progress = None, callback = None, threads = 1))]
// The Python signature's arguments, one each.
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    #[pyo3(from_py_with = input::scene)] scene: Bound<'_, Scene>,
    #[pyo3(from_py_with = input::chain)] chain: Bound<'_, Chain>,
    path: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = input::optional_settings)] settings: Option<Bound<'_, LinkStepSettings>>,
    progress: Option<&Bound<'_, PyAny>>,
    callback: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = input::threads)] threads: usize,
) -> PyResult<Trajectory> {
    if threads == 0 {
        return Err(invalid(py, "threads: expected at least 1, got 0"));
    }
    let mut job = Job::new(py, &scene, &chain, path, settings.as_ref(), "")?;
    job.threads = threads;
    let callback = match callback.filter(|c| !c.is_none()) {
        Some(callback) if !callback.is_callable() => {
            return Err(invalid(
                py,
                format!(
                    "callback: expected a callable or None, got {}",
                    callback.get_type().name()?
                ),
            ))
        }
        callback => callback.cloned(),
    };
    let bar = match progress {
        Some(progress) if !progress.is_none() => {
            let steps = job.path.len() / job.scene.dim();
            let bar = py
                .import("hypersnake._progress")?
                .call_method1("progress_bar", (progress, steps))?;
            (!bar.is_none()).then_some(bar)
        }
        _ => None,
    };
    if bar.is_some() || callback.is_some() {
        return crate::watch::simulate_watched(py, job, bar, callback);
    }
    let mut signals = Signals::new(py);
    let result = py.detach(|| job.run(&mut |done| signals.stop(done)));
    finish(py, result, signals.raised)
}

/// Whether `error` is one of the package's exceptions (bad input of one job, not a failure of
/// Python itself).
fn is_package_error(py: Python<'_>, error: &PyErr) -> bool {
    crate::errors::classes(py).is_ok_and(|classes| error.is_instance(py, classes.base.bind(py)))
}

/// Job `k` of `simulate_batch`, checked: `(scene, chain, path[, settings])`.
fn prepare_job(py: Python<'_>, k: usize, item: &Bound<'_, PyAny>) -> PyResult<Job> {
    let shape_error = || {
        invalid(
            py,
            format!("jobs[{k}]: expected a tuple (scene, chain, path) or (scene, chain, path, settings)"),
        )
    };
    let sequence = item.cast::<PySequence>().map_err(|_| shape_error())?;
    let len = sequence.len()?;
    if !(len == 3 || len == 4) {
        return Err(shape_error());
    }
    let scene = sequence.get_item(0)?;
    let scene = scene
        .cast::<Scene>()
        .map_err(|_| invalid(py, format!("jobs[{k}][0]: expected a Scene")))?;
    let chain = sequence.get_item(1)?;
    let chain = chain
        .cast::<Chain>()
        .map_err(|_| invalid(py, format!("jobs[{k}][1]: expected a Chain")))?;
    let path = sequence.get_item(2)?;
    let settings = if len == 4 {
        Some(sequence.get_item(3)?)
    } else {
        None
    };
    let settings = match settings.as_ref().filter(|s| !s.is_none()) {
        Some(s) => Some(s.cast::<LinkStepSettings>().map_err(|_| {
            invalid(
                py,
                format!("jobs[{k}][3]: expected a LinkStepSettings or None"),
            )
        })?),
        None => None,
    };
    Job::new(py, scene, chain, &path, settings, &format!("jobs[{k}]."))
}

/// Runs many independent simulations in parallel (rayon, without the GIL).
///
/// Parameters
/// ----------
/// jobs : iterable of tuples
///     Each ``(scene, chain, path)`` or ``(scene, chain, path, settings)``, as for
///     :func:`simulate`.
/// return_exceptions : bool
///     If a job fails (its input is invalid, or its run fails), by default the error of the
///     first failing job (in input order) is raised, with its index in ``.job``; with ``True``
///     the exception objects take the failed jobs' places in the returned list instead, and
///     every other job still runs.
///
/// Returns
/// -------
/// list of Trajectory
///     In input order (with ``return_exceptions``, exceptions in the failed jobs' places).
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> scene, chain, path = hs.paper_experiment_2d()
/// >>> results = hs.simulate_batch([(scene, chain, path[:100]), (scene, chain, path[:200])])
/// >>> [r.steps for r in results]
/// [100, 200]
#[pyfunction]
#[pyo3(signature = (jobs, return_exceptions = false))]
fn simulate_batch(
    py: Python<'_>,
    jobs: &Bound<'_, PyAny>,
    #[pyo3(from_py_with = input::return_exceptions)] return_exceptions: bool,
) -> PyResult<Vec<Py<PyAny>>> {
    let items = jobs.try_iter().map_err(|error| {
        input::refused(
            py,
            error,
            "jobs: expected a sequence of (scene, chain, path[, settings]) tuples",
        )
    })?;
    // Each job checked on its own: a job with bad input (a `HypersnakeError`) fails like one
    // whose run fails (its index in `.job`, in its place with `return_exceptions`). Anything
    // else (the iterator's own error, an interrupt) stops the batch at once. Raising, only the
    // jobs before the first bad one run: a later one could not be the first failure.
    let (mut valid, mut places, mut finished) = (Vec::new(), Vec::new(), Vec::new());
    for (k, item) in items.enumerate() {
        match prepare_job(py, k, &item?) {
            Ok(job) => {
                valid.push(job);
                places.push(k);
                finished.push(None);
            }
            Err(error) if is_package_error(py, &error) => {
                finished.push(Some(Err(error)));
                if !return_exceptions {
                    break;
                }
            }
            Err(error) => return Err(error),
        }
    }
    let (results, raised) = run_jobs(py, valid);
    let interrupted = results
        .iter()
        .any(|result| matches!(result, Err(boxed) if boxed.0.kind == Kind::Interrupted));
    for (k, result) in places.into_iter().zip(results) {
        finished[k] = Some(finish(py, result, None));
    }
    let mut out = Vec::with_capacity(finished.len());
    let mut first_error = None;
    for (k, result) in finished.into_iter().enumerate() {
        match result.expect("every job is checked or run") {
            Ok(trajectory) => out.push(Py::new(py, trajectory)?.into_any()),
            Err(error) => {
                let value = error.value(py);
                value.setattr("job", k)?;
                if interrupted
                    && value
                        .is_instance(&crate::errors::classes(py)?.interrupted.bind(py).clone())?
                {
                    // The job's steps so far, as every other job's result is.
                    out.push(value.getattr("partial")?.unbind());
                } else if return_exceptions || interrupted {
                    out.push(value.clone().unbind().into_any());
                } else {
                    first_error.get_or_insert(error);
                    break;
                }
            }
        }
    }
    if interrupted {
        // Ctrl-C: every job's result so far (the finished ones whole) in `partial`.
        let error = crate::errors::to_py_err(
            py,
            Failure {
                kind: Kind::Interrupted,
                ..Failure::invalid(
                    "simulate_batch: interrupted; partial holds each job's steps so far",
                )
            },
            Some(pyo3::types::PyList::new(py, out)?.into_any().unbind()),
        );
        return Err(match raised {
            Some(raised) if !raised.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) => {
                raised
            }
            raised => {
                error.set_cause(py, raised);
                error
            }
        });
    }
    match first_error {
        Some(error) => Err(error),
        None => Ok(out),
    }
}

/// Runs the jobs in parallel (rayon, without the GIL). The calling thread, if it is the main
/// one, meanwhile runs the signal handlers every few milliseconds; when one raises, every job
/// stops at its next stop check and hands back its steps so far. Returns the results and
/// what the handler raised.
fn run_jobs(py: Python<'_>, jobs: Vec<Job>) -> (Vec<JobResult>, Option<PyErr>) {
    let mut signals = Signals::new(py);
    let cancel = std::sync::atomic::AtomicBool::new(false);
    if !signals.watches() {
        // No signals to watch from here: the main thread sees its own Ctrl-C.
        let results = py.detach(|| {
            jobs.into_par_iter()
                .map(|job| job.run(&mut |_| false))
                .collect()
        });
        return (results, None);
    }
    if jobs.len() == 1 {
        let job = jobs.into_iter().next().expect("one job");
        let result = py.detach(|| job.run(&mut |done| signals.stop(done)));
        return (vec![result], signals.raised);
    }
    let results = py.detach(|| {
        std::thread::scope(|scope| {
            let (sender, receiver) = std::sync::mpsc::channel();
            let cancel = &cancel;
            scope.spawn(move || {
                let results: Vec<JobResult> = jobs
                    .into_par_iter()
                    .map(|job| job.run(&mut flag_stop(cancel)))
                    .collect();
                let _ = sender.send(results);
            });
            loop {
                match receiver.recv_timeout(SIGNAL_INTERVAL) {
                    Ok(results) => break results,
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                        if signals.poll() {
                            cancel.store(true, std::sync::atomic::Ordering::Relaxed);
                        }
                    }
                    Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                        // The worker panicked: the scope re-raises its panic.
                        break Vec::new();
                    }
                }
            }
        })
    });
    (results, signals.raised)
}

type Experiment = (Scene, Chain, Py<PyArray2<f64>>);

fn experiment_objects(
    py: Python<'_>,
    scene: Scene,
    chain: ChainKind,
    path: Vec<f64>,
    dim: usize,
) -> Experiment {
    (scene, Chain::new(chain, 0), array2(py, path, dim).unbind())
}

/// The Python scene of a core scene, its obstacles' parameters read from the specs the core
/// keeps.
fn scene_object(scene: SceneKind) -> Scene {
    let bare = Scene::from_parts(scene, Vec::new());
    let specs = crate::shapes::core_specs(&bare.core_obstacles());
    Scene {
        inner: bare.inner,
        specs: Arc::new(specs),
    }
}

macro_rules! paper {
    ($py:expr) => {{
        let experiment = hs::paper_scenes::paper_experiment();
        let path: Vec<f64> = experiment
            .path
            .iter()
            .flat_map(|p| p.coords.iter().copied())
            .collect();
        experiment_objects(
            $py,
            scene_object(SceneKind::from_core(experiment.scene)),
            ChainKind::from_core(experiment.chain),
            path,
            hs::DIM,
        )
    }};
}

/// The paper's 2D experiment (Menon & Ghosal, Fig. 3-4): a body of length 5 with 30 links, 540
/// head steps of 0.05 through seven superellipses (the Rust
/// ``hypersnake2d::paper_scenes::paper_experiment()``).
///
/// Returns
/// -------
/// scene : Scene
/// chain : Chain
///     With the paper's rule (``LinkStepSettings.paper()``: only the joints keep clear).
/// path : numpy.ndarray
///     float64, shape (540, 2).
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> scene, chain, path = hs.paper_experiment_2d()
/// >>> scene.dim, chain.links, path.shape
/// (2, 30, (540, 2))
#[pyfunction]
fn paper_experiment_2d(py: Python<'_>) -> PyResult<Experiment> {
    use hypersnake2d as hs;
    Ok(paper!(py))
}

/// The paper's 3D experiment (Fig. 5-6): a body of length 30 with 40 links, 400 head steps of
/// 0.2 through seven superellipsoids of mixed shapes (the Rust
/// ``hypersnake3d::paper_scenes::paper_experiment()``).
///
/// Returns
/// -------
/// scene : Scene
/// chain : Chain
///     With the paper's rule (``LinkStepSettings.paper()``: only the joints keep clear).
/// path : numpy.ndarray
///     float64, shape (400, 3).
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> scene, chain, path = hs.paper_experiment_3d()
/// >>> scene.dim, chain.links, path.shape
/// (3, 40, (400, 3))
#[pyfunction]
fn paper_experiment_3d(py: Python<'_>) -> PyResult<Experiment> {
    use hypersnake3d as hs;
    Ok(paper!(py))
}

macro_rules! loaded {
    ($py:expr, $text:expr) => {{
        let loaded = hs::scene_file::parse_scene_file($text).map_err(|e| core_err($py, &e))?;
        let path: Vec<f64> = loaded
            .path
            .iter()
            .flat_map(|p| p.coords.iter().copied())
            .collect();
        experiment_objects(
            $py,
            scene_object(SceneKind::from_core(loaded.scene)),
            ChainKind::from_core(loaded.chain),
            path,
            hs::DIM,
        )
    }};
}

/// Parses a scene file's JSON text into ``(scene, chain, path)`` (the reader of
/// :func:`hypersnake.parse_scene_file`, which adds mesh ``file`` names).
///
/// Parameters
/// ----------
/// text : str
///     The scene file's JSON text.
///
/// Returns
/// -------
/// scene : Scene
/// chain : Chain
///     With the file's settings.
/// path : numpy.ndarray
///     float64, shape (steps, dim).
///
/// Raises
/// ------
/// InvalidInputError
///     Naming the field that is wrong and what was expected.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> text = '''{"dim": 2, "obstacles": [],
/// ...   "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 1, "links": 4}},
/// ...   "path": {"points": [[0.1, 0], [0.2, 0]]}}'''
/// >>> scene, chain, path = hs._core.parse_scene_file(text)
/// >>> scene.dim, chain.links, path.shape
/// (2, 4, (2, 2))
#[pyfunction]
fn parse_scene_file(
    py: Python<'_>,
    #[pyo3(from_py_with = input::scene_text)] text: String,
) -> PyResult<Experiment> {
    let text = text.as_str();
    let dim = hypersnake2d::scene_file::scene_file_dim(text).map_err(|e| core_err(py, &e))?;
    Ok(if dim == 2 {
        use hypersnake2d as hs;
        loaded!(py, text)
    } else {
        use hypersnake3d as hs;
        loaded!(py, text)
    })
}

/// The ``name`` a scene file's JSON text gives (``None`` if none), for the command line.
#[pyfunction]
#[pyo3(name = "_scene_file_name")]
fn scene_file_name(
    py: Python<'_>,
    #[pyo3(from_py_with = input::scene_text)] text: String,
) -> PyResult<Option<String>> {
    hypersnake2d::scene_file::scene_file_name(&text).map_err(|e| core_err(py, &e))
}

/// Reads a scene file (JSON) into ``(scene, chain, path)``, as the Rust
/// ``hypersnake2d::scene_file::load_scene_file`` / ``hypersnake3d::scene_file::load_scene_file`` do
/// (:func:`hypersnake.load_scene_file` reads mesh ``file`` names too).
///
/// Parameters
/// ----------
/// path : path-like
///     The scene file.
///
/// Returns
/// -------
/// scene : Scene
/// chain : Chain
/// path : numpy.ndarray
///     float64, shape (steps, dim).
///
/// Raises
/// ------
/// InvalidInputError
///     When the file cannot be read, or naming the field that is wrong.
///
/// Examples
/// --------
/// >>> import hypersnake as hs, pathlib
/// >>> files = sorted(pathlib.Path('examples/scenes').glob('*.json'))
/// >>> all(hs._core.load_scene_file(f)[0].dim in (2, 3) for f in files)
/// True
#[pyfunction]
fn load_scene_file(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<Experiment> {
    parse_scene_file(py, read_scene_file(py, path)?)
}

/// A scene file's text, as the Rust reader reads it (for :func:`hypersnake.load_scene_file`,
/// which then reads the mesh ``file`` names too).
#[pyfunction]
#[pyo3(name = "_read_scene_file")]
fn read_scene_file(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<String> {
    let path: std::path::PathBuf = path
        .extract()
        .map_err(|_| invalid(py, "path: expected a file name (str or os.PathLike)"))?;
    // Read once (a pipe or /dev/stdin works), at most MAX_SCENE_FILE_BYTES, without the GIL.
    py.detach(|| hypersnake2d::scene_file::read_scene_file(&path))
        .map_err(|e| core_err(py, &e))
}

/// A head path: the polyline through ``corners``, each interior corner rounded by an arc of
/// ``radius``, sampled every ``spacing`` of arc length.
///
/// Parameters
/// ----------
/// corners : array_like
///     Shape (k, dim): the polyline's corners, the first where the head starts.
/// radius : float
///     The radius of the arcs that round the interior corners (shrunk to fit short sides).
/// spacing : float
///     The arc length between head positions.
/// steps : int
///     The most head positions to give.
///
/// Returns
/// -------
/// numpy.ndarray
///     float64, shape (at most steps, dim), starting one spacing from ``corners[0]``.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> hs.rounded_polyline([[0, 0], [2, 0], [2, 2]], 0.5, 0.1, 10)[-1]
/// array([1., 0.])
#[pyfunction]
fn rounded_polyline<'py>(
    py: Python<'py>,
    corners: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = input::radius)] radius: f64,
    #[pyo3(from_py_with = input::spacing)] spacing: f64,
    #[pyo3(from_py_with = input::path_steps)] steps: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (values, dim) = input::matrix(corners, "corners", None, None)?;
    let steps = steps.min(polyline_sample_bound(&values, dim, spacing));
    if steps > MAX_PATH_POINTS {
        return Err(invalid(
            py,
            format!(
                "steps: the curve would give {steps} points, expected at most {MAX_PATH_POINTS}"
            ),
        ));
    }
    macro_rules! polyline {
        () => {{
            let corners: Vec<hs::Point> = values
                .chunks_exact(hs::DIM)
                .map(hs::Point::from_slice)
                .collect();
            let path = hs::rounded_polyline(&corners, radius, spacing, steps)
                .map_err(|e| core_err(py, &e))?;
            path.iter()
                .flat_map(|p| p.coords.iter().copied())
                .collect::<Vec<f64>>()
        }};
    }
    let flat = if dim == 2 {
        use hypersnake2d as hs;
        polyline!()
    } else {
        use hypersnake3d as hs;
        polyline!()
    };
    Ok(array2(py, flat, dim))
}

/// The most head positions `rounded_polyline` makes (a guard against allocations that cannot
/// succeed).
const MAX_PATH_POINTS: usize = 100_000_000;

/// An upper bound on the samples a rounded polyline can give (its corners' polyline is at
/// least as long as the rounded curve), so that an absurd `steps` never reaches an allocation.
fn polyline_sample_bound(values: &[f64], dim: usize, spacing: f64) -> usize {
    if !(spacing > 0.0 && spacing.is_finite()) {
        return usize::MAX;
    }
    let corners: Vec<&[f64]> = values.chunks_exact(dim).collect();
    let length: f64 = corners
        .windows(2)
        .map(|w| {
            w[0].iter()
                .zip(w[1])
                .map(|(a, b)| (b - a) * (b - a))
                .sum::<f64>()
                .sqrt()
        })
        .sum();
    let bound = (length / spacing).floor() + 2.0;
    if bound.is_finite() && bound < usize::MAX as f64 {
        bound as usize
    } else {
        usize::MAX
    }
}

/// Benchmark helper: seconds taken by ``repeats`` runs of the Rust ``simulate`` on the paper
/// experiment of dimension ``dim``, timed in Rust around the call alone (a fresh copy of the
/// chain each run, made outside the timed region).
#[pyfunction]
#[pyo3(name = "_rust_simulate_seconds")]
fn rust_simulate_seconds(py: Python<'_>, dim: usize, repeats: usize) -> PyResult<Vec<f64>> {
    macro_rules! time_it {
        () => {{
            let experiment = hs::paper_scenes::paper_experiment();
            let mut times = Vec::with_capacity(repeats);
            for _ in 0..repeats {
                let mut chain = experiment.chain.clone();
                let start = Instant::now();
                let trajectory = hs::simulate(&experiment.scene, &mut chain, &experiment.path);
                times.push(start.elapsed().as_secs_f64());
                std::hint::black_box(trajectory.is_ok());
            }
            times
        }};
    }
    match dim {
        2 => Ok(py.detach(|| {
            use hypersnake2d as hs;
            time_it!()
        })),
        3 => Ok(py.detach(|| {
            use hypersnake3d as hs;
            time_it!()
        })),
        _ => Err(invalid(py, format!("dim: expected 2 or 3, got {dim}"))),
    }
}

/// Test helper: the positions of the paper experiment of dimension ``dim`` computed entirely
/// in Rust (``paper_experiment()`` then ``simulate``), as a float64 array.
#[pyfunction]
#[pyo3(name = "_rust_paper_positions")]
fn rust_paper_positions(py: Python<'_>, dim: usize) -> PyResult<Bound<'_, PyArray3<f64>>> {
    macro_rules! run_it {
        () => {{
            let mut experiment = hs::paper_scenes::paper_experiment();
            let lengths = experiment.chain.lengths().to_vec();
            let trajectory =
                hs::simulate(&experiment.scene, &mut experiment.chain, &experiment.path)
                    .map_err(|e| core_err(py, &e.error))?;
            raw_trajectory!(trajectory, lengths)
        }};
    }
    let raw = match dim {
        2 => {
            use hypersnake2d as hs;
            run_it!()
        }
        3 => {
            use hypersnake3d as hs;
            run_it!()
        }
        _ => return Err(invalid(py, format!("dim: expected 2 or 3, got {dim}"))),
    };
    let trajectory = Trajectory::from_raw(py, raw)?;
    Ok(trajectory.positions.bind(py).clone())
}

pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<Trajectory>()?;
    module.add_function(wrap_pyfunction!(simulate, module)?)?;
    module.add_function(wrap_pyfunction!(simulate_batch, module)?)?;
    module.add_function(wrap_pyfunction!(paper_experiment_2d, module)?)?;
    module.add_function(wrap_pyfunction!(paper_experiment_3d, module)?)?;
    module.add_function(wrap_pyfunction!(parse_scene_file, module)?)?;
    module.add_function(wrap_pyfunction!(load_scene_file, module)?)?;
    module.add_function(wrap_pyfunction!(scene_file_name, module)?)?;
    module.add_function(wrap_pyfunction!(read_scene_file, module)?)?;
    module.add(
        "MAX_SCENE_FILE_BYTES",
        hypersnake2d::scene_file::MAX_SCENE_FILE_BYTES,
    )?;
    module.add_function(wrap_pyfunction!(rounded_polyline, module)?)?;
    module.add_function(wrap_pyfunction!(rust_simulate_seconds, module)?)?;
    module.add_function(wrap_pyfunction!(rust_paper_positions, module)?)?;
    Ok(())
}
