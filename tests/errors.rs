//! Every error variant, provoked, with its message and context checked.

use hypersnake2d::{
    link_step::LinkStepSolver, Chain, Error, LinkStepSettings, Point, Scene, Superquadric, Vector,
};

fn disc(x: f64, y: f64, radius: f64) -> Superquadric {
    Superquadric::superellipse(Point::new(x, y), 0.0, [radius, radius], 1.0).unwrap()
}

#[test]
fn invalid_obstacle_names_the_field() {
    let err = Superquadric::superellipse(Point::origin(), 0.0, [1.0, -2.0], 0.5).unwrap_err();
    assert!(
        matches!(err, Error::InvalidObstacle { field: "semi_axes", value, .. } if value == -2.0)
    );
    assert!(
        err.to_string().contains("semi_axes") && err.to_string().contains("-2"),
        "{err}"
    );
    let err = Superquadric::superellipse(Point::origin(), f64::NAN, [1.0, 1.0], 0.5).unwrap_err();
    assert!(
        matches!(err, Error::InvalidObstacle { field: "angle", .. }),
        "{err}"
    );
    let err = hypersnake3d::Superquadric::superellipsoid(
        hypersnake3d::Point::origin(),
        hypersnake3d::Rotation::identity(),
        [1.0, 1.0, 1.0],
        [0.5, 0.0],
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("exponents") && err.to_string().contains("(0, 1]"),
        "{err}"
    );
}

#[test]
fn invalid_link_length_names_the_link() {
    let points = vec![
        Point::new(0.0, 0.0),
        Point::new(1.0, 0.0),
        Point::new(1.0, 0.0),
    ];
    let err = Chain::from_points(points).unwrap_err();
    assert_eq!(
        err,
        Error::InvalidLinkLength {
            link: 1,
            value: 0.0
        }
    );
    assert!(err.to_string().starts_with("link 1:"), "{err}");
    let err = Chain::straight(Point::origin(), Vector::x(), -1.0, 3).unwrap_err();
    assert!(matches!(err, Error::InvalidLinkLength { .. }));
}

#[test]
fn non_finite_input_names_the_argument_and_index() {
    let err = Chain::from_points(vec![Point::origin(), Point::new(f64::NAN, 0.0)]).unwrap_err();
    assert!(
        matches!(
            err,
            Error::NonFinite {
                field: "chain points",
                index: 1,
                ..
            }
        ),
        "{err}"
    );
    let mut chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 2).unwrap();
    let path = [Point::new(0.1, 0.0), Point::new(f64::INFINITY, 0.0)];
    let failure = chain.step_along(&Scene::default(), &path).unwrap_err();
    // One numbering: the path point by its index (path[1]), the step from 1 (step 2).
    assert!(matches!(
        failure.error,
        Error::NonFinite {
            field: "head path",
            index: 1,
            ..
        }
    ));
    assert_eq!(failure.completed.steps(), 1);
    assert!(failure.to_string().contains("head path[1]"), "{failure}");
}

#[test]
fn a_run_numbers_its_steps_from_its_first_head_position() {
    // A chain that has stepped before: the run's errors still count from path[0] = step 1.
    let scene = Scene::new(vec![disc(3.0, 0.0, 0.5)]);
    let mut chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 4).unwrap();
    chain.step(&scene, &Point::new(0.0, 0.0)).unwrap();
    let path: Vec<Point> = (1..=100)
        .map(|k| Point::new(0.05 * k as f64, 0.0))
        .collect();
    let failure = chain.step_along(&scene, &path).unwrap_err();
    let index = path
        .iter()
        .position(|p| scene.deepest_containing(p).is_some())
        .unwrap();
    assert_eq!(failure.error.step(), Some(index + 1));
    assert_eq!(failure.completed.steps(), index);
    let message = failure.to_string();
    assert!(
        message.contains(&format!("step {}", index + 1))
            && message.contains(&format!("path[{index}]")),
        "{message}"
    );
}

