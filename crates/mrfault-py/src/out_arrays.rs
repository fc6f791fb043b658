//! `out=`: the NumPy arrays of an earlier result, written over in place by the next call.
//!
//! An `out` array is written through a mutable borrow of its buffer
//! ([`PyArrayMethods::try_readwrite`]), which NumPy's borrow tracking grants only to an
//! aligned, writeable array that no other Rust code is reading or writing. The call
//! stays attached to the interpreter while it writes, so no other Python thread can touch
//! the arrays meanwhile (without `out=` the core runs detached, on memory of its own).
//!
//! Inputs are copied out of NumPy before anything is written, so an input that shares
//! memory with `out` would still be read correctly; it is refused all the same
//! ([`refuse_aliasing`]), since the caller almost certainly meant something else.

use mrfault_core::Error;
use numpy::{
    Element, PyArray1, PyArrayMethods, PyReadwriteArray1, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

use crate::errors::to_py_err;

static MAY_SHARE_MEMORY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// An `InputError` naming `out`.
pub(crate) fn out_error(py: Python<'_>, problem: String) -> PyErr {
    to_py_err(
        py,
        Error::Input {
            name: "out",
            problem,
        },
    )
}

/// A writable view of the `out` array `array` (the result's column `column`).
///
/// Errors: `InputError` naming `out` if the array is read-only, misaligned, not
/// contiguous, or already borrowed.
pub(crate) fn writable<'py, T: Element>(
    array: &'py Bound<'py, PyArray1<T>>,
    column: &str,
) -> PyResult<PyReadwriteArray1<'py, T>> {
    let py = array.py();
    let view = array.try_readwrite().map_err(|e| {
        out_error(
            py,
            format!("column `{column}` cannot be written in place ({e}); pass a result whose arrays are writeable"),
        )
    })?;
    if view.as_slice().is_err() {
        return Err(out_error(
            py,
            format!("column `{column}` is not a contiguous array"),
        ));
    }
    Ok(view)
}

/// Runs `write` on writable slices of the float columns `columns` (name, array) of an
/// `out` result, in their order: the borrows that `simulate`'s and `detect`'s `out=`
/// both take before the core writes.
///
/// Errors: as [`writable`], for the first column that cannot be written.
pub(crate) fn with_writable<const N: usize, R>(
    py: Python<'_>,
    columns: [(&'static str, &Py<PyArray1<f64>>); N],
    write: impl FnOnce([&mut [f64]; N]) -> PyResult<R>,
) -> PyResult<R> {
    let bound = columns.map(|(name, array)| (name, array.bind(py).clone()));
    let mut views = Vec::with_capacity(N);
    for (name, array) in &bound {
        views.push(writable(array, name)?);
    }
    let mut slices = Vec::with_capacity(N);
    for view in &mut views {
        slices.push(view.as_slice_mut()?);
    }
    match <[&mut [f64]; N]>::try_from(slices) {
        Ok(slices) => write(slices),
        // One slice per column by construction: unreachable, but no panic across FFI.
        Err(_) => Err(out_error(py, "lost a column while borrowing it".into())),
    }
}

/// The bytes `[start, end)` an `out` array spans (its arrays are contiguous), with its
/// column's name and the array, for [`refuse_aliasing`].
pub(crate) struct OutExtent<'py> {
    column: &'static str,
    bytes: (usize, usize),
    array: Bound<'py, PyAny>,
}

impl<'py> OutExtent<'py> {
    /// The extent of the `out` array `array`, its column `column`.
    pub(crate) fn of<T: Element>(column: &'static str, array: &Bound<'py, PyArray1<T>>) -> Self {
        Self {
            column,
            bytes: span(array),
            array: array.clone().into_any(),
        }
    }
}

/// The bytes of a 1-D array's buffer if it is contiguous: from its first element's
/// address over `len` elements (the pointer is only compared, never read).
fn span<T: Element>(array: &Bound<'_, PyArray1<T>>) -> (usize, usize) {
    let start = array.data() as usize;
    (start, start + array.len() * std::mem::size_of::<T>())
}

/// `InputError` naming `out` and the input if `input` (a NumPy array) shares memory with
/// any of `out_arrays`; anything that is not an array is skipped. A contiguous float64
/// input (the usual one) is compared by address range here; any other array through
/// `numpy.may_share_memory`.
pub(crate) fn refuse_aliasing(
    input: Option<&Bound<'_, PyAny>>,
    input_name: &str,
    out_arrays: &[OutExtent<'_>],
) -> PyResult<()> {
    let Some(input) = input else {
        return Ok(());
    };
    if input.cast::<PyUntypedArray>().is_err() {
        return Ok(());
    }
    let py = input.py();
    let contiguous = input
        .cast::<PyArray1<f64>>()
        .ok()
        .filter(|a| a.is_contiguous())
        .map(span);
    let may_share = MAY_SHARE_MEMORY.import(py, "numpy", "may_share_memory")?;
    for out in out_arrays {
        let shares = match contiguous {
            // An empty input spans no byte.
            Some((start, end)) => start < end && start < out.bytes.1 && out.bytes.0 < end,
            None => may_share.call1((input, &out.array))?.is_truthy()?,
        };
        if shares {
            return Err(out_error(
                py,
                format!(
                    "shares memory with the input `{input_name}` (its column `{}`); \
                     pass a copy of the input or another result",
                    out.column
                ),
            ));
        }
    }
    Ok(())
}
