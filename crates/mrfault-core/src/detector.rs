//! The streaming detector for data-acquisition loops: one sample in, the residual of the
//! sample `lag` steps back out, with no allocation after construction.

use crate::error::{check_param, Error, Result};
use crate::observer::Measurement;
use crate::params::{check_dt, DetectorGains, IsolatorParams};
use crate::pipeline::Pipeline;
use crate::spline::{not_a_knot_slopes, streaming_taps, MIN_SPLINE_SAMPLES};

/// Largest supported lag [samples]: 50 ms at 1 kHz.
pub const MAX_LAG: usize = 50;
/// Smallest lag: the warm-up spline through samples `0..=lag` needs
/// [`MIN_SPLINE_SAMPLES`] knots.
pub const MIN_LAG: usize = MIN_SPLINE_SAMPLES - 1;
/// Default lag: truncation error `rho^20 ≈ 4e-12` relative to `|w_hat'|`, 20 ms at 1 kHz.
pub const DEFAULT_LAG: usize = 20;

/// Ring capacity: a power of two holding the `2 MAX_LAG + 1` samples the differentiator
/// looks at, so that indices wrap with a mask.
const RING: usize = 128;
const RING_MASK: usize = RING - 1;
const _: () = assert!(RING > 2 * MAX_LAG && RING.is_power_of_two());

/// Streaming fault detector: observer + healthy model + fixed-lag spline residual,
/// `r = K (w_hat' - w_h')` (eq 16).
///
/// `step` returns `None` for the first `lag` samples and then, at every sample `k`, the
/// residual of sample `k - lag`. For samples `i >= lag` the derivative is the truncated
/// spline filter of [`crate::spline`]; for the first `lag` samples it is the not-a-knot
/// spline through every sample seen so far, exactly as the offline [`crate::detect`] treats
/// the start of a record. The two agree to `O(rho^lag)` once aligned.
#[derive(Debug, Clone, PartialEq)]
pub struct Detector {
    pipeline: Pipeline,
    lag: usize,
    dt: f64,
    k_residual: f64,
    taps: [f64; MAX_LAG],
    w_hat: [f64; RING],
    w_h_dot: [f64; RING],
    diverged: Option<Error>,
}

impl Detector {
    /// A detector for samples `dt` [s] apart and a lag in `MIN_LAG..=MAX_LAG` samples.
    pub fn new(
        params: &IsolatorParams,
        gains: &DetectorGains,
        dt: f64,
        lag: usize,
    ) -> Result<Self> {
        params.validate()?;
        gains.validate()?;
        check_dt(dt)?;
        check_param(
            "lag",
            lag as f64,
            |l| l >= MIN_LAG as f64 && l <= MAX_LAG as f64,
            &format!("an integer in [{MIN_LAG}, {MAX_LAG}]"),
        )?;
        let mut taps = [0.0; MAX_LAG];
        streaming_taps(dt, &mut taps[..lag]);
        Ok(Self {
            pipeline: Pipeline::new(params, gains, dt),
            lag,
            dt,
            k_residual: gains.k_residual,
            taps,
            w_hat: [0.0; RING],
            w_h_dot: [0.0; RING],
            diverged: None,
        })
    }

    /// Samples between an input and its residual.
    pub fn lag(&self) -> usize {
        self.lag
    }

    /// The sampling step [s].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Samples taken in since construction or the last [`Detector::reset`].
    pub fn samples_seen(&self) -> u64 {
        self.pipeline.samples()
    }

    /// Back to the freshly constructed state.
    pub fn reset(&mut self) {
        self.pipeline.reset();
        self.w_hat = [0.0; RING];
        self.w_h_dot = [0.0; RING];
        self.diverged = None;
    }

    /// Takes in one sample `(x [m], v [m/s], Phi [N])`; returns the residual of the sample
    /// `lag` steps back, or `None` while fewer than `lag + 1` samples have been seen.
    ///
    /// Errors: `Input` for a non-finite sample (the detector is left untouched, so the
    /// caller may skip it); `Diverged` when the detector's states leave their bounds
    /// (every later call repeats that error until [`Detector::reset`]).
    #[inline]
    pub fn step(&mut self, x: f64, v: f64, phi: f64) -> Result<Option<f64>> {
        if let Some(e) = &self.diverged {
            return Err(e.clone());
        }
        for (name, value) in [("x", x), ("v", v), ("phi", phi)] {
            if !value.is_finite() {
                return Err(Error::Input {
                    name,
                    problem: format!("sample {} is {value}, must be finite", self.samples_seen()),
                });
            }
        }
        let k = self.samples_seen() as usize;
        let signals = match self.pipeline.advance(Measurement { x, v, phi }) {
            Ok(s) => s,
            Err(e) => {
                self.diverged = Some(e.clone());
                return Err(e);
            }
        };
        self.w_hat[k & RING_MASK] = signals.w_hat;
        self.w_h_dot[k & RING_MASK] = signals.w_h_dot;
        if k < self.lag {
            return Ok(None);
        }
        let i = k - self.lag;
        let w_hat_dot = if i >= self.lag {
            self.filtered_slope(i)
        } else {
            self.warm_up_slope(i, k)
        };
        Ok(Some(
            self.k_residual * (w_hat_dot - self.w_h_dot[i & RING_MASK]),
        ))
    }

    /// Feeds a block; `out[j]` gets the residual of input `j - lag` (NaN while warming up).
    /// Stops at the first error, with `out` filled up to the failing sample.
    pub fn step_many(&mut self, x: &[f64], v: &[f64], phi: &[f64], out: &mut [f64]) -> Result<()> {
        let n = x.len();
        for (name, len) in [("v", v.len()), ("phi", phi.len()), ("out", out.len())] {
            if len != n {
                return Err(Error::Input {
                    name,
                    problem: format!("has length {len}, must match x ({n})"),
                });
            }
        }
        for j in 0..n {
            out[j] = self
                .step(x[j], v[j], phi[j])
                .map_err(|e| at_index(e, j))?
                .unwrap_or(f64::NAN);
        }
        Ok(())
    }

    /// `w_hat'(i) = sum_m b_m (w_hat(i+m) - w_hat(i-m))`, the fixed-lag spline filter.
    #[inline]
    fn filtered_slope(&self, i: usize) -> f64 {
        let mut sum = 0.0;
        for (m, tap) in self.taps[..self.lag].iter().enumerate() {
            let m = m + 1;
            sum += tap * (self.w_hat[(i + m) & RING_MASK] - self.w_hat[(i - m) & RING_MASK]);
        }
        sum
    }

    /// `w_hat'(i)` from the not-a-knot spline through samples `0..=k`, for `i < lag`
    /// (nothing older exists to filter with). At most `2 lag` samples, on the stack.
    fn warm_up_slope(&self, i: usize, k: usize) -> f64 {
        let n = k + 1;
        let mut y = [0.0; 2 * MAX_LAG];
        let mut slopes = [0.0; 2 * MAX_LAG];
        let mut scratch = [0.0; 2 * MAX_LAG];
        for (j, yj) in y[..n].iter_mut().enumerate() {
            *yj = self.w_hat[j & RING_MASK];
        }
        not_a_knot_slopes(&y[..n], self.dt, &mut slopes[..n], &mut scratch[..n]);
        slopes[i]
    }
}

/// Tags an input error with the position in a block where it happened.
fn at_index(e: Error, j: usize) -> Error {
    match e {
        Error::Input { name, problem } => Error::Input {
            name,
            problem: format!("at index {j}: {problem}"),
        },
        other => other,
    }
}
