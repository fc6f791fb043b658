//! The sensor test of the redundant set (`x, phi, a_base, a_ground`): two measurements of
//! the isolator's force, and the isolator model as the third reference, under a
//! single-fault assumption (issue 20 item 5, docs/sensors.md "Sensor faults").
//!
//! **The three forces.** The load cell gives `Phi_L`; the accelerations give
//! `Phi_A = -sum(m_i a_i) - c v` (eq 1, [`super::base_shear`]); the isolator model gives
//! `Phi_M = alpha0 kappa x + (1 - alpha0) D kappa w_M` (eq 2), `w_M` integrated from the
//! measured velocity by eq (3). A gain `1 + g` of the load cell makes `Phi_L = (1 + g) Phi`,
//! exactly a change of `kappa` (eq 2 is linear in it); a gain `1 + g` of the base
//! accelerometer makes `Phi_A = (1 + g) Phi + g c v`, exactly a change of `m`. So each path
//! alone cannot tell its gain from the isolator, but they differ from each other only by
//! `c v` and the noise.
//!
//! **The path test (P1).** Each path's departure from the model, as a relative gain on the
//! model's force, is the weighted least-squares slope over the recent samples
//! (exponential forgetting, weights `lambda^(k-i)`):
//!
//! ```text
//! (P1)  g_L = sum w e_L Phi_M / sum w Phi_M^2,   e_L = Phi_L - Phi_M   (g_A alike)
//! ```
//!
//! The paths disagree when `g_L - g_A`, the slope of `d = Phi_L - Phi_A` on `Phi_M`, is
//! significant. Without a sensor change `d` is the two sensors' white noise of variance
//! `sigma_d^2` (measured on the data as half the mean squared increment of `d`, as the GLR
//! stage measures its noise: a gain change adds `g dPhi` per sample, hundreds of times
//! below the noise), so
//!
//! ```text
//! (P2)  z^2 = (sum w d Phi_M)^2 / (sigma_d^2 sum w^2 Phi_M^2)
//! ```
//!
//! is chi-square with one degree of freedom at every sample, whatever `Phi_M` is. The
//! alarm rises when `z^2` reaches `h1`, the level exceeded with probability `dt / tau` per
//! sample ([`one_dof_threshold`], `tau` the false-alarm interval): counting every sample
//! as a test of its own (Bonferroni; the weighted sums overlap, so the true rate is lower),
//! the mean time between false alarms is at least `tau`.
//!
//! **Naming the sensor (P3).** The sensor that disagrees with the model and with the
//! other path is the faulty one. From the sample where `z^2` reaches `h1` on, the test
//! fits each path's gain to the samples since (unweighted sums anchored there, as the
//! GLR stage anchors its fit at an onset) and compares its change from the commissioned
//! gain, `|g - g_0|` (`g_0` each path's running mean over [`NOISE_MEMORY`] while no
//! alarm is open): the alarm rises, naming `phi` (the load cell) or `a_base` (the
//! accelerations), when one path's change exceeds the other's by `sqrt(h1)` standard
//! errors of the difference. A disagreement that names no sensor within one period is
//! dropped (it is not one sensor's gain). Naming at the first sample with `|g|` of the
//! forgetting sums named the wrong path in one seed of four: 7 ms after the change the
//! sums held too little of it against the model's own misfit. When both paths agree with
//! each other but not with the model, `z^2` stays low and the isolator's own test (the
//! monitor behind) names it: an isolator fault moves `Phi_L` and `Phi_A` together.
//!
//! **Clearing.** The alarm clears when `z^2` falls below `h1` while the data would show
//! the raised change four times over (its standard error at most `|g_raised| /
//! (2 sqrt(h1))`): a quiet building does not clear it, a repaired sensor does.
//!
//! The forgetting time is the isolated building's period `2 pi sqrt(m / (alpha0 kappa))`
//! (1.3 s for the paper's isolator): one cycle of its motion, over which `Phi_M` changes
//! sign, so the slope is not a level. Its state is plain data (fixed size), so the test
//! allocates nothing per sample and checkpoints as it is.

