//! `identify` and its result `Identification`, and `predict_force`: commissioning
//! calibration of the isolator model on a healthy record.

use std::ffi::CString;

use mrfault_core::identify::fit::{w_from_force, DEFAULT_PRIOR};
use mrfault_core::{
    identify as core_identify, identify_auto, predict_force as core_predict, Error,
};
use mrfault_core::{Identification, IdentifySettings, Param};
use numpy::PyArray1;
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::{PyAny, PyDict, PyString, PyTuple};

use crate::arrays::{samples, to_numpy};
use crate::errors::{real_arg, to_py_err, type_error, type_name, OrRaise};
use crate::params::{params_or_default, PyIsolatorParams};

/// The result of :func:`identify`: the isolator's parameters fitted to a healthy record,
/// with their uncertainty and the quality of the fit.
///
/// Attributes
/// ----------
/// params : IsolatorParams
///     The identified parameters of eqs (2)-(3) (the fixed ones as given).
/// free : tuple[str, ...]
///     Names of the fitted parameters.
/// stderr : dict[str, float]
///     Standard error of each fitted parameter, from the Gauss-Newton covariance
///     ``sigma^2 (J^T J)^-1`` at the optimum, ``sigma^2`` the residual variance. The force
///     residual is autocorrelated (model error, filtered noise), so these are optimistic:
///     read them as lower bounds. ``inf`` when ``J^T J`` is singular.
/// rms_force_error : float
///     Root mean square of the predicted minus the measured ``Phi`` over the record [N].
/// relative_force_error : float
///     ``rms_force_error / max|Phi|`` [-].
/// iterations : int
///     Levenberg-Marquardt iterations taken (one pass over the record each).
/// converged : bool
///     Whether the fit converged within ``max_iterations``.
/// condition_number : float
///     Condition number of ``J^T J`` in correlation form: large means the free parameters
///     are nearly redundant on this record.
/// excitation : float
///     ``max|w| / w0``: how far the record drove the hysteresis towards its bound.
/// warnings : list[str]
///     Why the fit may not be trustworthy (poor excitation, ill-conditioning, poorly
///     determined parameters, no convergence); empty when it is. Each one was also
///     emitted as a ``UserWarning``.
/// noise_ratio : float
///     ``rms_force_error`` over the sensors' noise floor, estimated from the second
///     differences of ``phi`` and ``x``: about 1 where the model reproduces the force to
///     the noise; above 5 the fit warns that the hysteresis's shape differs from the
///     model's.
/// reliable : bool
///     Whether `warnings` is empty: ``mrfault identify`` refuses an unreliable fit unless
///     told ``--accept-unreliable``.
/// choice : str
///     Why the free parameters are these: with the default ``fixed=None``, the
///     excitation and the subset it allowed (and any fallback to a smaller one); with an
///     explicit `fixed`, ``"fixed by the caller"``.
#[pyclass(module = "mrfault._core", name = "Identification", frozen)]
pub struct PyIdentification {
    /// The identified parameters.
    #[pyo3(get)]
    params: Py<PyIsolatorParams>,
    free: Vec<&'static str>,
    stderr: Vec<f64>,
    /// rms force error [N].
    #[pyo3(get)]
    rms_force_error: f64,
    /// rms force error over max|Phi| [-].
    #[pyo3(get)]
    relative_force_error: f64,
    /// Levenberg-Marquardt iterations.
    #[pyo3(get)]
    iterations: usize,
    /// Whether the fit converged.
    #[pyo3(get)]
    converged: bool,
    /// Condition number of J^T J in correlation form.
    #[pyo3(get)]
    condition_number: f64,
    /// max|w| / w0 over the record.
    #[pyo3(get)]
    excitation: f64,
    /// rms force error over the sensors' noise floor.
    #[pyo3(get)]
    noise_ratio: f64,
    warnings: Vec<String>,
    /// Why these parameters are the free ones.
    #[pyo3(get)]
    choice: String,
}

#[pymethods]
impl PyIdentification {
    /// Names of the fitted parameters.
    #[getter]
    fn free<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, &self.free)
    }

    /// Standard error of each fitted parameter, ``{name: value}``.
    #[getter]
    fn stderr<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (name, value) in self.free.iter().zip(&self.stderr) {
            dict.set_item(name, value)?;
        }
        Ok(dict)
    }

    /// Why the fit may not be trustworthy; empty when it is.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Whether the fit has no warning.
    #[getter]
    fn reliable(&self) -> bool {
        self.warnings.is_empty()
    }

    fn __repr__(&self) -> String {
        format!(
            "Identification(free=({}), relative_force_error={:.3e}, iterations={}, \
             warnings={})",
            self.free.join(", "),
            self.relative_force_error,
            self.iterations,
            self.warnings.len()
        )
    }
}

