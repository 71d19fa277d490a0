//! The 2D direction search: both arcs of the circle of reach from the free direction.

use super::arc::{Arc, Exit};
use super::model::ArcModel;
use super::{LinkStepSolver, Search, SearchScratch};
use crate::math::{Point, Real, Vector};

impl LinkStepSolver {
    /// 2D: the two arcs from `d`, clockwise and counter-clockwise; the nearer exit wins. Exact.
    pub(super) fn search(
        &self,
        model: &impl ArcModel,
        anchor: &Point,
        length: Real,
        start: &Vector,
        iterations: &mut u32,
        _scratch: &mut SearchScratch,
    ) -> Search {
        let mut perpendicular = Vector::new(-start.y, start.x);
        // First the way out of the most violated obstacle (its gauge rising): that exit is
        // usually the nearer (three steps in four of the one-obstacle bench set), and the other
        // walk then stops at it, which costs less than walking on to its own exit.
        if model
            .escape_gradient(&(anchor + start * length))
            .is_some_and(|gradient| gradient.dot(&perpendicular) < 0.0)
        {
            perpendicular = -perpendicular;
        }
        let mut best: Option<(Real, Vector)> = None;
        let mut unconverged = false;
        for turn in [perpendicular, -perpendicular] {
            let arc = Arc::new(*anchor, length, *start, turn);
            let t_max = best.map_or(std::f64::consts::PI, |b| b.0);
            match model.first_exit(&arc, t_max, iterations) {
                Exit::Clear { t, .. } => {
                    if best.is_none_or(|b| t < b.0) {
                        best = Some((t, arc.direction(t)));
                    }
                }
                Exit::Blocked => {}
                Exit::Unconverged => unconverged = true,
            }
        }
        match (best, unconverged) {
            (Some((_, direction)), false) => Search::Found(direction),
            (None, false) => Search::Infeasible,
            (best, true) => Search::Unconverged(best.map(|b| b.1)),
        }
    }
}
