//! The paper's rule as an [`ArcModel`]: the link's end point keeps out of every obstacle.

use super::arc::{Arc, Exit, JOINT_REFINE_TOLERANCE};
#[cfg(feature = "dim3")]
use super::cap_certificate::{joint_cover, CapRule, PatchShape};
use super::model::ArcModel;
#[cfg(feature = "dim3")]
use super::one_cover::{DirectionCap, OneCover};
#[cfg(feature = "dim3")]
use super::walk::most_violated;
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
    /// 3D: an exit of `arc` near `hint` (the exit of a nearby arc) by Newton's method on the
    /// obstacle left last at that exit, then on any other candidate that blocks where it lands.
    /// Not certified: it may pass over a clear gap (the cap certificate answers for that). None
    /// where Newton does not settle on an exit (the certified walk then answers).
    #[cfg(feature = "dim3")]
    fn nearby_exit(
        &self,
        arc: &Arc,
        t_max: Real,
        hint: Real,
        iterations: &mut u32,
    ) -> Option<Exit> {
        let mut active = self.last_exit.get()?.obstacle;
        let candidates = &self.solver.candidates;
        let mut t = hint;
        let mut switches = 0;
        for _ in 0..NEARBY_STEPS {
            let obstacle = self.obstacles.get(active as usize)?;
            *iterations += 1;
            let (gauge, gradient) = obstacle.gauge_and_gradient(&arc.point(t));
            let slope = gradient.dot(&arc.velocity(t));
            // Leaving the obstacle forwards (an exit, not an entry), and a finite step.
            if slope.is_nan() || slope <= 0.0 {
                return None;
            }
            let step = (1.0 - gauge) / slope;
            t += step;
            if !(t >= 0.0 && t <= t_max + self.solver.settings.angle_tolerance) {
                return None;
            }
            if step.abs() > NEARBY_TOLERANCE {
                continue;
            }
            // Newton has settled on this obstacle's surface (the next step would be far below
            // rounding): clear there, unless another candidate blocks.
            let point = arc.point(t);
            match most_violated(self.obstacles, candidates, &point, arc.length, None) {
                None => {
                    self.last_exit.set(Some(KnownGradient {
                        start: arc.start,
                        turn: arc.turn,
                        t,
                        obstacle: active,
                        gradient,
                    }));
                    return Some(Exit::Clear {
                        t,
                        obstacle: active,
                    });
                }
                Some(other) if other.obstacle != active && switches < candidates.len() => {
                    active = other.obstacle;
                    switches += 1;
                }
                Some(_) => return None,
            }
        }
        None
    }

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

    #[cfg(feature = "dim2")]
    fn first_exit_near(&self, arc: &Arc, t_max: Real, hint: Real, iterations: &mut u32) -> Exit {
        let start = (arc.start == self.start).then_some(self.at_start);
        let found =
            self.solver
                .first_exit(self.obstacles, arc, t_max, start, Some(hint), iterations);
        self.remember(arc, found)
    }

    #[cfg(feature = "dim3")]
    fn first_exit_near(&self, arc: &Arc, t_max: Real, hint: Real, iterations: &mut u32) -> Exit {
        match self.nearby_exit(arc, t_max, hint, iterations) {
            Some(exit) => exit,
            None => {
                let start = (arc.start == self.start).then_some(self.at_start);
                let found = self.solver.first_exit(
                    self.obstacles,
                    arc,
                    t_max,
                    start,
                    Some(hint),
                    iterations,
                );
                self.remember(arc, found)
            }
        }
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
        self.at_start.map(|violation| violation.gradient)
    }

    fn refine_accuracy(&self) -> (Real, Real) {
        (
            self.solver.settings.angle_tolerance * 10.0,
            JOINT_REFINE_TOLERANCE,
        )
    }
}

/// 3D: Newton steps allowed to [`JointModel::nearby_exit`], and the step (radians) below which
/// it has settled (the next would be below rounding: Newton converges quadratically there).
#[cfg(feature = "dim3")]
const NEARBY_STEPS: usize = 24;
#[cfg(feature = "dim3")]
const NEARBY_TOLERANCE: Real = 1e-11;

/// 3D: the least tolerance of the cap certificate (radians; the angle tolerance if larger):
/// no clear direction lies more than this nearer the free direction than the answer. Well
/// above the gauge's rounding, so that the rim of the cap certified is inside the active
/// obstacle by more than `CLEAR_MARGIN`.
#[cfg(feature = "dim3")]
const JOINT_CAP_TOLERANCE: Real = 1e-9;

/// 3D: the paper's rule for the cap certificate: constraint `k` is candidate `k`, its value
/// `g - 1`.
#[cfg(feature = "dim3")]
impl CapRule for JointModel<'_> {
    fn constraint_count(&self) -> usize {
        self.solver.candidates.len()
    }

    fn constraint_of(&self, obstacle: u32) -> u32 {
        self.solver
            .candidates
            .iter()
            .position(|&index| index == obstacle)
            .unwrap_or(0) as u32
    }

    fn obstacle_of(&self, k: u32) -> u32 {
        self.solver.candidates[k as usize]
    }

    #[inline]
    fn may_block(&self, k: u32, point: &Point) -> bool {
        let index = self.solver.candidates[k as usize];
        self.obstacles[index as usize]
            .aabb()
            .contains_local_point(point)
    }

    #[inline]
    fn value(&self, k: u32, _direction: &Vector, point: &Point) -> Real {
        let index = self.solver.candidates[k as usize];
        self.obstacles[index as usize].gauge(point) - 1.0
    }

    fn covers(&self, k: u32, shape: &PatchShape, worst: Real) -> Result<(), (Real, Real)> {
        let index = self.solver.candidates[k as usize];
        joint_cover(&self.obstacles[index as usize], shape, worst)
    }

    fn cap_tolerance(&self) -> Real {
        self.solver
            .settings
            .angle_tolerance
            .max(JOINT_CAP_TOLERANCE)
    }

    fn one_cover(&self, k: u32) -> OneCover {
        let index = self.solver.candidates[k as usize];
        if self.obstacles[index as usize].is_convex() {
            OneCover::ConeAndHull
        } else {
            OneCover::None
        }
    }

    fn hull_value(&self, k: u32, point: &Point) -> Real {
        let index = self.solver.candidates[k as usize];
        self.obstacles[index as usize].gauge(point) - 1.0
    }

    /// A ball of radius `R` about `c`, at distance `D` from the anchor: the end point
    /// `a + l u` is inside where `l^2 + D^2 - 2 l D u.w < R^2` (`w` the unit vector to `c`),
    /// a cap about `w`.
    fn blocked_cap(&self, k: u32, anchor: &Point, length: Real) -> Option<DirectionCap> {
        let index = self.solver.candidates[k as usize];
        let (centre, radius) = self.obstacles[index as usize].as_ball()?;
        // A few rounding errors out: the answer's gauge is then not below 1.
        let radius = radius * (1.0 + 4.0 * Real::EPSILON);
        let offset = centre - anchor;
        let distance = offset.norm();
        if distance <= radius {
            return None;
        }
        let cosine = (length * length + (distance - radius) * (distance + radius))
            / (2.0 * length * distance);
        Some(DirectionCap::from_cosine(offset / distance, cosine))
    }
}