#[test]
fn a_trajectory_too_large_to_allocate_is_an_error_naming_its_size() {
    // 10^7 links and 10,000 steps: 1.6e12 bytes of positions. Checked before allocating.
    let mut chain = Chain::straight(Point::origin(), -Vector::x(), 1e5, 10_000_000).unwrap();
    let path: Vec<Point> = (1..=10_000)
        .map(|k| Point::new(0.1 * k as f64, 0.0))
        .collect();
    let failure = chain.step_along(&Scene::default(), &path).unwrap_err();
    match &failure.error {
        Error::TooLarge { field, bytes, .. } => {
            assert_eq!(*field, "head path");
            // Positions (1.6e12 bytes) and the per-step reports and contact counts (1e11).
            assert!(*bytes > 1.6e12 && *bytes < 1.8e12, "{bytes}");
        }
        other => panic!("expected TooLarge, got {other}"),
    }
    assert!(
        failure.to_string().contains("e12 bytes"),
        "{}",
        failure.error
    );
    assert_eq!(failure.completed.steps(), 0);
    assert_eq!(failure.completed.positions().len(), 2 * 10_000_001);
    // Sizes whose product overflows are the same error.
    let err = hypersnake2d::Trajectory::starting_from(&chain, usize::MAX - 1, "head path");
    assert!(matches!(err, Err(Error::TooLarge { .. })));
}

#[test]
fn a_head_jumping_across_a_thin_wall_is_named_with_its_step_and_jump() {
    // Both head positions are clear; the straight move between them crosses the wall.
    let wall = Superquadric::superellipse(Point::new(0.5, 0.0), 0.0, [0.02, 2.0], 0.2).unwrap();
    let scene = Scene::new(vec![wall]);
    for settings in [LinkStepSettings::default(), LinkStepSettings::paper()] {
        let mut chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 10)
            .unwrap()
            .with_settings(settings)
            .unwrap();
        let path = [
            Point::new(0.3, 0.0),
            Point::new(0.7, 0.0),
            Point::new(0.8, 0.0),
        ];
        let failure = chain.step_along(&scene, &path).unwrap_err();
        match failure.error {
            Error::HeadMoveCrossesObstacle {
                step,
                obstacle,
                jump,
            } => {
                assert_eq!((step, obstacle), (2, 0));
                assert!((jump - 0.4).abs() < 1e-12, "{jump}");
            }
            ref other => panic!("expected HeadMoveCrossesObstacle, got {other}"),
        }
        assert_eq!(failure.completed.steps(), 1);
        assert!(failure.to_string().contains("path[1]"), "{failure}");
    }
}

#[test]
fn an_interrupted_run_keeps_its_completed_steps_bit_for_bit() {
    let scene = Scene::new(vec![disc(1.0, 0.9, 0.4)]);
    let path: Vec<Point> = (1..=200)
        .map(|k| Point::new(0.01 * k as f64, 0.002 * k as f64))
        .collect();
    let fresh = || Chain::straight(Point::origin(), -Vector::x(), 2.0, 100).unwrap();
    let mut work = 0;
    let mut chain = fresh();
    let failure = chain
        .step_along_interruptible(&scene, &path, &mut |done| {
            work += done;
            work > 5_000
        })
        .unwrap_err();
    let steps = failure.completed.steps();
    assert!(matches!(failure.error, Error::Interrupted { step } if step == steps + 1));
    assert!(steps > 10 && steps < 100, "{steps}");
    // The chain is left at the last completed step: it goes on exactly as an unbroken run.
    let run = |chain: &mut Chain, path: &[Point]| match chain.step_along(&scene, path) {
        Ok(trajectory) => trajectory,
        Err(failure) => panic!("{}", failure.error),
    };
    let rest = run(&mut chain, &path[steps..]);
    let whole = run(&mut fresh(), &path);
    let row = 101 * 2;
    assert_eq!(
        failure.completed.positions(),
        &whole.positions()[..(steps + 1) * row]
    );
    assert_eq!(rest.positions(), &whole.positions()[steps * row..]);
}

