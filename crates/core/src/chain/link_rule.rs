//! One link of a chain stepped: the one place a chain's link step is made, serially or on
//! several threads.

use crate::error::Error;
use crate::link_step::{BendLimit, LinkStepOutcome, LinkStepSolver, LinkStepStatus};
use crate::math::{Point, Real};
use crate::scene::{NearCache, Scene};
use crate::tractrix::{tractrix_end_unchecked, Follow};

/// Obstacles touching a link's end after its step, as a chain keeps the count.
#[inline]
pub(crate) fn contact_count(outcome: &LinkStepOutcome) -> u8 {
    outcome.contacts.len().min(u8::MAX as usize) as u8
}

/// What a chain's link step needs besides the chain's state: its lengths, follow rule and joint
/// limits. The one place a link of a chain is stepped, serially or on several threads.
#[derive(Clone, Copy)]
pub(crate) struct LinkRule<'a> {
    pub(super) lengths: &'a [Real],
    pub(super) follow: Follow,
    pub(super) bend_limits: &'a [Real],
    pub(super) max_bend: &'a [Real],
}

impl LinkRule<'_> {
    /// Link `link`'s step: its joints were at `front_old` and `old_position`; the joint in
    /// front is now at `anchor`, and the one in front of that at `anchor_front` (any point for
    /// the first link). An outcome that is no step (infeasible, unconverged) is the caller's
    /// to turn into the chain's error ([`LinkRule::failure`]). `cutoff`: the smallest clearance
    /// of the (sub-)step's links before this one, which this link's clearance need only be
    /// exact below (see [`LinkStepSolver::set_clearance_cutoff`]), so that the step's smallest
    /// clearance is exact; the cutoff stays set on `solver`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(crate) fn solve(
        &self,
        solver: &mut LinkStepSolver,
        near: &mut NearCache,
        cutoff: Real,
        scene: &Scene,
        link: usize,
        front_old: &Point,
        old_position: &Point,
        anchor: &Point,
        anchor_front: &Point,
    ) -> LinkStepOutcome {
        let length = self.lengths[link];
        let previous_direction = (old_position - front_old) / length;
        let target = self.target(front_old, old_position, anchor);
        let limit = self.bend_limit(link, anchor, anchor_front);
        // A clearance the step's smallest so far already undercuts need not be exact.
        solver.set_clearance_cutoff(cutoff);
        solver.solve_limited(
            scene,
            anchor,
            &target,
            length,
            &previous_direction,
            limit.as_ref(),
            Some(near),
        )
    }

    /// The chain's error for a link step that [`LinkRule::solve`] could not make (same
    /// arguments, and `solver` as that step left it).
    #[allow(clippy::too_many_arguments)]
    #[cold]
    #[inline(never)]
    pub(crate) fn failure(
        &self,
        solver: &mut LinkStepSolver,
        scene: &Scene,
        step: usize,
        link: usize,
        front_old: &Point,
        old_position: &Point,
        anchor: &Point,
        anchor_front: &Point,
        status: LinkStepStatus,
    ) -> Error {
        if status == LinkStepStatus::Unconverged {
            return Error::LinkStepUnconverged { step, link };
        }
        let obstacles = solver
            .nearby_obstacles()
            .iter()
            .map(|&j| j as usize)
            .collect();
        if self.bend_limit(link, anchor, anchor_front).is_some() {
            // Infeasible within the limit: is the limit to blame?
            let length = self.lengths[link];
            let previous_direction = (old_position - front_old) / length;
            let target = self.target(front_old, old_position, anchor);
            let unlimited =
                solver.solve_unchecked(scene, anchor, &target, length, &previous_direction);
            if unlimited.status != LinkStepStatus::Infeasible {
                return Error::BendLimitInfeasible {
                    step,
                    joint: link,
                    link,
                    max_bend: self.max_bend[(link - 1).min(self.max_bend.len() - 1)],
                };
            }
        }
        Error::InfeasibleLinkStep {
            step,
            link,
            obstacles,
        }
    }

    /// The point the link step projects onto the clear part of the sphere of reach: the old
    /// position, or with the exact rule the tractrix end point, which in free space is already
    /// on the sphere, so that the projection keeps it.
    #[inline(always)]
    fn target(&self, front_old: &Point, old_position: &Point, anchor: &Point) -> Point {
        match self.follow {
            Follow::Projection => *old_position,
            Follow::ExactTractrix => tractrix_end_unchecked(front_old, anchor, old_position),
        }
    }

    /// The joint limit on `link` (its bend from the link in front, already moved, from
    /// `anchor_front` to `anchor`), if any.
    #[inline(always)]
    fn bend_limit(&self, link: usize, anchor: &Point, anchor_front: &Point) -> Option<BendLimit> {
        if link == 0 || self.bend_limits.is_empty() {
            return None;
        }
        let cos_max = self.bend_limits[(link - 1).min(self.bend_limits.len() - 1)];
        let front = anchor - anchor_front;
        Some(BendLimit {
            axis: front / front.norm(),
            cos_max,
        })
    }
}