real_arg!(prior_arg, "prior", optional);
real_arg!(tolerance_arg, "tolerance");
real_arg!(phi0_arg, "phi0", optional);

/// `max_iterations` as a count: a negative int is a `ParameterError` naming it (not
/// PyO3's bare `OverflowError`), one beyond `usize` is as good as unlimited, and anything
/// but an int (a float, a str) a `TypeError` naming it.
fn max_iterations_arg(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    if let Ok(count) = obj.extract::<usize>() {
        return Ok(count);
    }
    let is_int = obj.is_instance_of::<pyo3::types::PyInt>();
    if !is_int {
        return Err(type_error("max_iterations", "an int", &type_name(obj)));
    }
    if obj.lt(0)? {
        let value: f64 = obj.extract().unwrap_or(f64::NEG_INFINITY);
        return Err(to_py_err(
            obj.py(),
            Error::Parameter {
                name: "max_iterations",
                value,
                bound: ">= 1".into(),
            },
        ));
    }
    Ok(usize::MAX)
}

/// Fit the isolator's Bouc-Wen parameters to a healthy record of measured ``x, v, Phi``
/// (commissioning calibration).
///
/// ::
///
///     (2)  Phi = alpha0 kappa x + (1 - alpha0) D kappa w
///     (3)  w'  = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D
///
/// ``w`` follows from eq (3) driven by the measured ``v`` (the cubic spline through its
/// samples, one RK4 step per sample) from ``w(0)`` given by eq (2) inverted at the first
/// sample; the predicted ``Phi`` from eq (2). The free parameters minimise the squared
/// force error (with a weak prior, see `prior`) by Levenberg-Marquardt, with the exact
/// Jacobian from the sensitivities ``dw/dtheta`` integrated alongside ``w``. The GIL is
/// released while fitting.
///
/// Parameters
/// ----------
/// t : array_like
///     Sample times [s]: 1-D, finite, uniform and increasing (at least 16 samples).
/// x, v, phi : array_like
///     Measured displacement [m], velocity [m/s] and restoring force [N] of a *healthy*
///     isolator, 1-D, finite, of the length of `t`.
/// params : IsolatorParams, optional
///     Starting point, and the values of the fixed parameters (the design values); the
///     paper's values if omitted. The same keyword as every other function's.
/// initial : IsolatorParams, optional
///     The former name of `params`, still accepted; give one of the two.
/// fixed : sequence of str, optional
///     By default (None) the record chooses: ``max|w| / w0`` at the design values below
///     0.25 frees ``kappa`` alone (a weak record cannot split the hysteresis); up to 0.9
///     it tries ``kappa, alpha0, beta0, lam``; from 0.9 (the isolator yields) it tries
///     ``n`` free too, from several starting values. The richest subset whose fit has no
///     warning is returned, else ``kappa`` alone; ``.choice`` says which and why.
///     A sequence: the parameters kept at their `params` values, the others fitted
///     (``('m', 'c', 'D', 'A', 'n')`` was the default before). ``m`` and ``c`` must be
///     fixed (they do not enter eqs (2)-(3)). Bouc-Wen is over-parameterised: scaling
///     ``w`` trades ``A``, ``beta0``, ``lam`` and ``(1 - alpha0) kappa``, and ``D`` trades
///     with ``A``, ``beta0``, ``lam`` and ``kappa``, so two of them must be fixed (``D``
///     and ``A`` in every automatic subset). A set that leaves the redundancy free is
///     refused.
/// prior : float or None, default 0.2
///     Relative width (one sigma) of a Gaussian prior centred on `params`, weighted by
///     the residual variance of a plain fit: what the record determines follows the data,
///     what it leaves undetermined (on a weak record, ``alpha0`` against ``beta0 + lam``)
///     stays near the design instead of drifting along a valley of equal force error.
///     Noise-free data make the prior vanish. None: plain least squares.
/// max_iterations : int, default 100
///     Most Levenberg-Marquardt iterations in all (a kappa-only stage, the plain fit and
///     the fit with the prior), >= 1.
/// tolerance : float, default 1e-10
///     Convergence on the step relative to the parameters' magnitudes, in (0, 1).
///
/// Returns
/// -------
/// Identification
///     ``.params`` (an IsolatorParams for :func:`detect` and :class:`Detector`),
///     ``.stderr``, ``.rms_force_error``, ``.relative_force_error``, ``.iterations``,
///     ``.warnings``.
///
/// Raises
/// ------
/// InputError
///     If an array is not 1-D, holds NaN or infinity, differs in length from `t`, is too
///     short, `t` is not uniform, `phi` is zero throughout, or `fixed` names an unknown
///     parameter, frees ``m`` or ``c``, leaves the Bouc-Wen redundancy free or fixes every
///     parameter; or if both `params` and `initial` are given.
/// ParameterError
///     If `params`, `prior`, `max_iterations` or `tolerance` are out of range.
/// SimulationDiverged
///     If eq (3) overflows at the initial parameters.
/// TypeError
///     If an array is not numeric, `fixed` is not a sequence of names, or `prior`,
///     `max_iterations` or `tolerance` is not a number (the message names it).
///
/// Warns
/// -----
/// UserWarning
///     For each entry of ``.warnings``: a record that barely excites the hysteresis
///     (``max|w|`` below a quarter of its bound ``w0``), an ill-conditioned fit, a
///     parameter whose relative standard error exceeds 0.1, or no convergence.
///
/// See Also
/// --------
/// predict_force : the force a parameter set predicts on another record.
///
/// Examples
/// --------
/// >>> import numpy as np, mrfault as mf
/// >>> gm = mf.GroundMotion(3.0 * np.sin(np.linspace(0.0, 40.0, 2001)), dt=0.01)
/// >>> truth = mf.IsolatorParams(kappa=6.5e6)
/// >>> sim = mf.simulate(gm, params=truth)
/// >>> ident = mf.identify(sim.t, sim.x, sim.v, sim.phi)
/// >>> round(ident.params.kappa / truth.kappa, 4)
/// 1.0
#[pyfunction]
#[pyo3(
    signature = (
        t, x, v, phi, *, params=None, initial=None, fixed=None, prior=Some(DEFAULT_PRIOR),
        max_iterations=100, tolerance=1e-10
    ),
    text_signature = "(t, x, v, phi, *, params=None, initial=None, fixed=None, \
                      prior=0.2, max_iterations=100, tolerance=1e-10)"
)]
#[allow(clippy::too_many_arguments)] // the four signals and six keyword options
pub fn identify(
    py: Python<'_>,
    t: &Bound<'_, PyAny>,
    x: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    phi: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyIsolatorParams>>,
    initial: Option<&Bound<'_, PyIsolatorParams>>,
    fixed: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = prior_arg)] prior: Option<f64>,
    #[pyo3(from_py_with = max_iterations_arg)] max_iterations: usize,
    #[pyo3(from_py_with = tolerance_arg)] tolerance: f64,
) -> PyResult<PyIdentification> {
    if params.is_some() && initial.is_some() {
        return Err(to_py_err(
            py,
            Error::Input {
                name: "initial",
                problem: "given together with `params`, whose former name it is: give one".into(),
            },
        ));
    }
    let initial = params_or_default(params.or(initial));
    let fixed = match fixed {
        None => None,
        Some(names) => Some(parse_fixed(py, names)?),
    };
    let settings = IdentifySettings {
        fixed: fixed.clone().unwrap_or_default(),
        max_iterations,
        tolerance,
        w_init: None,
        prior,
    };
    let (t, x, v, phi) = (
        samples(t, "t")?,
        samples(x, "x")?,
        samples(v, "v")?,
        samples(phi, "phi")?,
    );
    let (result, choice): (Identification, String) = py
        .detach(|| match fixed {
            Some(_) => core_identify(&t, &x, &v, &phi, &initial, &settings)
                .map(|fit| (fit, "fixed by the caller".to_owned())),
            None => identify_auto(&t, &x, &v, &phi, &initial, &settings)
                .map(|auto| (auto.fit, auto.choice)),
        })
        .or_raise(py)?;
    for message in &result.warnings {
        let text = CString::new(message.replace('\0', " "))?;
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, 1)?;
    }
    Ok(PyIdentification {
        params: Py::new(
            py,
            PyIsolatorParams {
                inner: result.params,
            },
        )?,
        free: result.free.iter().map(|p| p.name()).collect(),
        stderr: result.stderr,
        rms_force_error: result.rms_force_error,
        relative_force_error: result.relative_force_error,
        iterations: result.iterations,
        converged: result.converged,
        condition_number: result.condition_number,
        excitation: result.excitation,
        noise_ratio: result.noise_ratio,
        warnings: result.warnings,
        choice,
    })
}

