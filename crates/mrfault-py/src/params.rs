//! `IsolatorParams` and `DetectorGains`: immutable value classes over the core's structs.

use mrfault_core::{DetectorGains, IsolatorParams, Param};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyString, PyTuple, PyType};

use crate::errors::{parameter_error, type_error, OrRaise};
use crate::repr;

/// The `#[pymethods]` of a value class of named numbers: the class's own items (`$own`:
/// constructor, getters) and the methods `IsolatorParams` and `DetectorGains` share
/// through [`NamedNumbers`], written once with docstrings that name the class.
macro_rules! named_numbers_class {
    (
        $rust:ident,
        class: $class:literal,
        noun: ($noun:literal, $Noun:literal, $one:literal),
        eqs: $eqs:literal,
        names: $names:literal,
        example: $example:literal,
        flag: $flag:literal,
        { $($own:tt)* }
    ) => {
        #[pymethods]
        impl $rust {
            $($own)*

            #[doc = concat!(
                "A copy with some ", $noun, " changed, e.g. ``", $example, "``\n",
                "(eqs ", $eqs, ").\n",
                "\n",
                "Parameters\n",
                "----------\n",
                "**changes : float\n",
                "    New values, by the constructor's keyword names\n",
                "    (``", $names, "``).\n",
                "\n",
                "Returns\n",
                "-------\n",
                $class, "\n",
                "    A new instance; this one is unchanged (instances are immutable).\n",
                "\n",
                "Raises\n",
                "------\n",
                "TypeError\n",
                "    For a keyword that is not a ", $one, " (naming it) or a value that is not a\n",
                "    number.\n",
                "ParameterError\n",
                "    If a value is out of range, as for the constructor.",
            )]
            #[pyo3(signature = (**changes))]
            fn replace(
                &self,
                py: Python<'_>,
                changes: Option<&Bound<'_, PyDict>>,
            ) -> PyResult<Self> {
                let inner = replaced(py, self.inner, changes)?;
                Ok(Self { inner })
            }

            #[doc = concat!(
                "The ", $noun, " as a dict ``{name: value}``, in the constructor's order; the\n",
                "inverse of :meth:`from_dict`, and ``", $class, "(**x.to_dict()) == x``.\n",
                "\n",
                "Returns\n",
                "-------\n",
                "dict[str, float]\n",
                "    ``", $names, "`` of eqs ", $eqs, ".",
            )]
            // Python's names; a #[pymethods] receiver is `&self` even for a Copy type.
            #[allow(clippy::wrong_self_convention)]
            fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                fields_dict(py, &self.inner.fields())
            }

            #[doc = concat!(
                $Noun, " from a mapping ``{name: value}`` such as :meth:`to_dict` returns or\n",
                "a JSON object holds (eqs ", $eqs, ").\n",
                "\n",
                "Parameters\n",
                "----------\n",
                "d : Mapping[str, float]\n",
                "    Values by the constructor's keyword names. A missing name takes its default\n",
                "    (the paper's value), exactly as with the constructor, unless `strict`.\n",
                "strict : bool, default False\n",
                "    Require every ", $one, " to be present.\n",
                "\n",
                "Returns\n",
                "-------\n",
                $class, "\n",
                "\n",
                "Raises\n",
                "------\n",
                "ParameterError\n",
                "    For a name that is not a ", $one, " (naming it), a missing name when `strict`,\n",
                "    or a value out of range.\n",
                "TypeError\n",
                "    If `d` is not a mapping or a value is not a number.",
            )]
            #[classmethod]
            #[pyo3(signature = (d, *, strict = false))]
            fn from_dict(
                _cls: &Bound<'_, PyType>,
                py: Python<'_>,
                d: &Bound<'_, PyAny>,
                strict: bool,
            ) -> PyResult<Self> {
                let inner = from_mapping(py, d, strict)?;
                Ok(Self { inner })
            }

            #[doc = concat!(
                "Write the ", $noun, " as a JSON object ``{name: value}`` (that of\n",
                ":meth:`to_dict`), for :meth:`from_json` and ``mrfault detect ", $flag, "``\n",
                "(eqs ", $eqs, ").\n",
                "\n",
                "Parameters\n",
                "----------\n",
                "path : str or os.PathLike, optional\n",
                "    File to write (UTF-8, overwritten). If omitted, the JSON text is returned\n",
                "    instead.\n",
                "\n",
                "Returns\n",
                "-------\n",
                "str or None\n",
                "    The JSON text if `path` is omitted, else None.",
            )]
            // Python's names; a #[pymethods] receiver is `&self` even for a Copy type.
            #[allow(clippy::wrong_self_convention)]
            #[pyo3(signature = (path = None))]
            fn to_json(
                &self,
                py: Python<'_>,
                path: Option<&Bound<'_, PyAny>>,
            ) -> PyResult<Option<String>> {
                write_json(py, &self.inner.fields(), path)
            }

            #[doc = concat!(
                $Noun, " from a JSON file holding one object ``{name: value}``, as written by\n",
                ":meth:`to_json` (eqs ", $eqs, "); read with :meth:`from_dict` (missing names\n",
                "take their defaults unless `strict`).\n",
                "\n",
                "Parameters\n",
                "----------\n",
                "path : str or os.PathLike\n",
                "    The file (UTF-8).\n",
                "strict : bool, default False\n",
                "    Require every ", $one, " to be present.\n",
                "\n",
                "Returns\n",
                "-------\n",
                $class, "\n",
                "\n",
                "Raises\n",
                "------\n",
                "OSError\n",
                "    If the file cannot be read.\n",
                "ValueError\n",
                "    If it is not valid JSON (``json.JSONDecodeError``) or not UTF-8\n",
                "    (``UnicodeDecodeError``); the message names the file.\n",
                "TypeError\n",
                "    If `path` is not a str or os.PathLike, or a value is not a number.\n",
                "ParameterError\n",
                "    If it does not hold an object, names an unknown ", $one, " or a value is out of\n",
                "    range; the message names the file.",
            )]
            #[classmethod]
            #[pyo3(signature = (path, *, strict = false))]
            fn from_json(
                _cls: &Bound<'_, PyType>,
                py: Python<'_>,
                path: &Bound<'_, PyAny>,
                strict: bool,
            ) -> PyResult<Self> {
                let inner = from_json_file(py, path, strict)?;
                Ok(Self { inner })
            }

            fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
                keywords_repr(py, &self.inner)
            }

            fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
                hash_values(py, &self.inner)
            }

            /// Keyword arguments for pickle and copy: the constructor is keyword-only.
            fn __getnewargs_ex__<'py>(
                &self,
                py: Python<'py>,
            ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
                Ok((PyTuple::empty(py), fields_dict(py, &self.inner.fields())?))
            }
        }
    };
}

