//! Turning Python inputs (any array-like) into checked Rust values, with errors that name the
//! argument and the shape expected.

use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyFloat, PyInt, PyList, PyModule, PyTuple};

use crate::errors::invalid;

static NUMPY: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

fn numpy(py: Python<'_>) -> PyResult<&Bound<'_, PyModule>> {
    Ok(NUMPY
        .get_or_try_init(py, || py.import("numpy").map(Bound::unbind))?
        .bind(py))
}

/// A real array of any shape, as float64: float64 arrays pass through (no copy), integer and
/// other float arrays and nested sequences are converted; anything else is an
/// `InvalidInputError` naming `name` and `expected`.
pub fn float_array<'py>(
    value: &Bound<'py, PyAny>,
    name: &str,
    expected: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let py = value.py();
    if let Ok(array) = value.cast::<PyArrayDyn<f64>>() {
        return Ok(array.clone());
    }
    let describe = |detail: String| invalid(py, format!("{name}: expected {expected}, {detail}"));
    let array = as_array(value, describe)?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "i" | "u" | "f") {
        let dtype = array.getattr("dtype")?.str()?.to_string();
        return Err(describe(format!(
            "got an array of dtype {dtype} (real numbers are needed)"
        )));
    }
    let converted = array.call_method1("astype", ("float64",))?;
    Ok(converted.cast_into::<PyArrayDyn<f64>>()?)
}

/// `numpy.asarray(value)`; when numpy cannot read it, the error `describe` makes of what
/// numpy said, caused by it (an interrupt passes through).
pub fn as_array<'py>(
    value: &Bound<'py, PyAny>,
    describe: impl Fn(String) -> PyErr,
) -> PyResult<Bound<'py, PyAny>> {
    let py = value.py();
    numpy(py)?
        .call_method1("asarray", (value,))
        .map_err(|error| match passed_through(py, error) {
            Ok(error) => with_cause(
                py,
                describe(format!("could not read it as an array ({error})")),
                error,
            ),
            Err(interrupt) => interrupt,
        })
}

fn shape_text(shape: &[usize]) -> String {
    let parts: Vec<String> = shape.iter().map(usize::to_string).collect();
    if parts.len() == 1 {
        format!("({},)", parts[0])
    } else {
        format!("({})", parts.join(", "))
    }
}

fn check_finite(py: Python<'_>, name: &str, values: &[f64], row: usize) -> PyResult<()> {
    if let Some((index, value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        let at = match index.checked_div(row) {
            None => format!("[{index}]"),
            Some(r) => format!("[{r}, {}]", index % row),
        };
        return Err(invalid(
            py,
            format!("{name}{at} is {value}: expected finite numbers"),
        ));
    }
    Ok(())
}

/// A list or tuple of one of `lengths` Python floats or ints, read without numpy: `asarray`
/// and its dtype checks were three quarters of a small call's time (a link step from a list
/// took 9.2 us against 1.9 us from an array). None for anything else (other lengths, bools,
/// numpy scalars, ints beyond 64 bits, nested sequences), which takes numpy's path and its
/// errors, so both paths accept and reject the same inputs.
fn plain_numbers(value: &Bound<'_, PyAny>, lengths: &[usize]) -> Option<Vec<f64>> {
    let read = |item: Bound<'_, PyAny>| -> Option<f64> {
        if let Ok(float) = item.cast::<PyFloat>() {
            return Some(float.value());
        }
        // Exact ints only: a bool is an int to Python but not a number to numpy's dtype check.
        if item.is_exact_instance_of::<PyInt>() {
            // numpy reads such an int as int64 and converts it with the same rounding.
            return item.extract::<i64>().ok().map(|integer| integer as f64);
        }
        None
    };
    if let Ok(list) = value.cast::<PyList>() {
        if !lengths.contains(&list.len()) {
            return None;
        }
        list.iter().map(read).collect()
    } else if let Ok(tuple) = value.cast::<PyTuple>() {
        if !lengths.contains(&tuple.len()) {
            return None;
        }
        tuple.iter().map(read).collect()
    } else {
        None
    }
}

/// The values of a small array: a contiguous one copied as a slice (`to_vec`, without the
/// borrow tracking that `readonly` costs, a fifth of a small call), any other by iteration.
fn small_array_values(array: &Bound<'_, PyArrayDyn<f64>>) -> Vec<f64> {
    array
        .to_vec()
        .unwrap_or_else(|_| array.readonly().as_array().iter().copied().collect())
}

/// The points of a row-major list of numbers, `D` a row (read by [`matrix`] or kept in a spec).
pub fn points<const D: usize>(values: &[f64]) -> Vec<nalgebra::Point<f64, D>> {
    values
        .chunks_exact(D)
        .map(nalgebra::Point::from_slice)
        .collect()
}

