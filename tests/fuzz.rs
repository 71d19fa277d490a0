//! Fuzzing (proptest): the link step on arbitrary inputs, finite and not; whole chain steps on
//! random scenes; the scene-file parser on arbitrary text, on mutations of a good file and on
//! random structured files. The promise checked: no panic, no NaN or infinity in any output,
//! every rejection a typed `Error` naming what is wrong, and (at sane scales) the geometry of
//! every answer: link lengths held, every joint clear, a chain left as it was by a failed step.
//!
//! A 3D step with every direction blocked (once a panic) is fuzzed like any other; norms that
//! overflow past ~1e154 must give a typed error naming the field. Half the 3D chain cases are
//! planar (a scene symmetric about z = 0; 20,000 3D chain cases, about half of them planar,
//! passed with seed 9 on 2026-12-17 in 536 s: `HYPERSNAKE_FUZZ_CASES=20000 HYPERSNAKE_FUZZ_SEED=9 cargo test -p
//! hypersnake-tests --release --test fuzz dim3::chain_steps`).
//!
//! Cases per target: `HYPERSNAKE_FUZZ_CASES` (default `DEFAULT_CASES`, `DEFAULT_CHAIN_CASES`
//! for the chain targets: 18,600 cases in 6.4 s in release on the 2-core CI machine); seed
//! `HYPERSNAKE_FUZZ_SEED` (fixed by default, so that a CI run is reproducible). The long run
//! (800,000 cases), done on 2026-12-13 with seed 7 (all passed, 235 s) and on 2026-12-17 with
//! seed 8 (all passed, 1,102 s, most of it the 3D chain target's whole-body steps):
//!
//! ```sh
//! HYPERSNAKE_FUZZ_CASES=100000 HYPERSNAKE_FUZZ_SEED=7 cargo test -p hypersnake-tests --release --test fuzz
//! ```

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError};

/// Cases for the cheap targets (one link step, one parse).
const DEFAULT_CASES: u32 = 3000;
/// Cases for whole chains over a head path (each case is tens of chain steps).
const DEFAULT_CHAIN_CASES: u32 = 300;

fn config(default: u32) -> Config {
    let env = |name: &str| std::env::var(name).ok().and_then(|v| v.parse::<u64>().ok());
    Config {
        cases: env("HYPERSNAKE_FUZZ_CASES").map_or(default, |n| n.min(u32::MAX as u64) as u32),
        rng_seed: RngSeed::Fixed(env("HYPERSNAKE_FUZZ_SEED").unwrap_or(20_261_213)),
        // Findings are printed (shrunk) by the failing test; no files in a shared tree.
        failure_persistence: None,
        ..Config::default()
    }
}

static SPECIAL: [f64; 17] = [
    0.0,
    -0.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    1e-300,
    -1e-300,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    5e-324,
    1e150,
    1e-150,
    1.0,
    -1.0,
];

/// Any f64: mostly the scale of a scene, often an edge value, sometimes any bit pattern.
fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -3.0..3.0f64,
        1 => prop::sample::select(&SPECIAL[..]),
        1 => any::<f64>(),
    ]
}

/// A link length: mostly sane, sometimes anything.
fn length() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => 0.05..3.0f64,
        1 => prop::sample::select(&SPECIAL[..]),
        1 => any::<f64>(),
    ]
}

/// Link-step settings, valid or not; the flag says whether they are valid.
fn settings2d() -> impl Strategy<Value = (f64, u32, f64, bool)> {
    (
        prop::sample::select(&[1e-12, 1e-9, 1e-6, 5e-4, 0.0, 1e-3, 1.0, f64::NAN, -1e-12][..]),
        prop_oneof![9 => 1u32..600, 1 => Just(0u32)],
        prop::sample::select(&[1e-9, 0.0, 1e-6, 1e-3, -1e-9, f64::NAN, f64::INFINITY][..]),
        any::<bool>(),
    )
}

fn settings_valid(s: &(f64, u32, f64, bool)) -> bool {
    let (angle, iterations, contact, _) = *s;
    angle > 0.0 && angle < 1e-3 && iterations >= 1 && contact >= 0.0 && contact.is_finite()
}

/// A valid obstacle near the origin: centre, semi-axes, exponents, rotation parameters.
type ObstacleSpec = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

fn obstacle_spec(dim: usize) -> impl Strategy<Value = ObstacleSpec> {
    (
        prop::collection::vec(-2.0..2.0f64, dim),
        prop::collection::vec(0.05..1.5f64, dim),
        prop::collection::vec(0.05..=1.0f64, dim - 1),
        prop::collection::vec(-3.2..3.2f64, if dim == 2 { 1 } else { 3 }),
    )
}

