//! Link steps, one at a time: time per link step (criterion's throughput, in link steps) of
//!
//! - `solver/free_far`: `LinkStepSolver::solve` on a free step whose scene has no obstacle
//!   near the link (the broad phase answers "none", the closed form stands);
//! - `solver/free_near`: a free step with one obstacle whose bounding box meets the link's
//!   ball of reach but which touches neither the free point nor the link's segment (broad
//!   phase, one gauge evaluation, the closed form);
//! - `solver/blocked_one`: a blocked step whose solution touches its one obstacle;
//! - `solver/blocked_wedge`: a blocked step with two overlapping obstacles that both block
//!   (the second contains the one-obstacle solution, so the way out crosses both);
//! - `clarabel/blocked_one`, `clarabel/blocked_wedge`: the same blocked problems solved by the
//!   clarabel sequential SOCP (`solve_link_step_socp`, the solver's fallback and cross-check),
//!   started from the free direction, with the same broad phase;
//! - `body/...`: the same four sets solved with whole-body clearance (`Clearance::Body`, the
//!   default, body radius 0: the segment from the anchor keeps clear, by parry's GJK). The
//!   `solver/...` rows use the paper's joints-only rule (`LinkStepSettings::paper()`), the rule
//!   the sets are selected with and the rule SLSQP and clarabel solve;
//! - `solver/paper_blocked`: the paper experiment's blocked link steps (`LinkStepSettings::paper()`,
//!   replayed from the run's states); `solver/paper_continuing`: those that continue the contact
//!   of the step before (the follower starts on an obstacle's surface, and the answer touches
//!   that obstacle alone);
//!   `solver/paper_continuing_ball`: of those, the ones on a ball (3D: a superellipsoid with unit
//!   exponents and equal semi-axes, whose blocked directions form a cap); `solver/paper_closed_form`:
//!   the blocked steps that cap answers in closed form (one iteration: the nearest direction out
//!   of it is clear of the other obstacles);
//! - `closed_form`: the bare closed-form free step `a + l (q - a)/|q - a|` in a loop over the
//!   free problems (the floor).
//!
//! Each set is 256 seeded random problems (`hypersnake_benches::dim2` / `dim3`, see
//! `benches/src/lib.rs`), each problem with a scene of its own; one iteration is one pass over
//! the set, so every sample covers every problem. 2D and 3D are separate groups.
//!
//! Run (from the repository root):
//!
//! ```sh
//! CARGO_TARGET_DIR=target cargo bench -p hypersnake-benches --bench link_step
//! CARGO_TARGET_DIR=target cargo bench -p hypersnake-benches --bench link_step -- 'link_step_3d/solver'
//! CARGO_TARGET_DIR=target cargo bench -p hypersnake-benches --bench link_step -- 'link_step_3d/body'
//! ```

use criterion::{
    criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput,
};
use hypersnake_benches::PROBLEMS;
#[path = "criterion_config.rs"]
mod criterion_config;

use std::hint::black_box;
use std::time::Duration;

macro_rules! link_step_group {
    ($criterion:expr, $dim:ident, $crate_name:ident, $group:literal) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name as hs;
        let free_far = workload::free_far_problems(PROBLEMS, 11);
        let free_near = workload::free_near_problems(PROBLEMS, 12);
        let one = workload::one_obstacle_problems(PROBLEMS, 13);
        let wedge = workload::wedge_problems(PROBLEMS, 14);
        let mut group = $criterion.benchmark_group($group);
        group.throughput(Throughput::Elements(PROBLEMS as u64));
        for (rule, settings) in [
            ("solver", hs::LinkStepSettings::paper()),
            ("body", hs::LinkStepSettings::default()),
        ] {
            let mut solver = hs::link_step::LinkStepSolver::new(settings).expect("valid settings");
            for (name, problems) in [
                ("free_far", &free_far),
                ("free_near", &free_near),
                ("blocked_one", &one),
                ("blocked_wedge", &wedge),
            ] {
                eprintln!(
                    "{} {rule} {name}: {}",
                    $group,
                    workload::describe(problems, settings)
                );
                group.bench_function(BenchmarkId::new(rule, name), |b| {
                    b.iter(|| {
                        for problem in black_box(&problems[..]) {
                            black_box(problem.solve(&mut solver));
                        }
                    })
                });
            }
        }
        // The paper experiment's blocked steps (paper rule): all of them, those that continue
        // the contact of the step before, of those the ones on a ball, and those a ball's
        // blocked cap answers in closed form.
        let blocked = workload::paper_blocked_problems();
        let mut solver = workload::paper_solver();
        let mut continuing = Vec::new();
        let mut on_ball = Vec::new();
        let closed_form: Vec<_> = blocked
            .iter()
            .filter(|p| p.solve(&mut solver).iterations == 1)
            .cloned()
            .collect();
        for problem in &blocked {
            if let Some(obstacle) = workload::continued_contact(problem, &mut solver) {
                continuing.push(problem.clone());
                if workload::is_ball(obstacle) {
                    on_ball.push(problem.clone());
                }
            }
        }
        for (name, problems) in [
            ("paper_blocked", &blocked),
            ("paper_continuing", &continuing),
            ("paper_continuing_ball", &on_ball),
            ("paper_closed_form", &closed_form),
        ] {
            if problems.is_empty() {
                continue;
            }
            eprintln!(
                "{} solver {name}: {} steps, {}",
                $group,
                problems.len(),
                workload::describe(problems, hs::LinkStepSettings::paper())
            );
            group.throughput(Throughput::Elements(problems.len() as u64));
            group.bench_function(BenchmarkId::new("solver", name), |b| {
                b.iter(|| {
                    for problem in black_box(&problems[..]) {
                        black_box(problem.solve(&mut solver));
                    }
                })
            });
        }
        group.throughput(Throughput::Elements(PROBLEMS as u64));
        group.bench_function("closed_form", |b| {
            let mut out = vec![hs::Point::origin(); PROBLEMS];
            b.iter(|| {
                for (x, problem) in out.iter_mut().zip(black_box(&free_near[..])) {
                    *x = problem.closed_form();
                }
                black_box(&out);
            })
        });
        // clarabel takes milliseconds a problem: flat sampling, ten passes.
        group.sampling_mode(SamplingMode::Flat);
        group.measurement_time(Duration::from_secs(4));
        let mut near = Vec::with_capacity(16);
        for (name, problems) in [("blocked_one", &one), ("blocked_wedge", &wedge)] {
            group.bench_function(BenchmarkId::new("clarabel", name), |b| {
                b.iter(|| {
                    for problem in black_box(&problems[..]) {
                        problem
                            .scene
                            .obstacles_near(&problem.anchor, problem.length, &mut near);
                        let start = (problem.old - problem.anchor).normalize();
                        black_box(hs::reference::solve_link_step_socp(
                            problem.scene.obstacles(),
                            &near,
                            &problem.anchor,
                            problem.length,
                            &start,
                            &start,
                        ));
                    }
                })
            });
        }
        group.finish();
    }};
}

fn link_steps_2d(criterion: &mut Criterion) {
    link_step_group!(criterion, dim2, hypersnake2d, "link_step_2d");
}

fn link_steps_3d(criterion: &mut Criterion) {
    link_step_group!(criterion, dim3, hypersnake3d, "link_step_3d");
}

criterion_group! {
    name = benches;
    config = criterion_config::config(2);
    targets = link_steps_2d, link_steps_3d
}
criterion_main!(benches);
