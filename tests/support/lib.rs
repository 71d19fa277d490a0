//! Independent references for the tests, the benches and the core's unit tests: dense
//! brute-force minimisers of a single link step, the two-sided scan of a link's circle, random
//! problem generators and seeded random geometry. Nothing here calls the solver under test.

pub mod certified_reference;
pub mod dim2;
pub mod dim3;
pub mod random;
pub mod scan;

pub use random::rng;
