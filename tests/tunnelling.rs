//! No tunnelling: a head step long enough to carry a joint or a link across a thin wall is split
//! into sub-steps. The reference is the same motion with the head path itself sampled finely
//! (each sample an ordinary unsplit step, none longer than the wall is thick).

use hypersnake2d::{Chain, LinkStepSettings, Obstacle, Point, Scene, Superquadric, Vector};

/// One link from (0, 0) to (1, 0) whose head is dragged straight down to (0, -2.2) in one step:
/// 22 times the thickness of the wall, which stands at x = 0.5 between `bottom` and `top`.
fn scenario(bottom: f64, top: f64, settings: LinkStepSettings) -> (Scene, Chain, Point) {
    let centre = Point::new(0.5, 0.5 * (bottom + top));
    let wall = Superquadric::superellipse(centre, 0.0, [0.05, 0.5 * (top - bottom)], 0.2).unwrap();
    let chain = Chain::from_points(vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)])
        .unwrap()
        .with_settings(settings)
        .unwrap();
    (Scene::new(vec![wall]), chain, Point::new(0.0, -2.2))
}

/// Whether the straight move from `from` to `to` passes through the wall (sampled densely):
/// through its inner part (gauge < 0.9), not along its surface, where a move sliding along a
/// face runs at gauge 1 up to rounding, or dips by its sagitta on a curved part.
fn crosses(scene: &Scene, from: &Point, to: &Point) -> bool {
    let wall = &scene.obstacles()[0];
    (0..=10_000).any(|k| wall.gauge(&(from + (to - from) * (k as f64 / 1e4))) < 0.9)
}

/// The follower after the head path sampled in 4096 unsplit steps, checking that no sample's
/// move of the follower crosses the wall.
fn finely_sampled(scene: &Scene, chain: &Chain, head: &Point) -> Point {
    let mut fine = chain.clone().with_max_substeps(1).unwrap();
    let start = fine.positions()[0];
    let mut previous = fine.positions()[1];
    for k in 1..=4096 {
        let target = start + (head - start) * (k as f64 / 4096.0);
        assert_eq!(fine.step(scene, &target).unwrap().substeps, 1);
        let next = fine.positions()[1];
        assert!(
            !crosses(scene, &previous, &next),
            "fine step {k} crosses the wall"
        );
        previous = next;
    }
    previous
}

/// Paper rule (joints only): the wall stands between head and follower; unsplit, the follower
/// jumps across it; split, it slides down the wall on its own side, as the finely
/// sampled path does.
#[test]
fn a_joint_does_not_jump_across_a_thin_wall() {
    let (scene, chain, head) = scenario(-1.5, 0.5, LinkStepSettings::paper());
    let mut unsplit = chain.clone().with_max_substeps(1).unwrap();
    let before = unsplit.positions()[1];
    assert_eq!(unsplit.step(&scene, &head).unwrap().substeps, 1);
    let jumped = unsplit.positions()[1];
    assert!(!scene.obstacles()[0].contains(&jumped));
    assert!(
        crosses(&scene, &before, &jumped),
        "the unsplit step should tunnel"
    );

    let mut split = chain.clone();
    let report = split.step(&scene, &head).unwrap();
    let end = split.positions()[1];
    let reference = finely_sampled(&scene, &chain, &head);
    println!(
        "joints: one step of 2.2 split into {} sub-steps, follower at {end}, {:.3e} from the fine path (unsplit: {:.3e})",
        report.substeps,
        (end - reference).norm(),
        (jumped - reference).norm()
    );
    assert!(report.substeps > 1 && report.substeps < 1024);
    assert_eq!(split.steps_taken(), 1);
    assert!(end.x > 0.5, "follower at {end}: through the wall");
    assert!((end - reference).norm() < 0.05);
    assert!((jumped - reference).norm() > 0.1);
}

