//! A profiling driver: solves one of the link-step benches' problem sets `passes` times and
//! prints the time per link step, for `perf record` / `perf stat` (criterion's own process
//! also builds every workload, which would dominate a profile).
//!
//! ```sh
//! cargo run --release -p hypersnake-benches --example solve_sets -- 3 blocked_one paper 20
//! perf stat -e instructions target/release/examples/solve_sets 3 blocked_wedge paper 5
//! ```
//!
//! Arguments: dimension (2 or 3), set (`free_far`, `free_near`, `blocked_one`,
//! `blocked_wedge`), rule (`paper` or `body`), passes.

use hypersnake_benches::PROBLEMS;
use std::time::Instant;

macro_rules! run {
    ($dim:ident, $crate_name:ident, $set:expr, $rule:expr, $passes:expr) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name::{link_step::LinkStepSolver, LinkStepSettings};
        let problems = match $set {
            "free_far" => workload::free_far_problems(PROBLEMS, 11),
            "free_near" => workload::free_near_problems(PROBLEMS, 12),
            "blocked_one" => workload::one_obstacle_problems(PROBLEMS, 13),
            "blocked_wedge" => workload::wedge_problems(PROBLEMS, 14),
            other => panic!("unknown set {other}"),
        };
        let settings = match $rule {
            "paper" => LinkStepSettings::paper(),
            "body" => LinkStepSettings::default(),
            other => panic!("unknown rule {other}"),
        };
        let mut solver = LinkStepSolver::new(settings).expect("valid settings");
        let mut iterations = 0_u64;
        let start = Instant::now();
        for _ in 0..$passes {
            for problem in &problems {
                iterations += std::hint::black_box(problem.solve(&mut solver)).iterations as u64;
            }
        }
        let steps = ($passes * problems.len()) as f64;
        println!(
            "{}D {} {}: {:.3} µs a link step, {:.1} iterations a step",
            $crate_name::DIM,
            $set,
            $rule,
            start.elapsed().as_secs_f64() * 1e6 / steps,
            iterations as f64 / steps
        );
        // A digest of every field of one pass's outcomes, to compare two builds bit for bit.
        let mut digest = 0xcbf2_9ce4_8422_2325_u64;
        for problem in &problems {
            let outcome = problem.solve(&mut solver);
            let fields = format!(
                "{:?}{:?}{:x}{}{}{:?}",
                outcome.status,
                outcome
                    .position
                    .coords
                    .iter()
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>(),
                outcome.clearance.to_bits(),
                outcome.iterations,
                outcome.at_bend_limit,
                outcome.contacts.indices()
            ) + &outcome.contacts.len().to_string();
            for byte in fields.bytes() {
                digest = (digest ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
            }
        }
        println!("digest {digest:016x}");
    }};
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dim = args.get(1).map_or("3", String::as_str);
    let set = args.get(2).map_or("blocked_one", String::as_str);
    let rule = args.get(3).map_or("paper", String::as_str);
    let passes: usize = args.get(4).map_or(10, |p| p.parse().expect("passes"));
    match dim {
        "2" => run!(dim2, hypersnake2d, set, rule, passes),
        "3" => run!(dim3, hypersnake3d, set, rule, passes),
        other => panic!("unknown dimension {other}"),
    }
}