use serde::{Deserialize, Serialize};

use crate::decision::glr::one_dof_threshold;
use crate::model::isolator::BoucWenIsolator;
use crate::model::params::IsolatorParams;
use crate::stages::IsolatorModel;

/// Seconds of data the noise estimate needs before the test decides: 1000 increments at
/// 1 kHz, 200 at 200 Hz (the variance then within about 10 % of its value).
pub const NOISE_WARMUP: f64 = 1.0;

/// Time constant [s] of the noise estimate's running mean: long against the test's
/// forgetting time, so that a gain change's own increments do not raise it, short
/// against hours, so that it follows a sensor whose noise changes.
pub const NOISE_MEMORY: f64 = 60.0;

/// The sensor a redundant set can name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SensorChannel {
    /// The load cell.
    Phi,
    /// The base accelerometer (the acceleration path: with floors, the base and floor
    /// accelerometers together).
    ABase,
}

impl SensorChannel {
    /// The channel's name as the Python API spells it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Phi => "phi",
            Self::ABase => "a_base",
        }
    }
}

/// What the test concludes at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathDecision {
    /// The sensor named while the alarm is open.
    pub faulty: Option<SensorChannel>,
    /// Whether the alarm rose at this sample.
    pub raised: bool,
    /// Whether the alarm cleared at this sample.
    pub cleared: bool,
    /// The named (or, without an alarm, the larger) path's relative gain change from its
    /// commissioned gain (NaN until decided).
    pub gain: f64,
    /// Standard error of `gain`.
    pub stderr: f64,
}

/// The evolving state, plain data.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForcePathState {
    /// The model's hysteretic variable `w_M` and the previous sample's velocity.
    pub w: f64,
    /// The previous velocity taken in (NaN before the first).
    pub v_prev: f64,
    /// `sum w Phi_M^2`, `sum w^2 Phi_M^2`, `sum w e_L Phi_M`, `sum w e_A Phi_M`.
    pub sums: [f64; 4],
    /// Running mean of `(d_k - d_{k-1})^2 / 2` and the previous `d` (NaN at a gap).
    pub noise: f64,
    /// The previous path difference.
    pub d_prev: f64,
    /// Increments taken into the noise estimate.
    pub increments: u64,
    /// The sensor named by the open alarm, and its gain when raised.
    pub faulty: Option<SensorChannel>,
    /// The gain estimate when the alarm rose.
    pub raised_gain: f64,
    /// The commissioned gains `g_0` of the two paths (running means while no alarm is
    /// open) and how many samples they averaged.
    pub base: [f64; 2],
    /// Samples in `base`.
    pub base_samples: u64,
    /// Samples since the paths began to disagree, while no sensor is named yet.
    pub pending: Option<u64>,
    /// Since then: `sum Phi_M^2`, `sum e_L Phi_M`, `sum e_A Phi_M`.
    pub anchored: [f64; 3],
}

impl ForcePathState {
    const FRESH: Self = Self {
        w: 0.0,
        v_prev: f64::NAN,
        sums: [0.0; 4],
        noise: 0.0,
        d_prev: f64::NAN,
        increments: 0,
        faulty: None,
        raised_gain: f64::NAN,
        base: [0.0; 2],
        base_samples: 0,
        pending: None,
        anchored: [0.0; 3],
    };

    fn is_consistent(&self) -> bool {
        self.w.is_finite()
            && !self.v_prev.is_infinite()
            && self.sums.iter().all(|s| s.is_finite())
            && self.sums[0] >= 0.0
            && self.sums[1] >= 0.0
            && self.noise.is_finite()
            && self.noise >= 0.0
            && !self.d_prev.is_infinite()
            && (self.faulty.is_none() || self.raised_gain.is_finite())
            && self.base.iter().all(|b| b.is_finite())
            && self.anchored.iter().all(|a| a.is_finite())
            && !(self.pending.is_some() && self.faulty.is_some())
    }
}