/// Whole body: the wall stands below the link; unsplit, the link's far end sweeps through it;
/// split, the link swings over the wall's top, as the finely sampled path does.
#[test]
fn a_link_does_not_sweep_through_a_thin_wall() {
    let (scene, chain, head) = scenario(-3.0, -0.2, LinkStepSettings::default());
    let mut unsplit = chain.clone().with_max_substeps(1).unwrap();
    let before = unsplit.positions()[1];
    unsplit.step(&scene, &head).unwrap();
    let swept = unsplit.positions()[1];
    assert!(
        crosses(&scene, &before, &swept),
        "the unsplit step should tunnel"
    );

    let mut split = chain.clone();
    let report = split.step(&scene, &head).unwrap();
    let end = split.positions()[1];
    let reference = finely_sampled(&scene, &chain, &head);
    println!(
        "whole body: one step of 2.2 split into {} sub-steps, follower at {end}, {:.3e} from the fine path (unsplit: {:.3e})",
        report.substeps,
        (end - reference).norm(),
        (swept - reference).norm()
    );
    assert!(report.substeps > 1 && report.substeps < 1024);
    assert!((end - reference).norm() < 0.05);
    assert!((swept - reference).norm() > 0.2);
}

#[test]
fn sub_steps_are_bounded_and_reported() {
    let (scene, chain, head) = scenario(-1.5, 0.5, LinkStepSettings::paper());
    let mut capped = chain.with_max_substeps(4).unwrap();
    assert_eq!(capped.step(&scene, &head).unwrap().substeps, 4);
    assert!(
        Chain::from_points(vec![Point::origin(), Point::new(1.0, 0.0)])
            .unwrap()
            .with_max_substeps(0)
            .is_err()
    );
}

/// The chain's states after each of `pieces` sub-steps towards `head`, replayed as unsplit
/// steps to the sub-steps' head positions (as `Chain::step` places them), the start first.
fn sub_states(scene: &Scene, chain: &Chain, head: &Point, pieces: u32) -> Vec<Vec<Point>> {
    let mut replay = chain.clone().with_max_substeps(1).unwrap();
    let start = replay.positions()[0];
    let mut states = vec![replay.positions().to_vec()];
    for piece in 1..=pieces {
        let target = if piece == pieces {
            *head
        } else {
            start + (head - start) * (piece as f64 / pieces as f64)
        };
        replay.step(scene, &target).unwrap();
        states.push(replay.positions().to_vec());
    }
    states
}

/// Which bound on a sampled point's depth [`deep_sweeps`] takes.
#[derive(Clone, Copy, PartialEq)]
enum Bound {
    /// A lower bound, to show a motion deep: the largest `d` for which the 64 points at `d`
    /// around the point are inside (their polygon is, and so the disc of radius
    /// `d cos(pi/64)`), by bisection.
    AtLeast,
    /// An upper bound, to show a motion shallow: the distance to the nearest of the surface
    /// points of [`surface_points`] (the point is no deeper than that).
    AtMost,
}

/// The depth of `point` in `obstacle` (0 outside), bounded as `bound` says, from gauges and
/// surface points only: neither the support function nor the guard.
fn depth(obstacle: &Obstacle, surface: &[Point], point: &Point, bound: Bound) -> f64 {
    if obstacle.gauge(point) >= 1.0 {
        return 0.0;
    }
    match bound {
        Bound::AtMost => surface
            .iter()
            .map(|s| (s - point).norm())
            .fold(f64::INFINITY, f64::min),
        Bound::AtLeast => {
            let around = |d: f64| {
                (0..64).all(|k| {
                    let angle = std::f64::consts::TAU * k as f64 / 64.0;
                    obstacle.gauge(&(point + Vector::new(angle.cos(), angle.sin()) * d)) < 1.0
                })
            };
            let (mut inside, mut outside) = (0.0, 10.0);
            for _ in 0..50 {
                let middle = 0.5 * (inside + outside);
                if around(middle) {
                    inside = middle;
                } else {
                    outside = middle;
                }
            }
            inside * (std::f64::consts::PI / 64.0).cos()
        }
    }
}

