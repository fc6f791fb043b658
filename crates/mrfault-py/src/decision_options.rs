//! The keyword options of the sequential decision stage, shared by `Monitor` and `detect`.

use mrfault_core::{Acceleration, Baseline, GlrSettings, Regression, SequentialSettings};
use pyo3::prelude::*;
use pyo3::types::{PyMapping, PyString};

use crate::errors::{parameter_error, real, type_error, type_name};

/// The decision options exactly as a caller wrote them.
pub(crate) struct DecisionOptions<'py> {
    pub memory: f64,
    /// `None` for the default, 0.025 for both kinds.
    pub threshold: Option<Bound<'py, PyAny>>,
    pub min_velocity: f64,
    pub smoothing: f64,
    pub warmup: f64,
    pub confirm: f64,
    /// `None` for the default, `"equation-error"`.
    pub regression: Option<String>,
    /// `None` for the default, `"velocity"`.
    pub acceleration: Option<String>,
}

/// Which decision stage, with the GLR's own options.
#[derive(Clone, Copy)]
pub(crate) enum StageChoice {
    /// Today's smoothed equation error and sequential test (`stage="sequential"`).
    Sequential,
    /// The window-limited GLR on the integrated equation (`stage="glr"`).
    Glr(GlrSettings),
}

/// `stage`, `false_alarm_interval` and `baseline` as a caller wrote them, with the
/// sequential options' `min_velocity` and `warmup`, which both stages read.
pub(crate) fn stage_choice(
    py: Python<'_>,
    stage: Option<&str>,
    false_alarm_interval: f64,
    baseline: Option<&str>,
    options: &DecisionOptions<'_>,
) -> PyResult<StageChoice> {
    let baseline = match baseline.unwrap_or("model") {
        "model" => Baseline::Model,
        "learned" => Baseline::Learned,
        other => {
            return Err(parameter_error(
                py,
                format!("`baseline` = {other:?} is not one of 'model', 'learned'"),
            ))
        }
    };
    match stage.unwrap_or(DEFAULT_STAGE) {
        "sequential" => {
            if baseline != Baseline::Model {
                return Err(parameter_error(
                    py,
                    "`baseline` = 'learned' needs stage='glr' (the sequential test tests against the model only)".into(),
                ));
            }
            Ok(StageChoice::Sequential)
        }
        "glr" => Ok(StageChoice::Glr(GlrSettings {
            false_alarm_interval,
            min_velocity: options.min_velocity,
            warmup: options.warmup,
            baseline,
        })),
        other => Err(parameter_error(
            py,
            format!("`stage` = {other:?} is not one of 'glr', 'sequential'"),
        )),
    }
}

/// The stage when `stage` is omitted.
pub(crate) const DEFAULT_STAGE: &str = "sequential";

impl DecisionOptions<'_> {
    /// The core's settings; the numbers' bounds are checked by the core itself.
    pub fn settings(&self, py: Python<'_>) -> PyResult<SequentialSettings> {
        Ok(SequentialSettings {
            memory: self.memory,
            thresholds: match &self.threshold {
                Some(threshold) => thresholds(threshold)?,
                None => SequentialSettings::default().thresholds,
            },
            min_velocity: self.min_velocity,
            smoothing: self.smoothing,
            warmup: self.warmup,
            confirm: self.confirm,
            regression: regression(py, self.regression.as_deref().unwrap_or("equation-error"))?,
            acceleration: acceleration(py, self.acceleration.as_deref().unwrap_or("velocity"))?,
        })
    }
}

/// `threshold`: one number for both kinds, a pair `(stiffness, damping)`, or a mapping
/// with the keys `"stiffness"` and `"damping"` (as a calibration's `thresholds`).
pub(crate) fn thresholds(obj: &Bound<'_, PyAny>) -> PyResult<[f64; 2]> {
    const EXPECTED: &str =
        "a real number, a pair (stiffness, damping) or a mapping with keys 'stiffness' and 'damping'";
    if let Ok(value) = obj.extract::<f64>() {
        return Ok([value, value]);
    }
    if obj.is_instance_of::<PyString>() {
        return Err(type_error("threshold", EXPECTED, &type_name(obj)));
    }
    if let Ok(mapping) = obj.cast::<PyMapping>() {
        let get = |key: &str| -> PyResult<f64> {
            let item = mapping
                .get_item(key)
                .map_err(|_| type_error("threshold", EXPECTED, "a mapping without that key"))?;
            real(&item, &format!("threshold[{key:?}]"))
        };
        return Ok([get("stiffness")?, get("damping")?]);
    }
    if let Ok((s, d)) = obj.extract::<(Bound<'_, PyAny>, Bound<'_, PyAny>)>() {
        return Ok([real(&s, "threshold[0]")?, real(&d, "threshold[1]")?]);
    }
    Err(type_error("threshold", EXPECTED, &type_name(obj)))
}

/// `regression`: `"equation-error"` (default) or `"paper"`.
fn regression(py: Python<'_>, name: &str) -> PyResult<Regression> {
    match name {
        "equation-error" => Ok(Regression::EquationError),
        "paper" => Ok(Regression::Paper),
        other => Err(parameter_error(
            py,
            format!("`regression` = {other:?} is not one of 'equation-error', 'paper'"),
        )),
    }
}

/// `acceleration`: `"velocity"` (default) or `"observer"`.
fn acceleration(py: Python<'_>, name: &str) -> PyResult<Acceleration> {
    match name {
        "velocity" => Ok(Acceleration::Velocity),
        "observer" => Ok(Acceleration::Observer),
        other => Err(parameter_error(
            py,
            format!("`acceleration` = {other:?} is not one of 'velocity', 'observer'"),
        )),
    }
}
