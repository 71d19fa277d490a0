//! `simulate_with` on one thread against two, interleaved (one run of each in turn, `rounds`
//! times) so that both see the same machine: median time per link step of each and their
//! ratio. The workload: the meander of the `chain_step` benches (`free`: obstacles 1,000 away;
//! `field`: an obstacle inside every turn) or the moonshot's clutter, 16 consecutive steps of
//! one body after 60 warm-up steps, paper rule.
//!
//! ```sh
//! cargo run --release -p hypersnake-benches --example wavefront -- 3 free 10000 20
//! ```
//!
//! Arguments: dimension, workload (`free`, `field`, `moonshot`), links, rounds; optionally
//! `forced` (`min_links: 0`, two threads even below `PARALLEL_MIN_LINKS`). Also printed: the
//! CPU time of all the two-thread runs over that of the one-thread runs (from `/proc`, in
//! 1/100 s), which says what the threads cost besides the work, whatever the machine's load.

use std::time::Instant;

/// The process's CPU time so far (user and system, all threads, those ended too), in seconds,
/// from `/proc/self/stat` (clock ticks of 1/100 s); 0 where that is not readable.
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // Fields after the command name (which may hold spaces), from field 3 on.
    let rest = stat.rsplit_once(')').map_or("", |(_, rest)| rest);
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = fields[11..13]
        .iter()
        .filter_map(|f| f.parse::<f64>().ok())
        .sum();
    ticks / 100.0
}

macro_rules! run {
    ($dim:ident, $crate_name:ident, $workload:expr, $links:expr, $rounds:expr, $forced:expr) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name::{LinkStepSettings, SimulateOptions};
        let settings = LinkStepSettings::paper();
        let snapshots = match $workload {
            "free" => workload::meander_with($links, false, 60, 16, settings),
            "field" => workload::meander_with($links, true, 60, 16, settings),
            "moonshot" => workload::moonshot($links, $links, settings, 16).clutter,
            other => panic!("unknown workload {other}"),
        };
        let min_links = if $forced { 0 } else { $crate_name::PARALLEL_MIN_LINKS };
        let mut times = [Vec::new(), Vec::new()];
        let mut cpu = [0.0, 0.0];
        let mut results = Vec::new();
        for _ in 0..$rounds {
            for (k, threads) in [1, 2].into_iter().enumerate() {
                let mut chain = snapshots.chains[0].clone();
                let options = SimulateOptions { threads, min_links };
                let (start, cpu_start) = (Instant::now(), cpu_seconds());
                let trajectory = chain.step_along_with(&snapshots.scene, &snapshots.heads, &options, &mut |_| false)
                    .expect("feasible");
                times[k].push(start.elapsed().as_secs_f64());
                cpu[k] += cpu_seconds() - cpu_start;
                if results.len() < 2 {
                    results.push(trajectory);
                }
            }
        }
        assert_eq!(results[0], results[1], "the two runs differ");
        let per_link = 1e9 / snapshots.link_steps() as f64;
        let median = |v: &mut Vec<f64>| {
            v.sort_unstable_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let (one, two) = (median(&mut times[0]), median(&mut times[1]));
        println!(
            "{}D {} n = {}: 1 thread {:.1} ns, 2 threads {:.1} ns a link step (medians of {} interleaved runs): {:.2}x; CPU time, 2 threads / 1: {:.2}",
            $crate_name::DIM,
            $workload,
            $links,
            one * per_link,
            two * per_link,
            $rounds,
            one / two,
            cpu[1] / cpu[0]
        );
    }};
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |k: usize, default: &str| args.get(k).cloned().unwrap_or_else(|| default.into());
    let dim: u32 = arg(1, "3").parse().expect("dimension");
    let workload = arg(2, "free");
    let links: usize = arg(3, "10000").parse().expect("links");
    let rounds: usize = arg(4, "20").parse().expect("rounds");
    let forced = arg(5, "") == "forced";
    match dim {
        2 => run!(dim2, hypersnake2d, workload.as_str(), links, rounds, forced),
        3 => run!(dim3, hypersnake3d, workload.as_str(), links, rounds, forced),
        _ => panic!("dimension 2 or 3"),
    }
}
