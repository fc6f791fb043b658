//! `Monitor`: samples in, decisions out, for data-acquisition loops; and its `Step`.

use mrfault_core::{
    AlarmEvent, BlockColumns, BoucWenHealthyModel, ControlledMonitor, ControlledStep,
    CubicSplineDifferentiator, Detection, Detector, EventLog, GlrTest, LyapunovObserver, Monitor,
    MonitorStep, Sample, VoltageTestSettings, VoltageTrace, DEFAULT_EVENT_CAPACITY, DEFAULT_LAG,
};
use pyo3::prelude::*;

use crate::decision_options::{DecisionOptions, StageChoice, StageOptions};
use crate::sensors::{channels_of, front_end, set_channels_of};
use mrfault_core::decision::sequential::SequentialSettings;
use mrfault_core::sensors::front_end::{Channel, FrontEnd, SensorSet};
use mrfault_core::sensors::monitor::push_block;
use mrfault_core::sensors::monitor::{PaperMonitor, SensorMonitor};
use mrfault_core::sensors::offline::ChannelColumns;
use mrfault_core::sensors::redundant::{RedundantFrontEnd, RedundantMonitor};
use mrfault_core::sensors::sets::SensorFrontEnd;
use mrfault_core::DecisionStage;
use pyo3::types::{PyAny, PyBytes, PyFloat, PyList};

use crate::arrays::{floor_rows, samples};
use crate::damper::PyMRDamper;
use crate::detect::PyDetection;
use crate::errors::{parameter_error, OrRaise};
use crate::params::{gains_or_default, params_or_default, PyDetectorGains, PyIsolatorParams};
use crate::repr;
use crate::verdict::{alarm_list, verdict_object, PyAlarm};

// The signature below spells the default lag out so that it shows in `help()`.
const _: () = assert!(DEFAULT_LAG == 20);
const _: () = assert!(DEFAULT_EVENT_CAPACITY == 1024);

/// Blocks at least this long run without the GIL (shorter ones are not worth the switch).
const DETACH_MIN_SAMPLES: usize = 1024;

/// What the :class:`Monitor` decided about one sample (``Monitor.update``).
///
/// Attributes
/// ----------
/// t : float
///     Time [s] of the sample described, ``index * dt`` from the first sample.
/// index : int
///     Its index (0 for the first sample given to the monitor).
/// residual : float
///     ``r = K (w_hat' - w_h')`` [1/s], eq (16).
/// smoothed_residual : float
///     The decision stage's regressed signal after its low-pass [1/s], as
///     ``Detection.smoothed_residual`` (NaN where the sample was not taken in).
/// valid : bool
///     Whether the residual's differentiator window was free of dropouts.
/// stiffness, damping : float
///     Estimated fault sizes ``dA`` [-] (NaN while undetermined).
/// verdict : Verdict
///     The verdict.
/// alarm : bool
///     Whether the verdict names a fault.
/// u, u_hat, u_expected : float or None
///     With a damper: the effective voltage the detector assumed, the voltage the damper
///     acts with as the voltage test estimates it (NaN while undetermined), and the one it
///     should act with [V], as ``Detection.u``, ``u_hat``, ``u_expected``; None without.
#[pyclass(module = "mrfault._core", name = "Step", frozen)]
pub struct PyStep {
    #[pyo3(get)]
    t: f64,
    #[pyo3(get)]
    index: u64,
    #[pyo3(get)]
    residual: f64,
    #[pyo3(get)]
    smoothed_residual: f64,
    #[pyo3(get)]
    valid: bool,
    #[pyo3(get)]
    stiffness: f64,
    #[pyo3(get)]
    damping: f64,
    #[pyo3(get)]
    verdict: Py<PyAny>,
    #[pyo3(get)]
    alarm: bool,
    #[pyo3(get)]
    u: Option<f64>,
    #[pyo3(get)]
    u_hat: Option<f64>,
    #[pyo3(get)]
    u_expected: Option<f64>,
}

impl PyStep {
    fn of(py: Python<'_>, step: &MonitorStep, voltage: Option<&ControlledStep>) -> PyResult<Self> {
        let (o, d) = (&step.output, &step.decision);
        Ok(Self {
            t: o.time,
            index: o.index,
            residual: o.residual,
            valid: o.valid,
            stiffness: d.stiffness,
            damping: d.damping,
            verdict: verdict_object(py, d.verdict)?,
            alarm: d.alarm(),
            smoothed_residual: d.smoothed,
            u: voltage.map(|c| c.voltage.u),
            u_hat: voltage.map(|c| c.voltage.u_hat),
            u_expected: voltage.map(|c| c.voltage.u_bar),
        })
    }
}

#[pymethods]
impl PyStep {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Step(t={}, residual={}, valid={}, stiffness={}, damping={}, verdict={}, alarm={})",
            repr::float(py, self.t)?,
            repr::float(py, self.residual)?,
            if self.valid { "True" } else { "False" },
            repr::float(py, self.stiffness)?,
            repr::float(py, self.damping)?,
            self.verdict.bind(py).str()?,
            if self.alarm { "True" } else { "False" },
        ))
    }
}