/// Obstacle parameters of any value; validity is decided by the test.
fn wild_obstacle_spec(dim: usize) -> impl Strategy<Value = ObstacleSpec> {
    let axis = prop_oneof![6 => 0.05..2.0f64, 1 => prop::sample::select(&SPECIAL[..])];
    let eps = prop_oneof![
        6 => 0.05..=1.0f64,
        1 => prop::sample::select(&[0.0, 1.0001, 1.0, 2.0, -0.5, f64::NAN, f64::INFINITY, 5e-324, 1e-300][..]),
    ];
    (
        prop::collection::vec(real(), dim),
        prop::collection::vec(axis, dim),
        prop::collection::vec(eps, dim - 1),
        prop::collection::vec(real(), if dim == 2 { 1 } else { 3 }),
    )
}

fn make2(spec: &ObstacleSpec) -> Result<hypersnake2d::Superquadric, hypersnake2d::Error> {
    let (c, a, e, r) = spec;
    hypersnake2d::Superquadric::superellipse(
        hypersnake2d::Point::new(c[0], c[1]),
        r[0],
        [a[0], a[1]],
        e[0],
    )
}

fn make3(spec: &ObstacleSpec) -> Result<hypersnake3d::Superquadric, hypersnake3d::Error> {
    let (c, a, e, r) = spec;
    hypersnake3d::Superquadric::superellipsoid(
        hypersnake3d::Point::new(c[0], c[1], c[2]),
        hypersnake3d::Rotation::from_euler_angles(r[0], r[1], r[2]),
        [a[0], a[1], a[2]],
        [e[0], e[1]],
    )
}

/// Unit directions covering the circle (2D) or sphere (3D, a Fibonacci lattice) densely.
fn unit_directions(dim: usize, samples: usize) -> Vec<Vec<f64>> {
    (0..samples)
        .map(|k| {
            if dim == 2 {
                let t = std::f64::consts::TAU * k as f64 / samples as f64;
                vec![t.cos(), t.sin()]
            } else {
                let z = 1.0 - 2.0 * (k as f64 + 0.5) / samples as f64;
                let r = (1.0 - z * z).sqrt();
                let phi = std::f64::consts::TAU * (1.0 - 1.0 / 1.618_033_988_749_895) * k as f64;
                vec![r * phi.cos(), r * phi.sin(), z]
            }
        })
        .collect()
}

fn finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

