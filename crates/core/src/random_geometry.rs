//! The unit tests' seeded random directions and rotations: those of `tests/support`
//! (`hypersnake_tests::random`), which the integration tests and the benches draw too.

use crate::math::{Rotation, Vector};
use rand_chacha::ChaCha8Rng;

/// A random unit vector (rejection from the unit ball, away from its centre).
pub(crate) fn random_unit(rng: &mut ChaCha8Rng) -> Vector {
    hypersnake_tests::random::random_unit(rng)
}

/// A random rotation: by a uniform angle (2D), about a random axis by up to 3 radians (3D).
pub(crate) fn random_rotation(rng: &mut ChaCha8Rng) -> Rotation {
    #[cfg(feature = "dim2")]
    {
        hypersnake_tests::random::random_rotation2(rng)
    }
    #[cfg(feature = "dim3")]
    {
        hypersnake_tests::random::random_rotation3(rng, 3.0)
    }
}
