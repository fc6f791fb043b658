//! Beyond the paper (docs/method.md §7): from the residual to a fault estimate and a decision.
//!
//! The paper observes that the residual tracks the fault's size: a stiffness fault adds
//! `dA v / D` to `w'` and a damping fault `dA v' / D`, so, with `r = K (w_hat' - w_h')`,
//!
//! ```text
//! r ≈ theta_s phi_s + theta_d phi_d,   phi_s = K v / D,   phi_d = K v' / D,
//! ```
//!
//! where `theta_s`, `theta_d` are the stiffness and damping fault sizes `dA`. The velocity
//! `v` is measured; the acceleration `v'` is the observer's estimate `y_hat'` (eq 9, which
//! the paper notes "is an estimation of x''"). Both sizes follow by least squares with
//! exponential forgetting (time constant `memory`): per sample, with `l = exp(-dt/memory)`,
//!
//! ```text
//! P <- l P + w phi phi^T,   q <- l q + w phi r,   theta = P^-1 q,
//! ```
//!
//! weighted by `w = 1 / (mean v^2 over the memory + min_velocity^2)`: the residual's
//! healthy floor grows with the shaking, so each epoch of the memory counts alike instead
//! of the strongest one dominating (which would make the estimate lag far behind a fault
//! that begins as the shaking decays, as in the paper's El Centro experiment).
//!
//! Dividing by the regressors' energy normalises away the excitation: `theta` is a fault
//! size in the units of `dA`, comparable across earthquakes, where the raw residual grows
//! with the shaking. For harmonic motion `v` and `v'` are in quadrature, so the two
//! regressors are nearly orthogonal and the 2x2 system well conditioned; when the building
//! barely moves (`P` small) there is nothing to estimate from and no decision is made.
//!
//! The decision: an alarm when `|theta_s|` or `|theta_d|` exceeds `threshold`, the kind
//! being the larger of the two in units of the threshold.

use serde::{Deserialize, Serialize};

use crate::decision::verdict::Verdict;
use crate::error::{check_param, Error, Result};
use crate::lane::Real;
use crate::stages::{Decision, DecisionContext, DecisionInput, DecisionStage};

/// What the estimator concludes at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FaultEstimate {
    /// Estimated stiffness fault size `dA` [-] (NaN while not excited enough).
    pub stiffness: f64,
    /// Estimated damping fault size `dA` [-] (NaN while not excited enough).
    pub damping: f64,
    /// Standard errors of `[stiffness, damping]` from the weighted least squares, as if the
    /// residual's misfit were white (it is not: correlated over a few ms, so these are
    /// optimistic by the square root of its correlation length in samples).
    pub stderr: [f64; 2],
    /// The verdict (threshold rule, see the module docs).
    pub verdict: Verdict,
}

/// Settings of the estimator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EstimatorSettings {
    /// Forgetting time constant [s]: how far back the least squares look, and so about
    /// how long a fault takes to be estimated in full. > 0.
    pub memory: f64,
    /// Fault size `|dA|` above which the verdict is a fault. > 0.
    pub threshold: f64,
    /// Least rms velocity [m/s] over the memory for any verdict: below it the residual's
    /// floor dominates and the estimate is undetermined. >= 0.
    pub min_velocity: f64,
}

impl Default for EstimatorSettings {
    /// `memory = 1 s` (a few isolation periods), `threshold = 0.1` (half the paper's
    /// dA = 0.2; healthy synthetic quakes give |theta_s| up to about 0.04 and |theta_d|
    /// up to 0.003), `min_velocity = 0.01 m/s` (a barely felt motion).
    fn default() -> Self {
        Self {
            memory: 1.0,
            threshold: 0.1,
            min_velocity: 0.01,
        }
    }
}

impl EstimatorSettings {
    /// Checks every setting.
    pub fn validate(&self) -> Result<()> {
        check_param("memory", self.memory, |v| v > 0.0, "> 0 [s]")?;
        check_param("threshold", self.threshold, |v| v > 0.0, "> 0")?;
        check_param(
            "min_velocity",
            self.min_velocity,
            |v| v >= 0.0,
            ">= 0 [m/s]",
        )?;
        Ok(())
    }
}

