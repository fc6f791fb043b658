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
//! `|u_hat - u_bar| > h` (default a tenth of `V_max`) has held for `confirm`; it is a
//! coil/driver fault if the voltage estimated from the samples since the exceedance
//! began (least squares anchored there, so that the voltage from before the fault does
//! not blend in) is below `h` (no voltage whatever is commanded) and a stuck voltage at
//! that level otherwise. A voltage stuck at 0 V is a coil fault by this
//! definition, and one stuck at the level that is being commanded cannot be seen.

use serde::{Deserialize, Serialize};

use crate::decision::verdict::Verdict;
use crate::model::mr_damper::{MrDamper, MrIsolator};
use crate::model::params::IsolatorParams;
use crate::sample::Sample;
use crate::stages::IsolatorModel;

/// The voltage test's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VoltageTestSettings {
    /// Memory `tau` of the forgetting least squares [s].
    pub memory: f64,
    /// Threshold `h` on `|u_hat - u_bar|` [V]; NaN: a tenth of `V_max`.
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

/// The share of the unexplained force's variance a voltage fault must leave at most.
const EXPLAINED: f64 = 0.5;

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

/// Forgetting sums of one regressor `g` against the unexplained force `rho'`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct Regressor {
    s: f64,
    ss: f64,
    sr: f64,
}

impl Regressor {
    #[inline(always)]
    fn add(&mut self, l: f64, g: f64, r: f64) {
        self.s = l * self.s + g;
        self.ss = l * self.ss + g * g;
        self.sr = l * self.sr + g * r;
    }

    /// Slope and residual sum of squares of `rho' = a g + e` given the shared sums
    /// `n`, `sum rho'`, `sum rho'^2`.
    #[inline(always)]
    fn fit(&self, n: f64, sr: f64, srr: f64) -> (f64, f64) {
        let sgg = self.ss - self.s * self.s / n;
        let sgr = self.sr - self.s * sr / n;
        let centred = srr - sr * sr / n;
        if !(sgg > 0.0) {
            return (0.0, centred);
        }
        (sgr / sgg, centred - sgr * sgr / sgg)
    }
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
    state: VoltageState,
}

/// What a [`VoltageTest`] accumulates sample by sample (its settings and derived
/// constants aside): a fresh test has the default, and a checkpoint stores it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub(crate) struct VoltageState {
    samples: u64,
    /// The effective voltage `u[k]` and the (saturated) command held since the sample.
    u: f64,
    commanded: f64,
    w_m: f64,
    v_prev: f64,
    s_pp: f64,
    s_pr: f64,
    s_pu: f64,
    s_n: f64,
    /// The unexplained force `rho' = rho - u psi`: its sums, and against `psi`, `x`, `v`.
    s_r: f64,
    s_rr: f64,
    on_psi: Regressor,
    on_x: Regressor,
    on_v: Regressor,
    exceeded: f64,
    /// Least-squares sums anchored at the exceedance's start: `sum psi^2`, `sum psi rho`.
    a_pp: f64,
    a_pr: f64,
    /// `Undetermined` (the default) until the first determined sample.
    alarm: Verdict,
}