/// The fault monitor for data-acquisition loops: samples in, decisions out.
///
/// The paper's detector (observer, healthy model, cubic-spline residual, eqs 9-16) feeds
/// a least-squares fault estimator built from the detector's own ``dt``, ``K`` and ``D``
/// (so the two cannot disagree), whose verdicts form alarm events. The decision about
/// sample ``k`` comes ``lag`` samples later. A non-finite sample is a dropout: held, then
/// bridged by interpolation, its residuals flagged invalid and left out of the estimate.
/// Nothing is allocated per sample in the core.
///
/// Parameters
/// ----------
/// params : IsolatorParams, optional
///     The model of the structure; the paper's values if omitted.
/// gains : DetectorGains, optional
///     ``k1, k2, K``; the paper's values if omitted.
/// dt : float, default 1e-3
///     Sampling step [s].
/// lag : int, default 20
///     Samples between an input and its decision, in ``[3, 50]``.
/// memory : float, default 0.3
///     Forgetting time constant [s] of the fault-size least squares.
/// threshold : float or (float, float) or mapping, optional
///     Alarm threshold on ``|dA|``: one number for both kinds, a pair
///     ``(stiffness, damping)``, or a mapping with those keys (``calibrate``'s
///     ``thresholds``). Default 0.025; 0.05 for the accelerometers-only `channels`
///     (their integrated ``x`` carries millimetres of slow error, docs/sensors.md).
/// min_velocity : float, optional
///     Least rms velocity [m/s] over the memory for any estimate. Default 0.01; 0.03
///     for the lab `channels` (``x, phi``: ``v`` derived), 0.05 for accelerometers
///     only.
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
///     (docs/decision-stages.md). The GLR reads `min_velocity` and `warmup` and
///     ignores the sequential test's other options; it takes every sensor set
///     (`channels`, the redundant set's sensor test before it) and no `damper`.
/// false_alarm_interval : float, default 3.15e7
///     ``stage="glr"``: the mean time [s] between false alarms its thresholds guarantee
///     at least (one year by default), > 1.
/// baseline : {"model", "learned"}, default "model"
///     ``stage="glr"``: test against the model, or first learn the building's own
///     healthy sizes from the shaking seen (verdict undetermined until learned) and
///     test for a change of more than 0.01 from them.
/// damper : MRDamper, optional
///     The isolator's semi-active damper (its `params` must be the monitor's): each
///     sample then comes with its commanded voltage, ``update(x, v, phi, u=V)``, the
///     detector runs on the equivalent passive force, and the voltage test's coil
///     (``Verdict.COIL``) and stuck-voltage (``Verdict.STUCK_VOLTAGE``) verdicts are merged
///     with the bearing's on the same sample (docs/mr_damper.md, "Streaming").
/// max_events : int, default 1024
///     Closed alarm events kept, the most recent; older ones are let go and counted
///     (``discarded_events``), so that a monitor running for years holds bounded memory.
///     At most 2**20. Checkpoints and pickles carry the events kept and the open one.
///
/// channels : sequence of str, optional
///     The sensors each sample comes with (docs/sensors.md): ``("x", "v", "phi")`` (the
///     paper's set, the default), ``("x", "phi")`` (lab: ``v`` derived over a centred
///     window, which delays the decisions by ``lookahead`` more samples),
///     ``("x", "a_base", "a_ground")`` (building: ``Phi = -m a_base - c v``),
///     ``("a_base", "a_ground")`` (accelerometers only); add ``"a_floors"`` with
///     `masses` for a building's floors. :meth:`update` then takes them by keyword.
/// masses : sequence of float, optional
///     With ``"a_floors"``: ``[base slab, storey 1, ...]`` [kg], summing to ``params.m``
///     within a relative 1e-6.
/// lookahead : int, optional
///     The lab set's derivative half-window in samples (default 20 ms, at most `lag`).
///
/// Raises
/// ------
/// ParameterError
///     For an option out of its bounds (named, with the bound).
/// InputError
///     For `channels` that are no sensor set, or `masses` that do not fit them.
///
/// Examples
/// --------
/// >>> import mrfault as mf
/// >>> mon = mf.Monitor(dt=1e-3)
/// >>> mon.update(0.0, 0.0, 0.0) is None   # warming up for `lag` samples
/// True
#[pyclass(module = "mrfault._core", name = "Monitor")]
pub struct PyMonitor {
    inner: Engine,
    /// The sensor front end of a monitor built with `channels` other than the paper's.
    front: Option<SensorFrontEnd>,
}

/// The passive monitor, or the controlled one with a damper.
#[allow(clippy::large_enum_variant)] // both are kilobytes, held once in the Python object
enum Engine {
    Passive(Monitor),
    Glr(GlrMonitor),
    Controlled(ControlledMonitor),
    /// The redundant set (load cell and accelerometers) with its sensor test.
    Redundant(RedundantMonitor),
    /// The redundant set with the GLR decision stage.
    GlrRedundant(RedundantMonitor<GlrTest>),
}

/// The passive monitor with the GLR decision stage.
type GlrMonitor =
    Monitor<LyapunovObserver, BoucWenHealthyModel, CubicSplineDifferentiator, GlrTest>;

/// A GLR monitor behind a sensor front end (its checkpoint, kind 7).
type GlrSensorMonitor = SensorMonitor<SensorFrontEnd, GlrTest>;

/// `update` of a redundant-set monitor, with either decision stage.
fn redundant_update<Dc: DecisionStage>(
    py: Python<'_>,
    r: &mut RedundantMonitor<Dc>,
    values: [Option<f64>; 5],
    a_floors: Option<Bound<'_, PyAny>>,
    u: Option<f64>,
) -> PyResult<Option<PyStep>> {
    let channels = set_channels_of(
        py,
        SensorSet::Redundant,
        r.front.floors(),
        values,
        a_floors.as_ref(),
    )?;
    if u.is_some() {
        return Err(parameter_error(
            py,
            "`u`: the redundant set has no control input".into(),
        ));
    }
    let Some(step) = r.update(&channels).or_raise(py)? else {
        return Ok(None);
    };
    Ok(Some(PyStep::of(py, &step, None)?))
}

impl Engine {
    /// The detector (inside whichever monitor).
    fn detector(&self) -> &Detector {
        match self {
            Engine::Passive(m) => m.detector(),
            Engine::Glr(m) => m.detector(),
            Engine::Controlled(c) => c.monitor().detector(),
            Engine::Redundant(r) => r.monitor.detector(),
            Engine::GlrRedundant(r) => r.monitor.detector(),
        }
    }

    /// The (merged) alarm event open now.
    fn open_event(&self) -> Option<&AlarmEvent> {
        match self {
            Engine::Passive(m) => m.open_event(),
            Engine::Glr(m) => m.open_event(),
            Engine::Controlled(c) => c.open_event(),
            Engine::Redundant(r) => r.monitor.open_event(),
            Engine::GlrRedundant(r) => r.monitor.open_event(),
        }
    }

    /// The (merged) closed events kept.
    fn closed_events(&self) -> &EventLog {
        match self {
            Engine::Passive(m) => m.closed_events(),
            Engine::Glr(m) => m.closed_events(),
            Engine::Controlled(c) => c.closed_events(),
            Engine::Redundant(r) => r.monitor.closed_events(),
            Engine::GlrRedundant(r) => r.monitor.closed_events(),
        }
    }

