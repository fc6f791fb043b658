//! Exceptions: the core's [`Error`] variants onto the classes of `mrfault._errors`.
//!
//! The classes are written in Python (`python/mrfault/_errors.py`) because each has two
//! bases, e.g. `ParameterError(MrFaultError, ValueError)`, which `create_exception!` cannot
//! express. They are imported once per interpreter and cached; the message is the core's
//! `Display`, which already names the argument and the bound it broke.

use mrfault_core::Error;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

/// The Python module that defines the exception classes.
const ERRORS_MODULE: &str = "mrfault._errors";

/// Names of the classes, re-exported from `mrfault._core`.
pub(crate) const EXCEPTION_NAMES: [&str; 4] = [
    "MrFaultError",
    "ParameterError",
    "InputError",
    "SimulationDiverged",
];

static PARAMETER_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static INPUT_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static SIMULATION_DIVERGED: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// Adds the exception classes to the compiled module, so that `mrfault._core.InputError`
/// is `mrfault.InputError`.
pub(crate) fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let errors = module.py().import(ERRORS_MODULE)?;
    for name in EXCEPTION_NAMES {
        module.add(name, errors.getattr(name)?)?;
    }
    Ok(())
}

/// The exception to raise for a core error (or the import failure, should the classes be
/// unavailable).
pub(crate) fn to_py_err(py: Python<'_>, err: Error) -> PyErr {
    let message = err.to_string();
    let raised = match err {
        Error::Parameter { .. } => PARAMETER_ERROR
            .import(py, ERRORS_MODULE, "ParameterError")
            .map(|class| PyErr::from_type(class.clone(), (message,))),
        Error::Input { .. } => INPUT_ERROR
            .import(py, ERRORS_MODULE, "InputError")
            .map(|class| PyErr::from_type(class.clone(), (message,))),
        Error::Diverged { time, .. } => SIMULATION_DIVERGED
            .import(py, ERRORS_MODULE, "SimulationDiverged")
            .map(|class| PyErr::from_type(class.clone(), (message, time))),
    };
    raised.unwrap_or_else(|import_failure| import_failure)
}

/// A `ParameterError` with a message of the bindings' own (for argument combinations the
/// core never sees, such as a fault given both as a step and as a profile).
pub(crate) fn parameter_error(py: Python<'_>, message: String) -> PyErr {
    PARAMETER_ERROR
        .import(py, ERRORS_MODULE, "ParameterError")
        .map(|class| PyErr::from_type(class.clone(), (message,)))
        .unwrap_or_else(|import_failure| import_failure)
}

/// A `TypeError` for an argument of the wrong kind, naming it.
pub(crate) fn type_error(name: &str, expected: &str, got: &str) -> PyErr {
    PyTypeError::new_err(format!("`{name}` must be {expected}, got {got}"))
}

/// `core_result.or_raise(py)?` turns a core error into its Python exception.
pub(crate) trait OrRaise<T> {
    /// The value, or the Python exception for the core error.
    fn or_raise(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> OrRaise<T> for mrfault_core::Result<T> {
    #[inline]
    fn or_raise(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|err| to_py_err(py, err))
    }
}
