//! What a link step hands back.

use crate::math::{Point, Real};

/// What a link step found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LinkStepStatus {
    /// The free (tractrix) point is clear of every obstacle: closed form.
    Free,
    /// The free point is blocked; the solution touches one or more obstacles.
    Contact,
    /// The arc walk did not converge and the clarabel fallback solved the step.
    Fallback,
    /// Every direction is blocked: no point at distance `l` from the anchor is clear.
    Infeasible,
    /// Neither the walk nor the fallback converged (the output position is the free point).
    Unconverged,
}

/// Up to four obstacles in contact with a link's end point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Contacts {
    indices: [u32; 4],
    // Two bytes each, though neither passes 255, so that the struct has no padding: with
    // padding, an outcome was built on the stack and copied out by loads wider than the
    // stores that wrote it, which stall.
    count: u16,
    overflow: u16,
}

impl Contacts {
    pub(super) fn push(&mut self, index: u32) {
        if (self.count as usize) < self.indices.len() {
            self.indices[self.count as usize] = index;
            self.count += 1;
        } else if self.overflow < u8::MAX as u16 {
            self.overflow += 1;
        }
    }

    /// How many obstacles are in contact (including any beyond the four kept).
    pub fn len(&self) -> usize {
        self.count as usize + self.overflow as usize
    }

    /// Whether no obstacle is in contact.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The indices of (up to four of) the obstacles in contact, ascending.
    pub fn indices(&self) -> &[u32] {
        &self.indices[..self.count as usize]
    }
}

/// The result of one link step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkStepOutcome {
    /// The follower's new position (`|position - anchor| = length`).
    pub position: Point,
    /// What happened.
    pub status: LinkStepStatus,
    /// The obstacles whose clearance at `position` is below the contact tolerance.
    pub contacts: Contacts,
    /// The smallest clearance over the obstacles near the link (infinity if none): in whole-body
    /// mode the segment's distance minus the body radius, with the paper's rule `g - 1` of the
    /// end point.
    pub clearance: Real,
    /// Newton and bracketing iterations spent (0 for a free step).
    pub iterations: u32,
    /// Whether the link ended on its joint limit (bent by the largest angle allowed).
    pub at_bend_limit: bool,
}
