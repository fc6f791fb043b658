//! `MRDamper`: the semi-active MR damper's voltage-dependent part and current driver.

use mrfault_core::model::mr_damper::{prescribed_motion, HELD_EVERY_BOUND};
use mrfault_core::{check_step, Error, IsolatorParams, MrDamper};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::arrays::{samples, to_numpy};
use crate::errors::{to_py_err, OrRaise};
use crate::params::{params_or_default, PyIsolatorParams};
use crate::repr;

/// The semi-active MR damper of the isolation system: the paper's Bouc-Wen element with
/// the voltage-dependent force coefficients of Spencer, Dyke, Sain & Carlson (1997) and
/// their current driver's lag (docs/mr_damper.md).
///
/// ::
///
///     (D1)  Phi = alpha0 kappa x + (alpha_a + alpha_b u) w + c0_b u v
///     (D4)  u' = -eta (u - V),        V commanded, saturated to [0, v_max]
///
/// with ``alpha_a = (1 - alpha0) D kappa`` and the structure's ``c`` the 0 V values (the
/// paper's passive isolator), ``u`` the effective voltage.
///
/// Parameters
/// ----------
/// params : IsolatorParams, optional
///     The isolator the damper is scaled to (the paper's if omitted): the defaults of
///     `alpha_b` and `c0_b` are Spencer's prototype scaled to it.
/// alpha_b : float, optional
///     Hysteretic force coefficient per volt [N/V], >= 0; default ``alpha_a / v_max``
///     (6.4e5 N/V for the paper's isolator).
/// c0_b : float, optional
///     Viscous coefficient per volt [N s/(m V)], >= 0; default Spencer's ``c0_b``
///     scaled (5.9e5 N s/(m V) for the paper's isolator).
/// eta : float, default 190.0
///     The current driver's rate [1/s], > 0 (Spencer et al. 1997).
/// v_max : float, default 2.25
///     Largest commanded voltage [V], >= 0 (Dyke et al. 1996).
///
/// Raises
/// ------
/// ParameterError
///     If a value is not finite or out of its range.
///
/// Examples
/// --------
/// >>> import mrfault as mf
/// >>> d = mf.MRDamper()
/// >>> d.v_max, d.eta
/// (2.25, 190.0)
/// >>> round(d.alpha_b)
/// 640000
#[pyclass(module = "mrfault._core", name = "MRDamper", frozen, eq)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PyMRDamper {
    pub(crate) inner: MrDamper,
    pub(crate) params: IsolatorParams,
}

#[pymethods]
impl PyMRDamper {
    #[new]
    #[pyo3(signature = (*, params=None, alpha_b=None, c0_b=None, eta=190.0, v_max=2.25))]
    fn new(
        py: Python<'_>,
        params: Option<&Bound<'_, PyIsolatorParams>>,
        alpha_b: Option<f64>,
        c0_b: Option<f64>,
        eta: f64,
        v_max: f64,
    ) -> PyResult<Self> {
        let params = params_or_default(params);
        let mut inner = MrDamper::scaled_to(&params);
        // The default alpha_b follows v_max (alpha_a / v_max), as the scaling says.
        if v_max > 0.0 && v_max.is_finite() {
            inner.alpha_b *= inner.v_max / v_max;
        }
        inner.v_max = v_max;
        inner.eta = eta;
        if let Some(a) = alpha_b {
            inner.alpha_b = a;
        }
        if let Some(c) = c0_b {
            inner.c0_b = c;
        }
        inner.validate().or_raise(py)?;
        Ok(Self { inner, params })
    }

    /// Hysteretic force coefficient per volt ``alpha_b`` [N/V].
    #[getter]
    fn alpha_b(&self) -> f64 {
        self.inner.alpha_b
    }

    /// Viscous coefficient per volt ``c0_b`` [N s/(m V)].
    #[getter]
    fn c0_b(&self) -> f64 {
        self.inner.c0_b
    }

    /// The current driver's rate ``eta`` [1/s].
    #[getter]
    fn eta(&self) -> f64 {
        self.inner.eta
    }

    /// Largest commanded voltage [V].
    #[getter]
    fn v_max(&self) -> f64 {
        self.inner.v_max
    }

    /// The isolator it is part of.
    #[getter]
    fn params(&self) -> PyIsolatorParams {
        PyIsolatorParams { inner: self.params }
    }

