//! Eight scenarios side by side: the plant (eqs 4-8), the observer (9-11) and the healthy
//! model (13-15) with one `[f64; 8]` per signal, for the sweep kernel ([`crate::sweep::kernel`]).
//!
//! Every function here repeats, lane by lane, exactly the operations of its scalar
//! counterpart ([`crate::model::plant::Plant::derivative`], the detector's pipeline and
//! [`crate::rk4::rk4_step`]) in the same order, written as plain loops over the lanes that
//! the compiler turns into SIMD instructions. IEEE 754 `+ - * /` are correctly rounded in
//! every lane of every instruction set and Rust never fuses `a * b + c` into an FMA on
//! its own, so a lane gives the scalar path's bits whatever the vector width: the
//! baseline, AVX2 and AVX-512 builds of one function agree bit for bit.

// Lane code indexes several arrays by one lane index, as the scalar code names fields.
#![allow(clippy::needless_range_loop)]

use crate::detector::healthy::BoucWenHealthyModel;
use crate::detector::observer::LyapunovObserver;
use crate::model::bouc_wen::{BoucWen, Exponent};
use crate::model::isolator::BoucWenIsolator;
use crate::model::params::IsolatorParams;
use crate::rk4::Stage;

/// Scenarios per lane group: one AVX-512 register of `f64`, two of AVX2.
pub const LANES: usize = 8;

/// One signal of the eight scenarios.
pub type Lanes = [f64; LANES];

/// `[f(0), .., f(7)]` for an expression `f(l)` of the lane index, as a plain loop (no
/// closure: inside a `target_feature` function a closure may stay an out-of-line call).
macro_rules! each {
    (|$l:ident| $body:expr) => {{
        let mut out = [0.0; LANES];
        for $l in 0..LANES {
            out[$l] = $body;
        }
        out
    }};
}

/// Whether each lane's signals stayed finite and within their bounds over a pass, kept as
/// two running values so that the checks are vector arithmetic, not a branch per lane and
/// signal. `x - x` is 0 for a finite `x` and NaN otherwise, and a NaN stays NaN under `+`;
/// `|x| - bound` is positive exactly when `|x| > bound` (IEEE subtraction of two distinct
/// finite numbers is never 0). A pass runs to its end whatever it finds, so checking once
/// at the end flags the same lanes as checking every sample.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct LaneHealth {
    /// Sum of `x - x` over every checked signal: 0 while all were finite.
    nan_probe: Lanes,
    /// Largest `|x| - bound` seen, from 0: positive once a signal left its bound.
    excess: Lanes,
}

impl LaneHealth {
    /// Notes whether every signal of `signals` is finite in each lane.
    #[inline(always)]
    #[allow(clippy::eq_op)] // `x - x` is the probe: 0, or NaN for a NaN or an infinity
    pub(crate) fn require_finite<const N: usize>(&mut self, signals: &[Lanes; N]) {
        for x in signals {
            self.nan_probe = each!(|l| self.nan_probe[l] + (x[l] - x[l]));
        }
    }

    /// Notes whether `|x| <= bound` in each lane (for a signal also given to
    /// [`Self::require_finite`], which catches a NaN that `max` would pass over).
    #[inline(always)]
    pub(crate) fn require_bounded(&mut self, x: &Lanes, bound: &Lanes) {
        self.excess = each!(|l| self.excess[l].max(x[l].abs() - bound[l]));
    }

    /// The lanes that failed a check.
    pub(crate) fn flagged(&self) -> [bool; LANES] {
        std::array::from_fn(|l| self.nan_probe[l] != 0.0 || self.excess[l] > 0.0)
    }
}

/// The Bouc-Wen law (3) of eight isolators that share the exponent `n`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LawLanes {
    a_over_d: Lanes,
    beta0_over_d: Lanes,
    lam_over_d: Lanes,
    exponent: Exponent,
}

impl LawLanes {
    /// The laws of `laws`, or `None` if their exponents differ.
    pub(crate) fn new(laws: &[&BoucWen; LANES]) -> Option<Self> {
        let exponent = laws[0].terms().1;
        if laws.iter().any(|law| law.terms().1 != exponent) {
            return None;
        }
        Some(Self {
            a_over_d: each!(|l| laws[l].terms().0[0]),
            beta0_over_d: each!(|l| laws[l].terms().0[1]),
            lam_over_d: each!(|l| laws[l].terms().0[2]),
            exponent,
        })
    }

