//! The monitor's decision stage for real sensors: a smoothed equation-error regression for
//! the fault sizes, then a sequential test that raises, names and clears alarms.
//! See docs/method.md, section 7, for the derivation and the figures.
//!
//! **Equation error.** The fault enters the Bouc-Wen law additively (eqs 7-8): with the
//! measured `w_hat` (eq 16),
//!
//! ```text
//! w_hat' = h(v, w_hat) / D + dA_s v / D + dA_d v' / D,   h the healthy law of eq (3),
//! e = K (w_hat' - h(v, w_hat) / D) = theta_s K v / D + theta_d K v' / D.
//! ```
//!
//! `v'` is the derivative of the smoothed measured velocity (the low-pass's derivative
//! filter, [`Acceleration::Velocity`]), or the observer's `y_hat'` (eq 9,
//! [`Acceleration::Observer`]), which at 100 Hz is 8 % off the plant's acceleration
//! (driven by inputs linear between samples) and then lets a damping fault leak into the
//! stiffness estimate (-0.074 against -0.002 at 1 kHz on El Centro 270).
//!
//! The paper's residual `r = K (w_hat' - w_h')` compares against the healthy model's own
//! `w_h` instead, which drifts away from the plant's `w` while a fault lasts (the
//! hysteresis remembers it); that drift leaks into the other kind's estimate and biases
//! both. `e` has no memory: it is the paper's residual with the healthy model's hysteresis
//! term re-evaluated on the measured state. [`Regression::Paper`] keeps the paper's `r`.
//!
//! **Smoothing.** `e` and the two regressors pass through the same second-order
//! Butterworth low-pass ([`crate::decision::lowpass`]): the regression survives any linear filter,
//! the noise that differentiation amplified does not. The cut-off (default 3 Hz) sits
//! well above an isolated building's 0.3-0.5 Hz and far below the Nyquist rate of a
//! 200 Hz accelerograph, where the spline derivative of the force noise lives. A higher
//! cut-off smears a fault's onset less (its transient lasts about `1 / cut-off`) but lets
//! more noise through, and more so at low rates: with 1 kN force noise at 200 Hz, 3 Hz
//! gave no false alarm in 18 healthy runs, 6 Hz four, 10 Hz nine (benches/eval_noise.py).
//! Smoothing the acceleration regressor too is what keeps a damping fault's size: a raw
//! acceleration (the observer's `y_hat'` carries the velocity noise amplified by `k1`,
//! 0.7 m/s^2 rms for 1 mm/s) halves the estimate (errors in variables).
//!
//! **Sizes.** The weighted least squares with exponential forgetting of
//! [`crate::FaultEstimator`] on the smoothed signals (memory default 0.3 s).
//!
//! **Sequential test.** One CUSUM on the larger size in units of its kind's threshold,
//! `m = max(|theta_s| / h_s, |theta_d| / h_d)`, bounded above (Page's test with a
//! ceiling, so that it forgets a long fault as fast as it noticed it), with Page's
//! reference half-way between no fault (`m = 0`) and the threshold (`m = 1`):
//!
//! ```text
//! g <- min(confirm, max(0, g + (m - 1/2) dt))
//! ```
//!
//! When `g` leaves zero (a candidate onset `t0`), a second least squares starts from
//! nothing and takes in only the samples from `t0 + 0.3 / cut-off` on (past the
//! low-pass's onset smear, see [`SMEAR_PERIODS`]); the alarm rises when `g` reaches its
//! ceiling *and* this onset-anchored estimate `theta*` (over at least a quarter period of
//! the cut-off) exceeds its threshold, and clears when `g` returns to zero.
//! Why the half-way reference: the forgetting estimate of a fault at twice the threshold
//! takes `ln 2` memories to reach the threshold, and with `m - 1` the CUSUM only starts
//! then (0.6 s for `dA = -0.05`, measured); with `m - 1/2` it starts at a quarter of the
//! fault's size, and the anchored fit, which sees the whole size at once, decides.
//! The kind is the larger of `|theta*_k| / h_k`. Why a second estimate: the forgetting
//! estimate mixes samples from before and after the onset, and a least squares fitted to
//! a step of one kind leaks into the other kind's size for about one memory (a damping
//! fault's stiffness estimate swings to 1.5 times the damping size in the first 0.2 s);
//! `theta*` sees after-onset samples only. The onset reported is `t0`. An alarm also needs
//! `theta*` of its kind to exceed three of its standard errors: when the shaking fades,
//! the estimates' noise outgrows a fixed threshold. And a new alarm needs the building to
//! move: an rms smoothed velocity over the anchored fit of at least
//! [`ALARM_EXCITATION`] times `min_velocity` (more at sampling steps above
//! [`EXCITATION_REFERENCE_DT`]); below it, over a velocity reversal, the short fit's
//! misfit understates its own noise.
//!
//! **Warm-up.** No verdict until the estimate has been determined (the building moving,
//! see [`crate::EstimatorSettings::min_velocity`]) for `warmup` seconds: the first fraction
//! of a second of shaking carries too little excitation to weigh the noise against.

