//! The fixed-base arm against independent references: reachable targets in free space are
//! reached with exact link lengths and the base in place, a target beyond the total length is
//! reported out of reach with the stretched arm's error, a two-link arm's elbow is one of the
//! two analytic inverse-kinematics solutions (the intersection of two circles), and with an
//! obstacle every joint stays outside after every pass (gauges evaluated here).

use hypersnake_tests::rng;
use rand::Rng;

mod dim2 {
    use super::*;
    use hypersnake2d::{
        kinematics::{FixedBaseChain, ReachSettings, ReachStatus},
        Chain, Error, LinkStepSettings, Point, Scene, Superquadric, Vector,
    };
    use std::f64::consts::PI;

    fn arm(links: usize, length: f64) -> FixedBaseChain {
        // Base at the origin, head straight up.
        let chain = Chain::straight(Point::new(0.0, length), -Vector::y(), length, links).unwrap();
        FixedBaseChain::new(&chain).unwrap()
    }

    fn check_body(arm: &FixedBaseChain) {
        assert_eq!(*arm.positions().last().unwrap(), *arm.base());
        for (link, pair) in arm.positions().windows(2).enumerate() {
            let error = ((pair[1] - pair[0]).norm() - arm.lengths()[link]).abs();
            assert!(error < 1e-12, "link {link}: length error {error}");
        }
    }

    #[test]
    fn reachable_targets_in_free_space_are_reached() {
        let mut rng = rng(21);
        let mut arm = arm(8, 4.0);
        let scene = Scene::default();
        let mut passes = Vec::new();
        for _ in 0..100 {
            let radius = 4.0 * rng.random_range(0.05f64..0.95).sqrt();
            let angle: f64 = rng.random_range(-PI..PI);
            let target = Point::new(radius * angle.cos(), radius * angle.sin());
            let report = arm.reach(&scene, &target).unwrap();
            assert_eq!(
                report.status,
                ReachStatus::Reached,
                "{report:?} for {target}"
            );
            let error = (arm.positions()[0] - target).norm();
            assert!(error <= 1e-9 && (error - report.head_error).abs() < 1e-15);
            check_body(&arm);
            passes.push(report.passes);
        }
        passes.sort();
        println!(
            "free 2D, 8 links: passes per target median {} max {}",
            passes[50], passes[99]
        );
    }

    #[test]
    fn a_target_beyond_the_total_length_is_reported_out_of_reach() {
        let mut arm = arm(5, 2.5);
        let target = Point::new(3.0, 2.0);
        let report = arm.reach(&Scene::default(), &target).unwrap();
        assert_eq!(report.status, ReachStatus::OutOfReach);
        // In free space the best pose is the arm stretched straight at the target.
        let expected = target.coords.norm() - 2.5;
        assert!((report.head_error - expected).abs() < 1e-6, "{report:?}");
        let towards = target.coords.normalize();
        for p in arm.positions() {
            assert!((p.coords - towards * p.coords.dot(&towards)).norm() < 1e-6);
        }
        check_body(&arm);
    }

