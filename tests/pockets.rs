//! 3D link steps (the paper's rule) against the certified reference of `tests/support`, on
//! scenes built to hold thin clear pockets: three obstacles whose surfaces pass within a few
//! hundredths of their size of one point of the sphere of reach, from different sides, so that
//! the clear set near that point is a sliver (or nothing), and a fourth that blocks the free
//! direction. A search that samples directions and refines the best misses such pockets; the
//! solver's answer must be within the reference's bracket in every case.
//!
//! `HYPERSNAKE_POCKET_CASES` sets the number of random scenes (default 300),
//! `HYPERSNAKE_POCKET_SEED` the seed (default 17):
//!
//! ```sh
//! HYPERSNAKE_POCKET_CASES=100000 cargo test -p hypersnake-tests --release --test pockets
//! ```

use hypersnake3d::link_step::{LinkStepSolver, LinkStepStatus};
use hypersnake3d::{LinkStepSettings, Obstacle, Point, Rotation, Scene, Superquadric, Vector};
use hypersnake_tests::certified_reference::{nearest_clear_angle, Reference};
use hypersnake_tests::random::random_unit;
use hypersnake_tests::rng;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// The reference brackets the least clear angle this closely (radians).
const REFERENCE_TOLERANCE: f64 = 1e-8;

/// How much worse than the reference's bracket (in units of the link length) an answer may
/// be: the issue's bar.
const AGREEMENT: f64 = 1e-6;

/// A random superellipsoid of size about `scale` whose surface passes at gauge `1 + offset` of
/// `point`, its centre on the far side of `point` along `outward`: the gauge is homogeneous
/// about the centre, so the centre `point - outward t` with `t = (1 + offset) / G(outward)`
/// puts `point` at exactly that gauge.
fn obstacle_by(
    rng: &mut ChaCha8Rng,
    point: &Point,
    outward: &Vector,
    scale: f64,
    offset: f64,
) -> Obstacle {
    let axes = [
        scale * rng.random_range(0.3..1.5),
        scale * rng.random_range(0.3..1.5),
        scale * rng.random_range(0.3..1.5),
    ];
    let exponents = [rng.random_range(0.1..=1.0), rng.random_range(0.1..=1.0)];
    let rotation = Rotation::from_scaled_axis(random_unit::<3>(rng) * rng.random_range(0.0..3.1));
    let at_origin =
        Superquadric::superellipsoid(Point::origin(), rotation, axes, exponents).unwrap();
    let t = (1.0 + offset) / at_origin.gauge_of_direction(outward);
    Superquadric::superellipsoid(point - outward * t, rotation, axes, exponents)
        .unwrap()
        .into()
}

/// A pocket scene: (obstacles, anchor, old position, length, the pocket's point).
fn pocket_problem(rng: &mut ChaCha8Rng) -> (Vec<Obstacle>, Point, Point, f64, Point) {
    loop {
        let length = rng.random_range(0.5..2.0);
        let anchor = Point::from(random_unit::<3>(rng) * rng.random_range(0.0..1.0));
        let free = random_unit::<3>(rng);
        let old = anchor + free * (length * rng.random_range(0.3..2.0));
        // The pocket's direction, some way from the free one.
        let mut across = random_unit::<3>(rng);
        across -= free * free.dot(&across);
        if across.norm() < 1e-3 {
            continue;
        }
        let across = across.normalize();
        let theta: f64 = rng.random_range(0.15..1.2);
        let pocket_direction = free * theta.cos() + across * theta.sin();
        let pocket = anchor + pocket_direction * length;
        // One obstacle over the free direction whose surface passes just beside the pocket
        // (its centre towards the free point), and three about the pocket from the other sides
        // (a quarter turn apart in its tangent plane, tilted at random), each surface within a
        // few hundredths of its size of it: the clear set about the pocket is a sliver, or
        // nothing, and the free direction's obstacle covers the way there.
        let free_point = anchor + free * length;
        let towards = pocket - free_point;
        let scale = towards.norm();
        let towards = towards / scale;
        let side = towards.cross(&pocket_direction).normalize();
        let mut obstacles = Vec::new();
        let offset = rng.random_range(0.002..0.03);
        let size = scale * rng.random_range(1.5..3.0);
        obstacles.push(obstacle_by(rng, &pocket, &towards, size, offset));
        let turn: f64 = rng.random_range(-0.5..0.5);
        for k in 1..4 {
            // Quarter turns from `towards` about the pocket's direction: side, away, other side.
            let phi = turn + k as f64 * std::f64::consts::FRAC_PI_2 + rng.random_range(-0.3..0.3);
            let tilt = rng.random_range(-0.4..0.4);
            let outward =
                (-towards * phi.cos() - side * phi.sin() + pocket_direction * tilt).normalize();
            let offset = rng.random_range(-0.01..0.03);
            let size = scale * rng.random_range(0.4..1.0);
            obstacles.push(obstacle_by(rng, &pocket, &outward, size, offset));
        }
        let anchor_clear = obstacles.iter().all(|o| o.gauge(&anchor) > 1.0);
        let blocked = obstacles.iter().any(|o| o.gauge(&free_point) < 1.0);
        if anchor_clear && blocked {
            return (obstacles, anchor, old, length, pocket);
        }
    }
}