/// Points on the obstacle's surface no further than 5e-4 apart: the rays from the centre at
/// 4,000 angles, more where their surface points are further apart than that (near the ends
/// of a thin obstacle, where a small turn of the ray moves its point far).
fn surface_points(obstacle: &Obstacle) -> Vec<Point> {
    let at = |angle: f64| {
        obstacle
            .surface_point(&Vector::new(angle.cos(), angle.sin()))
            .unwrap()
    };
    let mut points = Vec::new();
    let mut pending = Vec::new();
    for k in 0..4000 {
        let step = std::f64::consts::TAU / 4000.0;
        pending.push((k as f64 * step, (k + 1) as f64 * step));
        while let Some((from, to)) = pending.pop() {
            let (a, b) = (at(from), at(to));
            if (b - a).norm() > 5e-4 && to - from > 1e-12 {
                let middle = 0.5 * (from + to);
                pending.push((middle, to));
                pending.push((from, middle));
            } else {
                points.push(a);
            }
        }
    }
    points
}

/// Every link's motion between consecutive states against every obstacle, by dense sampling
/// of the swept motion (the joints rule: of the follower joint): the motions (piece, link,
/// obstacle, depth) that reach, by `bound`, half the obstacle's inradius plus half the body
/// radius into the obstacle grown by the radius. Points outside the obstacle are taken as no
/// deeper than the radius (below the limit: the radii here are smaller than the inradii).
fn deep_sweeps(
    scene: &Scene,
    states: &[Vec<Point>],
    settings: &LinkStepSettings,
    bound: Bound,
) -> Vec<(usize, usize, usize, f64)> {
    let body = settings.clearance == hypersnake2d::Clearance::Body;
    let radius = if body { settings.body_radius } else { 0.0 };
    let surfaces: Vec<Vec<Point>> = scene.obstacles().iter().map(surface_points).collect();
    let mut deep = Vec::new();
    for (piece, pair) in states.windows(2).enumerate() {
        for link in 0..pair[0].len() - 1 {
            let (a0, x0, a1, x1) = if body {
                (
                    pair[0][link],
                    pair[0][link + 1],
                    pair[1][link],
                    pair[1][link + 1],
                )
            } else {
                let (x0, x1) = (pair[0][link + 1], pair[1][link + 1]);
                (x0, x0, x1, x1)
            };
            let across = if body { 40 } else { 0 };
            let lower = a0.inf(&x0).inf(&a1).inf(&x1);
            let upper = a0.sup(&x0).sup(&a1).sup(&x1);
            for (index, obstacle) in scene.obstacles().iter().enumerate() {
                assert!(radius < obstacle.inradius());
                let aabb = obstacle.aabb();
                if (0..2).any(|i| aabb.mins[i] > upper[i] || aabb.maxs[i] < lower[i]) {
                    continue;
                }
                let limit = 0.5 * (obstacle.inradius() + radius);
                let mut deepest: f64 = 0.0;
                for i in 0..=200 {
                    let s = i as f64 / 200.0;
                    let (a, x) = (a0 + (a1 - a0) * s, x0 + (x1 - x0) * s);
                    for j in 0..=across {
                        let lambda = if across == 0 {
                            1.0
                        } else {
                            j as f64 / across as f64
                        };
                        let point = a + (x - a) * lambda;
                        if obstacle.gauge(&point) < 1.0 {
                            let d = radius + depth(obstacle, &surfaces[index], &point, bound);
                            deepest = deepest.max(d);
                        }
                    }
                }
                if deepest >= limit {
                    deep.push((piece, link, index, deepest));
                }
            }
        }
    }
    deep
}

