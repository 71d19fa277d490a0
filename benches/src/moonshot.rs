//! The moonshot workload (the `moonshot_2d` / `moonshot_3d` groups of `benches/chain_step.rs`):
//! a long body among as many obstacles as it has links, scattered along its path, a few of
//! which it touches. Expanded into [`dim2`](crate::dim2) and [`dim3`](crate::dim3) by
//! `moonshot!()`, like the shared workloads.
//!
//! The body: `links` links of length [`MEANDER_LINK`](crate::MEANDER_LINK) laid along the
//! meander of the `chain_step` benches (corners rounded to radius 1.2), its head moving on along
//! it by half a link a step; 60 steps in empty space first, so that the body has begun to cut
//! its corners. The obstacles are placed against that state, each beside one joint:
//! superellipsoids (superellipses in 2D) of semi-axes 0.3-1.5 links (by default), exponents in
//! [0.1, 1], any rotation; half of them on the concave side of a bend (towards the centre of
//! the turn, where the body cutting its corner moves), the others to any side across the body,
//! 0.3-2 links clear of the body's capsule of radius 0.05 links (near, untouched). Up to
//! [`MOONSHOT_TOUCHING`] others, a link or more across, go where the body will press: on the
//! concave side of the joints (12 links apart at least) past which the same body, run on in
//! empty space to the middle of the kept states, passes furthest inwards (by more than 1.5
//! body radii), a fifth of the way from the capsule to where it then passes. Every obstacle
//! leaves the body of that state, with radius 0.05 links, and the head's coming positions
//! clear. Then 12 steps among the obstacles, and `states` consecutive states kept (as
//! [`Snapshots`](crate::dim2::Snapshots)); the same body in empty space (the same obstacles
//! 1,000 away on every axis, the body's own states from the empty run) alongside. About 5-20
//! links touch an obstacle at each kept state (printed by the benches).

/// Obstacles placed where the body will press on them (at most).
pub const MOONSHOT_TOUCHING: usize = 12;

