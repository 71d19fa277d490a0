//! What an obstacle is made from ([`ShapeSpec`]): the one description of every shape's
//! parameters, read and written by serde, kept by each obstacle, used by the scene files and
//! the Python package.

use super::{Obstacle, ObstacleKind};
use crate::error::Error;
use serde::de::{DeserializeOwned, Error as _};
use serde::{Deserialize, Deserializer, Serialize};

pub use super::axis::AxisSpec;
pub use super::ball::BallSpec;
pub use super::convex_polytope::ConvexPolytopeSpec;
pub use super::cuboid::CuboidSpec;
#[cfg(feature = "dim2")]
pub use super::polygon::PolygonSpec;
pub use super::superquadric::SuperquadricSpec;
#[cfg(feature = "dim3")]
pub use super::triangle_mesh::TriangleMeshSpec;

/// The parameters of an obstacle, as given: the shape's kind and its fields. Every obstacle
/// keeps the spec it was made from ([`Obstacle::spec`]), and [`ShapeSpec::build`] makes the
/// obstacle again, bit for bit.
///
/// In a scene file (or any serde format that describes itself) a spec is an object with a
/// `shape` ([`ObstacleKind::name`]: `"superquadric"` when absent, `"convex_hull"` read as
/// `"convex_polytope"`) and the fields of that shape; any other field is an error.
///
/// ```
/// # #[cfg(feature = "dim2")] {
/// use hypersnake2d::obstacle::{Obstacle, ShapeSpec};
/// use hypersnake2d::Point;
/// let spec: ShapeSpec =
///     serde_json::from_str(r#"{"shape": "capsule", "start": [0, 0], "end": [4, 0], "radius": 0.5}"#).unwrap();
/// let rod = spec.build().unwrap();
/// assert_eq!(rod, Obstacle::capsule(Point::new(0.0, 0.0), Point::new(4.0, 0.0), 0.5).unwrap());
/// assert_eq!(rod.spec(), &spec);
/// let bad = serde_json::from_str::<ShapeSpec>(r#"{"shape": "ball", "centre": [0, 0], "radius": 1, "end": [1, 1]}"#);
/// assert!(bad.unwrap_err().to_string().contains("unknown field `end`"));
/// # }
/// ```
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum ShapeSpec {
    /// A superellipse (2D) or superellipsoid (3D).
    Superquadric(SuperquadricSpec),
    /// A disc (2D) or ball (3D).
    Ball(BallSpec),
    /// A rectangle (2D) or box (3D).
    Cuboid(CuboidSpec),
    /// The points within `radius` of the segment from `start` to `end`.
    Capsule(AxisSpec),
    /// A solid circular cylinder from `start` to `end` (the centres of its ends).
    #[cfg(feature = "dim3")]
    Cylinder(AxisSpec),
    /// The convex hull of points.
    ConvexPolytope(ConvexPolytopeSpec),
    /// A closed triangle mesh, as the solid it bounds.
    #[cfg(feature = "dim3")]
    TriangleMesh(TriangleMeshSpec),
    /// A simple polygon, as the area it bounds.
    #[cfg(feature = "dim2")]
    Polygon(PolygonSpec),
}

impl ShapeSpec {
    /// Which kind of shape this makes.
    pub fn kind(&self) -> ObstacleKind {
        match self {
            ShapeSpec::Superquadric(_) => ObstacleKind::Superquadric,
            ShapeSpec::Ball(_) => ObstacleKind::Ball,
            ShapeSpec::Cuboid(_) => ObstacleKind::Cuboid,
            ShapeSpec::Capsule(_) => ObstacleKind::Capsule,
            #[cfg(feature = "dim3")]
            ShapeSpec::Cylinder(_) => ObstacleKind::Cylinder,
            ShapeSpec::ConvexPolytope(_) => ObstacleKind::ConvexPolytope,
            #[cfg(feature = "dim3")]
            ShapeSpec::TriangleMesh(_) => ObstacleKind::TriangleMesh,
            #[cfg(feature = "dim2")]
            ShapeSpec::Polygon(_) => ObstacleKind::Polygon,
        }
    }