/// Physical parameters of the base-isolated structure, paper eqs (1)-(3).
///
/// ::
///
///     (1)  m x'' + c x' + Phi = f(t),         f = -m a_g
///     (2)  Phi = alpha0 kappa x + (1 - alpha0) D kappa w
///     (3)  w'  = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D
///
/// Parameters
/// ----------
/// m : float, default 156e3
///     Isolated mass [kg], > 0.
/// c : float, default 2e4
///     Viscous damping [N s/m], >= 0.
/// kappa : float, default 6e6
///     Pre-yield stiffness [N/m], > 0.
/// alpha0 : float, default 0.6
///     Post- to pre-yield stiffness ratio [-], in (0, 1).
/// D : float, default 0.6
///     Yield displacement [m], > 0.
/// A : float, default 1.0
///     Bouc-Wen amplitude [-], > 0.
/// beta0 : float, default 0.1
///     Bouc-Wen shape parameter [-]; ``beta0 + lam > 0``.
/// lam : float, default 0.5
///     Bouc-Wen shape parameter lambda [-]; ``beta0 + lam > 0``.
/// n : float, default 3.0
///     Bouc-Wen exponent [-], >= 1.
///
/// Raises
/// ------
/// ParameterError
///     If a value is not finite or outside its range, including the bounded class of the
///     Bouc-Wen model (Ikhouane, Manosa & Rodellar 2007): ``A > 0`` and
///     ``beta0 + lam > 0``.
///
/// See Also
/// --------
/// DetectorGains : the detector's design gains.
///
/// Notes
/// -----
/// The defaults are the paper's nominal values (Section 4). Instances are immutable,
/// compare and hash by value, and pickle.
///
/// Examples
/// --------
/// >>> import mrfault as mf
/// >>> mf.IsolatorParams().kappa
/// 6000000.0
/// >>> mf.IsolatorParams(alpha0=0.5) == mf.IsolatorParams(alpha0=0.5)
/// True
#[pyclass(module = "mrfault._core", name = "IsolatorParams", frozen, eq)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PyIsolatorParams {
    pub(crate) inner: IsolatorParams,
}