/// A vector of exactly `len` finite numbers (shape `(len,)`).
pub fn vector(value: &Bound<'_, PyAny>, name: &str, len: usize) -> PyResult<Vec<f64>> {
    if let Some(values) = plain_numbers(value, &[len]) {
        check_finite(value.py(), name, &values, 0)?;
        return Ok(values);
    }
    let expected = format!("an array of shape ({len},)");
    let array = float_array(value, name, &expected)?;
    let py = value.py();
    if array.shape() != [len] {
        return Err(invalid(
            py,
            format!(
                "{name}: expected shape ({len},), got shape {}",
                shape_text(array.shape())
            ),
        ));
    }
    let values = small_array_values(&array);
    check_finite(py, name, &values, 0)?;
    Ok(values)
}

/// A vector of 2 or 3 finite numbers (a point of either dimension).
pub fn any_point(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    if let Some(values) = plain_numbers(value, &[2, 3]) {
        check_finite(value.py(), name, &values, 0)?;
        return Ok(values);
    }
    let array = float_array(value, name, "an array of shape (2,) or (3,)")?;
    let py = value.py();
    let shape = array.shape();
    if !(shape == [2] || shape == [3]) {
        return Err(invalid(
            py,
            format!(
                "{name}: expected shape (2,) or (3,), got shape {}",
                shape_text(shape)
            ),
        ));
    }
    let values = small_array_values(&array);
    check_finite(py, name, &values, 0)?;
    Ok(values)
}

/// A matrix of shape `(rows, cols)`, flat in row-major order; `rows = None` takes any
/// number of rows, `cols = None` takes 2 or 3 columns. Returns the values and the column count.
pub fn matrix(
    value: &Bound<'_, PyAny>,
    name: &str,
    rows: Option<usize>,
    cols: Option<usize>,
) -> PyResult<(Vec<f64>, usize)> {
    let rows_text = rows.map_or(String::from("n"), |r| r.to_string());
    let cols_text = cols.map_or(String::from("2 or 3"), |c| c.to_string());
    let expected = format!("an array of shape ({rows_text}, {cols_text})");
    let array = float_array(value, name, &expected)?;
    let py = value.py();
    let shape = array.shape().to_vec();
    let ok = shape.len() == 2
        && rows.is_none_or(|r| shape[0] == r)
        && match cols {
            Some(c) => shape[1] == c,
            None => shape[1] == 2 || shape[1] == 3,
        };
    if !ok {
        return Err(invalid(
            py,
            format!(
                "{name}: expected shape ({rows_text}, {cols_text}), got shape {}",
                shape_text(&shape)
            ),
        ));
    }
    let readonly = array.readonly();
    // `as_slice` also accepts Fortran-ordered memory, whose order is not the logical one:
    // take the slice only when the array is C-contiguous, else walk it in logical order.
    let values: Vec<f64> = match readonly.as_slice() {
        Ok(slice) if array.is_c_contiguous() => slice.to_vec(),
        _ => readonly.as_array().iter().copied().collect(),
    };
    check_finite(py, name, &values, shape[1])?;
    Ok((values, shape[1]))
}

/// `f` of each row of `values` (`dim` numbers a row), without the GIL when they are many:
/// other Python threads run meanwhile, and Ctrl-C stops it (the signal handlers run every few
/// milliseconds; what they raise is returned). A handful of rows (one point, a few) keeps the
/// GIL: releasing and taking it back costs about as much as the work.
pub fn map_rows<T: Send>(
    py: Python<'_>,
    values: &[f64],
    dim: usize,
    f: impl Fn(&[f64]) -> T + Sync,
) -> PyResult<Vec<T>> {
    const LONG: usize = 1024;
    const CHUNK: usize = 256;
    if values.len() <= LONG {
        return Ok(values.chunks_exact(dim).map(f).collect());
    }
    let mut signals = crate::signals::Signals::new(py);
    let out = py.detach(|| {
        let mut out = Vec::with_capacity(values.len() / dim);
        for chunk in values.chunks(dim * CHUNK) {
            if signals.stop(CHUNK) {
                return None;
            }
            out.extend(chunk.chunks_exact(dim).map(&f));
        }
        Some(out)
    });
    match (out, signals.raised) {
        (Some(out), _) => Ok(out),
        (None, Some(raised)) => Err(raised),
        (None, None) => unreachable!("a stopped map has what stopped it"),
    }
}

/// `Err(error)` for an error that a conversion must not turn into an `InvalidInputError`
/// (an interrupt, `MemoryError`, `SystemExit`: anything that is no `Exception`, and running
/// out of memory), handed back as it is; `Ok(error)` for the others, which mean the value
/// could not be read.
pub fn passed_through(py: Python<'_>, error: PyErr) -> Result<PyErr, PyErr> {
    let ordinary = error.is_instance_of::<pyo3::exceptions::PyException>(py)
        && !error.is_instance_of::<pyo3::exceptions::PyMemoryError>(py);
    if ordinary {
        Ok(error)
    } else {
        Err(error)
    }
}

