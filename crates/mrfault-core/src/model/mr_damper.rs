//! The semi-active MR damper: the paper's Bouc-Wen isolator whose force coefficients
//! depend on the damper's effective voltage as in Spencer, Dyke, Sain & Carlson (1997),
//! with the current driver's first-order lag.
//!
//! ```text
//! (D1)  Phi = alpha0 kappa x + alpha(u) w + c0(u) v
//! (D2)  alpha(u) = alpha_a + alpha_b u,    alpha_a = (1 - alpha0) D kappa   (the paper's)
//! (D3)  c0(u)    = c0_b u                  (c0_a is the structure's c of eq 1)
//! (D4)  u' = -eta (u - V),                 V commanded, saturated to [0, V_max]
//! (3)   w' = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D    unchanged
//! ```
//!
//! One Bouc-Wen element (the paper's own choice, "the internal parameters of the Bouc-Wen
//! model can be manipulated by applying a voltage") rather than a bearing and a damper
//! each with its own hysteretic variable: with one measured force, two hysteretic states
//! cannot both be recovered, while (D1) keeps `w` observable from `(x, v, Phi, u)` and the
//! paper's detector applicable (docs/mr_damper.md says more).
//!
//! **The driver, sampled.** The controller holds `V` over each sampling interval (a DAC's
//! zero-order hold), so (D4) has the exact solution `u[k+1] = V[k] + (u[k] - V[k])
//! exp(-eta dt)`; the plant and the detector both use it, so the detector reproduces the
//! effective voltage from the commanded one bit for bit. Between samples `u` is taken
//! linear, the same interpolation the detector applies to every input.

use crate::error::{check_param, Error, Result};
use crate::model::bouc_wen::BoucWen;
use crate::model::params::IsolatorParams;
use crate::sample::Sample;
use crate::stages::IsolatorModel;

/// The bound on [`MrDamper::held_commands`]'s `every`, as its errors state it.
pub const HELD_EVERY_BOUND: &str = ">= 1 (controller steps per logged sample)";

/// Spencer et al. (1997), Table 1 (the prototype damper): `alpha_a` [N/cm].
pub const SPENCER_ALPHA_A: f64 = 140.0;
/// Spencer et al. (1997), Table 1: `alpha_b` [N/(cm V)].
pub const SPENCER_ALPHA_B: f64 = 695.0;
/// Spencer et al. (1997), Table 1: `c0_b` [N s/(cm V)].
pub const SPENCER_C0_B: f64 = 3.50;
/// Spencer et al. (1997), Table 1: the Bouc-Wen `A` [-] of the prototype.
pub const SPENCER_A: f64 = 301.0;
/// Spencer et al. (1997), Table 1: `gamma = beta` [1/cm^2] of the prototype.
pub const SPENCER_GAMMA_BETA: f64 = 363.0;
/// Spencer et al. (1997), Table 1: the current driver's rate `eta` [1/s].
pub const SPENCER_ETA: f64 = 190.0;
/// Dyke et al. (1996): the current driver's input saturates at 2.25 V.
pub const DYKE_V_MAX: f64 = 2.25;

/// The voltage-dependent part of the damper and its driver.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MrDamper {
    /// `alpha_b` [N/V]: how much the hysteretic force coefficient grows per volt (D2).
    pub alpha_b: f64,
    /// `c0_b` [N s/(m V)]: how much the viscous coefficient grows per volt (D3).
    pub c0_b: f64,
    /// `eta` [1/s]: the current driver's rate (D4).
    pub eta: f64,
    /// `V_max` [V]: the largest commanded voltage.
    pub v_max: f64,
}

impl MrDamper {
    /// Spencer's prototype scaled to the isolator `params` (docs/mr_damper.md, "Scaling"):
    ///
    /// - the damper's share `s` of the 0 V hysteretic force is the one that makes its
    ///   controllable force at `V_max` equal to the passive isolator's,
    ///   `s alpha_b / alpha_a V_max = 1`, so `alpha_b = alpha_a / V_max` in the paper's
    ///   units (`alpha_a = (1 - alpha0) D kappa`);
    /// - forces scale by `S = s alpha_a w0 / (alpha_a^S z_max^S)` (the damper's 0 V
    ///   hysteretic force over the prototype's, lengths and times kept, as the record is
    ///   the same), so `c0_b = S c0_b^S`, with `z_max^S = sqrt(A^S / (gamma^S + beta^S))`
    ///   the prototype's Bouc-Wen bound;
    /// - `eta` and `V_max` as published.
    pub fn scaled_to(params: &IsolatorParams) -> Self {
        let alpha_a = params.hysteretic_force();
        let share = SPENCER_ALPHA_A / (SPENCER_ALPHA_B * DYKE_V_MAX);
        // Prototype in SI: N/cm -> N/m is x100, cm -> m is /100.
        let z_max = (SPENCER_A / (2.0 * SPENCER_GAMMA_BETA)).sqrt() * 1e-2; // [m]
        let alpha_a_si = SPENCER_ALPHA_A * 1e2; // [N/m]
        let force_scale = share * alpha_a * params.w0() / (alpha_a_si * z_max);
        Self {
            alpha_b: share * alpha_a * SPENCER_ALPHA_B / SPENCER_ALPHA_A,
            c0_b: force_scale * SPENCER_C0_B * 1e2,
            eta: SPENCER_ETA,
            v_max: DYKE_V_MAX,
        }
    }

