//! The tunnelling guard's cost on the fields of `benches/clutter.rs`: each field's kept states
//! stepped with the guard and without it (`with_max_substeps(1)`), one pass of each in turn
//! (`rounds` times, so that both see the same machine); median time per link step of each, and
//! their ratio.
//!
//! ```sh
//! cargo run --release -p hypersnake-benches --example guard -- 2 random_field 15
//! ```
//!
//! Arguments: dimension, field (`field`, `field_body`: the meander at 1,000 links;
//! `small_obstacles`, `random_field`: as in `benches/clutter.rs`; `moonshot_paper`,
//! `moonshot_body`: the moonshot's clutter, 10,000 links), rounds.

use std::time::Instant;

macro_rules! run {
    ($dim:ident, $crate_name:ident, $field:expr, $rounds:expr) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name::LinkStepSettings;
        let body = LinkStepSettings {
            body_radius: 0.05 * hypersnake_benches::MEANDER_LINK,
            ..LinkStepSettings::default()
        };
        let guarded = match $field {
            "field" => workload::meander_with(1_000, true, 60, 8, LinkStepSettings::paper()),
            "field_body" => workload::meander_with(1_000, true, 60, 8, LinkStepSettings::default()),
            "small_obstacles" => {
                workload::clutter(1_000, 10_000, LinkStepSettings::paper(), 8, [0.1, 0.3]).clutter
            }
            "random_field" => {
                workload::clutter(500, 500, LinkStepSettings::default(), 8, [0.2, 0.6]).clutter
            }
            "moonshot_paper" => workload::moonshot(10_000, 10_000, LinkStepSettings::paper(), 4).clutter,
            "moonshot_body" => workload::moonshot(10_000, 10_000, body, 4).clutter,
            other => panic!("unknown field {other}"),
        };
        let unguarded = guarded.unguarded();
        let mut substeps = Vec::new();
        for (chain, head) in guarded.fresh_chains().iter_mut().zip(&guarded.heads) {
            substeps.push(chain.step(&guarded.scene, head).expect("feasible").substeps);
        }
        let mut times = [Vec::new(), Vec::new()];
        for _ in 0..$rounds {
            for (k, snapshots) in [&guarded, &unguarded].into_iter().enumerate() {
                let mut chains = snapshots.fresh_chains();
                let start = Instant::now();
                std::hint::black_box(snapshots.step_all(&mut chains));
                times[k].push(start.elapsed().as_secs_f64());
            }
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_unstable_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let (with, without) = (median(&mut times[0]), median(&mut times[1]));
        let per_link = 1e9 / guarded.link_steps() as f64;
        println!(
            "{}D {}: sub-steps {substeps:?}; guarded {:.1} ns, unguarded {:.1} ns a link step (medians of {} interleaved passes): {:.3}x",
            $crate_name::DIM,
            $field,
            with * per_link,
            without * per_link,
            $rounds,
            with / without
        );
    }};
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |k: usize, default: &str| args.get(k).cloned().unwrap_or_else(|| default.into());
    let dim: u32 = arg(1, "2").parse().expect("dimension");
    let field = arg(2, "random_field");
    let rounds: usize = arg(3, "15").parse().expect("rounds");
    match dim {
        2 => run!(dim2, hypersnake2d, field.as_str(), rounds),
        3 => run!(dim3, hypersnake3d, field.as_str(), rounds),
        _ => panic!("dimension 2 or 3"),
    }
}