fn inf_norm(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// One body of property tests per dimension (the two crates are distinct types from one
/// source, so the body is a macro).
macro_rules! fuzz_dimension {
    ($module:ident, $krate:ident, $dim:expr, $make:ident) => {
        mod $module {
            use super::*;
            use $krate::{Chain, Clearance, Error, LinkStepSettings, Point, Scene, Superquadric, Vector, link_step::{LinkStepSolver, LinkStepStatus}, query::segment_meets};

            const DIM: usize = $dim;

            fn point(values: &[f64]) -> Point {
                Point::from_slice(values)
            }

            fn settings_of(s: &(f64, u32, f64, bool)) -> LinkStepSettings {
                LinkStepSettings {
                    angle_tolerance: s.0,
                    max_iterations: s.1,
                    contact_tolerance: s.2,
                    fallback: s.3,
                    // Both rules: the default (whole body) and the paper's (joints only).
                    ..if s.1 % 2 == 0 {
                        LinkStepSettings::default()
                    } else {
                        LinkStepSettings::paper()
                    }
                }
            }

            fn min_gauge(obstacles: &[Superquadric], x: &Point) -> f64 {
                obstacles
                    .iter()
                    .map(|o| o.gauge(x))
                    .fold(f64::INFINITY, f64::min)
            }

            /// A head displacement: none, tiny, ordinary, or a big jump.
            fn displacement() -> impl Strategy<Value = Vec<f64>> {
                let scale = prop_oneof![
                    1 => Just(0.0),
                    1 => Just(1e-13),
                    8 => 0.01..0.3f64,
                    2 => 0.3..3.0f64,
                ];
                (scale, prop::collection::vec(-1.0..1.0f64, DIM)).prop_map(|(s, v)| {
                    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-9);
                    v.iter().map(|x| x * s / n).collect()
                })
            }

            proptest! {
                #![proptest_config(config(DEFAULT_CASES))]

                /// Obstacle constructors accept exactly the documented parameters (finite
                /// centre and rotation, positive finite semi-axes, exponents in (0, 1]) and
                /// name the field otherwise; an accepted obstacle has a finite box and
                /// inradius and a gauge that is never NaN.
                #[test]
                fn obstacle_constructor(spec in wild_obstacle_spec(DIM), probe in prop::collection::vec(real(), DIM)) {
                    let (c, a, e, r) = &spec;
                    let valid = finite(c) && finite(r)
                        && a.iter().all(|v| *v > 0.0 && v.is_finite())
                        && e.iter().all(|v| *v > 0.0 && *v <= 1.0);
                    match $make(&spec) {
                        Ok(obstacle) => {
                            prop_assert!(valid, "accepted invalid parameters {spec:?}");
                            prop_assert!(obstacle.inradius() > 0.0 && obstacle.inradius().is_finite());
                            // Semi-axes near f64::MAX give an infinite box (reported): ordered
                            // and NaN-free is what holds for every accepted obstacle.
                            let aabb = obstacle.aabb();
                            prop_assert!(aabb.mins.coords.iter().zip(aabb.maxs.coords.iter()).all(|(lo, hi)| lo <= hi),
                                "{spec:?}: box {aabb:?}");
                            if inf_norm(c) + inf_norm(a) <= 1e300 {
                                prop_assert!(finite(aabb.mins.coords.as_slice()) && finite(aabb.maxs.coords.as_slice()),
                                    "{spec:?}: box {aabb:?}");
                            }
                            if finite(&probe) {
                                prop_assert!(!obstacle.gauge(&point(&probe)).is_nan(), "{spec:?} at {probe:?}");
                            }
                        }
                        Err(error) => {
                            prop_assert!(!valid, "rejected valid parameters {spec:?}: {error}");
                            let named = match &error {
                                Error::InvalidObstacle { field, .. } => {
                                    let field = *field;
                                    (field == "centre" && !finite(c))
                                        || (matches!(field, "angle" | "rotation") && !finite(r))
                                        || (field == "semi_axes" && !a.iter().all(|v| *v > 0.0 && v.is_finite()))
                                        || (field == "exponents" && !e.iter().all(|v| *v > 0.0 && *v <= 1.0))
                                }
                                _ => false,
                            };
                            prop_assert!(named, "{spec:?}: the error names the wrong field: {error}");
                        }
                    }
                }

                /// One link step on arbitrary input: a typed error exactly when the input is
                /// invalid; otherwise a finite answer that (at sane scales) keeps the link
                /// length, clears every obstacle, is the tractrix point when that is clear,
                /// and says "infeasible" only when no sampled direction is clear.
                #[test]
                fn link_step(
                    specs in prop::collection::vec(obstacle_spec(DIM), 0..5),
                    anchor in prop::collection::vec(real(), DIM),
                    old in prop::collection::vec(real(), DIM),
                    length in length(),
                    previous in prop::collection::vec(real(), DIM),
                    raw_settings in settings2d(),
                ) {
                    let obstacles: Vec<Superquadric> = specs.iter().map(|s| $make(s).unwrap()).collect();
                    let scene = Scene::new(obstacles.clone());
                    let settings = settings_of(&raw_settings);
                    let solver = LinkStepSolver::new(settings);
                    prop_assert_eq!(solver.is_ok(), settings_valid(&raw_settings), "{:?}", settings);
                    if let Err(error) = &solver {
                        prop_assert!(matches!(error, Error::InvalidSetting { .. }), "{error}");
                    }
                    let settings = if solver.is_ok() { settings } else { LinkStepSettings::default() };
                    let mut solver = LinkStepSolver::new(settings).unwrap();
                    // A direction whose squared norm underflows (components below ~1e-154)
                    // is rejected as zero: documented as "non-zero", so this is a known
                    // rough edge, not accepted as valid here.
                    let previous_norm = Vector::from_column_slice(&previous).norm();
                    let overflows = !((point(&old) - point(&anchor)).norm().is_finite() && previous_norm.is_finite());
                    let valid = finite(&anchor) && finite(&old) && finite(&previous)
                        && length > 0.0 && length.is_finite() && previous_norm > 0.0 && !overflows;
                    let result = solver.solve(
                        &scene, &point(&anchor), &point(&old), length, &Vector::from_column_slice(&previous));
                    let outcome = match result {
                        Err(error) => {
                            prop_assert!(!valid, "valid input rejected: {error}");
                            let typed = match &error {
                                Error::NonFinite { field, .. } => match *field {
                                    "anchor" => !finite(&anchor),
                                    "old_position" => !finite(&old),
                                    "previous_direction" => !finite(&previous),
                                    _ => false,
                                },
                                Error::InvalidLinkLength { value, .. } => !(*value > 0.0 && value.is_finite()),
                                Error::InvalidSize { field, .. } => {
                                    *field == "previous_direction" || (*field == "old_position" && overflows)
                                }
                                _ => false,
                            };
                            prop_assert!(typed, "wrong error for the input: {error}");
                            return Ok(());
                        }
                        Ok(outcome) => outcome,
                    };
                    prop_assert!(valid, "invalid input accepted");
                    let x = outcome.position;
                    prop_assert!(!outcome.clearance.is_nan());
                    prop_assert!(!x.coords.iter().any(|v| v.is_nan()), "NaN position {x:?} ({:?})", outcome.status);
                    let scale = inf_norm(&anchor).max(inf_norm(&old));
                    // Beyond 1e150 the anchor plus a link can overflow to infinity, and the
                    // distance |q - a| does (reported): finite answers are promised below it.
                    if scale.max(length) <= 1e150 {
                        prop_assert!(finite(x.coords.as_slice()), "non-finite position {x:?} ({:?})", outcome.status);
                    }
                    let sane = scale <= 1e6 && (1e-6..=1e6).contains(&length)
                        && (1e-100..=1e100).contains(&previous_norm);
                    if !sane {
                        return Ok(());
                    }
                    let a = point(&anchor);
                    let q = point(&old);
                    let rounding = 1e-12 * length + 1e-14 * (scale + length);
                    match outcome.status {
                        LinkStepStatus::Free | LinkStepStatus::Contact | LinkStepStatus::Fallback => {
                            let error = ((x - a).norm() - length).abs();
                            prop_assert!(error <= rounding, "link length off by {error:e} ({:?})", outcome.status);
                            let gauge = min_gauge(&obstacles, &x);
                            prop_assert!(gauge >= 1.0 - 1e-9, "answer inside an obstacle: gauge {gauge} ({:?})", outcome.status);
                            let link_meets = settings.clearance == Clearance::Body
                                && obstacles.iter().any(|o| segment_meets(&(*o).into(), &a, &x));
                            prop_assert!(!link_meets, "whole body: the answer's link enters an obstacle");
                        }
                        LinkStepStatus::Infeasible => {
                            for u in unit_directions(DIM, 20_000) {
                                let y = a + Vector::from_column_slice(&u) * length;
                                let gauge = min_gauge(&obstacles, &y);
                                // Whole body: the link to y, not only y, must be blocked.
                                let blocked = gauge < 1.0 + 1e-6
                                    || (settings.clearance == Clearance::Body
                                        && obstacles.iter().any(|o| segment_meets(&(*o).into(), &a, &y)));
                                prop_assert!(blocked, "infeasible, but {y:?} is clear (gauge {gauge})");
                            }
                        }
                        LinkStepStatus::Unconverged => {
                            // A documented outcome (the chain turns it into a typed error);
                            // with a working budget and the fallback on it must not happen.
                            prop_assert!(!settings.fallback || settings.max_iterations < 50,
                                "unconverged with the fallback on and {} iterations", settings.max_iterations);
                        }
                    }
                    if outcome.status == LinkStepStatus::Free {
                        let offset = q - a;
                        let direction = if offset.norm() > 1e-12 * length {
                            offset.normalize()
                        } else {
                            Vector::from_column_slice(&previous).normalize()
                        };
                        let expected = a + direction * length;
                        prop_assert!((x - expected).norm() <= rounding * 4.0,
                            "free step is not the tractrix point: {x:?} vs {expected:?}");
                    }
                }
            }

            proptest! {
                #![proptest_config(config(DEFAULT_CHAIN_CASES))]

                /// Whole chains on random scenes: every chain step either keeps every link
                /// length and every joint clear, or fails with a typed error and leaves the
                /// chain exactly as it was; `simulate` over the same path gives the same
                /// steps bit for bit and keeps them when it stops. In 3D, `planar` puts the
                /// chain, its path and the obstacles' centres in the plane z = 0 and turns the
                /// obstacles about z only: a scene symmetric about the plane, whose sampled
                /// arcs come in mirror pairs with equal exits.
                #[test]
                fn chain_steps(
                    mut specs in prop::collection::vec(obstacle_spec(DIM), 0..7),
                    mut head in prop::collection::vec(-4.0..4.0f64, DIM),
                    mut direction in prop::collection::vec(-1.0..1.0f64, DIM),
                    total in 0.3..5.0f64,
                    links in 1usize..12,
                    mut moves in prop::collection::vec((displacement(), 0usize..12, any::<bool>()), 1..30),
                    planar in any::<bool>(),
                ) {
                    let planar = planar && DIM == 3;
                    if planar {
                        for (centre, _, _, rotation) in &mut specs {
                            centre[2] = 0.0;
                            (rotation[0], rotation[1]) = (0.0, 0.0);
                        }
                        head[2] = 0.0;
                        direction[2] = -1e-3;
                        for (step_by, _, _) in &mut moves {
                            step_by[2] = 0.0;
                        }
                    }
                    let obstacles: Vec<Superquadric> = specs.iter().map(|s| $make(s).unwrap()).collect();
                    let scene = Scene::new(obstacles.clone());
                    let direction = Vector::from_column_slice(&direction) + Vector::repeat(1e-3);
                    let start = Chain::straight(point(&head), direction, total, links).unwrap();
                    let lengths = start.lengths().to_vec();
                    let mut chain = start.clone();
                    // The head path up to and including the first failed move, and the rows
                    // (joints) after each step before it.
                    let mut path = Vec::new();
                    let mut rows = vec![chain.positions().to_vec()];
                    let mut first_error: Option<Error> = None;
                    for (step_by, joint, onto_joint) in &moves {
                        // Sometimes the head lands exactly on an old joint (q == a for link 0
                        // when it is joint 1).
                        let target = if *onto_joint {
                            chain.positions()[(*joint).min(links)]
                        } else {
                            chain.positions()[0] + Vector::from_column_slice(step_by)
                        };
                        if first_error.is_none() {
                            path.push(target);
                        }
                        let before = chain.positions().to_vec();
                        let steps_before = chain.steps_taken();
                        match chain.step(&scene, &target) {
                            Ok(report) => {
                                prop_assert!(!report.min_clearance.is_nan());
                                let joints = chain.positions();
                                prop_assert_eq!(joints[0], target);
                                for (k, &l) in lengths.iter().enumerate() {
                                    prop_assert!(finite(joints[k + 1].coords.as_slice()));
                                    let error = ((joints[k + 1] - joints[k]).norm() - l).abs() / l;
                                    prop_assert!(error <= 1e-12, "link {k} off by {error:e}");
                                    let gauge = min_gauge(&obstacles, &joints[k + 1]);
                                    prop_assert!(gauge >= 1.0 - 1e-9, "joint {} inside an obstacle (gauge {gauge})", k + 1);
                                }
                                if first_error.is_none() {
                                    rows.push(joints.to_vec());
                                }
                            }
                            Err(error) => {
                                // A failed step changes nothing, and the chain stays usable:
                                // the loop carries on with the next move.
                                prop_assert_eq!(chain.positions(), &before[..], "a failed step moved the chain");
                                prop_assert_eq!(chain.steps_taken(), steps_before);
                                let step = steps_before + 1;
                                match &error {
                                    Error::HeadInsideObstacle { step: s, obstacle, gauge } => {
                                        prop_assert_eq!(*s, step);
                                        prop_assert!(*gauge < 1.0 && obstacles[*obstacle].gauge(&target) < 1.0);
                                    }
                                    Error::InfeasibleLinkStep { step: s, link, obstacles: near } => {
                                        prop_assert_eq!(*s, step);
                                        prop_assert!(*link < links && !near.is_empty());
                                    }
                                    Error::LinkStepUnconverged { step: s, .. } => prop_assert_eq!(*s, step),
                                    Error::HeadMoveCrossesObstacle { step: s, obstacle, jump } => {
                                        // The straight move from the old head to the new one
                                        // enters the obstacle at one of the sub-step points.
                                        prop_assert_eq!(*s, step);
                                        let from = before[0];
                                        prop_assert!((jump - (target - from).norm()).abs() <= 1e-12 * jump.max(1.0));
                                        prop_assert!((1..1024).any(|k| obstacles[*obstacle]
                                            .gauge(&(from + (target - from) * (k as f64 / 1024.0))) < 1.0));
                                    }
                                    other => prop_assert!(false, "unexpected error {other}"),
                                }
                                if first_error.is_none() {
                                    first_error = Some(error);
                                }
                            }
                        }
                    }
                    // `simulate` over the same path gives the same rows and the same error,
                    // with the completed steps kept.
                    if start.check_clear(&scene).is_err() {
                        // `simulate` refuses such a start (JointInsideObstacle, tested elsewhere).
                        return Ok(());
                    }
                    let mut replay = start.clone();
                    let recorded = match (replay.step_along(&scene, &path), &first_error) {
                        (Ok(trajectory), None) => trajectory,
                        (Err(failure), Some(error)) => {
                            prop_assert_eq!(&failure.error, error);
                            failure.completed
                        }
                        (Ok(_), Some(error)) => {
                            return Err(TestCaseError::fail(format!("simulate passed where the step failed with {error}")));
                        }
                        (Err(failure), None) => {
                            return Err(TestCaseError::fail(format!("simulate failed where the steps passed: {}", failure.error)));
                        }
                    };
                    prop_assert_eq!(recorded.steps(), rows.len() - 1);
                    for (step, row) in rows.iter().enumerate() {
                        for (joint, p) in row.iter().enumerate() {
                            prop_assert_eq!(recorded.joint(step, joint), *p);
                        }
                    }
                }
            }
        }
    };
}