/// The sensor test on two force paths against the isolator model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForcePathTest {
    params: IsolatorParams,
    dt: f64,
    false_alarm_interval: f64,
    isolator: BoucWenIsolator,
    /// Forgetting factor per sample, `exp(-dt / T)`.
    lambda: f64,
    /// `h1` of (P2).
    h1: f64,
    /// Weight of a new increment once the noise estimate has warmed up, `dt / NOISE_MEMORY`.
    noise_weight: f64,
    warmup_increments: u64,
    /// Samples a disagreement has to name a sensor: one period, the forgetting time.
    naming_samples: u64,
    state: ForcePathState,
}

impl ForcePathTest {
    /// The test at step `dt` for the model `params` (validated by the detector), false
    /// alarms at most once per `false_alarm_interval` seconds on average.
    pub fn new(params: &IsolatorParams, dt: f64, false_alarm_interval: f64) -> Self {
        let period = 2.0 * std::f64::consts::PI * (params.m / params.elastic_stiffness()).sqrt();
        Self {
            params: *params,
            dt,
            false_alarm_interval,
            isolator: BoucWenIsolator::new(params),
            lambda: (-dt / period).exp(),
            h1: one_dof_threshold(false_alarm_interval, dt),
            noise_weight: dt / NOISE_MEMORY,
            warmup_increments: (NOISE_WARMUP / dt).ceil() as u64,
            naming_samples: (period / dt).ceil() as u64,
            state: ForcePathState::FRESH,
        }
    }

    /// Its construction arguments: model, step, false-alarm interval.
    pub fn settings(&self) -> (&IsolatorParams, f64, f64) {
        (&self.params, self.dt, self.false_alarm_interval)
    }

    /// The threshold `h1` on `z^2`.
    pub fn threshold(&self) -> f64 {
        self.h1
    }

    /// The evolving state.
    pub fn state(&self) -> &ForcePathState {
        &self.state
    }

    /// The test with a decoded state, if it is one the test can reach.
    pub fn with_state(mut self, state: ForcePathState) -> Option<Self> {
        state.is_consistent().then(|| {
            self.state = state;
            self
        })
    }

    /// Back to the freshly constructed state.
    pub fn reset(&mut self) {
        self.state = ForcePathState::FRESH;
    }

