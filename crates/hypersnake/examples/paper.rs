//! The paper's two experiments (Menon & Ghosal, Sec. III), with their figures of merit.
//!
//! Run with `cargo run --release --example paper`.

use std::time::Instant;

macro_rules! run_experiment {
    ($dim:ident) => {{
        use hypersnake::$dim::{paper_scenes::paper_experiment, simulate, Scene};
        let experiment = paper_experiment();
        let trajectory = simulate(&experiment.scene, &experiment.chain, &experiment.path)
            .expect("the paper scene is feasible");
        let links = trajectory.links();
        let steps = trajectory.steps();
        // Time: median of 7 whole runs.
        let mut seconds: Vec<f64> = (0..7)
            .map(|_| {
                let mut chain = experiment.chain.clone();
                let start = Instant::now();
                // The copy outside the clock: the time is the steps'.
                let run = chain
                    .step_along(&experiment.scene, &experiment.path)
                    .unwrap();
                let elapsed = start.elapsed().as_secs_f64();
                assert_eq!(run.positions(), trajectory.positions());
                elapsed
            })
            .collect();
        seconds.sort_by(f64::total_cmp);
        let median = seconds[seconds.len() / 2];
        let min_clearance = (0..=steps)
            .flat_map(|s| (0..=links).map(move |j| (s, j)))
            .map(|(s, j)| experiment.scene.clearance(&trajectory.joint(s, j)))
            .fold(f64::INFINITY, f64::min);
        let contact_steps = trajectory
            .reports()
            .iter()
            .filter(|r| r.links_in_contact > 0)
            .count();
        let fallbacks: u32 = trajectory.reports().iter().map(|r| r.fallbacks).sum();
        let contacts: u64 = trajectory
            .reports()
            .iter()
            .map(|r| r.links_in_contact as u64)
            .sum();
        let iterations: u64 = trajectory
            .reports()
            .iter()
            .map(|r| r.iterations as u64)
            .sum();
        let mean_displacement = |joint: usize| {
            (1..=steps)
                .map(|s| (trajectory.joint(s, joint) - trajectory.joint(s - 1, joint)).norm())
                .sum::<f64>()
                / steps as f64
        };
        let free = simulate(&Scene::default(), &experiment.chain, &experiment.path).unwrap();
        let penetrating = (1..=steps)
            .filter(|&s| (0..=links).any(|j| experiment.scene.clearance(&free.joint(s, j)) < 0.0))
            .count();
        println!(
            "{} ({} links, {} steps, {} obstacles)",
            experiment.name,
            links,
            steps,
            experiment.scene.obstacles().len()
        );
        println!(
            "  max relative link-length error  {:.2e}",
            trajectory.max_link_length_error(experiment.chain.lengths())
        );
        println!("  minimum joint clearance (g - 1) {:.3e}", min_clearance);
        println!("  steps with a link in contact    {contact_steps} of {steps}");
        println!(
            "  link steps solved by fallback   {fallbacks} of {}",
            steps * links
        );
        println!(
            "  iterations per blocked link step {:.1} ({contacts} blocked link steps)",
            iterations as f64 / contacts.max(1) as f64
        );
        println!(
            "  free (obstacle-blind) body      penetrates at {:.1}% of steps",
            100.0 * penetrating as f64 / steps as f64
        );
        println!(
            "  mean displacement per step      head {:.4}, link 1 {:.4}, middle {:.4}, tail {:.4}",
            mean_displacement(0),
            mean_displacement(1),
            mean_displacement(links / 2),
            mean_displacement(links)
        );
        println!(
            "  time per whole run (median of 7) {:.3} ms = {:.0} ns per link step",
            1e3 * median,
            1e9 * median / (steps * links) as f64
        );
    }};
}

fn main() {
    run_experiment!(dim2);
    run_experiment!(dim3);
}