use serde::{Deserialize, Serialize};

use crate::decision::estimator::{EstimatorSettings, EstimatorSnapshot, FaultEstimator};
use crate::decision::lowpass::{ButterworthLowPass, FilterStates, NOISE_BANDWIDTH_PER_CUTOFF};
use crate::decision::verdict::Verdict;
use crate::error::{check_param, Result};
use crate::lane::Real;
use crate::model::bouc_wen::BoucWen;
use crate::stages::{Decision, DecisionContext, DecisionInput, DecisionStage};

/// How many times the other kind's size (in threshold units) the named kind's must be,
/// in the onset-anchored estimate, to raise or re-name an alarm. 2: measured on the
/// bundled records, a damping fault's anchored stiffness size stays below half its
/// damping size from about 0.2 s after the onset on.
const KIND_DOMINANCE: f64 = 2.0;

/// Standard errors an estimate must exceed, besides its threshold, to count against the
/// test: 3, a two-sided 0.3 % chance per independent stretch for a Gaussian estimate.
const SIGNIFICANCE: f64 = 3.0;

/// Page's reference for the CUSUM, in threshold units: half-way between no fault and a
/// fault at the threshold (see the module docs).
const CUSUM_REFERENCE: f64 = 0.5;

/// Periods of the smoothing cut-off after the candidate onset whose samples the
/// onset-anchored fit leaves out (0.3: 0.1 s at 3 Hz, about the low-pass's rise time).
/// In them the smoothed signal still mixes in the pre-onset samples while the regressors
/// have none of the fault's gating: a damping fault starting at a velocity reversal
/// showed an anchored stiffness size of +0.8 there (Loma Prieta 000), holding the alarm
/// back for 1.5 s until the fit outgrew it.
pub const SMEAR_PERIODS: f64 = 0.3;

/// Periods of the smoothing cut-off the onset-anchored fit must span, after the smear,
/// before it may raise an alarm (0.25: 0.083 s at 3 Hz). Measured on benches/eval_noise.py
/// (6 records, 3 seeds, 1 kHz and 200 Hz): 0.2 to 0.3 and a smear of 0.08-0.12 s all
/// name every first alarm right; shorter anchored fits name damping faults stiffness.
const ANCHOR_PERIODS: f64 = 0.25;

/// rms smoothed velocity over the anchored fit, in units of `min_velocity`, below which
/// no new alarm is raised (5: 0.05 m/s with the defaults), at sampling steps up to
/// [`EXCITATION_REFERENCE_DT`]. Measured: the false alarms of 1 h of healthy noisy runs
/// per rate (the bundled records, vertical ones too) all came from fits over 0.015-0.035
/// m/s rms; real faults were first raised at 0.15-1.35 m/s.
pub const ALARM_EXCITATION: f64 = 5.0;

/// The sampling step [s] above which the excitation floor grows as `sqrt(dt)`: a size
/// estimate's noise is about `f_c sqrt(dt) sigma / v_rms` (fewer samples per memory), so
/// equal noise needs `v_rms` in proportion to `sqrt(dt)`. 5 ms (200 Hz), the coarsest step
/// the floor of 5 `min_velocity` was measured clean at; at 100 Hz it gives 0.071 m/s,
/// which took the 4 false alarms of 1 h of healthy noisy runs at 0.05 m/s to none.
pub const EXCITATION_REFERENCE_DT: f64 = 5e-3;

/// Memories after an alarm's onset from which the forgetting estimate counts as settled
/// (within `e^-2`, 14 %, of a step's size).
const SETTLE_MEMORIES: f64 = 2.0;

/// A settled forgetting estimate counts towards the event's size while within this
/// fraction of the anchored estimate: on the plateau of the fault, not in the decay after
/// it ends (which leaves the band within about 0.3 memories).
const PLATEAU_BAND: f64 = 0.25;