    /// [`BoucWen::rate`] in every lane: `A v/D - |w|^(n-1) (beta0 |v| w + lam v |w|)/D`.
    #[inline(always)]
    pub(crate) fn rate(&self, v: &Lanes, w: &Lanes) -> Lanes {
        // The exponent's case is chosen once for all lanes, as the scalar law chooses it.
        match self.exponent {
            Exponent::Zero => self.rate_with(v, w, |_| 1.0),
            Exponent::One => self.rate_with(v, w, |a| a),
            Exponent::Two => self.rate_with(v, w, |a| a * a),
            Exponent::Integer(k) => self.rate_with(v, w, |a| a.powi(k)),
            Exponent::Real(e) => self.rate_with(v, w, |a| a.powf(e)),
        }
    }

    #[inline(always)]
    fn rate_with(&self, v: &Lanes, w: &Lanes, power: impl Fn(f64) -> f64) -> Lanes {
        each!(|l| {
            let abs_w = w[l].abs();
            let abs_w_nm1 = power(abs_w);
            self.a_over_d[l] * v[l]
                - abs_w_nm1
                    * (self.beta0_over_d[l] * v[l].abs() * w[l] + self.lam_over_d[l] * v[l] * abs_w)
        })
    }
}

/// Eight plants (their parameters may differ: a plant mismatch per scenario).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlantLanes {
    elastic: Lanes,
    hysteretic: Lanes,
    c: Lanes,
    inv_m: Lanes,
    inv_d: Lanes,
    law: LawLanes,
}

/// The plant's inputs of eight scenarios at one stage (see [`crate::model::plant::PlantInputs`]).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct PlantInputLanes {
    pub(crate) force: Lanes,
    pub(crate) stiffness_delta: Lanes,
    pub(crate) damping_delta: Lanes,
}

/// The plant's state `[x, v, w]` of eight scenarios.
pub(crate) type PlantStateLanes = [Lanes; 3];

impl PlantLanes {
    /// The plants of `params` (validated), or `None` if their Bouc-Wen exponents differ.
    pub(crate) fn new(params: &[IsolatorParams; LANES]) -> Option<Self> {
        let isolators = params.map(|p| BoucWenIsolator::new(&p));
        let law = LawLanes::new(&std::array::from_fn(|l| isolators[l].parts().0))?;
        Some(Self {
            elastic: each!(|l| isolators[l].parts().1[0]),
            hysteretic: each!(|l| isolators[l].parts().1[1]),
            c: each!(|l| params[l].c),
            inv_m: each!(|l| 1.0 / params[l].m),
            inv_d: each!(|l| 1.0 / params[l].d),
            law,
        })
    }

    /// The restoring force (2) of every lane.
    #[inline(always)]
    pub(crate) fn restoring_force(&self, y: &PlantStateLanes) -> Lanes {
        each!(|l| self.elastic[l] * y[0][l] + self.hysteretic[l] * y[2][l])
    }

    /// [`crate::model::plant::Plant::derivative`] in every lane, eqs (4)-(8).
    #[inline(always)]
    fn derivative(&self, y: &PlantStateLanes, input: &PlantInputLanes) -> PlantStateLanes {
        let [x, v, w] = y;
        let accel = each!(|l| {
            let phi = self.elastic[l] * x[l] + self.hysteretic[l] * w[l]; // (2)
            (input.force[l] - self.c[l] * v[l] - phi) * self.inv_m[l] // (5)
        });
        let rate = self.law.rate(v, w);
        let w_dot = each!(|l| {
            // (6) + Delta, (7) or (8)
            let fault = (input.stiffness_delta[l] * v[l] + input.damping_delta[l] * accel[l])
                * self.inv_d[l];
            rate[l] + fault
        });
        [*v, accel, w_dot]
    }

    /// One RK4 step of size `h` with the inputs at the step's start, midpoint and end.
    #[inline(always)]
    pub(crate) fn step(
        &self,
        y: &PlantStateLanes,
        inputs: &[PlantInputLanes; 3],
        h: f64,
    ) -> PlantStateLanes {
        let system = PlantStepLanes {
            plant: self,
            inputs,
        };
        rk4_lanes(&system, y, h)
    }
}

/// `0, 1, 2` for a step's start, midpoint and end.
#[inline(always)]
fn stage_index(stage: Stage) -> usize {
    match stage {
        Stage::Start => 0,
        Stage::Mid => 1,
        Stage::End => 2,
    }
}

/// A right-hand side of `N` components in every lane, its inputs fixed for a step's
/// three stage instants (as [`crate::rk4::System`]).
trait LaneSystem<const N: usize> {
    fn derivative(&self, stage: Stage, y: &[Lanes; N]) -> [Lanes; N];
}

