//! Writes the positions of the paper's two experiments, computed by the Rust crates alone
//! (`paper_experiment()` then `simulate`), as raw little-endian f64 files `paper-2d.f64` and
//! `paper-3d.f64` in the directory given (default `.`), and prints their shapes. The Python
//! test suite compares them byte for byte with `hypersnake.simulate` run from Python.
//!
//! ```text
//! cargo run --release -p hypersnake-py --example paper_positions -- OUT_DIR
//! ```

use std::io::Write;
use std::path::PathBuf;

macro_rules! write_experiment {
    ($crate_name:ident, $dir:expr) => {{
        use $crate_name as hs;
        let mut experiment = hs::paper_scenes::paper_experiment();
        let trajectory = experiment
            .chain
            .step_along(&experiment.scene, &experiment.path)
            .expect("the paper experiment runs");
        let path = $dir.join(format!("{}.f64", experiment.name));
        let mut file = std::io::BufWriter::new(std::fs::File::create(&path)?);
        for value in trajectory.positions() {
            file.write_all(&value.to_le_bytes())?;
        }
        file.flush()?;
        println!(
            "{} {} {} {} {}",
            experiment.name,
            trajectory.steps() + 1,
            trajectory.links() + 1,
            hs::DIM,
            path.display()
        );
    }};
}

fn main() -> std::io::Result<()> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| String::from(".")));
    std::fs::create_dir_all(&dir)?;
    write_experiment!(hypersnake2d, dir);
    write_experiment!(hypersnake3d, dir);
    Ok(())
}
