//! `StepReport`: what one chain step did.

use pyo3::prelude::*;

use crate::output::reduce;
use pyo3::types::PyTuple;

use crate::input;

/// What one chain step did.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 4)
/// >>> report = chain.step(hs.Scene([], dim=2), [0.1, 0.0])
/// >>> report.links_in_contact, report.min_clearance, report.substeps
/// (0, inf, 1)
#[pyclass(frozen, eq, module = "hypersnake._core")]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// Links whose follower point touches an obstacle after the step.
    #[pyo3(get)]
    pub links_in_contact: u32,
    /// The smallest clearance ``g - 1`` of any follower joint near an obstacle (inf if none).
    #[pyo3(get)]
    pub min_clearance: f64,
    /// Solver iterations over all links.
    #[pyo3(get)]
    pub iterations: u32,
    /// Links solved by the clarabel fallback.
    #[pyo3(get)]
    pub fallbacks: u32,
    /// How many sub-steps the step was split into against tunnelling (1: not split).
    #[pyo3(get)]
    pub substeps: u32,
}

#[pymethods]
impl StepReport {
    #[new]
    #[pyo3(signature = (links_in_contact = 0, min_clearance = f64::INFINITY, iterations = 0, fallbacks = 0, substeps = 1))]
    fn new(
        #[pyo3(from_py_with = input::links_in_contact)] links_in_contact: u32,
        #[pyo3(from_py_with = input::min_clearance)] min_clearance: f64,
        #[pyo3(from_py_with = input::iterations)] iterations: u32,
        #[pyo3(from_py_with = input::fallbacks)] fallbacks: u32,
        #[pyo3(from_py_with = input::substeps)] substeps: u32,
    ) -> Self {
        Self {
            links_in_contact,
            min_clearance,
            iterations,
            fallbacks,
            substeps,
        }
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        reduce(
            py.get_type::<StepReport>().into_any(),
            (
                self.links_in_contact,
                self.min_clearance,
                self.iterations,
                self.fallbacks,
                self.substeps,
            ),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "StepReport(links_in_contact={}, min_clearance={}, iterations={}, fallbacks={}, substeps={})",
            self.links_in_contact, self.min_clearance, self.iterations, self.fallbacks, self.substeps
        )
    }
}

macro_rules! py_report {
    ($r:expr) => {
        $crate::report::StepReport {
            links_in_contact: $r.links_in_contact,
            min_clearance: $r.min_clearance,
            iterations: $r.iterations,
            fallbacks: $r.fallbacks,
            substeps: $r.substeps,
        }
    };
}
pub(crate) use py_report;

/// Adds this module's classes and functions to the extension module.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<StepReport>()?;
    Ok(())
}