macro_rules! moonshot {
    () => {
        /// The body in clutter and in empty space (see `benches/src/moonshot.rs`).
        #[derive(Clone, Debug)]
        pub struct Moonshot {
            /// Among the obstacles.
            pub clutter: Snapshots,
            /// The same body in empty space.
            pub empty: Snapshots,
        }

        /// The moonshot workload: a body of `links` links among `obstacles` obstacles, with
        /// `settings`, `states` consecutive states of each run (see `benches/src/moonshot.rs`).
        pub fn moonshot(
            links: usize,
            obstacles: usize,
            settings: LinkStepSettings,
            states: usize,
        ) -> Moonshot {
            clutter(links, obstacles, settings, states, [0.3, 1.5])
        }

        /// [`moonshot`] with the obstacles' semi-axes (other than the touched ones') in
        /// `sizes` (in links, drawn as `random_obstacle` draws them and raised to the
        /// smaller): smaller obstacles than the moonshot's, for the tunnelling guard's benches.
        pub fn clutter(
            links: usize,
            obstacles: usize,
            settings: LinkStepSettings,
            states: usize,
            sizes: [f64; 2],
        ) -> Moonshot {
            clutter_touching(
                links,
                obstacles,
                settings,
                states,
                sizes,
                super::moonshot::MOONSHOT_TOUCHING,
            )
        }

        /// The moonshot's clutter with none of the obstacles placed where the body will press:
        /// every obstacle near the body (0.3-2 links clear of its capsule when placed), and
        /// those that a run among them brings within half a body radius of a link's capsule
        /// dropped (a few per cent), so that most links have obstacles near them and none a
        /// contact.
        pub fn near_clutter(
            links: usize,
            obstacles: usize,
            settings: LinkStepSettings,
            states: usize,
        ) -> Moonshot {
            clutter_touching(links, obstacles, settings, states, [0.3, 1.5], 0)
        }

        /// [`clutter`] with at most `touching` obstacles placed where the body will press.
        pub fn clutter_touching(
            links: usize,
            obstacles: usize,
            settings: LinkStepSettings,
            states: usize,
            sizes: [f64; 2],
            touching: usize,
        ) -> Moonshot {
            use super::{MEANDER_LINK, MEANDER_STEP};
            const WARM_UP: usize = 60;
            const SETTLE: usize = 12;
            let link = MEANDER_LINK;
            let radius = 0.05 * link;
            let ratio = (MEANDER_LINK / MEANDER_STEP).round() as usize;
            let head = links * ratio;
            let length = (head + WARM_UP + SETTLE + states + 2) as f64 * MEANDER_STEP;
            let (path, _) = meander_path(length, 11);
            let joints: Vec<Point> = (0..=links).map(|k| path[head - k * ratio]).collect();
            let initial = Chain::from_points(joints)
                .and_then(|chain| chain.with_settings(settings))
                .expect("a valid chain");
            let mut rng = rng(0x600d_5eed + links as u64);
            let nothing = Scene::default();
            let mut chain = initial.clone();
            let mut next = head + 1;
            for _ in 0..WARM_UP {
                chain.step(&nothing, &path[next]).expect("free steps");
                next += 1;
            }
            let start = chain.clone();
            let positions = start.positions().to_vec();
            // Where the body will press: the same body further on in empty space, half-way
            // through the kept states; at each joint on a bend, how far inwards of the joint
            // the body then passes.
            for _ in 0..SETTLE + states / 2 + 1 {
                chain.step(&nothing, &path[next]).expect("free steps");
                next += 1;
            }
            next = head + 1 + WARM_UP;
            let later = chain.positions();
            let concave_side = |joint: usize| {
                let p = positions[joint];
                let curvature = (positions[joint - 1] - p) + (positions[joint + 1] - p);
                (curvature.norm() > 2e-3 * link).then(|| curvature.normalize())
            };
            let mut inward: Vec<(f64, usize)> = (1..links - 12)
                .filter_map(|joint| {
                    let side = concave_side(joint)?;
                    let p = positions[joint];
                    let nearest = (joint..joint + 12)
                        .map(|k| {
                            let (a, b) = (later[k], later[k + 1]);
                            let t =
                                ((p - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
                            a + (b - a) * t
                        })
                        .min_by(|a, b| (a - p).norm().total_cmp(&(b - p).norm()))?;
                    Some(((nearest - p).dot(&side), joint))
                })
                .collect();
            inward.sort_by(|a, b| b.0.total_cmp(&a.0));
            // The joints that will be passed furthest inwards (by more than twice the radius),
            // 12 links apart at least.
            let mut pressed: Vec<(f64, usize)> = Vec::new();
            for &(shift, joint) in inward.iter().filter(|(shift, _)| *shift > 1.5 * radius) {
                if pressed.len() == touching.min(obstacles) {
                    break;
                }
                if pressed
                    .iter()
                    .all(|&(_, other)| other.abs_diff(joint) >= 12)
                {
                    pressed.push((shift, joint));
                }
            }
            let mut placed: Vec<Superquadric> = Vec::with_capacity(obstacles);
            // The body's links as thin capsules: their tree finds the links near a candidate.
            let body = Scene::new(
                positions
                    .windows(2)
                    .map(|w| hs::Obstacle::capsule(w[0], w[1], 1e-9).expect("a link")),
            );
            let coming = &path[next..next + SETTLE + states + 1];
            let mut near = Vec::new();
            while placed.len() < obstacles {
                let touching = pressed.get(placed.len()).copied();
                let concave = touching.is_some() || placed.len() % 2 == 0;
                let joint = touching.map_or_else(|| rng.random_range(1..links), |(_, joint)| joint);
                let p = positions[joint];
                let tangent = (positions[joint - 1] - positions[joint + 1]).normalize();
                let side = if concave {
                    match concave_side(joint) {
                        Some(side) => side,
                        None => continue,
                    }
                } else {
                    let across = random_unit(&mut rng);
                    let across = across - tangent * across.dot(&tangent);
                    if across.norm() < 0.1 {
                        continue;
                    }
                    across.normalize()
                };
                // Touched ones at least a link across, so that joints land on them.
                let (least, scale) = if touching.is_some() {
                    (link, link)
                } else {
                    (sizes[0] * link, sizes[1] / 1.5 * link)
                };
                let shape = shrunk_axes(&random_obstacle(&mut rng, Point::origin(), scale), least);
                // Touched ones a third of the way from the body's capsule to where its joints
                // will pass (so that the joints of the paper's rule touch them too).
                let want = radius
                    + touching.map_or_else(
                        || link * rng.random_range(0.3..2.0),
                        |(shift, _)| 0.2 * (shift - radius),
                    );
                let mut centre = p + side * (want + shape.support_function(&-side));
                // Pushed out along `side` until every link keeps `want` from it.
                let mut gap = 0.0;
                for _ in 0..30 {
                    let candidate: hs::Obstacle = moved(&shape, centre).into();
                    let extent = candidate.aabb().maxs - candidate.aabb().mins;
                    body.obstacles_near(&centre, extent.amax() + want, &mut near);
                    gap = near
                        .iter()
                        .map(|&k| {
                            let (a, b) = (positions[k as usize], positions[k as usize + 1]);
                            hs::query::segment_distance(&candidate, &a, &b, f64::INFINITY)
                                .distance()
                        })
                        .fold(f64::INFINITY, f64::min);
                    if gap >= want {
                        break;
                    }
                    centre += side * (want - gap + 1e-9 * link);
                }
                let candidate = moved(&shape, centre);
                let obstacle: hs::Obstacle = candidate.into();
                let head_clear = coming.iter().all(|h| {
                    hs::query::segment_distance(&obstacle, h, h, f64::INFINITY).distance() > want
                });
                if gap >= want && head_clear {
                    placed.push(candidate);
                } else {
                    assert!(touching.is_none(), "a touched obstacle could not be placed");
                }
            }
            if touching == 0 {
                // Near, none touched: the obstacles that a run among them brings a link within
                // half a body radius of its capsule are dropped, until none is.
                for _ in 0..4 {
                    let scene = Scene::new(placed.clone());
                    let mut chain = start.clone();
                    let mut close = vec![false; placed.len()];
                    for head in &path[next..next + SETTLE + states + 1] {
                        chain.step(&scene, head).expect("the moonshot is feasible");
                        for w in chain.positions().windows(2) {
                            if let Some((k, _)) = scene.segment_within(&w[0], &w[1], 1.5 * radius) {
                                close[k] = true;
                            }
                        }
                    }
                    if !close.contains(&true) {
                        break;
                    }
                    let mut k = 0;
                    placed.retain(|_| {
                        k += 1;
                        !close[k - 1]
                    });
                }
            }
            let scene = Scene::new(placed.clone());
            start.check_clear(&scene).expect("the body starts clear");
            let run = |scene: Scene, mut chain: Chain, mut next: usize, settle: usize| {
                for _ in 0..settle {
                    chain
                        .step(&scene, &path[next])
                        .expect("the moonshot is feasible");
                    next += 1;
                }
                let mut snapshots = Snapshots {
                    scene,
                    chains: Vec::with_capacity(states),
                    heads: Vec::with_capacity(states),
                    links,
                    contacts: 0,
                    fallbacks: 0,
                    settings,
                };
                for _ in 0..states {
                    snapshots.chains.push(chain.clone());
                    snapshots.heads.push(path[next]);
                    let report = chain
                        .step(&snapshots.scene, &path[next])
                        .expect("the moonshot is feasible");
                    snapshots.contacts += report.links_in_contact as u64;
                    snapshots.fallbacks += report.fallbacks as u64;
                    next += 1;
                }
                snapshots
            };
            // The same body in empty space: its own run from the start, the obstacles 1,000
            // away on every axis.
            let away = Vector::repeat(-1000.0);
            let far = Scene::new(placed.iter().map(|o| moved(o, o.centre() + away)));
            Moonshot {
                clutter: run(scene, start, next, SETTLE),
                empty: run(far, initial, head + 1, WARM_UP + SETTLE),
            }
        }

        /// `obstacle` with every semi-axis at least `least`.
        fn shrunk_axes(obstacle: &Superquadric, least: f64) -> Superquadric {
            Superquadric::new(
                *obstacle.pose(),
                obstacle.semi_axes().map(|a| a.max(least)),
                *obstacle.exponents(),
            )
            .expect("a valid obstacle")
        }
    };
}