/// An `InvalidInputError` with this message, caused by `error`, unless `error` must pass
/// through (see [`passed_through`]).
pub fn refused(py: Python<'_>, error: PyErr, message: impl Into<String>) -> PyErr {
    match passed_through(py, error) {
        Ok(error) => with_cause(py, invalid(py, message), error),
        Err(interrupt) => interrupt,
    }
}

/// `error` with `cause` as its `__cause__` (what Python's `raise error from cause` does).
pub fn with_cause(py: Python<'_>, error: PyErr, cause: PyErr) -> PyErr {
    error.set_cause(py, Some(cause));
    error
}

/// An error converting an argument: an `InvalidInputError` naming it (with the original error
/// as its cause), unless the original must pass through (see [`passed_through`]).
fn conversion_error(value: &Bound<'_, PyAny>, name: &str, expected: &str, error: PyErr) -> PyErr {
    let py = value.py();
    match passed_through(py, error) {
        Err(error) => error,
        Ok(error) => match describe(value) {
            Ok(got) => with_cause(
                py,
                invalid(py, format!("{name}: expected {expected}, got {got}")),
                error,
            ),
            Err(error) => error,
        },
    }
}

fn is_bool(value: &Bound<'_, PyAny>) -> bool {
    value.is_instance_of::<pyo3::types::PyBool>()
        || value
            .get_type()
            .name()
            .is_ok_and(|n| n.to_string().starts_with("bool"))
}

/// A real-number argument: a float, an int or anything with `__float__` or `__index__`
/// (numpy's scalars, 0-d arrays), but not a bool; any other value is an `InvalidInputError`
/// naming the argument (pyo3's own extraction raises a `TypeError` that does not), and an
/// interrupt raised by a hostile `__float__` passes through. Whether the number is in range
/// (finite, positive) the core's validation says.
pub fn real(value: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    if let Ok(float) = value.cast::<PyFloat>() {
        return Ok(float.value());
    }
    let expected = "a real number";
    if is_bool(value) {
        return Err(conversion_error(
            value,
            name,
            expected,
            pyo3::exceptions::PyTypeError::new_err("a bool is not a real number here"),
        ));
    }
    value
        .extract::<f64>()
        .map_err(|error| conversion_error(value, name, expected, error))
}

/// A real-number argument that may be `None` (see [`real`]).
pub fn optional_real(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<f64>> {
    if value.is_none() {
        return Ok(None);
    }
    real(value, name).map(Some)
}

/// A `True`/`False` argument (numpy's bool too); anything else is an `InvalidInputError`
/// naming it.
pub fn boolean(value: &Bound<'_, PyAny>, name: &str) -> PyResult<bool> {
    value
        .extract::<bool>()
        .map_err(|error| conversion_error(value, name, "True or False", error))
}

/// A string argument; anything else is an `InvalidInputError` naming it.
pub fn text(value: &Bound<'_, PyAny>, name: &str) -> PyResult<String> {
    value
        .extract::<String>()
        .map_err(|error| conversion_error(value, name, "a string", error))
}

/// A string argument that may be `None` (not given).
pub fn optional_text(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<String>> {
    if value.is_none() {
        return Ok(None);
    }
    text(value, name).map(Some)
}

/// A sequence of real numbers (see [`real`] for each).
pub fn reals(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let items = value
        .try_iter()
        .map_err(|error| conversion_error(value, name, "a sequence of real numbers", error))?;
    let mut out = Vec::new();
    for (index, item) in items.enumerate() {
        let item = item
            .map_err(|error| conversion_error(value, name, "a sequence of real numbers", error))?;
        out.push(real(&item, &format!("{name}[{index}]"))?);
    }
    Ok(out)
}

/// An argument that must be an instance of the package's class `T`; anything else is an
/// `InvalidInputError` naming it and the class.
pub fn instance<'py, T: pyo3::PyTypeInfo>(
    value: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Bound<'py, T>> {
    match value.cast::<T>() {
        Ok(object) => Ok(object.clone()),
        Err(_) => {
            let class = T::type_object(value.py()).name()?.to_string();
            Err(conversion_error(
                value,
                name,
                &format!("a {class}"),
                pyo3::exceptions::PyTypeError::new_err(format!("not a {class}")),
            ))
        }
    }
}

/// An optional argument of the package's class `T` (`None`: not given), see [`instance`].
pub fn optional_instance<'py, T: pyo3::PyTypeInfo>(
    value: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Option<Bound<'py, T>>> {
    if value.is_none() {
        return Ok(None);
    }
    instance(value, name).map(Some)
}