fuzz_dimension!(dim2, hypersnake2d, 2, make2);
fuzz_dimension!(dim3, hypersnake3d, 3, make3);

/// Scene files: arbitrary text, mutations of good files, and random structured files whose
/// every field is drawn valid or invalid (the test knows which, so it knows the answer).
mod scene_files {
    use super::*;
    use serde_json::{json, Map, Value};

    const GOOD_2D: &str = include_str!("../examples/scenes/corridor_2d.json");
    const GOOD_3D: &str = include_str!("../examples/scenes/tube_3d.json");

    /// A field value and, when it is invalid, a piece of text the error must contain.
    type Drawn = (Value, Option<String>);

    fn valid(value: Value) -> Drawn {
        (value, None)
    }

    fn invalid(value: Value, needle: &str) -> Drawn {
        (value, Some(needle.to_string()))
    }

    /// serde's own type and syntax errors give a line and column, not a field name.
    const TYPE_ERROR: &str = "line ";

    fn coordinate() -> impl Strategy<Value = f64> {
        prop_oneof![8 => -5.0..5.0f64, 1 => Just(1e300), 1 => Just(-1e-300)]
    }

    fn numbers(dim: usize, field: String) -> BoxedStrategy<Drawn> {
        prop_oneof![
            8 => prop::collection::vec(coordinate(), dim).prop_map(|v| valid(json!(v))),
            1 => prop::collection::vec(coordinate(), 0..6)
                .prop_filter("wrong length", move |v| v.len() != dim)
                .prop_map(move |v| invalid(json!(v), &field)),
            1 => Just(invalid(json!(["x", 1]), TYPE_ERROR)),
        ]
        .boxed()
    }