#[test]
fn a_far_reach_target_is_named_as_the_target() {
    let chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 4).unwrap();
    let mut arm = hypersnake2d::kinematics::FixedBaseChain::new(&chain).unwrap();
    let err = arm
        .reach(&Scene::default(), &Point::new(1e200, 0.0))
        .unwrap_err();
    assert!(
        matches!(err, Error::TargetOutOfScale { step: 1, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("target"), "{err}");
}

#[test]
fn straight_chains_far_from_the_origin_or_with_extreme_directions_are_valid() {
    for (head, direction) in [
        (Point::new(1e7, 1e7), -Vector::x()),
        (Point::new(-3e9, 1e7), Vector::new(0.3, -1.0)),
        (Point::origin(), Vector::new(1e-160, 0.0)),
        (Point::origin(), Vector::new(5e-324, 0.0)),
        (Point::origin(), Vector::new(1e200, -1e200)),
    ] {
        let chain = Chain::straight(head, direction, 0.15 * 4.0, 4).unwrap();
        assert_eq!(chain.lengths(), &[0.15; 4]);
    }
    let err = Chain::straight(Point::origin(), Vector::zeros(), 1.0, 4).unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidSize {
            field: "direction",
            ..
        }
    ));
}

#[test]
fn degenerate_convex_hulls_are_errors_naming_the_points() {
    use hypersnake2d::Obstacle;
    let far = 1e17;
    for points in [
        vec![Point::origin(); 3],
        vec![
            Point::origin(),
            Point::new(1e-300, 0.0),
            Point::new(0.0, 1e-300),
        ],
        vec![
            Point::new(far, far),
            Point::new(far + 1.0, far),
            Point::new(far, far + 1.0),
        ],
        vec![Point::origin(), Point::new(1.0, 1.0), Point::new(2.0, 2.0)],
    ] {
        let err = Obstacle::convex_polytope(&points).unwrap_err();
        assert!(
            matches!(
                err,
                Error::InvalidObstacle {
                    field: "points",
                    ..
                }
            ),
            "{points:?}: {err}"
        );
    }
    // Far from the origin but spread enough, it is a triangle.
    let triangle = [
        Point::new(1e7, 1e7),
        Point::new(1e7 + 1.0, 1e7),
        Point::new(1e7, 1e7 + 1.0),
    ];
    let hull = Obstacle::convex_polytope(&triangle).unwrap();
    assert!(hull.contains(&Point::new(1e7 + 0.25, 1e7 + 0.25)));
}

#[test]
fn invalid_sizes_are_named() {
    let err = Chain::straight(Point::origin(), Vector::x(), 1.0, 0).unwrap_err();
    assert!(matches!(err, Error::InvalidSize { field: "links", .. }));
    let err = Chain::from_points(vec![Point::origin()]).unwrap_err();
    assert!(err.to_string().contains("at least 2 points"), "{err}");
    let mut chain = Chain::straight(Point::origin(), Vector::x(), 1.0, 1).unwrap();
    let failure = chain.step_along(&Scene::default(), &[]).unwrap_err();
    assert!(matches!(
        failure.error,
        Error::InvalidSize {
            field: "head path",
            ..
        }
    ));
    assert_eq!(failure.completed.steps(), 0);
    assert_eq!(failure.completed.positions().len(), 4);
}

#[test]
fn invalid_settings_are_rejected_at_construction() {
    let settings = LinkStepSettings {
        max_iterations: 0,
        ..LinkStepSettings::default()
    };
    let err = LinkStepSolver::new(settings).unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidSetting {
            field: "max_iterations",
            ..
        }
    ));
    assert!(err.to_string().contains("at least 1"), "{err}");
    let chain = Chain::straight(Point::origin(), Vector::x(), 1.0, 1).unwrap();
    let settings = LinkStepSettings {
        angle_tolerance: f64::NAN,
        ..LinkStepSettings::default()
    };
    assert!(matches!(
        chain.with_settings(settings),
        Err(Error::InvalidSetting {
            field: "angle_tolerance",
            ..
        })
    ));
}

#[test]
fn initial_joint_inside_an_obstacle_is_named() {
    let scene = Scene::new(vec![disc(-0.5, 0.0, 0.2)]);
    let mut chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 4).unwrap();
    let failure = chain
        .step_along(&scene, &[Point::new(0.1, 0.0)])
        .unwrap_err();
    assert!(
        matches!(
            failure.error,
            Error::JointInsideObstacle {
                joint: 2,
                obstacle: 0,
                ..
            }
        ),
        "{}",
        failure.error
    );
}