    /// `Err(Parameter)` naming the first value out of range.
    pub fn validate(&self) -> Result<()> {
        check_param("alpha_b", self.alpha_b, |v| v >= 0.0, ">= 0")?;
        check_param("c0_b", self.c0_b, |v| v >= 0.0, ">= 0")?;
        check_param("eta", self.eta, |v| v > 0.0, "> 0")?;
        check_param("v_max", self.v_max, |v| v >= 0.0, ">= 0")?;
        Ok(())
    }

    /// `V` saturated to `[0, V_max]` (a NaN command is taken as 0 V: the driver's
    /// fail-safe).
    #[inline(always)]
    pub fn saturate(&self, command: f64) -> f64 {
        if command > 0.0 {
            command.min(self.v_max)
        } else {
            0.0
        }
    }

    /// `exp(-eta dt)`, the driver's decay over one sampling interval.
    #[inline]
    pub fn decay(&self, dt: f64) -> f64 {
        (-self.eta * dt).exp()
    }

    /// The effective voltage one interval on, (D4) solved with `V` held:
    /// `V + (u - V) decay`.
    #[inline(always)]
    pub fn next_voltage(u: f64, commanded: f64, decay: f64) -> f64 {
        commanded + (u - commanded) * decay
    }

    /// The command to log when a controller runs `every` times faster than the
    /// monitor samples: for each logged interval of `every dt`, the one command that,
    /// held over the interval, takes the driver (D4) where the controller's own commands
    /// `commanded` (one per `dt`, each saturated) take it. (D4) is linear, so over an
    /// interval from `u_k` to `u_{k+1}` (the driver run on the controller's commands from
    /// 0 V) the held command is `(u_{k+1} - d u_k) / (1 - d)`, `d = exp(-eta every dt)`: a
    /// weighted mean of the commands inside, within `[0, V_max]` up to rounding (clamped
    /// there). Logging every `every`-th command instead makes the detector rebuild a
    /// wrong effective voltage at every switch, which the bearing stage reads as a fault.
    ///
    /// `out` gets one command per logged sample (`commanded.len()` divided by `every`,
    /// rounded up); a last, incomplete interval repeats the command before it (the
    /// commands of a lone interval are averaged over what there is).
    ///
    /// Errors: `Parameter` for `dt` not finite and > 0 or `every` = 0; `Input` naming
    /// `voltage` if `commanded` is empty or holds a non-finite command.
    pub fn held_commands(
        &self,
        commanded: &[f64],
        dt: f64,
        every: usize,
        out: &mut Vec<f64>,
    ) -> Result<()> {
        check_param("dt", dt, |dt| dt > 0.0, "> 0 [s]")?;
        if every == 0 {
            return Err(Error::Parameter {
                name: "every",
                value: 0.0,
                bound: HELD_EVERY_BOUND.into(),
            });
        }
        let problem = if commanded.is_empty() {
            Some("is empty".to_string())
        } else {
            commanded
                .iter()
                .position(|v| !v.is_finite())
                .map(|i| format!("element {i} = {} is not finite", commanded[i]))
        };
        if let Some(problem) = problem {
            return Err(Error::Input {
                name: "voltage",
                problem,
            });
        }
        out.clear();
        let (fine, coarse) = (self.decay(dt), self.decay(dt * every as f64));
        let mut u = 0.0;
        for chunk in commanded.chunks(every) {
            let start = u;
            for &v in chunk {
                u = Self::next_voltage(u, self.saturate(v), fine);
            }
            let held = if chunk.len() == every || out.is_empty() {
                let d = if chunk.len() == every {
                    coarse
                } else {
                    self.decay(dt * chunk.len() as f64)
                };
                ((u - d * start) / (1.0 - d)).clamp(0.0, self.v_max)
            } else {
                out[out.len() - 1]
            };
            out.push(held);
        }
        Ok(())
    }

