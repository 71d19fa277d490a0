//! The paper's rule as an [`ArcModel`]: the link's end point keeps out of every obstacle.

use super::arc::{Arc, Exit, JOINT_REFINE_TOLERANCE};
#[cfg(feature = "dim3")]
use super::arc::{COARSE_CERTIFICATE, EXIT_CERTIFICATE};
use super::model::ArcModel;
use super::walk::Violation;
use super::LinkStepSolver;
use crate::math::{Point, Real, Vector};
use crate::obstacle::Obstacle;
use std::cell::Cell;

/// The paper's rule: the link's end point keeps out (gauge `>= 1`).
pub(super) struct JointModel<'a> {
    pub(super) solver: &'a LinkStepSolver,
    pub(super) obstacles: &'a [Obstacle],
    /// The free direction and the most violated candidate at the free point: where every arc
    /// of the search starts, so every walk's first iteration would evaluate it again.
    pub(super) start: Vector,
    pub(super) at_start: Option<Violation>,
    /// The last walk's exit and the exited obstacle's gradient there: the direction search
    /// asks for that gradient next, and the walk has just worked it out.
    pub(super) last_exit: Cell<Option<KnownGradient>>,
}

/// An obstacle's gradient at angle `t` of the arc from `start` turning towards `turn`.
#[derive(Clone, Copy, Debug)]
pub(super) struct KnownGradient {
    pub(super) start: Vector,
    pub(super) turn: Vector,
    pub(super) t: Real,
    pub(super) obstacle: u32,
    pub(super) gradient: Vector,
}

impl JointModel<'_> {
    pub(super) fn remember(&self, arc: &Arc, (exit, gradient): (Exit, Option<Vector>)) -> Exit {
        if let (Exit::Clear { t, obstacle }, Some(gradient)) = (exit, gradient) {
            self.last_exit.set(Some(KnownGradient {
                start: arc.start,
                turn: arc.turn,
                t,
                obstacle,
                gradient,
            }));
        }
        exit
    }
}

impl ArcModel for JointModel<'_> {
    fn first_exit(&self, arc: &Arc, t_max: Real, iterations: &mut u32) -> Exit {
        let start = (arc.start == self.start).then_some(self.at_start);
        let found = self
            .solver
            .first_exit(self.obstacles, arc, t_max, start, None, iterations);
        self.remember(arc, found)
    }

    fn first_exit_near(&self, arc: &Arc, t_max: Real, hint: Real, iterations: &mut u32) -> Exit {
        let start = (arc.start == self.start).then_some(self.at_start);
        let found =
            self.solver
                .first_exit(self.obstacles, arc, t_max, start, Some(hint), iterations);
        self.remember(arc, found)
    }

    #[cfg(feature = "dim3")]
    fn first_exit_coarse(&self, arc: &Arc, t_max: Real, iterations: &mut u32) -> (Exit, Real) {
        let start = (arc.start == self.start).then_some(self.at_start);
        let (exit, gradient, blocked_before) = self.solver.walk(
            self.obstacles,
            arc,
            t_max,
            start,
            None,
            0.0,
            COARSE_CERTIFICATE,
            iterations,
        );
        (self.remember(arc, (exit, gradient)), blocked_before)
    }

    #[cfg(feature = "dim3")]
    fn sharpen_exit(
        &self,
        arc: &Arc,
        t_max: Real,
        exit: Exit,
        blocked_before: Real,
        iterations: &mut u32,
    ) -> Exit {
        let Exit::Clear {
            t,
            obstacle: coarse_obstacle,
        } = exit
        else {
            return exit;
        };
        if blocked_before >= t {
            return exit;
        }
        // The walk resumes where the certificate ends and jumps straight to the clear end: the
        // stretch left in between is bracketed and refined as any exit is.
        let start = (arc.start == self.start && blocked_before == 0.0).then_some(self.at_start);
        let (exit, gradient, _) = self.solver.walk(
            self.obstacles,
            arc,
            t_max,
            start,
            Some(t),
            blocked_before,
            EXIT_CERTIFICATE,
            iterations,
        );
        // Clear already where the certificate ends: that is the exit. The obstacle left is
        // taken to be the coarse walk's last (the one bracketed there, unless the walk passed
        // an earlier bracket on; then only the refinement's first slope is off).
        let exit = match exit {
            Exit::Clear {
                t,
                obstacle: u32::MAX,
            } => Exit::Clear {
                t,
                obstacle: coarse_obstacle,
            },
            other => other,
        };
        self.remember(arc, (exit, gradient))
    }

    fn exit_gradient(&self, obstacle: u32, arc: &Arc, t: Real) -> Vector {
        if let Some(known) = self.last_exit.get() {
            let same_arc = known.start == arc.start && known.turn == arc.turn;
            if same_arc && known.t == t && known.obstacle == obstacle {
                return known.gradient;
            }
        }
        match self.obstacles.get(obstacle as usize) {
            Some(obstacle) => obstacle.gauge_and_gradient(&arc.point(t)).1,
            None => Vector::zeros(),
        }
    }

    fn constraint(&self, obstacle: u32, arc: &Arc, t: Real) -> Option<(Real, Vector)> {
        let (gauge, gradient) = self
            .obstacles
            .get(obstacle as usize)?
            .gauge_and_gradient(&arc.point(t));
        Some((gauge - 1.0, gradient))
    }

    fn escape_gradient(&self, _free_point: &Point) -> Option<Vector> {
        // The search asks at the free point, where `at_start` was worked out.
        self.at_start.map(|(_, _, gradient, _)| gradient)
    }

    fn refine_accuracy(&self) -> (Real, Real) {
        (
            self.solver.settings.angle_tolerance * 10.0,
            JOINT_REFINE_TOLERANCE,
        )
    }
}