/// A thin wall inside a field of small obstacles near the body, but kept off its way (clear of
/// every state of the finely sampled motion by 0.15): the step splits as it does without the
/// field (the guard judges each link by the obstacles near its own motion), ends where it ends
/// without the field, and no link's motion between two of its sub-states reaches half-way
/// into any obstacle (dense sampling), where the unsplit step carries a link across the wall.
#[test]
fn a_thin_wall_inside_a_cluttered_field_is_still_caught() {
    for (bottom, top, settings) in [
        (-1.5, 0.5, LinkStepSettings::paper()),
        (-3.0, -0.2, LinkStepSettings::default()),
        (
            -3.0,
            -0.2,
            LinkStepSettings {
                body_radius: 0.01,
                ..LinkStepSettings::default()
            },
        ),
    ] {
        let (wall_scene, chain, head) = scenario(bottom, top, settings);
        // The fine motion's states, to keep the field off the body's way.
        let mut fine = chain.clone().with_max_substeps(1).unwrap();
        let start = fine.positions()[0];
        let mut fine_states = vec![fine.positions().to_vec()];
        for k in 1..=512 {
            fine.step(&wall_scene, &(start + (head - start) * (k as f64 / 512.0)))
                .unwrap();
            fine_states.push(fine.positions().to_vec());
        }
        let distance_to_way = |p: &Point| {
            fine_states
                .iter()
                .map(|state| {
                    let (a, b) = (state[0], state[1]);
                    let t = ((p - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
                    (p - (a + (b - a) * t)).norm()
                })
                .fold(f64::INFINITY, f64::min)
        };
        let mut rng = hypersnake_tests::rng(23);
        let mut obstacles = wall_scene.obstacles().to_vec();
        while obstacles.len() < 300 {
            use rand::Rng;
            let centre = Point::new(rng.random_range(-2.0..3.0), rng.random_range(-3.5..1.5));
            let size = rng.random_range(0.01..0.04);
            let angle = rng.random_range(0.0..3.0);
            let grain = Superquadric::superellipse(
                centre,
                angle,
                [size, 1.5 * size],
                rng.random_range(0.3..1.0),
            )
            .unwrap();
            let wall = wall_scene.obstacles()[0].as_superquadric().unwrap();
            if distance_to_way(&centre) > 0.15 + 1.5 * size && wall.gauge(&centre) > 1.5 {
                obstacles.push(grain.into());
            }
        }
        let field = Scene::new(obstacles);

        let mut unsplit = chain.clone().with_max_substeps(1).unwrap();
        unsplit.step(&field, &head).unwrap();
        let jumped = sub_states(&field, &chain, &head, 1);
        assert!(
            deep_sweeps(&field, &jumped, &settings, Bound::AtLeast)
                .iter()
                .any(|&(_, _, obstacle, _)| obstacle == 0),
            "the unsplit step should carry the link across the wall"
        );

        let mut alone = chain.clone();
        let alone_report = alone.step(&wall_scene, &head).unwrap();
        let mut guarded = chain.clone();
        let report = guarded.step(&field, &head).unwrap();
        println!(
            "{:?} r = {}: {} sub-steps in the field, {} without it",
            settings.clearance, settings.body_radius, report.substeps, alone_report.substeps
        );
        assert!(report.substeps > 1 && report.substeps < 1024);
        assert_eq!(report.substeps, alone_report.substeps);
        assert_eq!(guarded.positions(), alone.positions());
        let states = sub_states(&field, &chain, &head, report.substeps);
        assert_eq!(states.last().unwrap().as_slice(), guarded.positions());
        let deep = deep_sweeps(&field, &states, &settings, Bound::AtMost);
        assert!(
            deep.is_empty(),
            "deep sweeps (piece, link, obstacle, depth): {deep:?}"
        );
    }
}

/// The largest move of link `link`'s swept motion (joints rule: of its follower) between two
/// states.
fn sweep_move(from: &[Point], to: &[Point], link: usize, body: bool) -> f64 {
    let follower = (to[link + 1] - from[link + 1]).norm();
    if body {
        follower.max((to[link] - from[link]).norm())
    } else {
        follower
    }
}

/// Random fields of thin walls and small obstacles, random long head moves, both rules: no
/// link's motion between two sub-states of a guarded step reaches half-way into any obstacle
/// (dense sampling, upper bound), except moves that splitting does not shrink, which the
/// guard leaves whole by design: each such move is checked on the same step made with 16
/// times as many sub-steps (replayed unsplit), where one of them still carries that link at
/// least half as far: a jump of the link step's answer, not a motion that splitting shrinks. Unsplit, the same steps carry links deep into obstacles.
#[test]
fn guarded_steps_do_not_tunnel_through_random_fields() {
    use rand::Rng;
    let mut rng = hypersnake_tests::rng(29);
    let (mut cases, mut split, mut jumps, mut unsplit_deep) = (0, 0, 0, 0);
    while cases < 240 {
        let settings = if cases % 2 == 0 {
            LinkStepSettings::paper()
        } else {
            LinkStepSettings::default()
        };
        let body = settings.clearance == hypersnake2d::Clearance::Body;
        let mut obstacles = Vec::new();
        for k in 0..40 {
            let centre = Point::new(rng.random_range(-2.5..2.5), rng.random_range(-2.5..2.5));
            let angle = rng.random_range(0.0..3.2);
            let (axes, eps) = if k < 4 {
                // A thin wall.
                (
                    [rng.random_range(0.02..0.06), rng.random_range(0.3..1.0)],
                    rng.random_range(0.1..0.5),
                )
            } else {
                (
                    [rng.random_range(0.03..0.15), rng.random_range(0.03..0.15)],
                    rng.random_range(0.2..1.0),
                )
            };
            obstacles.push(Superquadric::superellipse(centre, angle, axes, eps).unwrap());
        }
        let scene = Scene::new(obstacles);
        let angle: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let direction = Vector::new(angle.cos(), angle.sin());
        let start = Point::new(rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5));
        let chain = Chain::straight(start, direction, 2.5, 5)
            .unwrap()
            .with_settings(settings)
            .unwrap();
        if chain.check_clear(&scene).is_err() {
            continue;
        }
        let turn: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let head = start + Vector::new(turn.cos(), turn.sin()) * rng.random_range(0.5..2.5);
        // A head path through an obstacle cannot be followed in sub-steps (the step is made
        // whole): nothing to guard.
        if (0..=1000).any(|k| {
            let point = start + (head - start) * (k as f64 / 1000.0);
            scene.obstacles().iter().any(|o| o.gauge(&point) < 1.0)
        }) {
            continue;
        }
        let mut guarded = chain.clone();
        let Ok(report) = guarded.step(&scene, &head) else {
            continue;
        };
        if report.substeps >= 256 {
            continue;
        }
        cases += 1;
        split += usize::from(report.substeps > 1);
        let states = sub_states(&scene, &chain, &head, report.substeps);
        assert_eq!(states.last().unwrap().as_slice(), guarded.positions());
        unsplit_deep += usize::from(
            !deep_sweeps(
                &scene,
                &sub_states(&scene, &chain, &head, 1),
                &settings,
                Bound::AtLeast,
            )
            .is_empty(),
        );
        let deep = deep_sweeps(&scene, &states, &settings, Bound::AtMost);
        if deep.is_empty() {
            continue;
        }
        let finer = sub_states(&scene, &chain, &head, 16 * report.substeps);
        for &(piece, link, obstacle, depth) in &deep {
            let coarse = sweep_move(&states[piece], &states[piece + 1], link, body);
            let fine = (16 * piece..16 * piece + 16)
                .map(|k| sweep_move(&finer[k], &finer[k + 1], link, body))
                .fold(0.0, f64::max);
            assert!(
                fine >= 0.5 * coarse,
                "case {cases}: link {link} reaches {depth} into obstacle {obstacle} in sub-step {piece} of {}, moving {coarse}; split 16 times finer, {fine}",
                report.substeps
            );
            jumps += 1;
        }
    }
    println!(
        "{cases} guarded steps: {split} split, {jumps} deep moves left whole as jumps; unsplit, {unsplit_deep} reach half-way into an obstacle"
    );
    assert!(
        split > 20 && unsplit_deep > 20,
        "split {split}, unsplit deep {unsplit_deep}"
    );
}
