//! Infeasible and hostile scenes: a head path into an obstacle, a pocket smaller than a link,
//! overlapping (duplicated, nested, clustered) obstacles, the degenerate `q == a`, and links
//! longer than the whole scene. Each gives its documented error or behaviour; a failed run
//! keeps its completed steps (bit for bit those of a run over the path before the failure) and
//! leaves the chain at the last of them, ready to go on.

use hypersnake_tests::{dim2 as support2, dim3 as support3};

mod dim2 {
    use super::support2;
    use hypersnake2d::{
        link_step::{LinkStepSolver, LinkStepStatus},
        Chain, Error, LinkStepSettings, Point, Scene, Superquadric, Vector,
    };

    fn block(x: f64, y: f64, a1: f64, a2: f64, eps: f64) -> Superquadric {
        Superquadric::superellipse(Point::new(x, y), 0.0, [a1, a2], eps).unwrap()
    }

    fn disc(x: f64, y: f64, radius: f64) -> Superquadric {
        block(x, y, radius, radius, 1.0)
    }

    /// Asserts what every completed step promises: exact link lengths, every joint clear.
    fn assert_sound(scene: &Scene, lengths: &[f64], joints: &[Point]) {
        for (link, &length) in lengths.iter().enumerate() {
            let actual = (joints[link + 1] - joints[link]).norm();
            assert!(
                (actual - length).abs() <= 1e-12 * length,
                "link {link}: {actual} != {length}"
            );
        }
        for (joint, point) in joints.iter().enumerate().skip(1) {
            for (index, obstacle) in scene.obstacles().iter().enumerate() {
                let gauge = obstacle.gauge(point);
                assert!(
                    gauge >= 1.0 - 1e-9,
                    "joint {joint} inside obstacle {index}: {gauge}"
                );
            }
        }
    }

    /// A failed run's completed steps are those of a run over the path before the failure, bit
    /// for bit, and the chain was left at the last of them.
    fn assert_completed_kept(
        scene: &Scene,
        start: &Chain,
        path: &[Point],
        failed_at: usize,
        completed: &hypersnake2d::Trajectory,
        chain_after: &Chain,
    ) {
        assert_eq!(completed.steps(), failed_at - 1);
        let mut again = start.clone();
        let prefix = again.step_along(scene, &path[..failed_at - 1]).unwrap();
        assert_eq!(completed.positions(), prefix.positions());
        assert_eq!(completed.reports(), prefix.reports());
        assert_eq!(chain_after.positions(), again.positions());
        assert_eq!(chain_after.steps_taken(), failed_at - 1);
    }

    #[test]
    fn a_head_path_into_an_obstacle_stops_there_and_the_chain_can_go_on() {
        let scene = Scene::new(vec![disc(2.0, 0.0, 0.5), disc(0.8, 1.2, 0.4)]);
        let start = Chain::straight(Point::origin(), -Vector::x(), 2.0, 8).unwrap();
        let path: Vec<Point> = (1..=40).map(|k| Point::new(0.05 * k as f64, 0.0)).collect();
        let mut chain = start.clone();
        let failure = chain.step_along(&scene, &path).unwrap_err();
        // 1.5 is the disc's edge (gauge exactly 1, clear); 1.55, step 31, is the first inside.
        let Error::HeadInsideObstacle {
            step,
            obstacle,
            gauge,
        } = failure.error
        else {
            panic!("unexpected {}", failure.error);
        };
        assert_eq!((step, obstacle), (31, 0));
        assert!((gauge - 0.9).abs() < 1e-12, "{gauge}");
        assert_completed_kept(&scene, &start, &path, step, &failure.completed, &chain);
        // The chain goes on from where it stopped: round the obstacle instead.
        for k in 1..=10 {
            let head = path[step - 2] + Vector::new(0.0, -0.06 * k as f64);
            chain.step(&scene, &head).unwrap();
            assert_sound(&scene, start.lengths(), chain.positions());
        }
    }