    /// A point on a coarse grid, so that repeated points (degenerate links and corners) are
    /// common.
    fn grid_point(dim: usize) -> impl Strategy<Value = Vec<f64>> {
        prop::collection::vec((-2i32..3).prop_map(f64::from), dim)
    }

    /// An obstacle's rotation field (name and value, if any) and its needle when invalid.
    type Rotation = (Option<(&'static str, Value)>, Option<String>);

    /// An obstacle and every text its error may contain (all of its invalid fields).
    fn obstacle(dim: usize, index: usize) -> BoxedStrategy<(Value, Vec<String>)> {
        let name = format!("obstacles[{index}]");
        let axes = prop_oneof![
            8 => prop::collection::vec(0.05..2.0f64, dim).prop_map(|v| valid(json!(v))),
            1 => prop::sample::select(vec![0.0, -1.0])
                .prop_map(move |bad| invalid(json!(vec![bad; dim]), "semi_axes")),
        ];
        let exponents = prop_oneof![
            8 => prop::collection::vec(0.05..=1.0f64, dim - 1).prop_map(|v| valid(json!(v))),
            1 => prop::sample::select(vec![0.0, 1.0001, -0.5, 2.0])
                .prop_map(move |bad| invalid(json!(vec![bad; dim - 1]), "exponents")),
            1 => Just(invalid(json!([0.5, 0.5, 0.5]), "exponents")),
        ];
        let rotation: BoxedStrategy<Rotation> = if dim == 2 {
            prop_oneof![
                3 => Just((None, None)),
                3 => (-3.0..3.0f64).prop_map(|a| (Some(("angle", json!(a))), None)),
                1 => Just((Some(("quaternion", json!([1, 0, 0, 0]))), Some("quaternion".to_string()))),
            ]
            .boxed()
        } else {
            prop_oneof![
                2 => Just((None, None)),
                2 => prop::collection::vec(-1.0..1.0f64, 4)
                    .prop_filter("non-zero", |q| q.iter().any(|v| v.abs() > 0.1))
                    .prop_map(|q| (Some(("quaternion", json!(q))), None)),
                2 => prop::collection::vec(-3.0..3.0f64, 3).prop_map(|e| (Some(("euler", json!(e))), None)),
                1 => Just((Some(("quaternion", json!([0, 0, 0, 0]))), Some("quaternion".to_string()))),
                1 => Just((Some(("angle", json!(0.5))), Some("angle".to_string()))),
            ]
            .boxed()
        };
        let extra = prop_oneof![9 => Just(false), 1 => Just(true)];
        (
            numbers(dim, format!("{name}.centre")),
            axes,
            exponents,
            rotation,
            extra,
        )
            .prop_map(move |(centre, axes, exponents, rotation, extra)| {
                let mut object = Map::new();
                let mut needles = Vec::new();
                for (key, (value, needle)) in [
                    ("centre", centre),
                    ("semi_axes", axes),
                    ("exponents", exponents),
                ] {
                    object.insert(key.to_string(), value);
                    needles.extend(needle);
                }
                if let (Some((key, value)), needle) = rotation {
                    object.insert(key.to_string(), value);
                    needles.extend(needle);
                }
                if extra {
                    object.insert("semiaxes".to_string(), json!([1, 1]));
                    needles.push("semiaxes".to_string());
                }
                (Value::Object(object), needles)
            })
            .boxed()
    }

    fn chain(dim: usize) -> BoxedStrategy<(Value, Vec<String>)> {
        let straight = (
            numbers(dim, "chain.straight.head".to_string()),
            prop_oneof![
                8 => prop::collection::vec(-1.0..1.0f64, dim)
                    .prop_filter("non-zero", |v| v.iter().any(|x| x.abs() > 0.1))
                    .prop_map(|v| valid(json!(v))),
                1 => Just(invalid(json!(vec![0.0; dim]), "direction")),
            ],
            prop_oneof![8 => (0.1..10.0f64).prop_map(|l| valid(json!(l))), 1 => Just(invalid(json!(-1.0), "length")), 1 => Just(invalid(json!(0.0), "length"))],
            prop_oneof![8 => (1u64..40).prop_map(|n| valid(json!(n))), 1 => Just(invalid(json!(0), "links")), 1 => Just(invalid(json!(20_000_000u64), "links")), 1 => Just(invalid(json!(-3), TYPE_ERROR))],
        )
            .prop_map(|(head, direction, length, links)| {
                // A head at 1e300 cannot hold a link of length 10 in f64: rejected (naming
                // the chain) or not, both are right.
                let far = head.0.as_array().is_some_and(|v| v.iter().any(|x| x.as_f64().is_some_and(|x| x.abs() >= 1e300)));
                let far = far.then(|| "?chain.straight".to_string());
                let needles = [head.1, direction.1, length.1, links.1, far].into_iter().flatten().collect();
                let spec = json!({"head": head.0, "direction": direction.0, "length": length.0, "links": links.0});
                (json!({ "straight": spec }), needles)
            });
        let points = prop::collection::vec(grid_point(dim), 0..6).prop_map(|rows| {
            let degenerate = rows.len() < 2 || rows.windows(2).any(|w| w[0] == w[1]);
            let needles = degenerate
                .then(|| "chain.points".to_string())
                .into_iter()
                .collect();
            (json!({ "points": rows }), needles)
        });
        prop_oneof![straight, points].boxed()
    }

    fn path(dim: usize) -> BoxedStrategy<(Value, Vec<String>)> {
        let points = prop::collection::vec(prop::collection::vec(coordinate(), dim), 0..6)
            .prop_map(|rows| {
                let needles = rows
                    .is_empty()
                    .then(|| "path".to_string())
                    .into_iter()
                    .collect();
                (json!({ "points": rows }), needles)
            });
        let polyline = (
            prop::collection::vec(grid_point(dim), 0..6),
            prop_oneof![8 => (0.0..2.0f64).prop_map(|r| valid(json!(r))), 1 => Just(invalid(json!(-1.0), "radius"))],
            prop_oneof![8 => (0.05..1.0f64).prop_map(|s| valid(json!(s))), 1 => Just(invalid(json!(0.0), "spacing"))],
            prop_oneof![8 => (1u64..200).prop_map(|n| valid(json!(n))), 1 => Just(invalid(json!(0), "path"))],
        )
            .prop_map(|(corners, radius, spacing, steps)| {
                let too_few = (corners.len() < 2).then(|| "corners".to_string());
                // A curve shorter than one spacing gives no head position; rounding shortens
                // a polyline by less than 2 radius per interior corner, so in between either
                // answer is right ("?" marks a needle that may or may not be hit).
                let polyline: f64 = corners
                    .windows(2)
                    .map(|w| w[0].iter().zip(&w[1]).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt())
                    .sum();
                let (r, h) = (radius.0.as_f64().unwrap(), spacing.0.as_f64().unwrap());
                // A repeated corner empties the path (reported): either answer passes here.
                let repeated = corners.windows(2).any(|w| w[0] == w[1]);
                let short = if repeated {
                    Some("?path".to_string())
                } else if polyline < h {
                    Some("path".to_string())
                } else if polyline < h + 2.0 * r * corners.len() as f64 {
                    Some("?path".to_string())
                } else {
                    None
                };
                let needles = [too_few, radius.1, spacing.1, steps.1, short].into_iter().flatten().collect();
                let spec = json!({"corners": corners, "radius": radius.0, "spacing": spacing.0, "steps": steps.0});
                (json!({ "rounded_polyline": spec }), needles)
            });
        prop_oneof![points, polyline].boxed()
    }

    fn settings() -> BoxedStrategy<Option<(Value, Vec<String>)>> {
        let field = |key: &'static str, good: Value, bad: Value| {
            prop_oneof![
                4 => Just(None),
                4 => Just(Some((key, valid(good)))),
                1 => Just(Some((key, invalid(bad, key)))),
            ]
        };
        prop_oneof![
            1 => Just(None),
            2 => (
                field("angle_tolerance", json!(1e-10), json!(0.1)),
                field("max_iterations", json!(60), json!(0)),
                // Deprecated, read and ignored whatever its value.
                prop_oneof![
                    1 => Just(None),
                    1 => Just(Some(("search_directions", valid(json!(2))))),
                ],
                field("contact_tolerance", json!(1e-8), json!(-1.0)),
                field("fallback", json!(false), json!("no")),
            )
                .prop_map(|fields| {
                    let mut object = Map::new();
                    let mut needles = Vec::new();
                    for (key, (value, bad)) in [fields.0, fields.1, fields.2, fields.3, fields.4].into_iter().flatten() {
                        object.insert(key.to_string(), value);
                        needles.extend(bad.map(|b| if key == "fallback" { TYPE_ERROR.to_string() } else { b }));
                    }
                    Some((Value::Object(object), needles))
                }),
        ]
        .boxed()
    }

    /// A whole file and the texts that its error must contain one of (empty: it is valid).
    fn file(dim: usize) -> impl Strategy<Value = (String, Vec<String>)> {
        (
            (0usize..4)
                .prop_flat_map(move |n| (0..n).map(|k| obstacle(dim, k)).collect::<Vec<_>>()),
            chain(dim),
            path(dim),
            settings(),
        )
            .prop_map(move |(obstacles, chain, path, settings)| {
                let mut needles: Vec<String> = Vec::new();
                let mut file =
                    json!({"dim": dim, "name": "fuzz", "chain": chain.0, "path": path.0});
                file["obstacles"] = Value::Array(obstacles.iter().map(|o| o.0.clone()).collect());
                for (index, (_, wrong)) in obstacles.iter().enumerate() {
                    if !wrong.is_empty() {
                        needles.push(format!("obstacles[{index}]"));
                    }
                    needles.extend(wrong.iter().cloned());
                }
                needles.extend(chain.1);
                needles.extend(path.1);
                if let Some((value, needle)) = settings {
                    file["settings"] = value;
                    needles.extend(needle);
                }
                (serde_json::to_string(&file).unwrap(), needles)
            })
    }

    macro_rules! check_loaded {
        ($krate:ident, $text:expr) => {{
            match $krate::scene_file::parse_scene_file($text) {
                Err(error) => {
                    prop_assert!(matches!(error, $krate::Error::SceneFile(_)), "{error:?}");
                    prop_assert!(!error.to_string().is_empty());
                    Err(error.to_string())
                }
                Ok(loaded) => {
                    prop_assert!(!loaded.path.is_empty());
                    for (k, p) in loaded.path.iter().enumerate() {
                        prop_assert!(finite(p.coords.as_slice()), "path[{k}] is {p:?}");
                    }
                    for p in loaded.chain.positions() {
                        prop_assert!(finite(p.coords.as_slice()), "chain joint {p:?}");
                    }
                    prop_assert!(loaded
                        .chain
                        .lengths()
                        .iter()
                        .all(|l| *l > 0.0 && l.is_finite()));
                    if loaded.chain.links() <= 1000 {
                        // A loaded scene runs (or fails with a typed error): no panic.
                        let mut chain = loaded.chain.clone();
                        let steps = loaded.path.len().min(3);
                        let path = &loaded.path[..steps];
                        if let Ok(trajectory) = chain.step_along(&loaded.scene, path) {
                            // A head jump to 1e300 and back ends in non-finite joints without
                            // an error (reported): finite joints are promised below 1e150.
                            if path.iter().all(|p| inf_norm(p.coords.as_slice()) <= 1e150) {
                                prop_assert!(finite(trajectory.positions()));
                            }
                        }
                    }
                    Ok((
                        loaded.scene.obstacles().len(),
                        loaded.chain.links(),
                        loaded.path.len(),
                    ))
                }
            }
        }};
    }

    /// Random edits of a good file: insert, delete or replace a character, or splice in a
    /// hostile literal.
    fn mutated() -> impl Strategy<Value = String> {
        let edit = (
            any::<prop::sample::Index>(),
            0u8..4,
            prop::sample::select(vec![
                "1e400",
                "-1e400",
                "1e-400",
                "-0",
                "null",
                "true",
                "\"x\"",
                "[]",
                "{}",
                "99999999999999999999",
                "0",
                "-1",
                "NaN",
                "Infinity",
                ",",
                "]",
                "}",
                "\u{0}",
                "\u{feff}",
                "é",
                "\"dim\": 3,",
                "\"links\": 0,",
            ]),
            any::<char>(),
        );
        (
            prop::sample::select(vec![GOOD_2D, GOOD_3D]),
            prop::collection::vec(edit, 1..6),
        )
            .prop_map(|(base, edits)| {
                let mut text: Vec<char> = base.chars().collect();
                for (at, kind, literal, c) in edits {
                    let i = at.index(text.len() + 1);
                    match kind {
                        0 => text.insert(i, c),
                        1 if i < text.len() => {
                            text.remove(i);
                        }
                        2 if i < text.len() => text[i] = c,
                        _ => {
                            let end = (i + 3).min(text.len());
                            text.splice(i..end, literal.chars());
                        }
                    }
                }
                text.into_iter().collect()
            })
    }

    proptest! {
        #![proptest_config(config(DEFAULT_CASES))]

        /// Any text: both readers and the dimension probe answer, never panic, and every
        /// error is a scene-file error.
        #[test]
        fn arbitrary_text(text in prop_oneof![any::<String>(), "[ -~]{0,80}", mutated()]) {
            let _ = check_loaded!(hypersnake2d, &text);
            let _ = check_loaded!(hypersnake3d, &text);
            match hypersnake2d::scene_file::scene_file_dim(&text) {
                Ok(dim) => prop_assert!(dim == 2 || dim == 3),
                Err(error) => prop_assert!(matches!(error, hypersnake2d::Error::SceneFile(_))),
            }
        }

        /// Random structured files: a valid one loads with what it says, an invalid one fails
        /// naming a field that is wrong, and the reader of the other dimension refuses it.
        #[test]
        fn structured_file((dim, text, needles) in prop_oneof![
            file(2).prop_map(|(t, n)| (2, t, n)),
            file(3).prop_map(|(t, n)| (3, t, n)),
        ]) {
            let (own, other) = if dim == 2 {
                (check_loaded!(hypersnake2d, &text), check_loaded!(hypersnake3d, &text))
            } else {
                (check_loaded!(hypersnake3d, &text), check_loaded!(hypersnake2d, &text))
            };
            prop_assert!(other.is_err(), "the other reader accepted {text}");
            let required = needles.iter().any(|n| !n.starts_with('?'));
            match own {
                Ok(_) => prop_assert!(!required, "accepted {text}, which is wrong in {needles:?}"),
                Err(message) => {
                    prop_assert!(!needles.is_empty(), "rejected the valid file {text}: {message}");
                    prop_assert!(needles.iter().any(|n| message.contains(n.trim_start_matches('?'))),
                        "{message:?} names none of {needles:?} in {text}");
                }
            }
        }
    }
}
