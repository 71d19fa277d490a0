//! Joint limits (a largest bend between consecutive links) against independent references: a
//! dense two-sided scan of the circle for the nearest direction that is clear *and* within the
//! limit, and the bend angles of every chain state measured from the joints.

use hypersnake2d::{
    link_step::{LinkStepSolver, LinkStepStatus},
    Chain, Error, LinkStepSettings, Point, Scene, Superquadric, Vector,
};
use hypersnake_tests::rng;
use hypersnake_tests::scan::{displacement, first_clear_angle};
use rand::Rng;

/// Nearest direction to `d` (a 1e-3 rad scan on both sides, bisected:
/// [`first_clear_angle`]) whose point is outside every obstacle and within `max_bend` of
/// `axis`; its displacement `|x - q|`.
fn reference(
    obstacles: &[Superquadric],
    anchor: &Point,
    old: &Point,
    length: f64,
    axis: &Vector,
    max_bend: f64,
) -> Option<f64> {
    let d = (old - anchor).normalize();
    let angle = first_clear_angle(1e-3, |t, side| {
        let (sin, cos) = (side * t).sin_cos();
        let u = Vector::new(cos * d.x - sin * d.y, sin * d.x + cos * d.y);
        let x = anchor + u * length;
        u.dot(axis) >= max_bend.cos() && obstacles.iter().all(|o| o.gauge(&x) >= 1.0)
    })?;
    Some(displacement(length, (old - anchor).norm(), angle))
}

#[test]
fn link_steps_with_a_limit_match_the_scan() {
    use hypersnake_tests::dim2::random_problem;
    let mut generator = rng(41);
    let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
    let (mut solved, mut at_limit, mut worst) = (0, 0, 0.0f64);
    for case in 0..400 {
        let (obstacles, anchor, old, length) = random_problem(&mut generator);
        let angle: f64 = generator.random_range(0.0..std::f64::consts::TAU);
        let axis = Vector::new(angle.cos(), angle.sin());
        let max_bend = generator.random_range(0.05..2.5);
        let scene = Scene::new(obstacles.clone());
        let outcome = solver
            .solve_with_bend_limit(&scene, &anchor, &old, length, &Vector::x(), &axis, max_bend)
            .unwrap();
        let expected = reference(&obstacles, &anchor, &old, length, &axis, max_bend);
        match (outcome.status, expected) {
            (LinkStepStatus::Infeasible, None) => {}
            (status, None) => panic!("case {case}: the scan found nothing, solver {status:?}"),
            (LinkStepStatus::Infeasible, Some(r)) => panic!("case {case}: infeasible, scan {r}"),
            (_, Some(expected)) => {
                let x = outcome.position;
                let u = (x - anchor) / length;
                assert!(
                    u.dot(&axis) >= max_bend.cos() - 1e-12,
                    "case {case}: beyond the limit"
                );
                for o in &obstacles {
                    assert!(o.gauge(&x) >= 1.0 - 1e-9, "case {case}: inside an obstacle");
                }
                let excess = ((x - old).norm() - expected) / length;
                assert!(
                    excess <= 1e-6,
                    "case {case}: {excess:e} l worse than the scan"
                );
                worst = worst.max(excess);
                solved += 1;
                at_limit += outcome.at_bend_limit as usize;
            }
        }
    }
    println!("joint limits: {solved} solved, {at_limit} on the limit, worst excess {worst:e} l");
    assert!(solved > 200 && at_limit > 20);
}

