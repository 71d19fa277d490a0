//! The `serde` feature: [`Obstacle`] as its [`ShapeSpec`], [`Scene`] as the list of its
//! obstacles, [`Trajectory`] as its parts. Reading one checks it as its constructor does: an
//! obstacle is built from its spec (bit for bit the one written), a trajectory's parts must fit
//! together and be finite.
//!
//! ```
//! # #[cfg(feature = "dim2")] {
//! use hypersnake2d::{Obstacle, Point, Scene};
//! let scene = Scene::new(vec![Obstacle::ball(Point::new(1.0, 0.0), 0.5).unwrap()]);
//! let text = serde_json::to_string(&scene).unwrap();
//! assert_eq!(text, r#"[{"shape":"ball","centre":[1.0,0.0],"radius":0.5}]"#);
//! let again: Scene = serde_json::from_str(&text).unwrap();
//! assert_eq!(again.obstacles(), scene.obstacles());
//! # }
//! ```

use crate::chain::StepReport;
use crate::math::{Real, DIM};
use crate::obstacle::{Obstacle, ShapeSpec};
use crate::scene::Scene;
use crate::trajectory::Trajectory;
use serde::de::Error as _;
use serde::ser::SerializeStruct;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

impl Serialize for Obstacle {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.spec().serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Obstacle {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        ShapeSpec::deserialize(deserializer)?
            .build()
            .map_err(D::Error::custom)
    }
}

impl Serialize for Scene {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.obstacles())
    }
}

impl<'de> Deserialize<'de> for Scene {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        Vec::<Obstacle>::deserialize(deserializer).map(Scene::new)
    }
}

impl Serialize for Trajectory {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut parts = serializer.serialize_struct("Trajectory", 4)?;
        parts.serialize_field("links", &self.links())?;
        parts.serialize_field("positions", self.positions())?;
        parts.serialize_field("reports", self.reports())?;
        parts.serialize_field("link_contacts", self.link_contacts())?;
        parts.end()
    }
}

/// A trajectory as written, before its parts are checked to fit.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Parts {
    links: usize,
    positions: Vec<Real>,
    reports: Vec<StepReport>,
    link_contacts: Vec<u8>,
}

impl<'de> Deserialize<'de> for Trajectory {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let Parts {
            links,
            positions,
            reports,
            link_contacts,
        } = Parts::deserialize(deserializer)?;
        let steps = reports.len();
        let expected = (steps + 1)
            .checked_mul(links + 1)
            .and_then(|joints| joints.checked_mul(DIM));
        if expected != Some(positions.len()) {
            return Err(D::Error::custom(format!(
                "`positions`: {} numbers, expected (steps + 1) x (links + 1) x {DIM} = ({steps} + 1) x ({links} + 1) x {DIM}",
                positions.len()
            )));
        }
        if steps.checked_mul(links) != Some(link_contacts.len()) {
            return Err(D::Error::custom(format!(
                "`link_contacts`: {} numbers, expected steps x links = {steps} x {links}",
                link_contacts.len()
            )));
        }
        if let Some(k) = positions.iter().position(|value| !value.is_finite()) {
            return Err(D::Error::custom(format!(
                "`positions[{k}]`: {} is not a finite number",
                positions[k]
            )));
        }
        Ok(Trajectory::from_parts(
            links,
            positions,
            reports,
            link_contacts,
        ))
    }
}

/// A number that may be infinite (a step's smallest clearance with no obstacle near), written
/// `null` when it is: JSON has no infinity.
pub(crate) mod infinity_as_null {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(value: &Real, serializer: S) -> Result<S::Ok, S::Error> {
        value.is_finite().then_some(*value).serialize(serializer)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Real, D::Error> {
        Ok(Option::<Real>::deserialize(deserializer)?.unwrap_or(Real::INFINITY))
    }
}