    /// The effective voltage `u[k]` at every sample of the commanded `V[k]` (each
    /// saturated), from `u[0] = 0`, into `out` (same length as `commanded`).
    pub fn effective_voltage(&self, commanded: &[f64], dt: f64, out: &mut [f64]) {
        let decay = self.decay(dt);
        let mut u = 0.0;
        for (o, &v) in out.iter_mut().zip(commanded) {
            *o = u;
            u = Self::next_voltage(u, self.saturate(v), decay);
        }
    }
}

/// The isolator of (D1)-(D3): the paper's Bouc-Wen element with voltage-dependent force
/// coefficients; `u` in [`IsolatorModel`] is the effective voltage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MrIsolator {
    law: BoucWen,
    damper: MrDamper,
    /// `alpha0 kappa` [N/m].
    elastic: f64,
    /// `alpha_a = (1 - alpha0) D kappa` [N].
    alpha_a: f64,
    /// `1 / alpha_a`: at 0 V, `w_hat` with the passive isolator's own arithmetic.
    inv_alpha_a: f64,
    w0: f64,
}

impl MrIsolator {
    /// The isolator `params` with the damper `damper` (both validated).
    pub fn new(params: &IsolatorParams, damper: &MrDamper) -> Self {
        Self {
            law: BoucWen::new(params),
            damper: *damper,
            elastic: params.elastic_stiffness(),
            alpha_a: params.hysteretic_force(),
            inv_alpha_a: 1.0 / params.hysteretic_force(),
            w0: params.w0(),
        }
    }

    /// Its damper.
    pub fn damper(&self) -> &MrDamper {
        &self.damper
    }

    /// The controllable force per volt, `alpha_b w + c0_b v` [N/V]: (D1) is
    /// `Phi(u=0) + u` times this.
    #[inline(always)]
    pub fn force_per_volt(&self, v: f64, w: f64) -> f64 {
        self.damper.alpha_b * w + self.damper.c0_b * v
    }

    /// The restoring force the paper's passive isolator would give at the same `x` and
    /// `w`, from a measured `Phi` at effective voltage `u`:
    /// `alpha0 kappa x + alpha_a w_hat`, `w_hat` from (D1) inverted. The passive
    /// detector fed this force sees the controllable force `u (alpha_b w + c0_b v)` as
    /// part of the external excitation, which its observer estimates (docs/mr_damper.md).
    /// At `u = 0`, or with both voltage coefficients zero, it is `Phi` itself, bit for
    /// bit.
    #[inline(always)]
    pub fn equivalent_passive_force(&self, y: &Sample) -> f64 {
        if y.u == 0.0 || (self.damper.alpha_b == 0.0 && self.damper.c0_b == 0.0) {
            return y.phi;
        }
        self.elastic * y.x + self.alpha_a * self.hysteretic_state(y)
    }
}

impl IsolatorModel for MrIsolator {
    #[inline(always)]
    fn hysteresis_rate(&self, v: f64, w: f64, _u: f64) -> f64 {
        self.law.rate(v, w)
    }

    #[inline(always)]
    fn elastic_stiffness(&self, _u: f64) -> f64 {
        self.elastic
    }

    /// `alpha(u) = alpha_a + alpha_b u`, (D2).
    #[inline(always)]
    fn hysteretic_force(&self, u: f64) -> f64 {
        self.alpha_a + self.damper.alpha_b * u
    }

    /// (D1) with the viscous part `c0_b u v`.
    #[inline(always)]
    fn restoring_force(&self, x: f64, v: f64, w: f64, u: f64) -> f64 {
        self.elastic * x + self.hysteretic_force(u) * w + self.damper.c0_b * u * v
    }

    /// `w_hat = (Phi - alpha0 kappa x - c0_b u v) / (alpha_a + alpha_b u)`, (D1) inverted
    /// (at 0 V exactly as [`crate::BoucWenIsolator`] computes it).
    #[inline(always)]
    fn hysteretic_state(&self, y: &Sample) -> f64 {
        if y.u == 0.0 {
            return (y.phi - self.elastic * y.x) * self.inv_alpha_a;
        }
        (y.phi - self.elastic * y.x - self.damper.c0_b * y.u * y.v) / self.hysteretic_force(y.u)
    }

    fn w_bound(&self) -> f64 {
        self.w0
    }
}