/// The displacement `|x - q|` of the direction at `angle` from the free direction.
fn displacement(anchor: &Point, old: &Point, length: f64, angle: f64) -> f64 {
    let distance = (old - anchor).norm();
    (length * length + distance * distance - 2.0 * length * distance * angle.cos()).sqrt()
}

#[test]
fn the_reproducers_pocket_is_the_answer() {
    // /work/shared/repro/link_step_3d_pocket.py: the global answer lies in a 0.3 degree pocket
    // where obstacles 0 and 1 touch, 40 degrees from the local minimum a sampled search
    // returned (0.036 l worse); it needs all three obstacles.
    let matrix = |rows: [[f64; 3]; 3]| {
        let m = nalgebra::Matrix3::from_fn(|i, j| rows[i][j]);
        Rotation::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m))
    };
    let shape = |centre: [f64; 3], axes: [f64; 3], eps: [f64; 2], rotation| -> Obstacle {
        Superquadric::superellipsoid(Point::from(centre), rotation, axes, eps)
            .unwrap()
            .into()
    };
    let obstacles = vec![
        shape(
            [0.0, 0.0, 0.0],
            [0.8794728695141787, 0.6939653774963745, 0.528408592499557],
            [0.190677306170593, 0.23798282078816682],
            matrix([
                [0.990171747263043, 0.03982272727169425, -0.13406737602674526],
                [
                    -0.03237446554718007,
                    0.9978327737779692,
                    0.05728568368361033,
                ],
                [0.1360580938518062, -0.05238230585997974, 0.9893150606001127],
            ]),
        ),
        shape(
            [-0.10099295951068477, 1.9764780637599826, 0.3776365555825252],
            [1.2130472445863996, 1.2766497751873138, 1.4937709039388058],
            [0.6803602053275195, 0.8347750097449229],
            matrix([
                [0.5757928160948032, 0.16409964996463167, 0.8009581373674292],
                [
                    -0.028445938345506697,
                    0.9830784247095367,
                    -0.1809630886735181,
                ],
                [-0.8171006434492999, 0.08141324064365277, 0.5707174631309601],
            ]),
        ),
        shape(
            [
                -0.2085264286439943,
                -0.6204529817461903,
                -0.6723021740794761,
            ],
            [1.3145560385547204, 0.6417299675721124, 1.258747749584655],
            [0.10151436730832158, 0.2691203431487189],
            matrix([
                [0.7156159345185122, 0.38512144621845695, -0.5827309035273491],
                [0.6343899000558868, -0.00922540969839325, 0.7729581790258635],
                [0.2923068404438709, -0.9228197892755123, -0.2509190059585371],
            ]),
        ),
    ];
    let anchor = Point::new(0.8908948781234578, 0.2943158759111388, -1.2615793114282292);
    let old = Point::new(
        -0.10816173875928048,
        -0.01825309129860908,
        0.6265551019522275,
    );
    let length = 1.7095904528695813;
    let scene = Scene::new(obstacles.clone());
    let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
    let outcome = solver
        .solve(&scene, &anchor, &old, length, &Vector::x())
        .unwrap();
    assert_eq!(outcome.status, LinkStepStatus::Contact);
    let x = outcome.position;
    // The global answer (the reproducer's dense lattice and KKT polish): |xb - q| = 0.897914941.
    let global = Point::new(
        -0.06815720104230849,
        0.7030916864863768,
        0.09334539595561608,
    );
    assert!(
        (x - old).norm() <= 0.897914941 + 1e-9,
        "|x - q| = {} above the global 0.897914941 (the local minimum is 0.036 l worse)",
        (x - old).norm()
    );
    assert!(
        (x - global).norm() < 1e-6 * length,
        "answer {x} not the pocket's {global}"
    );
    for (j, o) in obstacles.iter().enumerate() {
        assert!(o.gauge(&x) >= 1.0 - 1e-12, "inside obstacle {j}");
    }
    // And the reference agrees, independently.
    let free = (old - anchor).normalize();
    let theta = free
        .cross(&(x - anchor))
        .norm()
        .atan2(free.dot(&(x - anchor)));
    match nearest_clear_angle(
        &obstacles,
        &anchor,
        &free,
        length,
        REFERENCE_TOLERANCE,
        2_000_000,
    ) {
        Reference::Clear { low, high } => {
            assert!(
                theta <= high + 1e-9 && theta >= low - 1e-9,
                "{theta} outside [{low}, {high}]"
            )
        }
        other => panic!("reference: {other:?}"),
    }
}