    /// The redundant set's front end, with either stage.
    fn redundant_front(&self) -> Option<&RedundantFrontEnd> {
        match self {
            Engine::Redundant(r) => Some(&r.front),
            Engine::GlrRedundant(r) => Some(&r.front),
            _ => None,
        }
    }

    /// Samples between an input and its decision of a redundant-set monitor.
    fn redundant_lag(&self) -> Option<usize> {
        match self {
            Engine::Redundant(r) => Some(r.lag()),
            Engine::GlrRedundant(r) => Some(r.lag()),
            _ => None,
        }
    }
}

/// Error for a damper-less monitor given no voltage, or the reverse.
fn missing_voltage(py: Python<'_>) -> PyErr {
    parameter_error(
        py,
        "`u`: a Monitor with a `damper` needs the commanded voltage of each sample".into(),
    )
}

/// `threshold` and `min_velocity` as given, else the sensor set's own defaults (the
/// core's rule, [`SensorSet::decision_defaults`], streaming), else the sequential stage's.
fn set_defaults<'py>(
    py: Python<'py>,
    set: Option<SensorSet>,
    threshold: Option<Bound<'py, PyAny>>,
    min_velocity: Option<f64>,
) -> (Option<Bound<'py, PyAny>>, f64) {
    let defaults = set.map(|s| s.decision_defaults(false)).unwrap_or_default();
    let threshold =
        threshold.or_else(|| defaults.threshold.map(|t| PyFloat::new(py, t).into_any()));
    let min_velocity = min_velocity
        .or(defaults.min_velocity)
        .unwrap_or(SequentialSettings::default().min_velocity);
    (threshold, min_velocity)
}