/// What the fault sizes are regressed from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Regression {
    /// `e = K (w_hat' - h(v, w_hat) / D)`, the hysteresis law on the measured state (the
    /// default; see the module docs).
    EquationError,
    /// The paper's residual `r = K (w_hat' - w_h')`, eq (16).
    Paper,
}

/// Where the damping regressor's acceleration `v'` comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Acceleration {
    /// The derivative of the smoothed measured velocity (the low-pass's derivative
    /// filter, [`ButterworthLowPass::derivative`]): exact to the filter's band at any
    /// rate (the default).
    Velocity,
    /// The observer's `y_hat'` (eq 9), smoothed: driven by inputs linear between samples,
    /// it is 8 % rms off the plant's acceleration at 100 Hz (0.2 % at 1 kHz).
    Observer,
}

/// Settings of the [`SequentialTest`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SequentialSettings {
    /// Forgetting time constant of the least squares [s], > 0.
    pub memory: f64,
    /// Alarm thresholds `h` on `|dA|`, `[stiffness, damping]`, each > 0.
    pub thresholds: [f64; 2],
    /// Least rms velocity [m/s] over the memory for any estimate, >= 0.
    pub min_velocity: f64,
    /// Low-pass cut-off [Hz] of the smoothing, > 0 and below the Nyquist rate.
    pub smoothing: f64,
    /// Seconds of determined estimates before the first verdict, >= 0.
    pub warmup: f64,
    /// The CUSUM's ceiling [s]: how long a size at 1.5 times its threshold takes to raise
    /// an alarm, and a size back at zero to clear it (twice as long). > 0.
    pub confirm: f64,
    /// What the sizes are regressed from.
    pub regression: Regression,
    /// Where the acceleration regressor comes from.
    pub acceleration: Acceleration,
}

impl Default for SequentialSettings {
    /// Memory 0.3 s, thresholds 0.025 (half the smallest fault the field cares about,
    /// `|dA| = 0.05`; healthy noisy runs on real records stay below about 0.01 after the
    /// warm-up), min velocity 0.01 m/s, smoothing 3 Hz, warm-up 0.5 s, confirm 0.05 s,
    /// equation-error regression. Measured in docs/method.md.
    fn default() -> Self {
        Self {
            memory: 0.3,
            thresholds: [0.025, 0.025],
            min_velocity: 0.01,
            smoothing: 3.0,
            warmup: 0.5,
            confirm: 0.05,
            regression: Regression::EquationError,
            acceleration: Acceleration::Velocity,
        }
    }
}

impl SequentialSettings {
    /// Checks the settings that do not depend on the sampling step.
    pub fn validate(&self) -> Result<()> {
        self.estimator_settings().validate()?;
        check_param(
            "threshold (damping)",
            self.thresholds[1],
            |v| v > 0.0,
            "> 0",
        )?;
        check_param("warmup", self.warmup, |v| v >= 0.0, ">= 0 [s]")?;
        check_param("confirm", self.confirm, |v| v > 0.0, "> 0 [s]")?;
        Ok(())
    }

    fn estimator_settings(&self) -> EstimatorSettings {
        EstimatorSettings {
            memory: self.memory,
            threshold: self.thresholds[0],
            min_velocity: self.min_velocity,
        }
    }
}

/// Smoothed equation-error regression + a bounded CUSUM with an onset-anchored fit (see the
/// module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SequentialTest {
    settings: SequentialSettings,
    dt: f64,
    /// `sqrt` of the smoothed misfit's integral time scale in samples: the least squares'
    /// white-misfit standard errors times this.
    stderr_scale: f64,
    /// The square of the least rms smoothed velocity [m/s] over the anchored fit for a
    /// new alarm.
    alarm_velocity2: f64,
    /// Per-step constants of the test, from the settings (computed once, not per
    /// sample): the smear [s] (`SMEAR_PERIODS / smoothing`), the anchored fit's least
    /// span past it [s] (`ANCHOR_PERIODS / smoothing`) and the settling time [s]
    /// (`SETTLE_MEMORIES memory`).
    smear: f64,
    anchor_span: f64,
    settle: f64,
    smoothing: Smoothing<f64>,
    estimator: FaultEstimator,
    state: SequentialState,
}

