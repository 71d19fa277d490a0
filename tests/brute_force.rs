//! The link-step solver against dense brute-force minimisers (tests/support) on random blocked
//! link steps: random superquadrics with eps over [0.1, 1], random poses, anchors, lengths and
//! old positions, one to four obstacles near the link's sphere of reach.

use hypersnake_tests::{dim2, dim3, rng};

const CASES: usize = 2_000;

#[test]
fn two_dimensional_link_steps_match_brute_force_in_every_case() {
    use hypersnake2d::{LinkStepSettings, LinkStepSolver, LinkStepStatus, Scene, Vector};
    let mut rng = rng(2);
    let mut solver = LinkStepSolver::new(LinkStepSettings::default()).unwrap();
    let mut worst: f64 = 0.0;
    let mut statuses = std::collections::BTreeMap::new();
    for case in 0..CASES {
        let (obstacles, anchor, old, length) = dim2::random_problem(&mut rng);
        let scene = Scene::new(obstacles.clone());
        let outcome = solver
            .solve(&scene, &anchor, &old, length, &Vector::x())
            .unwrap();
        *statuses.entry(format!("{:?}", outcome.status)).or_insert(0) += 1;
        let reference = dim2::brute_force(&obstacles, &anchor, &old, length);
        match (outcome.status, reference) {
            (LinkStepStatus::Infeasible, None) => continue,
            (LinkStepStatus::Infeasible, Some(r)) => {
                panic!("case {case}: reported infeasible, brute force found {r}")
            }
            (status, None) => {
                panic!("case {case}: brute force found nothing clear, solver said {status:?}")
            }
            (_, Some(reference)) => {
                let x = outcome.position;
                assert!(
                    ((x - anchor).norm() - length).abs() <= 1e-12 * length,
                    "case {case}: length"
                );
                for (j, o) in obstacles.iter().enumerate() {
                    assert!(
                        o.gauge(&x) >= 1.0 - 1e-9,
                        "case {case}: inside obstacle {j}: {} ({:?})",
                        o.gauge(&x),
                        outcome.status
                    );
                }
                let excess = ((x - old).norm() - reference) / length;
                worst = worst.max(excess);
                assert!(
                    excess <= 1e-6,
                    "case {case}: displacement exceeds brute force by {excess:e} l ({:?})",
                    outcome.status
                );
            }
        }
    }
    println!("2D: {CASES} cases, statuses {statuses:?}, worst excess over brute force {worst:e} l");
}

#[test]
fn three_dimensional_link_steps_match_brute_force_in_nearly_every_case() {
    use hypersnake3d::{LinkStepSettings, LinkStepSolver, LinkStepStatus, Scene, Vector};
    let mut rng = rng(3);
    let mut solver = LinkStepSolver::new(LinkStepSettings::default()).unwrap();
    let mut worst: (f64, usize) = (0.0, 0);
    let mut misses = 0;
    let mut statuses = std::collections::BTreeMap::new();
    for case in 0..CASES {
        let (obstacles, anchor, old, length) = dim3::random_problem(&mut rng);
        let scene = Scene::new(obstacles.clone());
        let outcome = solver
            .solve(&scene, &anchor, &old, length, &Vector::x())
            .unwrap();
        *statuses.entry(format!("{:?}", outcome.status)).or_insert(0) += 1;
        let reference = dim3::brute_force(&obstacles, &anchor, &old, length);
        match (outcome.status, reference) {
            (LinkStepStatus::Infeasible, None) => continue,
            (LinkStepStatus::Infeasible, Some(r)) => {
                panic!("case {case}: reported infeasible, brute force found {r}")
            }
            (status, None) => {
                panic!("case {case}: brute force found nothing clear, solver said {status:?}")
            }
            (_, Some(reference)) => {
                let x = outcome.position;
                assert!(
                    ((x - anchor).norm() - length).abs() <= 1e-12 * length,
                    "case {case}: length"
                );
                for (j, o) in obstacles.iter().enumerate() {
                    assert!(
                        o.gauge(&x) >= 1.0 - 1e-9,
                        "case {case}: inside obstacle {j}: {} ({:?})",
                        o.gauge(&x),
                        outcome.status
                    );
                }
                let excess = ((x - old).norm() - reference) / length;
                if excess > worst.0 {
                    worst = (excess, case);
                }
                if excess > 1e-6 {
                    println!("case {case}: {excess:e} l worse than brute force");
                    misses += 1;
                }
            }
        }
    }
    println!("3D: {CASES} cases, statuses {statuses:?}, {misses} worse than brute force by > 1e-6 l, worst {:e} l (case {})", worst.0, worst.1);
    assert!(
        misses as f64 <= 0.005 * CASES as f64,
        "{misses} of {CASES} cases miss the global minimum"
    );
}
