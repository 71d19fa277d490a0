//! No heap allocation in a link step or a chain step after set-up, shown by a counting global
//! allocator.
//!
//! The allocator counts every `alloc`, `alloc_zeroed` and `realloc` of the calling thread (a
//! thread-local counter, so the test harness's other threads do not interfere). Each test
//! builds its workload, warms up (one pass, so that the solver's scratch `Vec` of nearby
//! obstacles has grown to its largest), then counts over many further steps.
//!
//! Covered, and asserted to allocate nothing: free link steps (no obstacle near, one near),
//! blocked link steps with one obstacle and with two (a wedge), in 2D and 3D, through
//! `LinkStepSolver::solve`; chain steps (`Chain::step`) of the paper experiments and of the
//! meander obstacle field, in 2D and 3D.
//!
//! Not covered, because it allocates: the clarabel fallback (`LinkStepStatus::Fallback`, a
//! link step whose arc walk does not converge). `solve_link_step_socp` builds its dense
//! constraint rows, right-hand side, cost vector, sparse matrices and a new clarabel
//! `DefaultSolver` in every round. Link steps and chain steps that took the fallback are
//! counted separately, their allocations printed (`cargo test -- --nocapture`), and left out of
//! the assertion; the tests check that the rest is most of the work.
//!
//! Run: `CARGO_TARGET_DIR=target cargo test --release -p hypersnake-benches --test no_allocation`

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn note_allocation() {
    // `try_with`: the counter may already be gone while a thread shuts down.
    let _ = ALLOCATIONS.try_with(|count| count.set(count.get() + 1));
}

/// Allocations made by this thread so far.
fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note_allocation();
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note_allocation();
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note_allocation();
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Problems per set, and passes counted after the warm-up pass.
const PROBLEMS: usize = 128;
const PASSES: usize = 5;

#[test]
fn the_counter_sees_an_allocation() {
    let before = allocations();
    let boxed = std::hint::black_box(Box::new(7_u64));
    assert_eq!(allocations(), before + 1);
    drop(boxed);
}

macro_rules! link_steps_allocate_nothing {
    ($dim:ident, $crate_name:ident) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name::{
            link_step::{LinkStepSolver, LinkStepStatus},
            LinkStepSettings,
        };
        let sets = [
            ("free, none near", workload::free_far_problems(PROBLEMS, 31)),
            ("free, one near", workload::free_near_problems(PROBLEMS, 32)),
            (
                "blocked, one",
                workload::one_obstacle_problems(PROBLEMS, 33),
            ),
            ("blocked, wedge", workload::wedge_problems(PROBLEMS, 34)),
        ];
        let mut solver = LinkStepSolver::new(LinkStepSettings::default()).unwrap();
        let mut counted = 0_usize;
        for (name, problems) in &sets {
            // Warm-up, and which problems take the (allocating) fallback.
            let fallback: Vec<bool> = problems
                .iter()
                .map(|p| p.solve(&mut solver).status == LinkStepStatus::Fallback)
                .collect();
            let mut fallback_allocations = Vec::new();
            let mut allocated = 0;
            for _ in 0..PASSES {
                for (problem, &fell_back) in problems.iter().zip(&fallback) {
                    let before = allocations();
                    let outcome = std::hint::black_box(problem.solve(&mut solver));
                    let made = allocations() - before;
                    assert_eq!(outcome.status == LinkStepStatus::Fallback, fell_back);
                    if fell_back {
                        fallback_allocations.push(made);
                    } else {
                        allocated += made;
                        counted += 1;
                    }
                }
            }
            println!(
                "{}D {name}: {} link steps without the fallback: {allocated} allocations; \
                 {} with it: allocations per step {:?}",
                $crate_name::DIM,
                PASSES * problems.len() - fallback_allocations.len(),
                fallback_allocations.len(),
                fallback_allocations
            );
            assert_eq!(
                allocated,
                0,
                "{}D {name}: link steps allocated",
                $crate_name::DIM
            );
        }
        // The fallback is rare: the assertion covers nearly every step.
        assert!(
            counted >= PASSES * sets.len() * PROBLEMS * 95 / 100,
            "counted {counted}"
        );
        // What the fallback costs: an iteration budget of 1 sends every blocked step to it.
        let starved = LinkStepSettings {
            max_iterations: 1,
            ..LinkStepSettings::default()
        };
        let mut starved = LinkStepSolver::new(starved).unwrap();
        let mut per_step = Vec::new();
        for problem in sets[2].1.iter().chain(&sets[3].1).take(32) {
            let before = allocations();
            let outcome = std::hint::black_box(problem.solve(&mut starved));
            if outcome.status == LinkStepStatus::Fallback {
                per_step.push(allocations() - before);
            }
        }
        per_step.sort_unstable();
        println!(
            "{}D clarabel fallback (max_iterations = 1): {} steps, allocations per step: \
             min {:?}, median {:?}, max {:?}",
            $crate_name::DIM,
            per_step.len(),
            per_step.first(),
            per_step.get(per_step.len() / 2),
            per_step.last()
        );
    }};
}