/// The evolving part of a [`SequentialTest`] besides its filters and estimator.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub(crate) struct SequentialState {
    /// The CUSUM statistic `g` [s].
    cusum: f64,
    /// Seconds since `g` last left zero.
    rising: f64,
    /// The onset-anchored least squares since then: `[P_ss, P_sd, P_dd]`, `[q_s, q_d]`,
    /// the weighted sum of squares of the regressed signal and the sample count.
    anchored_p: [f64; 3],
    anchored_q: [f64; 2],
    anchored_rr: f64,
    anchored_n: f64,
    /// Sum of the squared smoothed velocity over the anchored fit [m^2/s^2].
    anchored_v2: f64,
    /// Its estimate `theta*` and standard errors (NaN until determined).
    anchored: [f64; 2],
    anchored_stderr: [f64; 2],
    /// Sum and count of the forgetting estimates over the raised alarm's settled,
    /// in-fault samples (see [`SequentialTest::event_size`]).
    settled_sum: [f64; 2],
    settled_n: f64,
    /// The raised alarm's kind: 0 none, 1 stiffness, 2 damping.
    alarm: u8,
    /// Seconds of determined estimates in a row.
    determined_for: f64,
}

/// Everything a checkpoint keeps of a [`SequentialTest`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct SequentialSnapshot {
    pub(crate) filters: FilterStates,
    pub(crate) estimator: EstimatorSnapshot,
    pub(crate) state: SequentialState,
}

impl SequentialSnapshot {
    /// Whether every stored number is finite (a corrupted checkpoint is refused).
    pub(crate) fn is_finite(&self) -> bool {
        let s = &self.state;
        self.filters.0.iter().flatten().all(|v| v.is_finite())
            && self.estimator.is_finite()
            && [
                s.cusum,
                s.rising,
                s.determined_for,
                s.anchored_rr,
                s.anchored_n,
                s.anchored_v2,
                s.settled_n,
            ]
            .iter()
            .chain(&s.anchored_p)
            .chain(&s.anchored_q)
            .chain(&s.settled_sum)
            .all(|v| v.is_finite())
            && s.alarm <= 2
    }
}

impl SequentialTest {
    /// The stage for samples `context.dt` apart from a detector with `K`, `D` and the
    /// isolator parameters of `context`.
    pub fn new(settings: &SequentialSettings, context: &DecisionContext) -> Result<Self> {
        settings.validate()?;
        let dt = context.dt;
        let filter = ButterworthLowPass::new("smoothing", settings.smoothing, dt)?;
        let accel_filter = match settings.acceleration {
            Acceleration::Velocity => {
                ButterworthLowPass::derivative("smoothing", settings.smoothing, dt)?
            }
            Acceleration::Observer => filter,
        };
        let correlated_samples = 1.0 / (2.0 * NOISE_BANDWIDTH_PER_CUTOFF * settings.smoothing * dt);
        let alarm_velocity = ALARM_EXCITATION
            * settings.min_velocity
            * (dt / EXCITATION_REFERENCE_DT).sqrt().max(1.0);
        Ok(Self {
            settings: *settings,
            dt,
            smoothing: Smoothing {
                k_residual: context.k_residual,
                law: BoucWen::new(&context.params),
                regression: settings.regression,
                acceleration: settings.acceleration,
                filters: [filter, filter, accel_filter],
            },
            stderr_scale: correlated_samples.max(1.0).sqrt(),
            smear: SMEAR_PERIODS / settings.smoothing,
            anchor_span: ANCHOR_PERIODS / settings.smoothing,
            settle: SETTLE_MEMORIES * settings.memory,
            alarm_velocity2: alarm_velocity * alarm_velocity,
            estimator: FaultEstimator::new(
                &settings.estimator_settings(),
                context.k_residual,
                context.d,
                dt,
            )?,
            state: SequentialState::default(),
        })
    }

    /// Its settings.
    pub fn settings(&self) -> &SequentialSettings {
        &self.settings
    }

    /// Decides with the alarm thresholds `[stiffness, damping]` from the next sample on,
    /// keeping every state: the filters, the least squares, the CUSUM and a raised alarm
    /// (an operator changing a threshold during an aftershock keeps the open alarm). The
    /// CUSUM, in units of the thresholds, goes on with the new ones.
    ///
    /// Errors: `Parameter` naming `threshold (stiffness)` or `threshold (damping)`
    /// when it is not finite and > 0; the thresholds are unchanged then.
    pub fn set_thresholds(&mut self, thresholds: [f64; 2]) -> Result<()> {
        check_param("threshold (stiffness)", thresholds[0], |v| v > 0.0, "> 0")?;
        check_param("threshold (damping)", thresholds[1], |v| v > 0.0, "> 0")?;
        self.settings.thresholds = thresholds;
        // The estimator's own verdict uses the stiffness threshold (as `new` builds it).
        self.estimator.set_threshold(thresholds[0]);
        Ok(())
    }

