//! Chains in clutter: the moonshot (a 10,000-link body among 10,000 obstacles, a few of which
//! it touches, against the same body in empty space), and the tunnelling guard's cost on every
//! field the benches have (each field's step with the guard and without it, in one run).
//! Criterion's throughput is in link steps; one iteration steps fresh copies of a few
//! consecutive states of one run once each (copies made outside the timed region).
//!
//! - `moonshot_2d` / `moonshot_3d`: the workload of `benches/src/moonshot.rs` (4 states):
//!   `empty/<rule>` the body in empty space, `clutter/<rule>` among the obstacles,
//!   `clutter_unguarded/<rule>` the same without the tunnelling guard; rules `paper`
//!   (`LinkStepSettings::paper()`) and `body` (whole body, radius 0.05 links). The links in
//!   contact at each step are printed when a workload is built.
//! - `near_2d` / `near_3d`: near, not touching: `near/<rule>` a 1,000-link body among 1,000
//!   obstacles placed as the moonshot's but none where the body will press
//!   (`hypersnake_benches::dim2::near_clutter`: every obstacle 0.3-2 links clear of the body's
//!   capsule when placed, so that most links have obstacles within reach and almost none a
//!   contact), against `empty/<rule>` the same body in empty space; rules as the moonshot's.
//! - `guard_2d` / `guard_3d`: `<field>/guarded` and `<field>/unguarded` for the `chain_step`
//!   benches' meander field at 1,000 links (`field`, paper rule; `field_body`, whole body),
//!   1,000 links among 10,000 small obstacles (semi-axes 0.1-0.3 links, paper rule:
//!   `small_obstacles`) and 500 links among 500 obstacles of 0.2-0.6 links (whole body:
//!   `random_field`), both placed as the moonshot's.
//! - `wavefront_2d` / `wavefront_3d`: `simulate_with` over 16 consecutive steps of one body,
//!   `<workload>/threads_1` (serial) against `<workload>/threads_2`: the meander in free space
//!   at 100, 1,000 and 10,000 links (`free_<n>`; below `PARALLEL_MIN_LINKS` the two run the
//!   same serial code), the same forced onto two threads (`forced_<n>`, `min_links: 0`), and
//!   the moonshot's 10,000 links among its obstacles, paper rule (`moonshot`).
//!
//! Run (from the repository root; `python3 benches/report.py` prints the ratios):
//!
//! ```sh
//! cargo bench -p hypersnake-benches --bench clutter
//! cargo bench -p hypersnake-benches --bench clutter -- 'moonshot_3d'
//! cargo bench -p hypersnake-benches --bench clutter -- 'near_'
//! ```

use criterion::{
    criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, SamplingMode, Throughput,
};
#[path = "criterion_config.rs"]
mod criterion_config;

use std::hint::black_box;

const MOONSHOT_LINKS: usize = 10_000;
const NEAR_LINKS: usize = 1_000;
const STATES: usize = 4;

/// One bench: steps fresh copies of `snapshots`' chains.
macro_rules! bench_snapshots {
    ($group:expr, $id:expr, $snapshots:expr) => {{
        let snapshots = $snapshots;
        $group.throughput(Throughput::Elements(snapshots.link_steps()));
        $group.bench_function($id, |b| {
            b.iter_batched_ref(
                || snapshots.fresh_chains(),
                |chains| black_box(snapshots.step_all(chains)),
                BatchSize::PerIteration,
            )
        });
    }};
}

/// Prints the links in contact and the sub-steps at each kept state of `snapshots`.
macro_rules! describe {
    ($name:expr, $snapshots:expr) => {{
        let snapshots = $snapshots;
        let mut chains = snapshots.fresh_chains();
        let reports: Vec<(u32, u32)> = chains
            .iter_mut()
            .zip(&snapshots.heads)
            .map(|(chain, head)| {
                let report = chain.step(&snapshots.scene, head).expect("feasible");
                (report.links_in_contact, report.substeps)
            })
            .collect();
        eprintln!(
            "{}: (links in contact, sub-steps) at each step {reports:?}",
            $name
        );
    }};
}

/// The moonshot (`near` false: `clutter/<rule>`, with and without the guard) or its near,
/// untouched variant (`near` true: `near/<rule>`), each against the same body in empty space.
macro_rules! moonshot_group {
    ($criterion:expr, $dim:ident, $crate_name:ident, $group:literal, $near:expr) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name::LinkStepSettings;
        let mut group = $criterion.benchmark_group($group);
        group.sampling_mode(SamplingMode::Flat);
        let body = LinkStepSettings {
            body_radius: 0.05 * hypersnake_benches::MEANDER_LINK,
            ..LinkStepSettings::default()
        };
        let (name, links) = if $near {
            ("near", NEAR_LINKS)
        } else {
            ("clutter", MOONSHOT_LINKS)
        };
        for (rule, settings) in [("paper", LinkStepSettings::paper()), ("body", body)] {
            let moonshot = if $near {
                workload::near_clutter(links, links, settings, STATES)
            } else {
                workload::moonshot(links, links, settings, STATES)
            };
            describe!(format!("{} {name}/{rule}", $group), &moonshot.clutter);
            bench_snapshots!(group, BenchmarkId::new("empty", rule), &moonshot.empty);
            bench_snapshots!(group, BenchmarkId::new(name, rule), &moonshot.clutter);
            if !$near {
                bench_snapshots!(
                    group,
                    BenchmarkId::new("clutter_unguarded", rule),
                    &moonshot.clutter.unguarded()
                );
            }
        }
        group.finish();
    }};
}