/// `y + k s` in every component and lane.
#[inline(always)]
fn shifted<const N: usize>(y: &[Lanes; N], k: &[Lanes; N], s: f64) -> [Lanes; N] {
    let mut out = [[0.0; LANES]; N];
    for i in 0..N {
        out[i] = each!(|l| y[i][l] + k[i][l] * s);
    }
    out
}

/// [`crate::rk4::rk4_step`] in every lane, component by component in the same order:
/// `y + (k1 + (k2 + k3) 2 + k4) (h/6)` with the stages at `y + k (h/2)` and `y + k3 h`.
#[inline(always)]
fn rk4_lanes<S: LaneSystem<N>, const N: usize>(system: &S, y: &[Lanes; N], h: f64) -> [Lanes; N] {
    let k1 = system.derivative(Stage::Start, y);
    let k2 = system.derivative(Stage::Mid, &shifted(y, &k1, 0.5 * h));
    let k3 = system.derivative(Stage::Mid, &shifted(y, &k2, 0.5 * h));
    let k4 = system.derivative(Stage::End, &shifted(y, &k3, h));
    let mut out = [[0.0; LANES]; N];
    for i in 0..N {
        out[i] =
            each!(|l| y[i][l] + (k1[i][l] + (k2[i][l] + k3[i][l]) * 2.0 + k4[i][l]) * (h / 6.0));
    }
    out
}

/// The plant over one step, its inputs at the start, midpoint and end.
struct PlantStepLanes<'a> {
    plant: &'a PlantLanes,
    inputs: &'a [PlantInputLanes; 3],
}

impl LaneSystem<3> for PlantStepLanes<'_> {
    #[inline(always)]
    fn derivative(&self, stage: Stage, y: &[Lanes; 3]) -> [Lanes; 3] {
        self.plant.derivative(y, &self.inputs[stage_index(stage)])
    }
}

/// The observer and healthy model over one sampling interval.
struct PipelineStepLanes<'a> {
    pipeline: &'a PipelineLanes,
    inputs: [SampleLanes; 3],
}

impl LaneSystem<5> for PipelineStepLanes<'_> {
    #[inline(always)]
    fn derivative(&self, stage: Stage, s: &[Lanes; 5]) -> [Lanes; 5] {
        self.pipeline
            .derivative(s, &self.inputs[stage_index(stage)])
    }
}

/// One measured sample `(x, v, Phi)` of eight scenarios (passive: no control input).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct SampleLanes {
    pub(crate) x: Lanes,
    pub(crate) v: Lanes,
    pub(crate) phi: Lanes,
}

impl SampleLanes {
    /// [`crate::Sample::midpoint`] in every lane.
    #[inline(always)]
    fn midpoint(&self, other: &Self) -> Self {
        Self {
            x: each!(|l| 0.5 * (self.x[l] + other.x[l])),
            v: each!(|l| 0.5 * (self.v[l] + other.v[l])),
            phi: each!(|l| 0.5 * (self.phi[l] + other.phi[l])),
        }
    }
}

/// The observer's and healthy model's state `[y_hat, z, x_h, y_h, w_h]` of eight
/// scenarios.
pub(crate) type PipelineStateLanes = [Lanes; 5];

/// What the decision stage needs of one sample of eight scenarios besides `w_hat` and
/// `v` (the sweep keeps those per lane).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct SignalLanes {
    pub(crate) y_hat_dot: Lanes,
    pub(crate) w_h_dot: Lanes,
}

/// The paper's observer and healthy model, one model shared by the eight scenarios (the
/// detector's model is fixed; the plants may differ from it).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PipelineLanes {
    /// `k1, k2, c, 1/m, k2 c - k2^2 m, k2 m` of the observer.
    observer: [f64; 6],
    /// `1/m, c` of the healthy model.
    healthy: [f64; 2],
    /// `alpha0 kappa, (1 - alpha0) D kappa, 1 / that` of the model's isolator.
    isolator: [f64; 3],
    law: LawLanes,
}

impl PipelineLanes {
    pub(crate) fn new(observer: &LyapunovObserver, healthy: &BoucWenHealthyModel) -> Self {
        use crate::stages::HealthyModel;
        let (law, isolator) = healthy.isolator().parts();
        Self {
            observer: observer.constants(),
            healthy: healthy.constants(),
            isolator,
            law: LawLanes::new(&[law; LANES]).expect("one law has one exponent"),
        }
    }

    /// `w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)` in every lane.
    #[inline(always)]
    pub(crate) fn w_hat(&self, y: &SampleLanes) -> Lanes {
        let [elastic, _, inv_hysteretic] = self.isolator;
        each!(|l| (y.phi[l] - elastic * y.x[l]) * inv_hysteretic)
    }

