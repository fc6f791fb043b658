//! Detection under control: the front end that puts a semi-active MR damper in front of
//! the paper's passive detector, and the test that names coil/driver and stuck-voltage
//! faults.
//!
//! **Front end.** From the commanded `V[k]` it rebuilds the effective voltage `u[k]` with
//! the driver's lag solved over each interval, exactly as the plant does
//! ([`MrDamper::effective_voltage`]), and hands the passive detector the equivalent
//! passive force `Phi_p = alpha0 kappa x + alpha_a w_hat`, `w_hat` from (D1) inverted
//! ([`MrIsolator::equivalent_passive_force`]). The detector then sees the paper's isolator
//! driven by `f - u (alpha_b w + c0_b v)`: the controllable force is one more part of the
//! excitation its observer estimates, and its residual and decisions need no change. At
//! `u = 0` the samples are the measured ones, bit for bit.
//!
//! **Voltage test.** Which voltage does the damper act with? A model of the damper's
//! Bouc-Wen variable `w_m`, integrated from the measured velocity (eq 3, RK4 with `v`
//! linear between samples), predicts the passive part of the force, so
//!
//! ```text
//! (V1)  rho = Phi - alpha0 kappa x - alpha_a w_m = u_true psi + alpha_a (w - w_m),
//!       psi = alpha_b w_m + c0_b v      [N/V]
//! ```
//!
//! Least squares with exponential forgetting (memory `tau`) gives the voltage the damper
//! acts with, `u_hat = sum(psi rho) / sum(psi^2)`, and the same weights give the voltage
//! it should act with, `u_bar = sum(psi^2 u) / sum(psi^2)`. A fault is confirmed once
//! `|u_hat - u_bar| > h` (default a quarter of `V_max`) has held for `confirm`; it is a
//! coil/driver fault if `|u_hat| < h` (no voltage whatever is commanded) and a stuck
//! voltage at `u_hat` otherwise. A voltage stuck at 0 V is a coil fault by this
//! definition, and one stuck at the level that is being commanded cannot be seen.

use crate::mr_damper::{MrDamper, MrIsolator};
use crate::params::IsolatorParams;
use crate::sample::Sample;
use crate::stages::IsolatorModel;
use crate::verdict::Verdict;

/// The voltage test's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoltageTestSettings {
    /// Memory `tau` of the forgetting least squares [s].
    pub memory: f64,
    /// Threshold `h` on `|u_hat - u_bar|` [V]; NaN: a quarter of `V_max`.
    pub threshold: f64,
    /// How long the threshold must be exceeded before the alarm [s].
    pub confirm: f64,
    /// No verdict while the rms of `psi` over the memory is below `min_psi` [N/V] (too
    /// little motion to tell a voltage); NaN: `alpha_b` times 0.01.
    pub min_psi: f64,
}

impl Default for VoltageTestSettings {
    fn default() -> Self {
        Self {
            memory: 0.3,
            threshold: f64::NAN,
            confirm: 0.1,
            min_psi: f64::NAN,
        }
    }
}

/// What the voltage test concludes at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoltageDecision {
    /// The equivalent passive sample for the detector.
    pub passive: Sample,
    /// Effective voltage the detector assumes [V].
    pub u: f64,
    /// The voltage the damper is estimated to act with, `u_hat` [V] (NaN while
    /// undetermined).
    pub u_hat: f64,
    /// The expected one under the same weights, `u_bar` [V].
    pub u_bar: f64,
    /// `Healthy`, `Undetermined`, `Coil` or `StuckVoltage`.
    pub verdict: Verdict,
    /// How long the threshold has been exceeded [s].
    pub since: f64,
}

/// The front end and voltage test, sample by sample, without allocating.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoltageTest {
    isolator: MrIsolator,
    elastic: f64,
    alpha_a: f64,
    dt: f64,
    decay: f64,
    forget: f64,
    threshold: f64,
    confirm: f64,
    min_psi2: f64,
    // Evolving state.
    samples: u64,
    u: f64,
    commanded: f64,
    w_m: f64,
    v_prev: f64,
    s_pp: f64,
    s_pr: f64,
    s_pu: f64,
    s_n: f64,
    exceeded: f64,
    alarm: Verdict,
}