    /// The model force `Phi_M` at `x` after integrating `w_M` over the step to velocity `v`
    /// (eq 3 by one RK4 step, `v` linear over the step).
    #[inline(always)]
    fn model_force(&mut self, x: f64, v: f64) -> f64 {
        let s = &mut self.state;
        if s.v_prev.is_finite() {
            let iso = &self.isolator;
            let (h, v0, v1) = (self.dt, s.v_prev, v);
            let vm = 0.5 * (v0 + v1);
            let k1 = iso.hysteresis_rate(v0, s.w, 0.0);
            let k2 = iso.hysteresis_rate(vm, s.w + 0.5 * h * k1, 0.0);
            let k3 = iso.hysteresis_rate(vm, s.w + 0.5 * h * k2, 0.0);
            let k4 = iso.hysteresis_rate(v1, s.w + h * k3, 0.0);
            s.w += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        s.v_prev = v;
        self.isolator.restoring_force(x, v, s.w, 0.0)
    }

    /// Takes in one sample: displacement `x`, velocity `v`, the two force paths. A
    /// non-finite value skips the sample (the sums keep their weights; the noise estimate
    /// restarts its increments after the gap).
    #[inline]
    pub fn update(&mut self, x: f64, v: f64, phi_load: f64, phi_accel: f64) -> PathDecision {
        if !(x.is_finite() && v.is_finite() && phi_load.is_finite() && phi_accel.is_finite()) {
            self.state.d_prev = f64::NAN;
            self.state.v_prev = f64::NAN;
            return self.decision(false, false);
        }
        let phi_m = self.model_force(x, v);
        let s = &mut self.state;
        let (l, l2) = (self.lambda, self.lambda * self.lambda);
        let [pp, pp2, lp, ap] = s.sums;
        s.sums = [
            l * pp + phi_m * phi_m,
            l2 * pp2 + phi_m * phi_m,
            l * lp + (phi_load - phi_m) * phi_m,
            l * ap + (phi_accel - phi_m) * phi_m,
        ];
        let d = phi_load - phi_accel;
        if s.d_prev.is_finite() {
            let half_sq = 0.5 * (d - s.d_prev) * (d - s.d_prev);
            s.increments += 1;
            // The plain mean while warming up, then a running mean of NOISE_MEMORY.
            let weight = (1.0 / s.increments as f64).max(self.noise_weight);
            s.noise += weight * (half_sq - s.noise);
        }
        s.d_prev = d;
        let Some(z2) = self.statistic() else {
            return self.decision(false, false);
        };
        let (gain_l, gain_a) = self.gains();
        let se = self.difference_stderr();
        let level = self.h1.sqrt();
        let s = &mut self.state;
        let [base_l, base_a] = s.base;
        match (s.faulty, s.pending) {
            (None, None) if z2 >= self.h1 => {
                // The paths disagree: name a sensor from the samples from here on.
                s.pending = Some(0);
                s.anchored = [0.0; 3];
                self.decision(false, false)
            }
            (None, Some(n)) => {
                let [pp, lp, ap] = s.anchored;
                s.anchored = [
                    pp + phi_m * phi_m,
                    lp + (phi_load - phi_m) * phi_m,
                    ap + (phi_accel - phi_m) * phi_m,
                ];
                s.pending = Some(n + 1);
                let [pp, lp, ap] = s.anchored;
                let (change_l, change_a) = ((lp / pp - base_l).abs(), (ap / pp - base_a).abs());
                // (P3): one path's change exceeds the other's by the test's own level.
                let margin = level * (s.noise / pp).sqrt();
                let named = if change_l - change_a >= margin {
                    Some(SensorChannel::Phi)
                } else if change_a - change_l >= margin {
                    Some(SensorChannel::ABase)
                } else {
                    None
                };
                match named {
                    Some(channel) => {
                        s.faulty = Some(channel);
                        s.pending = None;
                        s.raised_gain = lp / pp - ap / pp;
                        self.decision(true, false)
                    }
                    None if n + 1 >= self.naming_samples => {
                        // A period's data named no sensor: not a single sensor's change.
                        s.pending = None;
                        self.decision(false, false)
                    }
                    None => self.decision(false, false),
                }
            }
            (Some(_), _) if z2 < self.h1 && se <= s.raised_gain.abs() / (2.0 * level) => {
                s.faulty = None;
                s.raised_gain = f64::NAN;
                self.decision(false, true)
            }
            (None, None) => {
                // Commissioned gains: the plain mean at first, then a running mean.
                s.base_samples += 1;
                let weight = (1.0 / s.base_samples as f64).max(self.noise_weight);
                s.base[0] += weight * (gain_l - base_l);
                s.base[1] += weight * (gain_a - base_a);
                self.decision(false, false)
            }
            _ => self.decision(false, false),
        }
    }

    /// Samples since the paths began to disagree while a sensor is being named (`None`
    /// otherwise).
    pub fn naming_for(&self) -> Option<u64> {
        self.state.pending
    }

    /// Whether the paths disagree and no sensor is named yet (the test is naming one):
    /// under the single-fault assumption a sensor is then faulty, so the isolator's
    /// verdict waits ([`crate::sensors::redundant`]).
    #[inline(always)]
    pub fn disputed(&self) -> bool {
        self.state.pending.is_some()
    }

    /// `z^2` of (P2), or `None` before the noise estimate has warmed up or while the
    /// model's force has been zero.
    #[inline(always)]
    fn statistic(&self) -> Option<f64> {
        let s = &self.state;
        let [_, pp2, lp, ap] = s.sums;
        if s.increments < self.warmup_increments || !(s.noise > 0.0 && pp2 > 0.0) {
            return None;
        }
        let dp = lp - ap;
        Some(dp * dp / (s.noise * pp2))
    }

    /// `(g_L, g_A)` of (P1).
    #[inline(always)]
    fn gains(&self) -> (f64, f64) {
        let [pp, _, lp, ap] = self.state.sums;
        (lp / pp, ap / pp)
    }

    /// `(g_L - g_0L, g_A - g_0A)`: each path's change from its commissioned gain.
    #[inline(always)]
    fn changes(&self) -> (f64, f64) {
        let (gain_l, gain_a) = self.gains();
        (gain_l - self.state.base[0], gain_a - self.state.base[1])
    }

    /// The standard error of `g_L - g_A`.
    #[inline(always)]
    fn difference_stderr(&self) -> f64 {
        let [pp, pp2, _, _] = self.state.sums;
        (self.state.noise * pp2).sqrt() / pp
    }

    #[inline(always)]
    fn decision(&self, raised: bool, cleared: bool) -> PathDecision {
        let decided = self.statistic().is_some();
        let (gain_l, gain_a) = self.changes();
        let gain = match self.state.faulty {
            Some(SensorChannel::Phi) => gain_l,
            Some(SensorChannel::ABase) => gain_a,
            None if gain_l.abs() >= gain_a.abs() => gain_l,
            None => gain_a,
        };
        PathDecision {
            faulty: self.state.faulty,
            raised,
            cleared,
            gain: if decided { gain } else { f64::NAN },
            stderr: if decided {
                self.difference_stderr()
            } else {
                f64::NAN
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensors::rng::{Gaussian, SplitMix64, Xoshiro256PlusPlus};

    /// A sine of the isolator's period through the model, the two paths measured with
    /// 1 kN and 1.56 kN of noise, the load cell's gain `gain_l` from `t_change` on.
    fn run(gain_l: f64, gain_a: f64, t_change: f64, seconds: f64) -> Vec<PathDecision> {
        let p = IsolatorParams::default();
        let dt = 1e-3;
        let mut test = ForcePathTest::new(&p, dt, 3.15e7);
        let mut truth = ForcePathTest::new(&p, dt, 3.15e7);
        let mut rng = Gaussian::new(Xoshiro256PlusPlus::from_splitmix(&mut SplitMix64::new(7)));
        let omega = 2.0 * std::f64::consts::PI / 2.0;
        let n = (seconds / dt) as usize;
        (0..n)
            .map(|k| {
                let t = k as f64 * dt;
                let (x, v) = (0.1 * (omega * t).sin(), 0.1 * omega * (omega * t).cos());
                let phi = truth.model_force(x, v);
                let (gl, ga) = if t >= t_change {
                    (gain_l, gain_a)
                } else {
                    (0.0, 0.0)
                };
                let load = (1.0 + gl) * phi + 1e3 * rng.next_normal();
                let accel = (1.0 + ga) * phi + 1.56e3 * rng.next_normal();
                test.update(x, v, load, accel)
            })
            .collect()
    }

    #[test]
    fn a_gain_change_names_its_path_and_agreement_names_none() {
        for (gl, ga, named) in [
            (0.02, 0.0, SensorChannel::Phi),
            (-0.02, 0.0, SensorChannel::Phi),
            (0.0, 0.02, SensorChannel::ABase),
            (0.0, -0.02, SensorChannel::ABase),
        ] {
            let out = run(gl, ga, 5.0, 10.0);
            let first = out.iter().position(|d| d.raised).expect("an alarm");
            assert!(first >= 5000, "raised before the change, at {first}");
            assert_eq!(out[first].faulty, Some(named), "gains {gl}, {ga}");
            assert!(first < 5500, "{gl} {ga}: raised only at sample {first}");
            assert!(out[9999].faulty == Some(named));
        }
        // Both paths changed together (an isolator change as the paths see it): no alarm.
        assert!(run(0.05, 0.05, 5.0, 10.0)
            .iter()
            .all(|d| d.faulty.is_none()));
    }
}
