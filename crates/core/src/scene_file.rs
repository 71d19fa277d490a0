//! Scene files (JSON), read by serde so that the same file loads in Rust and Python.
//!
//! A scene file holds the obstacles, the initial chain, the head path and (optionally) the
//! link-step settings of one simulation:
//!
//! ```json
//! {
//!   "dim": 2,
//!   "name": "one block",
//!   "obstacles": [
//!     { "centre": [1.5, 1.0], "semi_axes": [0.6, 0.6], "exponents": [0.3], "angle": 0.0 }
//!   ],
//!   "chain": { "straight": { "head": [0, 0], "direction": [-1, 0], "length": 3.0, "links": 20 } },
//!   "path": { "rounded_polyline": { "corners": [[0, 0], [2.1, 0], [2.1, 2]], "radius": 0.3,
//!                                   "spacing": 0.1, "steps": 40 } },
//!   "settings": { "max_iterations": 200 }
//! }
//! ```
//!
//! - `dim`: 2 or 3; it must match the crate that reads the file ([`scene_file_dim`] tells
//!   which crate to use).
//! - `obstacles[k]`: a `shape` and its fields (any other field is an error), as
//!   [`ShapeSpec`] reads them:
//!   - `"superquadric"` (or no `shape`): `centre` (DIM numbers), `semi_axes` (DIM positive
//!     numbers), `exponents` (`[eps]` in 2D, `[eps1, eps2]` in 3D, each in (0, 1]) and a
//!     rotation;
//!   - `"ball"`: `centre`, `radius`; `"cuboid"`: `centre`, `half_extents`, a rotation;
//!   - `"capsule"`, `"cylinder"` (3D): `start`, `end` (the axis), `radius`;
//!   - `"convex_polytope"` (`"convex_hull"` is read as this name too): `points`;
//!     `"triangle_mesh"` (3D, closed): `vertices`, `triangles` (three vertex indices each);
//!     `"polygon"` (2D, simple, not necessarily convex): `vertices` in order.
//!
//!   A rotation is `angle` (radians, 2D), or `quaternion` (`[w, x, y, z]`,
//!   normalised on reading) or `euler` (`[roll, pitch, yaw]` radians, nalgebra's convention)
//!   in 3D, or an exact unit rotation (`unit_complex` `[cos, sin]` in 2D, `unit_quaternion`
//!   `[w, x, y, z]` in 3D, taken as it is); none means no rotation.
//! - `chain`: `{"straight": {"head", "direction", "length", "links"}}` or `{"points": [[..],
//!   ..]}` (head first).
//! - `path`: `{"points": [[..], ..]}` (one head position per step) or `{"rounded_polyline":
//!   {"corners", "radius", "spacing", "steps"}}` (see [`rounded_polyline`]).
//! - `settings` (optional, every field optional): the fields of [`LinkStepSettings`], by
//!   serde (`"clearance"`: `"body"` or `"joints"`), and the chain's `follow` rule
//!   (`"projection"` or `"exact_tractrix"`), joint limits `max_bend` (radians: one for every
//!   joint, or one per joint) and `max_substeps` ([`SettingsSpec`]).
//!
//! Unknown fields are rejected, so that a misspelt name does not pass silently. Every error
//! is an [`Error::SceneFile`] naming the field (as a path: `obstacles[2].semi_axes`) and what
//! was expected, with serde_json's line and column for syntax and type errors. A file larger
//! than [`MAX_SCENE_FILE_BYTES`] is refused before it is read whole.
//!
//! ```
//! # #[cfg(feature = "dim2")] {
//! let text = r#"{"dim": 2,
//!   "obstacles": [{"centre": [1.5, 1.0], "semi_axes": [0.6, 0.6], "exponents": [0.3]}],
//!   "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 3.0, "links": 20}},
//!   "path": {"points": [[0.1, 0], [0.2, 0]]}}"#;
//! let loaded = hypersnake2d::scene_file::parse_scene_file(text).unwrap();
//! assert_eq!((loaded.chain.links(), loaded.path.len()), (20, 2));
//! let bad = hypersnake2d::scene_file::parse_scene_file(&text.replace("semi_axes", "semiaxes")).unwrap_err();
//! assert!(bad.to_string().contains("semiaxes"));
//! # }
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::chain::Chain;
use crate::error::Error;
use crate::head_path::rounded_polyline;
use crate::link_step::LinkStepSettings;
use crate::math::{Point, Real, DIM};
use crate::obstacle::ShapeSpec;
use crate::scene::Scene;
use crate::tractrix::Follow;

