//! The linear part of the default decision stage ([`crate::SequentialTest`]) for eight
//! scenarios side by side, for the sweep kernel ([`crate::sweep::kernel`]): the regressed signal,
//! its three Butterworth filters ([`crate::decision::lowpass`]) and the forgetting least squares
//! with its estimate ([`crate::FaultEstimator`]), one `[f64; 8]` per quantity.
//!
//! None of it branches on the data except the estimate's "undetermined" test, which here
//! computes both outcomes and keeps one per lane; what does branch (the CUSUM, the
//! onset-anchored fit, the alarm and its events) stays per lane in scalar code
//! ([`crate::SequentialTest::decide_estimated`]). As in [`crate::sweep::lanes`], every lane
//! repeats the scalar code's operations in its order, so each lane gives the scalar
//! stage's bits at every dispatch level (`tests/sweep.rs`).

// Lane code indexes several arrays by one lane index, as the scalar code names fields.
#![allow(clippy::needless_range_loop)]

use crate::decision::estimator::FaultEstimator;
use crate::decision::lowpass::ButterworthLowPass;
use crate::decision::sequential::{Acceleration, EstimatedSizes, Regression, SequentialTest};
use crate::model::bouc_wen::BoucWen;
use crate::sweep::lanes::{Lanes, LawLanes, LANES};

/// One [`ButterworthLowPass`] per lane, sharing its coefficients, from rest.
#[derive(Debug, Clone, Copy)]
struct FilterLanes {
    b: [f64; 3],
    a1: f64,
    a2: f64,
    state: [Lanes; 2],
}

impl FilterLanes {
    fn new(filter: &ButterworthLowPass) -> Self {
        let (b, a1, a2) = filter.coefficients();
        Self {
            b,
            a1,
            a2,
            state: [[0.0; LANES]; 2],
        }
    }

    /// [`ButterworthLowPass::apply`] in every lane. The old state is read whole and the
    /// new one written whole (the same operations in the same order per lane): updating
    /// it in place lane by lane left the compiler's vectoriser shuffling between lanes.
    #[inline(always)]
    fn apply(&mut self, x: &Lanes) -> Lanes {
        let ([s0, s1], x) = (self.state, *x);
        let (b, a1, a2) = (self.b, self.a1, self.a2);
        let y: Lanes = std::array::from_fn(|l| b[0] * x[l] + s0[l]);
        let next0: Lanes = std::array::from_fn(|l| b[1] * x[l] - a1 * y[l] + s1[l]);
        let next1: Lanes = std::array::from_fn(|l| b[2] * x[l] - a2 * y[l]);
        self.state = [next0, next1];
        y
    }
}

/// What the eight estimators conclude at one sample (see [`crate::FaultEstimate`]).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct EstimateLanes {
    stiffness: Lanes,
    damping: Lanes,
    stderr: [Lanes; 2],
    determined: [bool; LANES],
    /// The weight each lane's sample was taken in with.
    pub(crate) weight: Lanes,
}

impl EstimateLanes {
    /// Lane `l`'s sizes and standard errors as [`FaultEstimator::estimate`] gives them,
    /// `None` when it is undetermined (the decision stage reads no more of an estimate).
    #[inline(always)]
    pub(crate) fn sizes(&self, l: usize) -> Option<EstimatedSizes> {
        if !self.determined[l] {
            return None;
        }
        Some(EstimatedSizes {
            theta: [self.stiffness[l], self.damping[l]],
            stderr: [self.stderr[0][l], self.stderr[1][l]],
        })
    }
}

/// Eight [`FaultEstimator`]s with one settings, from nothing.
#[derive(Debug, Clone, Copy)]
struct EstimatorLanes {
    k_over_d: f64,
    forget: f64,
    min_velocity: f64,
    p: [Lanes; 3],
    q: [Lanes; 2],
    weight: Lanes,
    v2: Lanes,
    rr: Lanes,
}

