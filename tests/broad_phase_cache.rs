//! A chain remembers, per link, a region its broad phase found (nearly) empty and skips the
//! tree while the link stays inside it. These tests step chains where that memory would be
//! wrong if it were kept too long: links that wander from free space to obstacles, and a scene
//! that gains an obstacle beside the body between two steps. The reference is the uncached
//! public link step (`LinkStepSolver::solve`, a fresh solver), link after link from the chain's
//! state before the step: positions, contacts and the step's clearance must agree to the bit,
//! and the obstacles the reference saw must be exactly those whose bounding box meets the
//! link's ball of reach (checked against every obstacle).

use hypersnake_tests::rng;
use rand::Rng;

/// Steps a 30-link chain 600 times along a staircase with balls beside it; every other step
/// runs on that scene plus one small ball placed just beside a random joint. Returns how many
/// link steps saw an obstacle near, and how many of those saw the added ball.
macro_rules! cached_chain_matches_uncached {
    ($crate_name:ident, $settings:expr, $seed:expr) => {{
        use $crate_name::{
            link_step::LinkStepSolver, math::Aabb, Chain, Obstacle, Point, Real, Scene, Vector,
        };
        let settings = $settings;
        let reach_margin = settings.body_radius;
        let mut rng = rng($seed);
        let unit = |axis: usize| Vector::from_fn(|i, _| if i == axis { 1.0 } else { 0.0 });
        // The head: 0.05 a step, 40 steps along x, 40 along y, and so on.
        let heads: Vec<Point> = (1..=600)
            .scan(Point::origin(), |head, step: usize| {
                *head += unit((step - 1) / 40 % 2) * 0.05;
                Some(*head)
            })
            .collect();
        // Balls beside the path, 0.25-0.8 off it.
        let mut base: Vec<Obstacle> = Vec::new();
        while base.len() < 120 {
            let on_path = heads[rng.random_range(0..heads.len())];
            let direction = Vector::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            let radius = rng.random_range(0.03..0.2);
            let centre = on_path + direction * rng.random_range(0.25 + radius..0.8);
            let clear = heads.iter().all(|h| (h - centre).norm() > 0.25 + radius);
            if clear {
                base.push(Obstacle::ball(centre, radius).unwrap());
            }
        }
        let base_scene = Scene::new(base.clone());
        let length = 0.1;
        let mut chain = Chain::straight(Point::origin(), -unit(0), 3.0, 30)
            .unwrap()
            .with_settings(settings)
            .unwrap()
            .with_max_substeps(1)
            .unwrap();
        let (mut near_links, mut added_near) = (0_usize, 0_usize);
        let mut near = Vec::new();
        for (step, head) in heads.iter().enumerate() {
            let before = chain.positions().to_vec();
            let added = step % 2 == 1;
            let scene = if added {
                // Beside a joint: inside the region its link's cache was filled for.
                let joint = before[rng.random_range(1..before.len())];
                let direction = Vector::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
                let mut obstacles = base.clone();
                let centre = joint + direction * rng.random_range(0.03..0.15);
                obstacles.push(Obstacle::ball(centre, 0.01).unwrap());
                Scene::new(obstacles)
            } else {
                base_scene.clone()
            };
            if scene.deepest_containing(head).is_some() {
                continue;
            }
            let mut solver = LinkStepSolver::new(settings).unwrap();
            let mut expected = vec![*head];
            let mut clearance = Real::INFINITY;
            let mut contacts = Vec::new();
            for link in 0..chain.links() {
                let anchor = expected[link];
                let old = before[link + 1];
                let previous = (old - before[link]) / length;
                let outcome = solver
                    .solve(&scene, &anchor, &old, length, &previous)
                    .unwrap();
                expected.push(outcome.position);
                clearance = clearance.min(outcome.clearance);
                contacts.push(outcome.contacts.len().min(255) as u8);
                let reach = Aabb::from_half_extents(anchor, Vector::repeat(length + reach_margin));
                let every: Vec<u32> = (0..scene.obstacles().len() as u32)
                    .filter(|&j| {
                        let aabb = scene.obstacles()[j as usize].aabb();
                        (0..aabb.mins.len())
                            .all(|i| aabb.mins[i] <= reach.maxs[i] && aabb.maxs[i] >= reach.mins[i])
                    })
                    .collect();
                assert_eq!(
                    solver.nearby_obstacles(),
                    &every[..],
                    "step {step} link {link}"
                );
                scene.obstacles_near(&anchor, length + reach_margin, &mut near);
                assert_eq!(near, every, "step {step} link {link}");
                if !every.is_empty() {
                    near_links += 1;
                    added_near += usize::from(added && every.last() == Some(&(base.len() as u32)));
                }
            }
            let report = match chain.step(&scene, head) {
                Ok(report) => report,
                Err(error) => panic!("step {step}: {error}"),
            };
            assert_eq!(chain.positions(), &expected[..], "step {step}: positions");
            assert_eq!(
                chain.link_contacts(),
                &contacts[..],
                "step {step}: contacts"
            );
            assert_eq!(
                report.min_clearance.to_bits(),
                clearance.to_bits(),
                "step {step}: clearance"
            );
        }
        (near_links, added_near)
    }};
}

#[test]
fn cached_broad_phase_matches_uncached_2d() {
    for (rule, settings, seed) in [
        ("paper", hypersnake2d::LinkStepSettings::paper(), 1),
        (
            "body",
            hypersnake2d::LinkStepSettings {
                body_radius: 0.02,
                ..hypersnake2d::LinkStepSettings::default()
            },
            2,
        ),
    ] {
        let (near, added) = cached_chain_matches_uncached!(hypersnake2d, settings, seed);
        println!("2D {rule}: {near} link steps with an obstacle near, {added} saw the added ball");
        assert!(near > 500 && added > 200, "2D {rule}: {near}, {added}");
    }
}

#[test]
fn cached_broad_phase_matches_uncached_3d() {
    for (rule, settings, seed) in [
        ("paper", hypersnake3d::LinkStepSettings::paper(), 3),
        (
            "body",
            hypersnake3d::LinkStepSettings {
                body_radius: 0.02,
                ..hypersnake3d::LinkStepSettings::default()
            },
            4,
        ),
    ] {
        let (near, added) = cached_chain_matches_uncached!(hypersnake3d, settings, seed);
        println!("3D {rule}: {near} link steps with an obstacle near, {added} saw the added ball");
        assert!(near > 500 && added > 200, "3D {rule}: {near}, {added}");
    }
}