/// Every bend of every state, measured from the joints, stays within the limits, on a wiggling
/// head path through obstacles, in both clearance modes; link lengths hold.
#[test]
fn chains_keep_their_bends_within_the_limits() {
    let obstacles = vec![
        Superquadric::superellipse(Point::new(1.5, 0.8), 0.3, [0.4, 0.3], 0.5).unwrap(),
        Superquadric::superellipse(Point::new(3.0, -0.9), 0.0, [0.5, 0.4], 1.0).unwrap(),
    ];
    let scene = Scene::new(obstacles);
    for settings in [LinkStepSettings::paper(), LinkStepSettings::default()] {
        let limits: Vec<f64> = (0..19).map(|j| 0.15 + 0.01 * j as f64).collect();
        let mut chain = Chain::straight(Point::origin(), -Vector::x(), 2.0, 20)
            .unwrap()
            .with_settings(settings)
            .unwrap()
            .with_max_bend(&limits)
            .unwrap();
        let mut worst: f64 = f64::NEG_INFINITY;
        for k in 1..=400 {
            let s = 0.0125 * k as f64;
            let head = Point::new(s, 0.4 * (2.0 * s).sin());
            chain.step(&scene, &head).unwrap();
            let p = chain.positions();
            for j in 1..20 {
                let bend = (p[j - 1] - p[j]).angle(&(p[j] - p[j + 1]));
                worst = worst.max(bend - limits[j - 1]);
                assert!(
                    bend <= limits[j - 1] + 1e-9,
                    "step {k}, joint {j}: bend {bend}"
                );
            }
            for (j, pair) in p.windows(2).enumerate() {
                assert!(((pair[1] - pair[0]).norm() - 0.1).abs() < 1e-12, "link {j}");
            }
            for point in p {
                assert!(scene.clearance(point) >= -1e-9);
            }
        }
        println!(
            "{:?}: largest bend minus its limit {worst:e}",
            settings.clearance
        );
    }
}

#[test]
fn a_limit_that_the_obstacles_leave_no_room_for_is_reported_with_its_joint() {
    // Link 2's free direction bends 0.56 rad; the cone of 0.2 rad about link 1 is blocked.
    let p0 = Point::new(0.0, 1.0);
    let p1 = p0 + Vector::new(-1.0, -1.0).normalize();
    let axis = (p1 - p0).normalize();
    let disc = Superquadric::superellipse(p1 + axis, 0.0, [0.35, 0.35], 1.0).unwrap();
    let scene = Scene::new(vec![disc]);
    let points = vec![
        Point::origin(),
        Point::new(-1.0, 0.0),
        Point::new(-2.0, 0.0),
    ];
    let mut free = Chain::from_points(points.clone()).unwrap();
    free.step(&scene, &p0).unwrap();
    let mut limited = Chain::from_points(points)
        .unwrap()
        .with_max_bend(&[0.2])
        .unwrap();
    let before = limited.positions().to_vec();
    match limited.step(&scene, &p0) {
        Err(Error::BendLimitInfeasible {
            step: 1,
            joint: 1,
            link: 1,
            max_bend,
        }) => {
            assert!((max_bend - 0.2).abs() < 1e-12)
        }
        other => panic!("expected BendLimitInfeasible at step 1, joint 1: {other:?}"),
    }
    assert_eq!(limited.positions(), &before[..]);
    assert!(Chain::from_points(before.clone())
        .unwrap()
        .with_max_bend(&[4.0])
        .is_err());
    assert!(Chain::from_points(before)
        .unwrap()
        .with_max_bend(&[0.1, 0.2, 0.3])
        .is_err());
}

/// 3D: a helical head path past a superellipsoid; every bend within its limit, every joint
/// clear, link lengths exact.
#[test]
fn three_dimensional_chains_keep_their_bends_within_the_limit() {
    use hypersnake3d::{Chain, Point, Rotation, Scene, Superquadric, Vector};
    let block = Superquadric::superellipsoid(
        Point::new(1.0, 0.9, 0.0),
        Rotation::identity(),
        [0.5, 0.4, 0.6],
        [0.5, 0.8],
    )
    .unwrap();
    let scene = Scene::new(vec![block]);
    let mut chain = Chain::straight(Point::origin(), -Vector::x(), 2.0, 20)
        .unwrap()
        .with_max_bend(&[0.25])
        .unwrap();
    for k in 1..=300 {
        let s = 0.02 * k as f64;
        let head = Point::new(s, 0.5 * (1.5 * s).sin(), 0.5 * (1.5 * s).cos() - 0.5);
        chain.step(&scene, &head).unwrap();
        let p = chain.positions();
        for j in 1..20 {
            let bend = (p[j - 1] - p[j]).angle(&(p[j] - p[j + 1]));
            assert!(bend <= 0.25 + 1e-9, "step {k}, joint {j}: bend {bend}");
        }
        for point in p {
            assert!(scene.clearance(point) >= -1e-9);
        }
    }
}
