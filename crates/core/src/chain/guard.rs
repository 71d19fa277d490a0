//! The tunnelling guard: whether a link's straight motion between two states may have carried
//! it through an obstacle, and whether splitting the step can shrink a flagged move.

use crate::link_step::{Clearance, LinkStepSettings};
use crate::math::parry::bounding_volume::BoundingVolume;
use crate::math::{Aabb, Point, Real};
use crate::scene::{NearCache, Scene};
use crate::sweep_depth::{sweep_may_reach, Sweep};

/// One link's flagged moves in the step being made: the largest move of a sweep that the
/// guard could not certify at the last level of splitting (sub-step count) at which the link
/// was flagged, and the same at the flagged level before, with whether that one had shrunk
/// from its own predecessor. A move that has not shrunk over two doublings is a jump of the
/// link step's answer (to another exit), which splitting cannot shrink.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct GuardRecord {
    step: u64,
    pieces: u32,
    moved: Real,
    // 0: the link was not flagged at an earlier level of this step.
    before_pieces: u32,
    before_moved: Real,
    before_unshrunk: bool,
}

impl GuardRecord {
    /// Whether `moved` at `pieces` sub-steps has not shrunk from the flagged level before.
    fn unshrunk(&self, pieces: u32, moved: Real) -> bool {
        self.before_pieces > 0 && {
            let doublings = (pieces / self.before_pieces).max(1).ilog2() as i32;
            moved >= UNSHRUNK.powi(doublings) * self.before_moved
        }
    }
}

/// A flagged move at least this share of its size with half as many sub-steps has not shrunk
/// (a quarter of it, with a quarter as many: halving the head's move halves a move that
/// follows it; a jump keeps its size).
const UNSHRUNK: Real = 0.75;

/// How deep (a share of its inradius plus the body radius) a link's straight motion between
/// two states may enter an obstacle before the step is split. A move shorter than the
/// inradius reaches at most half of it; so does the guard's certificate.
const TUNNEL_DEPTH: Real = 0.5;

/// Records a flagged move of a link (its guard record `record`) at this level of splitting
/// (`pieces` sub-steps) of step `step` (the chain's count of steps begun), and says whether
/// splitting further may shrink it: not when it has failed to shrink over two doublings.
pub(super) fn shrinkable(record: &mut GuardRecord, step: u64, pieces: u32, moved: Real) -> bool {
    if record.step != step {
        *record = GuardRecord {
            step,
            pieces,
            moved,
            ..GuardRecord::default()
        };
        return true;
    }
    if record.pieces != pieces {
        // A new level: the last one becomes the level before.
        let unshrunk = record.unshrunk(record.pieces, record.moved);
        *record = GuardRecord {
            step,
            pieces,
            moved,
            before_pieces: record.pieces,
            before_moved: record.moved,
            before_unshrunk: unshrunk,
        };
    } else {
        record.moved = record.moved.max(moved);
    }
    !(record.before_unshrunk && record.unshrunk(pieces, moved))
}

/// The tunnelling guard's test of one link's motion in an unsplit (sub-)step, for the rule in
/// force (whole body: the link; the paper's rule: its follower joint).
#[derive(Clone, Copy)]
pub(crate) struct Guard {
    body: bool,
    radius: Real,
    // Squared: below this move no point of the body can reach half-way into any obstacle (a
    // point moving `m` on a straight line between two clear places is never deeper than
    // `m/2`), compared with squared moves so that a free link takes no root for it; infinite
    // when the guard is off.
    unguarded_squared: Real,
}

impl Guard {
    /// The guard for `scene` and `settings`; `on: false` flags nothing.
    pub(crate) fn new(scene: &Scene, settings: &LinkStepSettings, on: bool) -> Self {
        let body = settings.clearance == Clearance::Body;
        let radius = if body { settings.body_radius } else { 0.0 };
        let unguarded = scene.smallest_inradius() + radius;
        Self {
            body,
            radius,
            unguarded_squared: if on {
                unguarded * unguarded
            } else {
                Real::INFINITY
            },
        }
    }

    /// Whether a link whose ends moved by these squared distances (front, follower) moved
    /// far enough for its motion to reach half-way into some obstacle of the scene: then
    /// [`certify`](Self::certify) decides.
    #[inline(always)]
    pub(crate) fn may_matter(&self, front_squared: Real, follower_squared: Real) -> bool {
        let sweep_squared = if self.body {
            front_squared.max(follower_squared)
        } else {
            follower_squared
        };
        sweep_squared >= self.unguarded_squared
    }

    /// Whether the link's straight motion from its ends `before` (front, follower) to `after`
    /// may reach deeper than `TUNNEL_DEPTH` of an obstacle's inradius plus the radius into it:
    /// the motion's largest move if so. The obstacles whose boxes meet the sweep's, of those
    /// thin enough for its move to matter, are certified one by one ([`sweep_may_reach`]),
    /// found through the link's broad-phase cache `cache` where it covers the sweep.
    #[inline(never)]
    pub(crate) fn certify(
        &self,
        scene: &Scene,
        before: [Point; 2],
        after: [Point; 2],
        cache: &NearCache,
        near: &mut Vec<u32>,
    ) -> Option<Real> {
        let sweep = if self.body {
            Sweep { before, after }
        } else {
            Sweep {
                before: [before[1]; 2],
                after: [after[1]; 2],
            }
        };
        let radius = self.radius;
        let moved = sweep.largest_move();
        let [a0, x0] = sweep.before;
        let [a1, x1] = sweep.after;
        let query = Aabb::new(a0.inf(&x0).inf(&a1).inf(&x1), a0.sup(&x0).sup(&a1).sup(&x1))
            .loosened(radius);
        scene.obstacles_meeting(&query, cache, near);
        near.iter()
            .any(|&index| {
                let obstacle = &scene.obstacles()[index as usize];
                let reach = obstacle.inradius() + radius;
                moved >= reach && sweep_may_reach(obstacle, &sweep, radius, TUNNEL_DEPTH * reach)
            })
            .then_some(moved)
    }
}