/// Streaming least-squares fault estimator fed with the residual and its regressors, in
/// the number type `T` (`f64`, or one estimator per lane of [`crate::lane::F64x8`],
/// sharing the settings).
#[derive(Debug, Clone, PartialEq)]
pub struct FaultEstimator<T = f64> {
    settings: EstimatorSettings,
    /// `K / D`, the regressors' scale.
    k_over_d: f64,
    forget: f64,
    /// `[P_ss, P_sd, P_dd]`, `[q_s, q_d]` (weighted, see the module docs), the
    /// forgetting-weighted count of samples and sum of `v^2`.
    p: [T; 3],
    q: [T; 2],
    weight: T,
    v2: T,
    /// Forgetting- and weight-weighted sum of `r^2`, for the standard errors.
    rr: T,
    /// The weight of the last sample taken in, `1 / (v2 / weight + min_velocity^2)`: a
    /// function of the state kept so that the decision stage does not divide twice more.
    last_w: T,
}

/// The least squares' solution in the number type `T`, computed whether or not it is
/// determined (so that lanes need no branch); only `determined` lanes are meaningful.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Solution<T: Real> {
    /// Whether the building moved enough and the regressors are not collinear.
    pub(crate) determined: T::Mask,
    /// `[stiffness, damping]`.
    pub(crate) theta: [T; 2],
    /// Their white-misfit standard errors.
    pub(crate) stderr: [T; 2],
}

impl<T: Real> FaultEstimator<T> {
    /// The same estimator from nothing, in the number type `U`.
    pub(crate) fn at_rest<U: Real>(&self) -> FaultEstimator<U> {
        let zero = U::splat(0.0);
        FaultEstimator {
            settings: self.settings,
            k_over_d: self.k_over_d,
            forget: self.forget,
            p: [zero; 3],
            q: [zero; 2],
            weight: zero,
            v2: zero,
            rr: zero,
            last_w: weight_of(zero, zero, self.settings.min_velocity),
        }
    }

    /// `K / D`, the scale of the regressors `K v / D`, `K v' / D`.
    pub(crate) fn k_over_d(&self) -> f64 {
        self.k_over_d
    }

    /// The weight the last sample was taken in with (see the module docs).
    #[inline(always)]
    pub(crate) fn last_weight(&self) -> T {
        self.last_w
    }

    /// Takes in the residual `r` of a sample with velocity `v` and acceleration `accel`
    /// (finite: the caller checks); returns the mean `v^2` over the memory.
    #[inline(always)]
    pub(crate) fn take_in(&mut self, r: T, v: T, accel: T) -> T {
        let (phi_s, phi_d) = (T::splat(self.k_over_d) * v, T::splat(self.k_over_d) * accel);
        let l = T::splat(self.forget);
        self.weight = l * self.weight + 1.0;
        self.v2 = l * self.v2 + v * v;
        // Weight 1 / (mean v^2 over the memory + min_velocity^2): the residual's healthy
        // floor grows with the shaking, so strong epochs are no more reliable than weak
        // ones; without it the estimate is an energy-weighted average of dA over the
        // memory and lags far behind a fault that starts as the shaking decays.
        let mean_v2 = self.v2 / self.weight;
        let w = weight_from_mean(mean_v2, self.settings.min_velocity);
        self.last_w = w;
        self.p = [
            l * self.p[0] + w * phi_s * phi_s,
            l * self.p[1] + w * phi_s * phi_d,
            l * self.p[2] + w * phi_d * phi_d,
        ];
        self.q = [l * self.q[0] + w * phi_s * r, l * self.q[1] + w * phi_d * r];
        self.rr = l * self.rr + w * r * r;
        mean_v2
    }