/// `from_py_with` extractors of the real, boolean, string and class arguments of the
/// bindings, each naming its argument.
macro_rules! named_arguments {
    ($($function:ident: $name:literal => $reader:ident -> $type:ty;)*) => {$(
        pub fn $function<'py>(value: &Bound<'py, PyAny>) -> PyResult<$type> {
            $reader(value, $name)
        }
    )*};
}

named_arguments! {
    length: "length" => real -> f64;
    radius: "radius" => real -> f64;
    spacing: "spacing" => real -> f64;
    exponent: "exponent" => real -> f64;
    angle: "angle" => real -> f64;
    optional_angle: "angle" => optional_real -> Option<f64>;
    angle_tolerance: "angle_tolerance" => real -> f64;
    contact_tolerance: "contact_tolerance" => real -> f64;
    body_radius: "body_radius" => real -> f64;
    min_clearance: "min_clearance" => real -> f64;
    head_error: "head_error" => real -> f64;
    tolerance: "tolerance" => real -> f64;
    fallback: "fallback" => boolean -> bool;
    return_exceptions: "return_exceptions" => boolean -> bool;
    follow: "follow" => text -> String;
    clearance: "clearance" => text -> String;
    status: "status" => text -> String;
    scene_text: "text" => text -> String;
    optional_name: "name" => optional_text -> Option<String>;
    scene: "scene" => instance -> Bound<'py, crate::scene::Scene>;
    chain: "chain" => instance -> Bound<'py, crate::chain::Chain>;
    settings: "settings" => instance -> Bound<'py, crate::settings::LinkStepSettings>;
    optional_settings: "settings" => optional_instance -> Option<Bound<'py, crate::settings::LinkStepSettings>>;
}

/// A whole-number argument in `[0, max]`, or an `InvalidInputError` naming it: pyo3's own
/// extraction raises `OverflowError` (negative, or too large) and `TypeError` (not an integer)
/// without the argument's name. Anything `operator.index` takes is an integer (numpy's
/// integers too), except booleans, which Python counts as integers.
pub fn count(value: &Bound<'_, PyAny>, name: &str, max: u64) -> PyResult<u64> {
    let py = value.py();
    let expected = format!("an integer in [0, {max}]");
    let refuse = |error: PyErr| conversion_error(value, name, &expected, error);
    let not_integer = || pyo3::exceptions::PyTypeError::new_err("not an integer");
    if is_bool(value) {
        return Err(refuse(not_integer()));
    }
    // `operator.index` returns an `int` or raises: no loop on an odd `__index__`.
    let index = match value.cast::<PyInt>() {
        Ok(int) => int.clone().into_any(),
        Err(_) => py
            .import("operator")?
            .call_method1("index", (value,))
            .map_err(refuse)?,
    };
    match index.extract::<u64>() {
        Ok(number) if number <= max => Ok(number),
        Ok(_) => Err(refuse(pyo3::exceptions::PyOverflowError::new_err(
            "out of range",
        ))),
        Err(error) => Err(refuse(error)),
    }
}

/// A short description of a Python value for an error message: its repr, cut short. A repr
/// that raises an interrupt passes it through; one that fails otherwise is described by its
/// type.
fn describe(value: &Bound<'_, PyAny>) -> PyResult<String> {
    let text = match value.repr() {
        Ok(repr) => repr.to_string(),
        Err(error) => {
            passed_through(value.py(), error)?;
            format!("a {} (unprintable)", value.get_type().name()?)
        }
    };
    Ok(if text.chars().count() > 40 {
        format!("{}...", text.chars().take(40).collect::<String>())
    } else {
        text
    })
}

/// `from_py_with` extractors for the integer arguments of the bindings, each naming its
/// argument (see [`integer`]) and taking what its type holds; what the value means (at least
/// 1, ...) the core's validation says.
macro_rules! integer_arguments {
    ($($function:ident: $name:literal, $type:ty;)*) => {$(
        pub fn $function(value: &Bound<'_, PyAny>) -> PyResult<$type> {
            let max = (<$type>::MAX as u128).min(u64::MAX as u128) as u64;
            count(value, $name, max).map(|v| v as $type)
        }
    )*};
}

integer_arguments! {
    max_iterations: "max_iterations", u32;
    max_passes: "max_passes", u32;
    max_substeps: "max_substeps", u32;
    path_steps: "steps", usize;
    passes: "passes", u32;
    iterations: "iterations", u32;
    fallbacks: "fallbacks", u32;
    links_in_contact: "links_in_contact", u32;
    substeps: "substeps", u32;
    threads: "threads", usize;
    resolution: "resolution", u32;
}

/// A dimension argument that may be `None`.
pub fn optional_dim(value: &Bound<'_, PyAny>) -> PyResult<Option<usize>> {
    if value.is_none() {
        return Ok(None);
    }
    count(value, "dim", 3).map(|v| Some(v as usize))
}
