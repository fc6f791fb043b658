//! Control laws for the semi-active MR damper: the stage the simulator calls once per
//! sample, before the step, with the measured state; its command is saturated to
//! `[0, V_max]` and held over the step (a DAC's zero-order hold).

use crate::error::{Error, Result};

/// How the commanded voltage `V` is chosen at each sample.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlLaw {
    /// `V = 0`: the damper as a passive device at its lowest setting.
    PassiveOff,
    /// `V = V_max`: the damper as a passive device at its highest setting.
    PassiveOn,
    /// Lyapunov control (Jansen & Dyke 2000, their eq for a single damper, after
    /// Leitmann 1994): with the structure's energy `E = m v^2 / 2 + ...` as the Lyapunov
    /// function, the controllable force `-u (alpha_b w + c0_b v)` changes it at the rate
    /// `-u v (alpha_b w + c0_b v)`, so `V = V_max H(v (alpha_b w + c0_b v))`: full
    /// voltage whenever the controllable force removes energy, none otherwise. `w` is what
    /// the damper's force measurement gives ((D1) inverted).
    Lyapunov,
    /// Clipped control (Dyke, Spencer, Sain & Carlson 1996): the damper is switched to
    /// follow a desired force, `V = V_max H((f_c - f) f)` with `f = u (alpha_b w + c0_b v)`
    /// the controllable force now (its sign, at `u = 0`, that of `alpha_b w + c0_b v`).
    /// The desired force here is a viscous one, `f_c = c_d v` [N s/m]: the optimal
    /// (LQR) force of a single degree of freedom weighted on its velocity.
    Clipped {
        /// `c_d` [N s/m] of the desired force.
        c_desired: f64,
    },
    /// A given command `V[k]` at each sample `k` [V] (saturated).
    Record(Vec<f64>),
}

impl ControlLaw {
    /// The law's name as the Python API spells it.
    pub fn name(&self) -> &'static str {
        match self {
            ControlLaw::PassiveOff => "passive-off",
            ControlLaw::PassiveOn => "passive-on",
            ControlLaw::Lyapunov => "semiactive",
            ControlLaw::Clipped { .. } => "clipped",
            ControlLaw::Record(_) => "record",
        }
    }

    /// `Err(Input)` if a record is not one command per sample of a run of `len` samples.
    pub fn check_len(&self, len: usize) -> Result<()> {
        if let ControlLaw::Record(v) = self {
            if v.len() != len {
                return Err(Error::Input {
                    name: "control",
                    problem: format!(
                        "has {} commanded voltages, must have one per sample ({len})",
                        v.len()
                    ),
                });
            }
            if let Some(i) = v.iter().position(|c| !c.is_finite()) {
                return Err(Error::Input {
                    name: "control",
                    problem: format!("voltage [{i}] = {} is not finite", v[i]),
                });
            }
        }
        Ok(())
    }

    /// The command at sample `k` (before saturation), from the measured velocity `v`, the
    /// controllable force per volt `per_volt = alpha_b w + c0_b v` [N/V] and the effective
    /// voltage `u` [V].
    #[inline(always)]
    pub fn command(&self, k: usize, v_max: f64, v: f64, per_volt: f64, u: f64) -> f64 {
        match self {
            ControlLaw::PassiveOff => 0.0,
            ControlLaw::PassiveOn => v_max,
            ControlLaw::Lyapunov => {
                if v * per_volt > 0.0 {
                    v_max
                } else {
                    0.0
                }
            }
            ControlLaw::Clipped { c_desired } => {
                if (c_desired * v - u * per_volt) * per_volt > 0.0 {
                    v_max
                } else {
                    0.0
                }
            }
            ControlLaw::Record(values) => values[k],
        }
    }
}