    /// The sizes and standard errors from what has been taken in, `mean_v2 = v2 / weight`.
    #[inline(always)]
    pub(crate) fn solve(&self, mean_v2: T) -> Solution<T> {
        let [p0, p1, p2] = self.p;
        let [q0, q1] = self.q;
        let zero = T::splat(0.0);
        let det = p0 * p2 - p1 * p1;
        // Undetermined while the building barely moves, or for nearly collinear regressors
        // (a pure drift, or no acceleration at all): the two kinds cannot be told apart.
        // 1e-9 of the product of the energies is far below anything seismic motion gives
        // (their correlation is at most 0.99995 there). `&`, not `&&`: no short cut.
        let determined = self.weight.gt(zero)
            & mean_v2.sqrt().ge(T::splat(self.settings.min_velocity))
            & mean_v2.ne(zero)
            & det.gt(T::splat(1e-9) * p0 * p2);
        let stiffness = (p2 * q0 - p1 * q1) / det;
        let damping = (p0 * q1 - p1 * q0) / det;
        // Weighted misfit per degree of freedom (two estimated sizes), then the
        // least-squares covariance sigma^2 P^-1.
        let misfit = (self.rr - stiffness * q0 - damping * q1).max(zero);
        let sigma2 = misfit / (self.weight - 2.0).max(T::splat(1.0));
        Solution {
            determined,
            theta: [stiffness, damping],
            stderr: [(sigma2 * p2 / det).sqrt(), (sigma2 * p0 / det).sqrt()],
        }
    }
}

/// The evolving part of a [`FaultEstimator`], for checkpoints.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct EstimatorSnapshot {
    pub(crate) p: [f64; 3],
    pub(crate) q: [f64; 2],
    pub(crate) weight: f64,
    pub(crate) v2: f64,
    pub(crate) rr: f64,
}

impl EstimatorSnapshot {
    /// Whether every stored number is finite (a corrupted checkpoint is refused).
    pub(crate) fn is_finite(&self) -> bool {
        let scalars = [self.weight, self.v2, self.rr];
        self.p
            .iter()
            .chain(&self.q)
            .chain(&scalars)
            .all(|v| v.is_finite())
    }
}

impl FaultEstimator {
    /// An estimator for residuals weighted by `k_residual` (the `K` of eq 16), yield
    /// displacement `d` [m] and samples `dt` [s] apart.
    pub fn new(settings: &EstimatorSettings, k_residual: f64, d: f64, dt: f64) -> Result<Self> {
        settings.validate()?;
        check_param("K", k_residual, |v| v > 0.0, "> 0")?;
        check_param("D", d, |v| v > 0.0, "> 0")?;
        crate::model::params::check_dt(dt)?;
        Ok(Self {
            settings: *settings,
            k_over_d: k_residual / d,
            forget: (-dt / settings.memory).exp(),
            p: [0.0; 3],
            q: [0.0; 2],
            weight: 0.0,
            v2: 0.0,
            rr: 0.0,
            last_w: weight_of(0.0, 0.0, settings.min_velocity),
        })
    }

    /// Forgets everything.
    pub fn reset(&mut self) {
        self.p = [0.0; 3];
        self.q = [0.0; 2];
        self.weight = 0.0;
        self.v2 = 0.0;
        self.rr = 0.0;
        self.last_w = weight_of(0.0, 0.0, self.settings.min_velocity);
    }

    /// Its settings.
    pub fn settings(&self) -> &EstimatorSettings {
        &self.settings
    }

    /// The verdict's threshold from now on (checked by the caller: finite and > 0).
    pub(crate) fn set_threshold(&mut self, threshold: f64) {
        self.settings.threshold = threshold;
    }

    /// Everything that evolves.
    pub(crate) fn snapshot(&self) -> EstimatorSnapshot {
        EstimatorSnapshot {
            p: self.p,
            q: self.q,
            weight: self.weight,
            v2: self.v2,
            rr: self.rr,
        }
    }

    /// Puts back what [`FaultEstimator::snapshot`] took.
    pub(crate) fn restore(&mut self, s: &EstimatorSnapshot) {
        self.p = s.p;
        self.q = s.q;
        self.weight = s.weight;
        self.v2 = s.v2;
        self.rr = s.rr;
        self.last_w = weight_of(s.v2, s.weight, self.settings.min_velocity);
    }

