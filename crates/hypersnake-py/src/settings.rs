//! `LinkStepSettings`: the link-step solver's settings, and their conversions to and from the core's.

use pyo3::prelude::*;

use crate::output::reduce;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::{core_err, invalid};
use crate::{dim, input};

/// Settings of the link-step solver: one flat set of fields, given by keyword and checked when
/// made (the same fields, and defaults, as Rust's ``LinkStepSettings``). Immutable, compared by
/// value.
///
/// Parameters
/// ----------
/// angle_tolerance : float
///     How near (radians) the answer's angle from the free direction comes to the least
///     angle of any clear direction: exits along an arc are certified to it, and in 3D the
///     cap of directions within the answer's angle less this (at least 1e-9) is certified
///     blocked. Default 1e-10.
/// max_iterations : int
///     Iterations of one arc walk before the fallback takes over.
/// contact_tolerance : float
///     Clearance below which an obstacle counts as a contact.
/// fallback : bool
///     Whether an unconverged walk is handed to the clarabel SOCP fallback (joints mode only).
/// clearance : {"body", "joints"}
///     What keeps clear of the obstacles: ``"body"`` (every link, as a capsule of radius
///     ``body_radius`` about its segment; the default) or ``"joints"`` (only the joints, the
///     paper's rule: segments may cut corners).
/// body_radius : float
///     The capsules' radius, a finite number >= 0 (and 0 in joints mode).
///
/// Raises
/// ------
/// InvalidInputError
///     Naming the setting that is out of range.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> hs.LinkStepSettings(max_iterations=200).max_iterations
/// 200
/// >>> hs.LinkStepSettings(body_radius=0.05).clearance, hs.LinkStepSettings.paper().clearance
/// ('body', 'joints')
#[pyclass(frozen, eq, module = "hypersnake._core")]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkStepSettings {
    /// Width (radians) below which an arc's exit bracket counts as converged.
    #[pyo3(get)]
    pub angle_tolerance: f64,
    /// Iterations allowed to one arc walk before the fallback takes over.
    #[pyo3(get)]
    pub max_iterations: u32,
    /// An obstacle whose clearance at the solution is below this counts as a contact.
    #[pyo3(get)]
    pub contact_tolerance: f64,
    /// Whether an unconverged walk is handed to the clarabel fallback.
    #[pyo3(get)]
    pub fallback: bool,
    /// ``"body"`` (every link keeps clear) or ``"joints"`` (only the joints: the paper's rule).
    #[pyo3(get)]
    pub clearance: &'static str,
    /// The body's radius: each link keeps this distance from every obstacle (body mode).
    #[pyo3(get)]
    pub body_radius: f64,
}

/// The clearance modes by their Python names.
const CLEARANCE_NAMES: [&str; 2] = ["body", "joints"];

/// Converts between the Python settings and a core crate's `LinkStepSettings`.
macro_rules! core_settings {
    ($s:expr) => {
        hs::LinkStepSettings {
            angle_tolerance: $s.angle_tolerance,
            max_iterations: $s.max_iterations,
            contact_tolerance: $s.contact_tolerance,
            fallback: $s.fallback,
            clearance: if $s.clearance == "joints" {
                hs::Clearance::Joints
            } else {
                hs::Clearance::Body
            },
            body_radius: $s.body_radius,
        }
    };
}
pub(crate) use core_settings;

macro_rules! py_settings {
    ($s:expr) => {
        $crate::settings::LinkStepSettings {
            angle_tolerance: $s.angle_tolerance,
            max_iterations: $s.max_iterations,
            contact_tolerance: $s.contact_tolerance,
            fallback: $s.fallback,
            clearance: match $s.clearance {
                hs::Clearance::Body => "body",
                hs::Clearance::Joints => "joints",
            },
            body_radius: $s.body_radius,
        }
    };
}
pub(crate) use py_settings;

/// The Python name of the core's default clearance mode.
fn default_clearance() -> &'static str {
    dim!(2 => py_settings!(core_defaults()).clearance)
}

/// The core's default settings (the same in both dimensions).
fn core_defaults() -> dim!(type 2 LinkStepSettings) {
    dim!(2 => hs::LinkStepSettings::default())
}

