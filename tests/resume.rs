//! Every state a run produces is the start of another: the initial-state check accepts it (the
//! same tolerances as the link step's answers), and a run continued from it gives, bit for bit,
//! what the uninterrupted run gives. Both paper scenes, both clearance rules.

macro_rules! resume_tests {
    ($module:ident, $crate_name:ident, $radius:expr) => {
        mod $module {
            use $crate_name::{
                paper_scenes::paper_experiment, Chain, LinkStepSettings, Point, Trajectory,
            };

            /// Steps compared after every state, and states continued to the end of the path.
            const AHEAD: usize = 3;
            const TO_THE_END: [usize; 3] = [1, 150, 300];

            fn state(trajectory: &Trajectory, step: usize) -> Vec<Point> {
                (0..=trajectory.links())
                    .map(|joint| trajectory.joint(step, joint))
                    .collect()
            }

            /// Rows `from..` of `whole` against the rows of `part`, which starts at `from`.
            fn assert_continues(whole: &Trajectory, part: &Trajectory, from: usize, what: &str) {
                for step in 0..=part.steps() {
                    assert_eq!(
                        state(part, step),
                        state(whole, from + step),
                        "{what}: step {}",
                        from + step
                    );
                }
                assert_eq!(
                    part.reports(),
                    &whole.reports()[from..from + part.steps()],
                    "{what}"
                );
                let links = whole.links();
                assert_eq!(
                    part.link_contacts(),
                    &whole.link_contacts()[from * links..(from + part.steps()) * links],
                    "{what}"
                );
            }

            fn resume_every_state(settings: LinkStepSettings) {
                let experiment = paper_experiment();
                let chain = experiment.chain.clone().with_settings(settings).unwrap();
                let lengths = chain.lengths().to_vec();
                let whole = chain
                    .clone()
                    .step_along(&experiment.scene, &experiment.path)
                    .unwrap();
                let steps = whole.steps();
                let mut in_contact = 0;
                for from in 0..steps {
                    in_contact +=
                        usize::from(from > 0 && whole.reports()[from - 1].links_in_contact > 0);
                    // From the positions with the run's own lengths: bit for bit.
                    let mut resumed =
                        Chain::from_points_and_lengths(state(&whole, from), lengths.clone())
                            .and_then(|c| c.with_settings(settings))
                            .unwrap();
                    resumed
                        .check_clear(&experiment.scene)
                        .unwrap_or_else(|e| panic!("state {from}: {e}"));
                    let end = if TO_THE_END.contains(&from) {
                        steps
                    } else {
                        (from + AHEAD).min(steps)
                    };
                    let part = resumed
                        .step_along(&experiment.scene, &experiment.path[from..end])
                        .unwrap_or_else(|e| panic!("from state {from}: {}", e.error));
                    assert_continues(&whole, &part, from, "from positions and lengths");
                    // From the positions alone (lengths recomputed, to the last bits): accepted.
                    let mut recomputed = Chain::from_points(state(&whole, from))
                        .and_then(|c| c.with_settings(settings))
                        .unwrap();
                    recomputed
                        .check_clear(&experiment.scene)
                        .unwrap_or_else(|e| panic!("state {from}: {e}"));
                    recomputed
                        .step_along(
                            &experiment.scene,
                            &experiment.path[from..(from + 1).min(steps)],
                        )
                        .unwrap_or_else(|e| {
                            panic!("from state {from}, lengths recomputed: {}", e.error)
                        });
                }
                // The last state, too.
                Chain::from_points_and_lengths(state(&whole, steps), lengths)
                    .and_then(|c| c.with_settings(settings))
                    .unwrap()
                    .check_clear(&experiment.scene)
                    .unwrap();
                // The chain object itself, stopped and continued.
                let mut stopped = chain.clone();
                let first = stopped
                    .step_along(&experiment.scene, &experiment.path[..200])
                    .unwrap();
                let rest = stopped
                    .step_along(&experiment.scene, &experiment.path[200..])
                    .unwrap();
                assert_continues(&whole, &first, 0, "the first 200 steps");
                assert_continues(&whole, &rest, 200, "the chain continued");
                println!(
                    "{:?}: {steps} states resumed, {in_contact} of them with a link in contact",
                    settings.clearance
                );
                assert!(in_contact > 50);
            }

            #[test]
            fn every_state_of_the_paper_rule_resumes() {
                resume_every_state(LinkStepSettings::paper());
            }

            #[test]
            fn every_state_of_the_whole_body_resumes() {
                resume_every_state(LinkStepSettings::default());
                resume_every_state(LinkStepSettings {
                    body_radius: $radius,
                    ..LinkStepSettings::default()
                });
            }
        }
    };
}

resume_tests!(plane, hypersnake2d, 0.02);
resume_tests!(space, hypersnake3d, 0.1);
