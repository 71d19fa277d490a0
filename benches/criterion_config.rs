//! The criterion settings every bench file shares: few samples and short measurements, since
//! this machine has 2 cores and is shared.

use criterion::Criterion;
use std::time::Duration;

/// Criterion with 10 samples, 0.5 s warm-up and `measurement_seconds` of measurement.
pub fn config(measurement_seconds: u64) -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(measurement_seconds))
}
