//! Broad phase: time per link step (criterion's throughput, in link steps) of chain steps of
//! the paper experiments in scenes that add m = 10, 100, 1,000 or 10,000 distant obstacles to
//! the paper's 7 (`m = 0` is the paper scene alone).
//!
//! The distant obstacles (`hypersnake_benches::dim2::distant_obstacles` / `dim3`, see
//! `benches/src/lib.rs`) are spread uniformly over [-1000, 1000]^dim, none within 10 of the box
//! around every joint of the paper run, so no link step ever has one as a candidate: what is
//! measured is the cost of finding the same few near ones in a bigger tree. The paper chain's
//! state before every 5th step (2D) or 10th step (3D) is kept; one iteration steps a fresh copy
//! of each once (the copies are made outside the timed region).
//!
//! Run (from the repository root):
//!
//! ```sh
//! CARGO_TARGET_DIR=target cargo bench -p hypersnake-benches --bench broad_phase
//! ```

use criterion::{
    criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, SamplingMode, Throughput,
};
#[path = "criterion_config.rs"]
mod criterion_config;

use std::hint::black_box;

const DISTANT: [usize; 5] = [0, 10, 100, 1_000, 10_000];

macro_rules! broad_phase_group {
    ($criterion:expr, $dim:ident, $crate_name:ident, $every:expr, $group:literal) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name as hs;
        let base = workload::paper_snapshots($every);
        let region = workload::paper_region();
        let mut group = $criterion.benchmark_group($group);
        group.sampling_mode(SamplingMode::Flat);
        group.throughput(Throughput::Elements(base.link_steps()));
        for m in DISTANT {
            let mut obstacles = base.scene.obstacles().to_vec();
            obstacles.extend(
                workload::distant_obstacles(m, &region, 10.0, 21)
                    .into_iter()
                    .map(Into::into),
            );
            let snapshots = workload::Snapshots {
                scene: hs::Scene::new(obstacles),
                ..base.clone()
            };
            group.bench_function(BenchmarkId::new("distant", m), |b| {
                b.iter_batched_ref(
                    || snapshots.fresh_chains(),
                    |chains| black_box(snapshots.step_all(chains)),
                    BatchSize::SmallInput,
                )
            });
        }
        group.finish();
    }};
}

fn broad_phase_2d(criterion: &mut Criterion) {
    broad_phase_group!(criterion, dim2, hypersnake2d, 5, "broad_phase_2d");
}

fn broad_phase_3d(criterion: &mut Criterion) {
    broad_phase_group!(criterion, dim3, hypersnake3d, 10, "broad_phase_3d");
}

criterion_group! {
    name = benches;
    config = criterion_config::config(2);
    targets = broad_phase_2d, broad_phase_3d
}
criterion_main!(benches);
