//! One sample of what a building's sensors give, plus the control input of a semi-active
//! device.

use serde::{Deserialize, Serialize};

use crate::lane::Real;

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
            x: halfway(self.x, other.x),
            v: halfway(self.v, other.v),
            phi: halfway(self.phi, other.phi),
            u: halfway(self.u, other.u),
        }
    }

    /// Its passive part.
    #[inline(always)]
    pub(crate) fn measured(&self) -> Measured<f64> {
        Measured {
            x: self.x,
            v: self.v,
            phi: self.phi,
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

/// `(a + b) / 2` as `0.5 (a + b)`.
#[inline(always)]
fn halfway<T: Real>(a: T, b: T) -> T {
    T::splat(0.5) * (a + b)
}

/// A passive isolator's measurement `(x, v, Phi)` in the number type `T` (`f64`, or
/// eight scenarios side by side).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Measured<T> {
    pub(crate) x: T,
    pub(crate) v: T,
    pub(crate) phi: T,
}

impl<T: Real> Measured<T> {
    /// The RK4 midpoint input, as [`Sample::midpoint`].
    #[inline(always)]
    pub(crate) fn midpoint(&self, other: &Self) -> Self {
        Self {
            x: halfway(self.x, other.x),
            v: halfway(self.v, other.v),
            phi: halfway(self.phi, other.phi),
        }
    }
}