/// The parameters of a straight chain.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StraightChainSpec {
    /// The head (joint 0).
    pub head: Vec<Real>,
    /// The direction from the head to the tail (any non-zero length).
    pub direction: Vec<Real>,
    /// The total length of the body.
    pub length: Real,
    /// The number of equal links.
    pub links: usize,
}

/// The initial chain of a scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChainSpec {
    /// A straight chain of equal links.
    Straight(StraightChainSpec),
    /// A chain through these joints, head first.
    Points(Vec<Vec<Real>>),
}

/// The parameters of a rounded-polyline head path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoundedPolylineSpec {
    /// The corners of the polyline (the first is where the head starts).
    pub corners: Vec<Vec<Real>>,
    /// The radius of the arcs that round the interior corners.
    pub radius: Real,
    /// The arc length between head positions.
    pub spacing: Real,
    /// The number of steps (head positions).
    pub steps: usize,
}

/// The head path of a scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PathSpec {
    /// One head position per step.
    Points(Vec<Vec<Real>>),
    /// A polyline with rounded corners sampled at equal arc length.
    RoundedPolyline(RoundedPolylineSpec),
}

/// The settings of a scene file: the link step's ([`LinkStepSettings`], by serde) and the
/// chain's; a missing field takes its default.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettingsSpec {
    /// The link-step settings.
    #[serde(flatten)]
    pub link_step: LinkStepSettings,
    /// How the followers move ([`Chain::with_follow`]): `"projection"` (the default) or
    /// `"exact_tractrix"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub follow: Option<FollowSpec>,
    /// Joint limits ([`Chain::with_max_bend`]): one angle in radians for every joint, or one
    /// per joint between two links; none by default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_bend: Option<Vec<Real>>,
    /// The bound on sub-steps per step ([`Chain::with_max_substeps`]; default 1024).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_substeps: Option<u32>,
}

/// The follow rule of a scene file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FollowSpec {
    /// [`Follow::Projection`].
    Projection,
    /// [`Follow::ExactTractrix`].
    ExactTractrix,
}

impl SettingsSpec {
    /// The chain with these settings and the chain-level ones (follow rule, joint limits,
    /// sub-step bound) applied.
    fn apply(&self, chain: Chain) -> Result<Chain, Error> {
        let mut chain = chain
            .with_settings(self.link_step)
            .map_err(|e| in_field("settings", e))?
            .with_follow(match self.follow {
                Some(FollowSpec::ExactTractrix) => Follow::ExactTractrix,
                Some(FollowSpec::Projection) | None => Follow::Projection,
            });
        if let Some(max_bend) = &self.max_bend {
            chain = chain
                .with_max_bend(max_bend)
                .map_err(|e| in_field("settings.max_bend", e))?;
        }
        if let Some(max_substeps) = self.max_substeps {
            chain = chain
                .with_max_substeps(max_substeps)
                .map_err(|e| in_field("settings.max_substeps", e))?;
        }
        Ok(chain)
    }
}

/// A whole scene file, as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// 2 or 3.
    pub dim: usize,
    /// A name for the scene (used in reports and file names).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The obstacles.
    #[serde(default, deserialize_with = "obstacle_specs")]
    pub obstacles: Vec<ShapeSpec>,
    /// The initial chain.
    pub chain: ChainSpec,
    /// The head path.
    pub path: PathSpec,
    /// Link-step and chain settings (a field the file leaves out takes its default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settings: Option<SettingsSpec>,
}

/// A scene file made ready to simulate.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    /// The scene's name (`"scene"` if the file gives none).
    pub name: String,
    /// The obstacles.
    pub scene: Scene,
    /// The initial chain, already carrying the file's settings.
    pub chain: Chain,
    /// The head positions, one per step.
    pub path: Vec<Point>,
    /// The link-step settings (defaults for fields the file leaves out).
    pub settings: LinkStepSettings,
}

/// The most bytes a scene file may hold (256 MiB): [`load_scene_file`] stops reading there, so
/// that a huge file (or `/dev/zero`) is an error and not a process that runs out of memory.
pub const MAX_SCENE_FILE_BYTES: usize = 256 << 20;

