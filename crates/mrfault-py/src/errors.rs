//! Exceptions: the core's [`Error`] variants onto the classes of `mrfault._errors`.
//!
//! The classes are written in Python (`python/mrfault/_errors.py`) because each has two
//! bases, e.g. `ParameterError(MrFaultError, ValueError)`, which `create_exception!` cannot
//! express. They are imported once per interpreter and cached; the message is the core's
//! `Display`, which already names the argument and the bound it broke, and the core
//! error's fields become attributes: `ParameterError(message, name, value, bound)`,
//! `InputError(message, name, problem)`, `SimulationDiverged(message, time)`.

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

/// The exception to raise for a core error, its fields as attributes (or the import
/// failure, should the classes be unavailable).
pub(crate) fn to_py_err(py: Python<'_>, err: Error) -> PyErr {
    with_prefix(py, err, "")
}

/// As [`to_py_err`], with `prefix` put before the message (e.g. `"scenario 3: "`).
pub(crate) fn with_prefix(py: Python<'_>, err: Error, prefix: &str) -> PyErr {
    let message = format!("{prefix}{err}");
    let raised = match err {
        Error::Parameter { name, value, bound } => PARAMETER_ERROR
            .import(py, ERRORS_MODULE, "ParameterError")
            .map(|class| PyErr::from_type(class.clone(), (message, name, value, bound))),
        Error::Input { name, problem } => INPUT_ERROR
            .import(py, ERRORS_MODULE, "InputError")
            .map(|class| PyErr::from_type(class.clone(), (message, name, problem))),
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

/// A `ParameterError` with the core's message and fields, but the value written as the
/// caller gives it: for integers beyond f64's exact range (a seed near `2**64`), whose
/// float `value` attribute would print rounded.
pub(crate) fn parameter_error_exact(
    py: Python<'_>,
    name: &'static str,
    written: &str,
    value: f64,
    bound: &str,
) -> PyErr {
    let message = format!("parameter `{name}` = {written} is invalid: must be {bound}");
    PARAMETER_ERROR
        .import(py, ERRORS_MODULE, "ParameterError")
        .map(|class| PyErr::from_type(class.clone(), (message, name, value, bound.to_owned())))
        .unwrap_or_else(|import_failure| import_failure)
}

/// A `TypeError` for an argument of the wrong kind, naming it.
pub(crate) fn type_error(name: &str, expected: &str, got: &str) -> PyErr {
    PyTypeError::new_err(format!("`{name}` must be {expected}, got {got}"))
}

/// What the `TypeError` of a scalar argument says it must be.
const REAL: &str = "a real number (int or float)";

/// The float value of the scalar argument `name`, or a `TypeError` naming it.
///
/// PyO3's own extraction says only "must be real number, not str" and puts the argument's
/// name in a note, which `str(err)` and most logs drop. Everything `float()` of the
/// C API accepts is accepted (bool, int, float, NumPy scalars, `__float__` objects).
pub(crate) fn real(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    obj.extract::<f64>().map_err(|cause| {
        let err = type_error(name, REAL, &type_name(obj));
        err.set_cause(obj.py(), Some(cause));
        err
    })
}

/// As [`real`] for an optional argument: `None` is `None`.
pub(crate) fn optional_real(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<f64>> {
    if obj.is_none() {
        Ok(None)
    } else {
        real(obj, name).map(Some)
    }
}

/// Defines `fn $fn(obj) -> PyResult<f64>` (or `Option<f64>`), the extractor of the scalar
/// argument `$name` for `#[pyo3(from_py_with = $fn)]`, whose `TypeError` names it.
macro_rules! real_arg {
    ($fn:ident, $name:literal) => {
        fn $fn(obj: &pyo3::Bound<'_, pyo3::PyAny>) -> pyo3::PyResult<f64> {
            $crate::errors::real(obj, $name)
        }
    };
    ($fn:ident, $name:literal, optional) => {
        fn $fn(obj: &pyo3::Bound<'_, pyo3::PyAny>) -> pyo3::PyResult<Option<f64>> {
            $crate::errors::optional_real(obj, $name)
        }
    };
}
pub(crate) use real_arg;

/// `type(obj).__name__`, for error messages.
pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "an object".to_owned(), |n| n.to_string())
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
