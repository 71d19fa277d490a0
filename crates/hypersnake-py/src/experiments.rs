//! Ready-made experiments: the paper's two, and scene files (parsed, loaded, named).

use std::sync::Arc;

use numpy::PyArray2;
use pyo3::prelude::*;

use crate::chain::Chain;
use crate::errors::{core_err, invalid};
use crate::input;
use crate::kinds::{ChainKind, FromCore, SceneKind};
use crate::output::array2;
use crate::scene::Scene;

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
    let specs = crate::obstacle::spec::core_specs(&bare.core_obstacles());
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

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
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
    Ok(())
}
