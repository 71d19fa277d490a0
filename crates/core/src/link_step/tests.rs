use super::arc::{uncertified_before_exit, Arc, Exit, GAUGE_TOLERANCE};

use super::*;
use crate::math::Isometry;
use crate::random_geometry::{random_rotation, random_unit};
use crate::Superquadric;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Random convex obstacles about the origin: superquadrics over the whole exponent range,
/// balls, boxes, capsules and hulls.
fn random_obstacle(rng: &mut ChaCha8Rng) -> Obstacle {
    random_obstacle_about(rng, &Point::origin())
}

/// [`random_obstacle`] about `point` instead of the origin.
fn random_obstacle_about(rng: &mut ChaCha8Rng, point: &Point) -> Obstacle {
    let centre = point + Vector::from_fn(|_, _| rng.random_range(-0.5..0.5));
    match rng.random_range(0..5) {
        0 | 1 => {
            let semi_axes = Vector::from_fn(|_, _| rng.random_range(0.1..1.5));
            let exponents = [(); crate::math::DIM - 1].map(|_| rng.random_range(0.1..=1.0));
            let pose = Isometry::from_parts(centre.coords.into(), random_rotation(rng));
            Superquadric::new(pose, semi_axes, exponents)
                .unwrap()
                .into()
        }
        2 => Obstacle::ball(centre, rng.random_range(0.1..1.5)).unwrap(),
        3 => Obstacle::cuboid(
            Isometry::from_parts(centre.coords.into(), random_rotation(rng)),
            Vector::from_fn(|_, _| rng.random_range(0.1..1.5)),
        )
        .unwrap(),
        _ => {
            let end = centre + random_unit(rng) * rng.random_range(0.1..1.5);
            Obstacle::capsule(centre, end, rng.random_range(0.1..0.8)).unwrap()
        }
    }
}

#[test]
fn the_direction_gauge_bound_is_an_upper_bound_within_a_factor_of_two() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20_000 {
        let obstacle = random_obstacle(&mut rng);
        let direction = random_unit(&mut rng) * rng.random_range(1e-3..1e3);
        let exact = obstacle.gauge_of_direction(&direction);
        let bound = obstacle.gauge_of_direction_bound(&direction);
        assert!(
            bound >= exact * (1.0 - 1e-15),
            "{bound} < {exact} for {obstacle:?}"
        );
        assert!(
            bound <= 2.0 * exact,
            "{bound} > 2 x {exact} for {obstacle:?}"
        );
    }
}

/// A random arc of a random link's sphere of reach and one to four random obstacles, the
/// first about the arc's start, the others along it: None unless the arc starts blocked and
/// the anchor is clear.
fn random_blocked_arc(rng: &mut ChaCha8Rng) -> Option<(Arc, Vec<Obstacle>)> {
    let length = rng.random_range(0.2..3.0);
    let start = random_unit(rng);
    let mut turn = random_unit(rng);
    turn -= start * start.dot(&turn);
    if turn.norm() < 1e-3 {
        return None;
    }
    let arc = Arc::new(Point::origin(), length, start, turn.normalize());
    let mut obstacles = vec![random_obstacle_about(rng, &arc.point(0.0))];
    for _ in 0..rng.random_range(0..=3) {
        let along = arc.point(rng.random_range(0.1..2.5));
        obstacles.push(random_obstacle_about(rng, &along));
    }
    let blocked = |point: &Point| obstacles.iter().any(|o| o.gauge(point) < 1.0);
    (blocked(&arc.point(0.0)) && !blocked(&arc.anchor)).then_some((arc, obstacles))
}

/// `first_exit` against dense sampling, on arcs from inside one obstacle past up to three
/// more strewn along the arc (overlapping, or with gaps between them): the walk's exit is
/// clear of every obstacle, no sampled point before it is clear (the walk jumps over no
/// clear stretch), and the gradient it hands back is the exited obstacle's.
#[test]
fn the_first_exit_is_clear_and_no_clear_point_comes_before_it() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
    let mut walks = 0;
    while walks < 1_500 {
        let Some((arc, obstacles)) = random_blocked_arc(&mut rng) else {
            continue;
        };
        let blocked = |point: &Point| obstacles.iter().any(|o| o.gauge(point) < 1.0);
        solver.candidates = (0..obstacles.len() as u32).collect();
        let mut iterations = 0;
        let (exit, gradient) = solver.first_exit(
            &obstacles,
            &arc,
            std::f64::consts::PI,
            None,
            None,
            &mut iterations,
        );
        let Exit::Clear { t, obstacle } = exit else {
            continue;
        };
        walks += 1;
        let exit_point = arc.point(t);
        for (index, o) in obstacles.iter().enumerate() {
            let gauge = o.gauge(&exit_point);
            assert!(
                gauge >= 1.0 - GAUGE_TOLERANCE,
                "exit {t} inside obstacle {index} (gauge {gauge})"
            );
        }
        let samples = 20_000;
        for k in 0..samples {
            let s = t * k as Real / samples as Real;
            assert!(
                blocked(&arc.point(s)),
                "clear at {s}, before the exit {t}, of {obstacles:?}"
            );
        }
        if let Some(gradient) = gradient {
            let expected = obstacles[obstacle as usize]
                .gauge_and_gradient(&exit_point)
                .1;
            assert_eq!(gradient, expected, "the exit's gradient");
        }
    }
}

