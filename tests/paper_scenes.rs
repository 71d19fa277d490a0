//! The paper's two experiments: what the paper claims, checked on the built-in scenes.

macro_rules! paper_scene_tests {
    ($module:ident, $crate_name:ident) => {
        mod $module {
            use $crate_name::{paper_scenes::paper_experiment, Scene, Trajectory, DIM};

            fn joints_inside(scene: &Scene, trajectory: &Trajectory, step: usize) -> usize {
                (0..=trajectory.links())
                    .filter(|&joint| {
                        let point = trajectory.joint(step, joint);
                        scene.obstacles().iter().any(|o| o.gauge(&point) < 1.0 - 1e-9)
                    })
                    .count()
            }

            #[test]
            fn no_joint_enters_an_obstacle_where_the_free_body_would() {
                let experiment = paper_experiment();
                let mut chain = experiment.chain.clone();
                let trajectory = chain.step_along(&experiment.scene, &experiment.path).unwrap();
                for step in 0..=trajectory.steps() {
                    assert_eq!(joints_inside(&experiment.scene, &trajectory, step), 0, "step {step}");
                }
                // The same head path with the obstacles ignored.
                let mut blind = experiment.chain.clone();
                let free = blind.step_along(&Scene::default(), &experiment.path).unwrap();
                let penetrating = (1..=free.steps())
                    .filter(|&step| joints_inside(&experiment.scene, &free, step) > 0)
                    .count();
                let fraction = penetrating as f64 / free.steps() as f64;
                let contact_steps = trajectory.reports().iter().filter(|r| r.links_in_contact > 0).count();
                println!(
                    "{}: free body penetrates at {:.1}% of steps; avoiding body in contact at {contact_steps} steps, fallbacks {}",
                    experiment.name,
                    100.0 * fraction,
                    trajectory.reports().iter().map(|r| r.fallbacks).sum::<u32>()
                );
                assert!(fraction >= 0.10, "free body penetrates at only {fraction}");
                assert!(contact_steps > 0);
            }

            /// `simulate` leaves the chain as it was (as Python's does) and gives the trajectory
            /// that `Chain::step_along` makes on a copy, which it leaves at the last row; on a
            /// failure too (the path cut short into an obstacle).
            #[test]
            fn simulate_leaves_the_chain_and_step_along_moves_it() {
                let experiment = paper_experiment();
                let before = experiment.chain.positions().to_vec();
                let path = &experiment.path[..120];
                let run = $crate_name::simulate(&experiment.scene, &experiment.chain, path).unwrap();
                assert_eq!(experiment.chain.positions(), &before[..]);
                assert_eq!(experiment.chain.steps_taken(), 0);
                let mut moved = experiment.chain.clone();
                assert_eq!(moved.step_along(&experiment.scene, path).unwrap(), run);
                assert_eq!(moved.steps_taken(), path.len());
                let last = (run.steps() * (run.links() + 1)) * DIM;
                let flat: Vec<f64> = moved.positions().iter().flat_map(|p| p.coords.iter().copied()).collect();
                assert_eq!(&run.positions()[last..], &flat[..]);
                // A path that ends inside the first obstacle fails; the chain is still as it was.
                let mut into = path.to_vec();
                into.push(experiment.scene.obstacles()[0].centre());
                let failure = $crate_name::simulate(&experiment.scene, &experiment.chain, &into).unwrap_err();
                assert_eq!(failure.completed.steps(), path.len());
                assert_eq!(experiment.chain.positions(), &before[..]);
                let mut moved = experiment.chain.clone();
                let moved_failure = moved.step_along(&experiment.scene, &into).unwrap_err();
                assert_eq!(moved_failure.completed, failure.completed);
                assert_eq!(moved.steps_taken(), path.len());
            }

            #[test]
            fn link_lengths_are_preserved() {
                let experiment = paper_experiment();
                let mut chain = experiment.chain.clone();
                let trajectory = chain.step_along(&experiment.scene, &experiment.path).unwrap();
                let error = trajectory.max_link_length_error(chain.lengths());
                assert!(error <= 1e-12, "relative link-length error {error}");
            }

            #[test]
            fn motion_dies_down_along_the_body() {
                let experiment = paper_experiment();
                let mut chain = experiment.chain.clone();
                let trajectory = chain.step_along(&experiment.scene, &experiment.path).unwrap();
                let joints = trajectory.links() + 1;
                let mean: Vec<f64> = (0..joints)
                    .map(|joint| {
                        (1..=trajectory.steps())
                            .map(|s| (trajectory.joint(s, joint) - trajectory.joint(s - 1, joint)).norm())
                            .sum::<f64>()
                            / trajectory.steps() as f64
                    })
                    .collect();
                let third = joints / 3;
                let block = |range: std::ops::Range<usize>| {
                    let n = range.len() as f64;
                    range.map(|j| mean[j]).sum::<f64>() / n
                };
                let (front, middle, back) =
                    (block(0..third), block(third..2 * third), block(2 * third..joints));
                println!("{}: mean displacement per step front {front:.5} middle {middle:.5} back {back:.5}", experiment.name);
                assert!(front > middle && middle > back, "{front} {middle} {back}");
                assert!(mean[joints - 1] < mean[0]);
            }

            #[test]
            fn runs_are_bit_identical() {
                let experiment = paper_experiment();
                let run = || {
                    let mut chain = experiment.chain.clone();
                    chain.step_along(&experiment.scene, &experiment.path).unwrap()
                };
                let (first, second) = (run(), run());
                assert_eq!(first.positions().len(), (first.steps() + 1) * (first.links() + 1) * DIM);
                let same = first
                    .positions()
                    .iter()
                    .zip(second.positions())
                    .all(|(a, b)| a.to_bits() == b.to_bits());
                assert!(same);
                assert_eq!(first.reports(), second.reports());
            }

            /// The run made one step a piece (as `simulate(..., callback=...)` does in Python,
            /// in chunks): each piece starts from the body the last one left, joints in
            /// contact within the solver's tolerance of a surface (which the initial chain's
            /// check accepts, with the same tolerances), and the pieces join into the one run,
            /// bit for bit.
            #[test]
            fn a_run_made_in_pieces_is_the_same_run() {
                let experiment = paper_experiment();
                let whole = experiment.chain.clone().step_along(&experiment.scene, &experiment.path)
                    .unwrap();
                let mut chain = experiment.chain.clone();
                let mut positions = chain
                    .positions()
                    .iter()
                    .flat_map(|p| p.coords.iter().copied())
                    .collect::<Vec<f64>>();
                let mut reports = Vec::new();
                let (mut refused_as_initial, mut from_contact) = (0, 0);
                for (done, head) in experiment.path.iter().enumerate() {
                    refused_as_initial += usize::from(chain.check_clear(&experiment.scene).is_err());
                    from_contact += usize::from(chain.link_contacts().iter().any(|&c| c > 0));
                    let piece = chain
                        .continue_along(
                        &experiment.scene,
                        std::slice::from_ref(head),
                        done,
                        &mut |_| false,
                    )
                    .unwrap();
                    positions.extend_from_slice(&piece.positions()[(piece.links() + 1) * DIM..]);
                    reports.extend_from_slice(piece.reports());
                }
                assert!(from_contact > 0, "no piece started from a body in contact");
                assert_eq!(refused_as_initial, 0, "a state of the run refused as an initial one");
                let same = positions.len() == whole.positions().len()
                    && positions
                        .iter()
                        .zip(whole.positions())
                        .all(|(a, b)| a.to_bits() == b.to_bits());
                assert!(same);
                assert_eq!(reports, whole.reports());
            }
        }
    };
}

paper_scene_tests!(dim2, hypersnake2d);
paper_scene_tests!(dim3, hypersnake3d);
