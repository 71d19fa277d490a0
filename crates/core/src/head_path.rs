//! Head paths: polylines with rounded corners, sampled at equal arc-length steps.

use crate::error::Error;
use crate::math::{Point, Real, Vector};

/// The polyline through `corners`, each interior corner rounded by a circular arc of `radius`,
/// sampled every `spacing` of arc length from the first corner; the first sample is one
/// spacing along, so the result is a head path for [`simulate`](crate::simulate) starting at
/// `corners[0]`. Stops after `steps` samples (or at the end of the curve).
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
        let tangent_length = radius * (0.5 * angle).tan();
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
    // `steps` is a cap, not a promise: the curve may end first, so reserve no more than it can use.
    let mut path = Vec::new();
    let mut next = spacing; // arc length of the next sample
    let mut covered = 0.0; // arc length at the start of the piece
    for piece in &pieces {
        let length = match piece {
            Piece::Line(from, to) => (to - from).norm(),
            Piece::Arc(_, offset, _, angle) => offset.norm() * angle,
        };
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
