//! Whole-body clearance (links as capsules) against independent references.
//!
//! The reference distance from a segment to a superquadric uses no GJK and no support
//! function: the segment meets the obstacle when the smallest gauge along it (a convex function
//! of the segment parameter, minimised by golden section) is below 1 (the reference is then
//! negative); otherwise the distance is
//! the smallest point-to-segment distance over the obstacle's surface, sampled densely through
//! the paper's angle parametrisation and refined by golden section (2D) or a shrinking pattern
//! search (3D).

use hypersnake_tests::rng;
use hypersnake_tests::scan::{displacement, first_clear_angle};
use rand::Rng;

/// Golden-section minimum of a unimodal function on [low, high].
fn golden(mut low: f64, mut high: f64, f: impl Fn(f64) -> f64) -> (f64, f64) {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut a = high - ratio * (high - low);
    let mut b = low + ratio * (high - low);
    let (mut fa, mut fb) = (f(a), f(b));
    for _ in 0..80 {
        if fa < fb {
            high = b;
            b = a;
            fb = fa;
            a = high - ratio * (high - low);
            fa = f(a);
        } else {
            low = a;
            a = b;
            fa = fb;
            b = low + ratio * (high - low);
            fb = f(b);
        }
    }
    if fa < fb {
        (a, fa)
    } else {
        (b, fb)
    }
}

/// `|v|^e` with the sign of `v`: the paper's signed power.
fn signed_power(v: f64, e: f64) -> f64 {
    v.abs().powf(e).copysign(v)
}

