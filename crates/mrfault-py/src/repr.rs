//! Helpers for `__repr__`.

use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyString};

/// `repr(value)` exactly as Python prints a float (`156000.0`, `1e-05`, `inf`), so that a
/// repr made of keyword arguments evaluates back to an equal object.
pub(crate) fn float(py: Python<'_>, value: f64) -> PyResult<String> {
    Ok(PyFloat::new(py, value).repr()?.to_string())
}

/// `name=value, name=value, ...` with Python float reprs.
pub(crate) fn keywords(py: Python<'_>, fields: &[(&str, f64)]) -> PyResult<String> {
    let parts = fields
        .iter()
        .map(|(name, value)| Ok(format!("{name}={}", float(py, *value)?)))
        .collect::<PyResult<Vec<_>>>()?;
    Ok(parts.join(", "))
}

/// `repr(text)` as Python prints a string (`'El Centro'`).
pub(crate) fn string(py: Python<'_>, text: &str) -> PyResult<String> {
    Ok(PyString::new(py, text).repr()?.to_string())
}
