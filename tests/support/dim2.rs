//! 2D references: random blocked link steps and their nearest clear direction.

use crate::random::unit_at_random_angle;
use crate::scan::first_clear_angle;
use hypersnake2d::{Point, Superquadric, Vector};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// A random blocked 2D link step: (obstacles, anchor, old position, length).
pub fn random_problem(rng: &mut ChaCha8Rng) -> (Vec<Superquadric>, Point, Point, f64) {
    loop {
        let length = rng.random_range(0.2..2.0);
        let anchor = Point::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let d = unit_at_random_angle(rng);
        let old = anchor + d * (length * rng.random_range(0.3..2.0));
        let free = anchor + d * length;
        let count = rng.random_range(1..=4);
        let mut obstacles = Vec::new();
        for k in 0..count {
            let axes = [
                length * rng.random_range(0.1..1.5),
                length * rng.random_range(0.1..1.5),
            ];
            let eps = rng.random_range(0.1..=1.0);
            let centre = if k == 0 {
                // Contains the free point (most of the time): the step is blocked.
                free + Vector::new(
                    rng.random_range(-0.7..0.7) * axes[0],
                    rng.random_range(-0.7..0.7) * axes[1],
                )
            } else {
                anchor + unit_at_random_angle(rng) * length * rng.random_range(0.6..1.4)
            };
            obstacles.push(
                Superquadric::superellipse(centre, rng.random_range(0.0..PI), axes, eps).unwrap(),
            );
        }
        let anchor_clear = obstacles.iter().all(|o| o.gauge(&anchor) > 1.0);
        let blocked = obstacles.iter().any(|o| o.gauge(&free) < 1.0);
        if anchor_clear && blocked {
            return (obstacles, anchor, old, length);
        }
    }
}

/// The exact nearest clear angle by dense sampling of the circle outward from `d` in both
/// directions, then bisection of the first clear sample against its blocked neighbour
/// ([`first_clear_angle`], 100,000 samples a side). Returns the minimal displacement |x - q|,
/// or None if no sample is clear.
pub fn brute_force(
    obstacles: &[Superquadric],
    anchor: &Point,
    old: &Point,
    length: f64,
) -> Option<f64> {
    let offset = old - anchor;
    let phi = offset.y.atan2(offset.x);
    let at = |theta: f64| anchor + Vector::new(theta.cos(), theta.sin()) * length;
    let angle = first_clear_angle(PI / 100_000.0, |t, side| {
        let x = at(phi + side * t);
        obstacles.iter().all(|o| o.gauge(&x) >= 1.0)
    })?;
    Some((at(phi + angle) - old).norm())
}