#[pymethods]
impl PyMonitor {
    #[new]
    #[pyo3(signature = (*, params=None, gains=None, dt=1e-3, lag=20, memory=0.3, threshold=None, min_velocity=None, smoothing=3.0, warmup=0.5, confirm=0.05, regression=None, acceleration=None, stage=None, false_alarm_interval=3.15e7, baseline=None, damper=None, max_events=1024, channels=None, masses=None, lookahead=None))]
    // The keywords are spelt out here: `#[pymethods]` takes no macro items, so
    // `with_decision_options!` (decision_options.rs) cannot write them.
    #[allow(clippy::too_many_arguments)] // the stages' keyword options
    fn new<'py>(
        py: Python<'py>,
        params: Option<&Bound<'py, PyIsolatorParams>>,
        gains: Option<&Bound<'py, PyDetectorGains>>,
        dt: f64,
        lag: usize,
        memory: f64,
        threshold: Option<Bound<'py, PyAny>>,
        min_velocity: Option<f64>,
        smoothing: f64,
        warmup: f64,
        confirm: f64,
        regression: Option<String>,
        acceleration: Option<String>,
        stage: Option<String>,
        false_alarm_interval: f64,
        baseline: Option<String>,
        damper: Option<&Bound<'py, PyMRDamper>>,
        max_events: usize,
        channels: Option<Vec<String>>,
        masses: Option<Vec<f64>>,
        lookahead: Option<usize>,
    ) -> PyResult<Self> {
        let params = params_or_default(params);
        let front = match &channels {
            None if masses.is_none() && lookahead.is_none() => None,
            None => {
                return Err(parameter_error(
                    py,
                    "`masses` and `lookahead` need `channels` (the sensor set)".into(),
                ))
            }
            Some(names) => {
                let (set, floors) =
                    SensorSet::from_channels(names.iter().map(String::as_str)).or_raise(py)?;
                if set == SensorSet::Redundant {
                    if damper.is_some() || lookahead.is_some() {
                        return Err(parameter_error(
                            py,
                            "`channels`: the redundant set takes no damper and no lookahead".into(),
                        ));
                    }
                    if floors != masses.is_some() {
                        return Err(crate::errors::to_py_err(
                            py,
                            mrfault_core::Error::Input {
                                name: "masses",
                                problem: "floor accelerations need masses = [base slab, \
                                          storey 1, ...], and masses need a_floors"
                                    .into(),
                            },
                        ));
                    }
                    let (threshold, min_velocity) =
                        set_defaults(py, Some(set), threshold, min_velocity);
                    let options = DecisionOptions {
                        memory,
                        threshold,
                        min_velocity,
                        smoothing,
                        warmup,
                        confirm,
                        regression,
                        acceleration,
                    };
                    let choice = StageOptions {
                        stage: stage.clone(),
                        false_alarm_interval,
                        baseline: baseline.clone(),
                    }
                    .choice(py, &options)?;
                    let settings = options.settings(py)?;
                    let gains = gains_or_default(gains);
                    let front = RedundantFrontEnd::new(
                        dt,
                        &params,
                        lag,
                        masses.as_deref(),
                        false_alarm_interval,
                    )
                    .and_then(|f| f.with_event_capacity(max_events))
                    .or_raise(py)?;
                    let inner = match choice {
                        StageChoice::Sequential => Engine::Redundant(RedundantMonitor::new(
                            front,
                            Monitor::new(&params, &gains, dt, lag, &settings)
                                .and_then(|m| m.with_event_capacity(max_events))
                                .or_raise(py)?,
                        )),
                        StageChoice::Glr(glr) => Engine::GlrRedundant(RedundantMonitor::new(
                            front,
                            Detector::new(&params, &gains, dt, lag)
                                .and_then(|d| GlrMonitor::with_stages(d, &glr))
                                .and_then(|m| m.with_event_capacity(max_events))
                                .or_raise(py)?,
                        )),
                    };
                    return Ok(Self { inner, front: None });
                }
                if set == SensorSet::Paper {
                    None
                } else {
                    let floors = if floors {
                        masses.as_ref().map_or(1, |m| m.len().max(2) - 1)
                    } else {
                        0
                    };
                    Some(front_end(
                        py,
                        set,
                        dt,
                        &params,
                        lag,
                        floors,
                        masses.as_deref(),
                        lookahead,
                    )?)
                }
            }
        };
        if front.is_some() && damper.is_some() {
            return Err(parameter_error(
                py,
                "`channels`: a Monitor with a `damper` takes the paper's set (x, v, phi) only"
                    .into(),
            ));
        }
        let damper = damper.map(|d| *d.get());
        if damper.is_some_and(|d| d.params != params) {
            return Err(parameter_error(
                py,
                "`damper`: its params differ from the monitor's `params`".into(),
            ));
        }
        let (threshold, min_velocity) = set_defaults(
            py,
            front.as_ref().map(SensorFrontEnd::set),
            threshold,
            min_velocity,
        );
        let options = DecisionOptions {
            memory,
            threshold,
            min_velocity,
            smoothing,
            warmup,
            confirm,
            regression,
            acceleration,
        };
        let stage = StageOptions {
            stage,
            false_alarm_interval,
            baseline,
        };
        let choice = stage.choice(py, &options)?;
        let settings = options.settings(py)?;
        let gains = gains_or_default(gains);
        let inner = match (damper, choice) {
            (None, StageChoice::Sequential) => Engine::Passive(
                Monitor::new(&params, &gains, dt, lag, &settings)
                    .and_then(|m| m.with_event_capacity(max_events))
                    .or_raise(py)?,
            ),
            (None, StageChoice::Glr(glr)) => Engine::Glr(
                Detector::new(&params, &gains, dt, lag)
                    .and_then(|d| GlrMonitor::with_stages(d, &glr))
                    .and_then(|m| m.with_event_capacity(max_events))
                    .or_raise(py)?,
            ),
            (Some(_), StageChoice::Glr(_)) => {
                return Err(parameter_error(
                    py,
                    "`stage` = 'glr' does not take a `damper` yet (use stage='sequential')".into(),
                ))
            }
            (Some(d), StageChoice::Sequential) => Engine::Controlled(
                ControlledMonitor::new(
                    &params,
                    &gains,
                    dt,
                    lag,
                    &settings,
                    &d.inner,
                    &VoltageTestSettings::default(),
                )
                .and_then(|m| m.with_event_capacity(max_events))
                .or_raise(py)?,
            ),
        };
        Ok(Self { inner, front })
    }

    /// Samples between an input and its decision (the detector's lag plus the sensor
    /// front end's look-ahead).
    #[getter]
    fn lag(&self) -> usize {
        if let Some(lag) = self.inner.redundant_lag() {
            return lag;
        }
        self.inner.detector().lag() + self.front.as_ref().map_or(0, FrontEnd::lookahead)
    }

    /// The sensor set: ``"paper"``, ``"lab"``, ``"building"`` or ``"accelerometers"``.
    #[getter]
    fn sensor_set(&self) -> &'static str {
        if self.inner.redundant_front().is_some() {
            return SensorSet::Redundant.name();
        }
        self.front.as_ref().map_or("paper", |f| f.set().name())
    }

    /// The sampling step [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.detector().dt()
    }

    /// RK4 steps the observer and healthy model take per sampling interval:
    /// ``ceil(max(k1, k2) dt / 0.5)``, 1 for the paper's gains at 1 kHz, 8 at 100 Hz.
    #[getter]
    fn substeps(&self) -> u32 {
        self.inner.detector().substeps()
    }

    /// Samples taken in since construction or the last reset.
    #[getter]
    fn samples_seen(&self) -> u64 {
        self.inner.detector().samples_seen()
    }

    /// Samples that arrived with a non-finite value (dropouts).
    #[getter]
    fn dropped_samples(&self) -> u64 {
        self.inner.detector().dropped_samples()
    }

    /// The model of the structure it was built with.
    #[getter]
    fn params(&self) -> PyIsolatorParams {
        PyIsolatorParams {
            inner: *self.inner.detector().params(),
        }
    }

    /// The gains it was built with.
    #[getter]
    fn gains(&self) -> PyDetectorGains {
        PyDetectorGains {
            inner: *self.inner.detector().gains(),
        }
    }

    /// The damper it was built with, or None for a passive isolator.
    #[getter]
    fn damper(&self) -> Option<PyMRDamper> {
        match &self.inner {
            Engine::Passive(_)
            | Engine::Glr(_)
            | Engine::Redundant(_)
            | Engine::GlrRedundant(_) => None,
            Engine::Controlled(c) => Some(PyMRDamper {
                inner: *c.damper(),
                params: *c.monitor().detector().params(),
            }),
        }
    }

    /// The alarm events, oldest first: the most recent ``max_events`` closed ones, then
    /// the open one if any (a new list of :class:`Alarm`).
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let events = self.inner.closed_events().iter();
        let mut list = alarm_list(py, events.chain(self.inner.open_event()))?;
        if let Some(front) = self.inner.redundant_front() {
            for a in front.closed_alarms().chain(front.open_alarm()) {
                list.push(PyAlarm::of_sensor(py, a)?);
            }
            list.sort_by(|a, b| a.raised_at().total_cmp(&b.raised_at()));
        }
        PyList::new(py, list)
    }

    /// The alarm thresholds on ``|dA|`` it decides with, ``(stiffness, damping)``; None
    /// with ``stage="glr"``, whose threshold is on a likelihood ratio, not on a size.
    #[getter]
    fn thresholds(&self) -> Option<(f64, f64)> {
        let settings = match &self.inner {
            Engine::Passive(m) => m.decision_stage().settings(),
            Engine::Redundant(r) => r.monitor.decision_stage().settings(),
            Engine::Controlled(c) => c.monitor().decision_stage().settings(),
            Engine::Glr(_) | Engine::GlrRedundant(_) => return None,
        };
        let [k, c] = settings.thresholds;
        Some((k, c))
    }

    /// Change the alarm thresholds in place, from the next sample on: the detector, the
    /// decision stage's state and an open alarm go on (nothing warms up again); a
    /// checkpoint taken afterwards holds the new thresholds.
    ///
    /// Parameters
    /// ----------
    /// threshold : float or (float, float) or mapping
    ///     As the constructor's `threshold`: one number for both kinds, a pair
    ///     ``(stiffness, damping)``, or a mapping with those keys (a calibration's
    ///     ``thresholds``).
    ///
    /// Raises
    /// ------
    /// ParameterError
    ///     For a threshold that is not finite and > 0 (named; the thresholds are then
    ///     unchanged), or with ``stage="glr"``, whose threshold is on a likelihood ratio.
    /// TypeError
    ///     For a `threshold` of none of those forms.
    fn set_thresholds(&mut self, py: Python<'_>, threshold: &Bound<'_, PyAny>) -> PyResult<()> {
        let new = crate::decision_options::thresholds(threshold)?;
        match &mut self.inner {
            Engine::Passive(m) => m.set_thresholds(new).or_raise(py),
            Engine::Controlled(c) => c.set_thresholds(new).or_raise(py),
            Engine::Redundant(r) => r.monitor.set_thresholds(new).or_raise(py),
            Engine::Glr(_) | Engine::GlrRedundant(_) => Err(parameter_error(
                py,
                "`threshold`: stage='glr' decides on a likelihood ratio, it has no size \
                 thresholds to set"
                    .into(),
            )),
        }
    }

    /// How many closed events it keeps at most.
    #[getter]
    fn max_events(&self) -> usize {
        self.inner.closed_events().capacity()
    }

    /// How many closed events were let go to keep ``max_events``.
    #[getter]
    fn discarded_events(&self) -> u64 {
        let sensor = self
            .inner
            .redundant_front()
            .map_or(0, RedundantFrontEnd::let_go);
        self.inner.closed_events().let_go() + sensor
    }

    /// Take in one sample and decide about the sample ``lag`` steps back.
    ///
    /// Parameters
    /// ----------
    /// x : float
    ///     Displacement [m]; a non-finite value is a dropout (bridged, flagged ``valid``).
    /// v : float
    ///     Velocity [m/s].
    /// phi : float
    ///     Restoring force ``Phi`` [N].
    /// u : float, optional
    ///     Control input: with a damper its commanded voltage [V] (required); else the
    ///     passive isolator's, 0 if omitted.
    /// a_base, a_ground : float, optional
    ///     Absolute accelerations of the base slab and the ground [m/s^2], for a monitor
    ///     whose `channels` take them (by keyword: ``update(x=..., a_base=...,
    ///     a_ground=...)``). A channel the monitor's set does not take, or one it takes
    ///     and is not given, is an InputError naming it.
    /// a_floors : sequence of float, optional
    ///     The floors' absolute accelerations [m/s^2], storey 1 first, for a monitor with
    ///     ``"a_floors"`` in its `channels`.
    ///
    /// Returns
    /// -------
    /// Step or None
    ///     The decision about the sample ``lag`` steps back (residual, fault sizes,
    ///     verdict, alarm), or None for the first ``lag`` samples.
    ///
    /// Raises
    /// ------
    /// ParameterError
    ///     If the monitor has a damper and `u` is omitted.
    /// InputError
    ///     If the monitor has a damper and `u` is not finite (nothing is taken in).
    /// SimulationDiverged
    ///     If the detector's states leave their bounds (every later call repeats it until
    ///     :meth:`reset`).
    #[pyo3(signature = (x=None, v=None, phi=None, u=None, *, a_base=None, a_ground=None, a_floors=None))]
    #[allow(clippy::too_many_arguments)] // one keyword per channel
    fn update(
        &mut self,
        py: Python<'_>,
        x: Option<f64>,
        v: Option<f64>,
        phi: Option<f64>,
        u: Option<f64>,
        a_base: Option<f64>,
        a_ground: Option<f64>,
        a_floors: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Option<PyStep>> {
        let values = [x, v, phi, a_base, a_ground];
        match &mut self.inner {
            Engine::Redundant(r) => return redundant_update(py, r, values, a_floors, u),
            Engine::GlrRedundant(r) => return redundant_update(py, r, values, a_floors, u),
            _ => {}
        }
        let sample = match (&mut self.front, values, &a_floors) {
            // The paper's set, the common path: no front end, no channel table.
            (None, [Some(x), Some(v), Some(phi), None, None], None) => Sample::passive(x, v, phi),
            (None, _, _) => {
                // A channel missing or one the paper's set does not take: the error names it.
                let paper = SensorFrontEnd::Paper(mrfault_core::sensors::paper::PaperFrontEnd);
                let channels = channels_of(py, &paper, values, a_floors.as_ref())?;
                Sample::passive(channels.x, channels.v, channels.phi)
            }
            (Some(front), _, _) => {
                let channels = channels_of(py, front, values, a_floors.as_ref())?;
                match front.push(&channels) {
                    Some(sample) => sample,
                    None => return Ok(None),
                }
            }
        };
        let (x, v, phi) = (sample.x, sample.v, sample.phi);
        let (step, voltage) = match &mut self.inner {
            Engine::Passive(m) => {
                let u = u.unwrap_or(0.0);
                let Some(step) = m.update(Sample { x, v, phi, u }).or_raise(py)? else {
                    return Ok(None);
                };
                (step, None)
            }
            Engine::Glr(m) => {
                let u = u.unwrap_or(0.0);
                let Some(step) = m.update(Sample { x, v, phi, u }).or_raise(py)? else {
                    return Ok(None);
                };
                (step, None)
            }
            Engine::Controlled(c) => {
                let u = u.ok_or_else(|| missing_voltage(py))?;
                let Some(step) = c.update(x, v, phi, u).or_raise(py)? else {
                    return Ok(None);
                };
                (step.step, Some(step))
            }
            Engine::Redundant(_) | Engine::GlrRedundant(_) => unreachable!("decided above"),
        };
        Ok(Some(PyStep::of(py, &step, voltage.as_ref())?))
    }

    /// Take in a block of samples, as many calls of :meth:`update` would, bit for bit.
    ///
    /// Parameters
    /// ----------
    /// x, v, phi : array_like, optional
    ///     Displacements [m], velocities [m/s] and restoring forces [N], 1-D, of one
    ///     length; non-finite values are dropouts. The paper's set takes all three
    ///     (positionally or by keyword); another sensor set the ones its `channels` name,
    ///     by keyword (the redundant set ``x, phi, a_base, a_ground``: its sensor alarms
    ///     come among the events, each with its ``sensor``, in the order of
    ///     :attr:`events`).
    /// u : array_like, optional
    ///     With a damper the commanded voltages [V] (required); else the control input,
    ///     zero if omitted; the redundant set takes none (a ParameterError).
    /// a_base, a_ground : array_like, optional
    ///     Absolute accelerations of the base slab and the ground [m/s^2], 1-D, for a
    ///     monitor whose `channels` take them (``update_many(x=..., a_base=...,
    ///     a_ground=...)``).
    /// a_floors : array_like, optional
    ///     The floors' absolute accelerations [m/s^2], 2-D, samples x floors (storey 1
    ///     first), for a monitor with ``"a_floors"`` in its `channels`.
    /// signals : bool, default True
    ///     Whether the result carries the observer's and healthy model's signals
    ///     (``f_hat``, ``y_hat``, ``y_hat_dot``, ``x_h``, ``y_h``, ``w_h``, ``w_hat``,
    ///     ``w_hat_dot``, ``w_h_dot``). False leaves those arrays empty and keeps what a
    ///     data-acquisition loop acts on (``t``, ``residual``, ``smoothed_residual``,
    ///     ``valid``, ``stiffness``, ``damping``, ``verdict``, ``alarm``, the events and,
    ///     with a damper, the voltages): the same decisions, bit for bit, with a fifth of
    ///     the memory traffic per sample (BENCHMARKS.md, "Monitor.update_many").
    ///
    /// Returns
    /// -------
    /// Detection
    ///     The samples decided now (``lag`` fewer than given on a fresh monitor;
    ///     ``res.t`` are their times from the first sample), with the estimates, verdicts
    ///     and the events that changed in the block; with a damper also ``u``, ``u_hat``
    ///     and ``u_expected``. ``len(res)`` counts the samples decided, also when
    ///     ``signals=False`` leaves the signals' arrays empty.
    ///
    /// Raises
    /// ------
    /// InputError
    ///     If the arrays are not 1-D (``a_floors`` not samples x floors) or differ in
    ///     length, or for a channel the monitor's set does not take or one it takes and
    ///     is not given (named; nothing is taken in).
    /// ParameterError
    ///     If the monitor has a damper and `u` is omitted, or `u` is given to the
    ///     redundant set.
    /// SimulationDiverged
    ///     If the detector's states leave their bounds.
    /// TypeError
    ///     If an array is not numeric.
    #[pyo3(signature = (x=None, v=None, phi=None, u=None, *, a_base=None, a_ground=None, a_floors=None, signals=true))]
    #[allow(clippy::too_many_arguments)] // one keyword per channel
    fn update_many(
        &mut self,
        py: Python<'_>,
        x: Option<&Bound<'_, PyAny>>,
        v: Option<&Bound<'_, PyAny>>,
        phi: Option<&Bound<'_, PyAny>>,
        u: Option<&Bound<'_, PyAny>>,
        a_base: Option<&Bound<'_, PyAny>>,
        a_ground: Option<&Bound<'_, PyAny>>,
        a_floors: Option<&Bound<'_, PyAny>>,
        signals: bool,
    ) -> PyResult<PyDetection> {
        let columns = if signals {
            BlockColumns::All
        } else {
            BlockColumns::Decisions
        };
        let given = [x, v, phi, a_base, a_ground];
        if self.inner.redundant_front().is_some() {
            if u.is_some() {
                return Err(parameter_error(
                    py,
                    "`u`: the redundant set has no control input".into(),
                ));
            }
            return self.update_many_redundant(py, given, a_floors, columns);
        }
        if self.front.is_some() {
            return self.update_many_sensors(py, given, a_floors, u, columns);
        }
        let (Some(x), Some(v), Some(phi), None, None, None) =
            (x, v, phi, a_base, a_ground, a_floors)
        else {
            // A channel missing or one the paper's set does not take: the error names it.
            return Err(block_channels(py, SensorSet::Paper, 0, given, a_floors)
                .err()
                .unwrap_or_else(|| {
                    parameter_error(py, "update_many: the paper's set takes x, v, phi".into())
                }));
        };
        let (x, v, phi) = (samples(x, "x")?, samples(v, "v")?, samples(phi, "phi")?);
        let u = u.map(|u| samples(u, "u")).transpose()?;
        let mut out = Detection::for_block(x.len(), columns);
        let detach = x.len() >= DETACH_MIN_SAMPLES;
        let (result, trace) = match &mut self.inner {
            Engine::Passive(monitor) => {
                let u = u.as_deref();
                let mut run = || monitor.update_block_with(&x, &v, &phi, u, &mut out, columns);
                (if detach { py.detach(run) } else { run() }, None)
            }
            Engine::Glr(monitor) => {
                let u = u.as_deref();
                let mut run = || monitor.update_block_with(&x, &v, &phi, u, &mut out, columns);
                (if detach { py.detach(run) } else { run() }, None)
            }
            Engine::Controlled(monitor) => {
                let u = u.ok_or_else(|| missing_voltage(py))?;
                let mut trace = VoltageTrace::default();
                let mut run =
                    || monitor.update_block_with(&x, &v, &phi, &u, &mut out, &mut trace, columns);
                (if detach { py.detach(run) } else { run() }, Some(trace))
            }
            Engine::Redundant(_) | Engine::GlrRedundant(_) => unreachable!("refused above"),
        };
        result.or_raise(py)?;
        match trace {
            Some(trace) => PyDetection::controlled(py, out, trace),
            None => PyDetection::new(py, out),
        }
    }

    /// Back to the freshly constructed state (events forgotten too).
    ///
    /// Parameters
    /// ----------
    /// keep_baseline : bool, default False
    ///     With ``stage="glr", baseline="learned"``: keep the learned baseline, so that
    ///     the next record (the next earthquake) is tested against it from its first
    ///     rows on (the monitor may have been restored from a checkpoint of the earlier
    ///     one); a sensor front end, and the redundant set's sensor test, start afresh.
    ///     Ignored by the other stages.
    #[pyo3(signature = (keep_baseline=false))]
    fn reset(&mut self, keep_baseline: bool) {
        if let Some(front) = &mut self.front {
            front.reset();
        }
        match &mut self.inner {
            Engine::Passive(m) => m.reset(),
            Engine::Glr(m) if keep_baseline => m.start_record(),
            Engine::Glr(m) => m.reset(),
            Engine::Controlled(c) => c.reset(),
            Engine::Redundant(r) => r.reset(),
            Engine::GlrRedundant(r) if keep_baseline => r.start_record(),
            Engine::GlrRedundant(r) => r.reset(),
        }
    }

    /// ``stage="glr", baseline="learned"``: the learned healthy sizes and when they were
    /// learned, ``(stiffness, damping, t)`` (``t`` in seconds of the record they were
    /// learned on, 0 when carried over by ``reset(keep_baseline=True)``), or None while
    /// learning and for the other stages.
    #[getter]
    fn learned_baseline(&self) -> Option<(f64, f64, f64)> {
        match &self.inner {
            Engine::Glr(m) => m.decision_stage().baseline().map(|([s, d], t)| (s, d, t)),
            Engine::GlrRedundant(r) => r
                .monitor
                .decision_stage()
                .baseline()
                .map(|([s, d], t)| (s, d, t)),
            _ => None,
        }
    }

    /// The monitor's complete state as bytes (a versioned, checksummed checkpoint), with
    /// the closed events kept and the open one (and, with ``stage="glr"``, its learned
    /// baseline).
    ///
    /// Returns
    /// -------
    /// bytes
    ///     A checkpoint; :meth:`from_bytes` restores a monitor that continues
    ///     bit-identically (pickle uses the same bytes).
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let bytes = match (&self.inner, &self.front) {
            (Engine::Passive(m), Some(front)) => SensorMonitor::checkpoint(m, front),
            (Engine::Passive(m), None) => m.to_bytes(),
            (Engine::Glr(m), Some(front)) => GlrSensorMonitor::glr_checkpoint(m, front),
            (Engine::Glr(m), None) => m.to_bytes(),
            (Engine::Controlled(c), _) => c.to_bytes(),
            (Engine::Redundant(r), _) => r.to_bytes(),
            (Engine::GlrRedundant(r), _) => r.to_bytes(),
        };
        PyBytes::new(py, &bytes)
    }

    /// A monitor restored from :meth:`to_bytes` (with its damper, if it had one, and its
    /// events). A checkpoint of the previous format version (6) is migrated: its state and
    /// open event are kept (it held no closed events).
    ///
    /// Parameters
    /// ----------
    /// data : bytes
    ///     A checkpoint written by :meth:`to_bytes`.
    ///
    /// Returns
    /// -------
    /// Monitor
    ///     A monitor that continues bit-identically.
    ///
    /// Raises
    /// ------
    /// InputError
    ///     For a foreign, truncated, corrupted or older-version byte string.
    /// ParameterError
    ///     If the stored settings are invalid.
    #[staticmethod]
    fn from_bytes(py: Python<'_>, data: &[u8]) -> PyResult<Self> {
        let (inner, front) = if GlrMonitor::is_glr_checkpoint(data) {
            (
                Engine::Glr(GlrMonitor::from_glr_bytes(data).or_raise(py)?),
                None,
            )
        } else if GlrSensorMonitor::is_glr_checkpoint(data) {
            let restored = GlrSensorMonitor::from_glr_bytes(data).or_raise(py)?;
            (Engine::Glr(restored.monitor), Some(restored.front))
        } else if RedundantMonitor::<GlrTest>::is_glr_checkpoint(data) {
            (
                Engine::GlrRedundant(
                    RedundantMonitor::<GlrTest>::from_glr_bytes(data).or_raise(py)?,
                ),
                None,
            )
        } else if ControlledMonitor::is_checkpoint(data) {
            (
                Engine::Controlled(ControlledMonitor::from_bytes(data).or_raise(py)?),
                None,
            )
        } else if RedundantMonitor::is_checkpoint(data) {
            (
                Engine::Redundant(RedundantMonitor::from_bytes(data).or_raise(py)?),
                None,
            )
        } else if SensorMonitor::is_checkpoint(data) {
            let restored = SensorMonitor::from_bytes(data).or_raise(py)?;
            (Engine::Passive(restored.monitor), Some(restored.front))
        } else {
            (
                Engine::Passive(Monitor::from_bytes(data).or_raise(py)?),
                None,
            )
        };
        Ok(Self { inner, front })
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let bytes = slf.borrow().to_bytes(slf.py());
        Ok((slf.get_type().getattr("from_bytes")?, (bytes,)))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Monitor(dt={}, lag={}, {}samples_seen={}, events={})",
            repr::float(py, self.inner.detector().dt())?,
            self.inner.detector().lag(),
            if matches!(self.inner, Engine::Controlled(_)) {
                "damper=MRDamper(...), "
            } else {
                ""
            },
            self.inner.detector().samples_seen(),
            self.inner.closed_events().len() + usize::from(self.inner.open_event().is_some())
        ))
    }
}