/// The most links a scene file's straight chain may have.
const MAX_LINKS: usize = 10_000_000;
/// The most head positions a scene file's rounded polyline may give.
const MAX_PATH_POINTS: usize = 100_000_000;

fn file_error(message: String) -> Error {
    Error::SceneFile(message)
}

fn point(field: &str, values: &[Real]) -> Result<Point, Error> {
    if values.len() != DIM {
        return Err(file_error(format!(
            "`{field}`: expected {DIM} numbers, got {}",
            values.len()
        )));
    }
    if let Some(value) = values.iter().find(|v| !v.is_finite()) {
        return Err(file_error(format!(
            "`{field}`: {value} is not a finite number"
        )));
    }
    Ok(Point::from_slice(values))
}

fn points(field: &str, rows: &[Vec<Real>]) -> Result<Vec<Point>, Error> {
    rows.iter()
        .enumerate()
        .map(|(k, row)| point(&format!("{field}[{k}]"), row))
        .collect()
}

fn in_field(field: &str, error: Error) -> Error {
    file_error(format!("`{field}`: {error}"))
}

/// The obstacles of a file, each read as a [`ShapeSpec`]; an error names the obstacle and the
/// path of its field (`obstacles[2].semi_axes`).
fn obstacle_specs<'de, D: serde::Deserializer<'de>>(
    deserializer: D,
) -> Result<Vec<ShapeSpec>, D::Error> {
    use serde::de::Error as _;
    Vec::<serde_json::Value>::deserialize(deserializer)?
        .into_iter()
        .enumerate()
        .map(|(k, entry)| {
            ShapeSpec::from_value(entry).map_err(|error| {
                let dot = if error.path.is_empty() || error.path.starts_with('[') {
                    ""
                } else {
                    "."
                };
                D::Error::custom(format!(
                    "`obstacles[{k}]{dot}{}`: {}",
                    error.path, error.message
                ))
            })
        })
        .collect()
}

impl SceneFile {
    /// Parses the JSON text (no checks beyond its structure); an error names the field's path.
    ///
    /// ```
    /// # use hypersnake2d::scene_file::SceneFile;
    /// let text = r#"{"dim": 2, "obstacles": [{"centre": [0, 0], "semi_axes": [1, 1], "exponents": [1]}],
    ///   "chain": {"points": [[0, 0], [1, 0]]}, "path": {"points": "wide"}}"#;
    /// let err = SceneFile::from_json(text).unwrap_err().to_string();
    /// assert!(err.contains("`path.points`") && err.contains("line 2"), "{err}");
    /// ```
    pub fn from_json(text: &str) -> Result<Self, Error> {
        parse_json(text)
    }