named_numbers_class! {
    PyIsolatorParams,
    class: "IsolatorParams",
    noun: ("parameters", "Parameters", "parameter"),
    eqs: "(1)-(3)",
    names: "m, c, kappa, alpha0, D, A, beta0, lam, n",
    example: "p.replace(kappa=6.5e6)",
    flag: "--params",
    {
    // Keyword arguments named as in the paper (`D`, `A`), so more than clippy's seven.
    #[allow(clippy::too_many_arguments, non_snake_case)]
    // The defaults are the core's `Default` (one definition); the text signature spells
    // them out for `help()` and `inspect.signature`, and tests/test_identify.py checks that
    // it shows the values the constructor really uses.
    #[new]
    #[pyo3(
        signature = (
            *,
            m = IsolatorParams::default().m,
            c = IsolatorParams::default().c,
            kappa = IsolatorParams::default().kappa,
            alpha0 = IsolatorParams::default().alpha0,
            D = IsolatorParams::default().d,
            A = IsolatorParams::default().a,
            beta0 = IsolatorParams::default().beta0,
            lam = IsolatorParams::default().lam,
            n = IsolatorParams::default().n,
        ),
        text_signature = "(*, m=156000.0, c=20000.0, kappa=6000000.0, alpha0=0.6, D=0.6, \
                          A=1.0, beta0=0.1, lam=0.5, n=3.0)"
    )]
    fn new(
        py: Python<'_>,
        m: f64,
        c: f64,
        kappa: f64,
        alpha0: f64,
        D: f64,
        A: f64,
        beta0: f64,
        lam: f64,
        n: f64,
    ) -> PyResult<Self> {
        let inner = IsolatorParams {
            m,
            c,
            kappa,
            alpha0,
            d: D,
            a: A,
            beta0,
            lam,
            n,
        };
        inner.validate().or_raise(py)?;
        Ok(Self { inner })
    }

    /// Isolated mass ``m`` [kg].
    #[getter]
    fn m(&self) -> f64 {
        self.inner.m
    }

    /// Viscous damping ``c`` [N s/m].
    #[getter]
    fn c(&self) -> f64 {
        self.inner.c
    }

    /// Pre-yield stiffness ``kappa`` [N/m].
    #[getter]
    fn kappa(&self) -> f64 {
        self.inner.kappa
    }

    /// Post- to pre-yield stiffness ratio ``alpha0`` [-].
    #[getter]
    fn alpha0(&self) -> f64 {
        self.inner.alpha0
    }

    /// Yield displacement ``D`` [m].
    #[getter(D)]
    fn d(&self) -> f64 {
        self.inner.d
    }

    /// Bouc-Wen amplitude ``A`` [-].
    #[getter(A)]
    fn a(&self) -> f64 {
        self.inner.a
    }

    /// Bouc-Wen shape parameter ``beta0`` [-].
    #[getter]
    fn beta0(&self) -> f64 {
        self.inner.beta0
    }

    /// Bouc-Wen shape parameter ``lam`` (lambda) [-].
    #[getter]
    fn lam(&self) -> f64 {
        self.inner.lam
    }

    /// Bouc-Wen exponent ``n`` [-].
    #[getter]
    fn n(&self) -> f64 {
        self.inner.n
    }

    /// ``w0 = (A / (beta0 + lam))**(1/n)``: the bound that ``|w|`` of eq (3) approaches at
    /// large amplitude (1.1856 for the paper's values).
    #[getter]
    fn w0(&self) -> f64 {
        self.inner.w0()
    }

    /// ``w1 = (A / (lam - beta0))**(1/n)`` if ``beta0 < lam``, else None: eq (3) keeps
    /// ``w`` bounded only while ``|w(0)| <= w1`` (1.3572 for the paper's values).
    #[getter]
    fn w1(&self) -> Option<f64> {
        self.inner.w1()
    }
    }
}