#[test]
fn head_inside_an_obstacle_stops_with_the_completed_steps() {
    let scene = Scene::new(vec![disc(3.0, 5.0, 1.0), disc(1.0, 0.0, 0.25)]);
    let mut chain = Chain::straight(Point::origin(), -Vector::x(), 1.0, 4).unwrap();
    let path: Vec<Point> = (1..=20).map(|k| Point::new(0.1 * k as f64, 0.0)).collect();
    let failure = chain.step_along(&scene, &path).unwrap_err();
    match failure.error {
        Error::HeadInsideObstacle {
            step,
            obstacle,
            gauge,
        } => {
            assert_eq!((step, obstacle), (8, 1));
            assert!(gauge < 1.0);
        }
        ref other => panic!("unexpected {other}"),
    }
    assert_eq!(failure.completed.steps(), 7);
    assert_eq!(failure.completed.joint(7, 0), path[6]);
    // The chain is left at the last completed step.
    assert_eq!(chain.positions()[0], path[6]);
}

/// Four thick walls round the anchor, nearer than a link: every direction is blocked.
fn room(half_width: f64, length: f64) -> Scene {
    let thickness = length;
    let offset = half_width + thickness / 2.0;
    let long = half_width + thickness;
    let wall = |x: f64, y: f64, a1: f64, a2: f64| {
        Superquadric::superellipse(Point::new(x, y), 0.0, [a1, a2], 0.1).unwrap()
    };
    Scene::new(vec![
        wall(offset, 0.0, thickness / 2.0, long),
        wall(-offset, 0.0, thickness / 2.0, long),
        wall(0.0, offset, long, thickness / 2.0),
        wall(0.0, -offset, long, thickness / 2.0),
    ])
}

#[test]
fn a_pocket_smaller_than_the_link_is_infeasible() {
    let scene = room(0.5, 1.0);
    // A link of length 1 from the room's centre: its whole circle lies inside the walls.
    let mut solver = LinkStepSolver::new(LinkStepSettings::default()).unwrap();
    let outcome = solver
        .solve(
            &scene,
            &Point::origin(),
            &Point::new(-1.0, 0.0),
            1.0,
            &-Vector::x(),
        )
        .unwrap();
    assert_eq!(
        outcome.status,
        hypersnake2d::link_step::LinkStepStatus::Infeasible
    );
    // A shorter link in the same room is fine.
    let mut short = Chain::from_points(vec![Point::new(0.0, 0.0), Point::new(-0.3, 0.0)]).unwrap();
    assert!(short.step(&scene, &Point::new(0.01, 0.0)).is_ok());
    // In a chain it is an error naming the step, the link and the obstacles, and the chain is
    // left as it was.
    let mut chain = Chain::from_points(vec![Point::new(0.0, 0.0), Point::new(-1.0, 0.0)]).unwrap();
    let before = chain.positions().to_vec();
    let err = chain.step(&scene, &Point::new(0.01, 0.0)).unwrap_err();
    match err {
        Error::InfeasibleLinkStep {
            step,
            link,
            ref obstacles,
        } => {
            assert_eq!((step, link), (1, 0));
            assert_eq!(obstacles, &vec![0, 1, 2, 3]);
        }
        ref other => panic!("unexpected {other}"),
    }
    assert!(err.to_string().contains("step 1, link 0"), "{err}");
    assert_eq!(chain.positions(), &before[..]);
}

#[test]
fn a_solver_that_cannot_converge_says_so() {
    // A budget far too small for a deep, long walk, and no fallback.
    let settings = LinkStepSettings {
        max_iterations: 1,
        fallback: false,
        ..LinkStepSettings::default()
    };
    // A rounded box that swallows most of the link's circle: a long walk out.
    let scene = Scene::new(vec![Superquadric::superellipse(
        Point::new(-1.0, 0.3),
        0.4,
        [0.95, 0.6],
        0.1,
    )
    .unwrap()]);
    let mut chain = Chain::from_points(vec![Point::new(0.0, 0.0), Point::new(-1.0, 0.0)])
        .unwrap()
        .with_settings(settings)
        .unwrap();
    let err = chain.step(&scene, &Point::new(0.01, 0.0));
    match err {
        Err(Error::LinkStepUnconverged { step: 1, link: 0 }) => {}
        other => panic!("expected an unconverged link step, got {other:?}"),
    }
}

