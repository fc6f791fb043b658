//! The Lyapunov-based seismic disturbance observer, Theorem 1, eqs (9)-(11).

use crate::params::{DetectorGains, IsolatorParams};

/// One sample of what a building's sensors give: displacement `x` [m], velocity `v` [m/s]
/// and restoring force `Phi` [N].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// Displacement [m].
    pub x: f64,
    /// Velocity [m/s].
    pub v: f64,
    /// Restoring force [N].
    pub phi: f64,
}

impl Measurement {
    /// The linear interpolation halfway between two samples, the RK4 midpoint input.
    #[inline]
    pub fn midpoint(&self, other: &Self) -> Self {
        Self {
            x: 0.5 * (self.x + other.x),
            v: 0.5 * (self.v + other.v),
            phi: 0.5 * (self.phi + other.phi),
        }
    }
}

/// Observer constants. Its states are `y_hat` (filtered velocity) and `z`, from which
/// `f_hat = z + x + k2 m v` (11). Derived from `f_hat' = (v - y_hat) + k2 (f - f_hat)`
/// with `f = m v' + c v + Phi` substituted, so that `V1 = (f - f_hat)^2/2 + m (v - y_hat)^2/2`
/// decreases as `-k2 (f - f_hat)^2 - m k1 (v - y_hat)^2` when `f' = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observer {
    k1: f64,
    k2: f64,
    m: f64,
    inv_m: f64,
    c: f64,
    /// `k2 c - k2^2 m`, the coefficient of `v` in (10).
    v_gain: f64,
    /// `k2 m`, the coefficient of `v` in (11).
    k2_m: f64,
}

impl Observer {
    /// The observer for validated parameters and gains.
    pub fn new(params: &IsolatorParams, gains: &DetectorGains) -> Self {
        let (k2, m) = (gains.k2, params.m);
        Self {
            k1: gains.k1,
            k2,
            m,
            inv_m: 1.0 / m,
            c: params.c,
            v_gain: k2 * params.c - k2 * k2 * m,
            k2_m: k2 * m,
        }
    }

    /// `f_hat = z + x + k2 m v`, eq (11).
    #[inline(always)]
    pub fn force_estimate(&self, z: f64, y: &Measurement) -> f64 {
        z + y.x + self.k2_m * y.v
    }

    /// `y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m`, eq (9): the acceleration
    /// estimate.
    #[inline(always)]
    pub fn y_hat_rate(&self, y_hat: f64, f_hat: f64, y: &Measurement) -> f64 {
        self.k1 * (y.v - y_hat) + (f_hat - y.phi - self.c * y.v) * self.inv_m
    }

    /// `z' = -k2 z - y_hat + (k2 c - k2^2 m) v - k2 x + k2 Phi`, eq (10).
    #[inline(always)]
    pub fn z_rate(&self, y_hat: f64, z: f64, y: &Measurement) -> f64 {
        -self.k2 * z - y_hat + self.v_gain * y.v - self.k2 * y.x + self.k2 * y.phi
    }

    /// The `z` that makes `f_hat = f0` for the measurement `y` (initial condition).
    pub fn z_for_force(&self, f0: f64, y: &Measurement) -> f64 {
        f0 - y.x - self.k2_m * y.v
    }

    /// Mass `m` [kg].
    pub fn mass(&self) -> f64 {
        self.m
    }
}
