//! Accelerometers only (`a_base, a_ground`, and floors): `x` and `v` integrated from the
//! relative acceleration `a_rel = a_base - a_ground`, `Phi` from the accelerations
//! ([`super::base_shear`]) and that `v`.
//!
//! Integration drifts (a random walk from the accelerometers' noise, a ramp from any
//! offset), so each form controls it its own way:
//!
//! - **Streaming** ([`AccelerometerFrontEnd`], causal): two leaky integrators,
//!   `v' = a_rel - omega_h v`, `x' = v - omega_h x`, a high-pass of corner
//!   [`HIGH_PASS_HZ`] on each. It bounds the drift and costs phase, `2 atan(f_h / f)` on
//!   `x` (1.4 deg at the isolator's 0.4 Hz), and it forgets a permanent offset of `x`
//!   over `1 / omega_h` = 32 s. The bound is loose: white noise of rms `sigma_a` on
//!   `a_rel` at step `dt` leaves `x` a steady error of `sigma_a sqrt(dt) / (2
//!   omega_h^1.5)`, 40 mm for two accelerometers of 0.01 m/s^2 at 1 kHz (`sigma_a =
//!   sqrt(2) 0.01`; reached after a few `1 / omega_h`). A corner of 0.02 Hz (3.5 mm)
//!   costs 6 deg of phase and, measured on El Centro and Loma Prieta, loses most
//!   detections; 0.005 Hz keeps most of them (docs/sensors.md).
//! - **Offline** ([`baseline_corrected`], the whole record, as record processing does):
//!   trapezoidal integration, then the least-squares line removed from `v` (an offset or
//!   a slow tilt of the accelerometers) and from `x`.
//!
//! What each costs in detection is measured in `benches/eval_sensors.py`
//! (docs/sensors.md).

use serde::{Deserialize, Serialize};

use crate::sample::Sample;
use crate::sensors::base_shear::BaseShear;
use crate::sensors::front_end::{Channels, FrontEnd, DROPOUT};
use crate::sensors::integration::Integration;

/// Corner of the streaming high-pass filters [Hz].
pub const HIGH_PASS_HZ: f64 = 0.005;

/// Causal integration of the relative acceleration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AccelerometerFrontEnd {
    dt: f64,
    shear: BaseShear,
    /// `1 - omega_h dt`.
    leak: f64,
    /// `[x_hat, v_hat]` and the last finite `a_rel`.
    held: Integration,
}

impl AccelerometerFrontEnd {
    /// A front end at step `dt` [s] with the masses and damping of `shear`.
    pub fn new(dt: f64, shear: BaseShear) -> Self {
        Self {
            dt,
            shear,
            leak: 1.0 - 2.0 * std::f64::consts::PI * HIGH_PASS_HZ * dt,
            held: Integration::default(),
        }
    }
}

impl AccelerometerFrontEnd {
    /// Its masses and damping.
    pub fn shear(&self) -> &BaseShear {
        &self.shear
    }

    /// Whether a decoded front end fits a monitor at `dt` and is a state it can reach.
    pub(crate) fn is_consistent(&self, dt: f64) -> bool {
        self.held.is_consistent(self.dt, &self.shear, dt)
    }
}

impl FrontEnd for AccelerometerFrontEnd {
    fn lookahead(&self) -> usize {
        0
    }

    #[inline]
    fn push(&mut self, c: &Channels) -> Option<Sample> {
        let (a, ok) = self.held.relative_acceleration(c, self.shear.floors);
        if !self.held.started {
            if !ok {
                return Some(DROPOUT);
            }
            self.held.state = [0.0; 2];
            self.held.a_prev = a;
            self.held.started = true;
            return Some(Sample::passive(
                0.0,
                0.0,
                self.shear.restoring_force(c, 0.0),
            ));
        }
        let dt = self.dt;
        let [x, v] = self.held.state;
        let v_new = self.leak * v + 0.5 * dt * (self.held.a_prev + a);
        let x_new = self.leak * x + 0.5 * dt * (v + v_new);
        self.held.state = [x_new, v_new];
        self.held.a_prev = a;
        if !ok {
            return Some(DROPOUT);
        }
        Some(Sample::passive(
            x_new,
            v_new,
            self.shear.restoring_force(c, v_new),
        ))
    }

    fn drain(&mut self) -> Option<Sample> {
        None
    }

    fn reset(&mut self) {
        self.held = Integration::default();
    }
}

/// Offline: `x` and `v` from the whole record of `a_rel` at step `dt`, into `x` and `v`
/// (same length): trapezoidal integration from rest, the least-squares line of `v`
/// removed, integrated again, the least-squares line of `x` removed. Non-finite samples
/// of `a_rel` are bridged linearly for the integration and come out NaN (dropouts).
pub fn baseline_corrected(dt: f64, a_rel: &[f64], x: &mut [f64], v: &mut [f64]) {
    let n = a_rel.len();
    assert!(x.len() == n && v.len() == n, "columns of one length");
    if n == 0 {
        return;
    }
    // Bridge gaps: the last finite value held (0 before the first).
    let mut last = a_rel.iter().copied().find(|a| a.is_finite()).unwrap_or(0.0);
    let mut prev_a = last;
    v[0] = 0.0;
    for i in 0..n {
        let a = if a_rel[i].is_finite() { a_rel[i] } else { last };
        last = a;
        if i > 0 {
            v[i] = v[i - 1] + 0.5 * dt * (prev_a + a);
        }
        prev_a = a;
    }
    remove_line(v);
    x[0] = 0.0;
    for i in 1..n {
        x[i] = x[i - 1] + 0.5 * dt * (v[i - 1] + v[i]);
    }
    remove_line(x);
    for i in 0..n {
        if !a_rel[i].is_finite() {
            x[i] = f64::NAN;
            v[i] = f64::NAN;
        }
    }
}

/// Subtracts the least-squares line over the sample index.
fn remove_line(y: &mut [f64]) {
    let n = y.len();
    if n < 2 {
        return;
    }
    let mean_k = 0.5 * (n - 1) as f64;
    let mean_y = y.iter().sum::<f64>() / n as f64;
    let (mut num, mut den) = (0.0, 0.0);
    for (k, &yk) in y.iter().enumerate() {
        let d = k as f64 - mean_k;
        num += d * (yk - mean_y);
        den += d * d;
    }
    let slope = num / den;
    for (k, yk) in y.iter_mut().enumerate() {
        *yk -= mean_y + slope * (k as f64 - mean_k);
    }
}
