//! Seeded random geometry: directions and rotations, the same numbers for the tests, the
//! benches and the unit tests of the core (each draws them in the same order, so a workload
//! built from them stays the same from build to build).

use nalgebra::{Point, SVector, UnitComplex, UnitQuaternion, Vector2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded generator, so that every test is reproducible.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A random unit vector of any dimension: rejection from the unit ball, away from its centre.
pub fn random_unit<const D: usize>(rng: &mut ChaCha8Rng) -> SVector<f64, D> {
    loop {
        let v = SVector::<f64, D>::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let norm = v.norm();
        if norm > 0.1 && norm <= 1.0 {
            return v / norm;
        }
    }
}

/// A random 2D unit vector at a uniform angle (one draw).
pub fn unit_at_random_angle(rng: &mut ChaCha8Rng) -> Vector2<f64> {
    let angle: f64 = rng.random_range(0.0..std::f64::consts::TAU);
    Vector2::new(angle.cos(), angle.sin())
}

/// A random 2D rotation, by a uniform angle.
pub fn random_rotation2(rng: &mut ChaCha8Rng) -> UnitComplex<f64> {
    UnitComplex::new(rng.random_range(0.0..std::f64::consts::TAU))
}

/// A random 3D rotation: about a random axis by an angle uniform in `[0, max_angle)`.
pub fn random_rotation3(rng: &mut ChaCha8Rng, max_angle: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_scaled_axis(random_unit::<3>(rng) * rng.random_range(0.0..max_angle))
}

/// A random link step's geometry, of any dimension, with [`random_unit`] directions: (length
/// in [0.2, 2), anchor within 1 of the origin, free direction, old position 0.3-2 lengths
/// from the anchor along it).
pub fn random_link<const D: usize>(
    rng: &mut ChaCha8Rng,
) -> (f64, Point<f64, D>, SVector<f64, D>, Point<f64, D>) {
    let length = rng.random_range(0.2..2.0);
    let anchor = Point::from(random_unit::<D>(rng) * rng.random_range(0.0..1.0));
    let direction = random_unit::<D>(rng);
    let old = anchor + direction * (length * rng.random_range(0.3..2.0));
    (length, anchor, direction, old)
}