    /// The JSON text of this file, pretty-printed.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene file always serialises")
    }

    /// Checks every field and builds the scene, the chain and the head path.
    pub fn load(&self) -> Result<LoadedScene, Error> {
        if self.dim != DIM {
            return Err(file_error(format!(
                "`dim`: the file is {}D, this reader is {DIM}D (choose the reader by `dim`)",
                self.dim
            )));
        }
        let obstacles = self
            .obstacles
            .iter()
            .enumerate()
            .map(|(k, spec)| {
                spec.build()
                    .map_err(|e| in_field(&format!("obstacles[{k}]"), e))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let settings_spec = self.settings.clone().unwrap_or_default();
        let settings = settings_spec.link_step;
        settings.validate().map_err(|e| in_field("settings", e))?;
        let chain = match &self.chain {
            ChainSpec::Straight(spec) if spec.links > MAX_LINKS => {
                return Err(file_error(format!(
                    "`chain.straight.links`: is {}, expected at most {MAX_LINKS}",
                    spec.links
                )))
            }
            ChainSpec::Straight(spec) => Chain::straight(
                point("chain.straight.head", &spec.head)?,
                point("chain.straight.direction", &spec.direction)?.coords,
                spec.length,
                spec.links,
            )
            .map_err(|e| in_field("chain.straight", e))?,
            ChainSpec::Points(rows) => Chain::from_points(points("chain.points", rows)?)
                .map_err(|e| in_field("chain.points", e))?,
        };
        let chain = settings_spec.apply(chain)?;
        let path = match &self.path {
            PathSpec::Points(rows) => points("path.points", rows)?,
            PathSpec::RoundedPolyline(spec) => {
                let corners = points("path.rounded_polyline.corners", &spec.corners)?;
                // The rounded curve is no longer than the polyline: bound the samples so that
                // an absurd `steps` never reaches an allocation.
                let length: Real = corners.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
                let bound = (length / spec.spacing).floor() + 2.0;
                let steps = if spec.spacing > 0.0 && bound.is_finite() && bound < spec.steps as Real
                {
                    bound as usize
                } else {
                    spec.steps
                };
                if steps > MAX_PATH_POINTS {
                    return Err(file_error(format!(
                        "`path.rounded_polyline.steps`: the curve would give {steps} points, expected at most {MAX_PATH_POINTS}"
                    )));
                }
                rounded_polyline(&corners, spec.radius, spec.spacing, steps)
                    .map_err(|e| in_field("path.rounded_polyline", e))?
            }
        };
        if path.is_empty() {
            return Err(file_error(String::from(
                "`path`: gives no head position (at least one step is needed)",
            )));
        }
        Ok(LoadedScene {
            name: self.name.clone().unwrap_or_else(|| String::from("scene")),
            scene: Scene::new(obstacles),
            chain,
            path,
            settings,
        })
    }
}

/// The dimension (`dim` field) a scene file declares, so that a caller can pick the
/// `hypersnake2d` or `hypersnake3d` reader.
///
/// ```
/// # #[cfg(feature = "dim2")] use hypersnake2d as hs;
/// # #[cfg(feature = "dim3")] use hypersnake3d as hs;
/// assert_eq!(hs::scene_file::scene_file_dim(r#"{"dim": 3, "chain": 0}"#).unwrap(), 3);
/// assert!(hs::scene_file::scene_file_dim("{}").is_err());
/// ```
pub fn scene_file_dim(text: &str) -> Result<usize, Error> {
    #[derive(Deserialize)]
    struct Dim {
        dim: usize,
    }
    let Dim { dim } = parse_json(text)?;
    if dim == 2 || dim == 3 {
        Ok(dim)
    } else {
        Err(file_error(format!("`dim`: expected 2 or 3, got {dim}")))
    }
}

/// Parses JSON text into `T`; an error names the path of the field where it arose (and
/// serde_json's line and column). An obstacle's error names its own path already
/// (`obstacles[2].semi_axes`, see [`ShapeSpec`]) and is kept as it is.
fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, Error> {
    let mut deserializer = serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut deserializer).map_err(|error| {
        let path = error.path().to_string();
        let inner = error.into_inner();
        let message = inner.to_string();
        if path == "." || inner.is_syntax() || inner.is_eof() || message.starts_with('`') {
            file_error(message)
        } else {
            file_error(format!("`{path}`: {message}"))
        }
    })?;
    deserializer
        .end()
        .map_err(|error| file_error(error.to_string()))?;
    Ok(value)
}

/// The name a scene file gives (`None` if it gives none), read without checking the rest.
///
/// ```
/// # use hypersnake2d::scene_file::scene_file_name;
/// assert_eq!(scene_file_name(r#"{"dim": 2, "name": "maze"}"#).unwrap().as_deref(), Some("maze"));
/// assert_eq!(scene_file_name(r#"{"dim": 2}"#).unwrap(), None);
/// ```
pub fn scene_file_name(text: &str) -> Result<Option<String>, Error> {
    #[derive(Deserialize)]
    struct Name {
        #[serde(default)]
        name: Option<String>,
    }
    Ok(parse_json::<Name>(text)?.name)
}