impl VoltageTest {
    /// The test for the isolator `params` with `damper` (both validated), sampled at `dt`.
    pub fn new(
        params: &IsolatorParams,
        damper: &MrDamper,
        dt: f64,
        settings: &VoltageTestSettings,
    ) -> Self {
        let threshold = if settings.threshold.is_nan() {
            0.25 * damper.v_max
        } else {
            settings.threshold
        };
        let min_psi = if settings.min_psi.is_nan() {
            0.01 * damper.alpha_b
        } else {
            settings.min_psi
        };
        Self {
            isolator: MrIsolator::new(params, damper),
            elastic: params.elastic_stiffness(),
            alpha_a: params.hysteretic_force(),
            dt,
            decay: damper.decay(dt),
            forget: (-dt / settings.memory).exp(),
            threshold,
            confirm: settings.confirm,
            min_psi2: min_psi * min_psi,
            samples: 0,
            u: 0.0,
            commanded: 0.0,
            w_m: 0.0,
            v_prev: 0.0,
            s_pp: 0.0,
            s_pr: 0.0,
            s_pu: 0.0,
            s_n: 0.0,
            exceeded: 0.0,
            alarm: Verdict::Undetermined,
        }
    }

    /// Forgets every sample.
    pub fn reset(&mut self) {
        *self = Self {
            samples: 0,
            u: 0.0,
            commanded: 0.0,
            w_m: 0.0,
            v_prev: 0.0,
            s_pp: 0.0,
            s_pr: 0.0,
            s_pu: 0.0,
            s_n: 0.0,
            exceeded: 0.0,
            alarm: Verdict::Undetermined,
            ..*self
        };
    }

    /// Takes in the measured `x, v, Phi` and the commanded voltage `V` of one sample.
    #[inline]
    pub fn update(&mut self, x: f64, v: f64, phi: f64, commanded: f64) -> VoltageDecision {
        let damper = *self.isolator.damper();
        if self.samples == 0 {
            self.u = 0.0;
            self.w_m = self.isolator.hysteretic_state(&Sample::passive(x, v, phi));
        } else {
            // (D4) over the interval the previous command was held, as the plant does.
            self.u = MrDamper::next_voltage(self.u, self.commanded, self.decay);
            self.w_m = self.advance_model(self.w_m, self.v_prev, v);
        }
        self.samples += 1;
        self.commanded = damper.saturate(commanded);
        self.v_prev = v;
        let measured = Sample {
            x,
            v,
            phi,
            u: self.u,
        };
        let passive = Sample::passive(x, v, self.isolator.equivalent_passive_force(&measured));
        // (V1)
        let psi = self.isolator.force_per_volt(v, self.w_m);
        let rho = phi - self.elastic * x - self.alpha_a * self.w_m;
        let l = self.forget;
        self.s_pp = l * self.s_pp + psi * psi;
        self.s_pr = l * self.s_pr + psi * rho;
        self.s_pu = l * self.s_pu + psi * psi * self.u;
        self.s_n = l * self.s_n + 1.0;
        let determined = self.s_pp > self.min_psi2 * self.s_n;
        let (u_hat, u_bar) = if determined {
            (self.s_pr / self.s_pp, self.s_pu / self.s_pp)
        } else {
            (f64::NAN, f64::NAN)
        };
        let verdict = if !determined {
            self.exceeded = 0.0;
            if self.alarm.is_fault() {
                self.alarm
            } else {
                Verdict::Undetermined
            }
        } else if (u_hat - u_bar).abs() > self.threshold {
            self.exceeded += self.dt;
            if self.exceeded >= self.confirm {
                self.alarm = if u_hat.abs() < self.threshold {
                    Verdict::Coil
                } else {
                    Verdict::StuckVoltage
                };
            }
            if self.alarm.is_fault() {
                self.alarm
            } else {
                Verdict::Healthy
            }
        } else {
            self.exceeded = 0.0;
            self.alarm = Verdict::Healthy;
            Verdict::Healthy
        };
        VoltageDecision {
            passive,
            u: self.u,
            u_hat,
            u_bar,
            verdict,
            since: self.exceeded,
        }
    }

    /// `w_m` one interval on, eq (3) by RK4 with `v` linear from `v0` to `v1`.
    #[inline(always)]
    fn advance_model(&self, w: f64, v0: f64, v1: f64) -> f64 {
        let (h, vm) = (self.dt, 0.5 * (v0 + v1));
        let iso = &self.isolator;
        let k1 = iso.hysteresis_rate(v0, w, 0.0);
        let k2 = iso.hysteresis_rate(vm, w + 0.5 * h * k1, 0.0);
        let k3 = iso.hysteresis_rate(vm, w + 0.5 * h * k2, 0.0);
        let k4 = iso.hysteresis_rate(v1, w + h * k3, 0.0);
        w + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    }
}

