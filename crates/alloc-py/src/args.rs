//! The argument layer: every argument of every public callable is read here, so a value of
//! the wrong kind is always an `InvalidParameterError` (parameters) or `InvalidInputError`
//! (commands) naming the argument and what was given. Domains (finite, positive, ordered)
//! are the core crates' to check.

use numpy::ndarray::Dimension;
use numpy::{
    Element, PyArray, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods,
    PyReadonlyArray2, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{
    PyBool, PyByteArray, PyBytes, PyFloat, PyInt, PyList, PyMemoryView, PyString, PyStringMethods,
    PyTuple,
};

use crate::errors::{Error, Result};

/// At most this many characters of a value's `repr` go into a message.
const REPR_CHARS: usize = 60;

/// `type(ob).__name__` and a shortened `repr(ob)`, for messages.
pub(crate) fn describe(ob: &Bound<'_, PyAny>) -> String {
    let kind = ob
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    let repr = ob.repr().map(|r| r.to_string()).unwrap_or_default();
    let short: String = repr.chars().take(REPR_CHARS).collect();
    let dots = if repr.chars().count() > REPR_CHARS {
        "..."
    } else {
        ""
    };
    format!("{kind} {short}{dots}")
}

fn numpy_attr<'py>(
    cell: &'static PyOnceLock<Py<PyAny>>,
    py: Python<'py>,
    name: &str,
) -> Result<&'py Bound<'py, PyAny>> {
    Ok(cell.import(py, "numpy", name)?)
}

static NP_ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static NP_REQUIRE: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static NP_INTEGER: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static NP_FLOATING: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static NP_BOOL: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static NP_TIMEDELTA: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

fn is_numpy(
    ob: &Bound<'_, PyAny>,
    cell: &'static PyOnceLock<Py<PyAny>>,
    name: &str,
) -> Result<bool> {
    let class = numpy_attr(cell, ob.py(), name)?;
    Ok(ob.is_instance(class)?)
}

/// A NumPy integer scalar; `timedelta64` derives from `signedinteger` but is a duration.
fn is_numpy_integer(ob: &Bound<'_, PyAny>) -> Result<bool> {
    Ok(is_numpy(ob, &NP_INTEGER, "integer")? && !is_numpy(ob, &NP_TIMEDELTA, "timedelta64")?)
}

fn is_bool(ob: &Bound<'_, PyAny>) -> Result<bool> {
    Ok(ob.is_instance_of::<PyBool>() || is_numpy(ob, &NP_BOOL, "bool_")?)
}

/// A real-valued parameter: a Python `int` or `float`, or a NumPy integer or floating scalar.
/// `bool`, strings, complex numbers, arrays and everything else are refused.
pub(crate) fn real(ob: &Bound<'_, PyAny>, name: &str) -> Result<f64> {
    let number = ob.is_instance_of::<PyFloat>()
        || (ob.is_instance_of::<PyInt>() && !ob.is_instance_of::<PyBool>())
        || is_numpy(ob, &NP_FLOATING, "floating")?
        || is_numpy_integer(ob)?;
    if !number {
        return Err(Error::parameter(format!(
            "{name} must be a real number, got {}",
            describe(ob)
        )));
    }
    ob.extract::<f64>().map_err(|_| {
        Error::parameter(format!(
            "{name} must be a real number within float range, got {}",
            describe(ob)
        ))
    })
}

/// An optional real parameter: `None` gives `default`.
pub(crate) fn real_or(ob: Option<&Bound<'_, PyAny>>, name: &str, default: f64) -> Result<f64> {
    match ob {
        Some(ob) if !ob.is_none() => real(ob, name),
        _ => Ok(default),
    }
}

/// An integer parameter in `[min, max]`: a Python `int` or a NumPy integer (not `bool`, not
/// a float with an integral value).
pub(crate) fn integer(ob: &Bound<'_, PyAny>, name: &str, min: i64, max: i64) -> Result<i64> {
    let integral =
        (ob.is_instance_of::<PyInt>() && !ob.is_instance_of::<PyBool>()) || is_numpy_integer(ob)?;
    if !integral {
        return Err(Error::parameter(format!(
            "{name} must be an integer, got {}",
            describe(ob)
        )));
    }
    match ob.extract::<i64>() {
        Ok(v) if (min..=max).contains(&v) => Ok(v),
        _ => Err(Error::parameter(format!(
            "{name} must be an integer in [{min}, {max}], got {}",
            describe(ob)
        ))),
    }
}

/// A `bool` parameter (Python or NumPy); integers are refused.
pub(crate) fn flag(ob: &Bound<'_, PyAny>, name: &str) -> Result<bool> {
    if is_bool(ob)? {
        Ok(ob.is_truthy()?)
    } else {
        Err(Error::parameter(format!(
            "{name} must be True or False, got {}",
            describe(ob)
        )))
    }
}