/// Reads a scene file's text: at most [`MAX_SCENE_FILE_BYTES`] (a larger file is an error
/// before it is read whole), read once (a pipe or `/dev/stdin` works), as UTF-8.
pub fn read_scene_file(path: impl AsRef<Path>) -> Result<String, Error> {
    use std::io::Read;
    let path = path.as_ref();
    let cannot = |e: std::io::Error| file_error(format!("cannot read {}: {e}", path.display()));
    let file = std::fs::File::open(path).map_err(cannot)?;
    let mut bytes = Vec::new();
    file.take(MAX_SCENE_FILE_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() > MAX_SCENE_FILE_BYTES {
        return Err(file_error(format!(
            "{} is larger than {MAX_SCENE_FILE_BYTES} bytes, the most a scene file may hold",
            path.display()
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        file_error(format!(
            "{} is not UTF-8 text (invalid byte at offset {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Parses and checks a scene file's JSON text.
pub fn parse_scene_file(text: &str) -> Result<LoadedScene, Error> {
    SceneFile::from_json(text)?.load()
}

/// Reads, parses and checks a scene file.
pub fn load_scene_file(path: impl AsRef<Path>) -> Result<LoadedScene, Error> {
    parse_scene_file(&read_scene_file(path)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "dim2")]
    const GOOD: &str = r#"{"dim": 2, "name": "t",
      "obstacles": [{"centre": [1.5, 1.0], "semi_axes": [0.6, 0.6], "exponents": [0.3], "angle": 0.5}],
      "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 3.0, "links": 20}},
      "path": {"rounded_polyline": {"corners": [[0, 0], [2.1, 0], [2.1, 2]], "radius": 0.3, "spacing": 0.1, "steps": 40}},
      "settings": {"max_iterations": 50, "follow": "exact_tractrix", "max_bend": [0.5], "max_substeps": 16}}"#;
    #[cfg(feature = "dim3")]
    const GOOD: &str = r#"{"dim": 3, "name": "t",
      "obstacles": [{"centre": [1.5, 1.0, 0], "semi_axes": [0.6, 0.6, 0.6], "exponents": [0.3, 1], "euler": [0.1, 0.2, 0.3]},
                    {"centre": [5, 1.0, 0], "semi_axes": [0.6, 0.6, 0.6], "exponents": [0.3, 1], "quaternion": [2, 0, 0, 0]}],
      "chain": {"points": [[0, 0, 0], [-1, 0, 0], [-2, 0, 0]]},
      "path": {"points": [[0.1, 0, 0], [0.2, 0, 0]]},
      "settings": {"max_iterations": 50}}"#;

    #[test]
    fn good_file_loads_and_round_trips() {
        let file = SceneFile::from_json(GOOD).unwrap();
        let loaded = file.load().unwrap();
        assert_eq!(loaded.name, "t");
        assert_eq!(loaded.settings.max_iterations, 50);
        assert_eq!(loaded.chain.settings().max_iterations, 50);
        #[cfg(feature = "dim2")]
        {
            assert_eq!(loaded.chain.follow(), Follow::ExactTractrix);
            assert_eq!(loaded.chain.max_bend(), vec![0.5]);
            assert_eq!(loaded.chain.max_substeps(), 16);
        }
        #[cfg(feature = "dim3")]
        assert_eq!(
            (loaded.chain.follow(), loaded.chain.max_substeps()),
            (Follow::Projection, 1024)
        );
        assert!(!loaded.path.is_empty());
        let again = SceneFile::from_json(&file.to_json()).unwrap();
        assert_eq!(again, file);
        assert_eq!(scene_file_dim(GOOD).unwrap(), DIM);
    }

    #[cfg(feature = "dim2")]
    const SHAPES: &str = r#"[
        {"shape": "ball", "centre": [3, 3], "radius": 0.5},
        {"shape": "cuboid", "centre": [6, 3], "half_extents": [0.5, 0.2], "angle": 0.3},
        {"shape": "capsule", "start": [9, 3], "end": [10, 4], "radius": 0.2},
        {"shape": "convex_hull", "points": [[12, 3], [13, 3], [12, 4]]},
        {"shape": "polygon", "vertices": [[15, 3], [17, 3], [17, 4], [16, 4], [16, 5], [15, 5]]}]"#;
    #[cfg(feature = "dim3")]
    const SHAPES: &str = r#"[
        {"shape": "ball", "centre": [3, 3, 0], "radius": 0.5},
        {"shape": "cuboid", "centre": [6, 3, 0], "half_extents": [0.5, 0.2, 0.3], "euler": [0.3, 0, 0]},
        {"shape": "capsule", "start": [9, 3, 0], "end": [10, 4, 0], "radius": 0.2},
        {"shape": "cylinder", "start": [9, 6, 0], "end": [10, 6, 0], "radius": 0.2},
        {"shape": "convex_hull", "points": [[12, 3, 0], [13, 3, 0], [12, 4, 0], [12, 3, 1]]},
        {"shape": "triangle_mesh", "vertices": [[12, 6, 0], [13, 6, 0], [12, 7, 0], [12, 6, 1]],
         "triangles": [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]}]"#;

    #[test]
    fn every_shape_loads_and_round_trips() {
        #[cfg(feature = "dim2")]
        let rest = r#""chain": {"points": [[0, 0], [-1, 0]]}, "path": {"points": [[0.1, 0]]}"#;
        #[cfg(feature = "dim3")]
        let rest =
            r#""chain": {"points": [[0, 0, 0], [-1, 0, 0]]}, "path": {"points": [[0.1, 0, 0]]}"#;
        let text = format!(r#"{{"dim": {DIM}, "obstacles": {SHAPES}, {rest}}}"#);
        let file = SceneFile::from_json(&text).unwrap();
        let loaded = file.load().unwrap();
        let kinds: Vec<&str> = loaded
            .scene
            .obstacles()
            .iter()
            .map(|o| o.kind().name())
            .collect();
        #[cfg(feature = "dim2")]
        assert_eq!(
            kinds,
            ["ball", "cuboid", "capsule", "convex_polytope", "polygon"]
        );
        #[cfg(feature = "dim3")]
        assert_eq!(
            kinds,
            [
                "ball",
                "cuboid",
                "capsule",
                "cylinder",
                "convex_polytope",
                "triangle_mesh"
            ]
        );
        let again = SceneFile::from_json(&file.to_json()).unwrap();
        assert_eq!(again, file);
        assert_eq!(
            again.load().unwrap().scene.obstacles(),
            loaded.scene.obstacles()
        );
        let cases = [
            (
                text.replace("\"radius\": 0.5", "\"radius\": -0.5"),
                "obstacles[0]",
            ),
            (
                text.replace("\"radius\": 0.5", "\"semi_axes\": [1, 1]"),
                "semi_axes",
            ),
            (
                text.replace("\"shape\": \"ball\"", "\"shape\": \"blob\""),
                "blob",
            ),
            (
                text.replace("\"half_extents\"", "\"half_extent\""),
                "half_extent",
            ),
            (
                text.replace("\"start\": [9, 3", "\"begin\": [9, 3"),
                "begin",
            ),
            (
                text.replace("\"radius\": 0.2}", "\"radius\": 0.2, \"centre\": [1, 1]}"),
                "centre",
            ),
        ];
        for (text, needle) in cases {
            let message = parse_scene_file(&text).unwrap_err().to_string();
            assert!(message.contains(needle), "{message:?} should name {needle}");
        }
        #[cfg(feature = "dim2")]
        {
            let cylinder = text.replace("\"shape\": \"capsule\"", "\"shape\": \"cylinder\"");
            let message = parse_scene_file(&cylinder).unwrap_err().to_string();
            assert!(message.contains("only in 3D"), "{message}");
        }
    }

    #[test]
    fn bad_files_name_the_field() {
        let cases = [
            (GOOD.replace("semi_axes", "semi_axis"), "semi_axis"),
            (
                GOOD.replace("\"exponents\": [0.3", "\"exponents\": [1.3"),
                "exponents",
            ),
            (
                GOOD.replace("\"max_iterations\": 50", "\"max_iterations\": 0"),
                "max_iterations",
            ),
            (GOOD.replace("\"dim\": ", "\"dim\": 1"), "dim"),
            (
                GOOD.replace("\"max_iterations\": 50", "\"max_bend\": [4.0]"),
                "max_bend",
            ),
            (
                GOOD.replace("\"max_iterations\": 50", "\"max_substeps\": 0"),
                "max_substeps",
            ),
            (
                GOOD.replace("\"max_iterations\": 50", "\"follow\": \"exact\""),
                "exact",
            ),
            (
                GOOD.replace("\"max_iterations\": 50", "\"max_iteration\": 50"),
                "max_iteration",
            ),
            (
                GOOD.replace("\"centre\": [1.5, 1.0", "\"centre\": [1.5"),
                "centre",
            ),
        ];
        for (text, needle) in cases {
            let message = parse_scene_file(&text).unwrap_err().to_string();
            assert!(message.contains(needle), "{message:?} should name {needle}");
        }
    }
}
