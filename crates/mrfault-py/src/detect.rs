//! `detect`: the offline detector over recorded measurements, and its result `Detection`.

use std::sync::atomic::{AtomicU64, Ordering};

use mrfault_core::{
    detect_controlled, detect_with, detect_with_columns, uniform_step, DecisionStage, Detection,
    DetectionColumns, Differentiator, DisturbanceObserver, HealthyModel, Monitor,
    VoltageTestSettings, VoltageTrace,
};

use crate::decision_options::{with_decision_options, StageChoice};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyAny, PyList};

use crate::arrays::{samples, to_numpy};
use crate::damper::PyMRDamper;
use crate::errors::{parameter_error, OrRaise};
use crate::out_arrays::{out_error, refuse_aliasing, with_writable, writable, OutExtent};
use crate::params::{gains_or_default, params_or_default, PyDetectorGains, PyIsolatorParams};
use crate::simulate::type_name;
use crate::verdict::alarm_list;

/// Every signal of the offline detector at every sample, as returned by :func:`detect`.
/// All arrays have the length of the input, ``len(res)``.
///
/// Attributes
/// ----------
/// t : numpy.ndarray
///     Time [s] (a copy of the input).
/// f_hat : numpy.ndarray
///     Seismic force estimate ``f_hat = z + x + k2 m v`` [N], eq (11).
/// y_hat : numpy.ndarray
///     Filtered velocity [m/s], state of eq (9).
/// y_hat_dot : numpy.ndarray
///     Acceleration estimate ``y_hat'`` [m/s^2], eq (9).
/// x_h, y_h, w_h : numpy.ndarray
///     Healthy-model displacement [m], velocity [m/s] and Bouc-Wen variable [-],
///     eqs (13)-(15).
/// w_hat : numpy.ndarray
///     ``w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)`` [-], eq (2) inverted.
/// w_hat_dot : numpy.ndarray
///     ``d/dt w_hat`` [1/s] from the not-a-knot cubic spline through all samples.
/// w_h_dot : numpy.ndarray
///     Healthy-model rate ``w_h'`` [1/s], eq (15).
/// residual : numpy.ndarray
///     ``r = K (w_hat' - w_h')`` [1/s], eq (16).
/// u, u_hat, u_expected : numpy.ndarray or None
///     With a damper: the effective voltage the detector assumed, the voltage the damper
///     acted with as its voltage test estimates it, and the one it should have acted
///     with under the same weights [V]; None otherwise.
/// smoothed_residual : numpy.ndarray
///     The decision stage's regressed signal after its smoothing [1/s]: the equation
///     error ``K (w_hat' - h(v, w_hat)/D)`` (or ``r``) through the low-pass, near zero when
///     healthy and readable with noisy sensors (NaN where a dropout was bridged).
/// valid : numpy.ndarray of bool
///     Whether the residual's differentiator window was free of dropouts.
/// stiffness, damping : numpy.ndarray
///     Estimated fault sizes ``dA`` [-] of the decision stage (NaN while undetermined).
/// verdict : numpy.ndarray of int8
///     Verdict codes (``mf.Verdict(res.verdict[i])``): -1 undetermined, 0 healthy,
///     1 stiffness, 2 damping (with a damper also 3 coil, 4 stuck voltage; with
///     ``stage="glr"`` 5 fault; with the redundant set 6 sensor).
/// alarm : numpy.ndarray of bool
///     Whether the verdict names a fault.
/// events : list of Alarm
///     The alarm events (the last may still be open, ``end`` None).
/// dropped : int
///     Samples that were dropouts (non-finite), bridged as in the streaming Monitor.
#[pyclass(module = "mrfault._core", name = "Detection", frozen)]
pub struct PyDetection {
    /// Time [s].
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// Seismic force estimate ``f_hat`` [N], eq (11).
    #[pyo3(get)]
    f_hat: Py<PyArray1<f64>>,
    /// Filtered velocity ``y_hat`` [m/s], eq (9).
    #[pyo3(get)]
    y_hat: Py<PyArray1<f64>>,
    /// Acceleration estimate ``y_hat'`` [m/s^2], eq (9).
    #[pyo3(get)]
    y_hat_dot: Py<PyArray1<f64>>,
    /// Healthy-model displacement ``x_h`` [m], eq (13).
    #[pyo3(get)]
    x_h: Py<PyArray1<f64>>,
    /// Healthy-model velocity ``y_h`` [m/s], eq (14).
    #[pyo3(get)]
    y_h: Py<PyArray1<f64>>,
    /// Healthy-model Bouc-Wen variable ``w_h`` [-], eq (15).
    #[pyo3(get)]
    w_h: Py<PyArray1<f64>>,
    /// ``w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)`` [-], eq (2) inverted.
    #[pyo3(get)]
    w_hat: Py<PyArray1<f64>>,
    /// Spline derivative of ``w_hat`` [1/s], used in eq (16).
    #[pyo3(get)]
    w_hat_dot: Py<PyArray1<f64>>,
    /// Healthy-model rate ``w_h'`` [1/s], eq (15).
    #[pyo3(get)]
    w_h_dot: Py<PyArray1<f64>>,
    /// Residual ``r = K (w_hat' - w_h')`` [1/s], eq (16).
    #[pyo3(get)]
    residual: Py<PyArray1<f64>>,
    /// The decision stage's smoothed regressed signal [1/s] (NaN where not taken in).
    #[pyo3(get)]
    smoothed_residual: Py<PyArray1<f64>>,
    /// Whether the residual's differentiator window was free of dropouts.
    #[pyo3(get)]
    valid: Py<PyArray1<bool>>,
    /// Estimated stiffness fault size ``dA`` [-] (NaN while undetermined).
    #[pyo3(get)]
    stiffness: Py<PyArray1<f64>>,
    /// Estimated damping fault size ``dA`` [-] (NaN while undetermined).
    #[pyo3(get)]
    damping: Py<PyArray1<f64>>,
    /// Verdict codes, see :class:`mrfault.Verdict`.
    #[pyo3(get)]
    verdict: Py<PyArray1<i8>>,
    /// Whether the verdict names a fault.
    #[pyo3(get)]
    alarm: Py<PyArray1<bool>>,
    /// The alarm events.
    #[pyo3(get)]
    events: Py<PyList>,
    /// Samples that were dropouts (atomic: a frozen result written over by `out=`).
    dropped: AtomicU64,
    /// With a damper: the effective voltage the detector assumed [V]; None otherwise.
    #[pyo3(get)]
    u: Option<Py<PyArray1<f64>>>,
    /// With a damper: the voltage test's estimate of the voltage the damper acted with
    /// [V] (NaN while undetermined); None otherwise.
    #[pyo3(get)]
    u_hat: Option<Py<PyArray1<f64>>>,
    /// With a damper: the voltage it should have acted with, under the voltage test's
    /// weights [V]; None otherwise.
    #[pyo3(get)]
    u_expected: Option<Py<PyArray1<f64>>>,
    len: usize,
}

