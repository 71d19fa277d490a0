//! Head paths: polylines with rounded corners, sampled at equal arc-length steps.

use crate::error::Error;
use crate::math::{Point, Real, Vector};

/// The polyline through `corners`, each interior corner rounded by a circular arc of `radius`,
/// sampled every `spacing` of arc length from the first corner; the first sample is one
/// spacing along, so the result is a head path for [`simulate`](crate::simulate) starting at
/// `corners[0]`. Stops after `steps` samples (or at the end of the curve). A corner repeated
/// is taken once; a corner whose neighbours are nearer than the rounding needs is rounded with
/// the largest radius that fits (its tangent points at most half-way along either side).
///
/// ```
/// # use hypersnake2d::{rounded_polyline, Point};
/// let path = rounded_polyline(&[Point::new(0.0, 0.0), Point::new(2.0, 0.0), Point::new(2.0, 2.0)], 0.5, 0.1, 10).unwrap();
/// assert_eq!(path.len(), 10);
/// assert!((path[9] - Point::new(1.0, 0.0)).norm() < 1e-12);
/// ```
pub fn rounded_polyline(
    corners: &[Point],
    radius: Real,
    spacing: Real,
    steps: usize,
) -> Result<Vec<Point>, Error> {
    if corners.len() < 2 {
        return Err(Error::InvalidSize {
            field: "corners",
            reason: format!("need at least 2 corners, got {}", corners.len()),
        });
    }
    if !(spacing > 0.0 && spacing.is_finite() && radius >= 0.0 && radius.is_finite()) {
        return Err(Error::InvalidSize {
            field: "spacing",
            reason: format!("spacing {spacing} and radius {radius} must be positive and finite"),
        });
    }
    if let Some(value) = corners
        .iter()
        .flat_map(|c| c.iter())
        .find(|v| !v.is_finite())
    {
        return Err(Error::NonFinite {
            field: "corners",
            index: 0,
            value: *value,
        });
    }
    let mut distinct: Vec<Point> = Vec::with_capacity(corners.len());
    for corner in corners {
        if distinct.last() != Some(corner) {
            distinct.push(*corner);
        }
    }
    if distinct.len() < 2 {
        return Err(Error::InvalidSize {
            field: "corners",
            reason: String::from("need at least 2 distinct corners"),
        });
    }
    let corners = &distinct[..];
    // Pieces: straight (from, to) and arcs (centre, start offset, tangent, angle).
    enum Piece {
        Line(Point, Point),
        Arc(Point, Vector, Vector, Real),
    }
    let mut pieces = Vec::new();
    let mut cursor = corners[0];
    for k in 1..corners.len() - 1 {
        let incoming = (corners[k] - corners[k - 1]).normalize();
        let outgoing = (corners[k + 1] - corners[k]).normalize();
        let angle = incoming.dot(&outgoing).clamp(-1.0, 1.0).acos();
        if angle < 1e-9 || radius == 0.0 {
            continue;
        }
        // The tangent points may reach at most half-way along either side (the cursor may not
        // run backwards), which bounds the radius at this corner.
        let room = 0.5
            * (corners[k] - corners[k - 1])
                .norm()
                .min((corners[k + 1] - corners[k]).norm());
        let tangent_length = (radius * (0.5 * angle).tan()).min(room);
        let radius = tangent_length / (0.5 * angle).tan();
        let arc_start = corners[k] - incoming * tangent_length;
        let inward = (outgoing - incoming).normalize();
        let centre = corners[k] + inward * (radius / (0.5 * angle).cos());
        pieces.push(Piece::Line(cursor, arc_start));
        pieces.push(Piece::Arc(
            centre,
            arc_start - centre,
            incoming * radius,
            angle,
        ));
        cursor = corners[k] + outgoing * tangent_length;
    }
    pieces.push(Piece::Line(cursor, corners[corners.len() - 1]));
    let piece_length = |piece: &Piece| match piece {
        Piece::Line(from, to) => (to - from).norm(),
        Piece::Arc(_, offset, _, angle) => offset.norm() * angle,
    };
    // `steps` is a cap, not a promise: the curve may end first, so reserve no more than it can
    // use, and reserve it fallibly, so that a curve too long to hold is an error, not an abort.
    let total: Real = pieces.iter().map(piece_length).sum();
    let samples = ((total / spacing).floor() + 2.0).min(steps as Real);
    let samples = if samples.is_finite() {
        samples as usize
    } else {
        steps
    };
    let mut path = Vec::new();
    path.try_reserve_exact(samples)
        .map_err(|_| Error::TooLarge {
            field: "steps",
            bytes: samples as Real * std::mem::size_of::<Point>() as Real,
            detail: format!("{samples} head positions"),
        })?;
    let mut next = spacing; // arc length of the next sample
    let mut covered = 0.0; // arc length at the start of the piece
    for piece in &pieces {
        let length = piece_length(piece);
        while next <= covered + length + 1e-12 && path.len() < steps {
            let s = (next - covered).clamp(0.0, length);
            path.push(match piece {
                Piece::Line(from, to) => from + (to - from) * (s / length.max(Real::MIN_POSITIVE)),
                Piece::Arc(centre, offset, tangent, _) => {
                    let phi = s / offset.norm();
                    centre + offset * phi.cos() + tangent * phi.sin()
                }
            });
            next = spacing * (path.len() + 1) as Real;
        }
        covered += length;
    }
    Ok(path)
}

#[cfg(all(test, feature = "dim2"))]
mod tests {
    use super::*;

    #[test]
    fn repeated_corners_and_oversized_radii_still_give_the_curve() {
        let corners = [
            Point::new(-2.0, 2.0),
            Point::new(-2.0, 2.0),
            Point::origin(),
        ];
        let path = rounded_polyline(&corners, 0.11, 0.1, 100).unwrap();
        assert_eq!(path.len(), 28); // 2 sqrt(2) / 0.1 samples
        assert!(path.iter().all(|p| p.coords.iter().all(|v| v.is_finite())));
        // A radius far beyond the sides: the path still runs to the end of the polyline.
        let bent = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
        ];
        let path = rounded_polyline(&bent, 1e300, 0.05, 10_000).unwrap();
        assert!((path.last().unwrap() - bent[2]).norm() < 0.06);
        let steps: Vec<f64> = path.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
        assert!(steps.iter().all(|l| *l <= 0.05 + 1e-12 && *l > 0.03));
        assert!(rounded_polyline(&[corners[0], corners[0]], 0.1, 0.1, 5).is_err());
    }
}
