//! Workloads shared by the criterion benches (`benches/*.rs`) and the no-allocation test
//! (`benches/tests/no_allocation.rs`). Everything is built from a seeded ChaCha8 generator, so
//! every run measures the same problems.
//!
//! The same code serves both dimensions: [`dim2`] and [`dim3`] expand one body each, with `hs`
//! naming `hypersnake2d` or `hypersnake3d`, beside a few dimension-specific helpers (random
//! unit vectors, random obstacles, the meander's directions).
//!
//! - Link steps ([`dim2::one_obstacle_problems`] and friends): the link geometry of
//!   `tests/support` (length in [0.2, 2), anchor within 1 of the origin, old position 0.3-2
//!   lengths from the anchor), with
//!   - *free, none near*: one obstacle 100 lengths away (the broad phase finds nothing);
//!   - *free, near*: one obstacle whose box meets the link's ball of reach, clear of the free
//!     point and of the whole link (the broad phase finds it, the rule's check clears it, the
//!     closed form stands: free under both rules);
//!   - *one*: one obstacle containing the free point; kept when the solution touches exactly
//!     that obstacle;
//!   - *wedge*: a second obstacle containing the one-obstacle solution, so that the way out
//!     crosses both (in 3D the solution often touches both, at the corner of the wedge).
//! - Chain steps ([`dim2::meander`]): a chain of `n` links of length 0.1 laid along a meander
//!   (2D: +x, +y, +x, -y, ...; 3D: +x, +y, +z, ...; straight pieces of 4, corners rounded with
//!   radius 1.2), its head moving on along the meander by 0.05 a step, with (*field*) an
//!   obstacle on the inside of every turn, 0.02 from the path, or (*free*) the same obstacles
//!   1,000 away on every axis.
//! - Broad phase ([`dim2::distant_obstacles`]): obstacles spread uniformly over the box
//!   [-1000, 1000]^dim outside the paper experiment's region (plus a margin of 10).

pub use hypersnake_tests::rng;
use rand::Rng;
pub use rand_chacha::ChaCha8Rng;

/// How many problems each link-step bench cycles through.
pub const PROBLEMS: usize = 256;

/// Link length of the meander chains.
pub const MEANDER_LINK: f64 = 0.1;
/// Head step of the meander chains (half a link).
pub const MEANDER_STEP: f64 = 0.05;
/// Length of each straight piece of the meander before rounding.
pub const MEANDER_SIDE: f64 = 4.0;
/// Corner radius of the meander.
pub const MEANDER_RADIUS: f64 = 1.2;
/// Clearance between a turn's obstacle and the meander.
pub const MEANDER_CLEARANCE: f64 = 0.02;

#[macro_use]
pub mod moonshot;