impl PyDetection {
    /// The Python object of a core result; the arrays take ownership of its vectors.
    pub(crate) fn new(py: Python<'_>, d: Detection) -> PyResult<Self> {
        let events = PyList::new(py, alarm_list(py, &d.events)?)?.unbind();
        let codes: Vec<i8> = d.verdict.iter().map(|v| v.code()).collect();
        Ok(Self {
            len: d.t.len(),
            valid: PyArray1::from_vec(py, d.valid).unbind(),
            stiffness: to_numpy(py, d.stiffness),
            damping: to_numpy(py, d.damping),
            verdict: PyArray1::from_vec(py, codes).unbind(),
            alarm: PyArray1::from_vec(py, d.alarm).unbind(),
            events,
            dropped: AtomicU64::new(d.dropped),
            t: to_numpy(py, d.t),
            f_hat: to_numpy(py, d.f_hat),
            y_hat: to_numpy(py, d.y_hat),
            y_hat_dot: to_numpy(py, d.y_hat_dot),
            x_h: to_numpy(py, d.x_h),
            y_h: to_numpy(py, d.y_h),
            w_h: to_numpy(py, d.w_h),
            w_hat: to_numpy(py, d.w_hat),
            w_hat_dot: to_numpy(py, d.w_hat_dot),
            w_h_dot: to_numpy(py, d.w_h_dot),
            residual: to_numpy(py, d.residual),
            smoothed_residual: to_numpy(py, d.smoothed_residual),
            u: None,
            u_hat: None,
            u_expected: None,
        })
    }