#[test]
fn link_steps_allocate_nothing_2d() {
    link_steps_allocate_nothing!(dim2, hypersnake2d);
}

#[test]
fn link_steps_allocate_nothing_3d() {
    link_steps_allocate_nothing!(dim3, hypersnake3d);
}

/// Steps `chain` along `path`, counting the allocations of each step after the first `warm_up`;
/// returns (steps counted without a fallback, their allocations, (step, fallbacks,
/// allocations) of each step that had a fallback).
macro_rules! count_chain_steps {
    ($scene:expr, $chain:expr, $path:expr, $warm_up:expr) => {{
        let (scene, chain, path) = ($scene, $chain, $path);
        let mut clean = 0_usize;
        let mut allocated = 0_u64;
        let mut with_fallback = Vec::new();
        for (k, head) in path.iter().enumerate() {
            let before = allocations();
            let report = chain.step(scene, head).expect("a feasible run");
            let made = allocations() - before;
            if k < $warm_up {
                continue;
            }
            if report.fallbacks > 0 {
                with_fallback.push((k + 1, report.fallbacks, made));
            } else {
                clean += 1;
                allocated += made;
            }
        }
        (clean, allocated, with_fallback)
    }};
}

macro_rules! chain_steps_allocate_nothing {
    ($dim:ident, $crate_name:ident) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name::LinkStepSettings;
        // The paper experiment, whole.
        let mut experiment = $crate_name::paper_scenes::paper_experiment();
        let steps = experiment.path.len();
        let (clean, allocated, with_fallback) = count_chain_steps!(
            &experiment.scene,
            &mut experiment.chain,
            &experiment.path,
            5
        );
        println!(
            "{}D paper: {clean} chain steps without a fallback: {allocated} allocations; \
             (step, fallbacks, allocations) of the others: {with_fallback:?}",
            $crate_name::DIM
        );
        assert_eq!(
            allocated,
            0,
            "{}D paper chain steps allocated",
            $crate_name::DIM
        );
        assert!(clean >= (steps - 5) * 9 / 10, "counted {clean} of {steps}");
        // The meander field: 200 links, 120 consecutive steps after 20 of warm-up.
        let snapshots = workload::meander_with(200, true, 20, 120, LinkStepSettings::default());
        let mut chain = snapshots.fresh_chains().swap_remove(0);
        let (clean, allocated, with_fallback) =
            count_chain_steps!(&snapshots.scene, &mut chain, &snapshots.heads, 5);
        println!(
            "{}D meander field: {clean} chain steps without a fallback: {allocated} allocations; \
             (step, fallbacks, allocations) of the others: {with_fallback:?}",
            $crate_name::DIM
        );
        assert_eq!(
            allocated,
            0,
            "{}D meander chain steps allocated",
            $crate_name::DIM
        );
        assert!(clean >= 100, "counted {clean}");
    }};
}

#[test]
fn chain_steps_allocate_nothing_2d() {
    chain_steps_allocate_nothing!(dim2, hypersnake2d);
}

#[test]
fn chain_steps_allocate_nothing_3d() {
    chain_steps_allocate_nothing!(dim3, hypersnake3d);
}
