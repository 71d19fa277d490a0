//! The paper's two experiments in whole-body mode (the default clearance rule, with the body
//! radius of `hypersnake paper`: 0.02 in 2D, 0.1 in 3D): time per link step of `simulate` over
//! the whole head path (best of a few runs) and the smallest clearance the steps report. A
//! driver for comparing builds (criterion's `paper` bench runs the paper's joints-only rule).
//!
//! ```sh
//! cargo run --release -p hypersnake-benches --example paper_body
//! ```

use std::time::Instant;

macro_rules! run {
    ($crate_name:ident, $radius:expr, $runs:expr) => {{
        use $crate_name::{paper_scenes::paper_experiment, LinkStepSettings};
        let experiment = paper_experiment();
        let settings = LinkStepSettings {
            body_radius: $radius,
            ..LinkStepSettings::default()
        };
        let mut best = f64::INFINITY;
        let mut smallest = f64::INFINITY;
        for _ in 0..$runs {
            let mut chain = experiment.chain.clone().with_settings(settings).unwrap();
            let start = Instant::now();
            let body = chain.step_along(&experiment.scene, &experiment.path).unwrap();
            let seconds = start.elapsed().as_secs_f64();
            best = best.min(seconds / (body.steps() * experiment.chain.links()) as f64);
            smallest = body
                .reports()
                .iter()
                .map(|report| report.min_clearance)
                .fold(smallest, f64::min);
        }
        println!(
            "{}D whole body, r = {}: {:.3} µs a link step (best of {}), smallest reported clearance {:.3e}",
            $crate_name::DIM,
            $radius,
            best * 1e6,
            $runs,
            smallest
        );
    }};
}

fn main() {
    run!(hypersnake2d, 0.02, 5);
    run!(hypersnake3d, 0.1, 3);
}
