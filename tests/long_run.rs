//! One million streamed steps (`Chain::step` in a loop) round a ring of obstacles: constant
//! memory (resident size from /proc/self/statm, after a warm-up that lets the solver's scratch
//! storage grow, and at the end) and no link-length drift.
//!
//! This file holds one test on purpose: the resident size is the whole process's, so no other
//! test may run beside it.
//!
//! Measured on the 2-core CI machine (2026-12-13, release): 7.45 s (620 ns per link step),
//! 710,000 link contacts, 874 resident pages after the warm-up and at the end, drift 9.7e-16.

use hypersnake2d::{rounded_polyline, Chain, Point, Scene, Superquadric, Vector};
use std::time::Instant;

const STEPS: usize = 1_000_000;
const WARM_UP: usize = 10_000;

/// Resident pages of this process (the second field of /proc/self/statm).
fn resident_pages() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm (Linux)");
    statm
        .split_whitespace()
        .nth(1)
        .and_then(|field| field.parse().ok())
        .expect("statm has a resident field")
}

/// One lap of the head's path: the square with corners (+-3, +-3), corners rounded by 0.3,
/// sampled every 0.05 from the middle of its bottom edge; the run goes round it again and again.
fn lap() -> Vec<Point> {
    let corners = [
        Point::new(0.0, -3.0),
        Point::new(3.0, -3.0),
        Point::new(3.0, 3.0),
        Point::new(-3.0, 3.0),
        Point::new(-3.0, -3.0),
        Point::new(0.0, -3.0),
    ];
    rounded_polyline(&corners, 0.3, 0.05, usize::MAX).unwrap()
}

#[test]
fn a_million_streamed_steps_in_constant_memory_without_drift() {
    // A rounded block inside each corner, 0.1 from the straight edges: the body cuts every
    // corner (follow-the-leader motion does) and slides round the block.
    let obstacles: Vec<Superquadric> = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
        .iter()
        .map(|&(sx, sy)| {
            Superquadric::superellipse(Point::new(2.5 * sx, 2.5 * sy), 0.0, [0.4, 0.4], 0.6)
                .unwrap()
        })
        .collect();
    let scene = Scene::new(obstacles);
    let lap = lap();
    let mut chain = Chain::straight(Point::new(0.0, -3.0), -Vector::x(), 2.4, 12).unwrap();
    let lengths = chain.lengths().to_vec();
    let pages_at_start = resident_pages();
    let mut contacts = 0u64;
    let mut fallbacks = 0u64;
    let mut pages_after_warm_up = 0;
    let clock = Instant::now();
    for step in 1..=STEPS {
        let report = chain
            .step(&scene, &lap[(step - 1) % lap.len()])
            .unwrap_or_else(|error| panic!("step {step}: {error}"));
        contacts += u64::from(report.links_in_contact);
        fallbacks += u64::from(report.fallbacks);
        if step == WARM_UP {
            pages_after_warm_up = resident_pages();
        }
    }
    let seconds = clock.elapsed().as_secs_f64();
    let pages_at_end = resident_pages();
    let joints = chain.positions();
    let mut drift: f64 = 0.0;
    for (link, &length) in lengths.iter().enumerate() {
        let actual = (joints[link + 1] - joints[link]).norm();
        drift = drift.max((actual - length).abs() / length);
    }
    let clearance = joints[1..]
        .iter()
        .map(|joint| scene.clearance(joint))
        .fold(f64::INFINITY, f64::min);
    println!(
        "{STEPS} steps of 12 links in {seconds:.2} s ({:.0} ns per link step); {contacts} link \
         contacts, {fallbacks} fallbacks; resident pages: {pages_at_start} at the start, \
         {pages_after_warm_up} after {WARM_UP} steps, {pages_at_end} at the end; link-length \
         drift {drift:e}; final clearance {clearance:e}",
        seconds * 1e9 / (STEPS * lengths.len()) as f64
    );
    assert_eq!(chain.steps_taken(), STEPS);
    assert!(
        contacts > 100_000,
        "the run should keep meeting obstacles: {contacts}"
    );
    assert!(drift <= 1e-12, "link-length drift {drift:e}");
    assert!(
        clearance >= -1e-9,
        "a joint ended inside an obstacle: {clearance:e}"
    );
    // Streaming allocates nothing once the scratch storage has grown: the resident size after
    // the warm-up is the resident size at the end (16 pages of slack for the allocator and
    // the test harness's own threads).
    assert!(
        pages_at_end <= pages_after_warm_up + 16,
        "resident size grew from {pages_after_warm_up} to {pages_at_end} pages"
    );
}
