//! A second-order Butterworth low-pass filter, run sample by sample.
//!
//! The sequential decision stage smooths the residual and its regressors with one and the
//! same filter before the least squares: the fault model `e = theta_s phi_s + theta_d phi_d`
//! is linear with constant `theta`, so any linear time-invariant filter `F` keeps it,
//! `F e = theta_s F phi_s + theta_d F phi_d`, while the sensor noise that the
//! differentiator amplified (white, up to the Nyquist rate) is cut to the filter's band.
//!
//! Discretised by the bilinear transform with the cut-off pre-warped, so the gain is
//! exactly `1/sqrt(2)` at `cutoff` whatever the sampling rate:
//!
//! ```text
//! c = tan(pi cutoff dt),  s = 1 + sqrt(2) c + c^2
//! b0 = b2 = c^2 / s,  b1 = 2 b0,  a1 = 2 (c^2 - 1) / s,  a2 = (1 - sqrt(2) c + c^2) / s
//! y[k] = b0 x[k] + b1 x[k-1] + b2 x[k-2] - a1 y[k-1] - a2 y[k-2]
//! ```
//!
//! run in transposed direct form II (two state values, no allocation).

use serde::{Deserialize, Serialize};

use crate::error::{check_param, Result};
use crate::lane::Real;

/// Noise-equivalent bandwidth of a second-order Butterworth low-pass, as a multiple of its
/// cut-off: `pi / (4 sin(pi / 4))`. White noise of variance `s^2` sampled every `dt` comes
/// out with variance `s^2 2 B dt` and an integral time scale `1 / (2 B)`.
pub const NOISE_BANDWIDTH_PER_CUTOFF: f64 = 1.110_720_734_539_591_5;

/// Coefficients and state of one filter, its signal in the number type `T` (`f64`, or
/// one filter per lane of [`crate::lane::F64x8`], sharing the coefficients).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ButterworthLowPass<T = f64> {
    b: [f64; 3],
    a1: f64,
    a2: f64,
    state: [T; 2],
}

impl ButterworthLowPass {
    /// A filter with cut-off `cutoff` [Hz] for samples `dt` [s] apart; the cut-off must lie
    /// below the Nyquist rate `1 / (2 dt)`. `name` is the setting reported in errors.
    pub fn new(name: &'static str, cutoff: f64, dt: f64) -> Result<Self> {
        let nyquist = 0.5 / dt;
        check_param(
            name,
            cutoff,
            |f| f > 0.0 && f < nyquist,
            &format!("> 0 and below the Nyquist rate 1/(2 dt) = {nyquist:.6} [Hz]"),
        )?;
        let c = (std::f64::consts::PI * cutoff * dt).tan();
        let sqrt2 = std::f64::consts::SQRT_2;
        let s = 1.0 + sqrt2 * c + c * c;
        let b0 = c * c / s;
        Ok(Self {
            b: [b0, 2.0 * b0, b0],
            a1: 2.0 * (c * c - 1.0) / s,
            a2: (1.0 - sqrt2 * c + c * c) / s,
            state: [0.0; 2],
        })
    }

    /// The time derivative of this low-pass's output, as one filter: the bilinear image of
    /// `s H(s)`, i.e. `H(z)` times the bilinear differentiator `(2/dt)(1 - z^-1)/(1 + z^-1)`.
    /// `H` has a double zero at `z = -1`, which cancels that differentiator's pole, leaving
    /// a stable biquad with numerator `(2 b0 / dt)(1 - z^-2)`. Its phase is exactly 90 degrees
    /// ahead of the low-pass's at every frequency and its gain `(2/dt) tan(w dt / 2)`, within
    /// `(w dt)^2 / 12` of `w` (8e-5 for 0.5 Hz at 100 Hz): the derivative of the smoothed
    /// signal, aligned with the smoothed signals sample for sample.
    pub fn derivative(name: &'static str, cutoff: f64, dt: f64) -> Result<Self> {
        let low_pass = Self::new(name, cutoff, dt)?;
        let gain = 2.0 * low_pass.b[0] / dt;
        Ok(Self {
            b: [gain, 0.0, -gain],
            ..low_pass
        })
    }

    /// Back to rest (zero input so far).
    pub fn reset(&mut self) {
        self.state = [0.0; 2];
    }

    /// The two state values, for checkpoints.
    pub(crate) fn state(&self) -> [f64; 2] {
        self.state
    }

    /// Puts back what [`ButterworthLowPass::state`] took.
    pub(crate) fn set_state(&mut self, state: [f64; 2]) {
        self.state = state;
    }
}

impl<T: Real> ButterworthLowPass<T> {
    /// Filters one sample. The old state is read whole and the new one written whole.
    #[inline(always)]
    pub fn apply(&mut self, x: T) -> T {
        let [s0, s1] = self.state;
        let y = T::splat(self.b[0]) * x + s0;
        self.state = [
            T::splat(self.b[1]) * x - T::splat(self.a1) * y + s1,
            T::splat(self.b[2]) * x - T::splat(self.a2) * y,
        ];
        y
    }

