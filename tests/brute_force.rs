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
    // Every exit is certified to the angle tolerance (1e-10): no answer lies further than that
    // from the nearest clear direction, give or take the reference's rounding.
    let worst = excesses.iter().copied().fold(0.0, f64::max);
    assert!(
        worst <= 1.5e-10,
        "a 2D answer {worst:e} l short of brute force"
    );
}

#[test]
fn three_dimensional_link_steps_match_brute_force_in_every_case() {
    let excesses = excess_over_brute_force!(hypersnake3d, dim3, 3);
    let misses = excesses.iter().filter(|&&e| e > 1e-6).count();
    assert_eq!(
        misses, 0,
        "3D link steps worse than brute force by more than 1e-6 l"
    );
}

/// 3D answers touching one obstacle are Lagrange points: the free direction `d`, the link
/// direction `u` and the obstacle's normal `n` there lie in one plane (`d . (u x n) / |u x n|`
/// vanishes), to 1e-10, on the brute-force problems. Answers with a second obstacle's gauge
/// within 1e-6 of 1 are aside: there the nearest direction is a wedge's corner, which the
/// descent reaches to ~1e-8 in gauge, and a point that near a corner is not stationary for
/// either obstacle alone (the brute-force tests above check those answers are nearest).
#[test]
fn three_dimensional_single_contacts_are_stationary() {
    use hypersnake3d::link_step::{LinkStepSolver, LinkStepStatus};
    use hypersnake3d::{LinkStepSettings, Scene, Vector};
    use hypersnake_tests::dim3::random_problem;
    let mut rng = rng(3);
    let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
    let (mut worst, mut contacts) = (0.0_f64, 0);
    for _ in 0..CASES {
        let (obstacles, anchor, old, length) = random_problem(&mut rng);
        let scene = Scene::new(obstacles.clone());
        let outcome = solver
            .solve(&scene, &anchor, &old, length, &Vector::x())
            .unwrap();
        if outcome.status != LinkStepStatus::Contact || outcome.contacts.len() != 1 {
            continue;
        }
        // Another obstacle this near the answer makes it a wedge's corner, not a
        // single-obstacle Lagrange point.
        let corner = obstacles
            .iter()
            .filter(|o| o.gauge(&outcome.position) - 1.0 < 1e-6)
            .count()
            > 1;
        if corner {
            continue;
        }
        contacts += 1;
        let touched = &obstacles[outcome.contacts.indices()[0] as usize];
        let normal = touched.gauge_and_gradient(&outcome.position).1;
        let link = (outcome.position - anchor) / length;
        let free = (old - anchor).normalize();
        let across = link.cross(&normal);
        let residual = (free.dot(&across) / across.norm()).abs();
        worst = worst.max(residual);
    }
    println!("{contacts} single contacts, worst coplanarity residual {worst:e}");
    assert!(contacts > CASES / 2, "{contacts} single contacts");
    assert!(worst <= 1e-10, "a contact {worst:e} off stationary");
}