    /// Its linear part (the smoothing and the forgetting least squares) from rest in the
    /// number type `T`, for the sweep kernel's lanes: the kernel runs these in lanes and
    /// [`SequentialTest::decide_estimated`] per lane.
    pub(crate) fn linear_part_at_rest<T: Real>(&self) -> (Smoothing<T>, FaultEstimator<T>) {
        let s = &self.smoothing;
        (
            Smoothing {
                k_residual: s.k_residual,
                law: BoucWen::splat(&s.law),
                regression: s.regression,
                acceleration: s.acceleration,
                filters: s.filters.map(|f| f.at_rest()),
            },
            self.estimator.at_rest(),
        )
    }

    pub(crate) fn snapshot(&self) -> SequentialSnapshot {
        SequentialSnapshot {
            filters: FilterStates([
                self.smoothing.filters[0].state(),
                self.smoothing.filters[1].state(),
                self.smoothing.filters[2].state(),
            ]),
            estimator: self.estimator.snapshot(),
            state: self.state,
        }
    }

    pub(crate) fn restore(&mut self, snapshot: &SequentialSnapshot) {
        for (filter, state) in self.smoothing.filters.iter_mut().zip(snapshot.filters.0) {
            filter.set_state(state);
        }
        self.estimator.restore(&snapshot.estimator);
        self.state = snapshot.state;
    }

    /// One step of the test for the sizes `theta` and the sample's weighted regressors
    /// and regressed signal (as the forgetting least squares took them in).
    #[inline(always)]
    fn test(&mut self, theta: [f64; 2], phi: [f64; 2], e: f64, weight: f64, v: f64) {
        let h = self.settings.thresholds;
        let ceiling = self.settings.confirm;
        let m = (theta[0].abs() / h[0]).max(theta[1].abs() / h[1]);
        let s = &mut self.state;
        if s.cusum <= 0.0 {
            s.rising = 0.0;
            s.anchored_p = [0.0; 3];
            s.anchored_q = [0.0; 2];
            s.anchored_rr = 0.0;
            s.anchored_n = 0.0;
            s.anchored_v2 = 0.0;
            s.anchored = [f64::NAN; 2];
            s.anchored_stderr = [f64::NAN; 2];
            s.settled_sum = [0.0; 2];
            s.settled_n = 0.0;
        } else {
            s.rising += self.dt;
        }
        s.cusum = (s.cusum + (m - CUSUM_REFERENCE) * self.dt).clamp(0.0, ceiling);
        if s.cusum <= 0.0 {
            s.alarm = 0;
            return;
        }
        let smear = self.smear;
        if s.rising >= smear {
            s.anchored_p[0] += weight * phi[0] * phi[0];
            s.anchored_p[1] += weight * phi[0] * phi[1];
            s.anchored_p[2] += weight * phi[1] * phi[1];
            s.anchored_q[0] += weight * phi[0] * e;
            s.anchored_q[1] += weight * phi[1] * e;
            s.anchored_rr += weight * e * e;
            s.anchored_n += 1.0;
            s.anchored_v2 += v * v;
        }
        let (p, q) = (s.anchored_p, s.anchored_q);
        let det = p[0] * p[2] - p[1] * p[1];
        // Too few samples since the smear to tell the kinds apart (none at all before
        // it): no new alarm (a raised one keeps its kind). Same collinearity floor as the
        // estimator's.
        if !(det > 1e-9 * p[0] * p[2]) {
            return;
        }
        let anchored = [
            (p[2] * q[0] - p[1] * q[1]) / det,
            (p[0] * q[1] - p[1] * q[0]) / det,
        ];
        // Standard errors as the estimator's: weighted misfit per degree of freedom times
        // P^-1, times the smoothed misfit's correlation length in samples.
        let misfit = (s.anchored_rr - anchored[0] * q[0] - anchored[1] * q[1]).max(0.0);
        let sigma2 = misfit / (s.anchored_n - 2.0).max(1.0);
        s.anchored = anchored;
        s.anchored_stderr = [
            (sigma2 * p[2] / det).sqrt() * self.stderr_scale,
            (sigma2 * p[0] / det).sqrt() * self.stderr_scale,
        ];
        // A new alarm also waits until the anchored fit spans a quarter period of the
        // cut-off past the smear: shorter fits named damping faults stiffness.
        let anchored_long_enough = s.rising - smear >= self.anchor_span;
        // Whether the anchored estimate may raise or re-name an alarm at all; only then is
        // it weighed (most samples with `g` above zero are below the ceiling).
        if s.alarm != 0 || (s.cusum >= ceiling && anchored_long_enough) {
            let ratio = [anchored[0].abs() / h[0], anchored[1].abs() / h[1]];
            let (larger, smaller) = (ratio[0].max(ratio[1]), ratio[0].min(ratio[1]));
            let named = usize::from(ratio[1] > ratio[0]);
            // The kind only once one clearly dominates: raising an alarm of the wrong kind
            // and revising it later is worse for an operator than raising it a little
            // later. And only for a significant size: when the shaking fades the
            // estimate's noise outgrows any fixed threshold, and a size within its noise
            // is no evidence.
            let clear = s.anchored_v2 >= self.alarm_velocity2 * s.anchored_n
                && larger >= 1.0
                && larger >= KIND_DOMINANCE * smaller
                && anchored[named].abs() >= SIGNIFICANCE * s.anchored_stderr[named];
            if clear {
                // A raised alarm follows the anchored estimate's kind as evidence accrues.
                s.alarm = if named == 1 { 2 } else { 1 };
            }
        }
        if s.alarm != 0 && s.rising >= self.settle {
            let k = usize::from(s.alarm - 1);
            if (theta[k] - s.anchored[k]).abs() <= PLATEAU_BAND * s.anchored[k].abs() {
                s.settled_sum[0] += theta[0];
                s.settled_sum[1] += theta[1];
                s.settled_n += 1.0;
            }
        }
    }
}

