//! The Lyapunov-based seismic disturbance observer, Theorem 1, eqs (9)-(11).

use crate::lane::Real;
use crate::model::params::{DetectorGains, IsolatorParams};
use crate::sample::{Measured, Sample};
use crate::stages::DisturbanceObserver;

/// Observer constants. Its states are `y_hat` (filtered velocity) and `z`, from which
/// `f_hat = z + x + k2 m v` (11). Derived from `f_hat' = (v - y_hat) + k2 (f - f_hat)`
/// with `f = m v' + c v + Phi` substituted, so that `V1 = (f - f_hat)^2/2 + m (v - y_hat)^2/2`
/// decreases as `-k2 (f - f_hat)^2 - m k1 (v - y_hat)^2` when `f' = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovObserver {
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

impl LyapunovObserver {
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

    /// The initial `[y_hat, z]` (see [`DisturbanceObserver::initial_state`]).
    #[inline(always)]
    pub(crate) fn initial_of<T: Real>(&self, y: &Measured<T>) -> [T; 2] {
        let f0 = y.phi + T::splat(self.c) * y.v;
        [y.v, f0 - y.x - T::splat(self.k2_m) * y.v]
    }

    /// `f_hat = z + x + k2 m v`, eq (11).
    #[inline(always)]
    pub(crate) fn force_of<T: Real>(&self, z: T, y: &Measured<T>) -> T {
        z + y.x + T::splat(self.k2_m) * y.v
    }

    /// `y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m`, eq (9).
    #[inline(always)]
    pub(crate) fn acceleration_of<T: Real>(&self, y_hat: T, f_hat: T, y: &Measured<T>) -> T {
        T::splat(self.k1) * (y.v - y_hat) + (f_hat - y.phi - T::splat(self.c) * y.v) * self.inv_m
    }

    /// `z' = -k2 z - y_hat + (k2 c - k2^2 m) v - k2 x + k2 Phi`, eq (10).
    #[inline(always)]
    pub(crate) fn z_rate_of<T: Real>(&self, y_hat: T, z: T, y: &Measured<T>) -> T {
        let k2 = T::splat(self.k2);
        T::splat(-self.k2) * z - y_hat + T::splat(self.v_gain) * y.v - k2 * y.x + k2 * y.phi
    }

    /// Mass `m` [kg].
    pub fn mass(&self) -> f64 {
        self.m
    }
}

impl DisturbanceObserver for LyapunovObserver {
    /// `y_hat = v` and the `z` that makes `f_hat = f0 = Phi + c v`: the force that holds
    /// the structure at zero acceleration, exact for a building at rest.
    fn initial_state(&self, y: &Sample) -> [f64; 2] {
        self.initial_of(&y.measured())
    }

    /// `f_hat = z + x + k2 m v`, eq (11).
    #[inline(always)]
    fn force_estimate(&self, s: &[f64; 2], y: &Sample) -> f64 {
        self.force_of(s[1], &y.measured())
    }

    /// `[y_hat', z']`, eqs (9)-(10).
    #[inline(always)]
    fn rates(&self, s: &[f64; 2], f_hat: f64, y: &Sample) -> [f64; 2] {
        let y = y.measured();
        [
            self.acceleration_of(s[0], f_hat, &y),
            self.z_rate_of(s[0], s[1], &y),
        ]
    }

    #[inline(always)]
    fn filtered_velocity(&self, s: &[f64; 2]) -> f64 {
        s[0]
    }

    /// `max(k1, k2)`: `y_hat` relaxes at `k1` (eq 9) and `z` at `k2` (eq 10); the coupling
    /// through `1/m` is negligible beside them.
    fn fastest_rate(&self) -> f64 {
        self.k1.max(self.k2)
    }

    /// `y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m`, eq (9).
    #[inline(always)]
    fn acceleration_estimate(&self, s: &[f64; 2], f_hat: f64, y: &Sample) -> f64 {
        self.acceleration_of(s[0], f_hat, &y.measured())
    }
}