macro_rules! shared {
    () => {
        use super::{rng, ChaCha8Rng, Rng};
        use hs::{
            link_step::{LinkStepOutcome, LinkStepSolver, LinkStepStatus},
            Chain, LinkStepSettings, Point, Scene, Superquadric, Vector,
        };

        /// One link step: its scene, anchor, old position and link length.
        #[derive(Clone, Debug)]
        pub struct Problem {
            /// The obstacles (a scene of its own per problem).
            pub scene: Scene,
            /// The point in front, already moved.
            pub anchor: Point,
            /// The follower's old position.
            pub old: Point,
            /// The link length.
            pub length: f64,
        }

        impl Problem {
            /// Solves the step with `solver` (the checked public entry point).
            #[inline]
            pub fn solve(&self, solver: &mut LinkStepSolver) -> LinkStepOutcome {
                solver
                    .solve(
                        &self.scene,
                        &self.anchor,
                        &self.old,
                        self.length,
                        &(self.old - self.anchor),
                    )
                    .expect("the problems are valid input")
            }

            /// The free (tractrix) point `a + l (q - a)/|q - a|`, ignoring obstacles.
            #[inline]
            pub fn closed_form(&self) -> Point {
                closed_form(&self.anchor, &self.old, self.length)
            }
        }

        /// What the solver with `settings` does on a set: counts of statuses, of contacts at
        /// the solution, and the mean iterations, as one line.
        pub fn describe(problems: &[Problem], settings: LinkStepSettings) -> String {
            let mut solver = LinkStepSolver::new(settings).expect("valid settings");
            let mut statuses = std::collections::BTreeMap::new();
            let mut contacts = std::collections::BTreeMap::new();
            let mut iterations = 0_u64;
            for problem in problems {
                let outcome = problem.solve(&mut solver);
                *statuses.entry(format!("{:?}", outcome.status)).or_insert(0) += 1;
                *contacts.entry(outcome.contacts.len()).or_insert(0) += 1;
                iterations += outcome.iterations as u64;
            }
            format!(
                "statuses {statuses:?}, obstacles in contact {contacts:?}, {:.1} iterations a step",
                iterations as f64 / problems.len() as f64
            )
        }

        /// A solver with the paper's rule, as [`paper_blocked_problems`] are solved with.
        pub fn paper_solver() -> LinkStepSolver {
            LinkStepSolver::new(LinkStepSettings::paper()).expect("valid settings")
        }

        /// The paper experiment's blocked link steps (those whose free point is blocked), in
        /// the order the run meets them: each link's step replayed from the run's states, so
        /// that most continue a contact the same link had the step before.
        pub fn paper_blocked_problems() -> Vec<Problem> {
            let mut experiment = hs::paper_scenes::paper_experiment();
            let settings = LinkStepSettings::paper();
            let mut solver = LinkStepSolver::new(settings).expect("valid settings");
            let mut problems = Vec::new();
            for head in experiment.path.iter().skip(1) {
                let old = experiment.chain.positions().to_vec();
                experiment
                    .chain
                    .step(&experiment.scene, head)
                    .expect("the paper experiment runs");
                let new = experiment.chain.positions();
                for link in 0..experiment.chain.links() {
                    let problem = Problem {
                        scene: experiment.scene.clone(),
                        anchor: new[link],
                        old: old[link + 1],
                        length: experiment.chain.lengths()[link],
                    };
                    if problem.solve(&mut solver).status != LinkStepStatus::Free {
                        problems.push(problem);
                    }
                }
            }
            problems
        }

        /// The obstacle a step continues the contact with: the one the follower's old position
        /// lies on (its gauge within 1e-9 of 1, the contact of the step before), when the
        /// answer (by `solver`) touches that obstacle alone.
        pub fn continued_contact<'a>(
            problem: &'a Problem,
            solver: &mut LinkStepSolver,
        ) -> Option<&'a hs::Obstacle> {
            let obstacles = problem.scene.obstacles();
            let before = (0..obstacles.len() as u32)
                .find(|&k| (obstacles[k as usize].gauge(&problem.old) - 1.0).abs() <= 1e-9)?;
            let outcome = problem.solve(solver);
            (outcome.contacts.indices() == [before]).then(|| &obstacles[before as usize])
        }

        /// Whether `obstacle` is a ball: a ball obstacle, or a superquadric with unit exponents
        /// and equal semi-axes.
        pub fn is_ball(obstacle: &hs::Obstacle) -> bool {
            match obstacle.spec() {
                hs::obstacle::ShapeSpec::Ball(_) => true,
                hs::obstacle::ShapeSpec::Superquadric(s) => {
                    s.exponents.iter().all(|&e| e == 1.0)
                        && s.semi_axes.iter().all(|&a| a == s.semi_axes[0])
                }
                _ => false,
            }
        }

        /// The bare closed-form free step `a + l (q - a)/|q - a|`.
        #[inline]
        pub fn closed_form(anchor: &Point, old: &Point, length: f64) -> Point {
            let offset = old - anchor;
            anchor + offset * (length / offset.norm())
        }

        /// Link geometry: (length, anchor, free direction, old position).
        fn random_link(rng: &mut ChaCha8Rng) -> (f64, Point, Vector, Point) {
            let length = rng.random_range(0.2..2.0);
            let anchor = Point::from(random_unit(rng) * rng.random_range(0.0..1.0));
            let direction = random_unit(rng);
            let old = anchor + direction * (length * rng.random_range(0.3..2.0));
            (length, anchor, direction, old)
        }

        /// A random obstacle (semi-axes `size` x [0.1, 1.5), eps in [0.1, 1], random
        /// rotation) that contains `point`.
        fn obstacle_containing(rng: &mut ChaCha8Rng, point: &Point, size: f64) -> Superquadric {
            let shape = random_obstacle(rng, Point::origin(), size);
            let inradius = shape.inradius();
            let centre = point + random_unit(rng) * (inradius * rng.random_range(0.0..0.7));
            moved(&shape, centre)
        }

        fn blocked(outcome: &LinkStepOutcome) -> bool {
            matches!(
                outcome.status,
                LinkStepStatus::Contact | LinkStepStatus::Fallback
            )
        }

        /// The solver that selects the link-step problems: the paper's joints-only rule (the
        /// rule the sets were first built with, so that they stay the same problems).
        fn solver() -> LinkStepSolver {
            LinkStepSolver::new(LinkStepSettings::paper()).expect("paper settings")
        }

        /// `count` free link steps whose only obstacle is 100 lengths away: the broad phase
        /// finds nothing near.
        pub fn free_far_problems(count: usize, seed: u64) -> Vec<Problem> {
            let mut rng = rng(seed);
            (0..count)
                .map(|_| {
                    let (length, anchor, _, old) = random_link(&mut rng);
                    let far = anchor + random_unit(&mut rng) * (100.0 * length);
                    let obstacle = random_obstacle(&mut rng, far, length);
                    Problem {
                        scene: Scene::new(vec![obstacle]),
                        anchor,
                        old,
                        length,
                    }
                })
                .collect()
        }

        /// `count` free link steps with one obstacle whose bounding box meets the link's ball
        /// of reach but which leaves the free point and the whole link clear (by at least
        /// 1e-6 of the link length): free under both rules.
        pub fn free_near_problems(count: usize, seed: u64) -> Vec<Problem> {
            let mut rng = rng(seed);
            let mut near = Vec::new();
            let mut out = Vec::with_capacity(count);
            while out.len() < count {
                let (length, anchor, direction, old) = random_link(&mut rng);
                let free = anchor + direction * length;
                let centre = anchor + random_unit(&mut rng) * (length * rng.random_range(0.6..1.6));
                let obstacle = random_obstacle(&mut rng, centre, length);
                if obstacle.gauge(&anchor) <= 1.0 || obstacle.gauge(&free) <= 1.0 + 1e-6 {
                    continue;
                }
                let scene = Scene::new(vec![obstacle]);
                scene.obstacles_near(&anchor, length, &mut near);
                // Near but touched by neither rule: the whole link keeps clear too, so that
                // the whole-body rule's set has no blocked step in it either.
                if near.is_empty()
                    || scene
                        .segment_within(&anchor, &free, 1e-6 * length)
                        .is_some()
                {
                    continue;
                }
                out.push(Problem {
                    scene,
                    anchor,
                    old,
                    length,
                });
            }
            out
        }

        /// `count` blocked link steps with one obstacle, which contains the free point; the
        /// solution touches it.
        pub fn one_obstacle_problems(count: usize, seed: u64) -> Vec<Problem> {
            let mut rng = rng(seed);
            let mut solver = solver();
            let mut out = Vec::with_capacity(count);
            while out.len() < count {
                let (length, anchor, direction, old) = random_link(&mut rng);
                let free = anchor + direction * length;
                let obstacle = obstacle_containing(&mut rng, &free, length);
                if obstacle.gauge(&anchor) <= 1.0 {
                    continue;
                }
                let problem = Problem {
                    scene: Scene::new(vec![obstacle]),
                    anchor,
                    old,
                    length,
                };
                let outcome = problem.solve(&mut solver);
                if blocked(&outcome) && outcome.contacts.len() == 1 {
                    out.push(problem);
                }
            }
            out
        }

        /// `count` blocked link steps with two overlapping obstacles that both block: the
        /// first contains the free point, the second the solution with the first alone, so
        /// the way out crosses both (a wedge). In 2D the solution touches one of them (a point
        /// of the circle of reach on both boundaries is a measure-zero event); in 3D it often
        /// touches both (the corner where the two surfaces meet on the sphere of reach).
        pub fn wedge_problems(count: usize, seed: u64) -> Vec<Problem> {
            let mut rng = rng(seed);
            let mut solver = solver();
            let mut out = Vec::with_capacity(count);
            while out.len() < count {
                let (length, anchor, direction, old) = random_link(&mut rng);
                let free = anchor + direction * length;
                let first = obstacle_containing(&mut rng, &free, length);
                if first.gauge(&anchor) <= 1.0 {
                    continue;
                }
                let alone = Problem {
                    scene: Scene::new(vec![first]),
                    anchor,
                    old,
                    length,
                }
                .solve(&mut solver);
                if !blocked(&alone) {
                    continue;
                }
                let second = obstacle_containing(&mut rng, &alone.position, 0.6 * length);
                if second.gauge(&anchor) <= 1.0 {
                    continue;
                }
                let problem = Problem {
                    scene: Scene::new(vec![first, second]),
                    anchor,
                    old,
                    length,
                };
                if blocked(&problem.solve(&mut solver)) {
                    out.push(problem);
                }
            }
            out
        }

        /// A chain-step workload: chains to step once each (copies of consecutive states of
        /// one run), the head position of each one's step, and the scene.
        #[derive(Clone, Debug)]
        pub struct Snapshots {
            /// The obstacles.
            pub scene: Scene,
            /// The chain before each measured step.
            pub chains: Vec<Chain>,
            /// The head's position after each measured step.
            pub heads: Vec<Point>,
            /// Links per chain.
            pub links: usize,
            /// Links in contact after the measured steps, over all of them.
            pub contacts: u64,
            /// Links solved by the clarabel fallback in the measured steps.
            pub fallbacks: u64,
            /// The link-step settings the chains run with.
            pub settings: LinkStepSettings,
        }

        impl Snapshots {
            /// Fresh copies of the chains, each with a new solver (whose scratch storage has
            /// its initial capacity, as a chain that has just been made).
            pub fn fresh_chains(&self) -> Vec<Chain> {
                self.chains
                    .iter()
                    .map(|chain| {
                        chain
                            .clone()
                            .with_settings(self.settings)
                            .expect("valid settings")
                    })
                    .collect()
            }

            /// Steps every chain once to its head position (the measured work).
            #[inline]
            pub fn step_all(&self, chains: &mut [Chain]) -> u32 {
                let mut contacts = 0;
                for (chain, head) in chains.iter_mut().zip(&self.heads) {
                    let report = chain
                        .step(&self.scene, head)
                        .expect("the workload is feasible");
                    contacts += report.links_in_contact;
                }
                contacts
            }

            /// The same workload with the tunnelling guard off (`with_max_substeps(1)`): every
            /// step made whole.
            pub fn unguarded(&self) -> Snapshots {
                Snapshots {
                    chains: self
                        .chains
                        .iter()
                        .map(|chain| chain.clone().with_max_substeps(1).expect("1 is valid"))
                        .collect(),
                    ..self.clone()
                }
            }

            /// Link steps in one call of [`step_all`](Self::step_all).
            pub fn link_steps(&self) -> u64 {
                (self.chains.len() * self.links) as u64
            }
        }

        /// The meander path, finely sampled (spacing [`MEANDER_STEP`](super::MEANDER_STEP),
        /// starting at its first corner), and the obstacles on the inside of its turns.
        fn meander_path(length: f64, seed: u64) -> (Vec<Point>, Vec<Superquadric>) {
            use super::{MEANDER_CLEARANCE, MEANDER_RADIUS, MEANDER_SIDE, MEANDER_STEP};
            let directions = meander_directions();
            // Each side contributes (side - 2 radius) straight plus a quarter circle.
            let per_side =
                MEANDER_SIDE - 2.0 * MEANDER_RADIUS + 0.5 * std::f64::consts::PI * MEANDER_RADIUS;
            let sides = (length / per_side).ceil() as usize + 3;
            let mut corners = vec![Point::origin()];
            for k in 0..sides {
                let last = *corners.last().unwrap();
                corners.push(last + directions[k % directions.len()] * MEANDER_SIDE);
            }
            let steps = (length / MEANDER_STEP).ceil() as usize + 1;
            let mut path = vec![corners[0]];
            path.extend(
                hs::rounded_polyline(&corners, MEANDER_RADIUS, MEANDER_STEP, steps)
                    .expect("a valid meander"),
            );
            assert_eq!(path.len(), steps + 1, "the meander is long enough");
            let mut rng = rng(seed);
            let mut obstacles = Vec::new();
            for k in 1..corners.len() - 1 {
                let incoming = directions[(k - 1) % directions.len()];
                let outgoing = directions[k % directions.len()];
                let centre = corners[k] + (outgoing - incoming) * MEANDER_RADIUS;
                // Shrink until clear of the path by the clearance (the corners of a box-like
                // obstacle reach further than its semi-axes).
                let mut radius = MEANDER_RADIUS - MEANDER_CLEARANCE;
                let mut obstacle = turn_obstacle(&mut rng, centre, radius);
                let reach = MEANDER_SIDE;
                while path
                    .iter()
                    .filter(|p| (*p - centre).norm() < reach)
                    .any(|p| obstacle.gauge(p) * radius < radius + MEANDER_CLEARANCE)
                {
                    radius *= 0.97;
                    obstacle = shrunk(&obstacle, centre, radius);
                }
                obstacles.push(obstacle);
            }
            (path, obstacles)
        }

        /// The meander workload: a chain of `links` links of length
        /// [`MEANDER_LINK`](super::MEANDER_LINK) laid along the meander (tail at its start),
        /// stepped `warm_up` times, then `count` consecutive states kept. With `field`, an
        /// obstacle sits on the inside of every turn; without, the same obstacles are moved
        /// 1,000 away on every axis (so the broad phase still has a tree to query).
        pub fn meander(links: usize, field: bool, warm_up: usize, count: usize) -> Snapshots {
            meander_with(links, field, warm_up, count, LinkStepSettings::paper())
        }

        /// [`meander`] with the chains running on `settings` (the warm-up too).
        pub fn meander_with(
            links: usize,
            field: bool,
            warm_up: usize,
            count: usize,
            settings: LinkStepSettings,
        ) -> Snapshots {
            use super::{MEANDER_LINK, MEANDER_STEP};
            let ratio = (MEANDER_LINK / MEANDER_STEP).round() as usize;
            let head = links * ratio;
            let length = (head + warm_up + count + 2) as f64 * MEANDER_STEP;
            let (path, mut obstacles) = meander_path(length, 7 + links as u64);
            if !field {
                let away = Vector::repeat(-1000.0);
                obstacles = obstacles
                    .iter()
                    .map(|o| moved(o, o.centre() + away))
                    .collect();
            }
            let scene = Scene::new(obstacles);
            let joints: Vec<Point> = (0..=links).map(|k| path[head - k * ratio]).collect();
            let mut chain = Chain::from_points(joints)
                .and_then(|chain| chain.with_settings(settings))
                .expect("a valid chain");
            chain.check_clear(&scene).expect("the chain starts clear");
            let mut next = head + 1;
            for _ in 0..warm_up {
                chain
                    .step(&scene, &path[next])
                    .expect("the meander is feasible");
                next += 1;
            }
            let mut snapshots = Snapshots {
                scene,
                chains: Vec::with_capacity(count),
                heads: Vec::with_capacity(count),
                links,
                contacts: 0,
                fallbacks: 0,
                settings,
            };
            for _ in 0..count {
                snapshots.chains.push(chain.clone());
                snapshots.heads.push(path[next]);
                let report = chain
                    .step(&snapshots.scene, &path[next])
                    .expect("the meander is feasible");
                snapshots.contacts += report.links_in_contact as u64;
                snapshots.fallbacks += report.fallbacks as u64;
                next += 1;
            }
            snapshots
        }

        /// The paper experiment's chain before every `every`-th step, with that step's head
        /// position, and the experiment's scene.
        pub fn paper_snapshots(every: usize) -> Snapshots {
            let experiment = hs::paper_scenes::paper_experiment();
            let mut chain = experiment.chain.clone();
            let mut snapshots = Snapshots {
                scene: experiment.scene.clone(),
                chains: Vec::new(),
                heads: Vec::new(),
                links: chain.links(),
                contacts: 0,
                fallbacks: 0,
                settings: *chain.settings(),
            };
            for (k, head) in experiment.path.iter().enumerate() {
                let keep = k % every == 0;
                if keep {
                    snapshots.chains.push(chain.clone());
                    snapshots.heads.push(*head);
                }
                let report = chain.step(&experiment.scene, head).expect("the paper run");
                if keep {
                    snapshots.contacts += report.links_in_contact as u64;
                    snapshots.fallbacks += report.fallbacks as u64;
                }
            }
            snapshots
        }

        /// The box around every joint of the paper experiment's run.
        pub fn paper_region() -> (Point, Point) {
            let experiment = hs::paper_scenes::paper_experiment();
            let mut chain = experiment.chain.clone();
            let trajectory = chain
                .step_along(&experiment.scene, &experiment.path)
                .expect("the paper run");
            let mut lower = Point::from(Vector::repeat(f64::INFINITY));
            let mut upper = Point::from(Vector::repeat(f64::NEG_INFINITY));
            for step in 0..=trajectory.steps() {
                for joint in 0..=trajectory.links() {
                    let p = trajectory.joint(step, joint);
                    lower = lower.inf(&p);
                    upper = upper.sup(&p);
                }
            }
            (lower, upper)
        }

        /// `count` random obstacles (semi-axes 0.5-3, any eps and rotation) spread uniformly
        /// over [-1000, 1000]^dim, none within `margin` of the box `region`.
        pub fn distant_obstacles(
            count: usize,
            region: &(Point, Point),
            margin: f64,
            seed: u64,
        ) -> Vec<Superquadric> {
            let mut rng = rng(seed);
            let mut out = Vec::with_capacity(count);
            while out.len() < count {
                let centre = Point::from(Vector::from_fn(|_, _| rng.random_range(-1000.0..1000.0)));
                let obstacle = random_obstacle(&mut rng, centre, 2.0);
                let aabb = obstacle.aabb();
                let apart = (0..hs::DIM).any(|i| {
                    aabb.mins[i] > region.1[i] + margin || aabb.maxs[i] < region.0[i] - margin
                });
                if apart {
                    out.push(obstacle);
                }
            }
            out
        }

        /// The same shape as `obstacle`, moved to `centre`.
        fn moved(obstacle: &Superquadric, centre: Point) -> Superquadric {
            let mut pose = *obstacle.pose();
            pose.translation.vector = centre.coords;
            Superquadric::new(pose, *obstacle.semi_axes(), *obstacle.exponents())
                .expect("a valid obstacle")
        }

        /// `obstacle` (centred at `centre`) with its semi-axes set to `radius`.
        fn shrunk(obstacle: &Superquadric, centre: Point, radius: f64) -> Superquadric {
            let mut pose = *obstacle.pose();
            pose.translation.vector = centre.coords;
            Superquadric::new(pose, Vector::repeat(radius), *obstacle.exponents())
                .expect("a valid obstacle")
        }
    };
}