/// One of `options`, as a `str`.
pub(crate) fn choice(
    ob: &Bound<'_, PyAny>,
    name: &str,
    options: &[&'static str],
) -> Result<&'static str> {
    let given = ob.cast::<PyString>().ok().and_then(|s| s.to_cow().ok());
    given
        .and_then(|g| options.iter().copied().find(|o| *o == g.as_ref()))
        .ok_or_else(|| {
            let listed: Vec<String> = options.iter().map(|o| format!("{o:?}")).collect();
            Error::parameter(format!(
                "{name} must be one of {}, got {}",
                listed.join(", "),
                describe(ob)
            ))
        })
}

/// `ob` as a C-contiguous, aligned float64 NumPy array, if it holds real numbers (a NumPy array of
/// kind bool, signed or unsigned integer or float, or anything `numpy.asarray` turns into one).
/// Complex numbers, strings, bytes, dates and objects are refused: `Err` holds the reason.
fn real_array<'py>(ob: &Bound<'py, PyAny>) -> std::result::Result<Bound<'py, PyAny>, String> {
    let py = ob.py();
    let np_err = |e: PyErr| e.to_string();
    // NumPy reads a bytes-like row as its byte values; deeper down it gives a text dtype.
    let rows_of_bytes = || {
        ob.cast::<PyList>()
            .map(|l| l.iter().any(|x| is_text_or_bytes(&x)))
            .or_else(|_| {
                ob.cast::<PyTuple>()
                    .map(|t| t.iter().any(|x| is_text_or_bytes(&x)))
            })
            .unwrap_or(false)
    };
    if is_text_or_bytes(ob) || rows_of_bytes() {
        return Err("text and raw bytes are not numbers".into());
    }
    let array = match ob.cast::<PyUntypedArray>() {
        Ok(a) => a.clone().into_any(),
        Err(_) => numpy_attr(&NP_ASARRAY, py, "asarray")
            .map_err(|e| PyErr::from(e).to_string())?
            .call1((ob,))
            .map_err(|e| format!("it cannot be read as an array ({})", np_err(e)))?,
    };
    let untyped = array
        .cast::<PyUntypedArray>()
        .map_err(|_| "it is not an array".to_string())?;
    let dtype = untyped.dtype();
    if !matches!(dtype.kind(), b'b' | b'i' | b'u' | b'f') {
        let shown = dtype.str().map(|s| s.to_string()).unwrap_or_default();
        return Err(format!("it must hold real numbers, got dtype {shown}"));
    }
    let shape = format!("{:?}", untyped.shape());
    // C order and aligned (`ascontiguousarray` keeps a misaligned buffer as it is).
    numpy_attr(&NP_REQUIRE, py, "require")
        .map_err(|e| PyErr::from(e).to_string())?
        .call1((array, "float64", "CA"))
        .map_err(|e| {
            format!(
                "its values of shape {shape} cannot be read as float64 ({})",
                np_err(e)
            )
        })
}

/// `str`, `bytes`, `bytearray`, or a `memoryview` of raw bytes: NumPy would read their
/// characters or bytes as numbers.
fn is_text_or_bytes(ob: &Bound<'_, PyAny>) -> bool {
    if ob.is_instance_of::<PyString>()
        || ob.is_instance_of::<PyBytes>()
        || ob.is_instance_of::<PyByteArray>()
    {
        return true;
    }
    ob.cast::<PyMemoryView>().is_ok_and(|view| {
        view.getattr("format")
            .and_then(|f| f.extract::<String>())
            .is_ok_and(|f| matches!(f.as_str(), "B" | "b" | "c"))
    })
}

fn shape_text(ob: &Bound<'_, PyAny>) -> String {
    match ob.cast::<PyUntypedArray>() {
        Ok(a) => shape_tuple(a.shape()),
        Err(_) => "?".into(),
    }
}

/// `(4,)`, `(3, 2)`: a shape as Python prints it.
pub(crate) fn shape_tuple(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// A list or tuple of exactly `N` Python floats, ints or bools: read without NumPy.
fn plain_sequence<const N: usize>(ob: &Bound<'_, PyAny>) -> Option<[f64; N]> {
    let items: Vec<Bound<'_, PyAny>> = if let Ok(list) = ob.cast::<PyList>() {
        list.iter().collect()
    } else if let Ok(tuple) = ob.cast::<PyTuple>() {
        tuple.iter().collect()
    } else {
        return None;
    };
    if items.len() != N {
        return None;
    }
    let mut values = [0.0; N];
    for (slot, x) in values.iter_mut().zip(&items) {
        if !(x.is_instance_of::<PyFloat>() || x.is_instance_of::<PyInt>()) {
            return None;
        }
        *slot = x.extract().ok()?;
    }
    Some(values)
}