    /// A closed room about (10, 10) of inner half-width 0.3 (diagonal 0.85) with walls a link
    /// thick: from within 0.2 of its middle, every direction of a link of length 1 is blocked.
    fn room() -> Scene {
        Scene::new(vec![
            block(10.8, 10.0, 0.5, 1.5, 0.1),
            block(9.2, 10.0, 0.5, 1.5, 0.1),
            block(10.0, 10.8, 1.5, 0.5, 0.1),
            block(10.0, 9.2, 1.5, 0.5, 0.1),
        ])
    }

    #[test]
    fn a_pocket_smaller_than_a_later_link_rolls_back_the_whole_step() {
        // The first link (0.2) fits in the room; the second (1.0) does not. The error names
        // link 1, and link 0, already solved for this step, is rolled back too.
        let scene = room();
        let splitting = Chain::from_points(vec![
            Point::new(0.0, 0.0),
            Point::new(-0.2, 0.0),
            Point::new(-1.2, 0.0),
        ])
        .unwrap();
        let mut path: Vec<Point> = (1..=5).map(|k| Point::new(0.1 * k as f64, 0.0)).collect();
        path.push(Point::new(10.0, 10.0));
        path.push(Point::new(0.6, 0.0));
        // The jump into the room crosses its wall: with sub-steps (the default) the tunnelling
        // guard splits the step before link 1 is tried, and the head's straight move is refused.
        let failure = splitting.clone().step_along(&scene, &path).unwrap_err();
        assert!(
            matches!(
                failure.error,
                Error::HeadMoveCrossesObstacle {
                    step: 6,
                    obstacle: 1,
                    ..
                }
            ),
            "{}",
            failure.error
        );
        assert_eq!(failure.completed.steps(), 5);
        // Made whole, the step reaches the room, where link 1 does not fit.
        let start = splitting.with_max_substeps(1).unwrap();
        let mut chain = start.clone();
        let failure = chain.step_along(&scene, &path).unwrap_err();
        match &failure.error {
            Error::InfeasibleLinkStep {
                step,
                link,
                obstacles,
            } => {
                assert_eq!((*step, *link), (6, 1));
                assert_eq!(obstacles, &vec![0, 1, 2, 3]);
            }
            other => panic!("unexpected {other}"),
        }
        assert_completed_kept(&scene, &start, &path, 6, &failure.completed, &chain);
        // The streaming step refuses the same move and then carries on along the path.
        let before = chain.positions().to_vec();
        assert!(matches!(
            chain.step(&scene, &path[5]),
            Err(Error::InfeasibleLinkStep {
                step: 6,
                link: 1,
                ..
            })
        ));
        assert_eq!(chain.positions(), &before[..]);
        chain.step(&scene, &path[6]).unwrap();
        assert_eq!(chain.steps_taken(), 6);
        assert_sound(&scene, start.lengths(), chain.positions());
    }

    #[test]
    fn overlapping_obstacles_are_cleared_together() {
        // Two discs overlapping so that the free point lies in their union, and the nearest
        // clear point of each alone lies inside the other: a wedge.
        let obstacles = vec![disc(0.0, -1.0, 0.5), disc(0.45, -0.8, 0.45)];
        let scene = Scene::new(obstacles.clone());
        let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
        let anchor = Point::origin();
        let old = Point::new(0.1, -1.3);
        let outcome = solver
            .solve(&scene, &anchor, &old, 1.0, &-Vector::y())
            .unwrap();
        assert_eq!(outcome.status, LinkStepStatus::Contact);
        let x = outcome.position;
        assert!(((x - anchor).norm() - 1.0).abs() < 1e-12);
        for obstacle in &obstacles {
            assert!(obstacle.gauge(&x) >= 1.0 - 1e-12);
        }
        let reference = support2::brute_force(&obstacles, &anchor, &old, 1.0).unwrap();
        assert!(
            (x - old).norm() <= reference + 1e-9,
            "{} vs brute force {reference}",
            (x - old).norm()
        );
        // Each disc alone would be cleared elsewhere, inside the other one.
        for (alone, other) in [(0, 1), (1, 0)] {
            let single = Scene::new(vec![obstacles[alone]]);
            let y = solver
                .solve(&single, &anchor, &old, 1.0, &-Vector::y())
                .unwrap()
                .position;
            assert!(obstacles[other].gauge(&y) < 1.0, "the wedge is not a wedge");
        }
    }

