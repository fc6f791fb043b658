//! The isolator's force from accelerations: the isolated masses' equation of motion,
//! summed over the base slab and every floor above it (the storeys' internal forces
//! cancel in the sum), eq (1) with the superstructure:
//!
//! ```text
//! sum_i m_i a_i + c v + Phi = 0   =>   Phi = -sum_i m_i a_i - c v
//! ```
//!
//! `a_i` absolute accelerations, `m_0` the base slab, `c` the isolator's viscous damping.
//! With the paper's single mass this is `Phi = -m a_base - c v`.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::sensors::front_end::{Channels, MASS_SUM_TOLERANCE, MAX_FLOORS};

/// The masses whose accelerations are measured and the isolator's damping `c`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BaseShear {
    /// Base slab mass [kg] (the whole isolated mass without floors).
    pub base: f64,
    /// Floor masses [kg], storey 1 first; `floors` of them used.
    pub floor_masses: [f64; MAX_FLOORS],
    /// Floors measured.
    pub floors: usize,
    /// Isolator damping `c` [N s/m].
    pub c: f64,
}

impl BaseShear {
    /// The paper's single mass `m` (`masses = None`), or `masses = [base slab, storey 1,
    /// ...]` summing to `m` within [`MASS_SUM_TOLERANCE`].
    ///
    /// Errors: `Input` naming `masses` when empty, longer than `MAX_FLOORS + 1`, with a
    /// mass not finite and > 0, or not summing to `m`.
    pub fn new(m: f64, c: f64, masses: Option<&[f64]>) -> Result<Self> {
        let masses = masses.unwrap_or(std::slice::from_ref(&m));
        let bad = |problem: String| Error::Input {
            name: "masses",
            problem,
        };
        if masses.is_empty() || masses.len() > MAX_FLOORS + 1 {
            return Err(bad(format!(
                "has {} entries, must have 1 (the base slab) to {} (slab and {MAX_FLOORS} floors)",
                masses.len(),
                MAX_FLOORS + 1
            )));
        }
        if let Some(i) = masses.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(bad(format!(
                "element {i} is {}, must be finite and > 0",
                masses[i]
            )));
        }
        let sum: f64 = masses.iter().sum();
        if !((sum - m).abs() <= MASS_SUM_TOLERANCE * m) {
            return Err(bad(format!(
                "sums to {sum} kg, must equal params.m = {m} kg within a relative \
                 {MASS_SUM_TOLERANCE:e} (the isolated mass is the slab plus every floor; \
                 pass params with the building's own m)"
            )));
        }
        let mut floor_masses = [0.0; MAX_FLOORS];
        floor_masses[..masses.len() - 1].copy_from_slice(&masses[1..]);
        Ok(Self {
            base: masses[0],
            floor_masses,
            floors: masses.len() - 1,
            c,
        })
    }

    /// Whether decoded masses are ones [`Self::new`] accepts (their sum not rechecked).
    pub(crate) fn is_consistent(&self) -> bool {
        self.floors <= MAX_FLOORS
            && self.c.is_finite()
            && std::iter::once(&self.base)
                .chain(&self.floor_masses[..self.floors])
                .all(|m| m.is_finite() && *m > 0.0)
    }

    /// `sum_i m_i a_i` [N], NaN if an acceleration used is non-finite.
    #[inline(always)]
    pub fn inertia(&self, ch: &Channels) -> f64 {
        let mut total = self.base * ch.a_base;
        for (m, a) in self.floor_masses[..self.floors].iter().zip(&ch.a_floors) {
            total += m * a;
        }
        total
    }

    /// `Phi = -sum_i m_i a_i - c v`.
    #[inline(always)]
    pub fn restoring_force(&self, ch: &Channels, v: f64) -> f64 {
        -self.inertia(ch) - self.c * v
    }
}
