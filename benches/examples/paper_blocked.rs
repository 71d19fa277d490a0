//! The paper's experiments' blocked link steps (the workload of `link_step`'s
//! `solver/paper_*` groups), replayed one at a time: mean time and iterations a step, a digest
//! of the answers, and the steps settled in one iteration timed apart; a driver for profiling
//! and for timing two builds against each other. With `DUMP=<file>` it writes every answer's
//! coordinates, a line a step, to compare two builds' answers.
//!
//! ```sh
//! cargo run --release -p hypersnake-benches --example paper_blocked -- 3 20
//! ```
use std::time::Instant;

macro_rules! run {
    ($dim:ident, $passes:expr) => {{
        use hypersnake_benches::$dim as workload;
        let problems = workload::paper_blocked_problems();
        let mut solver = workload::paper_solver();
        let mut iterations = 0u64;
        let mut digest = 0u64;
        for p in &problems {
            let o = p.solve(&mut solver);
            iterations += o.iterations as u64;
            for c in o.position.coords.iter() {
                digest = digest.rotate_left(5) ^ c.to_bits();
            }
        }
        let start = Instant::now();
        for _ in 0..$passes {
            for p in &problems {
                std::hint::black_box(p.solve(&mut solver));
            }
        }
        let per = start.elapsed().as_secs_f64() / ($passes * problems.len()) as f64;
        // The steps settled in one iteration (a closed form), timed apart.
        let quick: Vec<_> = problems
            .iter()
            .filter(|p| p.solve(&mut solver).iterations <= 1)
            .collect();
        let begin = Instant::now();
        for _ in 0..$passes {
            for p in &quick {
                std::hint::black_box(p.solve(&mut solver));
            }
        }
        let quick_per = begin.elapsed().as_secs_f64() / ($passes * quick.len().max(1)) as f64;
        println!(
            "{} settled in one iteration, {:.3} us a step",
            quick.len(),
            quick_per * 1e6
        );
        if let Some(path) = std::env::var_os("DUMP") {
            let text: String = problems
                .iter()
                .map(|p| format!("{:?}\n", p.solve(&mut solver).position.coords.as_slice()))
                .collect();
            std::fs::write(path, text).unwrap();
        }
        println!(
            "{} blocked steps, {:.3} us a step, {:.1} iterations a step, digest {digest:016x}",
            problems.len(),
            per * 1e6,
            iterations as f64 / problems.len() as f64
        );
    }};
}

fn main() {
    let dim: u32 = std::env::args().nth(1).map_or(3, |s| s.parse().unwrap());
    let passes: usize = std::env::args().nth(2).map_or(20, |s| s.parse().unwrap());
    if dim == 2 {
        run!(dim2, passes)
    } else {
        run!(dim3, passes)
    }
}