    /// Adds the redundant set's sensor alarms to its events, in the order
    /// `Monitor.events` lists them: by the time raised, the isolator's first at a tie.
    pub(crate) fn merge_sensor_alarms(
        &self,
        py: Python<'_>,
        alarms: &[mrfault_core::sensors::redundant::SensorAlarm],
    ) -> PyResult<()> {
        use crate::verdict::PyAlarm;
        let events = self.events.bind(py);
        let mut all: Vec<Bound<'_, PyAny>> = events.iter().collect();
        for a in alarms {
            all.push(Bound::new(py, PyAlarm::of_sensor(py, a)?)?.into_any());
        }
        let raised = |a: &Bound<'_, PyAny>| -> f64 {
            a.cast::<PyAlarm>()
                .map_or(f64::NAN, |a| a.get().raised_at())
        };
        // A stable sort: at a tie the isolator's event (listed first) stays first.
        all.sort_by(|a, b| raised(a).total_cmp(&raised(b)));
        events.del_slice(0, events.len())?;
        for a in all {
            events.append(a)?;
        }
        Ok(())
    }

    /// The Python object of a detection under control, with its voltages.
    pub(crate) fn controlled(py: Python<'_>, d: Detection, trace: VoltageTrace) -> PyResult<Self> {
        Ok(Self {
            u: Some(to_numpy(py, trace.u)),
            u_hat: Some(to_numpy(py, trace.u_hat)),
            u_expected: Some(to_numpy(py, trace.u_bar)),
            ..Self::new(py, d)?
        })
    }
}

impl PyDetection {
    /// Runs the offline detector into this result's own arrays (`out=`), attached to the
    /// interpreter so that no other thread can touch them meanwhile.
    #[allow(clippy::too_many_arguments)] // the stages, the signals and their arrays
    fn overwrite<O, H, Df, Dc>(
        &self,
        py: Python<'_>,
        monitor: &Monitor<O, H, Df, Dc>,
        t: &[f64],
        x: &[f64],
        v: &[f64],
        phi: &[f64],
        u: Option<&[f64]>,
    ) -> PyResult<()>
    where
        O: DisturbanceObserver,
        H: HealthyModel,
        Df: Differentiator,
        Dc: DecisionStage,
    {
        let mut events = Vec::new();
        let mut dropped = 0;
        let (valid, verdict, alarm) = (
            self.valid.bind(py),
            self.verdict.bind(py),
            self.alarm.bind(py),
        );
        let mut valid = writable(valid, "valid")?;
        let mut verdict = writable(verdict, "verdict")?;
        let mut alarm = writable(alarm, "alarm")?;
        with_writable(py, self.float_columns(), |floats| {
            let [t_out, f_hat, y_hat, y_hat_dot, x_h, y_h, w_h, w_hat, w_hat_dot, w_h_dot, residual, smoothed_residual, stiffness, damping] =
                floats;
            let columns: DetectionColumns<'_, i8> = DetectionColumns {
                t: t_out,
                f_hat,
                y_hat,
                y_hat_dot,
                x_h,
                y_h,
                w_h,
                w_hat,
                w_hat_dot,
                w_h_dot,
                residual,
                smoothed_residual,
                valid: valid.as_slice_mut()?,
                stiffness,
                damping,
                verdict: verdict.as_slice_mut()?,
                alarm: alarm.as_slice_mut()?,
                events: &mut events,
                dropped: &mut dropped,
            };
            detect_with_columns(monitor, t, x, v, phi, u, columns).or_raise(py)
        })?;
        drop((valid, verdict, alarm));
        let list = self.events.bind(py);
        list.del_slice(0, list.len())?;
        for alarm in alarm_list(py, &events)? {
            list.append(alarm)?;
        }
        self.dropped.store(dropped, Ordering::Relaxed);
        Ok(())
    }

    /// The float columns and their names, in the order of `DetectionColumns`.
    fn float_columns(&self) -> [(&'static str, &Py<PyArray1<f64>>); 14] {
        [
            ("t", &self.t),
            ("f_hat", &self.f_hat),
            ("y_hat", &self.y_hat),
            ("y_hat_dot", &self.y_hat_dot),
            ("x_h", &self.x_h),
            ("y_h", &self.y_h),
            ("w_h", &self.w_h),
            ("w_hat", &self.w_hat),
            ("w_hat_dot", &self.w_hat_dot),
            ("w_h_dot", &self.w_h_dot),
            ("residual", &self.residual),
            ("smoothed_residual", &self.smoothed_residual),
            ("stiffness", &self.stiffness),
            ("damping", &self.damping),
        ]
    }

    /// Where this result's arrays lie, for the aliasing check of `out=`.
    fn extents<'py>(&self, py: Python<'py>) -> Vec<OutExtent<'py>> {
        let mut extents: Vec<OutExtent<'py>> = self
            .float_columns()
            .into_iter()
            .map(|(column, array)| OutExtent::of(column, array.bind(py)))
            .collect();
        extents.extend([
            OutExtent::of("valid", self.valid.bind(py)),
            OutExtent::of("verdict", self.verdict.bind(py)),
            OutExtent::of("alarm", self.alarm.bind(py)),
        ]);
        extents
    }
}

