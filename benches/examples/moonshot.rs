//! The moonshot workload (`benches/src/moonshot.rs`) outside criterion: builds it, prints how
//! many links touch an obstacle at each kept step, and times the steps in clutter and in empty
//! space, one pass over the kept states of each in turn (`passes` times, so that both see the
//! same machine): the medians and their ratio; for `perf record` too.
//!
//! ```sh
//! cargo run --release -p hypersnake-benches --example moonshot -- 3 paper 10000 3
//! perf record -g target/release/examples/moonshot 3 body 10000 3
//! ```
//!
//! Arguments: dimension (2 or 3), rule (`paper`, `body`: whole body, radius 0.05 links, or
//! `body0`: radius 0), links, passes; optionally obstacles (default: as many as links) and
//! their smallest and largest semi-axes in links (default 0.3 and 1.5, the moonshot's),
//! `unguarded` (or `guarded`) to time the steps with the tunnelling guard off (on), and how
//! many obstacles go where the body will press (default `MOONSHOT_TOUCHING`; 0: near, none
//! touched, as the `near_2d` / `near_3d` benches).

use std::time::Instant;

macro_rules! run {
    ($dim:ident, $crate_name:ident, $rule:expr, $links:expr, $passes:expr, $obstacles:expr, $sizes:expr, $unguarded:expr, $touching:expr) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name::LinkStepSettings;
        let settings = match $rule {
            "paper" => LinkStepSettings::paper(),
            "body" => LinkStepSettings {
                body_radius: 0.05 * hypersnake_benches::MEANDER_LINK,
                ..LinkStepSettings::default()
            },
            "body0" => LinkStepSettings::default(),
            other => panic!("unknown rule {other}"),
        };
        let built = Instant::now();
        let moonshot =
            workload::clutter_touching($links, $obstacles, settings, 8, $sizes, $touching);
        eprintln!("built in {:.1} s", built.elapsed().as_secs_f64());
        let (clutter, empty) = if $unguarded {
            (moonshot.clutter.unguarded(), moonshot.empty.unguarded())
        } else {
            (moonshot.clutter, moonshot.empty)
        };
        let workloads = [("clutter", &clutter), ("empty", &empty)];
        for (name, snapshots) in workloads {
            let mut touching = Vec::new();
            for (chain, head) in snapshots.fresh_chains().iter_mut().zip(&snapshots.heads) {
                let report = chain.step(&snapshots.scene, head).expect("feasible");
                touching.push((report.links_in_contact, report.substeps, report.fallbacks));
            }
            println!("{name}: (links in contact, sub-steps, fallbacks) per step {touching:?}");
        }
        // One pass of each in turn, so that both see the same machine.
        let mut times = [Vec::new(), Vec::new()];
        for _ in 0..$passes {
            for (k, (_, snapshots)) in workloads.iter().enumerate() {
                let mut chains = snapshots.fresh_chains();
                let start = Instant::now();
                std::hint::black_box(snapshots.step_all(&mut chains));
                times[k].push(start.elapsed().as_secs_f64() / snapshots.chains.len() as f64);
            }
        }
        for v in times.iter_mut() {
            v.sort_unstable_by(f64::total_cmp);
        }
        let (clutter_time, empty_time) = (times[0][$passes / 2], times[1][$passes / 2]);
        println!(
            "{}D {}: clutter {:.3} ms, empty {:.3} ms a step (medians of {} interleaved passes): {:.1}x",
            $crate_name::DIM,
            $rule,
            1e3 * clutter_time,
            1e3 * empty_time,
            $passes,
            clutter_time / empty_time
        );
    }};
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |k: usize, default: &str| args.get(k).cloned().unwrap_or_else(|| default.into());
    let dim: u32 = arg(1, "3").parse().expect("dimension");
    let rule = arg(2, "paper");
    let links: usize = arg(3, "10000").parse().expect("links");
    let passes: usize = arg(4, "3").parse().expect("passes");
    let obstacles: usize = arg(5, &links.to_string()).parse().expect("obstacles");
    let sizes = [
        arg(6, "0.3").parse().expect("smallest semi-axis"),
        arg(7, "1.5").parse().expect("largest semi-axis"),
    ];
    let unguarded = arg(8, "") == "unguarded";
    let touching: usize = arg(
        9,
        &hypersnake_benches::moonshot::MOONSHOT_TOUCHING.to_string(),
    )
    .parse()
    .expect("touching obstacles");
    match dim {
        2 => run!(
            dim2,
            hypersnake2d,
            rule.as_str(),
            links,
            passes,
            obstacles,
            sizes,
            unguarded,
            touching
        ),
        3 => run!(
            dim3,
            hypersnake3d,
            rule.as_str(),
            links,
            passes,
            obstacles,
            sizes,
            unguarded,
            touching
        ),
        _ => panic!("dimension 2 or 3"),
    }
}