/// The parameters named by `fixed`, a sequence of names (not a bare string).
fn parse_fixed(py: Python<'_>, names: &Bound<'_, PyAny>) -> PyResult<Vec<Param>> {
    let expected = "a sequence of parameter names";
    if names.is_instance_of::<PyString>() {
        return Err(type_error(
            "fixed",
            expected,
            "a str (wrap one name in a tuple)",
        ));
    }
    let iter = names.try_iter().map_err(|_| {
        let got = names
            .get_type()
            .name()
            .map_or_else(|_| "an object".to_owned(), |n| n.to_string());
        type_error("fixed", expected, &got)
    })?;
    let mut out = Vec::new();
    for item in iter {
        let item = item?;
        let name: String = item
            .extract()
            .map_err(|_| type_error("fixed", expected, "a non-str item"))?;
        let param = Param::from_name(&name).ok_or_else(|| {
            let known: Vec<&str> = Param::ALL.iter().map(|p| p.name()).collect();
            to_py_err(
                py,
                Error::Input {
                    name: "fixed",
                    problem: format!(
                        "unknown parameter `{name}`; the parameters are {}",
                        known.join(", ")
                    ),
                },
            )
        })?;
        if !out.contains(&param) {
            out.push(param);
        }
    }
    Ok(out)
}