    #[test]
    fn two_link_arm_matches_analytic_inverse_kinematics() {
        let mut rng = rng(22);
        let (l1, l2) = (1.3, 0.9);
        // Head, elbow, base at the origin.
        let chain = Chain::from_points(vec![
            Point::new(0.0, l1 + l2),
            Point::new(0.0, l2),
            Point::origin(),
        ])
        .unwrap();
        let mut arm = FixedBaseChain::new(&chain)
            .unwrap()
            .with_reach_settings(ReachSettings {
                tolerance: 1e-11,
                max_passes: 100_000,
            })
            .unwrap();
        for _ in 0..50 {
            let radius = rng.random_range((l1 - l2) + 0.05..(l1 + l2) - 0.05);
            let angle: f64 = rng.random_range(-PI..PI);
            let t = Point::new(radius * angle.cos(), radius * angle.sin());
            let report = arm.reach(&Scene::default(), &t).unwrap();
            assert_eq!(report.status, ReachStatus::Reached, "{report:?}");
            // Elbow: on the circle of radius l2 round the base and l1 round the target.
            let d = t.coords.norm();
            let along = (d * d + l2 * l2 - l1 * l1) / (2.0 * d);
            let across = (l2 * l2 - along * along).sqrt();
            let u = t.coords / d;
            let n = Vector::new(-u.y, u.x);
            let elbow = arm.positions()[1];
            let error = [u * along + n * across, u * along - n * across]
                .iter()
                .map(|e| (elbow.coords - e).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(error < 1e-9, "elbow off the analytic solutions by {error}");
        }
    }

    #[test]
    fn joints_stay_outside_an_obstacle_after_every_pass() {
        // A rounded block between the arm and targets on its far side.
        let block = Superquadric::superellipse(Point::new(1.5, 1.5), 0.3, [0.5, 0.8], 0.4).unwrap();
        let scene = Scene::new(vec![block]);
        let mut arm = arm(10, 5.0);
        let mut closest = f64::INFINITY;
        for (target, reachable) in [
            (Point::new(2.5, 2.5), true),
            (Point::new(1.5, 2.8), true),
            // Passes from the pose left by the last target stall against the block here (a
            // local minimum of FABRIK with obstacles): reported, not reached.
            (Point::new(2.6, 0.5), false),
            (Point::new(-1.0, 3.0), true),
        ] {
            let mut errors = Vec::new();
            for _ in 0..300 {
                errors.push(arm.pass(&scene, &target).unwrap());
                for (joint, p) in arm.positions().iter().enumerate() {
                    let g = scene.obstacles()[0].gauge(p);
                    assert!(g >= 1.0 - 1e-9, "joint {joint} inside: gauge {g}");
                    closest = closest.min(g);
                }
                check_body(&arm);
            }
            let report = arm.reach(&scene, &target).unwrap();
            println!(
                "target {target}: head error after 1 pass {:e}, 300 passes {:e}; reach: {report:?}",
                errors[0], errors[299]
            );
            let expected = if reachable {
                ReachStatus::Reached
            } else {
                ReachStatus::NotConverged
            };
            assert_eq!(report.status, expected, "{report:?}");
            assert_eq!(report.head_error <= 1e-9, reachable);
        }
        // The block was in the way: some joint touched it.
        assert!(closest < 1.0 + 1e-6, "closest gauge {closest}");
    }

    #[test]
    fn joint_limits_hold_after_every_pass() {
        // Bends measured here between consecutive links, after every pass.
        let limit = 0.35;
        let chain = Chain::straight(Point::new(0.0, 4.0), -Vector::y(), 4.0, 8)
            .unwrap()
            .with_max_bend(&[limit])
            .unwrap();
        let mut arm = FixedBaseChain::new(&chain).unwrap();
        let mut worst = 0.0f64;
        for target in [
            Point::new(1.0, 3.5),
            Point::new(2.5, 2.5),
            Point::new(-2.0, 3.0),
        ] {
            for _ in 0..100 {
                arm.pass(&Scene::default(), &target).unwrap();
                let p = arm.positions();
                for j in 1..p.len() - 1 {
                    worst = worst.max((p[j] - p[j - 1]).angle(&(p[j + 1] - p[j])));
                }
                check_body(&arm);
            }
            let report = arm.reach(&Scene::default(), &target).unwrap();
            assert_eq!(
                report.status == ReachStatus::Reached,
                report.head_error <= 1e-9
            );
        }
        println!("largest bend with limit {limit}: {worst}");
        assert!(worst <= limit + 1e-9, "bend {worst}");
        assert!(worst > limit - 1e-3, "the limit was never active ({worst})");
    }

    #[test]
    fn a_blocked_target_is_reported_not_reached() {
        // The target is 2.3 from the base of an arm 3 long, behind a wall thicker than a link
        // (so no link can straddle it) and too wide to reach round: the passes stall on the
        // near side and the report says so.
        let wall = Superquadric::superellipse(Point::new(0.0, 1.4), 0.0, [4.0, 0.6], 0.1).unwrap();
        let scene = Scene::new(vec![wall]);
        let chain = Chain::straight(Point::new(3.0, 0.0), -Vector::x(), 3.0, 6).unwrap();
        let mut arm = FixedBaseChain::new(&chain).unwrap();
        let base = *arm.base();
        let report = arm.reach(&scene, &Point::new(0.0, 2.3)).unwrap();
        println!("blocked target: {report:?}");
        assert_eq!(report.status, ReachStatus::NotConverged);
        assert!(report.head_error > 0.5);
        assert_eq!(*arm.positions().last().unwrap(), base);
    }

    #[test]
    fn bad_targets_are_typed_errors_and_leave_the_arm_alone() {
        let block = Superquadric::superellipse(Point::new(1.5, 1.5), 0.0, [0.5, 0.5], 1.0).unwrap();
        let scene = Scene::new(vec![block]);
        let mut arm = arm(4, 2.0);
        let before = arm.positions().to_vec();
        assert!(matches!(
            arm.reach(&scene, &Point::new(1.5, 1.5)),
            Err(Error::HeadInsideObstacle {
                step: 1,
                obstacle: 0,
                ..
            })
        ));
        assert!(matches!(
            arm.reach(&scene, &Point::new(f64::NAN, 0.0)),
            Err(Error::NonFinite {
                field: "target",
                ..
            })
        ));
        assert_eq!(arm.positions(), before.as_slice());
        // With a body radius, a target nearer an obstacle than the radius is refused too.
        let thick = LinkStepSettings {
            body_radius: 0.1,
            ..LinkStepSettings::default()
        };
        let chain = Chain::straight(Point::new(0.0, 2.0), -Vector::y(), 2.0, 4).unwrap();
        let mut arm = FixedBaseChain::new(&chain.with_settings(thick).unwrap()).unwrap();
        assert!(matches!(
            arm.reach(&scene, &Point::new(1.5, 2.05)),
            Err(Error::HeadTooClose {
                step: 1,
                obstacle: 0,
                ..
            })
        ));
        assert!(arm.reach(&scene, &Point::new(1.5, 2.2)).is_ok());
        assert!(ReachSettings {
            tolerance: 0.0,
            ..ReachSettings::default()
        }
        .validate()
        .is_err());
    }
}

mod dim3 {
    use super::*;
    use hypersnake3d::{
        kinematics::{FixedBaseChain, ReachStatus},
        Chain, Point, Rotation, Scene, Superquadric, Vector,
    };

