//! 3D link steps against balls, whose blocked directions form a spherical cap (the solver
//! answers them in closed form), checked against the dense brute force of `tests/support` with
//! an independent clearance test: a joint is clear of a ball when it is at least the radius
//! from the centre, a segment when its nearest point to the centre is at least the radius plus
//! the body's.

use hypersnake3d::{
    link_step::{LinkStepSolver, LinkStepStatus},
    Clearance, LinkStepSettings, Obstacle, Point, Rotation, Scene, Superquadric, Vector,
};
use hypersnake_tests::dim3::brute_force_with;
use hypersnake_tests::random::{random_link, random_unit};
use hypersnake_tests::rng;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

const CASES: usize = 1_500;

/// The distance from `centre` to the segment from `a` to `b`.
fn segment_distance(centre: &Point, a: &Point, b: &Point) -> f64 {
    let span = b - a;
    let t = ((centre - a).dot(&span) / span.norm_squared()).clamp(0.0, 1.0);
    (a + span * t - centre).norm()
}

/// A blocked link step among one to three balls, the first holding the free point, each a
/// ball obstacle or a superquadric with unit exponents and equal semi-axes (the same set):
/// (balls as centre and radius, the scene's obstacles, anchor, old position, length).
fn random_ball_problem(
    rng: &mut ChaCha8Rng,
    body_radius: f64,
) -> (Vec<(Point, f64)>, Vec<Obstacle>, Point, Point, f64) {
    loop {
        let (length, anchor, d, old) = random_link::<3>(rng);
        let free = anchor + d * length;
        let count = rng.random_range(1..=3);
        let mut balls = Vec::new();
        for k in 0..count {
            let radius = length * rng.random_range(0.1..1.5);
            let centre = if k == 0 {
                free + random_unit(rng) * (radius * rng.random_range(0.0..0.9))
            } else {
                anchor + random_unit(rng) * length * rng.random_range(0.6..1.4)
            };
            balls.push((centre, radius));
        }
        let anchor_clear = balls
            .iter()
            .all(|(c, r)| (anchor - c).norm() > r + body_radius + 1e-6 * length);
        if !anchor_clear {
            continue;
        }
        let obstacles = balls
            .iter()
            .map(|&(centre, radius)| {
                if rng.random_bool(0.5) {
                    Obstacle::ball(centre, radius).unwrap()
                } else {
                    let rotation = Rotation::from_scaled_axis(random_unit(rng) * 2.0);
                    Superquadric::superellipsoid(centre, rotation, [radius; 3], [1.0, 1.0])
                        .unwrap()
                        .into()
                }
            })
            .collect();
        return (balls, obstacles, anchor, old, length);
    }
}

/// Runs `CASES` problems with `settings`; panics where an answer is not clear or the brute
/// force finds a clear direction nearer by more than 1e-6 l; returns the statuses seen.
fn check_against_brute_force(settings: LinkStepSettings, seed: u64) -> Vec<LinkStepStatus> {
    let radius = settings.body_radius;
    let mut solver = LinkStepSolver::new(settings).unwrap();
    let mut generator = rng(seed);
    let mut statuses = Vec::new();
    for case in 0..CASES {
        let (balls, obstacles, anchor, old, length) = random_ball_problem(&mut generator, radius);
        let scene = Scene::new(obstacles);
        let outcome = solver
            .solve(&scene, &anchor, &old, length, &Vector::x())
            .unwrap();
        statuses.push(outcome.status);
        let clear = |end: &Point, slack: f64| match settings.clearance {
            Clearance::Joints => balls.iter().all(|(c, r)| (end - c).norm() >= r - slack),
            Clearance::Body => balls
                .iter()
                .all(|(c, r)| segment_distance(c, &anchor, end) >= r + radius - slack),
        };
        let reference = brute_force_with(&anchor, &old, length, |u| {
            clear(&(anchor + u * length), 0.0)
        });
        match (outcome.status, reference) {
            (LinkStepStatus::Infeasible, None) => continue,
            (status, None) => panic!("case {case}: nothing clear, the solver said {status:?}"),
            (LinkStepStatus::Contact, Some(reference)) => {
                let x = outcome.position;
                assert!(((x - anchor).norm() - length).abs() <= 1e-12 * length);
                assert!(
                    clear(&x, 1e-9 * length),
                    "case {case}: the answer is blocked"
                );
                let excess = ((x - old).norm() - reference) / length;
                assert!(
                    excess <= 1e-6,
                    "case {case}: {excess:e} l worse than the brute force"
                );
            }
            (status, Some(_)) => panic!("case {case}: blocked step answered {status:?}"),
        }
    }
    statuses
}

#[test]
fn joint_steps_against_balls_match_brute_force() {
    let statuses = check_against_brute_force(LinkStepSettings::paper(), 41);
    let contacts = statuses
        .iter()
        .filter(|s| **s == LinkStepStatus::Contact)
        .count();
    assert!(contacts > CASES / 2, "{contacts} contacts of {CASES}");
}

#[test]
fn whole_body_steps_against_balls_match_brute_force() {
    for (seed, radius) in [(42, 0.0), (43, 0.05)] {
        let settings = LinkStepSettings {
            body_radius: radius,
            ..LinkStepSettings::default()
        };
        let statuses = check_against_brute_force(settings, seed);
        let contacts = statuses
            .iter()
            .filter(|s| **s == LinkStepStatus::Contact)
            .count();
        assert!(contacts > CASES / 2, "radius {radius}: {contacts} contacts");
    }
}
