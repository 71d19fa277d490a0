//! The interface between the direction search and a clearance rule.

use super::arc::{Arc, Exit};
use crate::math::{Point, Real, Vector};

/// What the direction search needs to know of the constraints: where an arc from the free
/// direction first clears them, and the gradient (with respect to the link's end point) of
/// the constraint active at an exit. One implementation per [`Clearance`] rule.
pub(super) trait ArcModel {
    /// The first angle along `arc` (from 0) at which the link is clear, up to `t_max`.
    fn first_exit(&self, arc: &Arc, t_max: Real, iterations: &mut u32) -> Exit;
    /// [`first_exit`](Self::first_exit) with a guess of the exit angle (the exit of a nearby
    /// arc): a model may try it as its first jump, which saves most of a walk when the guess
    /// is good. Only a hint: the answer is the certified first exit either way.
    #[cfg_attr(feature = "dim2", allow(dead_code))]
    fn first_exit_near(&self, arc: &Arc, t_max: Real, _hint: Real, iterations: &mut u32) -> Exit {
        self.first_exit(arc, t_max, iterations)
    }
    /// The gradient of obstacle `obstacle`'s constraint at angle `t` of `arc`, with respect to
    /// the end point (only its direction matters).
    #[cfg_attr(feature = "dim2", allow(dead_code))]
    fn exit_gradient(&self, obstacle: u32, arc: &Arc, t: Real) -> Vector;
    /// 3D: the value of obstacle `obstacle`'s constraint at angle `t` of `arc` (zero on its
    /// surface, positive outside) and its gradient with respect to the end point, for the
    /// wedge-corner solve; None where the model has no such smooth value (the default).
    #[cfg_attr(feature = "dim2", allow(dead_code))]
    fn constraint(&self, _obstacle: u32, _arc: &Arc, _t: Real) -> Option<(Real, Vector)> {
        None
    }
    /// A gradient whose tangential part points out of the blocked set at the free point: 3D
    /// starts its sampled arcs there, 2D walks that way first.
    fn escape_gradient(&self, free_point: &Point) -> Option<Vector>;
    /// 3D: how exactly the direction refinement must place the minimum: (the accuracy of the
    /// exit angle, the step in psi below which it stops).
    #[cfg_attr(feature = "dim2", allow(dead_code))]
    fn refine_accuracy(&self) -> (Real, Real);
}