    /// The force (D1) under a prescribed motion, e.g. a sinusoidal force-velocity test.
    ///
    /// Parameters
    /// ----------
    /// t : array_like
    ///     Uniform times [s] from 0.
    /// x, v : array_like
    ///     Displacement [m] and velocity [m/s] at `t` (``v`` linear between samples
    ///     drives ``w``, eq 3, from 0).
    /// voltage : array_like
    ///     Commanded voltage at `t` [V] (saturated, held over each interval, through the
    ///     driver's lag from 0 V).
    ///
    /// Returns
    /// -------
    /// tuple of numpy.ndarray
    ///     ``(force, u, w)``: ``Phi`` [N], the effective voltage [V] and ``w`` [-].
    ///
    /// Raises
    /// ------
    /// InputError
    ///     If the arrays differ in length, hold NaN or infinity, or `t` is not uniform.
    #[allow(clippy::type_complexity)]
    fn respond(
        &self,
        py: Python<'_>,
        t: &Bound<'_, PyAny>,
        x: &Bound<'_, PyAny>,
        v: &Bound<'_, PyAny>,
        voltage: &Bound<'_, PyAny>,
    ) -> PyResult<(Py<PyArray1<f64>>, Py<PyArray1<f64>>, Py<PyArray1<f64>>)> {
        let (t, x, v, volts) = (
            samples(t, "t")?,
            samples(x, "x")?,
            samples(v, "v")?,
            samples(voltage, "voltage")?,
        );
        for (name, values) in [("x", &x), ("v", &v), ("voltage", &volts)] {
            if let Some(i) = values.iter().position(|a| !a.is_finite()) {
                return Err(to_py_err(
                    py,
                    Error::Input {
                        name,
                        problem: format!("element {i} = {} is not finite", values[i]),
                    },
                ));
            }
        }
        for (name, len) in [("x", x.len()), ("v", v.len()), ("voltage", volts.len())] {
            if len != t.len() {
                return Err(to_py_err(
                    py,
                    Error::Input {
                        name,
                        problem: format!("has length {len}, must match t ({})", t.len()),
                    },
                ));
            }
        }
        let dt = mrfault_core::uniform_step(&t).or_raise(py)?;
        check_step(&t, dt).or_raise(py)?;
        let (f, u, w) = prescribed_motion(&self.params, &self.inner, dt, &x, &v, &volts);
        Ok((to_numpy(py, f), to_numpy(py, u), to_numpy(py, w)))
    }

    /// The command to log when the controller runs `every` times faster than the
    /// monitor samples.
    ///
    /// Logging every `every`-th command of a faster controller makes the detector rebuild
    /// a wrong effective voltage at each switch, which it reads as a bearing fault (13
    /// false alarms per hour for a 1 kHz controller logged at 200 Hz). This gives, for
    /// each logged interval, the single command that, held over it, takes the driver
    /// (D4) where the controller's own commands take it: ``(u[k+1] - d u[k]) / (1 - d)``
    /// with ``d = exp(-eta every dt)``, a weighted mean of the commands inside. Pass it as
    /// ``u=`` to :func:`detect` or :class:`Monitor` with the samples logged at
    /// ``every * dt``.
    ///
    /// Parameters
    /// ----------
    /// voltage : array_like
    ///     The controller's commanded voltages [V], one per `dt` (saturated to
    ///     ``[0, v_max]``, as the driver does).
    /// every : int
    ///     Controller steps per logged sample, >= 1.
    /// dt : float, default 1e-3
    ///     The controller's step [s], > 0.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     One command per logged sample (``ceil(len(voltage) / every)``); a last,
    ///     incomplete interval repeats the one before.
    ///
    /// Raises
    /// ------
    /// ParameterError
    ///     If `every` < 1 or `dt` is not finite and > 0.
    /// InputError
    ///     If `voltage` is empty or holds NaN or infinity.
    #[pyo3(signature = (voltage, every, dt=1e-3))]
    fn held_command(
        &self,
        py: Python<'_>,
        voltage: &Bound<'_, PyAny>,
        every: i64,
        dt: f64,
    ) -> PyResult<Py<PyArray1<f64>>> {
        // A negative count cannot become a usize: refused here with its own value.
        let Ok(every) = usize::try_from(every) else {
            return Err(to_py_err(
                py,
                Error::Parameter {
                    name: "every",
                    value: every as f64,
                    bound: HELD_EVERY_BOUND.into(),
                },
            ));
        };
        let volts = samples(voltage, "voltage")?;
        let mut held = Vec::new();
        self.inner
            .held_commands(&volts, dt, every, &mut held)
            .or_raise(py)?;
        Ok(to_numpy(py, held))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "MRDamper({})",
            repr::keywords(
                py,
                &[
                    ("alpha_b", self.inner.alpha_b),
                    ("c0_b", self.inner.c0_b),
                    ("eta", self.inner.eta),
                    ("v_max", self.inner.v_max),
                ]
            )?
        ))
    }
}