/// The 2D workloads (`hypersnake2d`).
pub mod dim2 {
    use hypersnake2d as hs;
    use std::f64::consts::PI;

    shared!();
    moonshot!();

    fn random_unit(rng: &mut ChaCha8Rng) -> Vector {
        hypersnake_tests::random::unit_at_random_angle(rng)
    }

    /// Semi-axes `size` x [0.1, 1.5), eps in [0.1, 1], any angle.
    pub fn random_obstacle(rng: &mut ChaCha8Rng, centre: Point, size: f64) -> Superquadric {
        let axes = [
            size * rng.random_range(0.1..1.5),
            size * rng.random_range(0.1..1.5),
        ];
        let eps = rng.random_range(0.1..=1.0);
        Superquadric::superellipse(centre, rng.random_range(0.0..PI), axes, eps)
            .expect("a valid obstacle")
    }

    fn meander_directions() -> Vec<Vector> {
        vec![Vector::x(), Vector::y(), Vector::x(), -Vector::y()]
    }

    fn turn_obstacle(rng: &mut ChaCha8Rng, centre: Point, radius: f64) -> Superquadric {
        let eps = rng.random_range(0.3..=1.0);
        Superquadric::superellipse(centre, 0.0, [radius, radius], eps).expect("a valid obstacle")
    }
}