/// What [`detect_controlled`] adds to a [`crate::Detection`]: the voltages it compared.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VoltageTrace {
    /// Effective voltage the detector assumed [V].
    pub u: Vec<f64>,
    /// Voltage the damper acted with, estimated (NaN while undetermined) [V].
    pub u_hat: Vec<f64>,
    /// The voltage test's own verdict.
    pub verdict: Vec<Verdict>,
}

/// The offline detector of `monitor` under control: the front end and voltage test above
/// on `x, v, Phi` and the commanded `V`, the passive stages on the equivalent passive
/// force, and the verdicts merged (a confirmed voltage fault names the sample, and its
/// event replaces any bearing event that overlaps it, which the wrong voltage caused).
///
/// Errors: as [`crate::detect_with`], and `Input` if `commanded` differs in length.
#[allow(clippy::too_many_arguments)] // the signals and the damper
pub fn detect_controlled<O, H, Df, Dc>(
    monitor: &crate::Monitor<O, H, Df, Dc>,
    params: &IsolatorParams,
    damper: &MrDamper,
    settings: &VoltageTestSettings,
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    commanded: &[f64],
) -> crate::Result<(crate::Detection, VoltageTrace)>
where
    O: crate::DisturbanceObserver,
    H: crate::HealthyModel,
    Df: crate::Differentiator,
    Dc: crate::DecisionStage,
{
    use crate::alarm::{record_event, AlarmTracker};
    use crate::error::Error;
    use crate::stages::Decision;
    damper.validate()?;
    let n = t.len();
    for (name, len) in [("x", x.len()), ("v", v.len()), ("phi", phi.len()), ("u", commanded.len())] {
        if len != n {
            return Err(Error::Input {
                name,
                problem: format!("has length {len}, must match t ({n})"),
            });
        }
    }
    let dt = monitor.detector().dt();
    let mut test = VoltageTest::new(params, damper, dt, settings);
    let mut phi_p = Vec::with_capacity(n);
    let mut trace = VoltageTrace {
        u: Vec::with_capacity(n),
        u_hat: Vec::with_capacity(n),
        verdict: Vec::with_capacity(n),
    };
    for i in 0..n {
        let d = test.update(x[i], v[i], phi[i], commanded[i]);
        phi_p.push(d.passive.phi);
        trace.u.push(d.u);
        trace.u_hat.push(d.u_hat);
        trace.verdict.push(d.verdict);
    }
    let mut det = crate::detect_with(monitor, t, x, v, &phi_p, None)?;
    // Voltage events, and the bearing events they explain.
    let mut tracker = AlarmTracker::default();
    let mut events = Vec::new();
    let mut since = 0.0;
    for i in 0..n {
        let verdict = trace.verdict[i];
        since = if verdict.is_fault() { since + dt } else { 0.0 };
        let decision = Decision {
            verdict: if verdict.is_fault() { verdict } else { Verdict::Healthy },
            since: if verdict.is_fault() { since + settings.confirm - dt } else { 0.0 },
            event_size: [trace.u_hat[i], f64::NAN],
            ..Decision::UNDETERMINED
        };
        let change = tracker.update(t[i], &decision);
        if let Some(closed) = change.closed {
            record_event(&mut events, closed);
        }
        if verdict.is_fault() {
            det.verdict[i] = verdict;
            det.alarm[i] = true;
        }
    }
    if let Some(open) = tracker.open() {
        record_event(&mut events, *open);
    }
    if !events.is_empty() {
        let overlaps = |e: &crate::AlarmEvent| {
            events.iter().any(|ve: &crate::AlarmEvent| {
                let e_end = e.end.unwrap_or(f64::INFINITY);
                let v_end = ve.end.unwrap_or(f64::INFINITY);
                e.start < v_end && ve.start - 1.0 < e_end
            })
        };
        det.events.retain(|e| !overlaps(e));
        det.events.extend(events);
        det.events
            .sort_by(|a, b| a.start.partial_cmp(&b.start).unwrap_or(std::cmp::Ordering::Equal));
        // A bearing verdict inside a voltage event's span is the wrong voltage's echo.
        for i in 0..n {
            if matches!(det.verdict[i], Verdict::Stiffness | Verdict::Damping)
                && det.events.iter().any(|e| {
                    matches!(e.kind, Verdict::Coil | Verdict::StuckVoltage)
                        && t[i] >= e.start - 1.0
                        && e.end.is_none_or(|end| t[i] < end)
                })
            {
                det.verdict[i] = Verdict::Healthy;
                det.alarm[i] = false;
            }
        }
    }
    Ok((det, trace))
}
