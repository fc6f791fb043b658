//! `Fault`: a stiffness or damping fault with its time profile `dA(t)`, eqs (7)-(8).

use mrfault_core::{Error, Fault, FaultKind, Profile};
use pyo3::prelude::*;
use pyo3::types::{PyAny, PyTuple};

use crate::arrays::{samples, to_numpy, ScalarOrArray};
use crate::errors::{parameter_error, real_arg, to_py_err, type_error, type_name, OrRaise};
use crate::repr;

real_arg!(delta_a_arg, "delta_a", optional);
real_arg!(start_arg, "start", optional);
real_arg!(end_arg, "end", optional);
real_arg!(level_arg, "level");

/// A fault of the MR damper: a time profile ``dA(t)`` entering the Bouc-Wen rate, eq (3),
/// as ``w' = ... + Delta(t)`` with
///
/// ::
///
///     (7)  stiffness fault   Delta = dA(t) v  / D     (A -> A + dA, e.g. fluid leakage)
///     (8)  damping fault     Delta = dA(t) v' / D     (adds (1 - alpha0) kappa dA v to Phi)
///
/// Build one with :meth:`Fault.stiffness` or :meth:`Fault.damping`, either as a step
/// (``delta_a``, ``start``, ``end``) or as a piecewise-linear ``profile=(t, delta_a)``.
///
/// Attributes
/// ----------
/// kind : str
///     ``"stiffness"`` or ``"damping"``.
///
/// Notes
/// -----
/// Instances are immutable, compare by value, and pickle.
///
/// Examples
/// --------
/// >>> import mrfault as mf
/// >>> fault = mf.Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0)
/// >>> fault.delta_a_at(15.0), fault.delta_a_at(20.0)
/// (-0.2, 0.0)
#[pyclass(module = "mrfault._core", name = "Fault", frozen, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct PyFault {
    pub(crate) inner: Fault,
}

#[pymethods]
impl PyFault {
    /// A stiffness fault, eq (7): ``Delta = dA(t) v / D``, i.e. ``A -> A + dA(t)``.
    ///
    /// Give either the step ``delta_a, start[, end]`` or ``profile=(t, delta_a)``.
    ///
    /// Parameters
    /// ----------
    /// delta_a : float, optional
    ///     Step size ``dA`` [-]; ``A + delta_a`` must stay > 0 for :func:`simulate`.
    /// start : float, optional
    ///     Onset [s] of the step; required with `delta_a`.
    /// end : float, optional
    ///     End [s] of the step, exclusive, > `start`. Omitted or None: the fault
    ///     persists to the end of the record (``end = inf``).
    /// profile : tuple of (array_like, array_like), optional
    ///     Knot times ``t`` [s] (finite, strictly increasing) and the fault size
    ///     ``delta_a`` [-] at them; ``dA`` is interpolated linearly and held constant
    ///     beyond both ends, as ``numpy.interp`` does.
    ///
    /// Returns
    /// -------
    /// Fault
    ///
    /// Raises
    /// ------
    /// ParameterError
    ///     If both or neither of the step and the profile are given, `start` is missing,
    ///     a value is not finite, or ``end <= start``.
    /// InputError
    ///     If the profile's arrays are empty, differ in length, hold NaN or infinity, or
    ///     its times are not strictly increasing.
    ///
    /// Examples
    /// --------
    /// >>> import mrfault as mf
    /// >>> mf.Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0)
    /// Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0)
    /// >>> ramp = mf.Fault.stiffness(profile=([10.0, 20.0], [0.0, -0.3]))
    /// >>> ramp.delta_a_at(15.0)
    /// -0.15
    #[staticmethod]
    #[pyo3(signature = (delta_a=None, start=None, end=None, *, profile=None))]
    fn stiffness(
        py: Python<'_>,
        #[pyo3(from_py_with = delta_a_arg)] delta_a: Option<f64>,
        #[pyo3(from_py_with = start_arg)] start: Option<f64>,
        #[pyo3(from_py_with = end_arg)] end: Option<f64>,
        profile: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        build(py, FaultKind::Stiffness, delta_a, start, end, profile)
    }