impl EstimatorLanes {
    fn new(estimator: &FaultEstimator) -> Self {
        // The threshold only classifies the estimate, which the decision stage does not read.
        let [k_over_d, forget, min_velocity, _threshold] = estimator.constants();
        Self {
            k_over_d,
            forget,
            min_velocity,
            p: [[0.0; LANES]; 3],
            q: [[0.0; LANES]; 2],
            weight: [0.0; LANES],
            v2: [0.0; LANES],
            rr: [0.0; LANES],
        }
    }

    /// [`FaultEstimator::update`] in every lane (inputs already known finite), then
    /// [`FaultEstimator::estimate`], into `out` (every field written).
    #[inline(always)]
    fn update(&mut self, r: &Lanes, v: &Lanes, accel: &Lanes, out: &mut EstimateLanes) {
        let l_ = self.forget;
        let floor = self.min_velocity * self.min_velocity;
        let [p0, p1, p2] = &mut self.p;
        let [q0, q1] = &mut self.q;
        for l in 0..LANES {
            let (phi_s, phi_d) = (self.k_over_d * v[l], self.k_over_d * accel[l]);
            self.weight[l] = l_ * self.weight[l] + 1.0;
            self.v2[l] = l_ * self.v2[l] + v[l] * v[l];
            let mean_v2 = self.v2[l] / self.weight[l];
            let w = 1.0 / (mean_v2 + floor).max(f64::MIN_POSITIVE);
            out.weight[l] = w;
            p0[l] = l_ * p0[l] + w * phi_s * phi_s;
            p1[l] = l_ * p1[l] + w * phi_s * phi_d;
            p2[l] = l_ * p2[l] + w * phi_d * phi_d;
            q0[l] = l_ * q0[l] + w * phi_s * r[l];
            q1[l] = l_ * q1[l] + w * phi_d * r[l];
            self.rr[l] = l_ * self.rr[l] + w * r[l] * r[l];
            // The estimate: both outcomes of the "undetermined" test computed, one kept.
            let det = p0[l] * p2[l] - p1[l] * p1[l];
            // `&`, not `&&`: no short cut, so that the lanes stay in SIMD.
            out.determined[l] = (self.weight[l] > 0.0)
                & (mean_v2.sqrt() >= self.min_velocity)
                & (mean_v2 != 0.0)
                & (det > 1e-9 * p0[l] * p2[l]);
            let stiffness = (p2[l] * q0[l] - p1[l] * q1[l]) / det;
            let damping = (p0[l] * q1[l] - p1[l] * q0[l]) / det;
            let misfit = (self.rr[l] - stiffness * q0[l] - damping * q1[l]).max(0.0);
            let sigma2 = misfit / (self.weight[l] - 2.0).max(1.0);
            out.stiffness[l] = stiffness;
            out.damping[l] = damping;
            out.stderr[0][l] = (sigma2 * p2[l] / det).sqrt();
            out.stderr[1][l] = (sigma2 * p0[l] / det).sqrt();
        }
    }
}

/// The decision stage's linear part for eight scenarios sharing one [`SequentialTest`]'s
/// settings and model, from rest.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DecisionLanes {
    k_residual: f64,
    law: LawLanes,
    regression: Regression,
    acceleration: Acceleration,
    filters: [FilterLanes; 3],
    estimator: EstimatorLanes,
}

/// One sample's smoothed signals and estimates in every lane.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct SmoothedLanes {
    /// The smoothed regressed signal `e`, velocity `v` and acceleration.
    pub(crate) e: Lanes,
    pub(crate) v: Lanes,
    pub(crate) accel: Lanes,
    /// Whether the three are finite in the lane (else the scalar stage would hold).
    pub(crate) finite: [bool; LANES],
    pub(crate) estimate: EstimateLanes,
}