macro_rules! reference_distance {
    ($hs:ident) => {
        /// Smallest gauge along the segment (convex in the parameter).
        pub fn smallest_gauge(o: &$hs::Superquadric, a: &$hs::Point, b: &$hs::Point) -> f64 {
            let gauge = |t: f64| o.gauge(&(a + (b - a) * t));
            let coarse = (0..=64)
                .map(|k| k as f64 / 64.0)
                .min_by(|x, y| gauge(*x).total_cmp(&gauge(*y)))
                .unwrap();
            let (_, g) = golden(
                (coarse - 1.0 / 64.0).max(0.0),
                (coarse + 1.0 / 64.0).min(1.0),
                gauge,
            );
            g.min(gauge(0.0)).min(gauge(1.0)).min(gauge(coarse))
        }

        fn point_segment(p: &$hs::Point, a: &$hs::Point, b: &$hs::Point) -> f64 {
            let span = b - a;
            let t = if span.norm_squared() > 0.0 {
                ((p - a).dot(&span) / span.norm_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p - (a + span * t)).norm()
        }
    };
}

mod dim2 {
    use super::*;
    use hypersnake2d::{Point, Superquadric, Vector};
    reference_distance!(hypersnake2d);

    fn surface(o: &Superquadric, phi: f64) -> Point {
        let (sin, cos) = phi.sin_cos();
        let eps = o.exponents()[0];
        let axes = o.semi_axes();
        let local = Vector::new(
            axes.x * signed_power(cos, eps),
            axes.y * signed_power(sin, eps),
        );
        o.pose() * Point::from(local)
    }

    /// Reference segment-to-obstacle distance; when they meet, a negative number (the smallest
    /// gauge along the segment minus 1).
    pub fn distance(o: &Superquadric, a: &Point, b: &Point) -> f64 {
        let gauge = smallest_gauge(o, a, b);
        if gauge < 1.0 {
            return gauge - 1.0;
        }
        const SAMPLES: usize = 4096;
        let spacing = std::f64::consts::TAU / SAMPLES as f64;
        let at = |phi: f64| point_segment(&surface(o, phi), a, b);
        let best = (0..SAMPLES)
            .map(|k| k as f64 * spacing)
            .min_by(|x, y| at(*x).total_cmp(&at(*y)))
            .unwrap();
        golden(best - spacing, best + spacing, at).1.min(at(best))
    }

    /// The reference whole-body link step: scan both arcs from the free direction for the first
    /// clear angle (steps of 2e-3 rad), bisect it with the reference distance
    /// ([`first_clear_angle`]). Returns the displacement `|x - q|` of the nearest clear end
    /// point, or None.
    pub fn brute_force(
        obstacles: &[Superquadric],
        anchor: &Point,
        old: &Point,
        length: f64,
        radius: f64,
    ) -> Option<f64> {
        let d = (old - anchor).normalize();
        let angle = first_clear_angle(2e-3, |t, side| {
            let (sin, cos) = (side * t).sin_cos();
            let u = Vector::new(cos * d.x - sin * d.y, sin * d.x + cos * d.y);
            let x = anchor + u * length;
            // With no radius only meeting matters: the gauge test alone decides.
            obstacles.iter().all(|o| {
                if radius == 0.0 {
                    smallest_gauge(o, anchor, &x) >= 1.0
                } else {
                    distance(o, anchor, &x) >= radius
                }
            })
        })?;
        Some(displacement(length, (old - anchor).norm(), angle))
    }
}

mod dim3 {
    use super::*;
    use hypersnake3d::{Point, Superquadric, Vector};
    reference_distance!(hypersnake3d);

    fn surface(o: &Superquadric, eta: f64, omega: f64) -> Point {
        let [eps1, eps2] = *o.exponents();
        let axes = o.semi_axes();
        let (se, ce) = eta.sin_cos();
        let (so, co) = omega.sin_cos();
        let ring = signed_power(ce, eps2);
        let local = Vector::new(
            axes.x * ring * signed_power(co, eps1),
            axes.y * ring * signed_power(so, eps1),
            axes.z * signed_power(se, eps2),
        );
        o.pose() * Point::from(local)
    }

    /// Reference segment-to-obstacle distance; when they meet, a negative number (the smallest
    /// gauge along the segment minus 1).
    pub fn distance(o: &Superquadric, a: &Point, b: &Point) -> f64 {
        let gauge = smallest_gauge(o, a, b);
        if gauge < 1.0 {
            return gauge - 1.0;
        }
        use std::f64::consts::{FRAC_PI_2, TAU};
        let at = |eta: f64, omega: f64| point_segment(&surface(o, eta, omega), a, b);
        let (rows, columns) = (48, 96);
        let mut best = (f64::INFINITY, 0.0, 0.0);
        for i in 0..=rows {
            let eta = -FRAC_PI_2 + std::f64::consts::PI * i as f64 / rows as f64;
            for j in 0..columns {
                let omega = TAU * j as f64 / columns as f64;
                let value = at(eta, omega);
                if value < best.0 {
                    best = (value, eta, omega);
                }
            }
        }
        // Pattern search around the best grid point: the step grows after a move and halves
        // after none, so it neither creeps along a valley nor stops early (bounded rounds).
        let (mut value, mut eta, mut omega) = best;
        let initial = TAU / columns as f64;
        let mut step = initial;
        let mut rounds = 0;
        while step > 1e-12 && rounds < 20_000 {
            rounds += 1;
            let mut moved = false;
            for (de, dw) in [
                (1.0, 0.0),
                (-1.0, 0.0),
                (0.0, 1.0),
                (0.0, -1.0),
                (1.0, 1.0),
                (-1.0, -1.0),
                (1.0, -1.0),
                (-1.0, 1.0),
            ] {
                let trial = at(eta + de * step, omega + dw * step);
                if trial < value {
                    (value, eta, omega) = (trial, eta + de * step, omega + dw * step);
                    moved = true;
                }
            }
            step = if moved {
                (2.0 * step).min(initial)
            } else {
                0.5 * step
            };
        }
        value
    }
}

/// 2D: random blocked link steps with radius 0 and with a radius; the solver's end point keeps
/// the reference distance >= r and is as near the old position as the reference's.
#[test]
fn two_dimensional_body_steps_match_the_reference() {
    use hypersnake2d::{
        link_step::{LinkStepSolver, LinkStepStatus},
        LinkStepSettings, Scene, Vector,
    };
    use hypersnake_tests::dim2::random_problem;
    let mut generator = rng(21);
    let mut worst_excess: f64 = 0.0;
    let mut worst_gap: f64 = f64::INFINITY;
    let mut solved = 0;
    let mut better = 0;
    for case in 0..200 {
        let (obstacles, anchor, old, length) = random_problem(&mut generator);
        let radius = if case % 2 == 0 {
            0.0
        } else {
            length * generator.random_range(0.01..0.2)
        };
        if obstacles
            .iter()
            .any(|o| dim2::distance(o, &anchor, &anchor) < radius)
        {
            continue; // the anchor itself is too close: not a valid whole-body problem
        }
        let scene = Scene::new(obstacles.clone());
        let settings = LinkStepSettings {
            body_radius: radius,
            ..LinkStepSettings::default()
        };
        let mut solver = LinkStepSolver::new(settings).unwrap();
        let outcome = solver
            .solve(&scene, &anchor, &old, length, &Vector::x())
            .unwrap();
        let reference = dim2::brute_force(&obstacles, &anchor, &old, length, radius);
        match (outcome.status, reference) {
            (LinkStepStatus::Infeasible, None) => continue,
            (status, reference) => {
                let Some(reference) = reference else {
                    panic!("case {case}: reference found nothing clear, solver said {status:?}");
                };
                assert!(
                    matches!(status, LinkStepStatus::Free | LinkStepStatus::Contact),
                    "case {case}: {status:?}, reference found {reference}"
                );
                let x = outcome.position;
                assert!(((x - anchor).norm() - length).abs() <= 1e-12 * length);
                for (j, o) in obstacles.iter().enumerate() {
                    let gap = dim2::distance(o, &anchor, &x) - radius;
                    worst_gap = worst_gap.min(gap);
                    assert!(
                        gap >= -1e-9,
                        "case {case}: link within {gap} of radius, obstacle {j}"
                    );
                }
                let excess = ((x - old).norm() - reference) / length;
                if excess < -1e-6 {
                    better += 1; // the reference's 2e-3 scan missed a narrow clear window
                }
                assert!(
                    excess <= 1e-6,
                    "case {case}: {excess:e} l worse than the reference"
                );
                worst_excess = worst_excess.max(excess);
                solved += 1;
            }
        }
    }
    println!("2D whole body: {solved} solved, worst excess {worst_excess:e} l, smallest gap {worst_gap:e}, {better} better than the scan");
    assert!(solved > 80);
}

/// 3D: random blocked link steps. Every answer keeps the reference distance >= r; with r = 0
/// no direction sampled inside the answer's cap (nearer in angle to the free direction) is
/// clear, up to a small miss rate (the 3D search samples directions, as the joints-mode test
/// allows too).
#[test]
fn three_dimensional_body_steps_keep_clear_and_are_locally_nearest() {
    use hypersnake3d::{
        link_step::{LinkStepSolver, LinkStepStatus},
        LinkStepSettings, Scene, Vector,
    };
    use hypersnake_tests::dim3::random_problem;
    let mut generator = rng(31);
    let (mut solved, mut misses, mut worst_gap) = (0, 0, f64::INFINITY);
    for case in 0..120 {
        let (obstacles, anchor, old, length) = random_problem(&mut generator);
        let radius = if case % 3 == 2 {
            length * generator.random_range(0.01..0.1)
        } else {
            0.0
        };
        if obstacles
            .iter()
            .any(|o| dim3::distance(o, &anchor, &anchor) < radius)
        {
            continue; // the anchor itself is too close: not a valid whole-body problem
        }
        let scene = Scene::new(obstacles.clone());
        let settings = LinkStepSettings {
            body_radius: radius,
            ..LinkStepSettings::default()
        };
        let mut solver = LinkStepSolver::new(settings).unwrap();
        let outcome = solver
            .solve(&scene, &anchor, &old, length, &Vector::x())
            .unwrap();
        if outcome.status == LinkStepStatus::Infeasible {
            continue;
        }
        assert!(
            matches!(
                outcome.status,
                LinkStepStatus::Free | LinkStepStatus::Contact
            ),
            "case {case}: {:?}",
            outcome.status
        );
        let x = outcome.position;
        assert!(((x - anchor).norm() - length).abs() <= 1e-12 * length);
        for (j, o) in obstacles.iter().enumerate() {
            let gap = dim3::distance(o, &anchor, &x) - radius;
            worst_gap = worst_gap.min(gap);
            assert!(
                gap >= -1e-9,
                "case {case}: link within {gap} of the radius of obstacle {j}"
            );
        }
        solved += 1;
        if radius > 0.0 {
            continue;
        }
        let d = (old - anchor).normalize();
        let u = (x - anchor) / length;
        let cap = d.dot(&u).clamp(-1.0, 1.0).acos() - 1e-6;
        let first = d.cross(&Vector::ith(d.iamin(), 1.0)).normalize();
        let second = d.cross(&first);
        let mut nearest_clear = f64::INFINITY;
        for _ in 0..4000 {
            // Uniform on the cap: cos(angle) uniform in [cos(cap), 1].
            let cos = 1.0 - generator.random_range(0.0..1.0) * (1.0 - cap.cos());
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let psi: f64 = generator.random_range(0.0..std::f64::consts::TAU);
            let v = d * cos + (first * psi.cos() + second * psi.sin()) * sin;
            let end = anchor + v * length;
            if obstacles
                .iter()
                .all(|o| dim3::smallest_gauge(o, &anchor, &end) >= 1.0)
            {
                nearest_clear = nearest_clear.min(d.dot(&v).clamp(-1.0, 1.0).acos());
            }
        }
        if nearest_clear.is_finite() {
            misses += 1;
            println!(
                "case {case}: a sampled direction {:.3e} rad nearer than the answer ({:.4} rad) is clear",
                cap + 1e-6 - nearest_clear,
                cap + 1e-6
            );
        }
    }
    println!("3D whole body: {solved} solved, {misses} misses, smallest gap {worst_gap:e}");
    assert!(solved > 60);
    assert!(
        misses as f64 <= 0.02 * solved as f64,
        "{misses} of {solved} cases"
    );
}

/// The paper's two scenes: with the paper's rule the segments between joints cut into the
/// obstacles; in whole-body mode with a radius every segment keeps the reference distance
/// `>= r - 1e-9` from every obstacle at every step.
macro_rules! paper_scene_whole_body {
    ($name:ident, $hs:ident, $reference:ident, $radius:expr) => {
        #[test]
        fn $name() {
            use $hs::{LinkStepSettings, Trajectory, paper_scenes::paper_experiment, query::segment_distance};
            let experiment = paper_experiment();
            let scene = &experiment.scene;
            let radius: f64 = $radius;
            let links = experiment.chain.links();
            // (steps with a segment inside an obstacle, the smallest reference clearance).
            let measure = |trajectory: &Trajectory| {
                let mut clipping = 0;
                let mut smallest = f64::INFINITY;
                for step in 1..=trajectory.steps() {
                    let mut clips = false;
                    for link in 0..links {
                        let a = trajectory.joint(step, link);
                        let b = trajectory.joint(step, link + 1);
                        for o in scene.obstacles() {
                            // The reference only where GJK says the pair is close.
                            if segment_distance(o, &a, &b, radius + 0.01).distance() > radius + 0.01 {
                                continue;
                            }
                            let reference = $reference::distance(o.as_superquadric().unwrap(), &a, &b);
                            clips |= reference < 0.0;
                            smallest = smallest.min(reference);
                        }
                    }
                    clipping += clips as usize;
                }
                (clipping, smallest)
            };
            let head_clearance = experiment
                .path
                .iter()
                .flat_map(|h| scene.obstacles().iter().map(move |o| $reference::distance(o.as_superquadric().unwrap(), h, h)))
                .fold(f64::INFINITY, f64::min);
            assert!(head_clearance > radius, "the head path passes {head_clearance} from an obstacle");

            let mut chain = experiment.chain.clone();
            let joints = chain.step_along(scene, &experiment.path).unwrap();
            let (joints_clipping, joints_smallest) = measure(&joints);

            let settings = LinkStepSettings { body_radius: radius, ..LinkStepSettings::default() };
            let mut chain = experiment.chain.clone().with_settings(settings).unwrap();
            let body = chain.step_along(scene, &experiment.path).unwrap();
            let (body_clipping, body_smallest) = measure(&body);
            let contact_steps = body.reports().iter().filter(|r| r.links_in_contact > 0).count();
            println!(
                "{}: joints only: a segment inside an obstacle at {joints_clipping} of {} steps (smallest reference distance {joints_smallest:.3e}); \
                 whole body r = {radius}: {body_clipping} steps, smallest segment clearance - r = {:.3e}, links in contact at {contact_steps} steps, \
                 link-length error {:.1e}",
                experiment.name,
                joints.steps(),
                body_smallest - radius,
                body.max_link_length_error(chain.lengths()),
            );
            assert!(joints_clipping > 0, "the paper's rule never clips: the comparison shows nothing");
            assert_eq!(body_clipping, 0);
            assert!(body_smallest >= radius - 1e-9, "segment clearance {body_smallest} < r = {radius}");
            assert!(contact_steps > 0);
            assert!(body.max_link_length_error(chain.lengths()) <= 1e-12);
        }
    };
}

paper_scene_whole_body!(
    paper_2d_scene_keeps_the_whole_body_clear,
    hypersnake2d,
    dim2,
    0.02
);
paper_scene_whole_body!(
    paper_3d_scene_keeps_the_whole_body_clear,
    hypersnake3d,
    dim3,
    0.1
);

/// Scene files choose the clearance rule and the body radius; bad values name the field.
#[test]
fn scene_files_carry_the_clearance_rule_and_radius() {
    use hypersnake2d::{scene_file::parse_scene_file, Clearance};
    let file = |settings: &str| {
        format!(
            r#"{{"dim": 2, "obstacles": [], "chain": {{"points": [[0, 0], [-1, 0]]}},
                "path": {{"points": [[0.1, 0]]}}, "settings": {settings}}}"#
        )
    };
    let body = parse_scene_file(&file(r#"{"body_radius": 0.05}"#)).unwrap();
    assert_eq!(body.chain.settings().clearance, Clearance::Body);
    assert_eq!(body.chain.settings().body_radius, 0.05);
    let joints = parse_scene_file(&file(r#"{"clearance": "joints"}"#)).unwrap();
    assert_eq!(joints.chain.settings().clearance, Clearance::Joints);
    let error = parse_scene_file(&file(r#"{"body_radius": -1}"#))
        .unwrap_err()
        .to_string();
    assert!(error.contains("body_radius"), "{error}");
    let error = parse_scene_file(&file(r#"{"clearance": "skin"}"#))
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("clearance") || error.contains("skin"),
        "{error}"
    );
}

/// An anchor within GJK's noise of the body radius (found by the Python shape tests: a body
/// wrapping round a circle; by the reference it is 9e-12 clear of the radius): GJK's certified
/// distance of every segment from it dips below the radius, yet half the directions are clear.
/// The step must find the nearest one, not report infeasible, and report its clearance as the
/// reference finds it.
#[test]
fn an_anchor_at_the_body_radius_to_rounding_is_not_infeasible() {
    use hypersnake2d::{
        link_step::{LinkStepSolver, LinkStepStatus},
        LinkStepSettings, Point, Scene, Superquadric, Vector,
    };
    let circle = Superquadric::superellipse(Point::new(1.0, 0.0), 0.0, [0.3, 0.3], 1.0).unwrap();
    let scene = Scene::new(vec![circle]);
    let anchor = Point::new(1.1895136433090807, 0.29425257688955325);
    let old = Point::new(1.0908726669928714, 0.34205878847747656);
    let settings = LinkStepSettings {
        body_radius: 0.05,
        ..LinkStepSettings::default()
    };
    let mut solver = LinkStepSolver::new(settings).unwrap();
    let outcome = solver
        .solve(&scene, &anchor, &old, 0.08, &Vector::x())
        .unwrap();
    let x = outcome.position;
    let gap = dim2::distance(&circle, &anchor, &x) - 0.05;
    println!(
        "status {:?}, gap {gap:e}, |x - q| {}",
        outcome.status,
        (x - old).norm()
    );
    assert_eq!(outcome.status, LinkStepStatus::Contact);
    // Were every direction to look blocked, the step would be solved again with the radius
    // lowered by twice GJK's noise (1e-7 r + 1e-9 l): never further inside than that.
    let noise = 1e-7 * 0.05 + 1e-9 * 0.08;
    assert!(gap >= -2.0 * noise - 1e-15, "gap {gap:e}");
    assert!(
        (outcome.clearance - gap).abs() <= 1e-11,
        "the outcome reports clearance {:e}, the reference {gap:e}",
        outcome.clearance
    );
    assert!(((x - anchor).norm() - 0.08).abs() < 1e-12);
    let reference = dim2::brute_force(&[circle], &anchor, &old, 0.08, 0.05).unwrap();
    let excess = ((x - old).norm() - reference) / 0.08;
    assert!(excess <= 1e-6, "{excess:e} l worse than the scan");
}
