//! `IsolatorParams` and `DetectorGains`: immutable value classes over the core's structs.

use mrfault_core::{DetectorGains, IsolatorParams};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::OrRaise;
use crate::repr;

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

#[pymethods]
impl PyIsolatorParams {
    // Keyword arguments named as in the paper (`D`, `A`), so more than clippy's seven.
    #[allow(clippy::too_many_arguments, non_snake_case)]
    #[new]
    #[pyo3(signature = (
        *, m=156e3, c=2e4, kappa=6e6, alpha0=0.6, D=0.6, A=1.0, beta0=0.1, lam=0.5, n=3.0
    ))]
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

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let fields = self.fields();
        Ok(format!("IsolatorParams({})", repr::keywords(py, &fields)?))
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        let values = self.fields().map(|(_, value)| value);
        PyTuple::new(py, values)?.hash()
    }

    /// Keyword arguments for pickle and copy: the constructor is keyword-only.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        let kwargs = PyDict::new(py);
        for (name, value) in self.fields() {
            kwargs.set_item(name, value)?;
        }
        Ok((PyTuple::empty(py), kwargs))
    }
}

impl PyIsolatorParams {
    /// The constructor's keyword arguments and their values, in signature order.
    fn fields(&self) -> [(&'static str, f64); 9] {
        let p = &self.inner;
        [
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

#[pymethods]
impl PyDetectorGains {
    // `K` is the paper's name of the residual weight.
    #[allow(non_snake_case)]
    #[new]
    #[pyo3(signature = (*, k1=400.0, k2=400.0, K=45.0))]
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

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let g = &self.inner;
        let fields = [("k1", g.k1), ("k2", g.k2), ("K", g.k_residual)];
        Ok(format!("DetectorGains({})", repr::keywords(py, &fields)?))
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        let g = &self.inner;
        PyTuple::new(py, [g.k1, g.k2, g.k_residual])?.hash()
    }

    /// Keyword arguments for pickle and copy: the constructor is keyword-only.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        let g = &self.inner;
        let kwargs = PyDict::new(py);
        kwargs.set_item("k1", g.k1)?;
        kwargs.set_item("k2", g.k2)?;
        kwargs.set_item("K", g.k_residual)?;
        Ok((PyTuple::empty(py), kwargs))
    }
}

/// The core parameters of an optional `params=` argument (the paper's when omitted).
pub(crate) fn params_or_default(params: Option<&Bound<'_, PyIsolatorParams>>) -> IsolatorParams {
    params.map_or_else(IsolatorParams::default, |p| p.get().inner)
}

/// The core gains of an optional `gains=` argument (the paper's when omitted).
pub(crate) fn gains_or_default(gains: Option<&Bound<'_, PyDetectorGains>>) -> DetectorGains {
    gains.map_or_else(DetectorGains::default, |g| g.get().inner)
}
