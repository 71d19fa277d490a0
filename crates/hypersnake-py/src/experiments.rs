//! Ready-made experiments: the paper's two, and scene files (parsed, loaded, named).

use std::sync::Arc;

use numpy::PyArray2;
use pyo3::prelude::*;

use crate::chain::Chain;
use crate::errors::{core_err, invalid};
use crate::kinds::SceneKind;
use crate::output::points_array;
use crate::scene::Scene;
use crate::{by_dim, dim, input};

type Experiment = (Scene, Chain, Py<PyArray2<f64>>);

/// The Python objects of a core experiment or scene file of `hs`'s dimension (inside [`dim!`]):
/// its scene, its chain and its head path.
macro_rules! experiment {
    ($py:expr, $experiment:expr) => {{
        let experiment = $experiment;
        (
            scene_object(InDim(experiment.scene)),
            Chain::new(InDim(experiment.chain), 0),
            points_array($py, &experiment.path).unbind(),
        )
    }};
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
    Ok(dim!(2 => experiment!(py, hs::paper_scenes::paper_experiment())))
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
    Ok(dim!(3 => experiment!(py, hs::paper_scenes::paper_experiment())))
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
    // The dimension's field is read the same by either crate.
    let dim = dim!(2 => hs::scene_file::scene_file_dim(text)).map_err(|e| core_err(py, &e))?;
    Ok(by_dim!(dim => experiment!(
        py,
        hs::scene_file::parse_scene_file(text).map_err(|e| core_err(py, &e))?
    )))
}

/// The ``name`` a scene file's JSON text gives (``None`` if none), for the command line.
#[pyfunction]
#[pyo3(name = "_scene_file_name")]
fn scene_file_name(
    py: Python<'_>,
    #[pyo3(from_py_with = input::scene_text)] text: String,
) -> PyResult<Option<String>> {
    // Read the same by either crate.
    dim!(2 => hs::scene_file::scene_file_name(&text)).map_err(|e| core_err(py, &e))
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
    // (The same reader in either crate.)
    py.detach(|| dim!(2 => hs::scene_file::read_scene_file(&path)))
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
        dim!(2 => hs::scene_file::MAX_SCENE_FILE_BYTES),
    )?;
    Ok(())
}