impl DecisionStage for SequentialTest {
    type Settings = SequentialSettings;

    fn build(settings: &SequentialSettings, context: &DecisionContext) -> Result<Self> {
        Self::new(settings, context)
    }

    /// A sample flagged invalid (its differentiator window touched a dropout) is not taken
    /// in: the filters, the estimate and the test hold.
    #[inline]
    fn decide(&mut self, input: &DecisionInput) -> Decision {
        if !input.valid {
            return self.held();
        }
        let [e, v, accel] = self.smoothing.smooth(
            input.w_hat_dot,
            input.residual,
            input.v,
            input.w_hat,
            input.accel,
        );
        // The detector hands over finite values only; should one slip through, the sample
        // is skipped like an invalid one (as `FaultEstimator::update` refuses it).
        if !(e.is_finite() && v.is_finite() && accel.is_finite()) {
            return self.held();
        }
        // The least squares' solution straight, as the sweep's lanes take it: the test
        // reads its sizes and standard errors, never the estimator's own verdict.
        let mean_v2 = self.estimator.take_in(e, v, accel);
        let solution = self.estimator.solve(mean_v2);
        let sizes = solution.determined.then_some(EstimatedSizes {
            theta: solution.theta,
            stderr: solution.stderr,
        });
        let weight = self.estimator.last_weight();
        self.decide_estimated(e, v, accel, sizes, weight)
    }

    fn reset(&mut self) {
        for filter in &mut self.smoothing.filters {
            filter.reset();
        }
        self.estimator.reset();
        self.state = SequentialState::default();
    }
}

/// The regressed signal and its three filters in the number type `T` (`f64`, or one
/// test per lane of [`crate::lane::F64x8`], sharing the settings and the model).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Smoothing<T> {
    k_residual: f64,
    /// The model's hysteresis law (3), for the equation error.
    law: BoucWen<T>,
    regression: Regression,
    acceleration: Acceleration,
    /// Filters of the regressed signal, `v` and the acceleration (the derivative filter of
    /// `v`, or the low-pass of `y_hat'`).
    filters: [ButterworthLowPass<T>; 3],
}

impl<T: Real> Smoothing<T> {
    /// The smoothed regressed signal `e`, velocity and acceleration of one valid sample:
    /// its `w_hat'`, residual `r` (16), measured `v`, `w_hat` and the observer's `y_hat'`.
    #[inline(always)]
    pub(crate) fn smooth(
        &mut self,
        w_hat_dot: T,
        residual: T,
        v: T,
        w_hat: T,
        y_hat_dot: T,
    ) -> [T; 3] {
        let regressed = match self.regression {
            Regression::EquationError => {
                T::splat(self.k_residual) * (w_hat_dot - self.law.rate(v, w_hat))
            }
            Regression::Paper => residual,
        };
        [
            self.filters[0].apply(regressed),
            self.filters[1].apply(v),
            self.filters[2].apply(match self.acceleration {
                Acceleration::Velocity => v,
                Acceleration::Observer => y_hat_dot,
            }),
        ]
    }
}