    #[test]
    fn reachable_targets_are_reached_and_far_ones_reported() {
        let mut rng = rng(23);
        let chain = Chain::straight(Point::new(0.0, 0.0, 3.0), -Vector::z(), 3.0, 6).unwrap();
        let mut arm = FixedBaseChain::new(&chain).unwrap();
        for _ in 0..50 {
            let direction: Vector = hypersnake_tests::random::random_unit(&mut rng);
            let target = Point::from(direction * rng.random_range(0.3..2.8));
            let report = arm.reach(&Scene::default(), &target).unwrap();
            assert_eq!(report.status, ReachStatus::Reached, "{report:?}");
            assert!((arm.positions()[0] - target).norm() <= 1e-9);
            assert_eq!(arm.positions()[6], Point::origin());
            for (link, pair) in arm.positions().windows(2).enumerate() {
                assert!(((pair[1] - pair[0]).norm() - arm.lengths()[link]).abs() < 1e-12);
            }
        }
        let far = arm
            .reach(&Scene::default(), &Point::new(2.0, 2.0, 2.0))
            .unwrap();
        assert_eq!(far.status, ReachStatus::OutOfReach);
        assert!((far.head_error - (12f64.sqrt() - 3.0)).abs() < 1e-6);
    }

    #[test]
    fn joints_stay_outside_an_obstacle_after_every_pass() {
        let ball = Superquadric::superellipsoid(
            Point::new(0.8, 0.2, 1.5),
            Rotation::identity(),
            [0.4, 0.5, 0.4],
            [0.5, 0.5],
        )
        .unwrap();
        let scene = Scene::new(vec![ball]);
        let chain = Chain::straight(Point::new(0.0, 0.0, 3.0), -Vector::z(), 3.0, 8).unwrap();
        let mut closest = f64::INFINITY;
        for (target, reachable) in [
            // Passes creep round the ball here without getting there in the budget.
            (Point::new(1.6, 0.3, 1.5), false),
            (Point::new(1.2, 0.9, 2.0), true),
            (Point::new(0.5, 0.3, 0.9), true),
            (Point::new(1.4, -0.4, 1.8), true),
        ] {
            let mut arm = FixedBaseChain::new(&chain).unwrap();
            for _ in 0..200 {
                arm.pass(&scene, &target).unwrap();
                for p in arm.positions() {
                    let g = scene.obstacles()[0].gauge(p);
                    assert!(g >= 1.0 - 1e-9, "joint inside: gauge {g}");
                    closest = closest.min(g);
                }
            }
            let report = arm.reach(&scene, &target).unwrap();
            println!("3D {target}: {report:?}");
            assert_eq!(
                report.status == ReachStatus::Reached,
                reachable,
                "{report:?}"
            );
            assert_eq!(report.head_error <= 1e-9, reachable);
        }
        // The ball was in the way: some joint touched it.
        assert!(closest < 1.0 + 1e-6, "closest gauge {closest}");
    }
}
