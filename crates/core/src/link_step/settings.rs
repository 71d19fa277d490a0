//! The link-step solver's settings and the clearance rule.

use crate::error::Error;
use crate::math::Real;
use serde::{Deserialize, Serialize};

/// Which part of the body must keep clear of the obstacles.
///
/// ```
/// # use hypersnake2d::{Clearance, LinkStepSettings};
/// assert_eq!(LinkStepSettings::default().clearance, Clearance::Body);
/// assert_eq!(LinkStepSettings::paper().clearance, Clearance::Joints);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Clearance {
    /// Every link, as a capsule of radius `body_radius` about its segment, keeps out of every
    /// obstacle: the Euclidean distance from each segment to each obstacle is at least the
    /// radius (parry's GJK on the obstacle's support map). The default.
    #[default]
    Body,
    /// Only the joints keep out (gauge `>= 1`); the segments between them may cut corners.
    /// The paper's rule, kept to reproduce the paper.
    Joints,
}

/// Settings of the link-step solver: one flat struct, checked by [`LinkStepSettings::validate`]
/// when a solver is made from it. serde reads it with every field optional (a missing one takes
/// its default) and no other field allowed, as a scene file's `settings` are, but for
/// `search_directions`: deprecated (it has had no effect since the 3D search certifies its
/// answer), read and ignored so that older scene files still load, and never written.
///
/// ```
/// # use hypersnake2d::{Clearance, LinkStepSettings};
/// let settings = LinkStepSettings { body_radius: 0.05, ..LinkStepSettings::default() };
/// assert!(settings.validate().is_ok());
/// assert!(LinkStepSettings { angle_tolerance: 0.0, ..settings }.validate().is_err());
/// // A radius means nothing when only the joints are checked.
/// assert!(LinkStepSettings { clearance: Clearance::Joints, ..settings }.validate().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "SettingsFields")]
pub struct LinkStepSettings {
    /// How near (radians) the answer's angle from the free direction comes to the least angle
    /// of any clear direction. An arc's exit is certified to it (no clear stretch wider is left
    /// unchecked before it), and in 3D the cap of directions within the answer's angle less
    /// this (at least 1e-9) is certified blocked. Default 1e-10.
    pub angle_tolerance: Real,
    /// Iterations allowed to one arc walk, and to the 3D direction refinement, before the
    /// fallback solver takes over. Default 500.
    pub max_iterations: u32,
    /// An obstacle whose clearance `g - 1` at the solution is below this counts as a contact.
    /// Default 1e-9.
    pub contact_tolerance: Real,
    /// Whether a walk that does not converge is handed to the clarabel fallback (otherwise the
    /// step reports [`LinkStepStatus::Unconverged`](super::LinkStepStatus::Unconverged)). Default true. Joints mode only: the
    /// fallback's cone program has no segment distance.
    pub fallback: bool,
    /// What must keep clear: every link ([`Clearance::Body`], the default) or only the joints
    /// ([`Clearance::Joints`], the paper's rule).
    pub clearance: Clearance,
    /// The body's radius `r` (links are capsules): each segment keeps a distance `>= r` from
    /// every obstacle. A finite number `>= 0`, and 0 in joints mode. Default 0.
    pub body_radius: Real,
}

impl Default for LinkStepSettings {
    fn default() -> Self {
        Self {
            angle_tolerance: 1e-10,
            max_iterations: 500,
            contact_tolerance: 1e-9,
            fallback: true,
            clearance: Clearance::Body,
            body_radius: 0.0,
        }
    }
}

impl LinkStepSettings {
    /// The paper's rule: only the joints keep out of the obstacles (the defaults otherwise).
    ///
    /// ```
    /// # use hypersnake2d::{Clearance, LinkStepSettings};
    /// let paper = LinkStepSettings::paper();
    /// assert_eq!((paper.clearance, paper.body_radius), (Clearance::Joints, 0.0));
    /// ```
    pub fn paper() -> Self {
        Self {
            clearance: Clearance::Joints,
            ..Self::default()
        }
    }

    /// Checks every field; the error names the first that is out of range.
    pub fn validate(&self) -> Result<(), Error> {
        let invalid = |field, value: Real, expected| {
            Err(Error::InvalidSetting {
                field,
                value,
                expected,
            })
        };
        if !(self.angle_tolerance > 0.0 && self.angle_tolerance < 1e-3) {
            return invalid(
                "angle_tolerance",
                self.angle_tolerance,
                "a number in (0, 1e-3)",
            );
        }
        if self.max_iterations < 1 {
            return invalid("max_iterations", self.max_iterations as Real, "at least 1");
        }
        if !(self.contact_tolerance >= 0.0 && self.contact_tolerance.is_finite()) {
            return invalid(
                "contact_tolerance",
                self.contact_tolerance,
                "a finite number >= 0",
            );
        }
        if !(self.body_radius >= 0.0 && self.body_radius.is_finite()) {
            return invalid("body_radius", self.body_radius, "a finite number >= 0");
        }
        if self.clearance == Clearance::Joints && self.body_radius != 0.0 {
            return invalid(
                "body_radius",
                self.body_radius,
                "0 when clearance is Joints (only Body clearance has a radius)",
            );
        }
        Ok(())
    }
}

/// What serde reads a [`LinkStepSettings`] from: its fields, each optional, and the deprecated
/// `search_directions`, read (any value) and dropped.
#[derive(Deserialize)]
#[serde(default, deny_unknown_fields)]
struct SettingsFields {
    angle_tolerance: Real,
    max_iterations: u32,
    contact_tolerance: Real,
    fallback: bool,
    clearance: Clearance,
    body_radius: Real,
    /// Deprecated: without effect, ignored.
    #[serde(rename = "search_directions")]
    _search_directions: Option<serde::de::IgnoredAny>,
}

impl Default for SettingsFields {
    fn default() -> Self {
        let LinkStepSettings {
            angle_tolerance,
            max_iterations,
            contact_tolerance,
            fallback,
            clearance,
            body_radius,
        } = LinkStepSettings::default();
        Self {
            angle_tolerance,
            max_iterations,
            contact_tolerance,
            fallback,
            clearance,
            body_radius,
            _search_directions: None,
        }
    }
}

impl From<SettingsFields> for LinkStepSettings {
    fn from(fields: SettingsFields) -> Self {
        let SettingsFields {
            angle_tolerance,
            max_iterations,
            contact_tolerance,
            fallback,
            clearance,
            body_radius,
            _search_directions,
        } = fields;
        Self {
            angle_tolerance,
            max_iterations,
            contact_tolerance,
            fallback,
            clearance,
            body_radius,
        }
    }
}