#[test]
fn a_bad_scene_file_names_the_field() {
    let text = r#"{"dim": 2, "obstacles": [{"centre": [0, 0], "semiaxes": [1, 1], "exponents": [1]}],
        "chain": {"points": [[0, 0], [-1, 0]]}, "path": {"points": [[0.1, 0]]}}"#;
    let Err(err) = hypersnake2d::scene_file::parse_scene_file(text) else {
        panic!("an unknown field is rejected");
    };
    assert!(matches!(err, Error::SceneFile(_)), "{err}");
    assert!(err.to_string().contains("semiaxes"), "{err}");
    let text = r#"{"dim": 2, "obstacles": [{"centre": [0, 0], "semi_axes": [1, 1], "exponents": [1.7]}],
        "chain": {"points": [[3, 0], [2, 0]]}, "path": {"points": [[3.1, 0]]}}"#;
    let Err(err) = hypersnake2d::scene_file::parse_scene_file(text) else {
        panic!("an out-of-range exponent is rejected");
    };
    assert!(
        err.to_string().contains("exponents") && err.to_string().contains("1.7"),
        "{err}"
    );
}

/// `settings.search_directions` (deprecated: it had no effect) is read and ignored, whatever
/// its value, so that older scene files load as they did; it is not written back, and any
/// other unknown setting is still an error.
#[test]
fn a_scene_file_with_the_deprecated_search_directions_loads() {
    let file = |settings: &str| {
        format!(
            r#"{{"dim": 2, "obstacles": [], "chain": {{"points": [[0, 0], [-1, 0]]}},
            "path": {{"points": [[0.1, 0]]}}, "settings": {settings}}}"#
        )
    };
    let plain =
        hypersnake2d::scene_file::parse_scene_file(&file(r#"{"max_iterations": 70}"#)).unwrap();
    for deprecated in ["16", "2", "\"many\""] {
        let text = file(&format!(
            r#"{{"max_iterations": 70, "search_directions": {deprecated}}}"#
        ));
        let loaded = hypersnake2d::scene_file::parse_scene_file(&text).unwrap();
        assert_eq!(loaded.chain.settings(), plain.chain.settings());
        assert_eq!(loaded.chain.settings().max_iterations, 70);
    }
    let written = hypersnake2d::scene_file::SceneFile::from_json(&file(
        r#"{"max_iterations": 70, "search_directions": 16}"#,
    ))
    .unwrap()
    .to_json();
    assert!(written.contains("max_iterations"), "{written}");
    assert!(!written.contains("search_directions"), "{written}");
    let Err(err) = hypersnake2d::scene_file::parse_scene_file(&file(r#"{"search_direction": 16}"#))
    else {
        panic!("a misspelt setting is rejected");
    };
    assert!(err.to_string().contains("search_direction"), "{err}");
}

#[test]
fn scene_file_type_errors_name_the_field_path() {
    let text = r#"{"dim": 2, "obstacles": [
        {"shape": "ball", "centre": [5, 5], "radius": 1},
        {"shape": "ball", "centre": [9, 9], "radius": 1},
        {"centre": [0, 3], "semi_axes": "wide", "exponents": [1]}],
        "chain": {"points": [[0, 0], [-1, 0]]}, "path": {"points": [[0.1, 0]]}}"#;
    let message = hypersnake2d::scene_file::parse_scene_file(text)
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("`obstacles[2].semi_axes`") && message.contains("line 4"),
        "{message}"
    );
    let nested = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    assert!(matches!(
        hypersnake2d::scene_file::parse_scene_file(&nested),
        Err(Error::SceneFile(_))
    ));
}

#[test]
fn scene_files_are_read_once_and_capped() {
    // /dev/zero never ends: the reader stops at the cap.
    let err = hypersnake2d::scene_file::read_scene_file("/dev/zero").unwrap_err();
    assert!(err.to_string().contains("larger than"), "{err}");
    let dir = std::env::temp_dir().join(format!("hypersnake-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let binary = dir.join("binary.json");
    std::fs::write(&binary, b"{\"dim\": 2, \xff}").unwrap();
    let err = hypersnake2d::scene_file::read_scene_file(&binary).unwrap_err();
    assert!(err.to_string().contains("UTF-8"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