impl DecisionLanes {
    pub(crate) fn new(test: &SequentialTest) -> Self {
        let (k_residual, law, filters, estimator) = test.parts();
        let laws: [&BoucWen; LANES] = [law; LANES];
        Self {
            k_residual,
            law: LawLanes::new(&laws).expect("one law has one exponent"),
            regression: test.settings().regression,
            acceleration: test.settings().acceleration,
            filters: filters.map(|f| FilterLanes::new(&f)),
            estimator: EstimatorLanes::new(estimator),
        }
    }

    /// [`crate::DecisionStage::decide`] of [`SequentialTest`] on a valid sample up to the
    /// estimate: `w_hat'`, the detector's residual `r`, the measured `v`, `w_hat` and the
    /// observer's `y_hat'` of every lane. A lane whose smoothed signals are not all finite
    /// has taken them in all the same (it must leave the lanes). Written into `out`, which
    /// the caller keeps from sample to sample (every field is overwritten): returned by
    /// value, the half-kilobyte was copied at every sample.
    #[inline(always)]
    pub(crate) fn smooth_and_estimate(
        &mut self,
        w_hat_dot: &Lanes,
        residual: &Lanes,
        v: &Lanes,
        w_hat: &Lanes,
        y_hat_dot: &Lanes,
        out: &mut SmoothedLanes,
    ) {
        let regressed = match self.regression {
            Regression::EquationError => {
                let rate = self.law.rate(v, w_hat);
                let mut out = [0.0; LANES];
                for l in 0..LANES {
                    out[l] = self.k_residual * (w_hat_dot[l] - rate[l]);
                }
                out
            }
            Regression::Paper => *residual,
        };
        out.e = self.filters[0].apply(&regressed);
        out.v = self.filters[1].apply(v);
        out.accel = self.filters[2].apply(match self.acceleration {
            Acceleration::Velocity => v,
            Acceleration::Observer => y_hat_dot,
        });
        for l in 0..LANES {
            out.finite[l] = out.e[l].is_finite() & out.v[l].is_finite() & out.accel[l].is_finite();
        }
        self.estimator
            .update(&out.e, &out.v, &out.accel, &mut out.estimate);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decision::verdict::Verdict;
    use crate::stages::{Decision, DecisionContext, DecisionInput, DecisionStage};
    use crate::{DetectorGains, IsolatorParams, SequentialSettings};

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
    /// decision of the lanes + `decide_estimated` equals `SequentialTest::decide`'s, bit
    /// for bit, for every regression and acceleration source.
    #[test]
    fn lanes_decide_as_the_scalar_stage() {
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
            let mut lanes = DecisionLanes::new(&fresh);
            let mut noise = Lcg(7);
            let mut w = [0.0; LANES];
            let (mut alarms, mut undetermined) = (0, 0);
            for i in 0..12_000 {
                let t = i as f64 * dt;
                let envelope = (t / 3.0).min(1.0) * (-(t - 8.0).max(0.0) / 2.0).exp();
                let omega = 2.0 * std::f64::consts::PI * 0.5;
                let mut input = [DecisionInput {
                    residual: 0.0,
                    valid: true,
                    v: 0.0,
                    x: 0.0,
                    accel: 0.0,
                    w_hat: 0.0,
                    w_hat_dot: 0.0,
                }; LANES];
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
                let field = |f: fn(&DecisionInput) -> f64| -> Lanes {
                    std::array::from_fn(|l| f(&input[l]))
                };
                let mut smoothed = SmoothedLanes::default();
                lanes.smooth_and_estimate(
                    &field(|d| d.w_hat_dot),
                    &field(|d| d.residual),
                    &field(|d| d.v),
                    &field(|d| d.w_hat),
                    &field(|d| d.accel),
                    &mut smoothed,
                );
                for l in 0..LANES {
                    assert!(smoothed.finite[l]);
                    let want = scalar[l].decide(&input[l]);
                    let got = tails[l].decide_estimated(
                        smoothed.e[l],
                        smoothed.v[l],
                        smoothed.accel[l],
                        smoothed.estimate.sizes(l),
                        smoothed.estimate.weight[l],
                    );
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