/// 3D: the cap certificates against dense sampling: on random caps about random blocked free
/// directions (one to four obstacles about the free point), whenever `certify_cap` or
/// `certify_by_one` calls a cap blocked, no sampled direction of it is clear; and whenever
/// `certify_cap` hands back a direction, it is clear and inside the cap. Both verdicts come
/// up often enough for the test to mean something.
#[cfg(feature = "dim3")]
#[test]
fn a_certified_cap_holds_no_clear_direction() {
    use super::cap_certificate::{certify_cap, CapScratch, CapVerdict, PolarFrame};
    use super::one_cover::certify_by_one;
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let mut solver = LinkStepSolver::new(LinkStepSettings::paper()).unwrap();
    let mut scratch = CapScratch::default();
    let (mut blocked, mut clear, mut by_one) = (0, 0, 0);
    let mut tried = 0;
    while blocked < 300 || clear < 300 {
        tried += 1;
        assert!(
            tried < 100_000,
            "too few verdicts: {blocked} blocked, {clear} clear"
        );
        let length = rng.random_range(0.2..3.0);
        let free = random_unit(&mut rng);
        let anchor = Point::origin();
        let free_point = anchor + free * length;
        let mut obstacles = vec![random_obstacle_about(&mut rng, &free_point)];
        for _ in 0..rng.random_range(0..=3) {
            obstacles.push(random_obstacle_about(&mut rng, &free_point));
        }
        let inside = |point: &Point| obstacles.iter().any(|o| o.gauge(point) < 1.0 - 1e-12);
        if inside(&anchor) || !inside(&free_point) {
            continue;
        }
        solver.candidates = (0..obstacles.len() as u32).collect();
        let model = JointModel {
            solver: &solver,
            obstacles: &obstacles,
            start: free,
            at_start: None,
            last_exit: std::cell::Cell::new(None),
        };
        let frame = PolarFrame::new(anchor, length, free);
        let angle = rng.random_range(0.01..1.5);
        let psi = rng.random_range(0.0..std::f64::consts::TAU);
        let samples_blocked = || {
            // A polar grid over the cap, denser near the rim.
            (0..=60).all(|i| {
                let theta = angle * (1.0 - (i as Real / 60.0).powi(2));
                (0..240).all(|j| {
                    let psi = std::f64::consts::TAU * j as Real / 240.0;
                    let (sin, cos) = theta.sin_cos();
                    let direction = free * cos + frame.horizontal(psi) * sin;
                    inside(&(anchor + direction * length))
                })
            })
        };
        let hint = rng.random_range(0..obstacles.len() as u32);
        if angle < 1.5 && certify_by_one(&model, &frame, angle, psi, hint, &mut scratch) {
            by_one += 1;
            assert!(
                samples_blocked(),
                "certify_by_one: a clear direction within {angle}"
            );
        }
        match certify_cap(&model, &frame, angle, psi, hint, 50_000, &mut scratch) {
            CapVerdict::Blocked => {
                blocked += 1;
                assert!(
                    samples_blocked(),
                    "certify_cap: a clear direction within {angle}"
                );
            }
            CapVerdict::ClearAt(direction) => {
                clear += 1;
                assert!(
                    !inside(&(anchor + direction * length)),
                    "a blocked 'clear' direction"
                );
                assert!(
                    frame.polar_angle(&direction) <= angle + 1e-12,
                    "outside the cap"
                );
            }
            CapVerdict::Exhausted => panic!("the budget ran out"),
        }
    }
    assert!(by_one > 30, "certify_by_one certified only {by_one} caps");
}

/// `uncertified_before_exit` against dense sampling: every sampled point of the arc from the
/// inside end up to the uncertified stretch is inside the obstacle.
#[test]
fn the_exit_certificate_never_covers_a_clear_point() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let (mut certified, mut tried) = (0, 0);
    while certified < 3_000 {
        tried += 1;
        assert!(
            tried < 1_000_000,
            "too few certificates to test: {certified}"
        );
        let obstacle = random_obstacle(&mut rng);
        let length = rng.random_range(0.2..3.0);
        // An arc from a point inside the obstacle; the anchor anywhere outside.
        let inside_point = obstacle.centre() + random_unit(&mut rng) * rng.random_range(0.0..0.5);
        if obstacle.gauge(&inside_point) >= 1.0 {
            continue;
        }
        let start = random_unit(&mut rng);
        let anchor = inside_point - start * length;
        if obstacle.gauge(&anchor) < 1.0 {
            continue;
        }
        let mut turn = random_unit(&mut rng);
        turn -= start * start.dot(&turn);
        if turn.norm() < 1e-3 {
            continue;
        }
        let arc = Arc::new(anchor, length, start, turn.normalize());
        // The first sampled clear point, then points just around the exit.
        let samples = 400;
        let Some(k) = (1..=samples)
            .find(|&k| obstacle.gauge(&arc.point(k as Real * 1.5 / samples as Real)) >= 1.0)
        else {
            continue;
        };
        let outside = k as Real * 1.5 / samples as Real + rng.random_range(0.0..0.01);
        let gauge_outside = obstacle.gauge(&arc.point(outside));
        let inside = rng.random_range(0.0..outside);
        let gauge_inside = obstacle.gauge(&arc.point(inside));
        if gauge_inside >= 1.0 || gauge_outside < 1.0 {
            continue;
        }
        let uncertified = uncertified_before_exit(
            &obstacle,
            length,
            gauge_inside,
            gauge_outside,
            outside - inside,
        );
        let end = outside - uncertified;
        // Only a certificate that reaches past the inside end claims anything.
        if end <= inside || end.is_nan() {
            continue;
        }
        certified += 1;
        for j in 0..=1_000 {
            let t = inside + (end - inside) * j as Real / 1_000.0;
            let gauge = obstacle.gauge(&arc.point(t));
            assert!(
                gauge < 1.0 + 1e-12,
                "clear at {t} in [{inside}, {end}] (gauge {gauge}) of {obstacle:?}"
            );
        }
    }
}
