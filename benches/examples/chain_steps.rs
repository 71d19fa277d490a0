//! A profiling and comparison driver for whole chain steps: steps fresh copies of the
//! `chain_step` bench's meander snapshots (`hypersnake_benches::dim2::meander_with`, 60 warm-up
//! steps, 8 consecutive states) `passes` times and prints the median time per link step over
//! the passes, for `perf record` / `perf stat` and for comparing two builds run alternately
//! (criterion's saved baselines do not compare across build directories).
//!
//! ```sh
//! cargo run --release -p hypersnake-benches --example chain_steps -- 2 free 100 paper 2000
//! perf record -g target/release/examples/chain_steps 3 field 10000 paper 20
//! ```
//!
//! Arguments: dimension (2 or 3), workload (`free`: the meander's obstacles 1,000 away;
//! `field`: an obstacle inside every turn), links, rule (`paper` or `body`), passes. Only the
//! steps are timed: the copies are made before each pass's clock starts. A second line gives
//! the floor: the same steps by the bare closed form `a + l (q - a)/|q - a|`, link after link;
//! a third a digest of the steps' results (positions, contacts, reports), equal for two builds
//! exactly when they step the chains the same to the bit.

use std::time::Instant;

const WARM_UP: usize = 60;
const STATES: usize = 8;

macro_rules! run {
    ($dim:ident, $crate_name:ident, $field:expr, $links:expr, $rule:expr, $passes:expr) => {{
        use hypersnake_benches::$dim as workload;
        use $crate_name::LinkStepSettings;
        let settings = match $rule {
            "paper" => LinkStepSettings::paper(),
            "body" => LinkStepSettings::default(),
            other => panic!("unknown rule {other}"),
        };
        let snapshots = workload::meander_with($links, $field, WARM_UP, STATES, settings);
        let mut times = Vec::with_capacity($passes);
        let mut contacts = 0_u64;
        for _ in 0..$passes {
            let mut chains = snapshots.fresh_chains();
            let start = Instant::now();
            contacts += std::hint::black_box(snapshots.step_all(&mut chains)) as u64;
            times.push(start.elapsed().as_secs_f64());
        }
        times.sort_unstable_by(f64::total_cmp);
        let per_link = 1e9 / snapshots.link_steps() as f64;
        // A digest of everything the steps produce, to compare two builds bit for bit.
        let mut digest = Digest::default();
        let mut chains = snapshots.fresh_chains();
        for (chain, head) in chains.iter_mut().zip(&snapshots.heads) {
            let report = chain.step(&snapshots.scene, head).expect("the workload is feasible");
            digest.add(report.min_clearance.to_bits());
            digest.add(u64::from(report.links_in_contact));
            digest.add(u64::from(report.iterations));
            digest.add(u64::from(report.fallbacks));
            digest.add(u64::from(report.substeps));
            for point in chain.positions() {
                point.coords.iter().for_each(|x| digest.add(x.to_bits()));
            }
            chain.link_contacts().iter().for_each(|&c| digest.add(u64::from(c)));
        }
        println!("digest {:016x}", digest.0);
        // The floor: the same chains stepped by the bare closed form, link after link (each
        // anchor is the link in front's answer, so the links do not overlap as independent
        // closed-form steps do).
        let mut bare = Vec::with_capacity($passes);
        let mut joints: Vec<Vec<$crate_name::Point>> = snapshots
            .chains
            .iter()
            .map(|chain| chain.positions().to_vec())
            .collect();
        for _ in 0..$passes {
            for (joints, chain) in joints.iter_mut().zip(&snapshots.chains) {
                joints.copy_from_slice(chain.positions());
            }
            let start = Instant::now();
            for ((joints, chain), head) in joints.iter_mut().zip(&snapshots.chains).zip(&snapshots.heads) {
                let mut anchor = *head;
                joints[0] = anchor;
                for (joint, &length) in joints[1..].iter_mut().zip(chain.lengths()) {
                    anchor = workload::closed_form(&anchor, joint, length);
                    *joint = anchor;
                }
            }
            std::hint::black_box(&joints);
            bare.push(start.elapsed().as_secs_f64());
        }
        bare.sort_unstable_by(f64::total_cmp);
        println!(
            "{}D {} n = {}: bare closed-form chain step: median {:.1} ns a link step",
            $crate_name::DIM,
            if $field { "field" } else { "free" },
            $links,
            bare[bare.len() / 2] * per_link
        );
        println!(
            "{}D {} n = {} {}: median {:.1} ns a link step (min {:.1}), {:.2}% of link steps in contact",
            $crate_name::DIM,
            if $field { "field" } else { "free" },
            $links,
            $rule,
            times[times.len() / 2] * per_link,
            times[0] * per_link,
            100.0 * contacts as f64 / ($passes as f64 * snapshots.link_steps() as f64)
        );
    }};
}

/// FNV-1a over 64-bit words.
struct Digest(u64);

impl Default for Digest {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Digest {
    fn add(&mut self, word: u64) {
        for byte in word.to_le_bytes() {
            self.0 = (self.0 ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dim = args.get(1).map_or("2", String::as_str);
    let field = match args.get(2).map_or("free", String::as_str) {
        "free" => false,
        "field" => true,
        other => panic!("unknown workload {other}"),
    };
    let links: usize = args.get(3).map_or(100, |n| n.parse().expect("links"));
    let rule = args.get(4).map_or("paper", String::as_str);
    let passes: usize = args.get(5).map_or(100, |p| p.parse().expect("passes"));
    match dim {
        "2" => run!(dim2, hypersnake2d, field, links, rule, passes),
        "3" => run!(dim3, hypersnake3d, field, links, rule, passes),
        other => panic!("unknown dimension {other}"),
    }
}
