//! The storeys above the isolated base slab: a shear building of `N` masses on springs
//! and dashpots, standing on the slab that the isolator carries. The isolated total
//! stays the plant's `m`: the slab's mass is `m` minus the storeys'.
//!
//! ```text
//! storey force  F_i = k_i (x_i - x_{i-1}) + c_i (v_i - v_{i-1}),  level 0 = the slab
//! slab          m_0 (x_0'' + a_g) = -c v_0 - Phi + F_1              (eq 1 with F_1)
//! storey i      m_i (x_i'' + a_g) = -F_i + F_{i+1}                  (F_{N+1} = 0)
//! ```
//!
//! `x_i` relative to the ground. Damping is stiffness-proportional, `c_i = (2 zeta /
//! omega_1) k_i`, `zeta` at the fixed-base fundamental mode `omega_1` (higher modes more
//! damped, as in a classical Rayleigh model without the mass term).

use nalgebra::{DMatrix, SymmetricEigen};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Most storeys: a fixed bound, so that the building front end's floors fit on the stack.
pub const MAX_STOREYS: usize = 16;

/// A shear building above the base slab.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Superstructure {
    masses: Vec<f64>,
    stiffness: Vec<f64>,
    damping_ratio: f64,
    /// Storey dashpots `c_i` [N s/m].
    damping: Vec<f64>,
    /// Fixed-base fundamental angular frequency [rad/s].
    omega1: f64,
}

impl Superstructure {
    /// Storey masses [kg] and storey stiffnesses [N/m] (storey 1, above the slab, first;
    /// `stiffness[0]` joins the slab to storey 1) and the damping ratio of the fixed-base
    /// fundamental mode.
    ///
    /// Errors: `Input` naming `masses` or `stiffness` (empty, more than [`MAX_STOREYS`],
    /// lengths differ, a value not finite and > 0); `Parameter` naming `damping_ratio`
    /// (finite, 0 to 1).
    pub fn new(masses: &[f64], stiffness: &[f64], damping_ratio: f64) -> Result<Self> {
        for (name, values) in [("masses", masses), ("stiffness", stiffness)] {
            if values.is_empty() || values.len() > MAX_STOREYS {
                return Err(Error::Input {
                    name,
                    problem: format!("has {} storeys, must have 1 to {MAX_STOREYS}", values.len()),
                });
            }
            if let Some(i) = values.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(Error::Input {
                    name,
                    problem: format!("element {i} is {}, must be finite and > 0", values[i]),
                });
            }
        }
        if masses.len() != stiffness.len() {
            return Err(Error::Input {
                name: "stiffness",
                problem: format!(
                    "has {} storeys, masses has {}: one stiffness per storey",
                    stiffness.len(),
                    masses.len()
                ),
            });
        }
        crate::error::check_param(
            "damping_ratio",
            damping_ratio,
            |z| (0.0..1.0).contains(&z),
            "in [0, 1)",
        )?;
        let omega1 = fixed_base_frequencies(masses, stiffness)[0];
        let damping = stiffness
            .iter()
            .map(|k| 2.0 * damping_ratio / omega1 * k)
            .collect();
        Ok(Self {
            masses: masses.to_vec(),
            stiffness: stiffness.to_vec(),
            damping_ratio,
            damping,
            omega1,
        })
    }

    /// `storeys` equal storeys with equal springs, each storey and the slab
    /// `total / (storeys + 1)` [kg], the springs giving the fixed-base fundamental
    /// `period` [s]: for a uniform shear building
    /// `omega_1 = 2 sqrt(k / m_s) sin(pi / (2 (2 N + 1)))`.
    ///
    /// Errors: as [`Self::new`], and `Parameter` naming `period` or `total`.
    pub fn uniform(total: f64, storeys: usize, period: f64, damping_ratio: f64) -> Result<Self> {
        crate::error::check_param("period", period, |p| p > 0.0, "> 0 s")?;
        crate::error::check_param("total", total, |m| m > 0.0, "> 0 kg")?;
        if !(1..=MAX_STOREYS).contains(&storeys) {
            return Err(Error::Input {
                name: "storeys",
                problem: format!("is {storeys}, must be 1 to {MAX_STOREYS}"),
            });
        }
        let m_s = total / (storeys as f64 + 1.0);
        let omega = 2.0 * std::f64::consts::PI / period;
        let s = (std::f64::consts::PI / (2.0 * (2.0 * storeys as f64 + 1.0))).sin();
        let k = m_s * (omega / (2.0 * s)).powi(2);
        Self::new(&vec![m_s; storeys], &vec![k; storeys], damping_ratio)
    }

    /// Storey masses [kg].
    pub fn masses(&self) -> &[f64] {
        &self.masses
    }

    /// Storey stiffnesses [N/m].
    pub fn stiffness(&self) -> &[f64] {
        &self.stiffness
    }

    /// Damping ratio of the fixed-base fundamental mode.
    pub fn damping_ratio(&self) -> f64 {
        self.damping_ratio
    }

    /// Storey dashpots [N s/m].
    pub fn damping(&self) -> &[f64] {
        &self.damping
    }

    /// Storeys.
    pub fn storeys(&self) -> usize {
        self.masses.len()
    }

    /// Total storey mass [kg].
    pub fn total_mass(&self) -> f64 {
        self.masses.iter().sum()
    }

    /// Fixed-base natural periods [s], longest first.
    pub fn fixed_base_periods(&self) -> Vec<f64> {
        fixed_base_frequencies(&self.masses, &self.stiffness)
            .iter()
            .map(|w| 2.0 * std::f64::consts::PI / w)
            .collect()
    }

    /// An upper bound on the storeys' fastest rate [1/s] on any base (Gershgorin on
    /// `M^-1 K` and `M^-1 C`, a free slab of mass `slab` included): what sizes the RK4
    /// sub-steps.
    pub fn fastest_rate(&self, slab: f64) -> f64 {
        let n = self.storeys();
        let (mut k_bound, mut c_bound) = (0.0_f64, 0.0_f64);
        for i in 0..=n {
            let m = if i == 0 { slab } else { self.masses[i - 1] };
            let below = |v: &[f64]| if i == 0 { 0.0 } else { v[i - 1] };
            let above = |v: &[f64]| if i < n { v[i] } else { 0.0 };
            k_bound = k_bound.max(2.0 * (below(&self.stiffness) + above(&self.stiffness)) / m);
            c_bound = c_bound.max(2.0 * (below(&self.damping) + above(&self.damping)) / m);
        }
        k_bound.sqrt() + c_bound
    }
}

/// Fixed-base angular frequencies [rad/s], ascending: the eigenvalues of
/// `M^-1/2 K M^-1/2` of the shear building clamped at the slab.
fn fixed_base_frequencies(masses: &[f64], stiffness: &[f64]) -> Vec<f64> {
    let n = masses.len();
    let mut a = DMatrix::<f64>::zeros(n, n);
    for i in 0..n {
        let k_above = if i + 1 < n { stiffness[i + 1] } else { 0.0 };
        a[(i, i)] = (stiffness[i] + k_above) / masses[i];
        if i + 1 < n {
            let off = -stiffness[i + 1] / (masses[i] * masses[i + 1]).sqrt();
            a[(i, i + 1)] = off;
            a[(i + 1, i)] = off;
        }
    }
    let mut w: Vec<f64> = SymmetricEigen::new(a)
        .eigenvalues
        .iter()
        .map(|l| l.max(0.0).sqrt())
        .collect();
    w.sort_by(f64::total_cmp);
    w
}