    #[test]
    fn duplicated_and_nested_obstacles_change_nothing() {
        let big = block(0.2, -1.0, 0.6, 0.5, 0.5);
        let inside = disc(0.2, -1.0, 0.2);
        let anchor = Point::new(0.0, 0.05);
        let old = Point::new(0.1, -1.2);
        let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
        let mut solve = |obstacles: Vec<Superquadric>| {
            solver
                .solve(&Scene::new(obstacles), &anchor, &old, 1.0, &-Vector::y())
                .unwrap()
        };
        let alone = solve(vec![big]);
        assert_eq!(alone.status, LinkStepStatus::Contact);
        let twice = solve(vec![big, big]);
        assert!((twice.position - alone.position).norm() <= 1e-12);
        assert_eq!(twice.contacts.indices(), &[0, 1]);
        let nested = solve(vec![inside, big]);
        assert!((nested.position - alone.position).norm() <= 1e-12);
        assert_eq!(nested.contacts.indices(), &[1]);
    }

    #[test]
    fn a_chain_slides_past_a_cluster_of_overlapping_obstacles() {
        // Thirty discs, each overlapping its neighbours, in a blob the body must skirt.
        let obstacles: Vec<Superquadric> = (0..30)
            .map(|k| {
                let t = k as f64 * 0.7;
                disc(
                    3.0 + 0.2 * t.cos() * (k % 3) as f64 / 2.0,
                    0.55 + 0.2 * t.sin() * (k % 4) as f64 / 3.0,
                    0.18,
                )
            })
            .collect();
        let scene = Scene::new(obstacles);
        let start = Chain::straight(Point::origin(), -Vector::x(), 3.0, 15).unwrap();
        // Right along y = 0, then up along x = 3.6: the body cuts the corner, across the blob.
        let path: Vec<Point> = (1..=140)
            .map(|k| {
                let s = 0.05 * k as f64;
                if s <= 3.6 {
                    Point::new(s, 0.0)
                } else {
                    Point::new(3.6, s - 3.6)
                }
            })
            .collect();
        assert!(path.iter().all(|p| scene.deepest_containing(p).is_none()));
        let mut chain = start.clone();
        let trajectory = chain.step_along(&scene, &path).unwrap();
        let mut contacts = 0;
        for step in 0..=trajectory.steps() {
            let joints: Vec<Point> = (0..=15).map(|j| trajectory.joint(step, j)).collect();
            assert_sound(&scene, start.lengths(), &joints);
        }
        for report in trajectory.reports() {
            contacts += report.links_in_contact;
        }
        println!("{contacts} link contacts");
        assert!(contacts > 20, "the body should touch the blob: {contacts}");
    }

