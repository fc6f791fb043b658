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
fn stage_choice(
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

/// `stage`, `false_alarm_interval` and `baseline` exactly as a caller wrote them.
pub(crate) struct StageOptions {
    /// `None` for [`DEFAULT_STAGE`].
    pub stage: Option<String>,
    pub false_alarm_interval: f64,
    /// `None` for `"model"`.
    pub baseline: Option<String>,
}

impl StageOptions {
    /// The stage chosen, reading the sequential `options` both stages share.
    pub fn choice(&self, py: Python<'_>, options: &DecisionOptions<'_>) -> PyResult<StageChoice> {
        stage_choice(
            py,
            self.stage.as_deref(),
            self.false_alarm_interval,
            self.baseline.as_deref(),
            options,
        )
    }
}

/// A `#[pyfunction]` with the decision stage's keyword options, stated once here.
///
/// PyO3 reads a function's keywords from its own `#[pyo3(signature = ...)]` and its own
/// parameter list and has no way to group several into one argument, so each function
/// taking the options would repeat eleven of each. This macro writes both: the caller
/// gives the signature's and the parameters' head and tail, and the names of the
/// bindings its body receives (a [`DecisionOptions`], and with `staged` a
/// [`StageOptions`]). `sequential` adds the sequential test's eight options
/// (`memory` ... `acceleration`), `staged` those and the stage's three (`stage`,
/// `false_alarm_interval`, `baseline`).
///
/// Not for methods: `#[pymethods]` refuses macro items (its error: "macros cannot be
/// used as items in `#[pymethods]` impl blocks"), so `Monitor.__new__`, alone in its
/// `impl` block's signature, spells the keywords out and builds the same two structs.
macro_rules! with_decision_options {
    (
        $(#[$attr:meta])*
        signature = ($($head:tt)*) + $kind:ident $(+ ($($tail:tt)*))?;
        $vis:vis fn $name:ident($($params:tt)*) + $options:ident $(, $stage:ident)?
            $(+ ($($tail_params:tt)*))? -> $ret:ty $body:block
    ) => {
        $crate::decision_options::with_decision_options!(@$kind
            [$(#[$attr])*] [$($head)*] [$($($tail)*)?]
            [$vis fn $name] [$($params)*] [$options $(, $stage)?] [$($($tail_params)*)?]
            [$ret] $body
        );
    };
    (@sequential [$(#[$attr:meta])*] [$($head:tt)*] [$($tail:tt)*] [$vis:vis fn $name:ident]
        [$($params:tt)*] [$options:ident] [$($tail_params:tt)*] [$ret:ty] $body:block
    ) => {
        $(#[$attr])*
        #[pyo3(signature = ($($head)*, memory=0.3, threshold=None, min_velocity=0.01, smoothing=3.0, warmup=0.5, confirm=0.05, regression=None, acceleration=None, $($tail)*))]
        $vis fn $name(
            $($params)*,
            memory: f64,
            threshold: Option<Bound<'_, PyAny>>,
            min_velocity: f64,
            smoothing: f64,
            warmup: f64,
            confirm: f64,
            regression: Option<String>,
            acceleration: Option<String>,
            $($tail_params)*
        ) -> $ret {
            let $options = $crate::decision_options::DecisionOptions {
                memory,
                threshold,
                min_velocity,
                smoothing,
                warmup,
                confirm,
                regression,
                acceleration,
            };
            $body
        }
    };
    (@staged [$(#[$attr:meta])*] [$($head:tt)*] [$($tail:tt)*] [$vis:vis fn $name:ident]
        [$($params:tt)*] [$options:ident, $stage:ident] [$($tail_params:tt)*] [$ret:ty]
        $body:block
    ) => {
        // The sequential options, then the stage's three, bound before the caller's body.
        $crate::decision_options::with_decision_options!(@sequential [$(#[$attr])*]
            [$($head)*] [stage=None, false_alarm_interval=3.15e7, baseline=None, $($tail)*]
            [$vis fn $name] [$($params)*] [$options]
            [stage: Option<String>, false_alarm_interval: f64, baseline: Option<String>,
                $($tail_params)*]
            [$ret] {
                let $stage = $crate::decision_options::StageOptions {
                    stage,
                    false_alarm_interval,
                    baseline,
                };
                $body
            }
        );
    };
}
pub(crate) use with_decision_options;
