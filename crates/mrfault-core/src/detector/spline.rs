//! Differentiation through an interpolating cubic spline (the paper's choice for
//! `d/dt w_hat`, eq 16), offline over a whole record and causally with a fixed lag.
//!
//! On a uniform grid of step `h` the spline's slopes `s_i` at the knots solve the
//! tridiagonal system that makes the second derivative continuous,
//!
//! ```text
//! s_{i-1} + 4 s_i + s_{i+1} = 3 (y_{i+1} - y_{i-1}) / h,        0 < i < N-1,
//! ```
//!
//! closed by *not-a-knot* ends (the third derivative is continuous at the second and the
//! last-but-one knot, so the first two and the last two intervals are one cubic each):
//!
//! ```text
//! s_0 + 2 s_1             = (-5 y_0 + 4 y_1 + y_2) / (2h)
//! 2 s_{N-2} + s_{N-1}     = (5 y_{N-1} - 4 y_{N-2} - y_{N-3}) / (2h)
//! ```
//!
//! Not-a-knot is used because it imposes nothing on the signal: a natural spline forces
//! `w_hat'' = 0` at the ends, which the Bouc-Wen variable does not satisfy, and costs an
//! O(h) error in the slope there; not-a-knot keeps O(h^3) up to the ends, and it is
//! `scipy.interpolate.CubicSpline`'s default, so results compare directly with SciPy.
//! It needs N >= 4 samples (with N = 3 the system is singular).
//!
//! **Streaming.** Inverting the interior operator on an unbounded grid gives
//! `s_i = sum_{m>=1} b_m (y_{i+m} - y_{i-m})` with
//! `b_m = (sqrt(3)/2) (1 - rho^2) (-rho)^(m-1) / h`, `rho = 2 - sqrt(3) ≈ 0.268`: the
//! influence of a knot decays by `rho` per sample. Truncating at `m = L` gives a causal
//! differentiator with a lag of `L` samples. Plain truncation would miss the tail's share
//! of a linear trend, `sum_{m>L} 2 m h b_m ≈ L rho^L`, an error proportional to `|y'|`; so
//! the tail is folded into the last tap as `b_L += sum_{m>L} m b_m / L`, which keeps the
//! filter exact on straight lines (and all odd terms up to O(rho^L L^2 h^2 y''')). What
//! remains is of order `rho^L` times the signal's departure from a cubic over the window;
//! the offline spline's own end effects decay at the same rate, so the two agree in the
//! interior to that order.

use crate::error::{check_param, Result};
use crate::model::params::check_dt;
use crate::stages::Differentiator;

/// Fewest samples a not-a-knot cubic spline needs.
pub const MIN_SPLINE_SAMPLES: usize = 4;

/// Largest supported lag [samples]: 50 ms at 1 kHz.
pub const MAX_LAG: usize = 50;
/// Smallest lag: the warm-up spline through samples `0..=lag` needs
/// [`MIN_SPLINE_SAMPLES`] knots.
pub const MIN_LAG: usize = MIN_SPLINE_SAMPLES - 1;
/// Default lag: truncation error of order `rho^20 ≈ 4e-12`, 20 ms at 1 kHz.
pub const DEFAULT_LAG: usize = 20;

/// `rho = 2 - sqrt(3)`, the per-knot decay of a cubic spline's influence.
pub const RHO: f64 = 0.267_949_192_431_122_7;

/// Slopes of the not-a-knot interpolating cubic spline through `y` sampled at step `h`,
/// written to `slopes`; `scratch` holds the eliminated upper diagonal. O(N), no allocation.
///
/// # Panics
/// If `y.len() < MIN_SPLINE_SAMPLES` or the slices differ in length: callers check first.
pub fn not_a_knot_slopes(y: &[f64], h: f64, slopes: &mut [f64], scratch: &mut [f64]) {
    let n = y.len();
    assert!(n >= MIN_SPLINE_SAMPLES && slopes.len() == n && scratch.len() == n);
    let inv_h = 1.0 / h;
    // Thomas algorithm: `scratch` = eliminated super-diagonal c'_i, `slopes` = d'_i, then
    // back-substitution in place. Row 0 is [1, 2]; interior rows [1, 4, 1]; last [2, 1].
    scratch[0] = 2.0;
    slopes[0] = (-5.0 * y[0] + 4.0 * y[1] + y[2]) * 0.5 * inv_h;
    for i in 1..n - 1 {
        let pivot = 4.0 - scratch[i - 1];
        scratch[i] = 1.0 / pivot;
        slopes[i] = (3.0 * (y[i + 1] - y[i - 1]) * inv_h - slopes[i - 1]) / pivot;
    }
    let last = n - 1;
    let rhs = (5.0 * y[last] - 4.0 * y[last - 1] - y[last - 2]) * 0.5 * inv_h;
    let pivot = 1.0 - 2.0 * scratch[last - 1];
    slopes[last] = (rhs - 2.0 * slopes[last - 1]) / pivot;
    for i in (0..last).rev() {
        slopes[i] -= scratch[i] * slopes[i + 1];
    }
}

