//! Every error variant, provoked, with its message and context checked.

use hypersnake2d::{
    link_step::LinkStepSolver, simulate, Chain, Error, LinkStepSettings, Point, Scene,
    Superquadric, Vector,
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
    let failure = simulate(&Scene::default(), &mut chain, &path).unwrap_err();
    assert!(matches!(
        failure.error,
        Error::NonFinite {
            field: "head path",
            index: 2,
            ..
        }
    ));
    assert_eq!(failure.completed.steps(), 1);
    assert!(failure.to_string().contains("head path[2]"), "{failure}");
}

#[test]
fn invalid_sizes_are_named() {
    let err = Chain::straight(Point::origin(), Vector::x(), 1.0, 0).unwrap_err();
    assert!(matches!(err, Error::InvalidSize { field: "links", .. }));
    let err = Chain::from_points(vec![Point::origin()]).unwrap_err();
    assert!(err.to_string().contains("at least 2 points"), "{err}");
    let mut chain = Chain::straight(Point::origin(), Vector::x(), 1.0, 1).unwrap();
    let failure = simulate(&Scene::default(), &mut chain, &[]).unwrap_err();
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
        search_directions: 2,
        ..LinkStepSettings::default()
    };
    let err = LinkStepSolver::new(settings).unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidSetting {
            field: "search_directions",
            ..
        }
    ));
    assert!(err.to_string().contains("at least 4"), "{err}");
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
    let failure = simulate(&scene, &mut chain, &[Point::new(0.1, 0.0)]).unwrap_err();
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
    let failure = simulate(&scene, &mut chain, &path).unwrap_err();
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
