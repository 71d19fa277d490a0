//! 3D link steps that lie in a plane, against the 2D solver (exact, see `brute_force.rs`) on
//! the plane's cross-section and against the 3D brute force: random 2D problems
//! (`tests/support`) lifted into the plane z = 0 of 3D, each superellipse becoming a
//! superellipsoid of the same centre, in-plane rotation, semi-axes and cross-section exponent,
//! with a random height and profile. Its section by the plane is the superellipse, so the 2D
//! answer, lifted, is a clear 3D direction: the 3D answer may leave the plane (over or under an
//! obstacle) only to do better, and an answer in the plane is a 2D answer, no better than the
//! 2D solver's.
//!
//! The mirror symmetry about the plane is what the other tests never build: every sampled arc
//! of the 3D search has a mirror twin with the same exit, and the free direction, the steepest
//! way out and the obstacles' centres lie exactly in the plane.

use hypersnake_tests::rng;
use rand::Rng;

const CASES: usize = 2_000;
/// Of which the first are also solved by the 3D brute force (joints mode).
const BRUTE_FORCE_CASES: usize = 500;

/// The 3D obstacle whose section by z = 0 is `obstacle`, with semi-axis `height` along z.
fn lifted(
    obstacle: &hypersnake2d::Superquadric,
    height: f64,
    profile: f64,
) -> hypersnake3d::Superquadric {
    let centre = obstacle.centre();
    let axes = obstacle.semi_axes();
    let angle = obstacle.pose().rotation.angle();
    hypersnake3d::Superquadric::superellipsoid(
        hypersnake3d::Point::new(centre.x, centre.y, 0.0),
        hypersnake3d::Rotation::from_axis_angle(&hypersnake3d::Vector::z_axis(), angle),
        [axes.x, axes.y, height],
        [obstacle.exponents()[0], profile],
    )
    .unwrap()
}

fn lift(point: &hypersnake2d::Point) -> hypersnake3d::Point {
    hypersnake3d::Point::new(point.x, point.y, 0.0)
}

/// How the planar 3D steps compare.
#[derive(Debug, Default)]
struct Tally {
    /// Worse than the 2D step of the section by more than 1e-6 l.
    worse_than_section: usize,
    /// Worse than the 3D brute force by more than 1e-6 l (of `BRUTE_FORCE_CASES`).
    worse_than_brute_force: usize,
    /// Answers off the plane.
    off_the_plane: usize,
}

/// Solves `CASES` lifted problems in 2D and 3D; asserts what must hold in every case (3D clear
/// and of the right length, never infeasible where 2D is not, an answer in the plane no better
/// than 2D's) and counts the rest.
fn planar_against_section(
    seed: u64,
    flat_settings: hypersnake2d::LinkStepSettings,
    solid_settings: hypersnake3d::LinkStepSettings,
    brute_force: bool,
) -> Tally {
    use hypersnake2d::link_step::{LinkStepSolver, LinkStepStatus};
    let mut rng = rng(seed);
    let mut flat_solver = LinkStepSolver::new(flat_settings).unwrap();
    let mut solid_solver = hypersnake3d::link_step::LinkStepSolver::new(solid_settings).unwrap();
    let mut tally = Tally::default();
    let mut worst = 0.0_f64;
    for case in 0..CASES {
        let (obstacles, anchor, old, length) = hypersnake_tests::dim2::random_problem(&mut rng);
        // Half tall columns, which leave little to gain off the plane, half of random height.
        let tall = case % 2 == 0;
        let solids: Vec<_> = obstacles
            .iter()
            .map(|o| {
                let height = if tall {
                    100.0 * length
                } else {
                    length * rng.random_range(0.1..1.5)
                };
                lifted(o, height, rng.random_range(0.1..=1.0))
            })
            .collect();
        let flat = flat_solver
            .solve(
                &hypersnake2d::Scene::new(obstacles.clone()),
                &anchor,
                &old,
                length,
                &hypersnake2d::Vector::x(),
            )
            .unwrap();
        if flat.status == LinkStepStatus::Infeasible {
            continue;
        }
        let (anchor3, old3) = (lift(&anchor), lift(&old));
        let solid = solid_solver
            .solve(
                &hypersnake3d::Scene::new(solids.clone()),
                &anchor3,
                &old3,
                length,
                &hypersnake3d::Vector::x(),
            )
            .unwrap();
        assert_ne!(
            solid.status,
            hypersnake3d::link_step::LinkStepStatus::Infeasible,
            "case {case}: 3D infeasible where the plane has a clear direction"
        );
        let x = solid.position;
        assert!(
            ((x - anchor3).norm() - length).abs() <= 1e-12 * length,
            "case {case}: length"
        );
        for (j, o) in solids.iter().enumerate() {
            assert!(
                o.gauge(&x) >= 1.0 - 1e-9,
                "case {case}: inside obstacle {j}"
            );
        }
        let excess = ((x - old3).norm() - (flat.position - old).norm()) / length;
        worst = worst.max(excess);
        if excess > 1e-6 {
            tally.worse_than_section += 1;
            println!("case {case}: 3D {excess:e} l worse than the 2D step (tall: {tall})");
        }
        if x.z.abs() > 1e-9 * length {
            tally.off_the_plane += 1;
        } else {
            assert!(
                excess >= -1e-6,
                "case {case}: 3D in the plane {:e} l better than the exact 2D step",
                -excess
            );
        }
        if brute_force && case < BRUTE_FORCE_CASES {
            let reference = hypersnake_tests::dim3::brute_force(&solids, &anchor3, &old3, length)
                .expect("the lifted 2D answer is clear");
            let miss = ((x - old3).norm() - reference) / length;
            if miss > 1e-6 {
                tally.worse_than_brute_force += 1;
                println!("case {case}: 3D {miss:e} l worse than the brute force (tall: {tall})");
            }
        }
    }
    println!("{CASES} cases: {tally:?}, worst excess over 2D {worst:e} l");
    tally
}

#[test]
fn planar_3d_link_steps_match_their_section_and_the_brute_force() {
    let tally = planar_against_section(
        31,
        hypersnake2d::LinkStepSettings::paper(),
        hypersnake3d::LinkStepSettings::paper(),
        true,
    );
    // The 3D search samples its directions: the allowance of the 3D brute-force test.
    assert!(
        tally.worse_than_section as f64 <= 0.005 * CASES as f64,
        "{tally:?}"
    );
    assert!(
        tally.worse_than_brute_force as f64 <= 0.005 * BRUTE_FORCE_CASES as f64,
        "{tally:?}"
    );
    // Both kinds of answer occur, or the test says little.
    assert!(tally.off_the_plane > 0 && tally.off_the_plane < CASES);
}

/// Whole-body clearance: a segment in the plane is as far from a lifted obstacle as from its
/// section (the obstacle is convex and symmetric about the plane, so its point nearest a point
/// of the plane lies in the plane), so the comparison with 2D holds for any body radius.
#[test]
fn planar_3d_whole_body_steps_match_their_section_in_nearly_every_case() {
    for (seed, radius) in [(32, 0.0), (33, 0.05)] {
        let tally = planar_against_section(
            seed,
            hypersnake2d::LinkStepSettings {
                body_radius: radius,
                ..Default::default()
            },
            hypersnake3d::LinkStepSettings {
                body_radius: radius,
                ..Default::default()
            },
            false,
        );
        assert!(
            tally.worse_than_section as f64 <= 0.005 * CASES as f64,
            "radius {radius}: {tally:?}"
        );
        assert!(tally.off_the_plane > 0 && tally.off_the_plane < CASES);
    }
}