/// Real values of shape `(N,)` from a sequence or array; `Err` holds the reason.
fn fixed_vector<const N: usize>(ob: &Bound<'_, PyAny>) -> std::result::Result<[f64; N], String> {
    if let Some(values) = plain_sequence::<N>(ob) {
        return Ok(values);
    }
    if let Ok(array) = ob.cast::<PyArray1<f64>>() {
        if let Ok(read) = array.try_readonly() {
            if let Some(values) = read
                .as_slice()
                .ok()
                .and_then(|s| <[f64; N]>::try_from(s).ok())
            {
                return Ok(values);
            }
        }
    }
    let array = real_array(ob)?;
    let values = array
        .cast::<PyArray1<f64>>()
        .ok()
        .and_then(|a| a.to_vec().ok())
        .and_then(|v| <[f64; N]>::try_from(v).ok());
    values.ok_or_else(|| {
        format!(
            "it must have shape ({N},), got shape {}",
            shape_text(&array)
        )
    })
}

/// One command of `N` real components (`layout` names them), from a 1-D array or any
/// sequence of numbers.
pub(crate) fn command<const N: usize>(ob: &Bound<'_, PyAny>, layout: &str) -> Result<[f64; N]> {
    fixed_vector::<N>(ob).map_err(|why| {
        Error::input(format!(
            "command must be {N} real numbers {layout}: {why} (given {})",
            describe(ob)
        ))
    })
}

/// A parameter vector of `N` real numbers.
pub(crate) fn vector<const N: usize>(ob: &Bound<'_, PyAny>, name: &str) -> Result<[f64; N]> {
    fixed_vector::<N>(ob).map_err(|why| {
        Error::parameter(format!(
            "{name} must be {N} real numbers: {why} (given {})",
            describe(ob)
        ))
    })
}

/// A parameter vector of any length; the core checks the length against the vehicle.
pub(crate) fn real_vector(ob: &Bound<'_, PyAny>, name: &str) -> Result<Vec<f64>> {
    let why = match real_array(ob) {
        Ok(array) => match array.cast::<PyArray1<f64>>() {
            Ok(a) => return Ok(a.to_vec().map_err(PyErr::from)?),
            Err(_) => format!(
                "it must be one-dimensional, got shape {}",
                shape_text(&array)
            ),
        },
        Err(why) => why,
    };
    Err(Error::parameter(format!(
        "{name} must be a sequence of real numbers: {why} (given {})",
        describe(ob)
    )))
}

/// A parameter matrix of `R × C` real numbers, row-major.
pub(crate) fn matrix<const R: usize, const C: usize>(
    ob: &Bound<'_, PyAny>,
    name: &str,
) -> Result<[[f64; C]; R]> {
    let fail = |why: String| {
        Error::parameter(format!(
            "{name} must be a {R}x{C} matrix of real numbers: {why} (given {})",
            describe(ob)
        ))
    };
    let array = real_array(ob).map_err(fail)?;
    let rows = array
        .cast::<PyArray2<f64>>()
        .ok()
        .filter(|a| a.shape() == [R, C])
        .and_then(|a| a.to_vec().ok())
        .ok_or_else(|| fail(format!("got shape {}", shape_text(&array))))?;
    let mut out = [[0.0; C]; R];
    for (slot, value) in out.as_flattened_mut().iter_mut().zip(rows) {
        *slot = value;
    }
    Ok(out)
}

/// A batch of commands of shape `(k, N)` as a C-contiguous float64 array, read-locked for
/// the call (another call writing into it makes this an error, never a panic).
pub(crate) fn commands<'py, const N: usize>(
    ob: &Bound<'py, PyAny>,
    layout: &str,
) -> Result<PyReadonlyArray2<'py, f64>> {
    let fail = |why: String| {
        Error::input(format!(
            "commands must be real numbers of shape (k, {N}), one row {layout} each: {why} \
             (given {})",
            describe(ob)
        ))
    };
    let array = match ob.cast::<PyArray2<f64>>() {
        Ok(a) if a.is_c_contiguous() && a.is_aligned() => a.clone().into_any(),
        _ => real_array(ob).map_err(fail)?,
    };
    match array.cast::<PyArray2<f64>>() {
        Ok(a) if a.shape().get(1) == Some(&N) => a
            .try_readonly()
            .map_err(|_| fail("they are being written by another call".into())),
        _ => Err(fail(format!("got shape {}", shape_text(&array)))),
    }
}