/// Design gains of the detector: observer gains ``k1``, ``k2`` (eqs (9)-(10)) and the
/// residual weight ``K`` (eq (16)).
///
/// ::
///
///     (9)   y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m
///     (10)  z'     = -k2 z - y_hat + (k2 c - k2^2 m) v - k2 x + k2 Phi
///     (16)  r      = K (w_hat' - w_h')
///
/// Parameters
/// ----------
/// k1 : float, default 400.0
///     Velocity-error gain [1/s], > 0.
/// k2 : float, default 400.0
///     Disturbance-error gain [1/s], > 0.
/// K : float, default 45.0
///     Residual weight [-], > 0 (the residual is then in 1/s).
///
/// Raises
/// ------
/// ParameterError
///     If a gain is not finite and positive (Theorem 1 needs ``k1, k2 > 0``).
///
/// Notes
/// -----
/// The defaults are the paper's design values. With the fixed-step RK4 of the detector,
/// ``k1 dt`` and ``k2 dt`` must stay well below RK4's stability limit (about 2.8).
/// Instances are immutable, compare and hash by value, and pickle.
///
/// Examples
/// --------
/// >>> import mrfault as mf
/// >>> mf.DetectorGains(K=10.0)
/// DetectorGains(k1=400.0, k2=400.0, K=10.0)
#[pyclass(module = "mrfault._core", name = "DetectorGains", frozen, eq)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PyDetectorGains {
    pub(crate) inner: DetectorGains,
}

named_numbers_class! {
    PyDetectorGains,
    class: "DetectorGains",
    noun: ("gains", "Gains", "gain"),
    eqs: "(9), (10), (16)",
    names: "k1, k2, K",
    example: "g.replace(K=10.0)",
    flag: "--gains",
    {
    // `K` is the paper's name of the residual weight.
    #[allow(non_snake_case)]
    #[new]
    #[pyo3(
        signature = (*, k1 = DetectorGains::default().k1, k2 = DetectorGains::default().k2, K = DetectorGains::default().k_residual),
        text_signature = "(*, k1=400.0, k2=400.0, K=45.0)"
    )]
    fn new(py: Python<'_>, k1: f64, k2: f64, K: f64) -> PyResult<Self> {
        let inner = DetectorGains {
            k1,
            k2,
            k_residual: K,
        };
        inner.validate().or_raise(py)?;
        Ok(Self { inner })
    }

    /// Velocity-error gain ``k1`` [1/s] of eq (9).
    #[getter]
    fn k1(&self) -> f64 {
        self.inner.k1
    }

    /// Disturbance-error gain ``k2`` [1/s] of eq (10).
    #[getter]
    fn k2(&self) -> f64 {
        self.inner.k2
    }

    /// Residual weight ``K`` [-] of eq (16).
    #[getter(K)]
    fn k_residual(&self) -> f64 {
        self.inner.k_residual
    }
    }
}

