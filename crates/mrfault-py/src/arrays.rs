//! Array conversions between NumPy and Rust.
//!
//! Inputs are copied out of NumPy into a `Vec<f64>` while attached to the interpreter, so
//! that the core can then run detached (`py.detach`) without another Python thread being
//! able to write into memory the core is reading. A contiguous float64 vector costs one
//! `memcpy`; anything else NumPy can turn into a 1-D float64 array (lists, integer or
//! float32 arrays, strided views, big-endian data) goes through one NumPy call first.

use mrfault_core::Error;
use numpy::{PyArray1, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;

use crate::errors::{to_py_err, type_error};

static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static REQUIRE: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// What the `TypeError` for a non-numeric array says the argument must be.
const EXPECTED: &str = "a 1-D array of real numbers (bool, int or float)";

/// The samples of a 1-D array-like `obj` as float64, the argument called `name`.
///
/// Errors: `TypeError` if `obj` is not numeric (strings, complex, dates, objects that do
/// not convert to float); `InputError` if it is numeric but not 1-D.
pub(crate) fn samples(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<f64>> {
    // Fast path: an aligned, contiguous float64 vector, copied with one memcpy.
    if let Ok(array) = obj.cast::<PyArray1<f64>>() {
        if let Ok(view) = array.try_readonly() {
            if let Ok(slice) = view.as_slice() {
                return Ok(slice.to_vec());
            }
        }
    }
    converted(obj, name)
}

/// Every other input: `numpy.asarray(obj)`, a check of its kind and shape, then
/// `numpy.require(.., float64, ["C", "A"])` for a contiguous aligned float64 copy.
fn converted(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<f64>> {
    let py = obj.py();
    if obj.is_none() {
        return Err(type_error(name, EXPECTED, "None"));
    }
    let type_name = || {
        obj.get_type()
            .name()
            .map_or_else(|_| "an object".to_owned(), |n| n.to_string())
    };
    let array = ASARRAY
        .import(py, "numpy", "asarray")?
        .call1((obj,))
        .map_err(|e| with_cause(py, type_error(name, EXPECTED, &type_name()), e))?;
    let array = array
        .cast_into::<PyUntypedArray>()
        .map_err(|_| type_error(name, EXPECTED, &type_name()))?;
    let dtype = array.dtype();
    // bool, signed, unsigned, float, or object (converted element by element below).
    if !matches!(dtype.kind(), b'b' | b'i' | b'u' | b'f' | b'O') {
        return Err(type_error(
            name,
            EXPECTED,
            &format!("an array of dtype {}", dtype.str()?),
        ));
    }
    if array.ndim() != 1 {
        return Err(to_py_err(
            py,
            Error::Input {
                name,
                problem: format!(
                    "must be a 1-D array, got shape {}",
                    shape_repr(array.shape())
                ),
            },
        ));
    }
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", numpy::dtype::<f64>(py))?;
    kwargs.set_item("requirements", ("C", "A"))?;
    let float64 = REQUIRE
        .import(py, "numpy", "require")?
        .call((array,), Some(&kwargs))
        .map_err(|e| with_cause(py, type_error(name, EXPECTED, &type_name()), e))?;
    let float64 = float64
        .cast_into::<PyArray1<f64>>()
        .map_err(|_| type_error(name, EXPECTED, &type_name()))?;
    let view = float64.try_readonly()?;
    Ok(view.as_slice()?.to_vec())
}

/// `error` raised `from cause`.
fn with_cause(py: Python<'_>, error: PyErr, cause: PyErr) -> PyErr {
    error.set_cause(py, Some(cause));
    error
}

/// A shape as Python prints it: `()`, `(3,)`, `(2, 3)`.
fn shape_repr(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", dims.join(", "))
        }
    }
}

/// Either a scalar or a 1-D array of times, for functions vectorised like `numpy.interp`.
pub(crate) enum ScalarOrArray {
    /// A Python or NumPy number, or a 0-d array.
    Scalar(f64),
    /// Anything else, converted with [`samples`].
    Array(Vec<f64>),
}

impl ScalarOrArray {
    /// Classifies `obj`, the argument called `name`.
    pub(crate) fn extract(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Self> {
        // 0-d arrays count as numbers, as they do for `numpy.interp`.
        let is_array = obj.cast::<PyUntypedArray>().is_ok_and(|a| a.ndim() > 0);
        if !is_array {
            if let Ok(value) = obj.extract::<f64>() {
                return Ok(Self::Scalar(value));
            }
        }
        samples(obj, name).map(Self::Array)
    }
}

/// A new NumPy array that takes ownership of `values` (no copy).
pub(crate) fn to_numpy(py: Python<'_>, values: Vec<f64>) -> Py<PyArray1<f64>> {
    PyArray1::from_vec(py, values).unbind()
}

/// A new NumPy array of `values` with its `writeable` flag cleared, for data that a frozen
/// object also holds on the Rust side and that must therefore never change.
pub(crate) fn to_readonly_numpy(py: Python<'_>, values: &[f64]) -> PyResult<Py<PyArray1<f64>>> {
    let array = PyArray1::from_slice(py, values);
    array.getattr("flags")?.setattr("writeable", false)?;
    Ok(array.unbind())
}

/// The rows of a 2-D array-like `obj` (samples x `floors`), row-major as float64, the
/// argument called `name` (a building's `a_floors`, one row per sample).
///
/// Errors: `InputError` if it is not 2-D with `floors` columns; `TypeError` as [`samples`].
pub(crate) fn floor_rows(
    obj: &Bound<'_, PyAny>,
    name: &'static str,
    floors: usize,
) -> PyResult<Vec<f64>> {
    let py = obj.py();
    let array = ASARRAY
        .import(py, "numpy", "asarray")?
        .call1((obj,))
        .map_err(|e| with_cause(py, type_error(name, EXPECTED, "an object"), e))?;
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if shape.len() != 2 || shape[1] != floors {
        return Err(to_py_err(
            py,
            Error::Input {
                name,
                problem: format!(
                    "must be a 2-D array of samples x {floors} floors, got shape {}",
                    shape_repr(&shape)
                ),
            },
        ));
    }
    samples(&array.call_method1("reshape", (-1,))?, name)
}

#[cfg(test)]
mod tests {
    use super::shape_repr;

    #[test]
    fn shapes_print_like_python_tuples() {
        assert_eq!(shape_repr(&[]), "()");
        assert_eq!(shape_repr(&[3]), "(3,)");
        assert_eq!(shape_repr(&[2, 3]), "(2, 3)");
    }
}