/// A typed array of a result given back as `out=`, checked again because Python may have
/// re-typed, resized, re-strided or locked it since: exactly `dtype`, `shape`, C-contiguous,
/// aligned and writeable.
pub(crate) fn out_array<'py, T: Element>(
    ob: &Bound<'py, PyAny>,
    field: &str,
    dtype: &str,
    shape: &[usize],
) -> Result<Bound<'py, numpy::PyArrayDyn<T>>> {
    let fail = |got: String| {
        Error::input(format!(
            "out.{field} must be a C-contiguous, aligned, writeable {dtype} array of shape {}: {got}",
            shape_tuple(shape)
        ))
    };
    let array = ob
        .cast::<PyArrayDyn<T>>()
        .map_err(|_| fail(format!("got {}", array_summary(ob))))?;
    if array.shape() != shape {
        return Err(fail(format!("got shape {}", shape_tuple(array.shape()))));
    }
    if !array.is_c_contiguous() || !array.is_aligned() {
        return Err(fail("it is not C-contiguous and aligned".into()));
    }
    let writeable = ob.getattr("flags")?.getattr("writeable")?.is_truthy()?;
    if !writeable {
        return Err(fail("it is read-only".into()));
    }
    Ok(array.clone())
}

fn array_summary(ob: &Bound<'_, PyAny>) -> String {
    match ob.cast::<PyUntypedArray>() {
        Ok(a) => {
            let dtype = a.dtype().str().map(|s| s.to_string()).unwrap_or_default();
            format!("dtype {dtype}, shape {}", shape_tuple(a.shape()))
        }
        Err(_) => describe(ob),
    }
}

/// The bytes `[start, end)` an array's data occupies (it is C-contiguous).
pub(crate) fn byte_range<T: Element, D: Dimension>(
    array: &Bound<'_, PyArray<T, D>>,
) -> (usize, usize) {
    let start = array.data() as usize;
    (start, start + array.len() * std::mem::size_of::<T>())
}

/// Whether any two of `ranges` overlap (empty ranges overlap nothing).
pub(crate) fn any_overlap(ranges: &[(usize, usize)]) -> bool {
    ranges.iter().enumerate().any(|(i, a)| {
        ranges
            .iter()
            .skip(i + 1)
            .any(|b| a.0 < a.1 && b.0 < b.1 && a.0 < b.1 && b.0 < a.1)
    })
}

/// An instance of the pyclass `T` (`what` names it for the message).
pub(crate) fn instance<'py, T: pyo3::PyClass + pyo3::PyTypeCheck>(
    ob: &Bound<'py, PyAny>,
    name: &str,
    what: &str,
) -> Result<Bound<'py, T>> {
    ob.cast::<T>()
        .cloned()
        .map_err(|_| Error::parameter(format!("{name} must be {what}, got {}", describe(ob))))
}

/// `numpy.asarray(values, dtype)`, with NumPy's function looked up once.
pub(crate) fn asarray<'py>(
    values: impl IntoPyObject<'py>,
    dtype: &str,
    py: Python<'py>,
) -> Result<Bound<'py, PyAny>> {
    Ok(numpy_attr(&NP_ASARRAY, py, "asarray")?.call1((values, dtype))?)
}

/// Real values of any shape, as `(shape, values in C order)`; `Err` names `name` (a
/// parameter).
pub(crate) fn real_values(ob: &Bound<'_, PyAny>, name: &str) -> Result<(Vec<usize>, Vec<f64>)> {
    let fail = |why: String| {
        Error::parameter(format!(
            "{name} must be real numbers: {why} (given {})",
            describe(ob)
        ))
    };
    let array = real_array(ob).map_err(fail)?;
    let typed = array
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| fail("it is not an array".into()))?;
    let shape = typed.shape().to_vec();
    let values = typed.to_vec().map_err(PyErr::from)?;
    Ok((shape, values))
}

/// A per-rotor parameter: a real scalar (the same for every rotor) or shape `(n,)`; with
/// `rows`, also shape `(rows, n)` (one row per command). Values in C order.
pub(crate) fn per_rotor(
    ob: &Bound<'_, PyAny>,
    name: &str,
    n: usize,
    rows: Option<usize>,
) -> Result<Vec<f64>> {
    let (shape, values) = real_values(ob, name)?;
    match (shape.as_slice(), rows) {
        ([], _) => Ok(vec![values.first().copied().unwrap_or(f64::NAN); n]),
        ([len], _) if *len == n => Ok(values),
        ([k, len], Some(r)) if *k == r && *len == n => Ok(values),
        _ => {
            let allowed = match rows {
                Some(r) => format!("a scalar, shape ({n},) or ({r}, {n})"),
                None => format!("a scalar or shape ({n},)"),
            };
            Err(Error::parameter(format!(
                "{name} must be {allowed}, got shape {}",
                shape_tuple(&shape)
            )))
        }
    }
}
