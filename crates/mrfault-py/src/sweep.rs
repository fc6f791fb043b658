//! `_sweep`: the core's fused sweep kernel for `mrfault.evaluate` (internal: the public
//! entry is `mf.evaluate`).

use mrfault_core::{
    sweep_with, Dispatch, Error, GlrSettings, ScenarioMetrics, Scoring, SequentialSettings,
    SweepScenario, SweepSetup, SweepStage,
};
use pyo3::prelude::*;

use crate::decision_options::{DecisionOptions, StageChoice, StageOptions};
use crate::errors::{to_py_err, type_error, OrRaise};
use crate::fault::PyFault;
use crate::ground_motion::PyGroundMotion;
use crate::params::{gains_or_default, params_or_default, PyDetectorGains, PyIsolatorParams};
use crate::sensor_noise::PySensorNoise;

/// One scenario as `mrfault.evaluation` writes it: `(plant, fault, noise, onset,
/// duration, window, sustained)`, the plant None for the model, the fault None for a
/// healthy run.
type ScenarioTuple<'py> = (
    Option<Bound<'py, PyIsolatorParams>>,
    Option<Bound<'py, PyFault>>,
    Bound<'py, PySensorNoise>,
    f64,
    f64,
    f64,
    f64,
);

/// A scenario's metrics: `(seconds, detected, delay, kind_right, event_kind_right,
/// false_alarm_events, false_alarm_samples, delta_a_error, residual_rms_ratio, scalar)`.
type MetricsTuple = (
    f64,
    bool,
    f64,
    Option<bool>,
    Option<bool>,
    u64,
    u64,
    f64,
    f64,
    bool,
);

/// Runs scenarios of one record through the fused kernel (simulation at ``dt``, sensors
/// on every sample, ``detect``'s stages and options; an option left None takes the
/// core's default, as ``detect``'s) and returns each one's metrics as
/// ``mrfault.evaluation`` scores them; ``stage``, ``false_alarm_interval`` and ``baseline``
/// choose the decision stage as ``detect``'s do (the GLR's rows in lanes, its test per
/// lane). Raises the first failing scenario's error, as the scalar path would.
#[pyfunction]
#[pyo3(name = "_sweep", signature = (ground_motion, scenarios, *, params=None, gains=None, dt=1e-3, lag=20, memory=None, threshold=None, min_velocity=None, smoothing=None, warmup=None, confirm=None, regression=None, acceleration=None, stage=None, false_alarm_interval=None, baseline=None, threads=None, dispatch=None))]
#[allow(clippy::too_many_arguments)] // detect's keyword options
pub fn sweep<'py>(
    py: Python<'py>,
    ground_motion: &Bound<'py, PyGroundMotion>,
    scenarios: Vec<ScenarioTuple<'py>>,
    params: Option<&Bound<'py, PyIsolatorParams>>,
    gains: Option<&Bound<'py, PyDetectorGains>>,
    dt: f64,
    lag: usize,
    memory: Option<f64>,
    threshold: Option<Bound<'py, PyAny>>,
    min_velocity: Option<f64>,
    smoothing: Option<f64>,
    warmup: Option<f64>,
    confirm: Option<f64>,
    regression: Option<String>,
    acceleration: Option<String>,
    stage: Option<String>,
    false_alarm_interval: Option<f64>,
    baseline: Option<String>,
    threads: Option<usize>,
    dispatch: Option<String>,
) -> PyResult<Vec<MetricsTuple>> {
    // Unset options take the core's defaults, which `detect`'s keywords repeat: the kernel
    // cannot drift from `detect` when a default changes.
    let defaults = SequentialSettings::default();
    let options = DecisionOptions {
        memory: memory.unwrap_or(defaults.memory),
        threshold,
        min_velocity: min_velocity.unwrap_or(defaults.min_velocity),
        smoothing: smoothing.unwrap_or(defaults.smoothing),
        warmup: warmup.unwrap_or(defaults.warmup),
        confirm: confirm.unwrap_or(defaults.confirm),
        regression,
        acceleration,
    };
    let settings = options.settings(py)?;
    let stage = match (StageOptions {
        stage,
        false_alarm_interval: false_alarm_interval
            .unwrap_or(GlrSettings::default().false_alarm_interval),
        baseline,
    })
    .choice(py, &options)?
    {
        StageChoice::Sequential => SweepStage::Sequential,
        StageChoice::Glr(glr) => SweepStage::Glr(glr),
    };
    let dispatch = match dispatch.as_deref() {
        None => Dispatch::best(),
        Some("baseline") => Dispatch::Baseline,
        Some("avx2") => Dispatch::Avx2,
        Some("avx512") => Dispatch::Avx512,
        Some(other) => {
            return Err(type_error(
                "dispatch",
                "'baseline', 'avx2', 'avx512' or None",
                &format!("{other:?}"),
            ))
        }
    };
    let model = params_or_default(params);
    let cases: Vec<SweepScenario> = scenarios
        .iter()
        .map(
            |(plant, fault, noise, onset, duration, window, sustained)| {
                let fault = fault.as_ref().map(|f| f.borrow().inner.clone());
                SweepScenario {
                    plant: plant.as_ref().map_or(model, |p| p.borrow().inner),
                    scoring: Scoring {
                        onset: *onset,
                        duration: *duration,
                        window: *window,
                        sustained: *sustained,
                        warmup: settings.warmup,
                        kind: fault.as_ref().map(|f| f.kind),
                        delta_a: fault.as_ref().map_or(0.0, |f| match &f.profile {
                            mrfault_core::Profile::Step { delta_a, .. } => *delta_a,
                            other => other.max_abs(),
                        }),
                    },
                    fault,
                    noise: noise.borrow().inner,
                }
            },
        )
        .collect();
    let ground = &ground_motion.borrow().inner;
    let setup = SweepSetup {
        ground,
        model,
        gains: gains_or_default(gains),
        lag,
        settings,
        stage,
        dt,
    };
    let results = py
        .detach(|| sweep_with(&setup, &cases, threads, dispatch))
        .or_raise(py)?;
    results
        .into_iter()
        .map(|r| r.map(tuple).map_err(|e: Error| to_py_err(py, e)))
        .collect()
}

fn tuple(m: ScenarioMetrics) -> MetricsTuple {
    (
        m.seconds,
        m.detected,
        m.delay,
        m.kind_right,
        m.event_kind_right,
        m.false_alarm_events,
        m.false_alarm_samples,
        m.delta_a_error,
        m.residual_rms_ratio,
        m.scalar,
    )
}

/// The kernel's dispatch levels this processor has, baseline first.
#[pyfunction]
#[pyo3(name = "_sweep_levels")]
pub fn sweep_levels() -> Vec<&'static str> {
    Dispatch::available()
        .into_iter()
        .map(Dispatch::name)
        .collect()
}