    #[test]
    fn q_equal_to_a_keeps_the_previous_direction() {
        let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
        let anchor = Point::new(0.3, -0.2);
        let previous = Vector::new(3.0, 4.0); // any length: only its direction counts
        let outcome = solver
            .solve(&Scene::default(), &anchor, &anchor, 2.0, &previous)
            .unwrap();
        assert_eq!(outcome.status, LinkStepStatus::Free);
        assert!((outcome.position - (anchor + Vector::new(1.2, 1.6))).norm() < 1e-15);
        // Blocked that way, the follower slides to the clear direction nearest it.
        let wall = vec![disc(1.5, 1.4, 0.5)];
        let outcome = solver
            .solve(&Scene::new(wall.clone()), &anchor, &anchor, 2.0, &previous)
            .unwrap();
        assert_eq!(outcome.status, LinkStepStatus::Contact);
        let reference_old = anchor + previous.normalize() * 2.0;
        let reference = support2::brute_force(&wall, &anchor, &reference_old, 2.0).unwrap();
        assert!(((outcome.position - reference_old).norm() - reference).abs() < 1e-8);
        // No direction at all: a typed error naming it, not a NaN.
        for (bad, field) in [
            (Vector::zeros(), "previous_direction"),
            (Vector::new(f64::NAN, 0.0), "previous_direction"),
        ] {
            let error = solver
                .solve(&Scene::default(), &anchor, &anchor, 2.0, &bad)
                .unwrap_err();
            assert!(error.to_string().contains(field), "{error}");
        }
        // In a chain: the head steps back exactly onto joint 1, so link 0 keeps its direction
        // and joint 1 is pushed one link further back.
        let mut chain = Chain::straight(Point::origin(), -Vector::x(), 3.0, 3).unwrap();
        chain
            .step(&Scene::default(), &Point::new(-1.0, 0.0))
            .unwrap();
        assert_eq!(chain.positions()[1], Point::new(-2.0, 0.0));
        // Nearly degenerate (|q - a| = 1e-13 l): still finite, still a link apart.
        let mut chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 1).unwrap();
        chain
            .step(&Scene::default(), &Point::new(-1.0 + 1e-13, 0.0))
            .unwrap();
        let joint = chain.positions()[1];
        assert!(joint.x.is_finite() && joint.y.is_finite());
        assert!(((joint - chain.positions()[0]).norm() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn links_longer_than_the_whole_scene() {
        // Obstacles within [-2, 2]^2; links of 50. From any anchor the ball of reach holds
        // every obstacle, so the broad phase returns them all, yet the free point, 50 away, is
        // clear: the closed-form tractrix step.
        let obstacles = vec![
            disc(-1.0, 0.5, 0.6),
            block(1.0, -1.0, 0.8, 0.4, 0.3),
            disc(0.5, 1.5, 0.4),
        ];
        let scene = Scene::new(obstacles.clone());
        let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
        let anchor = Point::new(0.2, -0.3);
        let old = Point::new(-40.0, -30.0);
        let outcome = solver
            .solve(&scene, &anchor, &old, 50.0, &-Vector::x())
            .unwrap();
        assert_eq!(solver.nearby_obstacles(), &[0, 1, 2]);
        assert_eq!(outcome.status, LinkStepStatus::Free);
        let expected = anchor + (old - anchor).normalize() * 50.0;
        assert!((outcome.position - expected).norm() < 1e-12);
        // A chain of such links threads the scene with its head: every step sound.
        let start = Chain::straight(Point::new(-3.0, 0.0), -Vector::x(), 150.0, 3)
            .unwrap()
            .with_settings(LinkStepSettings::paper())
            .unwrap();
        let path: Vec<Point> = (1..=120)
            .map(|k| Point::new(-3.0 + 0.05 * k as f64, 0.6 * (0.1 * k as f64).sin()))
            .filter(|p| scene.deepest_containing(p).is_none())
            .collect();
        let mut chain = start.clone();
        let trajectory = chain.step_along(&scene, &path).unwrap();
        for step in 0..=trajectory.steps() {
            let joints: Vec<Point> = (0..=3).map(|j| trajectory.joint(step, j)).collect();
            assert_sound(&scene, start.lengths(), &joints);
        }
        // And a far obstacle 100 away on the free direction of a 100-long link: it slides
        // round it, as near the free point as the brute force finds.
        let far = vec![disc(100.0, 0.0, 3.0)];
        let outcome = solver
            .solve(
                &Scene::new(far.clone()),
                &Point::origin(),
                &Point::new(150.0, 1.0),
                100.0,
                &Vector::x(),
            )
            .unwrap();
        assert_eq!(outcome.status, LinkStepStatus::Contact);
        let reference =
            support2::brute_force(&far, &Point::origin(), &Point::new(150.0, 1.0), 100.0).unwrap();
        let found = (outcome.position - Point::new(150.0, 1.0)).norm();
        assert!((found - reference).abs() < 1e-6, "{found} vs {reference}");
    }
}

mod dim3 {
    use super::support3;
    use hypersnake3d::{
        link_step::{LinkStepSolver, LinkStepStatus},
        Chain, Error, LinkStepSettings, Point, Rotation, Scene, Superquadric, Vector,
    };

    /// A closed box room smaller than the link: every direction is blocked, in both modes; the
    /// step is reported infeasible (it once panicked in the 3D direction search).
    #[test]
    fn a_room_smaller_than_the_link_is_infeasible_not_a_panic() {
        let wall = |c: [f64; 3], a: [f64; 3]| {
            Superquadric::superellipsoid(Point::from(c), Rotation::identity(), a, [0.1, 0.1])
                .unwrap()
        };
        let room = Scene::new(vec![
            wall([1.5, 0.0, 0.0], [1.0, 3.0, 3.0]),
            wall([-1.5, 0.0, 0.0], [1.0, 3.0, 3.0]),
            wall([0.0, 1.5, 0.0], [3.0, 1.0, 3.0]),
            wall([0.0, -1.5, 0.0], [3.0, 1.0, 3.0]),
            wall([0.0, 0.0, 1.5], [3.0, 3.0, 1.0]),
            wall([0.0, 0.0, -1.5], [3.0, 3.0, 1.0]),
        ]);
        for settings in [LinkStepSettings::paper(), LinkStepSettings::default()] {
            let mut solver = LinkStepSolver::new(settings).unwrap();
            let outcome = solver
                .solve(
                    &room,
                    &Point::origin(),
                    &Point::new(-1.0, 0.0, 0.0),
                    1.0,
                    &-Vector::x(),
                )
                .unwrap();
            assert_eq!(outcome.status, LinkStepStatus::Infeasible);
            let points = vec![Point::origin(), Point::new(-1.0, 0.0, 0.0)];
            let mut chain = Chain::from_points(points)
                .unwrap()
                .with_settings(settings)
                .unwrap();
            let before = chain.positions().to_vec();
            let error = chain.step(&room, &Point::new(0.01, 0.0, 0.0)).unwrap_err();
            assert!(
                matches!(
                    error,
                    Error::InfeasibleLinkStep {
                        step: 1,
                        link: 0,
                        ..
                    }
                ),
                "{error}"
            );
            assert_eq!(chain.positions(), &before[..]);
        }
    }

    fn ball(x: f64, y: f64, z: f64, radius: f64) -> Superquadric {
        Superquadric::superellipsoid(
            Point::new(x, y, z),
            Rotation::identity(),
            [radius; 3],
            [1.0, 1.0],
        )
        .unwrap()
    }

    fn assert_sound(scene: &Scene, lengths: &[f64], joints: &[Point]) {
        for (link, &length) in lengths.iter().enumerate() {
            let actual = (joints[link + 1] - joints[link]).norm();
            assert!((actual - length).abs() <= 1e-12 * length, "link {link}");
        }
        for (joint, point) in joints.iter().enumerate().skip(1) {
            let clearance = scene.clearance(point);
            assert!(clearance >= -1e-9, "joint {joint}: clearance {clearance}");
        }
    }

    #[test]
    fn a_head_path_into_an_obstacle_stops_there_and_the_chain_can_go_on() {
        let scene = Scene::new(vec![ball(0.0, 0.0, 3.0, 0.5), ball(0.8, 0.0, 1.0, 0.3)]);
        let start = Chain::straight(Point::origin(), -Vector::z(), 2.0, 8).unwrap();
        let path: Vec<Point> = (1..=60)
            .map(|k| Point::new(0.0, 0.0, 0.05 * k as f64))
            .collect();
        let mut chain = start.clone();
        let failure = chain.step_along(&scene, &path).unwrap_err();
        assert!(
            matches!(
                failure.error,
                Error::HeadInsideObstacle {
                    step: 51,
                    obstacle: 0,
                    ..
                }
            ),
            "{}",
            failure.error
        );
        assert_eq!(failure.completed.steps(), 50);
        let mut again = start.clone();
        let prefix = again.step_along(&scene, &path[..50]).unwrap();
        assert_eq!(failure.completed.positions(), prefix.positions());
        assert_eq!(chain.positions(), again.positions());
        for k in 1..=10 {
            let head = path[49] + Vector::new(0.05 * k as f64, 0.0, 0.0);
            chain.step(&scene, &head).unwrap();
            assert_sound(&scene, start.lengths(), chain.positions());
        }
    }

    #[test]
    fn overlapping_obstacles_are_cleared_together() {
        let obstacles = vec![
            ball(0.0, 0.0, -1.0, 0.5),
            ball(0.4, 0.1, -0.8, 0.45),
            ball(-0.3, 0.3, -0.9, 0.4),
        ];
        let scene = Scene::new(obstacles.clone());
        let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
        let old = Point::new(0.05, 0.02, -1.3);
        let outcome = solver
            .solve(&scene, &Point::origin(), &old, 1.0, &-Vector::z())
            .unwrap();
        assert_eq!(outcome.status, LinkStepStatus::Contact);
        let x = outcome.position;
        assert!((x.coords.norm() - 1.0).abs() < 1e-12);
        assert!(scene.clearance(&x) >= -1e-12);
        let reference = support3::brute_force(&obstacles, &Point::origin(), &old, 1.0).unwrap();
        assert!(
            (x - old).norm() <= reference + 1e-6,
            "{} vs brute force {reference}",
            (x - old).norm()
        );
        // Duplicating every obstacle changes nothing but the contact count.
        let doubled: Vec<Superquadric> =
            obstacles.iter().chain(obstacles.iter()).copied().collect();
        let twice = solver
            .solve(
                &Scene::new(doubled),
                &Point::origin(),
                &old,
                1.0,
                &-Vector::z(),
            )
            .unwrap();
        assert!((twice.position - x).norm() <= 1e-9);
        assert_eq!(twice.contacts.len(), 2 * outcome.contacts.len());
    }

    #[test]
    fn q_equal_to_a_keeps_the_previous_direction() {
        let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
        let anchor = Point::new(0.3, -0.2, 0.1);
        let previous = Vector::new(0.0, 3.0, 4.0);
        let outcome = solver
            .solve(&Scene::default(), &anchor, &anchor, 2.0, &previous)
            .unwrap();
        assert_eq!(outcome.status, LinkStepStatus::Free);
        assert!((outcome.position - (anchor + Vector::new(0.0, 1.2, 1.6))).norm() < 1e-15);
        let mut chain = Chain::straight(Point::origin(), -Vector::z(), 3.0, 3).unwrap();
        chain
            .step(&Scene::default(), &Point::new(0.0, 0.0, -1.0))
            .unwrap();
        assert_eq!(chain.positions()[1], Point::new(0.0, 0.0, -2.0));
    }

    #[test]
    fn links_longer_than_the_whole_scene() {
        let scene = Scene::new(vec![ball(-1.0, 0.5, 0.0, 0.6), ball(1.0, -1.0, 0.5, 0.5)]);
        let start = Chain::straight(Point::new(-3.0, 0.0, 0.0), -Vector::x(), 150.0, 3)
            .unwrap()
            .with_settings(LinkStepSettings::paper())
            .unwrap();
        let path: Vec<Point> = (1..=120)
            .map(|k| {
                let s = 0.05 * k as f64;
                Point::new(-3.0 + s, 0.6 * (2.0 * s).sin(), 0.4 * s.cos())
            })
            .filter(|p| scene.deepest_containing(p).is_none())
            .collect();
        let mut chain = start.clone();
        let trajectory = chain.step_along(&scene, &path).unwrap();
        for step in 0..=trajectory.steps() {
            let joints: Vec<Point> = (0..=3).map(|j| trajectory.joint(step, j)).collect();
            assert_sound(&scene, start.lengths(), &joints);
        }
        assert!(trajectory.reports().iter().all(|r| r.links_in_contact == 0));
    }
}