impl PyMonitor {
    /// `update_many` of a sensor-set monitor: the channels through the front end into
    /// buffers made once for the block (none per sample), then the monitor's block path.
    /// `u[i]` goes with the observer's sample that input `i` makes, as `update` pairs them.
    fn update_many_sensors(
        &mut self,
        py: Python<'_>,
        given: [Option<&Bound<'_, PyAny>>; 5],
        a_floors: Option<&Bound<'_, PyAny>>,
        u: Option<&Bound<'_, PyAny>>,
        columns: BlockColumns,
    ) -> PyResult<PyDetection> {
        let Some(front) = &mut self.front else {
            unreachable!("called for a sensor-set monitor only");
        };
        let [x, v, phi, a_base, a_ground, a_floors] =
            block_channels(py, front.set(), front.floors(), given, a_floors)?;
        let n = [&x, &v, &phi, &a_base, &a_ground]
            .into_iter()
            .flatten()
            .map(Vec::len)
            .next()
            .unwrap_or(0);
        let u = u.map(|u| samples(u, "u")).transpose()?;
        if let Some(u) = &u {
            if u.len() != n {
                return Err(crate::errors::to_py_err(
                    py,
                    mrfault_core::Error::Input {
                        name: "u",
                        problem: format!("has {} values, must have {n} ({n} samples)", u.len()),
                    },
                ));
            }
        }
        let channels = ChannelColumns {
            x: x.as_deref(),
            v: v.as_deref(),
            phi: phi.as_deref(),
            a_base: a_base.as_deref(),
            a_ground: a_ground.as_deref(),
            a_floors: a_floors.as_deref(),
        };
        let mut out = Detection::for_block(n, columns);
        let u = u.as_deref();
        let result = match &mut self.inner {
            Engine::Passive(m) => sensor_block(py, front, m, &channels, n, u, &mut out, columns),
            Engine::Glr(m) => sensor_block(py, front, m, &channels, n, u, &mut out, columns),
            // A sensor set is refused at construction with a damper; the redundant set
            // has no separate front end.
            _ => unreachable!("a sensor-set Monitor is a passive one"),
        };
        result.or_raise(py)?;
        PyDetection::new(py, out)
    }
}

impl PyMonitor {
    /// `update_many` of the redundant set: the channels through its front end, sensor
    /// test and monitor in the core's block path; the block's events are the isolator's
    /// and the sensor alarms merged in the order :attr:`events` lists them (by the time
    /// raised, the isolator's first at a tie).
    fn update_many_redundant(
        &mut self,
        py: Python<'_>,
        given: [Option<&Bound<'_, PyAny>>; 5],
        a_floors: Option<&Bound<'_, PyAny>>,
        columns: BlockColumns,
    ) -> PyResult<PyDetection> {
        let floors = match &self.inner.redundant_front() {
            Some(front) => front.floors(),
            None => unreachable!("called for the redundant set only"),
        };
        let [x, v, phi, a_base, a_ground, a_floors] =
            block_channels(py, SensorSet::Redundant, floors, given, a_floors)?;
        let n = [&x, &v, &phi, &a_base, &a_ground]
            .into_iter()
            .flatten()
            .map(Vec::len)
            .next()
            .unwrap_or(0);
        let channels = ChannelColumns {
            x: x.as_deref(),
            v: v.as_deref(),
            phi: phi.as_deref(),
            a_base: a_base.as_deref(),
            a_ground: a_ground.as_deref(),
            a_floors: a_floors.as_deref(),
        };
        let mut out = Detection::for_block(n, columns);
        let mut sensor_alarms = Vec::new();
        let alarms = &mut sensor_alarms;
        let result = match &mut self.inner {
            Engine::Redundant(m) => redundant_block(py, m, &channels, n, &mut out, alarms, columns),
            Engine::GlrRedundant(m) => {
                redundant_block(py, m, &channels, n, &mut out, alarms, columns)
            }
            _ => unreachable!("called for the redundant set only"),
        };
        result.or_raise(py)?;
        let res = PyDetection::new(py, out)?;
        if !sensor_alarms.is_empty() {
            res.merge_sensor_alarms(py, &sensor_alarms)?;
        }
        Ok(res)
    }
}

/// A block of a sensor-set monitor, with either stage: the channels through `front`
/// into buffers made once for the block (none per sample), then `monitor`'s block path.
#[allow(clippy::too_many_arguments)] // the block's inputs and outputs
fn sensor_block<Dc: DecisionStage + Send>(
    py: Python<'_>,
    front: &mut SensorFrontEnd,
    monitor: &mut PaperMonitor<Dc>,
    channels: &ChannelColumns<'_>,
    n: usize,
    u: Option<&[f64]>,
    out: &mut Detection,
    columns: BlockColumns,
) -> mrfault_core::Result<()> {
    let (mut sx, mut sv, mut sphi) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut run = || -> mrfault_core::Result<()> {
        let made = push_block(front, channels, n, [&mut sx, &mut sv, &mut sphi])?;
        // The front end makes no sample for its first `lookahead` inputs since a
        // reset, then one per input: the samples made are the block's last `made`.
        let u = u.map(|u| &u[n - made..]);
        let (x, v, phi) = (&sx[..made], &sv[..made], &sphi[..made]);
        monitor.update_block_with(x, v, phi, u, out, columns)
    };
    if n >= DETACH_MIN_SAMPLES {
        py.detach(run)
    } else {
        run()
    }
}

/// A block of a redundant-set monitor, with either stage, in the core's block path.
fn redundant_block<Dc: DecisionStage + Send>(
    py: Python<'_>,
    monitor: &mut RedundantMonitor<Dc>,
    channels: &ChannelColumns<'_>,
    n: usize,
    out: &mut Detection,
    sensor_alarms: &mut Vec<mrfault_core::sensors::redundant::SensorAlarm>,
    columns: BlockColumns,
) -> mrfault_core::Result<()> {
    let mut run = || monitor.update_block_with(channels, n, out, sensor_alarms, columns);
    if n >= DETACH_MIN_SAMPLES {
        py.detach(run)
    } else {
        run()
    }
}

/// A block's channels for a monitor of `set` with `floors` floors, refusing a missing channel or one the set does not
/// take (naming it, from [`SensorSet::takes`]). `given` are `x, v, phi, a_base, a_ground`
/// as in [`Channel::ALL`]; `a_floors` 2-D, samples x floors, returned row-major.
fn block_channels(
    py: Python<'_>,
    set: SensorSet,
    floors: usize,
    given: [Option<&Bound<'_, PyAny>>; 5],
    a_floors: Option<&Bound<'_, PyAny>>,
) -> PyResult<[Option<Vec<f64>>; 6]> {
    let refuse = |name: &'static str, problem: String| {
        crate::errors::to_py_err(py, mrfault_core::Error::Input { name, problem })
    };
    let mut out: [Option<Vec<f64>>; 6] = Default::default();
    for ((slot, channel), value) in out.iter_mut().zip(Channel::ALL).zip(given) {
        let name = channel.name();
        match (set.takes(channel), value) {
            (true, Some(c)) => *slot = Some(samples(c, name)?),
            (true, None) => {
                return Err(refuse(
                    name,
                    format!("is missing: the {} set takes it", set.name()),
                ))
            }
            (false, Some(_)) => {
                return Err(refuse(
                    name,
                    format!("is not a channel of this monitor's {} set", set.name()),
                ))
            }
            (false, None) => {}
        }
    }
    out[5] = match (floors, a_floors) {
        (0, None) => None,
        (0, Some(_)) => {
            return Err(refuse(
                "a_floors",
                format!(
                    "is not a channel of this monitor's {} set (it has no floors)",
                    set.name()
                ),
            ))
        }
        (n, None) => return Err(refuse("a_floors", format!("is missing: {n} floors"))),
        (n, Some(f)) => Some(floor_rows(f, "a_floors", n)?),
    };
    Ok(out)
}