    /// A damping fault, eq (8): ``Delta = dA(t) v' / D``, with ``v'`` the plant's own
    /// acceleration; integrated, it adds the viscous force ``(1 - alpha0) kappa dA v`` to
    /// ``Phi``.
    ///
    /// Give either the step ``delta_a, start[, end]`` or ``profile=(t, delta_a)``.
    ///
    /// Parameters
    /// ----------
    /// delta_a : float, optional
    ///     Step size ``dA`` [-]. With the paper's values ``dA < -0.008`` outweighs the
    ///     damping ``c`` and a strong record can make the plant diverge.
    /// start : float, optional
    ///     Onset [s] of the step; required with `delta_a`.
    /// end : float, optional
    ///     End [s] of the step, exclusive, > `start`. Omitted or None: the fault
    ///     persists to the end of the record (``end = inf``).
    /// profile : tuple of (array_like, array_like), optional
    ///     Knot times ``t`` [s] (finite, strictly increasing) and the fault size
    ///     ``delta_a`` [-] at them, interpolated linearly and held beyond both ends.
    ///
    /// Returns
    /// -------
    /// Fault
    ///
    /// Raises
    /// ------
    /// ParameterError
    ///     If both or neither of the step and the profile are given, `start` is missing,
    ///     a value is not finite, or ``end <= start``.
    /// InputError
    ///     If the profile's arrays are empty, differ in length, hold NaN or infinity, or
    ///     its times are not strictly increasing.
    ///
    /// Examples
    /// --------
    /// >>> import mrfault as mf
    /// >>> mf.Fault.damping(delta_a=0.2, start=10.0, end=20.0).kind
    /// 'damping'
    #[staticmethod]
    #[pyo3(signature = (delta_a=None, start=None, end=None, *, profile=None))]
    fn damping(
        py: Python<'_>,
        #[pyo3(from_py_with = delta_a_arg)] delta_a: Option<f64>,
        #[pyo3(from_py_with = start_arg)] start: Option<f64>,
        #[pyo3(from_py_with = end_arg)] end: Option<f64>,
        profile: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        build(py, FaultKind::Damping, delta_a, start, end, profile)
    }

    /// A coil or current-driver failure of the MR damper: from `start` the damper's
    /// effective voltage decays to 0 V (through the driver's lag) whatever is commanded.
    /// Acts only on a plant with a damper (``simulate(..., damper=...)``).
    ///
    /// Parameters
    /// ----------
    /// start : float
    ///     Onset [s].
    /// end : float, optional
    ///     End [s], exclusive, > `start`; omitted or None: to the end of the record.
    ///
    /// Returns
    /// -------
    /// Fault
    ///
    /// Raises
    /// ------
    /// ParameterError
    ///     If `start` is missing or not finite, or ``end <= start``.
    ///
    /// Examples
    /// --------
    /// >>> import mrfault as mf
    /// >>> mf.Fault.coil(start=10.0).kind
    /// 'coil'
    #[staticmethod]
    #[pyo3(signature = (start=None, end=None))]
    fn coil(
        py: Python<'_>,
        #[pyo3(from_py_with = start_arg)] start: Option<f64>,
        #[pyo3(from_py_with = end_arg)] end: Option<f64>,
    ) -> PyResult<Self> {
        voltage_fault(py, FaultKind::Coil, 0.0, start, end)
    }

    /// The MR damper's driver input stuck at `level` [V] from `start`, whatever is
    /// commanded (saturated to ``[0, V_max]``). Acts only on a plant with a damper.
    ///
    /// Parameters
    /// ----------
    /// level : float
    ///     The stuck voltage [V], >= 0.
    /// start : float
    ///     Onset [s].
    /// end : float, optional
    ///     End [s], exclusive, > `start`; omitted or None: to the end of the record.
    ///
    /// Returns
    /// -------
    /// Fault
    ///
    /// Raises
    /// ------
    /// ParameterError
    ///     If `level` is negative or not finite, `start` is missing or not finite, or
    ///     ``end <= start``.
    ///
    /// Examples
    /// --------
    /// >>> import mrfault as mf
    /// >>> mf.Fault.stuck_voltage(1.5, start=10.0).delta_a_at(12.0)
    /// 1.5
    #[staticmethod]
    #[pyo3(signature = (level, start=None, end=None))]
    fn stuck_voltage(
        py: Python<'_>,
        #[pyo3(from_py_with = level_arg)] level: f64,
        #[pyo3(from_py_with = start_arg)] start: Option<f64>,
        #[pyo3(from_py_with = end_arg)] end: Option<f64>,
    ) -> PyResult<Self> {
        voltage_fault(py, FaultKind::StuckVoltage, level, start, end)
    }

