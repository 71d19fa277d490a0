//! Single link steps: `solve_link_step` (one follower point, as Rust's `LinkStepSolver`), and
//! the Rust-timed batch `_time_link_steps` of the solver comparison
//! (`benches/compare_solvers.py`).

use std::sync::Arc;
use std::time::Instant;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::errors::core_err;
use crate::errors::invalid;
use crate::kinds::SceneKind;
use crate::output::points_array;
use crate::scene::Scene;
use crate::settings::{core_settings, py_settings, LinkStepSettings};
use crate::{by_dim, dim, input};

/// The Python name of a link-step status.
macro_rules! status_name {
    ($status:expr) => {
        match $status {
            hs::link_step::LinkStepStatus::Free => "free",
            hs::link_step::LinkStepStatus::Contact => "contact",
            hs::link_step::LinkStepStatus::Fallback => "fallback",
            hs::link_step::LinkStepStatus::Infeasible => "infeasible",
            hs::link_step::LinkStepStatus::Unconverged => "unconverged",
        }
    };
}

fn settings_or_default(settings: Option<&Bound<'_, LinkStepSettings>>) -> LinkStepSettings {
    match settings {
        Some(settings) => *settings.get(),
        // The defaults are the same in either crate.
        None => dim!(2 => py_settings!(hs::LinkStepSettings::default())),
    }
}

/// Solves one link step: the point ``x`` with ``|x - anchor| = length`` nearest ``old_position``
/// that is clear of every obstacle of ``scene`` (the paper's eq. 6), as one link of a
/// :class:`Chain` step does.
///
/// Parameters
/// ----------
/// scene : Scene
///     The obstacles.
/// anchor : array_like
///     Shape (dim,): the joint in front, already moved.
/// old_position : array_like
///     Shape (dim,): the follower's position before the step.
/// length : float
///     The link's length (positive).
/// settings : LinkStepSettings, optional
///     The solver's settings (default ``LinkStepSettings()``: whole-body clearance).
/// previous_direction : array_like, optional
///     Shape (dim,): the direction the link takes when ``old_position == anchor`` (default the
///     +x axis).
///
/// Returns
/// -------
/// position : numpy.ndarray
///     float64, shape (dim,): the follower's new position (the free point when infeasible).
/// status : str
///     ``"free"`` (the closed-form tractrix point is clear), ``"contact"`` (the solution
///     touches an obstacle), ``"fallback"`` (solved by the clarabel fallback), ``"infeasible"``
///     (no clear point at that distance) or ``"unconverged"``.
///
/// Raises
/// ------
/// InvalidInputError
///     Naming the argument that is wrong.
///
/// Examples
/// --------
/// >>> import hypersnake as hs
/// >>> disc = hs.Scene([hs.Superellipse([0, -1], [0.5, 0.5], 1.0)])
/// >>> x, status = hs.solve_link_step(disc, [0, 0], [0, -1.2], 1.0)
/// >>> status, round(float((x ** 2).sum()), 12)
/// ('contact', 1.0)
#[pyfunction]
#[pyo3(signature = (scene, anchor, old_position, length, settings = None, previous_direction = None))]
fn solve_link_step<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = input::scene)] scene: Bound<'py, Scene>,
    anchor: &Bound<'py, PyAny>,
    old_position: &Bound<'py, PyAny>,
    #[pyo3(from_py_with = input::length)] length: f64,
    #[pyo3(from_py_with = input::optional_settings)] settings: Option<Bound<'py, LinkStepSettings>>,
    previous_direction: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyArray1<f64>>, &'static str)> {
    let scene = &*scene.get().inner;
    let dim = scene.dim();
    let anchor = input::vector(anchor, "anchor", dim)?;
    let old_position = input::vector(old_position, "old_position", dim)?;
    let previous_direction = match previous_direction {
        Some(value) if !value.is_none() => input::vector(value, "previous_direction", dim)?,
        _ => {
            let mut axis = vec![0.0; dim];
            axis[0] = 1.0;
            axis
        }
    };
    let settings = settings_or_default(settings.as_ref());
    dim!(scene, scene => {
        let mut solver = hs::link_step::LinkStepSolver::new(core_settings!(settings))
            .map_err(|e| core_err(py, &e))?;
        let outcome = solver
            .solve(
                scene,
                &hs::Point::from_slice(&anchor),
                &hs::Point::from_slice(&old_position),
                length,
                &hs::Vector::from_column_slice(&previous_direction),
            )
            .map_err(|e| core_err(py, &e))?;
        Ok((
            PyArray1::from_slice(py, outcome.position.coords.as_slice()),
            status_name!(outcome.status),
        ))
    })
}

