//! Seeded random directions and rotations for the unit tests of several modules.

use crate::math::{Real, Rotation, Vector};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// A random unit vector (rejection from the unit ball, away from its centre).
pub(crate) fn random_unit(rng: &mut ChaCha8Rng) -> Vector {
    loop {
        let v = Vector::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let norm: Real = v.norm();
        if norm > 0.1 && norm <= 1.0 {
            return v / norm;
        }
    }
}

/// A random rotation.
pub(crate) fn random_rotation(rng: &mut ChaCha8Rng) -> Rotation {
    #[cfg(feature = "dim2")]
    {
        Rotation::new(rng.random_range(0.0..std::f64::consts::TAU))
    }
    #[cfg(feature = "dim3")]
    {
        Rotation::from_scaled_axis(random_unit(rng) * rng.random_range(0.0..3.0))
    }
}
