//! How deep the straight motion of a link between two states can reach into an obstacle: the
//! certificate of the tunnelling guard ([`Chain::with_max_substeps`](crate::Chain::with_max_substeps)).
//!
//! Between two states the points of a link move on straight lines. With `a0, x0` the link's
//! ends before and `a1, x1` after, the point at `lambda` along the link is, at time `s`,
//!
//! ```text
//! P(s, lambda) = (1 - lambda) A(s) + lambda X(s),   A(s) = a0 + s (a1 - a0),   X(s) = x0 + s (x1 - x0),
//! ```
//!
//! bilinear in `(s, lambda)`. Over a rectangle of `(s, lambda)`, `P` is a convex combination of
//! its values at the rectangle's four corners, so that piece of the sweep lies in the hull of
//! four points `c_k`. A point `p` whose ball of radius `d` lies inside a convex set `K` has
//! `n . p + d <= h_K(n)` for every unit `n` (`h_K` the support function), so
//!
//! ```text
//! depth <= h_O(n) + r - min_k n . c_k     for every unit n
//! ```
//!
//! bounds the depth in `O + B(r)` (the obstacle grown by the body radius) of every point of the
//! piece. One good `n` is enough: the obstacle's outward normal near the piece (its gauge's
//! gradient at the piece's centre or corners). A piece whose bound does not settle the question
//! is cut in two across its longer side, so the certificate tightens where the sweep comes near
//! the obstacle; the bound holds for meshes too (a mesh lies inside its hull, whose support
//! function is the one used), only more loosely.

use crate::math::{Point, Real};
use crate::obstacle::Obstacle;

/// Pieces examined at most before a sweep is called possibly deep.
const PIECES_MAX: usize = 64;

/// A pending piece: its `(s, lambda)` rectangle `[s0, s1] x [l0, l1]`.
#[derive(Clone, Copy)]
struct Piece {
    s0: Real,
    s1: Real,
    l0: Real,
    l1: Real,
}

/// The straight motion of a link (or of one joint) from one state to the next.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sweep {
    /// The link's ends before (anchor, follower); for one joint both are the joint.
    pub before: [Point; 2],
    /// The link's ends after.
    pub after: [Point; 2],
}

impl Sweep {
    /// The point at `lambda` along the link at time `s`.
    #[inline]
    fn point(&self, s: Real, lambda: Real) -> Point {
        let start = self.before[0] + (self.after[0] - self.before[0]) * s;
        let end = self.before[1] + (self.after[1] - self.before[1]) * s;
        start + (end - start) * lambda
    }

    /// The largest distance any point of the body moves: the larger end move (the moves of
    /// the points between are convex combinations).
    #[inline]
    pub fn largest_move(&self) -> Real {
        (self.after[0] - self.before[0])
            .norm()
            .max((self.after[1] - self.before[1]).norm())
    }
}

/// Whether some point of `sweep` may lie deeper than `depth` inside `obstacle` grown by
/// `radius`: `false` is certified (no point of the swept body reaches that deep), `true` means
/// that the bound of the module's argument did not settle it within its budget of pieces.
pub(crate) fn sweep_may_reach(
    obstacle: &Obstacle,
    sweep: &Sweep,
    radius: Real,
    depth: Real,
) -> bool {
    let moved = sweep.largest_move();
    let long = (sweep.before[1] - sweep.before[0])
        .norm()
        .max((sweep.after[1] - sweep.after[0]).norm());
    // A depth-first stack: each cut pushes one piece and keeps working on the other, so it
    // never holds more pieces than cuts made along one line of descent.
    let mut stack = [Piece {
        s0: 0.0,
        s1: 1.0,
        l0: 0.0,
        l1: 1.0,
    }; PIECES_MAX];
    let mut pending = 1;
    let mut examined = 0;
    while pending > 0 {
        pending -= 1;
        let piece = stack[pending];
        examined += 1;
        if !piece_may_reach(obstacle, sweep, &piece, radius, depth) {
            continue;
        }
        if examined + pending >= PIECES_MAX {
            return true;
        }
        // Cut across the longer side (its extent in space: the motion along s, the link
        // along lambda).
        let across_motion = (piece.s1 - piece.s0) * moved;
        let along_link = (piece.l1 - piece.l0) * long;
        let (first, second) = if across_motion >= along_link {
            let middle = 0.5 * (piece.s0 + piece.s1);
            (
                Piece {
                    s1: middle,
                    ..piece
                },
                Piece {
                    s0: middle,
                    ..piece
                },
            )
        } else {
            let middle = 0.5 * (piece.l0 + piece.l1);
            (
                Piece {
                    l1: middle,
                    ..piece
                },
                Piece {
                    l0: middle,
                    ..piece
                },
            )
        };
        stack[pending] = first;
        stack[pending + 1] = second;
        pending += 2;
    }
    false
}

