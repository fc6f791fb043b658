//! One sample of what a building's sensors give, plus the control input of a semi-active
//! device.

use serde::{Deserialize, Serialize};

/// Displacement `x` [m], velocity `v` [m/s], restoring force `Phi` [N] and the control
/// input `u` (the commanded voltage of a semi-active damper [V]; 0 for a passive isolator).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Sample {
    /// Displacement [m].
    pub x: f64,
    /// Velocity [m/s].
    pub v: f64,
    /// Restoring force [N].
    pub phi: f64,
    /// Control input (0 for a passive isolator).
    pub u: f64,
}

impl Sample {
    /// A sample of a passive isolator (`u = 0`).
    #[inline]
    pub fn passive(x: f64, v: f64, phi: f64) -> Self {
        Self { x, v, phi, u: 0.0 }
    }

    /// Whether every value is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.v.is_finite() && self.phi.is_finite() && self.u.is_finite()
    }

    /// The linear interpolation halfway between two samples, the RK4 midpoint input.
    #[inline]
    pub fn midpoint(&self, other: &Self) -> Self {
        Self {
            x: 0.5 * (self.x + other.x),
            v: 0.5 * (self.v + other.v),
            phi: 0.5 * (self.phi + other.phi),
            u: 0.5 * (self.u + other.u),
        }
    }

    /// The linear interpolation a fraction `s` of the way from `self` to `other`.
    #[inline]
    pub fn lerp(&self, other: &Self, s: f64) -> Self {
        Self {
            x: self.x + s * (other.x - self.x),
            v: self.v + s * (other.v - self.v),
            phi: self.phi + s * (other.phi - self.phi),
            u: self.u + s * (other.u - self.u),
        }
    }
}