/// A value class of named numbers as Python sees it: the constructor's keyword names in
/// signature order, and the core's validation. `IsolatorParams` and `DetectorGains` share
/// `replace`, `from_dict`, `from_json`, `repr` and `hash` through it.
pub(crate) trait NamedNumbers: Copy + Default {
    /// The Python class name, for messages and `repr`.
    const CLASS: &'static str;
    /// The keyword names, in signature order.
    const NAMES: &'static [&'static str];
    /// The values by keyword name, in signature order.
    fn fields(&self) -> Vec<(&'static str, f64)>;
    /// Sets the field called `name` (a Python keyword name); false for no such field.
    fn set(&mut self, name: &str, value: f64) -> bool;
    /// The core's range checks, as the typed Python error.
    fn check(&self, py: Python<'_>) -> PyResult<()>;
}

impl NamedNumbers for IsolatorParams {
    const CLASS: &'static str = "IsolatorParams";
    const NAMES: &'static [&'static str] =
        &["m", "c", "kappa", "alpha0", "D", "A", "beta0", "lam", "n"];

    fn fields(&self) -> Vec<(&'static str, f64)> {
        let p = self;
        vec![
            ("m", p.m),
            ("c", p.c),
            ("kappa", p.kappa),
            ("alpha0", p.alpha0),
            ("D", p.d),
            ("A", p.a),
            ("beta0", p.beta0),
            ("lam", p.lam),
            ("n", p.n),
        ]
    }

    fn set(&mut self, name: &str, value: f64) -> bool {
        Param::from_name(name)
            .map(|param| param.set(self, value))
            .is_some()
    }

    fn check(&self, py: Python<'_>) -> PyResult<()> {
        self.validate().or_raise(py)
    }
}

impl NamedNumbers for DetectorGains {
    const CLASS: &'static str = "DetectorGains";
    const NAMES: &'static [&'static str] = &["k1", "k2", "K"];

    fn fields(&self) -> Vec<(&'static str, f64)> {
        vec![("k1", self.k1), ("k2", self.k2), ("K", self.k_residual)]
    }

    fn set(&mut self, name: &str, value: f64) -> bool {
        let slot = match name {
            "k1" => &mut self.k1,
            "k2" => &mut self.k2,
            "K" => &mut self.k_residual,
            _ => return false,
        };
        *slot = value;
        true
    }

    fn check(&self, py: Python<'_>) -> PyResult<()> {
        self.validate().or_raise(py)
    }
}

/// `base` with `changes` applied and checked (`replace`): an unknown keyword is a
/// `TypeError`, as for a function call.
fn replaced<T: NamedNumbers>(
    py: Python<'_>,
    base: T,
    changes: Option<&Bound<'_, PyDict>>,
) -> PyResult<T> {
    let mut inner = base;
    if let Some(changes) = changes {
        apply(changes, |name, value| {
            // The keyword first, as a call would: an unknown one whatever its value.
            if !T::NAMES.contains(&name) {
                return Err(unexpected_keyword(T::CLASS, name, T::NAMES));
            }
            inner.set(name, number(name, value)?);
            Ok(())
        })?;
    }
    inner.check(py)?;
    Ok(inner)
}

/// The values of mapping `d` over the defaults, checked (`from_dict`): an unknown key is a
/// `ParameterError`, and with `strict` every name must be given.
fn from_mapping<T: NamedNumbers>(
    py: Python<'_>,
    d: &Bound<'_, PyAny>,
    strict: bool,
) -> PyResult<T> {
    let mut inner = T::default();
    let mut seen = Vec::new();
    apply(&as_dict(d, "d")?, |name, value| {
        let Some(known) = T::NAMES.iter().find(|n| **n == name) else {
            return Err(unknown_key(py, T::CLASS, name, T::NAMES));
        };
        inner.set(name, number(name, value)?);
        seen.push(*known);
        Ok(())
    })?;
    if strict {
        require_all(py, T::CLASS, T::NAMES, &seen)?;
    }
    inner.check(py)?;
    Ok(inner)
}

/// The values of the JSON object in file `path` (`from_json`), errors naming the file.
fn from_json_file<T: NamedNumbers>(
    py: Python<'_>,
    path: &Bound<'_, PyAny>,
    strict: bool,
) -> PyResult<T> {
    let (label, object) = read_json(py, path)?;
    from_mapping(py, &object, strict).map_err(|e| in_file(py, &label, e))
}

/// `Class(name=value, ...)`, the constructor call that rebuilds `value`.
fn keywords_repr<T: NamedNumbers>(py: Python<'_>, value: &T) -> PyResult<String> {
    Ok(format!(
        "{}({})",
        T::CLASS,
        repr::keywords(py, &value.fields())?
    ))
}