impl VoltageState {
    /// Whether every stored number is finite (a corrupted checkpoint is refused).
    pub(crate) fn is_finite(&self) -> bool {
        [
            self.u,
            self.commanded,
            self.w_m,
            self.v_prev,
            self.s_pp,
            self.s_pr,
            self.s_pu,
            self.s_n,
            self.s_r,
            self.s_rr,
            self.exceeded,
            self.a_pp,
            self.a_pr,
        ]
        .into_iter()
        .chain(
            [self.on_psi, self.on_x, self.on_v]
                .iter()
                .flat_map(|r| [r.s, r.ss, r.sr]),
        )
        .all(f64::is_finite)
    }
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
            0.1 * damper.v_max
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
            state: VoltageState::default(),
        }
    }

    /// Forgets every sample.
    pub fn reset(&mut self) {
        self.state = VoltageState::default();
    }

    /// The evolving state (for a checkpoint).
    pub(crate) fn state(&self) -> &VoltageState {
        &self.state
    }

    /// Puts back a state from [`VoltageTest::state`] of a test built alike.
    pub(crate) fn set_state(&mut self, state: VoltageState) {
        self.state = state;
    }

    /// A sample the sensors dropped: the driver's voltage goes on (it depends on the
    /// command alone, (D4)), the force model and the sums wait for the next measured
    /// sample, and the decision holds (an alarm stays raised, anything else is
    /// undetermined). `passive` is the dropped sample itself, for the detector to bridge.
    pub fn hold(&mut self, x: f64, v: f64, phi: f64, commanded: f64) -> VoltageDecision {
        let damper = *self.isolator.damper();
        let s = &mut self.state;
        if s.samples > 0 {
            s.u = MrDamper::next_voltage(s.u, s.commanded, self.decay);
        }
        s.commanded = damper.saturate(commanded);
        VoltageDecision {
            passive: Sample::passive(x, v, phi),
            u: s.u,
            u_hat: f64::NAN,
            u_bar: f64::NAN,
            verdict: if s.alarm.is_fault() {
                s.alarm
            } else {
                Verdict::Undetermined
            },
            since: s.exceeded,
        }
    }

    /// Takes in the measured `x, v, Phi` and the commanded voltage `V` of one sample.
    #[inline]
    pub fn update(&mut self, x: f64, v: f64, phi: f64, commanded: f64) -> VoltageDecision {
        let damper = *self.isolator.damper();
        if self.state.samples == 0 {
            self.state.u = 0.0;
            self.state.w_m = self.isolator.hysteretic_state(&Sample::passive(x, v, phi));
        } else {
            // (D4) over the interval the previous command was held, as the plant does.
            self.state.u = MrDamper::next_voltage(self.state.u, self.state.commanded, self.decay);
            self.state.w_m = self.advance_model(self.state.w_m, self.state.v_prev, v);
        }
        self.state.samples += 1;
        self.state.commanded = damper.saturate(commanded);
        self.state.v_prev = v;
        let measured = Sample {
            x,
            v,
            phi,
            u: self.state.u,
        };
        let passive = Sample::passive(x, v, self.isolator.equivalent_passive_force(&measured));
        // (V1)
        let psi = self.isolator.force_per_volt(v, self.state.w_m);
        let rho = phi - self.elastic * x - self.alpha_a * self.state.w_m;
        let l = self.forget;
        self.state.s_pp = l * self.state.s_pp + psi * psi;
        self.state.s_pr = l * self.state.s_pr + psi * rho;
        self.state.s_pu = l * self.state.s_pu + psi * psi * self.state.u;
        self.state.s_n = l * self.state.s_n + 1.0;
        // (V2): which single change explains the force the voltage does not, one
        // proportional to psi (a voltage fault), to x (the stiffness drift of w) or to v
        // (extra damping)? In the near-linear range psi ~ (alpha_b / D) x + c0_b v, so
        // it is the mix, not psi alone, that names a voltage fault.
        let r = rho - self.state.u * psi;
        self.state.s_r = l * self.state.s_r + r;
        self.state.s_rr = l * self.state.s_rr + r * r;
        self.state.on_psi.add(l, psi, r);
        self.state.on_x.add(l, x, r);
        self.state.on_v.add(l, v, r);
        let determined = self.state.s_pp > self.min_psi2 * self.state.s_n;
        let (deviation, best) = {
            let (n, sr, srr) = (self.state.s_n, self.state.s_r, self.state.s_rr);
            let (d, rss_psi) = self.state.on_psi.fit(n, sr, srr);
            let (_, rss_x) = self.state.on_x.fit(n, sr, srr);
            let (_, rss_v) = self.state.on_v.fit(n, sr, srr);
            let centred = srr - sr * sr / n;
            (
                d,
                rss_psi < rss_x && rss_psi < rss_v && rss_psi < EXPLAINED * centred,
            )
        };
        let (u_hat, u_bar) = if determined {
            let u_bar = self.state.s_pu / self.state.s_pp;
            (u_bar + deviation, u_bar)
        } else {
            (f64::NAN, f64::NAN)
        };
        let deviation = (u_hat - u_bar).abs();
        let verdict = if !determined {
            if self.state.alarm.is_fault() {
                self.state.alarm
            } else {
                Verdict::Undetermined
            }
        } else if self.state.alarm.is_fault() {
            // An alarm holds until the voltage agrees again (half the threshold), whichever
            // single change explains the rest best meanwhile.
            if deviation < 0.5 * self.threshold {
                self.state.exceeded = 0.0;
                self.state.alarm = Verdict::Healthy;
            } else {
                self.state.exceeded += self.dt;
                self.state.a_pp += psi * psi;
                self.state.a_pr += psi * rho;
                self.state.alarm = self.kind();
            }
            self.state.alarm
        } else if best && deviation > self.threshold {
            if self.state.exceeded == 0.0 {
                (self.state.a_pp, self.state.a_pr) = (0.0, 0.0);
            }
            self.state.exceeded += self.dt;
            self.state.a_pp += psi * psi;
            self.state.a_pr += psi * rho;
            if self.state.exceeded >= self.confirm {
                self.state.alarm = self.kind();
                self.state.alarm
            } else {
                Verdict::Healthy
            }
        } else {
            self.state.exceeded = 0.0;
            self.state.alarm = Verdict::Healthy;
            Verdict::Healthy
        };
        VoltageDecision {
            passive,
            u: self.state.u,
            u_hat,
            u_bar,
            verdict,
            since: self.state.exceeded,
        }
    }

    /// Coil or stuck voltage, from the voltage the damper acted with since the
    /// exceedance began (least squares anchored there: the forgetting estimate still
    /// mixes in the voltage from before the fault).
    #[inline(always)]
    fn kind(&self) -> Verdict {
        if (self.state.a_pr / self.state.a_pp).abs() < self.threshold {
            Verdict::Coil
        } else {
            Verdict::StuckVoltage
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
    /// The voltage it should have acted with, under the same weights [V].
    pub u_bar: Vec<f64>,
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
    use crate::decision::alarm::{record_event, AlarmTracker};
    use crate::error::Error;
    use crate::stages::Decision;
    damper.validate()?;
    let n = t.len();
    for (name, len) in [
        ("x", x.len()),
        ("v", v.len()),
        ("phi", phi.len()),
        ("u", commanded.len()),
    ] {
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
        u_bar: Vec::with_capacity(n),
        verdict: Vec::with_capacity(n),
    };
    for i in 0..n {
        let d = test.update(x[i], v[i], phi[i], commanded[i]);
        phi_p.push(d.passive.phi);
        trace.u.push(d.u);
        trace.u_hat.push(d.u_hat);
        trace.u_bar.push(d.u_bar);
        trace.verdict.push(d.verdict);
    }
    let mut det = crate::detect_with(monitor, t, x, v, &phi_p, None)?;
    // Voltage events, and the bearing events they explain.
    let mut tracker = AlarmTracker::default();
    let mut events = Vec::new();
    let mut since = 0.0;
    // A voltage event's size is the voltage the damper acts with: its last estimate while
    // the test could tell (the record's quiet end leaves it undetermined).
    let mut level = f64::NAN;
    for (i, &time) in t.iter().enumerate() {
        let verdict = trace.verdict[i];
        if trace.u_hat[i].is_finite() {
            level = trace.u_hat[i];
        }
        since = if verdict.is_fault() { since + dt } else { 0.0 };
        let decision = Decision {
            verdict: if verdict.is_fault() {
                verdict
            } else {
                Verdict::Healthy
            },
            since: if verdict.is_fault() {
                since + settings.confirm - dt
            } else {
                0.0
            },
            event_size: [level, f64::NAN],
            ..Decision::UNDETERMINED
        };
        let change = tracker.update(time, &decision);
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
        det.events.sort_by(|a, b| {
            a.start
                .partial_cmp(&b.start)
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        // A bearing verdict inside a voltage event's span is the wrong voltage's echo.
        for (i, &time) in t.iter().enumerate() {
            if matches!(det.verdict[i], Verdict::Stiffness | Verdict::Damping)
                && det.events.iter().any(|e| {
                    matches!(e.kind, Verdict::Coil | Verdict::StuckVoltage)
                        && time >= e.start - 1.0
                        && e.end.is_none_or(|end| time < end)
                })
            {
                det.verdict[i] = Verdict::Healthy;
                det.alarm[i] = false;
            }
        }
    }
    Ok((det, trace))
}
