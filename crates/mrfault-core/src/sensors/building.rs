//! A building's set `x, a_base, a_ground` (and floor accelerations with masses): `Phi`
//! from the accelerations ([`super::base_shear`]), `v` from the LVDT's `x` fused with
//! the relative acceleration `a_base - a_ground` in a complementary filter:
//!
//! ```text
//! x_hat' = v_hat + l1 (x - x_hat),   v_hat' = a_rel + l2 (x - x_hat),
//! l1 = 2 zeta omega_c,  l2 = omega_c^2
//! ```
//!
//! Above the crossover `omega_c` the velocity is the integrated acceleration (no noise
//! from differentiating `x`), below it the derivative of `x` (no drift from integrating
//! `a`); the filter has no delay, so it looks no sample ahead. The crossover is 1 Hz,
//! `zeta = 1/sqrt(2)`: with an LVDT of 0.1 mm and accelerometers of 0.01 m/s^2 the
//! velocity error is measured in `benches/eval_sensors.py` (docs/sensors.md).

use serde::{Deserialize, Serialize};

use crate::sample::Sample;
use crate::sensors::base_shear::BaseShear;
use crate::sensors::front_end::{Channels, FrontEnd, DROPOUT};
use crate::sensors::integration::Integration;

/// Crossover of the complementary filter [Hz].
pub const CROSSOVER_HZ: f64 = 1.0;

/// Damping ratio of the complementary filter's error dynamics.
pub const CROSSOVER_DAMPING: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// The fused velocity and the base shear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BuildingFrontEnd {
    dt: f64,
    shear: BaseShear,
    /// Correction gains per sample: `l1 dt`, `l2 dt`.
    g1: f64,
    g2: f64,
    /// `[x_hat, v_hat]` and the last finite `a_rel`.
    held: Integration,
}

impl BuildingFrontEnd {
    /// A front end at step `dt` [s] (validated by the caller's detector) with the masses
    /// and damping of `shear`.
    pub fn new(dt: f64, shear: BaseShear) -> Self {
        let omega = 2.0 * std::f64::consts::PI * CROSSOVER_HZ;
        Self {
            dt,
            shear,
            g1: 2.0 * CROSSOVER_DAMPING * omega * dt,
            g2: omega * omega * dt,
            held: Integration::default(),
        }
    }

    /// Its masses and damping.
    pub fn shear(&self) -> &BaseShear {
        &self.shear
    }

    /// Whether a decoded front end fits a monitor at `dt` and is a state it can reach.
    pub(crate) fn is_consistent(&self, dt: f64) -> bool {
        self.held.is_consistent(self.dt, &self.shear, dt)
    }
}

impl FrontEnd for BuildingFrontEnd {
    fn lookahead(&self) -> usize {
        0
    }

    #[inline]
    fn push(&mut self, c: &Channels) -> Option<Sample> {
        let (a, a_ok) = self.held.relative_acceleration(c, self.shear.floors);
        let dt = self.dt;
        if !self.held.started {
            if !(c.x.is_finite() && a_ok) {
                return Some(DROPOUT);
            }
            // At rest at the first good sample.
            self.held.state = [c.x, 0.0];
            self.held.a_prev = a;
            self.held.started = true;
            return Some(Sample::passive(
                c.x,
                0.0,
                self.shear.restoring_force(c, 0.0),
            ));
        }
        // Predict over the step with a_rel linear in between (trapezoid in v, its exact
        // integral in x), then correct towards the measured x.
        let [x_hat, v_hat] = self.held.state;
        let mut x_new = x_hat + dt * v_hat + dt * dt / 6.0 * (2.0 * self.held.a_prev + a);
        let mut v_new = v_hat + 0.5 * dt * (self.held.a_prev + a);
        if c.x.is_finite() {
            let e = c.x - x_new;
            x_new += self.g1 * e;
            v_new += self.g2 * e;
        }
        self.held.state = [x_new, v_new];
        self.held.a_prev = a;
        if !(c.x.is_finite() && a_ok) {
            return Some(DROPOUT);
        }
        let phi = self.shear.restoring_force(c, v_new);
        Some(Sample::passive(c.x, v_new, phi))
    }

    fn drain(&mut self) -> Option<Sample> {
        None
    }

    fn reset(&mut self) {
        self.held = Integration::default();
    }
}