/// The hash of the values' tuple, consistent with equality by value.
fn hash_values<T: NamedNumbers>(py: Python<'_>, value: &T) -> PyResult<isize> {
    PyTuple::new(py, value.fields().into_iter().map(|(_, v)| v))?.hash()
}

/// `{name: value}` of `fields`, in their order.
pub(crate) fn fields_dict<'py>(
    py: Python<'py>,
    fields: &[(&str, f64)],
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, value) in fields {
        dict.set_item(name, value)?;
    }
    Ok(dict)
}

/// Calls `set(name, value)` for every item of `dict`, whose keys must be strings.
pub(crate) fn apply(
    dict: &Bound<'_, PyDict>,
    mut set: impl FnMut(&str, &Bound<'_, PyAny>) -> PyResult<()>,
) -> PyResult<()> {
    for (key, value) in dict.iter() {
        if !key.is_instance_of::<PyString>() {
            return Err(type_error("key", "a str", &type_name(&key)));
        }
        let key: String = key.extract()?;
        set(&key, &value)?;
    }
    Ok(())
}

/// `obj` as a dict: itself, or `dict(obj)` for another mapping.
pub(crate) fn as_dict<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyDict>> {
    if let Ok(dict) = obj.cast::<PyDict>() {
        return Ok(dict.clone());
    }
    let is_mapping = obj
        .py()
        .import("collections.abc")?
        .getattr("Mapping")
        .and_then(|mapping| obj.is_instance(&mapping))?;
    if !is_mapping {
        return Err(type_error(
            name,
            "a mapping of names to numbers",
            &type_name(obj),
        ));
    }
    let dict = PyDict::new(obj.py());
    dict.call_method1("update", (obj,))?;
    Ok(dict)
}

/// The Python type name of `obj`, for messages.
fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "an object".to_owned(), |n| n.to_string())
}

/// `value` as a float (a bool, int or float), or a `TypeError` naming the parameter.
pub(crate) fn number(name: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    value
        .extract::<f64>()
        .map_err(|_| type_error(name, "a real number", &type_name(value)))
}

/// The `TypeError` of `replace` for a keyword that is no field.
fn unexpected_keyword(class: &str, name: &str, names: &[&str]) -> PyErr {
    pyo3::exceptions::PyTypeError::new_err(format!(
        "{class}.replace() got an unexpected keyword argument `{name}`; the fields are {}",
        names.join(", ")
    ))
}

/// The `ParameterError` of `from_dict` for a key that is no field.
pub(crate) fn unknown_key(py: Python<'_>, class: &str, name: &str, names: &[&str]) -> PyErr {
    parameter_error(
        py,
        format!(
            "unknown parameter `{name}` for {class}; the fields are {}",
            names.join(", ")
        ),
    )
}

/// The `ParameterError` of a strict `from_dict` for the first field not in `seen`.
pub(crate) fn require_all(
    py: Python<'_>,
    class: &str,
    names: &[&str],
    seen: &[&str],
) -> PyResult<()> {
    match names.iter().find(|n| !seen.contains(n)) {
        None => Ok(()),
        Some(missing) => Err(parameter_error(
            py,
            format!("parameter `{missing}` of {class} is missing (strict=True)"),
        )),
    }
}

static JSON_DUMPS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static JSON_LOADS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static JSON_DECODE_ERROR: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static PATH: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static FSPATH: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// `pathlib.Path(path)`, or a `TypeError` naming the argument `path` for anything that is
/// not a str or an `os.PathLike` (bytes included: JSON files are named by text).
fn as_path<'py>(py: Python<'py>, path: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let is_text = FSPATH
        .import(py, "os", "fspath")?
        .call1((path,))
        .is_ok_and(|p| p.is_instance_of::<PyString>());
    if !is_text {
        return Err(type_error("path", "a str or os.PathLike", &type_name(path)));
    }
    PATH.import(py, "pathlib", "Path")?.call1((path,))
}