    /// The same filter from rest, its signal in the number type `U`.
    pub(crate) fn at_rest<U: Real>(&self) -> ButterworthLowPass<U> {
        ButterworthLowPass {
            b: self.b,
            a1: self.a1,
            a2: self.a2,
            state: [U::splat(0.0); 2],
        }
    }
}

/// The evolving part of the three filters of a decision stage, for checkpoints.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct FilterStates(pub(crate) [[f64; 2]; 3]);

#[cfg(test)]
mod tests {
    use super::*;

    /// Steady-state gain of the filter for a sinusoid of `freq` [Hz], measured by running
    /// it (not from the formula it was built with).
    fn measured_gain(cutoff: f64, dt: f64, freq: f64) -> f64 {
        let mut f = ButterworthLowPass::new("smoothing", cutoff, dt).unwrap();
        let n = (20.0 / (freq * dt)) as usize; // 20 periods: the transient long gone
        let mut peak: f64 = 0.0;
        for k in 0..n {
            let y = f.apply((2.0 * std::f64::consts::PI * freq * k as f64 * dt).sin());
            if k > n / 2 {
                peak = peak.max(y.abs());
            }
        }
        peak
    }

    #[test]
    fn gain_is_butterworth_at_every_rate() {
        // |H| = 1 / sqrt(1 + (f'/fc')^4) with pre-warped frequencies; at the cut-off
        // exactly 1/sqrt(2). Sampled peaks miss the true amplitude by at most
        // 1 - cos(pi f dt) (< 2e-4 here), hence the tolerance.
        for dt in [1e-3, 5e-3, 1e-2] {
            for freq in [0.3, 3.0, 10.0] {
                let warp = |f: f64| (std::f64::consts::PI * f * dt).tan();
                let expected = 1.0 / (1.0 + (warp(freq) / warp(3.0)).powi(4)).sqrt();
                let got = measured_gain(3.0, dt, freq);
                assert!(
                    (got - expected).abs() < 2e-3,
                    "dt {dt} f {freq}: {got} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn the_derivative_filter_differentiates_the_smoothed_signal() {
        // On a slow sinusoid (0.5 Hz, inside the pass band) the derivative filter's output
        // at sample k equals the central difference of the low-pass's output around k, to
        // the central difference's own error (w dt)^2 / 6 of the amplitude, plus the
        // warping (w dt)^2 / 12: 1e-3 of w |H| covers both at 100 Hz with a margin of 5.
        for dt in [1e-3, 1e-2] {
            let mut smooth = ButterworthLowPass::new("smoothing", 3.0, dt).unwrap();
            let mut slope = ButterworthLowPass::derivative("smoothing", 3.0, dt).unwrap();
            let w = 2.0 * std::f64::consts::PI * 0.5;
            let n = (20.0 / dt) as usize;
            let x = |k: usize| (w * k as f64 * dt).sin();
            let y: Vec<f64> = (0..n).map(|k| smooth.apply(x(k))).collect();
            let dy: Vec<f64> = (0..n).map(|k| slope.apply(x(k))).collect();
            let worst = (n / 2..n - 1)
                .map(|k| (dy[k] - (y[k + 1] - y[k - 1]) / (2.0 * dt)).abs())
                .fold(0.0, f64::max);
            assert!(worst <= 1e-3 * w, "dt {dt}: {worst}");
        }
    }

    #[test]
    fn unit_dc_gain_and_refused_above_nyquist() {
        let mut f = ButterworthLowPass::new("smoothing", 3.0, 1e-3).unwrap();
        let mut y = 0.0;
        for _ in 0..10_000 {
            y = f.apply(2.5);
        }
        assert!((y - 2.5).abs() < 1e-12);
        let err = ButterworthLowPass::new("smoothing", 50.0, 0.01).unwrap_err();
        assert!(err.to_string().contains("smoothing"), "{err}");
        assert!(err.to_string().contains("Nyquist"), "{err}");
    }

    #[test]
    fn white_noise_variance_matches_the_noise_bandwidth() {
        // A seeded LCG's uniform noise (variance 1/12), filtered: variance 2 B dt / 12
        // within 5 % (the estimator's sampling error over 2e6 samples correlated over
        // ~1/(2 B dt) = 150 samples is about 1 %).
        let (cutoff, dt) = (3.0, 1e-3);
        let mut f = ButterworthLowPass::new("smoothing", cutoff, dt).unwrap();
        let mut seed: u64 = 12345;
        let (mut sum2, n) = (0.0, 2_000_000);
        for k in 0..n + 1000 {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let y = f.apply(u);
            if k >= 1000 {
                sum2 += y * y;
            }
        }
        let expected = 2.0 * NOISE_BANDWIDTH_PER_CUTOFF * cutoff * dt / 12.0;
        let got = sum2 / f64::from(n);
        assert!((got / expected - 1.0).abs() < 0.05, "{got} vs {expected}");
    }
}
