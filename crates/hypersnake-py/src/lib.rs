//! Python bindings of hypersnake: the extension module `hypersnake._core`.
//!
//! Every Python object holds a [`Dim`]: the `hypersnake2d` or the `hypersnake3d` value. The
//! wrapper logic is written once, in the bodies of [`dim!`] (and [`by_dim!`] and [`dims!`],
//! which go through it), which expand each body twice with `hs` naming the crate of that
//! dimension (the two crates are compiled from one source and have the same names). `dim!` is
//! the only place that names a core crate.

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

/// The one place that names the core crates: runs a body in one dimension with `hs` naming that
/// dimension's crate and `InDim` putting a core value into its [`Dim`] (`InDim(chain)` is
/// `Dim::D2(chain)` in 2D, `Dim::D3(chain)` in 3D).
///
/// - `dim!(value, binding => body)`: on the value inside a [`Dim`], once per dimension;
/// - `dim!(2 => body)`, `dim!(3 => body)`: in one dimension (code of that dimension only, or
///   what does not depend on it);
/// - `dim!(type Name)`: the type `Dim<hypersnake2d::Name, hypersnake3d::Name>` (a path works
///   too: `dim!(type kinematics::JointAngles)`); `dim!(type 2 Name)`, `dim!(type 3 Name)`: one
///   crate's type;
/// - `dim!(items macro_name)`: `macro_name!(hypersnake2d); macro_name!(hypersnake3d);`, for
///   items (trait impls) written once for both crates.
///
/// [`by_dim!`] dispatches on a dimension number and [`dims!`] on two values: both through this.
#[macro_export]
macro_rules! dim {
    (2 => $body:expr) => {{
        #[allow(unused_imports)]
        use hypersnake2d as hs;
        #[allow(unused_imports)]
        use $crate::Dim::D2 as InDim;
        $body
    }};
    (3 => $body:expr) => {{
        #[allow(unused_imports)]
        use hypersnake3d as hs;
        #[allow(unused_imports)]
        use $crate::Dim::D3 as InDim;
        $body
    }};
    (type 2 $($name:ident)::+) => { hypersnake2d::$($name)::+ };
    (type 3 $($name:ident)::+) => { hypersnake3d::$($name)::+ };
    (type $($name:ident)::+) => {
        $crate::Dim<hypersnake2d::$($name)::+, hypersnake3d::$($name)::+>
    };
    (items $macro:ident) => {
        $macro!(hypersnake2d);
        $macro!(hypersnake3d);
    };
    ($value:expr, $binding:pat => $body:expr) => {
        match $value {
            $crate::Dim::D2($binding) => $crate::dim!(2 => $body),
            $crate::Dim::D3($binding) => $crate::dim!(3 => $body),
        }
    };
}

/// Runs `$body` in the dimension `$dim` (a number already checked to be 2 or 3: anything but 2
/// is 3), as [`dim!`] does: `by_dim!(dim => body)`.
#[macro_export]
macro_rules! by_dim {
    ($dim:expr => $body:expr) => {
        if $dim == 2 {
            $crate::dim!(2 => $body)
        } else {
            $crate::dim!(3 => $body)
        }
    };
}

/// Runs `$body` on two [`Dim`] values of the same dimension, as [`dim!`] does, or evaluates
/// `$mismatch` when their dimensions differ.
#[macro_export]
macro_rules! dims {
    (($a:expr, $b:expr), ($x:pat, $y:pat) => $body:expr, _ => $mismatch:expr) => {
        match ($a, $b) {
            ($crate::Dim::D2($x), $crate::Dim::D2($y)) => $crate::dim!(2 => $body),
            ($crate::Dim::D3($x), $crate::Dim::D3($y)) => $crate::dim!(3 => $body),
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
