//! Python bindings of hypersnake: the extension module `hypersnake._core`.
//!
//! Every Python object holds a [`Dim`]: the `hypersnake2d` or the `hypersnake3d` value. The
//! wrapper logic is written once, in the bodies of [`dim!`] and [`dims!`], which expand each
//! body twice with `hs` naming the crate of that dimension (the two crates are compiled from
//! one source and have the same names).

use pyo3::prelude::*;

mod boundary;
mod chain;
mod errors;
mod experiments;
mod fixed_base;
mod head_path;
mod input;
mod joint_angles;
mod kinds;
mod link_step;
mod obstacle;
mod output;
mod report;
mod scene;
mod scene_json;
mod settings;
mod shared;
mod signals;
mod simulate;
mod timing;
mod tractrix;
mod trajectory;
mod watch;

/// A value of the 2D crate or of the 3D crate.
#[derive(Clone, Debug)]
pub enum Dim<A, B> {
    /// `hypersnake2d`.
    D2(A),
    /// `hypersnake3d`.
    D3(B),
}

impl<A, B> Dim<A, B> {
    /// 2 or 3.
    pub fn dim(&self) -> usize {
        match self {
            Dim::D2(_) => 2,
            Dim::D3(_) => 3,
        }
    }
}

/// Runs `$body` on the value inside a [`Dim`], with `hs` naming that dimension's crate.
#[macro_export]
macro_rules! dim {
    ($value:expr, $binding:pat => $body:expr) => {
        match $value {
            $crate::Dim::D2($binding) => {
                #[allow(unused_imports)]
                use hypersnake2d as hs;
                $body
            }
            $crate::Dim::D3($binding) => {
                #[allow(unused_imports)]
                use hypersnake3d as hs;
                $body
            }
        }
    };
}

/// Runs `$body` on two [`Dim`] values of the same dimension (`hs` naming its crate), or
/// evaluates `$mismatch` when their dimensions differ.
#[macro_export]
macro_rules! dims {
    (($a:expr, $b:expr), ($x:pat, $y:pat) => $body:expr, _ => $mismatch:expr) => {
        match ($a, $b) {
            ($crate::Dim::D2($x), $crate::Dim::D2($y)) => {
                #[allow(unused_imports)]
                use hypersnake2d as hs;
                $body
            }
            ($crate::Dim::D3($x), $crate::Dim::D3($y)) => {
                #[allow(unused_imports)]
                use hypersnake3d as hs;
                $body
            }
            _ => $mismatch,
        }
    };
}

/// Rust-side obstacle-avoiding follow-the-leader (tractrix) motion of snake robots and ropes.
///
/// Use the package ``hypersnake``, which re-exports everything here.
#[pymodule]
fn _core(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(module)?;
    obstacle::register(module)?;
    settings::register(module)?;
    report::register(module)?;
    scene::register(module)?;
    chain::register(module)?;
    trajectory::register(module)?;
    simulate::register(module)?;
    experiments::register(module)?;
    head_path::register(module)?;
    timing::register(module)?;
    link_step::register(module)?;
    tractrix::register(module)?;
    joint_angles::register(module)?;
    fixed_base::register(module)?;
    Ok(())
}