    /// Which term the fault perturbs: ``"stiffness"`` (7), ``"damping"`` (8), or the
    /// damper's voltage, ``"coil"`` or ``"stuck_voltage"``.
    #[getter]
    fn kind(&self) -> &'static str {
        kind_name(self.inner.kind)
    }

    /// The fault size ``dA(t)`` [-] of eqs (7)-(8) at time(s) `t` [s].
    ///
    /// Parameters
    /// ----------
    /// t : float or array_like
    ///     A time, or a 1-D array of times [s].
    ///
    /// Returns
    /// -------
    /// float or numpy.ndarray
    ///     ``dA`` at `t`: a float for a scalar `t`, else an array of the same length.
    ///     A step is ``delta_a`` on ``[start, end)`` and 0 elsewhere; a profile is
    ///     interpolated linearly and held beyond its ends (also at ``t = +-inf``).
    ///
    /// Raises
    /// ------
    /// InputError
    ///     If a time is NaN, or `t` is an array that is not 1-D.
    /// TypeError
    ///     If `t` is not numeric.
    fn delta_a_at(&self, py: Python<'_>, t: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let profile = &self.inner.profile;
        Ok(match ScalarOrArray::extract(t, "t")? {
            ScalarOrArray::Scalar(time) => {
                check_not_nan(py, std::slice::from_ref(&time))?;
                profile.at(time).into_pyobject(py)?.into_any().unbind()
            }
            ScalarOrArray::Array(times) => {
                check_not_nan(py, &times)?;
                let values = times.iter().map(|&time| profile.at(time)).collect();
                to_numpy(py, values).into_any()
            }
        })
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let kind = kind_name(self.inner.kind);
        Ok(match &self.inner.profile {
            Profile::Step {
                delta_a,
                start,
                end,
            } => {
                let mut fields = match self.inner.kind {
                    FaultKind::Coil => vec![("start", *start)],
                    FaultKind::StuckVoltage => vec![("level", *delta_a), ("start", *start)],
                    _ => vec![("delta_a", *delta_a), ("start", *start)],
                };
                if end.is_finite() {
                    fields.push(("end", *end));
                }
                format!("Fault.{kind}({})", repr::keywords(py, &fields)?)
            }
            Profile::PiecewiseLinear { t, .. } => format!(
                "Fault.{kind}(profile=<{} knot(s), t in [{}, {}] s, delta_a in [{}, {}]>)",
                t.len(),
                repr::float(py, t.first().copied().unwrap_or(f64::NAN))?,
                repr::float(py, t.last().copied().unwrap_or(f64::NAN))?,
                repr::float(py, self.inner.profile.min())?,
                repr::float(py, self.inner.profile.max())?,
            ),
        })
    }

    /// Pickle support: rebuilt by `Fault._unpickle` from the constructor's arguments.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let fault = &slf.get().inner;
        let kind = kind_name(fault.kind);
        let args = match &fault.profile {
            Profile::Step {
                delta_a,
                start,
                end,
            } => (
                kind,
                Some(*delta_a),
                Some(*start),
                Some(*end),
                None::<(f64, f64)>,
            )
                .into_pyobject(py)?,
            Profile::PiecewiseLinear { t, delta_a } => {
                let profile = (to_numpy(py, t.clone()), to_numpy(py, delta_a.clone()));
                (kind, None::<f64>, None::<f64>, None::<f64>, Some(profile)).into_pyobject(py)?
            }
        };
        Ok((slf.get_type().getattr("_unpickle")?, args))
    }

    /// The inverse of `__reduce__` (private).
    #[staticmethod]
    #[pyo3(signature = (kind, delta_a, start, end, profile))]
    fn _unpickle(
        py: Python<'_>,
        kind: &str,
        delta_a: Option<f64>,
        start: Option<f64>,
        end: Option<f64>,
        profile: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let kind = match kind {
            "stiffness" => FaultKind::Stiffness,
            "damping" => FaultKind::Damping,
            "coil" | "stuck_voltage" => {
                let kind = if kind == "coil" {
                    FaultKind::Coil
                } else {
                    FaultKind::StuckVoltage
                };
                return voltage_fault(py, kind, delta_a.unwrap_or(0.0), start, end);
            }
            other => return Err(parameter_error(py, format!("unknown fault kind {other:?}"))),
        };
        build(py, kind, delta_a, start, end, profile)
    }
}