#[pymethods]
impl LinkStepSettings {
    // `legacy`: the seven positional values of a pickle made when the settings were positional
    // and had `search_directions` (deprecated, ignored); anything else positional is refused.
    #[new]
    #[pyo3(signature = (
        *legacy,
        angle_tolerance = core_defaults().angle_tolerance,
        max_iterations = core_defaults().max_iterations,
        contact_tolerance = core_defaults().contact_tolerance,
        fallback = core_defaults().fallback,
        clearance = default_clearance().to_string(),
        body_radius = core_defaults().body_radius,
    ), text_signature = "(*, angle_tolerance=1e-10, max_iterations=500, contact_tolerance=1e-09, fallback=True, clearance='body', body_radius=0.0)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        legacy: &Bound<'_, PyTuple>,
        #[pyo3(from_py_with = input::angle_tolerance)] angle_tolerance: f64,
        #[pyo3(from_py_with = input::max_iterations)] max_iterations: u32,
        #[pyo3(from_py_with = input::contact_tolerance)] contact_tolerance: f64,
        #[pyo3(from_py_with = input::fallback)] fallback: bool,
        #[pyo3(from_py_with = input::clearance)] clearance: String,
        #[pyo3(from_py_with = input::body_radius)] body_radius: f64,
    ) -> PyResult<Self> {
        if !legacy.is_empty() {
            return Self::from_legacy(py, legacy);
        }
        let Some(clearance) = CLEARANCE_NAMES
            .iter()
            .find(|name| **name == clearance.as_str())
        else {
            return Err(invalid(
                py,
                format!("clearance: is {clearance:?}, expected one of {CLEARANCE_NAMES:?}"),
            ));
        };
        let settings = Self {
            angle_tolerance,
            max_iterations,
            contact_tolerance,
            fallback,
            clearance,
            body_radius,
        };
        settings.check(py)?;
        Ok(settings)
    }

    /// The paper's rule: only the joints keep clear (the other fields at their defaults).
    ///
    /// Examples
    /// --------
    /// >>> import hypersnake as hs
    /// >>> hs.LinkStepSettings.paper().body_radius
    /// 0.0
    #[staticmethod]
    fn paper() -> Self {
        // The same in either crate.
        dim!(2 => py_settings!(hs::LinkStepSettings::paper()))
    }

    // By keyword, as the constructor takes them: `copyreg.__newobj_ex__(cls, (), fields)`.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let fields = PyDict::new(py);
        fields.set_item("angle_tolerance", self.angle_tolerance)?;
        fields.set_item("max_iterations", self.max_iterations)?;
        fields.set_item("contact_tolerance", self.contact_tolerance)?;
        fields.set_item("fallback", self.fallback)?;
        fields.set_item("clearance", self.clearance)?;
        fields.set_item("body_radius", self.body_radius)?;
        let class = py.get_type::<LinkStepSettings>();
        let rebuild = py.import("copyreg")?.getattr("__newobj_ex__")?;
        reduce(rebuild, (class, PyTuple::empty(py), fields))
    }

    fn __repr__(&self) -> String {
        format!(
            "LinkStepSettings(angle_tolerance={:e}, max_iterations={}, contact_tolerance={:e}, fallback={}, clearance={:?}, body_radius={:?})",
            self.angle_tolerance,
            self.max_iterations,
            self.contact_tolerance,
            if self.fallback { "True" } else { "False" },
            self.clearance,
            self.body_radius
        )
    }
}

impl LinkStepSettings {
    /// The settings of a pickle made when they were positional: `(angle_tolerance,
    /// max_iterations, search_directions, contact_tolerance, fallback, clearance,
    /// body_radius)`, `search_directions` ignored.
    fn from_legacy(py: Python<'_>, values: &Bound<'_, PyTuple>) -> PyResult<Self> {
        if values.len() != 7 {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "LinkStepSettings() takes its settings by keyword only (e.g. \
                 LinkStepSettings(body_radius=0.01)), got {} positional arguments",
                values.len()
            )));
        }
        let kwargs = PyDict::new(py);
        for (k, name) in [
            "angle_tolerance",
            "max_iterations",
            "search_directions",
            "contact_tolerance",
            "fallback",
            "clearance",
            "body_radius",
        ]
        .into_iter()
        .enumerate()
        {
            if name != "search_directions" {
                kwargs.set_item(name, values.get_item(k)?)?;
            }
        }
        let settings = py.get_type::<LinkStepSettings>().call((), Some(&kwargs))?;
        Ok(*settings.cast_into::<LinkStepSettings>()?.get())
    }

    fn check(&self, py: Python<'_>) -> PyResult<()> {
        // The same checks in either crate.
        dim!(2 => core_settings!(self).validate()).map_err(|e| core_err(py, &e))
    }
}

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<LinkStepSettings>()?;
    Ok(())
}