/// The bound of the module's argument for one piece, with the obstacle's normals at the
/// piece's centre and corners tried in turn: whether none of them shows every point of the
/// piece shallower than `depth`.
fn piece_may_reach(
    obstacle: &Obstacle,
    sweep: &Sweep,
    piece: &Piece,
    radius: Real,
    depth: Real,
) -> bool {
    let corners = [
        sweep.point(piece.s0, piece.l0),
        sweep.point(piece.s0, piece.l1),
        sweep.point(piece.s1, piece.l0),
        sweep.point(piece.s1, piece.l1),
    ];
    let centre = sweep.point(0.5 * (piece.s0 + piece.s1), 0.5 * (piece.l0 + piece.l1));
    for at in std::iter::once(&centre).chain(corners.iter()) {
        let normal = obstacle.gauge_and_gradient(at).1;
        let norm = normal.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            continue;
        }
        let unit = normal / norm;
        let lowest = corners
            .iter()
            .map(|corner| unit.dot(&corner.coords))
            .fold(Real::INFINITY, Real::min);
        if obstacle.support_function(&unit) + radius - lowest < depth {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vector;
    use crate::random_geometry::{random_rotation, random_unit};
    use crate::Superquadric;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_obstacle(rng: &mut ChaCha8Rng) -> Obstacle {
        let semi_axes = Vector::from_fn(|_, _| rng.random_range(0.05..1.0));
        let exponents = std::array::from_fn(|_| rng.random_range(0.1..=1.0));
        let pose = crate::math::Isometry::from_parts(Vector::zeros().into(), random_rotation(rng));
        Superquadric::new(pose, semi_axes, exponents)
            .unwrap()
            .into()
    }

    /// A point on or outside the obstacle grown by `radius`, near it: a surface point pushed out.
    fn outside_point(rng: &mut ChaCha8Rng, obstacle: &Obstacle, radius: Real) -> Point {
        let direction = random_unit(rng);
        let surface = obstacle.surface_point(&direction).unwrap();
        let normal = obstacle.gauge_and_gradient(&surface).1.normalize();
        surface + normal * (radius + rng.random_range(0.0..0.3))
    }

    /// Directions spread over the circle or sphere (a Fibonacci lattice in 3D).
    fn directions(count: usize) -> Vec<Vector> {
        (0..count)
            .map(|k| {
                let t = (k as Real + 0.5) / count as Real;
                #[cfg(feature = "dim2")]
                {
                    let angle = std::f64::consts::TAU * t;
                    Vector::new(angle.cos(), angle.sin())
                }
                #[cfg(feature = "dim3")]
                {
                    let z = 1.0 - 2.0 * t;
                    let ring = (1.0 - z * z).max(0.0).sqrt();
                    let angle = k as Real * 2.399_963_229_728_653;
                    Vector::new(ring * angle.cos(), ring * angle.sin(), z)
                }
            })
            .collect()
    }

    /// The sweep's points on a dense grid of `(s, lambda)`.
    fn samples(sweep: &Sweep) -> impl Iterator<Item = Point> + '_ {
        let grid = if cfg!(feature = "dim2") { 60 } else { 30 };
        (0..=grid).flat_map(move |i| {
            (0..=grid).map(move |j| sweep.point(i as Real / grid as Real, j as Real / grid as Real))
        })
    }

    /// A lower bound on the depth in the grown obstacle of the sweep's deepest sample that uses
    /// neither the support function nor the certificate: a point of gauge `g < 1` lies at
    /// least `(1 - g) inradius` inside (the gauge is 1/inradius-Lipschitz).
    fn depth_at_least(obstacle: &Obstacle, sweep: &Sweep, radius: Real) -> Real {
        samples(sweep)
            .map(|point| obstacle.gauge(&point))
            .filter(|gauge| *gauge < 1.0)
            .map(|gauge| radius + (1.0 - gauge) * obstacle.inradius())
            .fold(Real::NEG_INFINITY, Real::max)
    }

    /// An upper bound on the same, from surface points: a point inside is no deeper than its
    /// distance to any of them (plus the radius); a point outside is at most `radius` deep.
    fn depth_at_most(obstacle: &Obstacle, sweep: &Sweep, radius: Real, surface: &[Point]) -> Real {
        samples(sweep)
            .map(|point| {
                if obstacle.gauge(&point) < 1.0 {
                    let nearest = surface
                        .iter()
                        .map(|s| (s - point).norm())
                        .fold(Real::INFINITY, Real::min);
                    radius + nearest
                } else {
                    radius
                }
            })
            .fold(Real::NEG_INFINITY, Real::max)
    }

    /// Certified shallow sweeps are shallow, by dense sampling against surface points, over
    /// random sweeps between points outside random superquadrics (slides along the surface,
    /// passes beside it, jumps across it), with and without a body radius; every sweep that
    /// the sampling shows deep is flagged; and a good share of them is certified.
    #[test]
    fn a_certified_sweep_is_shallow_by_dense_sampling() {
        let mut rng = ChaCha8Rng::seed_from_u64(41);
        let coarse = directions(if cfg!(feature = "dim2") { 2_000 } else { 6_000 });
        let directions_fine = directions(if cfg!(feature = "dim2") {
            20_000
        } else {
            200_000
        });
        let cases = if cfg!(feature = "dim2") { 3_000 } else { 800 };
        let (mut certified, mut deep) = (0, 0);
        for case in 0..cases {
            let obstacle = random_obstacle(&mut rng);
            // Radii below the inradius: a point outside the obstacle is then never deeper in
            // the grown one than the limit.
            let radius = if case % 2 == 0 {
                0.0
            } else {
                rng.random_range(0.0..0.5) * obstacle.inradius()
            };
            let joint_only = case % 3 == 0;
            let mut end = || outside_point(&mut rng, &obstacle, radius);
            let (a0, x0, a1, x1) = (end(), end(), end(), end());
            let sweep = if joint_only {
                Sweep {
                    before: [x0, x0],
                    after: [x1, x1],
                }
            } else {
                Sweep {
                    before: [a0, x0],
                    after: [a1, x1],
                }
            };
            let depth = 0.5 * (obstacle.inradius() + radius);
            let flagged = sweep_may_reach(&obstacle, &sweep, radius, depth);
            if !flagged {
                certified += 1;
                let surface: Vec<Point> = coarse
                    .iter()
                    .map(|u| obstacle.surface_point(u).unwrap())
                    .collect();
                let mut at_most = depth_at_most(&obstacle, &sweep, radius, &surface);
                if at_most >= depth {
                    // Surface points spread by direction from the centre crowd where the
                    // surface is flat; settle a close call with many more.
                    let surface: Vec<Point> = directions_fine
                        .iter()
                        .map(|u| obstacle.surface_point(u).unwrap())
                        .collect();
                    at_most = depth_at_most(&obstacle, &sweep, radius, &surface);
                }
                assert!(
                    at_most < depth,
                    "case {case}: sampled depth {at_most} >= {depth}"
                );
            }
            if depth_at_least(&obstacle, &sweep, radius) >= depth {
                deep += 1;
                assert!(flagged, "case {case}");
            }
        }
        eprintln!("certified {certified}, deep {deep} of {cases}");
        let share = cases / 5;
        assert!(
            certified > share && deep > share,
            "certified {certified}, deep {deep}"
        );
    }

    /// A link that slides along a flat face, or passes beside a ball, is certified; one whose
    /// end crosses a thin wall is not.
    #[test]
    fn slides_and_passes_are_shallow_crossings_are_not() {
        let plank =
            Obstacle::cuboid(crate::math::Isometry::identity(), Vector::repeat(0.05)).unwrap();
        let up = Vector::from_fn(|i, _| if i == 1 { 1.0 } else { 0.0 });
        let along = Vector::from_fn(|i, _| if i == 0 { 1.0 } else { 0.0 });
        let on_top = Point::origin() + up * 0.05;
        // Along the top face, far beyond the plank's thickness.
        let slide = Sweep {
            before: [on_top + up * 1.0 - along * 0.3, on_top - along * 0.3],
            after: [on_top + up * 1.0 + along * 0.03, on_top + along * 0.03],
        };
        assert!(!sweep_may_reach(&plank, &slide, 0.0, 0.025));
        // The follower goes from above the plank to below it.
        let cross = Sweep {
            before: [on_top + up, on_top + up * 0.01],
            after: [on_top + up * 0.5 + along, Point::origin() - up * 0.07],
        };
        assert!(sweep_may_reach(&plank, &cross, 0.0, 0.025));
        // A ball passed at a distance, a link moving 3 past it.
        let ball = Obstacle::ball(Point::origin(), 0.1).unwrap();
        let pass = Sweep {
            before: [
                Point::origin() + up * 0.2 - along * 1.5,
                Point::origin() + up * 1.2 - along * 1.5,
            ],
            after: [
                Point::origin() + up * 0.2 + along * 1.5,
                Point::origin() + up * 1.2 + along * 1.5,
            ],
        };
        assert!(!sweep_may_reach(&ball, &pass, 0.05, 0.075));
        // A link swept across the ball.
        let over = Sweep {
            before: [
                Point::origin() - up * 0.5 - along * 0.5,
                Point::origin() + up * 0.5 - along * 0.5,
            ],
            after: [
                Point::origin() - up * 0.5 + along * 0.5,
                Point::origin() + up * 0.5 + along * 0.5,
            ],
        };
        assert!(sweep_may_reach(&ball, &over, 0.0, 0.05));
    }
}