/// `InputError` naming the first NaN of the times `t` (a NaN time has no `dA`; infinite
/// times are before or after every knot and well defined).
fn check_not_nan(py: Python<'_>, t: &[f64]) -> PyResult<()> {
    match t.iter().position(|time| time.is_nan()) {
        None => Ok(()),
        Some(i) => Err(to_py_err(
            py,
            Error::Input {
                name: "t",
                problem: format!("element {i} is NaN, must be a time [s]"),
            },
        )),
    }
}

fn kind_name(kind: FaultKind) -> &'static str {
    match kind {
        FaultKind::Stiffness => "stiffness",
        FaultKind::Damping => "damping",
        FaultKind::Coil => "coil",
        FaultKind::StuckVoltage => "stuck_voltage",
    }
}

/// A coil or stuck-voltage fault on `[start, end)`.
fn voltage_fault(
    py: Python<'_>,
    kind: FaultKind,
    level: f64,
    start: Option<f64>,
    end: Option<f64>,
) -> PyResult<PyFault> {
    let Some(start) = start else {
        return Err(parameter_error(
            py,
            format!("Fault.{}: `start` is missing", kind_name(kind)),
        ));
    };
    Ok(PyFault {
        inner: Fault::voltage(kind, level, start, end.unwrap_or(f64::INFINITY)).or_raise(py)?,
    })
}

/// A fault from one of the two call forms, with a clear error for any other combination.
fn build(
    py: Python<'_>,
    kind: FaultKind,
    delta_a: Option<f64>,
    start: Option<f64>,
    end: Option<f64>,
    profile: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyFault> {
    let method = format!("Fault.{}", kind_name(kind));
    let inner = match (delta_a, start, end, profile) {
        (None, None, None, Some(profile)) => {
            let (t, delta_a) = profile_arrays(profile)?;
            Fault::piecewise_linear(kind, t, delta_a)
        }
        (_, _, _, Some(_)) => {
            return Err(parameter_error(
                py,
                format!(
                    "{method}: give either the step (delta_a, start, end) or \
                     profile=(t, delta_a), not both"
                ),
            ))
        }
        (Some(delta_a), Some(start), end, None) => {
            Fault::step(kind, delta_a, start, end.unwrap_or(f64::INFINITY))
        }
        (None, _, _, None) => {
            return Err(parameter_error(
                py,
                format!(
                    "{method}: `delta_a` is missing; give the step (delta_a, start, end) \
                     or profile=(t, delta_a)"
                ),
            ))
        }
        (Some(_), None, _, None) => {
            return Err(parameter_error(
                py,
                format!("{method}: `start` is missing; a step fault needs delta_a and start"),
            ))
        }
    };
    Ok(PyFault {
        inner: inner.or_raise(py)?,
    })
}

/// The `(t, delta_a)` arrays of a `profile=` argument.
fn profile_arrays(profile: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, Vec<f64>)> {
    const EXPECTED: &str = "a pair (t, delta_a) of 1-D arrays";
    let got = || type_name(profile);
    // Any sequence of length 2: a tuple, a list, or a (2, N) array.
    if profile.len().ok() != Some(2) {
        return Err(type_error("profile", EXPECTED, &got()));
    }
    // A mapping of length 2 (or anything else not indexable by 0 and 1) is not a pair.
    let item = |i: usize| {
        profile
            .get_item(i)
            .map_err(|_| type_error("profile", EXPECTED, &got()))
    };
    let (t, delta_a) = (item(0)?, item(1)?);
    Ok((
        samples(&t, "profile t")?,
        samples(&delta_a, "profile delta_a")?,
    ))
}
