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

use crate::errors::{invalid, to_py_err, Failure};
use crate::objects::{
    array2, core_err, core_settings, Chain, ChainKind, FromCore, LinkStepSettings, Scene, SceneKind,
};
use crate::{dim, dims, input};

/// A trajectory of either dimension with the dimension taken out, ready for numpy.
pub struct RawTrajectory {
    dim: usize,
    links: usize,
    positions: Vec<f64>,
    lengths: Vec<f64>,
    links_in_contact: Vec<u32>,
    min_clearance: Vec<f64>,
    iterations: Vec<u32>,
    fallbacks: Vec<u32>,
    link_contacts: Vec<u8>,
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

/// The result of :func:`simulate`: every joint at every step and what each step did.
///
/// - ``positions``: float64, shape (steps + 1, links + 1, dim); row 0 is the chain before the
///   first head move (handed over from Rust without a copy);
/// - ``links_in_contact``, ``iterations``, ``fallbacks``: uint32, shape (steps,);
///   ``min_clearance``: float64, shape (steps,) (inf where no obstacle is near the body);
/// - ``link_contacts``: uint8, shape (steps, links): obstacles touching each link's follower;
/// - ``lengths``: float64, shape (links,): the chain's link lengths.
///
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

impl Trajectory {
    fn from_raw(py: Python<'_>, raw: RawTrajectory) -> Self {
        let steps = raw.links_in_contact.len();
        let shape = (steps + 1, raw.links + 1, raw.dim);
        let positions = Array3::from_shape_vec(shape, raw.positions)
            .expect("a trajectory holds (steps + 1) x (links + 1) x dim positions")
            .into_pyarray(py);
        let link_contacts = Array2::from_shape_vec((steps, raw.links), raw.link_contacts)
            .expect("a trajectory holds steps x links contact counts")
            .into_pyarray(py);
        Self {
            positions: positions.unbind(),
            lengths: raw.lengths.into_pyarray(py).unbind(),
            links_in_contact: raw.links_in_contact.into_pyarray(py).unbind(),
            min_clearance: raw.min_clearance.into_pyarray(py).unbind(),
            iterations: raw.iterations.into_pyarray(py).unbind(),
            fallbacks: raw.fallbacks.into_pyarray(py).unbind(),
            link_contacts: link_contacts.unbind(),
            steps,
            links: raw.links,
            dim: raw.dim,
        }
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
    let array = np
        .call_method1("ascontiguousarray", (&raw, dtype))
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
            lengths: lengths.unbind(),
            links_in_contact: per_step(links_in_contact, "links_in_contact", "uint32")?
                .cast_into::<PyArray1<u32>>()?
                .unbind(),
            min_clearance: min_clearance.cast_into::<PyArray1<f64>>()?.unbind(),
            iterations: per_step(iterations, "iterations", "uint32")?
                .cast_into::<PyArray1<u32>>()?
                .unbind(),
            fallbacks: per_step(fallbacks, "fallbacks", "uint32")?
                .cast_into::<PyArray1<u32>>()?
                .unbind(),
            link_contacts: contiguous(
                link_contacts,
                "link_contacts",
                "uint8",
                &[Some(steps), Some(links)],
            )?
            .cast_into::<PyArray2<u8>>()?
            .unbind(),
            positions: positions.unbind(),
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

/// One simulation, extracted from Python and ready to run without the GIL.
struct Job {
    scene: Arc<SceneKind>,
    chain: ChainKind,
    path: Vec<f64>,
    offset: usize,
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
        let chain = chain.try_borrow().map_err(|_| {
            invalid(
                py,
                format!("{prefix}chain: is being stepped by another thread"),
            )
        })?;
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
        let mut inner = chain.inner.clone();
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
            offset: chain.offset,
        })
    }

