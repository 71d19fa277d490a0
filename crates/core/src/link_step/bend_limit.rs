//! A joint limit on top of a clearance rule.

use super::arc::{Arc, Exit};
#[cfg(feature = "dim3")]
use super::cap_certificate::{CapRule, PatchShape, CLEAR_MARGIN};
use super::model::ArcModel;
#[cfg(feature = "dim3")]
use super::one_cover::{DirectionCap, OneCover};
use crate::math::{Point, Real, Vector};

/// A joint limit on the link being solved: its direction `u` must stay within `max_bend` of
/// `axis` (the direction of the link in front), `u . axis >= cos(max_bend)`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BendLimit {
    pub(crate) axis: Vector,
    pub(crate) cos_max: Real,
}

impl BendLimit {
    pub(super) fn allows(&self, direction: &Vector) -> bool {
        direction.dot(&self.axis) >= self.cos_max
    }
}

/// The exit "obstacle" index that stands for the joint limit.
pub(super) const BEND_LIMIT: u32 = u32::MAX - 1;

/// A model with a joint limit on top: the directions within the cone form one interval of any
/// arc (the cone is convex), so the first clear direction of an arc is the inner model's first
/// exit after the arc enters the cone, if it comes before the arc leaves it.
pub(super) struct BendLimited<'a, M: ArcModel> {
    pub(super) inner: &'a M,
    pub(super) limit: BendLimit,
    pub(super) free_direction: Vector,
}

impl<M: ArcModel> ArcModel for BendLimited<'_, M> {
    fn first_exit(&self, arc: &Arc, t_max: Real, iterations: &mut u32) -> Exit {
        use std::f64::consts::TAU;
        // u(t) . axis = R cos(t - phi): inside the cone on |t - phi| <= delta. On the half
        // circle [0, pi] that is one interval, or two when the cone is wider than a
        // hemisphere (max_bend > pi/2, a cone that is not convex).
        let along = arc.start.dot(&self.limit.axis);
        let across = arc.turn.dot(&self.limit.axis);
        let amplitude = along.hypot(across);
        let mut intervals = [(0.0, Real::INFINITY); 2];
        let count = if self.limit.cos_max <= -amplitude {
            1
        } else if self.limit.cos_max > amplitude {
            0
        } else {
            let phi = across.atan2(along);
            let delta = (self.limit.cos_max / amplitude).clamp(-1.0, 1.0).acos();
            let mut count = 0;
            for shift in [-TAU, 0.0, TAU] {
                let (enter, leave) = (phi - delta + shift, phi + delta + shift);
                if leave >= 0.0 && enter <= t_max && count < 2 {
                    intervals[count] = (enter.max(0.0), leave);
                    count += 1;
                }
            }
            count
        };
        for &(enter, leave) in &intervals[..count] {
            let shifted = Arc::new(
                arc.anchor,
                arc.length,
                arc.direction(enter),
                arc.velocity(enter) / arc.length,
            );
            let end = t_max.min(leave) - enter;
            match self.inner.first_exit(&shifted, end, iterations) {
                Exit::Clear { t, obstacle } if enter + t <= leave + 1e-12 => {
                    return if t == 0.0 && enter > 0.0 {
                        Exit::Clear {
                            t: enter,
                            obstacle: BEND_LIMIT,
                        }
                    } else {
                        Exit::Clear {
                            t: enter + t,
                            obstacle,
                        }
                    };
                }
                Exit::Unconverged => return Exit::Unconverged,
                _ => {}
            }
        }
        Exit::Blocked
    }

    fn exit_gradient(&self, obstacle: u32, arc: &Arc, t: Real) -> Vector {
        if obstacle == BEND_LIMIT {
            self.limit.axis
        } else {
            self.inner.exit_gradient(obstacle, arc, t)
        }
    }

    fn escape_gradient(&self, free_point: &Point) -> Option<Vector> {
        if !self.limit.allows(&self.free_direction) {
            return Some(self.limit.axis);
        }
        self.inner.escape_gradient(free_point)
    }

    fn refine_accuracy(&self) -> (Real, Real) {
        self.inner.refine_accuracy()
    }
}

/// 3D: the limit as the last constraint of the cap certificate, after the inner rule's: its
/// value `u . axis - cos(max_bend)` is linear in the direction, so on a patch it exceeds the
/// largest corner value by at most the bulge's length over `l`.
#[cfg(feature = "dim3")]
impl<M: ArcModel + CapRule> CapRule for BendLimited<'_, M> {
    fn constraint_count(&self) -> usize {
        self.inner.constraint_count() + 1
    }

    fn constraint_of(&self, obstacle: u32) -> u32 {
        if obstacle == BEND_LIMIT {
            self.inner.constraint_count() as u32
        } else {
            self.inner.constraint_of(obstacle)
        }
    }

    fn obstacle_of(&self, k: u32) -> u32 {
        if (k as usize) == self.inner.constraint_count() {
            BEND_LIMIT
        } else {
            self.inner.obstacle_of(k)
        }
    }

    fn may_block(&self, k: u32, point: &Point) -> bool {
        (k as usize) == self.inner.constraint_count() || self.inner.may_block(k, point)
    }

    fn value(&self, k: u32, direction: &Vector, point: &Point) -> Real {
        if (k as usize) == self.inner.constraint_count() {
            direction.dot(&self.limit.axis) - self.limit.cos_max
        } else {
            self.inner.value(k, direction, point)
        }
    }

    fn covers(&self, k: u32, shape: &PatchShape, worst: Real) -> Result<(), (Real, Real)> {
        if (k as usize) == self.inner.constraint_count() {
            let (radial, horizontal) =
                (shape.radial / shape.length, shape.horizontal / shape.length);
            if worst + radial + horizontal < -CLEAR_MARGIN {
                Ok(())
            } else {
                Err((radial, horizontal))
            }
        } else {
            self.inner.covers(k, shape, worst)
        }
    }

    fn cap_tolerance(&self) -> Real {
        self.inner.cap_tolerance()
    }

    fn one_cover(&self, k: u32) -> OneCover {
        if (k as usize) == self.inner.constraint_count() {
            OneCover::None
        } else {
            self.inner.one_cover(k)
        }
    }

    fn blocked_cap(&self, k: u32, anchor: &Point, length: Real) -> Option<DirectionCap> {
        if (k as usize) == self.inner.constraint_count() {
            None
        } else {
            self.inner.blocked_cap(k, anchor, length)
        }
    }

    fn hull_value(&self, k: u32, point: &Point) -> Real {
        self.inner.hull_value(k, point)
    }
}
