//! Inputs shared by the integration tests: seeded synthetic earthquakes and harmonic
//! loads, so that no test depends on a record file.
#![allow(dead_code)]

use mrfault_core::{GroundMotion, IsolatorParams};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// An earthquake-like ground acceleration: seeded white noise through a Kanai-Tajimi
/// filter (ground frequency `omega_g`, damping `zeta_g`; its displacement-type output, which
/// falls off above `omega_g` as recorded accelerograms do), shaped by a rise-hold-decay
/// envelope, scaled to peak ground acceleration `pga` [m/s^2].
pub fn synthetic_quake(seed: u64, duration: f64, dt: f64, pga: f64) -> GroundMotion {
    let (omega_g, zeta_g) = (15.0_f64, 0.6_f64); // firm soil, Kanai-Tajimi's classic values
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = (duration / dt).round() as usize + 1;
    // Filter state: x'' + 2 zeta_g omega_g x' + omega_g^2 x = -noise; output omega_g^2 x.
    // Semi-implicit Euler with ten sub-steps per sample is accurate enough for a random
    // input.
    let (mut x, mut v) = (0.0, 0.0);
    let sub = 10;
    let h = dt / sub as f64;
    let mut accel = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * dt;
        let envelope = if t < 2.0 {
            (t / 2.0).powi(2)
        } else if t < 0.4 * duration {
            1.0
        } else {
            (-(t - 0.4 * duration) / (0.25 * duration)).exp()
        };
        let noise: f64 = rng.random_range(-1.0..1.0) * envelope / h.sqrt();
        for _ in 0..sub {
            v += h * (-noise - 2.0 * zeta_g * omega_g * v - omega_g * omega_g * x);
            x += h * v;
        }
        accel.push(omega_g * omega_g * x);
    }
    let peak = accel.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    for a in &mut accel {
        *a *= pga / peak;
    }
    GroundMotion::new(accel, dt, format!("synthetic seed {seed}")).unwrap()
}

/// Ground acceleration that makes the seismic force `f = -m a_g = force sin(omega t)`.
pub fn harmonic_force(
    params: &IsolatorParams,
    force: f64,
    omega: f64,
    duration: f64,
    dt: f64,
) -> GroundMotion {
    let n = (duration / dt).round() as usize + 1;
    let accel = (0..n)
        .map(|k| -force / params.m * (omega * k as f64 * dt).sin())
        .collect();
    GroundMotion::new(accel, dt, "harmonic").unwrap()
}

/// Root mean square of `values[k]` over the samples with `from <= t[k] < to`.
pub fn rms_between(t: &[f64], values: &[f64], from: f64, to: f64) -> f64 {
    let (sum, count) = t
        .iter()
        .zip(values)
        .filter(|(tk, _)| **tk >= from && **tk < to)
        .fold((0.0, 0usize), |(s, c), (_, v)| (s + v * v, c + 1));
    (sum / count as f64).sqrt()
}

/// Mean of `|values[k]|` over the samples with `from <= t[k] < to`.
pub fn mean_abs_between(t: &[f64], values: &[f64], from: f64, to: f64) -> f64 {
    let (sum, count) = t
        .iter()
        .zip(values)
        .filter(|(tk, _)| **tk >= from && **tk < to)
        .fold((0.0, 0usize), |(s, c), (_, v)| (s + v.abs(), c + 1));
    sum / count as f64
}