/// Taps `b_1 .. b_L` of the fixed-lag spline differentiator for step `h` (`L =
/// taps.len() >= 1`), the truncated tail folded into `b_L` (see the module docs).
pub fn streaming_taps(h: f64, taps: &mut [f64]) {
    let scale = 0.5 * 3f64.sqrt() * (1.0 - RHO * RHO) / h;
    let lag = taps.len();
    let mut power = 1.0; // (-rho)^(m-1)
    for tap in taps.iter_mut() {
        *tap = scale * power;
        power *= -RHO;
    }
    // sum_{m>L} m b_m, summed until the terms fall below rounding (rho^60 ≈ 1e-34).
    let mut tail = 0.0;
    for m in lag + 1..lag + 60 {
        tail += m as f64 * scale * power;
        power *= -RHO;
    }
    taps[lag - 1] += tail / lag as f64;
}

/// The paper's differentiator: the not-a-knot interpolating cubic spline offline, its
/// fixed-lag truncation (see the module docs) when streaming, and the not-a-knot spline
/// through every sample seen for the first `lag` samples of a stream, exactly as offline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicSplineDifferentiator {
    h: f64,
    lag: usize,
    taps: [f64; MAX_LAG],
}

impl CubicSplineDifferentiator {
    /// The differentiator for samples `h` [s] apart and a lag in `MIN_LAG..=MAX_LAG`.
    pub fn new(h: f64, lag: usize) -> Result<Self> {
        check_dt(h)?;
        let range = format!("an integer in [{MIN_LAG}, {MAX_LAG}]");
        check_param(
            "lag",
            lag as f64,
            |l| (MIN_LAG as f64..=MAX_LAG as f64).contains(&l),
            &range,
        )?;
        let mut taps = [0.0; MAX_LAG];
        streaming_taps(h, &mut taps[..lag]);
        Ok(Self { h, lag, taps })
    }
}

impl Differentiator for CubicSplineDifferentiator {
    fn lag(&self) -> usize {
        self.lag
    }

    /// `w_hat'(i) = sum_m b_m (w_hat(i+m) - w_hat(i-m))`, two dot products.
    #[inline]
    fn slope_in_window(&self, window: &[f64]) -> f64 {
        let lag = self.lag;
        let before = &window[..lag]; // w_hat(i - lag) .. w_hat(i - 1)
        let after = &window[lag + 1..2 * lag + 1]; // w_hat(i + 1) .. w_hat(i + lag)
        let taps = &self.taps[..lag];
        let forward: f64 = taps.iter().zip(after).map(|(b, w)| b * w).sum();
        let backward: f64 = taps
            .iter()
            .zip(before.iter().rev())
            .map(|(b, w)| b * w)
            .sum();
        forward - backward
    }

    /// The not-a-knot spline through `y` (nothing older exists to filter with), on the
    /// stack.
    fn slope_near_start(&self, y: &[f64], i: usize) -> f64 {
        let n = y.len();
        let mut slopes = [0.0; 2 * MAX_LAG];
        let mut scratch = [0.0; 2 * MAX_LAG];
        not_a_knot_slopes(y, self.h, &mut slopes[..n], &mut scratch[..n]);
        slopes[i]
    }

    fn slopes(&self, y: &[f64], slopes: &mut [f64], scratch: &mut [f64]) {
        not_a_knot_slopes(y, self.h, slopes, scratch);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_on_cubics() {
        // Not-a-knot reproduces any cubic exactly, so slopes are exact to rounding.
        let h = 0.1;
        let y: Vec<f64> = (0..9)
            .map(|i| {
                let t = i as f64 * h;
                2.0 * t * t * t - t * t + 3.0 * t - 1.0
            })
            .collect();
        let (mut s, mut scratch) = (vec![0.0; 9], vec![0.0; 9]);
        not_a_knot_slopes(&y, h, &mut s, &mut scratch);
        for (i, si) in s.iter().enumerate() {
            let t = i as f64 * h;
            assert!(
                (si - (6.0 * t * t - 2.0 * t + 3.0)).abs() < 1e-12,
                "{i}: {si}"
            );
        }
        // Four samples: one cubic.
        not_a_knot_slopes(&y[..4], h, &mut s[..4], &mut scratch[..4]);
        assert!((s[3] - (6.0 * 0.09 - 0.6 + 3.0)).abs() < 1e-12);
    }

    #[test]
    fn taps_differentiate_a_line_exactly_up_to_truncation() {
        // sum_m b_m 2 m h = 1 for the untruncated series; truncation leaves O(rho^L).
        let h = 1e-3;
        let mut taps = [0.0; 20];
        streaming_taps(h, &mut taps);
        let gain: f64 = taps
            .iter()
            .enumerate()
            .map(|(i, b)| b * 2.0 * (i + 1) as f64 * h)
            .sum();
        assert!((gain - 1.0).abs() < 40.0 * RHO.powi(20), "gain {gain}");
    }
}