    /// The obstacle, after checking every parameter (the error names the field).
    pub fn build(&self) -> Result<Obstacle, Error> {
        let obstacle = match self {
            ShapeSpec::Superquadric(spec) => spec.build(),
            ShapeSpec::Ball(spec) => Obstacle::ball(spec.centre, spec.radius),
            ShapeSpec::Cuboid(spec) => spec.build(),
            ShapeSpec::Capsule(spec) => Obstacle::capsule(spec.start, spec.end, spec.radius),
            #[cfg(feature = "dim3")]
            ShapeSpec::Cylinder(spec) => Obstacle::cylinder(spec.start, spec.end, spec.radius),
            ShapeSpec::ConvexPolytope(spec) => Obstacle::convex_polytope(&spec.points),
            #[cfg(feature = "dim3")]
            ShapeSpec::TriangleMesh(spec) => {
                Obstacle::triangle_mesh(spec.vertices.clone(), spec.triangles.clone())
            }
            #[cfg(feature = "dim2")]
            ShapeSpec::Polygon(spec) => Obstacle::polygon(spec.vertices.clone()),
        }?;
        // The constructors record their own arguments; a rotation keeps the form it was given.
        Ok(obstacle.with_spec(self.clone()))
    }

    /// A spec from a JSON value (one obstacle of a scene file): the error names the field's
    /// path within the entry (`semi_axes`, `points[3]`), or is about the entry as a whole.
    pub(crate) fn from_value(value: serde_json::Value) -> Result<ShapeSpec, SpecError> {
        let serde_json::Value::Object(mut fields) = value else {
            return Err(SpecError::whole(format!(
                "expected an object with a `shape` and its fields, got {value}"
            )));
        };
        let name = match fields.remove("shape") {
            None => String::from("superquadric"),
            Some(serde_json::Value::String(name)) => name,
            Some(other) => {
                return Err(SpecError::at(
                    "shape",
                    format!("expected a shape's name, got {other}"),
                ))
            }
        };
        let Some(kind) = ObstacleKind::from_name(&name) else {
            let names: Vec<&str> = ObstacleKind::ALL
                .iter()
                .filter(|kind| kind.in_this_dimension())
                .map(ObstacleKind::name)
                .collect();
            return Err(SpecError::at(
                "shape",
                format!(
                    "unknown shape {name:?}, expected one of {}",
                    names.join(", ")
                ),
            ));
        };
        let fields = serde_json::Value::Object(fields);
        match kind {
            ObstacleKind::Superquadric => parse(fields).map(ShapeSpec::Superquadric),
            ObstacleKind::Ball => parse(fields).map(ShapeSpec::Ball),
            ObstacleKind::Cuboid => parse(fields).map(ShapeSpec::Cuboid),
            ObstacleKind::Capsule => parse(fields).map(ShapeSpec::Capsule),
            #[cfg(feature = "dim3")]
            ObstacleKind::Cylinder => parse(fields).map(ShapeSpec::Cylinder),
            ObstacleKind::ConvexPolytope => parse(fields).map(ShapeSpec::ConvexPolytope),
            #[cfg(feature = "dim3")]
            ObstacleKind::TriangleMesh => parse(fields).map(ShapeSpec::TriangleMesh),
            #[cfg(feature = "dim2")]
            ObstacleKind::Polygon => parse(fields).map(ShapeSpec::Polygon),
            other => Err(SpecError::at(
                "shape",
                format!(
                    "a {} exists only in {} scenes",
                    other.name(),
                    if cfg!(feature = "dim2") { "3D" } else { "2D" }
                ),
            )),
        }
    }
}

/// Why an entry is not a [`ShapeSpec`]: where in the entry (empty: the entry as a whole) and
/// what is wrong.
#[derive(Debug)]
pub(crate) struct SpecError {
    pub(crate) path: String,
    pub(crate) message: String,
}

impl SpecError {
    fn whole(message: String) -> Self {
        SpecError {
            path: String::new(),
            message,
        }
    }

    fn at(path: &str, message: String) -> Self {
        SpecError {
            path: String::from(path),
            message,
        }
    }
}

impl std::fmt::Display for SpecError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "`{}`: {}", self.path, self.message)
        }
    }
}

/// One shape's fields from the entry without its `shape`, the error at the field's path.
fn parse<T: DeserializeOwned>(fields: serde_json::Value) -> Result<T, SpecError> {
    serde_path_to_error::deserialize(fields).map_err(|error| {
        let path = error.path().to_string();
        let message = error.into_inner().to_string();
        if path == "." {
            SpecError::whole(message)
        } else {
            SpecError::at(&path, message)
        }
    })
}

impl<'de> Deserialize<'de> for ShapeSpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let value = serde_json::Value::deserialize(deserializer)?;
        ShapeSpec::from_value(value).map_err(D::Error::custom)
    }
}
