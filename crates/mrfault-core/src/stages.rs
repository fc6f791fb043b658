//! The seams of the detector: each block of the method is a trait, with the paper's block
//! as the default implementation. The detector is generic over them (monomorphised), so a
//! new isolator model, observer, healthy model, differentiator or decision rule is one new
//! type, and stepping stays allocation-free.
//!
//! ```text
//! sample (x, v, Phi, u) ──> DisturbanceObserver ──f_hat──> HealthyModel ──w_h'──┐
//!        │                                                                      ├─> r = K (w_hat' - w_h')  (16)
//!        └──> IsolatorModel::hysteretic_state ──w_hat──> Differentiator ──w_hat'┘
//!                                                                   r, v, y_hat' ──> DecisionStage
//! ```
//!
//! The observer keeps two states and the healthy model three, integrated together by one
//! RK4 step per sampling interval ([`crate::rk4`]); fixed sizes keep the state on the stack.

use crate::sample::Sample;

/// The isolator's hysteresis: the Bouc-Wen law (3) and the force split (2), with a control
/// input `u` per sample (ignored by a passive isolator).
pub trait IsolatorModel: Copy + std::fmt::Debug {
    /// `w'` without a fault at velocity `v`, state `w` and control `u`, eq (3).
    fn hysteresis_rate(&self, v: f64, w: f64, u: f64) -> f64;
    /// Coefficient of `x` in `Phi`, `alpha0 kappa` [N/m] for eq (2).
    fn elastic_stiffness(&self, u: f64) -> f64;
    /// Coefficient of `w` in `Phi`, `(1 - alpha0) D kappa` [N] for eq (2).
    fn hysteretic_force(&self, u: f64) -> f64;
    /// The restoring force `Phi` at `x`, `v`, `w` under control `u`, eq (2): by default
    /// `elastic_stiffness(u) x + hysteretic_force(u) w`; a device with a viscous part
    /// (the MR damper's `c0(u) v`) adds it.
    #[inline(always)]
    fn restoring_force(&self, x: f64, v: f64, w: f64, u: f64) -> f64 {
        let _ = v;
        self.elastic_stiffness(u) * x + self.hysteretic_force(u) * w
    }
    /// `w` recovered from a measured `x`, `Phi` and `u`: eq (2) inverted.
    fn hysteretic_state(&self, y: &Sample) -> f64;
    /// The bound `|w|` approaches at large amplitude (`w0` for Bouc-Wen).
    fn w_bound(&self) -> f64;
}

/// The seismic disturbance observer: two states from which the force estimate follows.
pub trait DisturbanceObserver: Copy + std::fmt::Debug {
    /// The states at the first sample `y` (the observer's start).
    fn initial_state(&self, y: &Sample) -> [f64; 2];
    /// The seismic force estimate `f_hat` [N] at observer state `s`, eq (11).
    fn force_estimate(&self, s: &[f64; 2], y: &Sample) -> f64;
    /// The observer's rates at state `s` given `f_hat`, eqs (9)-(10).
    fn rates(&self, s: &[f64; 2], f_hat: f64, y: &Sample) -> [f64; 2];
    /// The filtered velocity `y_hat` [m/s] at state `s`.
    fn filtered_velocity(&self, s: &[f64; 2]) -> f64;
    /// The acceleration estimate `y_hat'` [m/s^2] at state `s`, eq (9).
    fn acceleration_estimate(&self, s: &[f64; 2], f_hat: f64, y: &Sample) -> f64;
    /// The fastest decay rate of its error dynamics [1/s]: the integration's sub-steps are
    /// sized from it ([`crate::detector::pipeline`]).
    fn fastest_rate(&self) -> f64;
}

/// The healthy model: the structure without a fault, driven by `f_hat`, three states
/// `[x_h, y_h, w_h]`.
pub trait HealthyModel: Copy + std::fmt::Debug {
    /// The isolator model it simulates.
    type Isolator: IsolatorModel;
    /// The isolator model, to recover `w_hat` from the measurements.
    fn isolator(&self) -> &Self::Isolator;
    /// `[x_h', y_h', w_h']` driven by `f_hat` and the measurement `y`, eqs (13)-(15).
    fn rates(&self, s: &[f64; 3], f_hat: f64, y: &Sample) -> [f64; 3];
    /// The model's hysteresis rate `w_h'` [1/s] at state `s`, eq (15).
    fn hysteresis_rate(&self, s: &[f64; 3], y: &Sample) -> f64;
}

