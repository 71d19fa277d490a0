//! serde forms of points and vectors in specs: a list of `DIM` numbers, a wrong count named
//! as such (`expected 2 numbers, got 3`).

use crate::math::{Point, Real, Vector, DIM};
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

fn coordinates<'de, D: Deserializer<'de>>(deserializer: D) -> Result<[Real; DIM], D::Error> {
    let values = Vec::<Real>::deserialize(deserializer)?;
    <[Real; DIM]>::try_from(values.as_slice())
        .map_err(|_| D::Error::custom(format!("expected {DIM} numbers, got {}", values.len())))
}

/// A [`Point`] as `[x, y]` / `[x, y, z]`.
pub(crate) mod point {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(
        point: &Point,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        point.coords.as_slice().serialize(serializer)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Point, D::Error> {
        coordinates(deserializer).map(Point::from)
    }
}

/// A [`Vector`] as `[x, y]` / `[x, y, z]`.
pub(crate) mod vector {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(
        vector: &Vector,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        vector.as_slice().serialize(serializer)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Vector, D::Error> {
        coordinates(deserializer).map(Vector::from)
    }
}

/// A list of [`Point`]s as `[[x, y], ...]`; a row of the wrong length is named by its index.
pub(crate) mod points {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(
        points: &[Point],
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(points.iter().map(|point| point.coords.as_slice()))
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Vec<Point>, D::Error> {
        let rows = Vec::<Vec<Real>>::deserialize(deserializer)?;
        rows.iter()
            .enumerate()
            .map(|(k, row)| {
                <[Real; DIM]>::try_from(row.as_slice())
                    .map(Point::from)
                    .map_err(|_| {
                        D::Error::custom(format!(
                            "row {k}: expected {DIM} numbers, got {}",
                            row.len()
                        ))
                    })
            })
            .collect()
    }
}