#[pymethods]
impl PyDetection {
    /// Samples that were dropouts (non-finite), bridged as in the streaming Monitor.
    #[getter]
    fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }

    fn __len__(&self) -> usize {
        self.len
    }

    fn __repr__(&self) -> String {
        format!("Detection(len={})", self.len)
    }
}

/// The step of the time column `t`: always its own; a stated `dt` must agree with it.
fn sampling_step(t: &[f64], dt: Option<f64>) -> Result<f64, mrfault_core::Error> {
    match dt {
        Some(dt) => mrfault_core::check_step(t, dt),
        None => uniform_step(t),
    }
}

with_decision_options! {
/// Run the paper's fault detector offline over sampled measurements ``x, v, Phi``.
///
/// ::
///
///     (9)      y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m
///     (10)     z'     = -k2 z - y_hat + (k2 c - k2^2 m) v - k2 x + k2 Phi
///     (11)     f_hat  = z + x + k2 m v
///     (13-15)  x_h' = y_h
///              y_h' = f_hat/m - (c/m) y_h - (alpha0 kappa/m) x_h
///                     - ((1-alpha0) D kappa/m) w_h + u
///              w_h' = (A y_h - beta0 |y_h| |w_h|^(n-1) w_h - lam y_h |w_h|^n) / D
///              u    = -(Phi - alpha0 kappa x)/m + ((1-alpha0) D kappa/m) w_h
///     (16)     r    = K (w_hat' - w_h'),
///              w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)
///
/// The observer and healthy model are integrated with fixed-step RK4, taking
/// ``ceil(max(k1, k2) dt / 0.5)`` sub-steps per sampling interval (one at 1 kHz with the
/// paper's gains, 4 at 200 Hz, 8 at 100 Hz: ``Detector.substeps``) so that ``k dt`` stays
/// inside RK4's stability region, with the measurements interpolated linearly between
/// samples; ``w_hat'`` comes from the not-a-knot
/// cubic spline through all samples. The residual then feeds the same decision stage as
/// :class:`Monitor` (least-squares fault sizes, verdicts, alarm events), so the offline and
/// streaming results agree once aligned. A non-finite sample is a dropout, bridged exactly
/// as in the Monitor (held, then interpolated within ``lag`` samples) and flagged in
/// ``res.valid``. The GIL is released while computing.
///
/// Parameters
/// ----------
/// t : array_like
///     Sample times [s]: 1-D, finite, uniform and increasing (within 1e-3 of the step);
///     the detector's step is taken from it.
/// x, v, phi : array_like
///     Measured displacement [m], velocity [m/s] and restoring force ``Phi`` [N], 1-D, of
///     the length of `t` (at least 4 samples, for the spline); non-finite values are
///     dropouts.
/// u : array_like, optional
///     Control input of each sample (a semi-active damper's commanded voltage); zeros if
///     omitted (a passive isolator, for which it changes nothing).
/// params : IsolatorParams, optional
///     The model of the structure; the paper's values if omitted.
/// gains : DetectorGains, optional
///     ``k1, k2, K``; the paper's values if omitted.
/// dt : float, optional
///     The sampling step [s] the data are known to have, > 0. If given, the step of `t`
///     must agree with it to within 1e-3 of `dt` (a guard against a mislabelled time
///     column or a resampled record).
/// lag : int, default 20
///     The differentiator's lag [samples], in ``[3, 50]``: how far dropouts are bridged,
///     as in a :class:`Monitor` of that lag.
/// memory : float, default 0.3
///     Forgetting time constant [s] of the fault-size least squares.
/// threshold : float or (float, float) or mapping, default 0.025
///     Alarm threshold on ``|dA|``: one number for both kinds, a pair
///     ``(stiffness, damping)``, or a mapping with those keys (``calibrate``'s
///     ``thresholds``).
/// min_velocity : float, default 0.01
///     Least rms velocity [m/s] over the memory for any estimate.
/// smoothing : float, default 3.0
///     Cut-off [Hz] of the low-pass applied alike to the regressed signal and its
///     regressors (below the Nyquist rate ``1/(2 dt)``).
/// warmup : float, default 0.5
///     Seconds of determined estimates before the first verdict.
/// confirm : float, default 0.05
///     The sequential test's ceiling in seconds: a size at 1.5 times the threshold
///     fills it in this long, a size back at zero empties it in twice as long.
/// regression : {"equation-error", "paper"}, default "equation-error"
///     What the sizes are regressed from: the hysteresis law on the measured ``w_hat``,
///     or the paper's residual (eq 16).
/// acceleration : {"velocity", "observer"}, default "velocity"
///     The damping regressor's ``v'``: the derivative of the smoothed measured velocity,
///     or the observer's ``y_hat'`` (eq 9), smoothed.
/// stage : {"sequential", "glr"}, default "sequential"
///     The decision stage: the smoothed equation error with its sequential test, or the
///     window-limited GLR on the integrated equation, which needs no derivative, raises
///     ``Verdict.FAULT`` first and names the kind when the data separate the two
///     (docs/decision-stages.md). The GLR reads `min_velocity` and `warmup` and ignores
///     the sequential test's other options; it takes no `damper`.
/// false_alarm_interval : float, default 3.15e7
///     ``stage="glr"``: the mean time [s] between false alarms its thresholds guarantee
///     at least (one year by default), > 1.
/// baseline : {"model", "learned"}, default "model"
///     ``stage="glr"``: test against the model, or first learn the building's own
///     healthy sizes from the shaking seen (verdict undetermined until learned) and test
///     for a change of more than 0.01 from them.
/// damper : MRDamper, optional
///     The isolator's semi-active damper: `u` is then the commanded voltage [V] (required,
///     e.g. ``sim.voltage``); the detector rebuilds the effective voltage through the
///     driver's lag, runs on the equivalent passive force, and its voltage test names
///     coil (``Verdict.COIL``) and stuck-voltage (``Verdict.STUCK_VOLTAGE``) faults
///     (docs/mr_damper.md). Its `params` must be the detector's.
/// out : Detection, optional
///     An earlier result without a damper, of the length of `t`, whose arrays are written
///     over in place (its events list refilled) and which is returned, as NumPy's
///     ``out=``: a repeated call then allocates nothing for its columns and writes into
///     memory that is already mapped. The values are those of a fresh call, bit for bit.
///     No input may share memory with it. The GIL is held while writing into it; after an
///     error its contents are unspecified.
///
/// Returns
/// -------
/// Detection
///     Every signal of the detector, ``res.residual`` being ``r`` of eq (16), and the
///     decisions: ``res.stiffness``, ``res.damping``, ``res.verdict``, ``res.alarm``,
///     ``res.events`` (`out` itself if given).
///
/// Raises
/// ------
/// InputError
///     If an array is not 1-D, differs in length from `t`, has fewer than 4 samples, holds
///     no valid sample at all, or `t` is not a uniform increasing grid, or its step
///     disagrees with `dt`; or if `out` is not a Detection, is one made with a damper (or
///     `damper` is given), differs in length from `t`, has an array that is not
///     writeable, or shares memory with an input.
/// ParameterError
///     If `params`, `gains`, `lag` or the estimator's settings are out of range, or `dt`
///     is not finite and positive; if `stage` or `baseline` is not one of its names,
///     ``baseline="learned"`` is given without ``stage="glr"``, or ``stage="glr"`` with a
///     `damper`.
/// SimulationDiverged
///     If the observer or healthy model leaves its bounds (gains too large for the step).
/// TypeError
///     If an array is not numeric.
///
/// See Also
/// --------
/// Monitor : the same stages, sample by sample with a fixed lag.
///
/// Examples
/// --------
/// >>> import numpy as np, mrfault as mf
/// >>> gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 501)), dt=0.01)
/// >>> sim = mf.simulate(gm)
/// >>> res = mf.detect(sim.t, sim.x, sim.v, sim.phi)
/// >>> res.residual.shape == sim.t.shape
/// True
#[pyfunction]
#[allow(clippy::too_many_arguments)] // the signals and the stages' keyword options
signature = (t, x, v, phi, u=None, *, params=None, gains=None, dt=None, lag=20) + staged
    + (damper=None, out=None);
pub fn detect(
    py: Python<'_>,
    t: &Bound<'_, PyAny>,
    x: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    phi: &Bound<'_, PyAny>,
    u: Option<&Bound<'_, PyAny>>,
    params: Option<&Bound<'_, PyIsolatorParams>>,
    gains: Option<&Bound<'_, PyDetectorGains>>,
    dt: Option<f64>,
    lag: usize
) + options, stage + (
    damper: Option<&Bound<'_, PyMRDamper>>,
    out: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyDetection>> {
    let out = out
        .map(|o| {
            o.cast::<PyDetection>().cloned().map_err(|_| {
                out_error(
                    py,
                    format!(
                        "must be a Detection returned by an earlier detect, not {}",
                        type_name(o)
                    ),
                )
            })
        })
        .transpose()?;
    if let Some(out) = &out {
        if damper.is_some() || out.get().u.is_some() {
            return Err(out_error(
                py,
                "is not supported with a `damper` (a passive isolator's detection only)".into(),
            ));
        }
        let arrays = out.get().extents(py);
        for (input, name) in [
            (Some(t), "t"),
            (Some(x), "x"),
            (Some(v), "v"),
            (Some(phi), "phi"),
            (u, "u"),
        ] {
            refuse_aliasing(input, name, &arrays)?;
        }
    }
    let params = params_or_default(params);
    let damper = damper.map(|d| *d.get());
    if let Some(d) = &damper {
        if d.params != params {
            return Err(parameter_error(
                py,
                "`damper`: its params differ from the detector's `params`".into(),
            ));
        }
        if u.is_none() {
            return Err(parameter_error(
                py,
                "`u`: with a `damper`, give the commanded voltage (e.g. sim.voltage)".into(),
            ));
        }
    }
    let gains = gains_or_default(gains);
    let (t, x, v, phi) = (
        samples(t, "t")?,
        samples(x, "x")?,
        samples(v, "v")?,
        samples(phi, "phi")?,
    );
    let u = u.map(|u| samples(u, "u")).transpose()?;
    let choice = stage.choice(py, &options)?;
    let settings = options.settings(py)?;
    if let StageChoice::Glr(glr) = choice {
        if damper.is_some() {
            return Err(parameter_error(
                py,
                "`stage` = 'glr' does not take a `damper` yet (use stage='sequential')".into(),
            ));
        }
        let step = match dt {
            Some(dt) => mrfault_core::check_step(&t, dt),
            None => uniform_step(&t),
        }
        .or_raise(py)?;
        let monitor = Monitor::<_, _, _, mrfault_core::GlrTest>::with_stages(
            mrfault_core::Detector::new(&params, &gains, step, lag).or_raise(py)?,
            &glr,
        )
        .or_raise(py)?;
        if let Some(out) = out {
            out.get()
                .overwrite(py, &monitor, &t, &x, &v, &phi, u.as_deref())?;
            return Ok(out.unbind());
        }
        let detection = py
            .detach(|| detect_with(&monitor, &t, &x, &v, &phi, u.as_deref()))
            .or_raise(py)?;
        return Py::new(py, PyDetection::new(py, detection)?);
    }
    if let Some(out) = out {
        let step = sampling_step(&t, dt).or_raise(py)?;
        let monitor = Monitor::new(&params, &gains, step, lag, &settings).or_raise(py)?;
        out.get()
            .overwrite(py, &monitor, &t, &x, &v, &phi, u.as_deref())?;
        return Ok(out.unbind());
    }
    let detection = py
        .detach(|| {
            let step = sampling_step(&t, dt)?;
            let monitor = Monitor::new(&params, &gains, step, lag, &settings)?;
            match (&damper, &u) {
                (Some(d), Some(u)) => detect_controlled(
                    &monitor,
                    &params,
                    &d.inner,
                    &VoltageTestSettings::default(),
                    &t,
                    &x,
                    &v,
                    &phi,
                    u,
                )
                .map(|(det, trace)| (det, Some(trace))),
                _ => detect_with(&monitor, &t, &x, &v, &phi, u.as_deref()).map(|d| (d, None)),
            }
        })
        .or_raise(py)?;
    let result = match detection {
        (d, Some(trace)) => PyDetection::controlled(py, d, trace)?,
        (d, None) => PyDetection::new(py, d)?,
    };
    Py::new(py, result)
}
}

with_decision_options! {
/// :func:`detect` of the redundant set's trusted path with the decision stage holding
/// where `hold` is true (internal: :func:`mrfault.detect` given ``x, phi, a_base,
/// a_ground``; the isolator's verdict waits while the force paths are in dispute).
#[pyfunction]
#[allow(clippy::too_many_arguments)] // the signals and the stages' keyword options
signature = (t, x, v, phi, hold, *, params=None, gains=None, dt=None, lag=20) + staged;
pub fn _detect_held(
    py: Python<'_>,
    t: &Bound<'_, PyAny>,
    x: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    phi: &Bound<'_, PyAny>,
    hold: Vec<bool>,
    params: Option<&Bound<'_, PyIsolatorParams>>,
    gains: Option<&Bound<'_, PyDetectorGains>>,
    dt: Option<f64>,
    lag: usize
) + options, stage -> PyResult<Py<PyDetection>> {
    use mrfault_core::offline::detect::detect_with_hold;
    let params = params_or_default(params);
    let gains = gains_or_default(gains);
    let (t, x, v, phi) = (
        samples(t, "t")?,
        samples(x, "x")?,
        samples(v, "v")?,
        samples(phi, "phi")?,
    );
    let choice = stage.choice(py, &options)?;
    let settings = options.settings(py)?;
    let detection = py
        .detach(|| {
            let step = sampling_step(&t, dt)?;
            match choice {
                StageChoice::Glr(glr) => {
                    let monitor = Monitor::<_, _, _, mrfault_core::GlrTest>::with_stages(
                        mrfault_core::Detector::new(&params, &gains, step, lag)?,
                        &glr,
                    )?;
                    detect_with_hold(&monitor, &t, &x, &v, &phi, &hold)
                }
                StageChoice::Sequential => {
                    let monitor = Monitor::new(&params, &gains, step, lag, &settings)?;
                    detect_with_hold(&monitor, &t, &x, &v, &phi, &hold)
                }
            }
        })
        .or_raise(py)?;
    Py::new(py, PyDetection::new(py, detection)?)
}
}

/// The redundant set's sensor alarms merged into a detection of its trusted path
/// (internal: :func:`mrfault.detect`): each sample's verdict by the core's rule (the
/// isolator's fault if named, else ``SENSOR`` while a sensor alarm is open at it), its
/// ``alarm`` with it, and the sensor alarms among the events in the order they were
/// raised. Writes into `res`'s own arrays and list and returns it.
#[pyfunction]
pub fn _merge_sensor_alarms<'py>(
    py: Python<'py>,
    res: Bound<'py, PyDetection>,
    sensor_open: Vec<bool>,
    alarms: Vec<Bound<'py, crate::verdict::PyAlarm>>,
) -> PyResult<Bound<'py, PyDetection>> {
    use mrfault_core::sensors::redundant::merged_verdict;
    use mrfault_core::Verdict;
    use numpy::PyArrayMethods;
    let d = res.get();
    if sensor_open.len() != d.len {
        return Err(crate::errors::to_py_err(
            py,
            mrfault_core::Error::Input {
                name: "sensor_open",
                problem: format!("has {} values, the detection {}", sensor_open.len(), d.len),
            },
        ));
    }
    {
        let verdict = d.verdict.bind(py);
        let alarm = d.alarm.bind(py);
        let mut verdict = verdict.readwrite();
        let mut alarm = alarm.readwrite();
        let (verdict, alarm) = (verdict.as_slice_mut()?, alarm.as_slice_mut()?);
        for ((code, flag), open) in verdict.iter_mut().zip(alarm.iter_mut()).zip(&sensor_open) {
            let isolator = Verdict::from_code(*code).unwrap_or_default();
            let merged = merged_verdict(isolator, *open);
            *code = merged.code();
            *flag = merged.is_alarm();
        }
    }
    let events = d.events.bind(py);
    let mut all: Vec<Bound<'py, PyAny>> = events.iter().collect();
    all.extend(alarms.into_iter().map(Bound::into_any));
    let raised = |a: &Bound<'py, PyAny>| -> f64 {
        a.cast::<crate::verdict::PyAlarm>()
            .map_or(f64::NAN, |a| a.get().raised_at())
    };
    all.sort_by(|a, b| raised(a).total_cmp(&raised(b)));
    events.del_slice(0, events.len())?;
    for a in all {
        events.append(a)?;
    }
    Ok(res)
}