/// A determined estimate's sizes and their (white-misfit) standard errors: all the test
/// reads of the forgetting least squares' solution (of a [`crate::FaultEstimate`], whose
/// verdict only says whether it is determined).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EstimatedSizes {
    /// `[stiffness, damping]`.
    pub(crate) theta: [f64; 2],
    pub(crate) stderr: [f64; 2],
}

impl SequentialTest {
    /// The rest of [`DecisionStage::decide`] once the smoothed signals `e`, `v`, `accel`
    /// have been taken in and given the estimate's `sizes` (`None`: undetermined) with the
    /// sample's `weight`: the warm-up, the test and the verdict. The sweep kernel runs the
    /// filters and the estimator in lanes (`crate::sweep::kernel`) and calls this per
    /// lane.
    #[inline(always)]
    pub(crate) fn decide_estimated(
        &mut self,
        e: f64,
        v: f64,
        accel: f64,
        sizes: Option<EstimatedSizes>,
        weight: f64,
    ) -> Decision {
        let Some(sizes) = sizes else {
            self.state = SequentialState::default();
            return Decision {
                smoothed: e,
                ..Decision::UNDETERMINED
            };
        };
        self.state.determined_for += self.dt;
        let stderr = sizes.stderr.map(|s| s * self.stderr_scale);
        let mut decision = Decision {
            stiffness: sizes.theta[0],
            damping: sizes.theta[1],
            stderr,
            verdict: Verdict::Undetermined,
            since: 0.0,
            event_size: [f64::NAN; 2],
            smoothed: e,
        };
        if self.state.determined_for < self.settings.warmup {
            return decision;
        }
        let phi = [
            self.estimator.k_over_d() * v,
            self.estimator.k_over_d() * accel,
        ];
        self.test(sizes.theta, phi, e, weight, v);
        self.decide_kind(&mut decision);
        decision
    }

    /// The verdict from the raised alarm, with its onset.
    #[inline(always)]
    fn decide_kind(&self, decision: &mut Decision) {
        let s = &self.state;
        decision.verdict = match s.alarm {
            1 => Verdict::Stiffness,
            2 => Verdict::Damping,
            _ => Verdict::Healthy,
        };
        if s.alarm != 0 {
            decision.since = s.rising;
            decision.event_size = self.event_size(usize::from(s.alarm - 1));
        }
    }

    /// The raised alarm's size of kind `k` and its standard error: the mean of the
    /// forgetting estimate over the alarm's samples from two memories after its onset on
    /// (settled) while it stays within 25 % of the onset-anchored estimate (the fault's
    /// plateau), or, before there is any, the onset-anchored estimate. Why not the anchored estimate
    /// throughout: once the fault ends, the alarm holds for a memory or so while the
    /// forgetting estimate decays, and those fault-free samples would dilute it (a -0.1
    /// fault of 10 s was sized -0.094, its interval missing the truth). The standard error
    /// is the anchored one, the spread of a least-squares fit over the whole event.
    fn event_size(&self, k: usize) -> [f64; 2] {
        let s = &self.state;
        let size = if s.settled_n > 0.0 {
            s.settled_sum[k] / s.settled_n
        } else {
            s.anchored[k]
        };
        [size, s.anchored_stderr[k]]
    }