/// The 3D workloads (`hypersnake3d`).
pub mod dim3 {
    use hypersnake3d as hs;

    shared!();
    moonshot!();

    fn random_unit(rng: &mut ChaCha8Rng) -> Vector {
        hypersnake_tests::random::random_unit(rng)
    }

    /// Semi-axes `size` x [0.1, 1.5), eps1 and eps2 in [0.1, 1], any rotation.
    pub fn random_obstacle(rng: &mut ChaCha8Rng, centre: Point, size: f64) -> Superquadric {
        let axes = [
            size * rng.random_range(0.1..1.5),
            size * rng.random_range(0.1..1.5),
            size * rng.random_range(0.1..1.5),
        ];
        let eps = [rng.random_range(0.1..=1.0), rng.random_range(0.1..=1.0)];
        let rotation = hypersnake_tests::random::random_rotation3(rng, 3.1);
        Superquadric::superellipsoid(centre, rotation, axes, eps).expect("a valid obstacle")
    }

    fn meander_directions() -> Vec<Vector> {
        vec![Vector::x(), Vector::y(), Vector::z()]
    }

    fn turn_obstacle(rng: &mut ChaCha8Rng, centre: Point, radius: f64) -> Superquadric {
        let eps = [rng.random_range(0.3..=1.0), rng.random_range(0.3..=1.0)];
        Superquadric::superellipsoid(centre, hs::Rotation::identity(), [radius; 3], eps)
            .expect("a valid obstacle")
    }
}