    fn run(self) -> JobResult {
        let Job {
            scene,
            mut chain,
            path,
            offset,
        } = self;
        dims!((&mut chain, &*scene), (c, s) => {
            let lengths = c.lengths().to_vec();
            let path: Vec<hs::Point> = path.chunks_exact(hs::DIM).map(hs::Point::from_slice).collect();
            match hs::simulate(s, c, &path) {
                Ok(trajectory) => Ok(raw_trajectory!(trajectory, lengths)),
                Err(failure) => Err(Box::new((
                    Failure::from(&failure.error).shifted(offset),
                    raw_trajectory!(failure.completed, lengths),
                ))),
            }
        }, _ => unreachable!("dimensions are checked when the job is made"))
    }
}

fn finish(py: Python<'_>, result: JobResult) -> Result<Trajectory, PyErr> {
    match result {
        Ok(raw) => Ok(Trajectory::from_raw(py, raw)),
        Err(boxed) => {
            let (failure, raw) = *boxed;
            let partial = match Py::new(py, Trajectory::from_raw(py, raw)) {
                Ok(partial) => partial.into_any(),
                Err(error) => return Err(error),
            };
            Err(to_py_err(py, failure, Some(partial)))
        }
    }
}

/// Runs a whole head path: ``path[k]`` (shape (steps, dim)) is the head's position after
/// step ``k + 1``. Returns a :class:`Trajectory`. The chain itself is not moved (the
/// simulation runs on a copy; its final configuration is ``result.positions[-1]``).
/// ``settings`` (a :class:`LinkStepSettings`) overrides the chain's for this run. The GIL is
/// released while the simulation runs.
///
/// On failure the error (:class:`HeadInsideObstacleError`, :class:`InfeasibleLinkStepError`,
/// :class:`SolverError`, :class:`InvalidInputError`) carries ``.partial``, the trajectory of
/// the steps completed before it.
///
/// >>> import hypersnake as hs
/// >>> scene, chain, path = hs.paper_experiment_2d()
/// >>> result = hs.simulate(scene, chain, path)
/// >>> result.positions.shape, int(result.links_in_contact.max()) > 0
/// ((541, 31, 2), True)
#[pyfunction]
#[pyo3(signature = (scene, chain, path, settings = None))]
fn simulate(
    py: Python<'_>,
    scene: &Bound<'_, Scene>,
    chain: &Bound<'_, Chain>,
    path: &Bound<'_, PyAny>,
    settings: Option<&Bound<'_, LinkStepSettings>>,
) -> PyResult<Trajectory> {
    let job = Job::new(py, scene, chain, path, settings, "")?;
    let result = py.detach(move || job.run());
    finish(py, result)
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

/// Runs many independent simulations in parallel (rayon, without the GIL) and returns their
/// :class:`Trajectory` results in input order. Each job is a tuple ``(scene, chain, path)``
/// or ``(scene, chain, path, settings)``, as for :func:`simulate`.
///
/// If a job fails (its input is invalid, or its run fails), the error of the first failing job
/// (in input order) is raised, with its index in ``.job``; with ``return_exceptions=True`` the
/// exception objects take the failed jobs' places in the returned list instead, and every
/// other job still runs.
///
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
    return_exceptions: bool,
) -> PyResult<Vec<Py<PyAny>>> {
    let items = jobs.try_iter().map_err(|_| {
        invalid(
            py,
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
    let results: Vec<JobResult> = py.detach(move || valid.into_par_iter().map(Job::run).collect());
    for (k, result) in places.into_iter().zip(results) {
        finished[k] = Some(finish(py, result));
    }
    let mut out = Vec::with_capacity(finished.len());
    for (k, result) in finished.into_iter().enumerate() {
        match result.expect("every job is checked or run") {
            Ok(trajectory) => out.push(Py::new(py, trajectory)?.into_any()),
            Err(error) => {
                let value = error.value(py);
                value.setattr("job", k)?;
                if return_exceptions {
                    out.push(value.clone().unbind().into_any());
                } else {
                    return Err(error);
                }
            }
        }
    }
    Ok(out)
}

type Experiment = (Scene, Chain, Py<PyArray2<f64>>);

fn experiment_objects(
    py: Python<'_>,
    scene: Scene,
    chain: ChainKind,
    path: Vec<f64>,
    dim: usize,
) -> Experiment {
    (
        scene,
        Chain {
            inner: chain,
            offset: 0,
        },
        array2(py, path, dim).unbind(),
    )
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

/// The paper's 2D experiment (Menon & Ghosal, Fig. 3-4) as ``(scene, chain, path)``: a body of
/// length 5 with 30 links, 540 head steps of 0.05 through superellipses (the Rust
/// ``hypersnake2d::paper_scenes::paper_experiment()``).
///
/// >>> import hypersnake as hs
/// >>> scene, chain, path = hs.paper_experiment_2d()
/// >>> scene.dim, chain.links, path.shape
/// (2, 30, (540, 2))
#[pyfunction]
fn paper_experiment_2d(py: Python<'_>) -> PyResult<Experiment> {
    use hypersnake2d as hs;
    Ok(paper!(py))
}

/// The paper's 3D experiment (Fig. 5-6) as ``(scene, chain, path)``: a body of length 30 with
/// 40 links, 400 head steps of 0.2 through superellipsoids of mixed shapes (the Rust
/// ``hypersnake3d::paper_scenes::paper_experiment()``).
///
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

/// Parses a scene file's JSON text (the format of :func:`load_scene_file`) into
/// ``(scene, chain, path)``; the chain carries the file's settings.
///
/// >>> import hypersnake as hs
/// >>> text = '''{"dim": 2, "obstacles": [],
/// ...   "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 1, "links": 4}},
/// ...   "path": {"points": [[0.1, 0], [0.2, 0]]}}'''
/// >>> scene, chain, path = hs.parse_scene_file(text)
/// >>> scene.dim, chain.links, path.shape
/// (2, 4, (2, 2))
#[pyfunction]
fn parse_scene_file(py: Python<'_>, text: &str) -> PyResult<Experiment> {
    let dim = hypersnake2d::scene_file::scene_file_dim(text).map_err(|e| core_err(py, &e))?;
    Ok(if dim == 2 {
        use hypersnake2d as hs;
        loaded!(py, text)
    } else {
        use hypersnake3d as hs;
        loaded!(py, text)
    })
}

/// Reads a scene file (JSON; the same file loads in Rust with
/// ``hypersnake2d::scene_file::load_scene_file`` / ``hypersnake3d::scene_file::load_scene_file``) into
/// ``(scene, chain, path)``. A bad file raises :class:`InvalidInputError` naming the field
/// and what was expected.
///
/// >>> import hypersnake as hs, pathlib
/// >>> files = sorted(pathlib.Path('examples/scenes').glob('*.json'))
/// >>> all(hs.load_scene_file(f)[0].dim in (2, 3) for f in files)
/// True
#[pyfunction]
fn load_scene_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Experiment> {
    let text = std::fs::read_to_string(&path).map_err(|e| {
        invalid(
            py,
            format!("scene file: cannot read {}: {e}", path.display()),
        )
    })?;
    parse_scene_file(py, &text)
}

/// The polyline through ``corners`` (shape (k, dim)), each interior corner rounded by an arc
/// of ``radius``, sampled every ``spacing`` of arc length: a head path of at most ``steps``
/// points starting one spacing from ``corners[0]``.
///
/// >>> import hypersnake as hs
/// >>> hs.rounded_polyline([[0, 0], [2, 0], [2, 2]], 0.5, 0.1, 10)[-1]
/// array([1., 0.])
#[pyfunction]
fn rounded_polyline<'py>(
    py: Python<'py>,
    corners: &Bound<'py, PyAny>,
    radius: f64,
    spacing: f64,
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
    let trajectory = Trajectory::from_raw(py, raw);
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
    module.add_function(wrap_pyfunction!(rounded_polyline, module)?)?;
    module.add_function(wrap_pyfunction!(rust_simulate_seconds, module)?)?;
    module.add_function(wrap_pyfunction!(rust_paper_positions, module)?)?;
    Ok(())
}