/// The damper's force, effective voltage and `w` under a prescribed motion (a force-
/// velocity test): `x[k], v[k]` at `t[k] = k dt` (v linear between samples), `V[k]`
/// commanded, `w` integrated by RK4 from 0 and `u` by [`MrDamper::effective_voltage`].
/// Returns `(force, u, w)`.
pub fn prescribed_motion(
    params: &IsolatorParams,
    damper: &MrDamper,
    dt: f64,
    x: &[f64],
    v: &[f64],
    commanded: &[f64],
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = x.len().min(v.len()).min(commanded.len());
    let iso = MrIsolator::new(params, damper);
    let mut u = vec![0.0; n];
    damper.effective_voltage(&commanded[..n], dt, &mut u);
    let mut force = Vec::with_capacity(n);
    let mut ws = Vec::with_capacity(n);
    let mut w = 0.0;
    for k in 0..n {
        force.push(iso.restoring_force(x[k], v[k], w, u[k]));
        ws.push(w);
        if k + 1 < n {
            let (v0, v1) = (v[k], v[k + 1]);
            let vm = 0.5 * (v0 + v1);
            let k1 = iso.law.rate(v0, w);
            let k2 = iso.law.rate(vm, w + 0.5 * dt * k1);
            let k3 = iso.law.rate(vm, w + 0.5 * dt * k2);
            let k4 = iso.law.rate(v1, w + dt * k3);
            w += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
    }
    (force, u, ws)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::isolator::BoucWenIsolator;

    #[test]
    fn zero_voltage_is_the_passive_isolator() {
        let p = IsolatorParams::default();
        let mr = MrIsolator::new(&p, &MrDamper::scaled_to(&p));
        let passive = BoucWenIsolator::new(&p);
        let y = Sample::passive(0.1, -0.3, 4.2e5);
        assert_eq!(mr.hysteretic_state(&y), passive.hysteretic_state(&y));
        assert_eq!(mr.equivalent_passive_force(&y), y.phi);
        assert_eq!(
            mr.restoring_force(0.1, 0.2, 0.3, 0.0),
            passive.restoring_force(0.1, 0.2, 0.3, 0.0)
        );
    }

    #[test]
    fn inversion_recovers_w_at_any_voltage() {
        let p = IsolatorParams::default();
        let mr = MrIsolator::new(&p, &MrDamper::scaled_to(&p));
        for &(x, v, w, u) in &[(0.1, 0.3, 0.2, 1.0), (-0.05, -0.4, -0.6, 2.25)] {
            let phi = mr.restoring_force(x, v, w, u);
            let w_hat = mr.hysteretic_state(&Sample { x, v, phi, u });
            assert!((w_hat - w).abs() < 1e-14, "{w_hat} vs {w}");
        }
    }

    /// Rounding of a few driver steps on volts (a handful of ulps of `V_max`).
    const HELD_TOLERANCE: f64 = 1e-12;

    #[test]
    fn held_commands_take_the_driver_where_the_controller_took_it() {
        let d = MrDamper::scaled_to(&IsolatorParams::default());
        let (dt, every) = (1e-3, 5);
        // A bang-bang controller switching at odd instants, with saturation to exercise.
        let commanded: Vec<f64> = (0..1003)
            .map(|j| {
                if (j * 7 / 13) % 3 == 0 {
                    3.0
                } else {
                    0.4 * (j % 4) as f64
                }
            })
            .collect();
        let mut fine = vec![0.0; commanded.len()];
        d.effective_voltage(&commanded, dt, &mut fine);
        let mut held = Vec::new();
        d.held_commands(&commanded, dt, every, &mut held).unwrap();
        assert_eq!(held.len(), commanded.len().div_ceil(every));
        let mut coarse = vec![0.0; held.len()];
        d.effective_voltage(&held, dt * every as f64, &mut coarse);
        // The defining property: at every logged instant the driver is where it was.
        for (k, &u) in coarse.iter().enumerate() {
            let want = fine[k * every];
            assert!(
                (u - want).abs() < HELD_TOLERANCE,
                "sample {k}: {u} vs {want}"
            );
        }
        assert!(held.iter().all(|&v| (0.0..=d.v_max).contains(&v)));
        // A controller as fast as the log: the saturated commands themselves.
        d.held_commands(&commanded, dt, 1, &mut held).unwrap();
        assert!(d.held_commands(&commanded, dt, 0, &mut held).is_err());
        assert!(d.held_commands(&[], dt, 5, &mut held).is_err());
        for (h, &v) in held.iter().zip(&commanded) {
            assert!((h - d.saturate(v)).abs() < HELD_TOLERANCE, "{h} vs {v}");
        }
    }

    #[test]
    fn driver_lag_reaches_the_command() {
        let d = MrDamper::scaled_to(&IsolatorParams::default());
        let mut out = vec![0.0; 200];
        d.effective_voltage(&[5.0; 200], 1e-3, &mut out);
        // Saturated to V_max, then u = V_max (1 - exp(-eta t)).
        let expect = d.v_max * (1.0 - (-d.eta * 0.1).exp());
        assert!((out[100] - expect).abs() < 1e-12);
        assert_eq!(out[0], 0.0);
    }
}
