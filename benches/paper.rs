//! The paper's two experiments end to end: time per link step (criterion's throughput, in
//! link steps = steps x links) of `paper_experiment()` followed by `simulate` over its whole
//! head path (2D: 30 links x 540 steps through 7 superellipses; 3D: 40 links x 400 steps
//! through 7 superellipsoids). Building the experiment (a 7-obstacle BVH, the chain, the path)
//! is inside the timed region; it is microseconds against milliseconds.
//!
//! Run (from the repository root):
//!
//! ```sh
//! CARGO_TARGET_DIR=target cargo bench -p hypersnake-benches --bench paper
//! ```

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
#[path = "criterion_config.rs"]
mod criterion_config;

use std::hint::black_box;

macro_rules! paper_bench {
    ($criterion:expr, $crate_name:ident, $name:literal) => {{
        use $crate_name as hs;
        let experiment = hs::paper_scenes::paper_experiment();
        let link_steps = (experiment.chain.links() * experiment.path.len()) as u64;
        let mut group = $criterion.benchmark_group("paper");
        group.sampling_mode(SamplingMode::Flat);
        group.throughput(Throughput::Elements(link_steps));
        group.bench_function($name, |b| {
            b.iter(|| {
                let mut experiment = hs::paper_scenes::paper_experiment();
                let trajectory = experiment
                    .chain
                    .step_along(&experiment.scene, &experiment.path)
                    .expect("the paper experiment runs");
                black_box(trajectory)
            })
        });
        group.finish();
    }};
}

fn paper_experiments(criterion: &mut Criterion) {
    paper_bench!(criterion, hypersnake2d, "2d");
    paper_bench!(criterion, hypersnake3d, "3d");
}

criterion_group! {
    name = benches;
    config = criterion_config::config(3);
    targets = paper_experiments
}
criterion_main!(benches);