/// `err` with `label` in its message if it is a `json.JSONDecodeError` (same class, line
/// and column) or a `UnicodeDecodeError`; other errors unchanged.
fn decode_error_in_file(py: Python<'_>, label: &str, err: PyErr) -> PyErr {
    let value = err.value(py);
    let relabelled = (|| -> PyResult<Option<PyErr>> {
        let json_error = JSON_DECODE_ERROR.import(py, "json", "JSONDecodeError")?;
        if value.is_instance(json_error)? {
            let msg: String = value.getattr("msg")?.extract()?;
            let new = json_error.call1((
                format!("{label}: not valid JSON: {msg}"),
                value.getattr("doc")?,
                value.getattr("pos")?,
            ))?;
            return Ok(Some(PyErr::from_value(new)));
        }
        if value.is_instance_of::<pyo3::exceptions::PyUnicodeDecodeError>() {
            let reason: String = value.getattr("reason")?.extract()?;
            let new = value.get_type().call1((
                value.getattr("encoding")?,
                value.getattr("object")?,
                value.getattr("start")?,
                value.getattr("end")?,
                format!("{reason} ({label} is not UTF-8 text)"),
            ))?;
            return Ok(Some(PyErr::from_value(new)));
        }
        Ok(None)
    })();
    match relabelled {
        Ok(Some(new)) => {
            new.set_cause(py, Some(err));
            new
        }
        _ => err,
    }
}

/// `fields` as indented JSON: returned if `path` is None, else written there.
fn write_json(
    py: Python<'_>,
    fields: &[(&str, f64)],
    path: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<String>> {
    let kwargs = PyDict::new(py);
    kwargs.set_item("indent", 2)?;
    let text: String = JSON_DUMPS
        .import(py, "json", "dumps")?
        .call((fields_dict(py, fields)?,), Some(&kwargs))?
        .extract()?;
    let Some(path) = path else {
        return Ok(Some(text));
    };
    let file = as_path(py, path)?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("encoding", "utf-8")?;
    file.call_method("write_text", (text + "\n",), Some(&kwargs))?;
    Ok(None)
}

/// The file name of `path` and the object its JSON holds.
fn read_json<'py>(
    py: Python<'py>,
    path: &Bound<'py, PyAny>,
) -> PyResult<(String, Bound<'py, PyAny>)> {
    let file = as_path(py, path)?;
    let label = file.str()?.to_string();
    let kwargs = PyDict::new(py);
    kwargs.set_item("encoding", "utf-8")?;
    let text = file
        .call_method("read_text", (), Some(&kwargs))
        .map_err(|e| decode_error_in_file(py, &label, e))?;
    let object = JSON_LOADS
        .import(py, "json", "loads")?
        .call1((text,))
        .map_err(|e| decode_error_in_file(py, &label, e))?;
    if !object.is_instance_of::<PyDict>() {
        return Err(parameter_error(
            py,
            format!(
                "{label}: must hold a JSON object {{name: value}}, not a {}",
                type_name(&object)
            ),
        ));
    }
    Ok((label, object))
}

/// `err` with the file name in front of its message (same class, and the same `name`,
/// `value`, `bound` attributes of a `ParameterError`).
fn in_file(py: Python<'_>, label: &str, err: PyErr) -> PyErr {
    let value = err.value(py);
    let message = value
        .str()
        .map_or_else(|_| String::new(), |s| s.to_string());
    let class = err.get_type(py);
    let with_label = PyErr::from_type(class, (format!("{label}: {message}"),));
    let new = with_label.value(py);
    for attr in ["name", "value", "bound", "problem"] {
        if let Ok(field) = value.getattr(attr) {
            // Best effort: a class without the attribute simply keeps none.
            let _ = new.setattr(attr, field);
        }
    }
    with_label.set_cause(py, Some(err));
    with_label
}

/// The core parameters of an optional `params=` argument (the paper's when omitted).
pub(crate) fn params_or_default(params: Option<&Bound<'_, PyIsolatorParams>>) -> IsolatorParams {
    params.map_or_else(IsolatorParams::default, |p| p.get().inner)
}

/// The core gains of an optional `gains=` argument (the paper's when omitted).
pub(crate) fn gains_or_default(gains: Option<&Bound<'_, PyDetectorGains>>) -> DetectorGains {
    gains.map_or_else(DetectorGains::default, |g| g.get().inner)
}
