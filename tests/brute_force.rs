//! The link-step solver against dense brute-force minimisers (tests/support) on random blocked
//! link steps: random superquadrics with eps over [0.1, 1], random poses, anchors, lengths and
//! old positions, one to four obstacles near the link's sphere of reach.

use hypersnake_tests::rng;

const CASES: usize = 2_000;

/// Runs `CASES` random problems of one dimension; asserts what must hold in every case (a
/// returned point at distance `l`, outside every obstacle; infeasible exactly when the brute
/// force finds nothing clear) and returns, per case, how much the solver's displacement
/// exceeds the brute force's, in units of `l`.
macro_rules! excess_over_brute_force {
    ($crate_name:ident, $support:ident, $seed:expr) => {{
        use hypersnake_tests::$support::{brute_force, random_problem};
        use $crate_name::{
            link_step::{LinkStepSolver, LinkStepStatus},
            LinkStepSettings, Scene, Vector,
        };
        let mut rng = rng($seed);
        let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
        let mut statuses = std::collections::BTreeMap::new();
        let mut excesses = Vec::with_capacity(CASES);
        for case in 0..CASES {
            let (obstacles, anchor, old, length) = random_problem(&mut rng);
            let scene = Scene::new(obstacles.clone());
            let outcome = solver
                .solve(&scene, &anchor, &old, length, &Vector::x())
                .unwrap();
            *statuses.entry(format!("{:?}", outcome.status)).or_insert(0) += 1;
            let reference = brute_force(&obstacles, &anchor, &old, length);
            match (outcome.status, reference) {
                (LinkStepStatus::Infeasible, None) => continue,
                (LinkStepStatus::Infeasible, Some(r)) => {
                    panic!("case {case}: reported infeasible, brute force found {r}")
                }
                (status, None) => {
                    panic!("case {case}: brute force found nothing clear, solver said {status:?}")
                }
                (status, Some(reference)) => {
                    let x = outcome.position;
                    let length_error = ((x - anchor).norm() - length).abs();
                    assert!(length_error <= 1e-12 * length, "case {case}: length");
                    for (j, o) in obstacles.iter().enumerate() {
                        let gauge = o.gauge(&x);
                        assert!(
                            gauge >= 1.0 - 1e-9,
                            "case {case}: inside obstacle {j}: {gauge} ({status:?})"
                        );
                    }
                    let excess = ((x - old).norm() - reference) / length;
                    if excess > 1e-6 {
                        println!("case {case}: {excess:e} l worse than brute force ({status:?})");
                    }
                    excesses.push(excess);
                }
            }
        }
        let worst = excesses.iter().copied().fold(0.0, f64::max);
        println!(
            "{}: {CASES} cases, statuses {statuses:?}, worst excess {worst:e} l",
            stringify!($crate_name)
        );
        excesses
    }};
}

#[test]
fn two_dimensional_link_steps_match_brute_force_in_every_case() {
    let excesses = excess_over_brute_force!(hypersnake2d, dim2, 2);
    let misses = excesses.iter().filter(|&&e| e > 1e-6).count();
    assert_eq!(
        misses, 0,
        "2D link steps worse than brute force by more than 1e-6 l"
    );
}

#[test]
fn three_dimensional_link_steps_match_brute_force_in_nearly_every_case() {
    let excesses = excess_over_brute_force!(hypersnake3d, dim3, 3);
    let misses = excesses.iter().filter(|&&e| e > 1e-6).count();
    assert!(
        misses as f64 <= 0.005 * CASES as f64,
        "{misses} of {CASES} 3D cases miss the global minimum by more than 1e-6 l"
    );
}