macro_rules! guard_group {
    ($criterion:expr, $dim:ident, $crate_name:ident, $group:literal) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name::LinkStepSettings;
        let mut group = $criterion.benchmark_group($group);
        group.sampling_mode(SamplingMode::Flat);
        let fields = [
            (
                "field",
                workload::meander_with(1_000, true, 60, 8, LinkStepSettings::paper()),
            ),
            (
                "field_body",
                workload::meander_with(1_000, true, 60, 8, LinkStepSettings::default()),
            ),
            (
                "small_obstacles",
                workload::clutter(1_000, 10_000, LinkStepSettings::paper(), 8, [0.1, 0.3]).clutter,
            ),
            (
                "random_field",
                workload::clutter(500, 500, LinkStepSettings::default(), 8, [0.2, 0.6]).clutter,
            ),
        ];
        for (field, snapshots) in fields {
            describe!(format!("{} {field}", $group), &snapshots);
            bench_snapshots!(group, BenchmarkId::new(field, "guarded"), &snapshots);
            bench_snapshots!(
                group,
                BenchmarkId::new(field, "unguarded"),
                &snapshots.unguarded()
            );
        }
        group.finish();
    }};
}

macro_rules! wavefront_group {
    ($criterion:expr, $dim:ident, $crate_name:ident, $group:literal) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name::{LinkStepSettings, SimulateOptions};
        let mut group = $criterion.benchmark_group($group);
        group.sampling_mode(SamplingMode::Flat);
        let mut runs = Vec::new();
        for links in [100, 1_000, 10_000] {
            let snapshots = workload::meander_with(links, false, 60, 16, LinkStepSettings::paper());
            runs.push((
                format!("free_{links}"),
                snapshots.clone(),
                SimulateOptions::default(),
            ));
            let forced = SimulateOptions {
                min_links: 0,
                ..SimulateOptions::default()
            };
            runs.push((format!("forced_{links}"), snapshots, forced));
        }
        let moonshot = workload::moonshot(
            MOONSHOT_LINKS,
            MOONSHOT_LINKS,
            LinkStepSettings::paper(),
            16,
        );
        runs.push((
            String::from("moonshot"),
            moonshot.clutter,
            SimulateOptions::default(),
        ));
        for (name, snapshots, options) in runs {
            group.throughput(Throughput::Elements(snapshots.link_steps()));
            for threads in [1, 2] {
                let options = SimulateOptions { threads, ..options };
                group.bench_function(BenchmarkId::new(&name, format!("threads_{threads}")), |b| {
                    b.iter_batched_ref(
                        || snapshots.chains[0].clone(),
                        |chain| {
                            black_box(
                                chain
                                    .step_along_with(
                                        &snapshots.scene,
                                        &snapshots.heads,
                                        &options,
                                        &mut |_| false,
                                    )
                                    .expect("feasible"),
                            )
                        },
                        BatchSize::PerIteration,
                    )
                });
            }
        }
        group.finish();
    }};
}

fn wavefront_2d(criterion: &mut Criterion) {
    wavefront_group!(criterion, dim2, hypersnake2d, "wavefront_2d");
}

fn wavefront_3d(criterion: &mut Criterion) {
    wavefront_group!(criterion, dim3, hypersnake3d, "wavefront_3d");
}

fn moonshot_2d(criterion: &mut Criterion) {
    moonshot_group!(criterion, dim2, hypersnake2d, "moonshot_2d", false);
}

fn moonshot_3d(criterion: &mut Criterion) {
    moonshot_group!(criterion, dim3, hypersnake3d, "moonshot_3d", false);
}

fn near_2d(criterion: &mut Criterion) {
    moonshot_group!(criterion, dim2, hypersnake2d, "near_2d", true);
}

fn near_3d(criterion: &mut Criterion) {
    moonshot_group!(criterion, dim3, hypersnake3d, "near_3d", true);
}

fn guard_2d(criterion: &mut Criterion) {
    guard_group!(criterion, dim2, hypersnake2d, "guard_2d");
}

fn guard_3d(criterion: &mut Criterion) {
    guard_group!(criterion, dim3, hypersnake3d, "guard_3d");
}

criterion_group! {
    name = benches;
    config = criterion_config::config(2);
    targets = moonshot_2d, moonshot_3d, near_2d, near_3d, guard_2d, guard_3d, wavefront_2d, wavefront_3d
}
criterion_main!(benches);