/// Benchmark helper: solves the link steps ``k = 0 .. n - 1`` (``scenes[k]``, ``anchors[k]``,
/// ``old_positions[k]``, ``lengths[k]``; arrays of shape (n, dim), (n, dim), (n,)) ``repeats``
/// times by ``method``, timing each whole pass in Rust with ``std::time::Instant`` (inputs
/// converted before, results converted after; the GIL is released). Methods:
///
/// - ``"solver"``: ``LinkStepSolver::solve`` (one solver for the whole batch, as in a chain);
/// - ``"socp"``: the clarabel sequential SOCP ``solve_link_step_socp`` (the solver's fallback
///   and cross-check) on the obstacles the broad phase finds, started from the free direction;
///   statuses ``"solved"`` or ``"failed"`` (position NaN);
/// - ``"free"``: the bare closed form ``a + l (q - a)/|q - a|``.
///
/// Returns ``(positions, statuses, seconds)``: the positions of the last pass (float64,
/// shape (n, dim)), their statuses, and the seconds of each pass.
#[pyfunction]
#[pyo3(name = "_time_link_steps", signature = (scenes, anchors, old_positions, lengths, method = "solver", repeats = 1, settings = None))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn time_link_steps<'py>(
    py: Python<'py>,
    scenes: Vec<Bound<'py, Scene>>,
    anchors: &Bound<'py, PyAny>,
    old_positions: &Bound<'py, PyAny>,
    lengths: &Bound<'py, PyAny>,
    method: &str,
    repeats: usize,
    settings: Option<&Bound<'py, LinkStepSettings>>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Vec<&'static str>, Vec<f64>)> {
    #[derive(Clone, Copy)]
    enum Method {
        Solver,
        Socp,
        Free,
    }
    let method = match method {
        "solver" => Method::Solver,
        "socp" => Method::Socp,
        "free" => Method::Free,
        other => {
            return Err(invalid(
                py,
                format!("method: expected \"solver\", \"socp\" or \"free\", got {other:?}"),
            ))
        }
    };
    let n = scenes.len();
    if n == 0 {
        return Err(invalid(py, "scenes: expected at least one scene"));
    }
    let dim = scenes[0].get().inner.dim();
    let scenes: Vec<Arc<SceneKind>> = scenes.iter().map(|s| Arc::clone(&s.get().inner)).collect();
    if let Some(k) = scenes.iter().position(|s| s.dim() != dim) {
        return Err(invalid(
            py,
            format!("scenes[{k}]: is {}D, scenes[0] is {dim}D", scenes[k].dim()),
        ));
    }
    let (anchors, _) = input::matrix(anchors, "anchors", Some(n), Some(dim))?;
    let (olds, _) = input::matrix(old_positions, "old_positions", Some(n), Some(dim))?;
    let lengths = input::vector(lengths, "lengths", n)?;
    if let Some(k) = lengths.iter().position(|l| *l <= 0.0) {
        return Err(invalid(
            py,
            format!("lengths[{k}] is {}: expected a positive number", lengths[k]),
        ));
    }
    let settings = settings_or_default(settings);
    by_dim!(dim => {
            let scenes: Vec<&hs::Scene> = scenes
                .iter()
                .map(|s| match &**s {
                    InDim(scene) => scene,
                    _ => unreachable!("every scene has the first one's dimension"),
                })
                .collect();
            let point = |values: &[f64], k: usize| hs::Point::from_slice(&values[k * dim..][..dim]);
            let anchors: Vec<hs::Point> = (0..n).map(|k| point(&anchors, k)).collect();
            let olds: Vec<hs::Point> = (0..n).map(|k| point(&olds, k)).collect();
            // The direction kept when q == a (the solver's input check needs a non-zero one).
            let previous: Vec<hs::Vector> = (0..n)
                .map(|k| {
                    let offset = olds[k] - anchors[k];
                    if offset.norm() > 0.0 {
                        offset
                    } else {
                        hs::Vector::x()
                    }
                })
                .collect();
            let mut solver = hs::link_step::LinkStepSolver::new(core_settings!(settings))
                .map_err(|e| core_err(py, &e))?;
            let result: Result<_, hs::Error> = py.detach(|| {
                let mut positions = vec![hs::Point::origin(); n];
                let mut statuses = vec![""; n];
                let mut seconds = Vec::with_capacity(repeats);
                let mut near = Vec::with_capacity(16);
                for _ in 0..repeats {
                    let start = Instant::now();
                    match method {
                        Method::Solver => {
                            for k in 0..n {
                                let outcome = solver.solve(
                                    scenes[k],
                                    &anchors[k],
                                    &olds[k],
                                    lengths[k],
                                    &previous[k],
                                )?;
                                positions[k] = outcome.position;
                                statuses[k] = status_name!(outcome.status);
                            }
                        }
                        Method::Socp => {
                            for k in 0..n {
                                scenes[k].obstacles_near(&anchors[k], lengths[k], &mut near);
                                let free = previous[k].normalize();
                                let solved = hs::reference::solve_link_step_socp(
                                    scenes[k].obstacles(),
                                    &near,
                                    &anchors[k],
                                    lengths[k],
                                    &free,
                                    &free,
                                );
                                (positions[k], statuses[k]) = match solved {
                                    Some(x) => (x, "solved"),
                                    None => {
                                        (hs::Point::from(hs::Vector::repeat(f64::NAN)), "failed")
                                    }
                                };
                            }
                        }
                        Method::Free => {
                            for k in 0..n {
                                let offset = olds[k] - anchors[k];
                                positions[k] = anchors[k] + offset * (lengths[k] / offset.norm());
                                statuses[k] = "free";
                            }
                        }
                    }
                    seconds.push(start.elapsed().as_secs_f64());
                    std::hint::black_box(&positions);
                }
                Ok((positions, statuses, seconds))
            });
            let (positions, statuses, seconds) = result.map_err(|e| core_err(py, &e))?;
            Ok((points_array(py, &positions), statuses, seconds))
    })
}

pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(solve_link_step, module)?)?;
    module.add_function(wrap_pyfunction!(time_link_steps, module)?)?;
    Ok(())
}