/// The restoring force a parameter set predicts for measured ``x, v`` (eqs (2)-(3)): to
/// check a calibration on a record it was not fitted to.
///
/// ::
///
///     (2)  Phi = alpha0 kappa x + (1 - alpha0) D kappa w
///     (3)  w'  = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D
///
/// ``w`` follows from eq (3) driven by `v` (the cubic spline through its samples, one RK4
/// step per sample). The GIL is released while computing.
///
/// Parameters
/// ----------
/// t : array_like
///     Sample times [s]: 1-D, finite, uniform and increasing (at least 2 samples).
/// x, v : array_like
///     Measured displacement [m] and velocity [m/s], of the length of `t`.
/// params : IsolatorParams, optional
///     The model; the paper's values if omitted.
/// phi0 : float, optional
///     The measured force at the first sample [N]: ``w(0)`` is then eq (2) inverted at
///     ``x[0]``; if omitted, ``w(0) = 0`` (a record that starts at rest).
///
/// Returns
/// -------
/// numpy.ndarray
///     Predicted ``Phi`` [N] at every sample.
///
/// Raises
/// ------
/// InputError
///     If an array is not 1-D, holds NaN or infinity, differs in length from `t`, or `t`
///     is not uniform, or `phi0` and ``x[0]`` give a non-finite ``w(0)`` (eq (2)
///     inverted overflows).
/// ParameterError
///     If `params` are out of range or `phi0` is not finite.
/// SimulationDiverged
///     If ``w`` overflows.
/// TypeError
///     If an array is not numeric or `phi0` is not a number.
#[pyfunction]
#[pyo3(signature = (t, x, v, *, params=None, phi0=None))]
pub fn predict_force(
    py: Python<'_>,
    t: &Bound<'_, PyAny>,
    x: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyIsolatorParams>>,
    #[pyo3(from_py_with = phi0_arg)] phi0: Option<f64>,
) -> PyResult<Py<PyArray1<f64>>> {
    let params = params_or_default(params);
    let (t, x, v) = (samples(t, "t")?, samples(x, "x")?, samples(v, "v")?);
    let force = py
        .detach(|| {
            params.validate()?;
            let w_init = match phi0 {
                None => 0.0,
                Some(phi0) => {
                    if !phi0.is_finite() {
                        return Err(Error::Parameter {
                            name: "phi0",
                            value: phi0,
                            bound: "finite".into(),
                        });
                    }
                    let x0 = x.first().copied().unwrap_or(0.0);
                    let w = w_from_force(&params, x0, phi0);
                    if !w.is_finite() {
                        // Eq (2) inverted overflows (a huge phi0 or x[0]): name the
                        // argument, not the core's internal `w_init`.
                        return Err(Error::Input {
                            name: "phi0",
                            problem: format!(
                                "= {phi0:e} N with x[0] = {x0:e} m gives w(0) = {w} by eq (2) \
                                 inverted, must be finite"
                            ),
                        });
                    }
                    w
                }
            };
            core_predict(&t, &x, &v, &params, w_init)
        })
        .or_raise(py)?;
    Ok(to_numpy(py, force))
}