/// Differentiation of the sampled `w_hat` (the paper's cubic spline, eq 16), in a
/// streaming form with a stated lag and an offline form over a whole record, agreeing in
/// the interior to the streaming form's truncation error.
pub trait Differentiator: Copy + std::fmt::Debug {
    /// Samples after `i` that the streaming slope at `i` needs (and before it).
    fn lag(&self) -> usize;
    /// Streaming: the slope at the centre of `window` (`2 lag + 1` samples, the centre
    /// being the sample differentiated).
    fn slope_in_window(&self, window: &[f64]) -> f64;
    /// Streaming start: the slope at sample `i < lag` from every sample seen so far,
    /// `y = w_hat[0..=i + lag]` (at most `2 lag` samples; must not allocate).
    fn slope_near_start(&self, y: &[f64], i: usize) -> f64;
    /// Offline: the slope at every sample of `y` into `slopes` (same length, at least
    /// `2 lag + 1`); `scratch` is a work array of that length.
    fn slopes(&self, y: &[f64], slopes: &mut [f64], scratch: &mut [f64]);
}

/// What the decision stage sees of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DecisionInput {
    /// Residual `r` [1/s], eq (16).
    pub residual: f64,
    /// Whether the residual's differentiator window was free of dropouts.
    pub valid: bool,
    /// Measured velocity `v` [m/s] (after dropout repair).
    pub v: f64,
    /// Measured displacement `x` [m] (after dropout repair): the stiffness regressor of a
    /// stage that integrates the equation instead of differentiating it.
    pub x: f64,
    /// The observer's acceleration estimate `y_hat'` [m/s^2], eq (9).
    pub accel: f64,
    /// Bouc-Wen variable recovered from the measurements, `w_hat` [-] (eq 16).
    pub w_hat: f64,
    /// Its slope from the differentiator, `w_hat'` [1/s].
    pub w_hat_dot: f64,
}

/// What the decision stage concludes at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// Estimated stiffness fault size `dA` [-] (NaN while undetermined).
    pub stiffness: f64,
    /// Estimated damping fault size `dA` [-] (NaN while undetermined).
    pub damping: f64,
    /// Standard errors of the two estimates [-] (NaN while undetermined).
    pub stderr: [f64; 2],
    /// The verdict.
    pub verdict: crate::Verdict,
    /// How long [s] the evidence for the verdict's fault has been accumulating: the alarm's
    /// onset is this long before the sample (0 for a stage without an onset estimate).
    pub since: f64,
    /// The size `dA` of the verdict's kind over its alarm event and its standard error,
    /// for stages that estimate it from the event's own samples (NaN otherwise: the
    /// event then takes the kind's column estimate and `stderr`).
    pub event_size: [f64; 2],
    /// The signal the sizes are regressed from, as the stage smoothed it [1/s]: a
    /// readable residual (NaN for a stage that does not smooth one).
    pub smoothed: f64,
}

impl Decision {
    /// Nothing decided yet.
    pub const UNDETERMINED: Decision = Decision {
        stiffness: f64::NAN,
        damping: f64::NAN,
        stderr: [f64::NAN; 2],
        verdict: crate::Verdict::Undetermined,
        since: 0.0,
        event_size: [f64::NAN; 2],
        smoothed: f64::NAN,
    };

    /// Whether the verdict raises an alarm (an isolator's fault, or a sensor's where a
    /// redundant sensor set merges its verdicts in).
    pub fn alarm(&self) -> bool {
        self.verdict.is_alarm()
    }
}

/// What the decision stage is built from: fixed by the detector that feeds it, so the two
/// cannot disagree on `dt`, `K` or `D`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecisionContext {
    /// Sampling step [s].
    pub dt: f64,
    /// Residual weight `K` of eq (16).
    pub k_residual: f64,
    /// Yield displacement `D` [m].
    pub d: f64,
    /// The isolator parameters the detector was built with (the hysteresis law a decision
    /// stage may evaluate on the measured `w_hat`).
    pub params: crate::IsolatorParams,
}

/// From residuals to decisions, sample by sample.
pub trait DecisionStage: Clone + std::fmt::Debug {
    /// Its settings (thresholds, memories).
    type Settings: Copy + std::fmt::Debug;
    /// A stage for residuals of the detector described by `context`.
    fn build(settings: &Self::Settings, context: &DecisionContext) -> crate::Result<Self>;
    /// Takes in one sample's residual and regressors; returns the decision up to it.
    fn decide(&mut self, input: &DecisionInput) -> Decision;
    /// Forgets everything.
    fn reset(&mut self);
}
