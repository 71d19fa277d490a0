//! An independent reference for the 3D link step: the least angle from the free direction of
//! any clear direction, bracketed by a best-first branch and bound over spherical triangles
//! that uses nothing but the obstacles' public gauges and inradii.
//!
//! The sphere of directions starts as the 20 triangles of an icosahedron and is refined by
//! splitting triangles in four. A triangle with centre direction `c` and angular radius `r`
//! (the largest angle from `c` to its corners) holds points within the chord `2 l sin(r / 2)` of `a + l c`, and a convex obstacle's gauge
//! moves by at most a distance over its inradius (the ball of that radius about its centre
//! lies inside, so `g(x + v) <= g(x) + |v| / inradius`). A triangle is blocked when one
//! obstacle's gauge at the centre point is below 1 by more than that; a clear centre is a
//! clear direction (an upper bound on the answer); a triangle whose angles all exceed the best
//! clear angle found is dropped. Triangles are taken lowest bound first, so the search ends
//! when the lowest bound left is within `tolerance` of the best clear angle. First order
//! only, and slow (thousands of gauges near a contact), which is the price of having no
//! other assumption: nothing here is shared with the solver's certificate.

use hypersnake3d::{Obstacle, Point, Vector};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A triangle of directions and the lower bound of its angles from the free direction.
struct Triangle {
    corners: [Vector; 3],
    bound: f64,
}

impl PartialEq for Triangle {
    fn eq(&self, other: &Self) -> bool {
        self.bound == other.bound
    }
}
impl Eq for Triangle {}
impl PartialOrd for Triangle {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Triangle {
    // The lowest bound first (BinaryHeap is a max-heap).
    fn cmp(&self, other: &Self) -> Ordering {
        other.bound.total_cmp(&self.bound)
    }
}

fn angle(a: &Vector, b: &Vector) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The outcome of [`nearest_clear_angle`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reference {
    /// The least angle of a clear direction lies in `[low, high]` (`high` is a clear
    /// direction's angle).
    Clear { low: f64, high: f64 },
    /// Every direction is blocked.
    Blocked,
    /// The triangle budget ran out before the bracket closed.
    Undecided { low: f64, high: f64 },
}

/// The least angle from `free` (a unit vector) of a direction `u` whose point `anchor + l u`
/// is clear of every obstacle (gauge at least `1 - 1e-12`, the solvers' convention), to within `tolerance` radians, with at most
/// `budget` triangles split. Every obstacle must be convex.
pub fn nearest_clear_angle(
    obstacles: &[Obstacle],
    anchor: &Point,
    free: &Vector,
    length: f64,
    tolerance: f64,
    budget: usize,
) -> Reference {
    // The solvers' convention: a gauge within 1e-12 of 1 is on the surface, clear.
    let clear = |u: &Vector| {
        let x = anchor + u * length;
        obstacles.iter().all(|o| o.gauge(&x) >= 1.0 - 1e-12)
    };
    let (vertices, faces) = crate::dim3::icosahedron();
    let mut best = f64::INFINITY;
    // The centre of a triangle, its angular radius, and the bound of its angles from `free`.
    let measure = |corners: &[Vector; 3]| {
        let centre = (corners[0] + corners[1] + corners[2]).normalize();
        let spread = corners
            .iter()
            .map(|c| angle(&centre, c))
            .fold(0.0, f64::max);
        // The cap of that radius about the centre holds the corners and is geodesically convex
        // (its radius is below a right angle), so it holds the triangle, their geodesic hull.
        (centre, spread, (angle(free, &centre) - spread).max(0.0))
    };
    let mut heap = BinaryHeap::new();
    for face in faces {
        let corners = face.map(|i| vertices[i]);
        let (_, _, bound) = measure(&corners);
        heap.push(Triangle { corners, bound });
    }
    let mut splits = 0;
    while let Some(triangle) = heap.pop() {
        if triangle.bound >= best - tolerance {
            // Every triangle left is at least this far, and those dropped were at least
            // `best - tolerance` away: the bracket has closed.
            return Reference::Clear {
                low: triangle.bound.min(best - tolerance),
                high: best,
            };
        }
        let (centre, radius, _) = measure(&triangle.corners);
        let theta = angle(free, &centre);
        if clear(&centre) {
            best = best.min(theta);
        }
        for corner in &triangle.corners {
            if clear(corner) {
                best = best.min(angle(free, corner));
            }
        }
        let chord = 2.0 * length * (0.5 * radius).sin();
        let point = anchor + centre * length;
        let blocked = obstacles
            .iter()
            .any(|o| o.gauge(&point) + chord / o.inradius() < 1.0 - 1e-12);
        if blocked {
            continue;
        }
        splits += 1;
        if splits > budget {
            let low = heap
                .peek()
                .map_or(triangle.bound, |t| t.bound.min(triangle.bound))
                .min(best - tolerance);
            return Reference::Undecided { low, high: best };
        }
        let [a, b, c] = triangle.corners;
        let (ab, bc, ca) = (
            (a + b).normalize(),
            (b + c).normalize(),
            (c + a).normalize(),
        );
        for corners in [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]] {
            let (_, _, bound) = measure(&corners);
            if bound < best - tolerance {
                heap.push(Triangle { corners, bound });
            }
        }
    }
    if best.is_finite() {
        Reference::Clear {
            low: best - tolerance,
            high: best,
        }
    } else {
        Reference::Blocked
    }
}