    /// Takes in the residual `r` [1/s] of a sample with velocity `v` [m/s] and acceleration
    /// estimate `accel` [m/s^2]; returns the estimate over the memory up to it.
    #[inline]
    pub fn update(&mut self, r: f64, v: f64, accel: f64) -> Result<FaultEstimate> {
        for (name, value) in [("residual", r), ("v", v), ("accel", accel)] {
            if !value.is_finite() {
                return Err(Error::Input {
                    name,
                    problem: format!("is {value}, must be finite"),
                });
            }
        }
        let mean_v2 = self.take_in(r, v, accel);
        Ok(self.estimate_with(mean_v2))
    }

    /// The estimate from what has been taken in so far.
    pub fn estimate(&self) -> FaultEstimate {
        self.estimate_with(self.v2 / self.weight)
    }

    /// [`FaultEstimator::estimate`] with `mean_v2 = v2 / weight` already computed.
    #[inline(always)]
    fn estimate_with(&self, mean_v2: f64) -> FaultEstimate {
        let solution = self.solve(mean_v2);
        if !solution.determined {
            return FaultEstimate {
                stiffness: f64::NAN,
                damping: f64::NAN,
                stderr: [f64::NAN; 2],
                verdict: Verdict::Undetermined,
            };
        }
        let [stiffness, damping] = solution.theta;
        let threshold = self.settings.threshold;
        let verdict = if stiffness.abs().max(damping.abs()) <= threshold {
            Verdict::Healthy
        } else if stiffness.abs() >= damping.abs() {
            Verdict::Stiffness
        } else {
            Verdict::Damping
        };
        FaultEstimate {
            stiffness,
            damping,
            stderr: solution.stderr,
            verdict,
        }
    }
}

/// The weight `1 / (v2 / weight + min_velocity^2)` of a sample (see the module docs).
#[inline(always)]
fn weight_of<T: Real>(v2: T, weight: T, min_velocity: f64) -> T {
    weight_from_mean(v2 / weight, min_velocity)
}

/// The weight from the mean `v^2` over the memory.
#[inline(always)]
fn weight_from_mean<T: Real>(mean_v2: T, min_velocity: f64) -> T {
    let floor = min_velocity * min_velocity;
    T::splat(1.0) / (mean_v2 + floor).max(T::splat(f64::MIN_POSITIVE))
}

impl DecisionStage for FaultEstimator {
    type Settings = EstimatorSettings;

    fn build(settings: &EstimatorSettings, context: &DecisionContext) -> Result<Self> {
        Self::new(settings, context.k_residual, context.d, context.dt)
    }

    /// A residual flagged invalid (its window touched a dropout) is not taken in: the
    /// estimate holds.
    #[inline]
    fn decide(&mut self, input: &DecisionInput) -> Decision {
        let estimate = if input.valid {
            // The detector hands over finite values only, so `update` cannot fail here;
            // should it, the sample is skipped like an invalid one.
            self.update(input.residual, input.v, input.accel)
                .unwrap_or_else(|_| self.estimate())
        } else {
            self.estimate()
        };
        Decision {
            stiffness: estimate.stiffness,
            damping: estimate.damping,
            stderr: estimate.stderr,
            verdict: estimate.verdict,
            since: 0.0,
            event_size: [f64::NAN; 2],
            smoothed: f64::NAN,
        }
    }

    fn reset(&mut self) {
        FaultEstimator::reset(self);
    }
}

/// Runs the estimator over whole arrays (`r`, `v`, `accel` of equal length).
pub fn estimate_faults(
    settings: &EstimatorSettings,
    k_residual: f64,
    d: f64,
    dt: f64,
    r: &[f64],
    v: &[f64],
    accel: &[f64],
) -> Result<Vec<FaultEstimate>> {
    for (name, len) in [("v", v.len()), ("accel", accel.len())] {
        if len != r.len() {
            return Err(Error::Input {
                name,
                problem: format!("has length {len}, must match residual ({})", r.len()),
            });
        }
    }
    let mut estimator = FaultEstimator::new(settings, k_residual, d, dt)?;
    let mut out = Vec::with_capacity(r.len());
    for k in 0..r.len() {
        out.push(
            estimator
                .update(r[k], v[k], accel[k])
                .map_err(|e| match e {
                    Error::Input { name, problem } => Error::Input {
                        name,
                        problem: format!("at index {k}: {problem}"),
                    },
                    other => other,
                })?,
        );
    }
    Ok(out)
}