    /// The decision as it stands, nothing new taken in.
    fn held(&self) -> Decision {
        let estimate = self.estimator.estimate();
        if estimate.verdict == Verdict::Undetermined {
            return Decision::UNDETERMINED;
        }
        let mut decision = Decision {
            stiffness: estimate.stiffness,
            damping: estimate.damping,
            stderr: estimate.stderr.map(|s| s * self.stderr_scale),
            verdict: Verdict::Undetermined,
            since: 0.0,
            event_size: [f64::NAN; 2],
            smoothed: f64::NAN,
        };
        if self.state.determined_for >= self.settings.warmup {
            self.decide_kind(&mut decision);
        }
        decision
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lane::{F64x8, LANES};
    use crate::{DetectorGains, IsolatorParams};

    /// A deterministic noise in [-1, 1) (a 64-bit LCG's top bits).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 * 2f64.powi(-52) - 1.0
        }
    }

    fn bits(d: &Decision) -> [u64; 9] {
        [
            d.stiffness,
            d.damping,
            d.stderr[0],
            d.stderr[1],
            d.since,
            d.event_size[0],
            d.event_size[1],
            d.smoothed,
            f64::from(d.verdict.code()),
        ]
        .map(f64::to_bits)
    }

    /// Eight lanes of a shaking isolator (0.5 Hz, rising then fading), lane `l` with a
    /// step fault of its own kind and size from 6 s on and its own noise: every sample's
    /// decision from the linear part in lanes ([`F64x8`]) + `decide_estimated` equals
    /// `SequentialTest::decide`'s, bit for bit, for both regressions and acceleration
    /// sources.
    #[test]
    fn the_linear_part_in_lanes_decides_as_the_scalar_stage() {
        let params = IsolatorParams::default();
        let gains = DetectorGains::default();
        let dt = 1e-3;
        let context = DecisionContext {
            dt,
            k_residual: gains.k_residual,
            d: params.d,
            params,
        };
        let law = BoucWen::new(&params);
        for (regression, acceleration) in [
            (Regression::EquationError, Acceleration::Velocity),
            (Regression::Paper, Acceleration::Observer),
        ] {
            let settings = SequentialSettings {
                regression,
                acceleration,
                ..SequentialSettings::default()
            };
            let fresh = SequentialTest::new(&settings, &context).unwrap();
            let mut scalar: [SequentialTest; LANES] = std::array::from_fn(|_| fresh.clone());
            let mut tails: [SequentialTest; LANES] = std::array::from_fn(|_| fresh.clone());
            let (mut smoothing, mut estimator) = fresh.linear_part_at_rest::<F64x8>();
            let mut noise = Lcg(7);
            let mut w = [0.0; LANES];
            let (mut alarms, mut undetermined) = (0, 0);
            for i in 0..12_000 {
                let t = i as f64 * dt;
                let envelope = (t / 3.0).min(1.0) * (-(t - 8.0).max(0.0) / 2.0).exp();
                let omega = 2.0 * std::f64::consts::PI * 0.5;
                let mut input = [DecisionInput::default(); LANES];
                for l in 0..LANES {
                    let v = 0.3 * envelope * (omega * t).sin() + 1e-3 * noise.next();
                    let accel = 0.3 * envelope * omega * (omega * t).cos();
                    let size = if t >= 6.0 { 0.02 * l as f64 } else { 0.0 };
                    let fault = if l % 2 == 0 { size * v } else { size * accel } / params.d;
                    let w_dot = law.rate(v, w[l]) + fault;
                    input[l] = DecisionInput {
                        residual: gains.k_residual * fault + 0.1 * noise.next(),
                        valid: true,
                        v,
                        x: 0.0,
                        accel,
                        w_hat: w[l],
                        w_hat_dot: w_dot + 0.05 * noise.next(),
                    };
                    w[l] += w_dot * dt;
                }
                let field = |f: fn(&DecisionInput) -> f64| F64x8::from_fn(|l| f(&input[l]));
                let [e, v, accel] = smoothing.smooth(
                    field(|d| d.w_hat_dot),
                    field(|d| d.residual),
                    field(|d| d.v),
                    field(|d| d.w_hat),
                    field(|d| d.accel),
                );
                let mean_v2 = estimator.take_in(e, v, accel);
                let solution = estimator.solve(mean_v2);
                let weight = estimator.last_weight();
                for l in 0..LANES {
                    assert!(e[l].is_finite() && v[l].is_finite() && accel[l].is_finite());
                    let want = scalar[l].decide(&input[l]);
                    let sizes = solution.determined.0[l].then(|| EstimatedSizes {
                        theta: solution.theta.map(|t| t[l]),
                        stderr: solution.stderr.map(|s| s[l]),
                    });
                    let got = tails[l].decide_estimated(e[l], v[l], accel[l], sizes, weight[l]);
                    assert_eq!(bits(&got), bits(&want), "{regression:?}, lane {l}, t {t}");
                    alarms += usize::from(want.verdict.is_fault());
                    undetermined += usize::from(want.verdict == Verdict::Undetermined);
                }
            }
            // The run must reach every branch that matters: warm-up, healthy and alarms.
            assert!(
                alarms > 1000 && undetermined > 100,
                "{alarms} {undetermined}"
            );
        }
    }
}
