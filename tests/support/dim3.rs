//! 3D references: random blocked link steps and the best clear direction of a dense sphere.

use crate::random::{random_link, random_rotation3, random_unit};
use hypersnake3d::{Point, Superquadric, Vector};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

/// A random blocked 3D link step: (obstacles, anchor, old position, length).
pub fn random_problem(rng: &mut ChaCha8Rng) -> (Vec<Superquadric>, Point, Point, f64) {
    loop {
        let (length, anchor, d, old) = random_link::<3>(rng);
        let free = anchor + d * length;
        let count = rng.random_range(1..=4);
        let mut obstacles = Vec::new();
        for k in 0..count {
            let axes = [
                length * rng.random_range(0.1..1.5),
                length * rng.random_range(0.1..1.5),
                length * rng.random_range(0.1..1.5),
            ];
            let eps = [rng.random_range(0.1..=1.0), rng.random_range(0.1..=1.0)];
            let rotation = random_rotation3(rng, 3.1);
            let centre = if k == 0 {
                free + Vector::new(
                    rng.random_range(-0.7..0.7) * axes[0],
                    rng.random_range(-0.7..0.7) * axes[1],
                    rng.random_range(-0.7..0.7) * axes[2],
                ) / 3f64.sqrt()
            } else {
                anchor + random_unit(rng) * length * rng.random_range(0.6..1.4)
            };
            obstacles.push(Superquadric::superellipsoid(centre, rotation, axes, eps).unwrap());
        }
        let anchor_clear = obstacles.iter().all(|o| o.gauge(&anchor) > 1.0);
        let blocked = obstacles.iter().any(|o| o.gauge(&free) < 1.0);
        if anchor_clear && blocked {
            return (obstacles, anchor, old, length);
        }
    }
}

/// Dense sampling of the sphere (a Fibonacci lattice), then zoomed local grids around the
/// best few clear samples (near-ties are refined, not just the best). Returns the minimal
/// displacement |x - q| found, or None if no sample is clear.
pub fn brute_force(
    obstacles: &[Superquadric],
    anchor: &Point,
    old: &Point,
    length: f64,
) -> Option<f64> {
    let clear = |u: &Vector| {
        let x = anchor + u * length;
        obstacles.iter().all(|o| o.gauge(&x) >= 1.0)
    };
    brute_force_with(anchor, old, length, clear)
}

/// [`brute_force`] for any clearance rule: `clear` says whether a unit direction from the
/// anchor is allowed.
pub fn brute_force_with(
    anchor: &Point,
    old: &Point,
    length: f64,
    clear: impl Fn(&Vector) -> bool,
) -> Option<f64> {
    let displacement = |u: &Vector| (anchor + u * length - old).norm();
    let samples = 40_000;
    let golden = TAU * (1.0 - 1.0 / 1.618_033_988_749_895);
    let mut seeds: Vec<(f64, Vector)> = Vec::new();
    for k in 0..samples {
        let z = 1.0 - 2.0 * (k as f64 + 0.5) / samples as f64;
        let r = (1.0 - z * z).sqrt();
        let phi = golden * k as f64;
        let u = Vector::new(r * phi.cos(), r * phi.sin(), z);
        if clear(&u) {
            seeds.push((displacement(&u), u));
        }
    }
    if seeds.is_empty() {
        return None;
    }
    seeds.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
    let spacing = (4.0 * std::f64::consts::PI / samples as f64).sqrt();
    let mut best = seeds[0].0;
    // Refine the best few seeds that are not neighbours of one already taken.
    let mut taken: Vec<Vector> = Vec::new();
    for (_, seed) in seeds.iter().take(200) {
        if taken.iter().any(|t| (t - seed).norm() < 3.0 * spacing) {
            continue;
        }
        taken.push(*seed);
        if taken.len() > 6 {
            break;
        }
        let mut centre = *seed;
        let mut radius = 2.0 * spacing;
        let mut local_best = displacement(&centre);
        for _level in 0..9 {
            let e1 = centre.cross(&Vector::ith(centre.iamin(), 1.0)).normalize();
            let e2 = centre.cross(&e1);
            let grid = 16;
            let mut improved = centre;
            for i in -grid..=grid {
                for j in -grid..=grid {
                    let offset = (e1 * i as f64 + e2 * j as f64) * (radius / grid as f64);
                    let u = (centre + offset).normalize();
                    if clear(&u) {
                        let value = displacement(&u);
                        if value < local_best {
                            local_best = value;
                            improved = u;
                        }
                    }
                }
            }
            centre = improved;
            radius /= 4.0;
        }
        best = best.min(local_best);
    }
    Some(best)
}

/// The icosahedron: its 12 unit vertices and 20 faces (counter-clockwise seen from outside),
/// the start of the certified reference's subdivision of the sphere and of the benches'
/// icospheres.
pub fn icosahedron() -> (Vec<Vector>, [[usize; 3]; 20]) {
    let golden = (1.0 + 5f64.sqrt()) / 2.0;
    let vertices = [
        (-1.0, golden, 0.0),
        (1.0, golden, 0.0),
        (-1.0, -golden, 0.0),
        (1.0, -golden, 0.0),
        (0.0, -1.0, golden),
        (0.0, 1.0, golden),
        (0.0, -1.0, -golden),
        (0.0, 1.0, -golden),
        (golden, 0.0, -1.0),
        (golden, 0.0, 1.0),
        (-golden, 0.0, -1.0),
        (-golden, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vector::new(x, y, z).normalize())
    .collect();
    let faces = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    (vertices, faces)
}