    /// The state at the first sample: the observer's initial state and the healthy model
    /// at the measurement.
    #[inline(always)]
    pub(crate) fn initial(&self, y: &SampleLanes, w_hat: &Lanes) -> PipelineStateLanes {
        let [_, _, c, _, _, k2_m] = self.observer;
        let s1 = each!(|l| {
            let f0 = y.phi[l] + c * y.v[l];
            f0 - y.x[l] - k2_m * y.v[l]
        });
        [y.v, s1, y.x, y.v, *w_hat]
    }

    /// `f_hat`, eq (11).
    #[inline(always)]
    fn force_estimate(&self, s: &PipelineStateLanes, y: &SampleLanes) -> Lanes {
        let k2_m = self.observer[5];
        each!(|l| s[1][l] + y.x[l] + k2_m * y.v[l])
    }

    /// `y_hat'`, eq (9).
    #[inline(always)]
    fn acceleration(&self, s: &PipelineStateLanes, f_hat: &Lanes, y: &SampleLanes) -> Lanes {
        let [k1, _, c, inv_m, _, _] = self.observer;
        each!(|l| k1 * (y.v[l] - s[0][l]) + (f_hat[l] - y.phi[l] - c * y.v[l]) * inv_m)
    }

    /// The pipeline's right-hand side, eqs (9)-(11) and (13)-(15).
    #[inline(always)]
    fn derivative(&self, s: &PipelineStateLanes, y: &SampleLanes) -> PipelineStateLanes {
        let [_, k2, _, _, v_gain, _] = self.observer;
        let [inv_m, c] = self.healthy;
        let [elastic, hysteretic, _] = self.isolator;
        let f_hat = self.force_estimate(s, y);
        let y_hat_dot = self.acceleration(s, &f_hat, y);
        let z_dot = each!(|l| {
            -k2 * s[1][l] - s[0][l] + v_gain * y.v[l] - k2 * y.x[l] + k2 * y.phi[l]
            // (10)
        });
        let y_h_dot = each!(|l| {
            let (x_h, y_h, w_h) = (s[2][l], s[3][l], s[4][l]);
            let u = (-(y.phi[l] - elastic * y.x[l]) + hysteretic * w_h) * inv_m;
            (f_hat[l] - c * y_h - elastic * x_h - hysteretic * w_h) * inv_m + u // (14)
        });
        let w_h_dot = self.law.rate(&s[3], &s[4]); // (15)
        [y_hat_dot, z_dot, s[3], y_h_dot, w_h_dot]
    }

    /// One RK4 step over a sampling interval from `previous` to `y` (one sub-step: the
    /// paper's gains at 1 kHz), inputs interpolated linearly as in the scalar pipeline.
    #[inline(always)]
    pub(crate) fn step(
        &self,
        s: &PipelineStateLanes,
        previous: &SampleLanes,
        y: &SampleLanes,
        h: f64,
    ) -> PipelineStateLanes {
        let system = PipelineStepLanes {
            pipeline: self,
            inputs: [*previous, previous.midpoint(y), *y],
        };
        rk4_lanes(&system, s, h)
    }

    /// What the decision stage reads at the sample `y` once the state has reached it.
    #[inline(always)]
    pub(crate) fn signals(&self, s: &PipelineStateLanes, y: &SampleLanes) -> SignalLanes {
        let f_hat = self.force_estimate(s, y);
        SignalLanes {
            y_hat_dot: self.acceleration(s, &f_hat, y),
            w_h_dot: self.law.rate(&s[3], &s[4]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_health_flags_exactly_the_failing_lanes() {
        // Lane 1 a NaN, lane 2 an infinity, lane 3 just past its bound, lane 4 exactly
        // on it; the scalar checks `is_finite` and `|x| <= bound` flag lanes 1-3.
        let bound = [1.0; LANES];
        let mut x = [0.5; LANES];
        x[1] = f64::NAN;
        x[2] = f64::NEG_INFINITY;
        x[3] = -(1.0 + f64::EPSILON);
        x[4] = 1.0;
        let mut health = LaneHealth::default();
        health.require_finite(&[[0.0; LANES], x]);
        health.require_bounded(&x, &bound);
        // Later finite samples do not clear a flag.
        health.require_finite(&[[0.25; LANES]]);
        health.require_bounded(&[0.25; LANES], &bound);
        let want: [bool; LANES] =
            std::array::from_fn(|l| !(x[l].is_finite() && x[l].abs() <= bound[l]));
        assert_eq!(health.flagged(), want);
        assert_eq!(&want[..5], &[false, true, true, true, false]);
    }
}
