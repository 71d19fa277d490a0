//! One body on several threads (`simulate_with`): the same trajectory as the serial run, to the
//! bit, and the same error, partial trajectory and chain state when a run fails; with steps
//! that the tunnelling guard splits (made serially in the middle of the wavefront), joint
//! limits, the exact tractrix, both rules, 2 to 4 threads.

macro_rules! wavefront_tests {
    ($module:ident, $crate_name:ident) => {
        mod $module {
            use hypersnake_tests::rng;
            use rand::Rng;
            use $crate_name::{
                kinematics::Follow, paper_scenes::paper_experiment, Chain, LinkStepSettings,
                Point, Scene, SimulateOptions, SimulationError, Superquadric, Trajectory, Vector,
                DIM,
            };

            /// Runs `path` serially and on `threads` threads from copies of `chain`, and checks
            /// that everything agrees: the result (or the error and the partial trajectory)
            /// and the chain left behind.
            #[allow(clippy::result_large_err)]
            fn agree(
                scene: &Scene,
                chain: &Chain,
                path: &[Point],
                threads: usize,
            ) -> Result<Trajectory, SimulationError> {
                let mut serial_chain = chain.clone();
                let serial = serial_chain.step_along(scene, path);
                let mut parallel_chain = chain.clone();
                let options = SimulateOptions {
                    threads,
                    min_links: 0,
                };
                let parallel = parallel_chain.step_along_with(scene, path, &options, &mut |_| false);
                match (&serial, &parallel) {
                    (Ok(a), Ok(b)) => assert_eq!(a, b, "{threads} threads"),
                    (Err(a), Err(b)) => {
                        assert_eq!(a.error, b.error, "{threads} threads");
                        assert_eq!(a.completed, b.completed, "{threads} threads");
                    }
                    _ => panic!(
                        "{threads} threads: serial {:?}, parallel {:?}",
                        serial.as_ref().err().map(|e| &e.error),
                        parallel.as_ref().err().map(|e| &e.error)
                    ),
                }
                assert_eq!(serial_chain.positions(), parallel_chain.positions());
                assert_eq!(serial_chain.link_contacts(), parallel_chain.link_contacts());
                assert_eq!(serial_chain.steps_taken(), parallel_chain.steps_taken());
                serial
            }

            fn straight_path(
                from: Point,
                direction: Vector,
                step: f64,
                steps: usize,
            ) -> Vec<Point> {
                (1..=steps)
                    .map(|k| from + direction * (step * k as f64))
                    .collect()
            }

            #[test]
            fn the_paper_scenes_run_the_same_on_several_threads() {
                let experiment = paper_experiment();
                for settings in [LinkStepSettings::paper(), LinkStepSettings::default()] {
                    let chain = experiment.chain.clone().with_settings(settings).unwrap();
                    for threads in [2, 3, 4] {
                        let trajectory =
                            agree(&experiment.scene, &chain, &experiment.path, threads)
                                .unwrap_or_else(|failure| panic!("{}", failure.error));
                        assert!(trajectory.reports().iter().any(|r| r.links_in_contact > 0));
                    }
                }
                // The exact tractrix and joint limits.
                let chain = experiment
                    .chain
                    .clone()
                    .with_follow(Follow::ExactTractrix)
                    .with_max_bend(&[0.6])
                    .unwrap();
                agree(&experiment.scene, &chain, &experiment.path[..200], 2).ok();
            }

            /// A 50-link body dragged in long random steps (0.3-1 of its length) through fields
            /// of thin walls and small obstacles: the guard splits many steps, which the
            /// wavefront hands to the serial step; some runs fail, and fail alike.
            #[test]
            fn split_steps_in_the_middle_of_a_wavefront() {
                let mut rng = rng(31);
                let (mut split, mut whole, mut completed, mut cases) = (0, 0, 0, 0);
                while cases < 40 {
                    let obstacles: Vec<Superquadric> = (0..40)
                        .map(|k| {
                            let centre =
                                Point::from(Vector::from_fn(|_, _| rng.random_range(-2.5..2.5)));
                            let axes = Vector::from_fn(|i, _| {
                                if k < 4 && i == 0 {
                                    rng.random_range(0.02..0.06)
                                } else if k < 4 {
                                    rng.random_range(0.3..1.0)
                                } else {
                                    rng.random_range(0.03..0.15)
                                }
                            });
                            let rotation = $crate_name::Rotation::identity();
                            let pose =
                                $crate_name::Isometry::from_parts(centre.coords.into(), rotation);
                            Superquadric::new(pose, axes, [rng.random_range(0.2..1.0); DIM - 1])
                                .unwrap()
                        })
                        .collect();
                    let scene = Scene::new(obstacles);
                    let settings = if cases % 2 == 0 {
                        LinkStepSettings::paper()
                    } else {
                        LinkStepSettings::default()
                    };
                    let direction = Vector::from_fn(|_, _| rng.random_range(-1.0..1.0));
                    let chain = Chain::straight(Point::origin(), direction, 2.5, 50)
                        .unwrap()
                        .with_settings(settings)
                        .unwrap();
                    if chain.check_clear(&scene).is_err() {
                        continue;
                    }
                    cases += 1;
                    let mut head = Point::origin();
                    let path: Vec<Point> = (0..8)
                        .map(|_| {
                            head += Vector::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize()
                                * rng.random_range(0.75..2.5);
                            head
                        })
                        .collect();
                    let threads = 2 + cases % 2;
                    let result = agree(&scene, &chain, &path, threads);
                    let reports = match &result {
                        Ok(trajectory) => {
                            completed += 1;
                            trajectory.reports()
                        }
                        Err(failure) => failure.completed.reports(),
                    };
                    split += reports.iter().filter(|r| r.substeps > 1).count();
                    whole += reports.iter().filter(|r| r.substeps == 1).count();
                }
                println!("{cases} runs, {completed} completed; {split} steps split, {whole} whole");
                assert!(
                    split >= 10 && whole >= 10 && completed >= 5,
                    "{split} split, {whole} whole, {completed} completed"
                );
            }

            /// A head path into an obstacle and a pocket too small for a link: the same error,
            /// the same partial trajectory, the chain left where the serial run leaves it.
            #[test]
            fn failures_on_several_threads_are_the_serial_ones() {
                let chain = Chain::straight(Point::origin(), -Vector::x(), 40.0, 400).unwrap();
                let unit = |axis| Vector::from_fn(|i, _| if i == axis { 1.0 } else { 0.0 });
                // The head runs into a block at step 31.
                let block = Superquadric::new(
                    $crate_name::Isometry::from_parts(
                        (unit(0) * 3.6).into(),
                        $crate_name::Rotation::identity(),
                    ),
                    Vector::repeat(0.5),
                    [1.0; DIM - 1],
                )
                .unwrap();
                let scene = Scene::new(vec![block]);
                let path = straight_path(Point::origin(), unit(0), 0.1, 80);
                for threads in [2, 4] {
                    let failure = agree(&scene, &chain, &path, threads)
                        .expect_err("the head meets the block");
                    assert!(matches!(
                        failure.error,
                        $crate_name::Error::HeadInsideObstacle { step: 32, .. }
                    ));
                    assert_eq!(failure.completed.steps(), 31);
                }
                // A link far down the body meets a ring of blocks it cannot pass: the head turns
                // and drags the body sideways into them.
                let mut blocks = Vec::new();
                for k in 0..12 {
                    let angle = std::f64::consts::TAU * k as f64 / 12.0;
                    let centre =
                        unit(0) * -20.0 + (unit(0) * angle.cos() + unit(1) * angle.sin()) * 0.6;
                    blocks.push(
                        Superquadric::new(
                            $crate_name::Isometry::from_parts(
                                centre.into(),
                                $crate_name::Rotation::identity(),
                            ),
                            Vector::repeat(0.3),
                            [1.0; DIM - 1],
                        )
                        .unwrap(),
                    );
                }
                let scene = Scene::new(blocks);
                let path = straight_path(Point::origin(), unit(1), 0.2, 60);
                let chain = Chain::from_points(
                    (0..=400)
                        .map(|k| Point::from(unit(0) * (-0.05 * k as f64) + unit(1) * 0.0))
                        .collect(),
                )
                .unwrap();
                for threads in [2, 3] {
                    let _ = agree(&scene, &chain, &path, threads);
                }
            }

            /// Random scenes along a random walk of the head, both rules: agree.
            #[test]
            fn random_runs_agree() {
                let mut rng = rng(37);
                for case in 0..12 {
                    let obstacles: Vec<Superquadric> = (0..60)
                        .map(|_| {
                            let centre =
                                Point::from(Vector::from_fn(|_, _| rng.random_range(-6.0..6.0)));
                            let axes = Vector::from_fn(|_, _| rng.random_range(0.1..0.6));
                            let pose = $crate_name::Isometry::from_parts(
                                centre.coords.into(),
                                $crate_name::Rotation::identity(),
                            );
                            Superquadric::new(pose, axes, [rng.random_range(0.3..1.0); DIM - 1])
                                .unwrap()
                        })
                        .collect();
                    let scene = Scene::new(obstacles);
                    let settings = if case % 2 == 0 {
                        LinkStepSettings::paper()
                    } else {
                        LinkStepSettings::default()
                    };
                    let chain = Chain::straight(Point::origin(), -Vector::x(), 8.0, 160)
                        .unwrap()
                        .with_settings(settings)
                        .unwrap();
                    if chain.check_clear(&scene).is_err() {
                        continue;
                    }
                    let mut head = Point::origin();
                    let path: Vec<Point> = (0..120)
                        .map(|_| {
                            head += Vector::from_fn(|i, _| {
                                if i == 0 {
                                    0.05
                                } else {
                                    rng.random_range(-0.05..0.05)
                                }
                            });
                            head
                        })
                        .collect();
                    let _ = agree(&scene, &chain, &path, 2 + case % 2);
                }
            }

            #[test]
            fn zero_threads_is_an_error_and_small_bodies_run_serially() {
                let experiment = paper_experiment();
                let mut chain = experiment.chain.clone();
                let failure = chain.step_along_with(
                    &experiment.scene,
                    &experiment.path,
                    &SimulateOptions {
                        threads: 0,
                        ..SimulateOptions::default()
                    },
                    &mut |_| false,
                )
                .unwrap_err();
                assert!(matches!(
                    failure.error,
                    $crate_name::Error::InvalidSetting {
                        field: "threads",
                        ..
                    }
                ));
                let default = chain.clone().step_along_with(
                    &experiment.scene,
                    &experiment.path,
                    &SimulateOptions {
                        threads: 2,
                        ..SimulateOptions::default()
                    },
                    &mut |_| false,
                )
                .unwrap();
                assert_eq!(
                    default,
                    chain.step_along(&experiment.scene, &experiment.path).unwrap()
                );
            }

            /// A run on several threads asked to stop ends with `Interrupted` and a prefix of the
            /// serial trajectory, bit for bit, the chain left after its last completed step, from
            /// which it goes on as the serial run does; the stop check is asked while the threads
            /// work, with the link steps done.
            #[test]
            fn an_interrupted_run_on_several_threads_keeps_a_prefix_of_the_serial_run() {
                let scene = Scene::new(vec![Superquadric::new(
                    $crate_name::Isometry::from_parts(
                        Vector::from_fn(|i, _| [5.0, 0.45, 0.0][i]).into(),
                        $crate_name::Rotation::identity(),
                    ),
                    Vector::from_element(0.4),
                    [1.0; DIM - 1],
                )
                .unwrap()]);
                let fresh = || Chain::straight(Point::origin(), -Vector::x(), 30.0, 3000).unwrap();
                let path = straight_path(Point::origin(), Vector::x(), 0.01, 1000);
                let whole = fresh().step_along(&scene, &path)
                    .unwrap_or_else(|failure| panic!("{}", failure.error));
                let options = SimulateOptions {
                    threads: 2,
                    min_links: 0,
                };
                let (mut work, mut asked) = (0, 0);
                let mut chain = fresh();
                let failure = chain.step_along_with(
                    &scene,
                    &path,
                    &options,
                    &mut |done| {
                        work += done;
                        asked += 1;
                        work > 100 * 3000
                    },
                )
                .unwrap_err();
                let steps = failure.completed.steps();
                assert!(
                    matches!(failure.error, $crate_name::Error::Interrupted { step } if step == steps + 1),
                    "{}",
                    failure.error
                );
                // Rows in flight (a few a thread) count as work before they are whole.
                assert!(steps >= 50 && steps < path.len(), "{steps}");
                // The check is asked on a timer: under load one interval may cover all the work
                // it waits for, so once is enough (the run stopped early, as asserted above).
                assert!(asked >= 1 && work >= 100 * 3000, "{asked} {work}");
                let row = 3001 * DIM;
                assert_eq!(
                    failure.completed.positions(),
                    &whole.positions()[..(steps + 1) * row]
                );
                assert_eq!(failure.completed.reports(), &whole.reports()[..steps]);
                assert_eq!(chain.steps_taken(), steps);
                let rest = chain.step_along_with(&scene, &path[steps..], &options, &mut |_| false)
                    .unwrap_or_else(|failure| panic!("{}", failure.error));
                assert_eq!(rest.positions(), &whole.positions()[steps * row..]);
            }
        }
    };
}

wavefront_tests!(plane, hypersnake2d);
wavefront_tests!(space, hypersnake3d);