#[test]
fn link_steps_match_the_certified_reference_on_pocket_scenes() {
    let cases: usize = std::env::var("HYPERSNAKE_POCKET_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let seed: u64 = std::env::var("HYPERSNAKE_POCKET_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(17);
    let mut rng = rng(seed);
    let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
    let (mut in_pocket, mut undecided, mut worst) = (0, 0, 0.0_f64);
    for case in 0..cases {
        let (obstacles, anchor, old, length, pocket) = pocket_problem(&mut rng);
        let scene = Scene::new(obstacles.clone());
        let outcome = solver
            .solve(&scene, &anchor, &old, length, &Vector::x())
            .unwrap();
        let free = (old - anchor).normalize();
        let reference = nearest_clear_angle(
            &obstacles,
            &anchor,
            &free,
            length,
            REFERENCE_TOLERANCE,
            400_000,
        );
        let (low, high) = match (outcome.status, reference) {
            (LinkStepStatus::Infeasible, Reference::Blocked) => continue,
            (_, Reference::Undecided { low, high }) => {
                undecided += 1;
                (low, high)
            }
            (LinkStepStatus::Contact, Reference::Clear { low, high }) => (low, high),
            (status, reference) => {
                panic!("case {case}: solver {status:?}, reference {reference:?}")
            }
        };
        let x = outcome.position;
        assert!(
            ((x - anchor).norm() - length).abs() <= 1e-12 * length,
            "case {case}: length"
        );
        let theta = free
            .cross(&(x - anchor))
            .norm()
            .atan2(free.dot(&(x - anchor)));
        assert!(
            theta >= low - 1e-9,
            "case {case}: the answer's angle {theta} is below the reference's bound {low}"
        );
        for (j, o) in obstacles.iter().enumerate() {
            assert!(
                o.gauge(&x) >= 1.0 - 1e-9,
                "case {case}: inside obstacle {j}"
            );
        }
        // Worse than the reference's clear direction (`high`) by more than the bar: a miss.
        let excess = ((x - old).norm() - displacement(&anchor, &old, length, high)) / length;
        worst = worst.max(excess);
        assert!(
            excess <= AGREEMENT,
            "case {case}: {excess:e} l worse than the reference's clear direction \
             (bracket [{low}, {high}])"
        );
        if (x - pocket).norm() < 0.05 * length {
            in_pocket += 1;
        }
        if std::env::var_os("POCKET_DEBUG").is_some() {
            let pocket_clear = obstacles.iter().all(|o| o.gauge(&pocket) >= 1.0);
            let theta_p = free
                .cross(&(pocket - anchor))
                .norm()
                .atan2(free.dot(&(pocket - anchor)));
            println!("case {case}: pocket clear {pocket_clear} theta_p {theta_p:.3} answer theta {theta:.3} dist/l {:.3}", (x - pocket).norm() / length);
        }
    }
    println!(
        "{cases} pocket scenes: {in_pocket} answers at the pocket, {undecided} references \
         undecided (checked against their clear direction), worst excess {worst:e} l"
    );
    // The generator does make pockets that hold the answer.
    assert!(
        in_pocket * 10 >= cases,
        "{in_pocket} of {cases} answers at the pocket"
    );
}
