//! Whole chain steps: time per link step (criterion's throughput, in link steps) of
//! `Chain::step` for chains of n = 10, 100, 1,000 and 10,000 links.
//!
//! The workload (`hypersnake_benches::dim2::meander` / `dim3::meander`, see
//! `benches/src/lib.rs`): links of length 0.1 laid along a meander of 4-long sides with corners
//! rounded to radius 1.2 (2D: +x, +y, +x, -y, ...; 3D: +x, +y, +z, ...), the head moving on
//! along it by 0.05 a step. `field`: an obstacle (superellipse / superellipsoid, eps in
//! [0.3, 1]) on the inside of every turn, 0.02 from the path, which the body presses against as
//! it cuts the corners; `free`: the same obstacles 1,000 away on every axis. After 60 warm-up
//! steps, 8 consecutive states are kept; one iteration steps a fresh copy of each once (the
//! copies are made outside the timed region), so every sample covers the same 8 steps. The
//! share of link steps in contact is printed when a workload is built; it is not the same for
//! every n (the motion dies down along the body, so the far part of a long body hardly presses
//! on its obstacles: 2D 2.5%, 33%, 13%, 1.7% and 3D 2.5%, 17%, 19%, 2.4% for n = 10 ... 10,000),
//! which is why `free` is the clean check that the cost per link does not grow with n.
//! `free` and `field` run the paper's joints-only rule (`LinkStepSettings::paper()`);
//! `field_body` is the field with whole-body clearance (`Clearance::Body`, the default, body
//! radius 0).
//!
//! Run (from the repository root):
//!
//! ```sh
//! CARGO_TARGET_DIR=target cargo bench -p hypersnake-benches --bench chain_step
//! CARGO_TARGET_DIR=target cargo bench -p hypersnake-benches --bench chain_step -- 'chain_step_2d/field'
//! ```

use criterion::{
    criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, SamplingMode, Throughput,
};
#[path = "criterion_config.rs"]
mod criterion_config;

use std::hint::black_box;

const LINKS: [usize; 4] = [10, 100, 1_000, 10_000];
const WARM_UP: usize = 60;
const STATES: usize = 8;

macro_rules! chain_step_group {
    ($criterion:expr, $dim:ident, $crate_name:ident, $group:literal) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name::LinkStepSettings;
        let mut group = $criterion.benchmark_group($group);
        group.sampling_mode(SamplingMode::Flat);
        for (kind, field, settings) in [
            ("free", false, LinkStepSettings::paper()),
            ("field", true, LinkStepSettings::paper()),
            ("field_body", true, LinkStepSettings::default()),
        ] {
            for links in LINKS {
                let snapshots = workload::meander_with(links, field, WARM_UP, STATES, settings);
                eprintln!(
                    "{} {kind} n = {links}: {:.2}% of link steps end in contact, {} fallbacks",
                    $group,
                    100.0 * snapshots.contacts as f64 / snapshots.link_steps() as f64,
                    snapshots.fallbacks
                );
                group.throughput(Throughput::Elements(snapshots.link_steps()));
                let batch = if links >= 1_000 {
                    BatchSize::PerIteration
                } else {
                    BatchSize::SmallInput
                };
                group.bench_function(BenchmarkId::new(kind, links), |b| {
                    b.iter_batched_ref(
                        || snapshots.fresh_chains(),
                        |chains| black_box(snapshots.step_all(chains)),
                        batch,
                    )
                });
            }
        }
        group.finish();
    }};
}

fn chain_steps_2d(criterion: &mut Criterion) {
    chain_step_group!(criterion, dim2, hypersnake2d, "chain_step_2d");
}

fn chain_steps_3d(criterion: &mut Criterion) {
    chain_step_group!(criterion, dim3, hypersnake3d, "chain_step_3d");
}

criterion_group! {
    name = benches;
    config = criterion_config::config(2);
    targets = chain_steps_2d, chain_steps_3d
}
criterion_main!(benches);
