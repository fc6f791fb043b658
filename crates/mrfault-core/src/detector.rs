//! The streaming detector for data-acquisition loops: one sample in, the residual of the
//! sample `lag` steps back out, with no allocation after construction.

use crate::error::{check_param, Error, Result};
use crate::observer::Measurement;
use crate::params::{check_dt, DetectorGains, IsolatorParams};
use crate::pipeline::{Pipeline, PipelineSnapshot, SampleSignals};
use crate::spline::{not_a_knot_slopes, streaming_taps, MIN_SPLINE_SAMPLES};

/// Largest supported lag [samples]: 50 ms at 1 kHz.
pub const MAX_LAG: usize = 50;
/// Smallest lag: the warm-up spline through samples `0..=lag` needs
/// [`MIN_SPLINE_SAMPLES`] knots.
pub const MIN_LAG: usize = MIN_SPLINE_SAMPLES - 1;
/// Default lag: truncation error of order `rho^20 ≈ 4e-12`, 20 ms at 1 kHz.
pub const DEFAULT_LAG: usize = 20;

/// Ring of `w_hat`: exactly the `2 MAX_LAG + 1` samples the differentiator looks at
/// (indices wrap with `%` by this constant, which compiles to a multiply and a shift). It
/// is stored twice over (`w_hat[j]` and `w_hat[j + W_RING]`), so that every window is one
/// contiguous slice and the filter two plain dot products.
pub(crate) const W_RING: usize = 2 * MAX_LAG + 1;
/// Ring of raw samples from the last one the pipeline took in (`k - lag - 1`, the anchor
/// of a gap's interpolation) to the newest (`k`).
pub(crate) const RAW_RING: usize = MAX_LAG + 2;

/// Everything a checkpoint holds: the construction arguments and what evolves.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DetectorState {
    pub(crate) params: IsolatorParams,
    pub(crate) gains: DetectorGains,
    pub(crate) dt: f64,
    pub(crate) lag: usize,
    pub(crate) pipeline: PipelineSnapshot,
    pub(crate) raw: [Measurement; RAW_RING],
    pub(crate) w_hat: [f64; W_RING],
    pub(crate) received: u64,
    pub(crate) last_valid: Option<u64>,
    pub(crate) dropped: u64,
    pub(crate) last_dropout: Option<u64>,
    pub(crate) last_output_valid: bool,
    pub(crate) signals: SampleSignals,
    pub(crate) diverged_at: Option<f64>,
}

/// Streaming fault detector: observer + healthy model + fixed-lag spline residual,
/// `r = K (w_hat' - w_h')` (eq 16).
///
/// `step` returns `None` for the first `lag` samples and then, at every sample `k`, the
/// residual of sample `i = k - lag`. The spline derivative at `i` needs `w_hat` up to
/// `i + lag`; for `i >= lag` it is the truncated spline filter of [`crate::spline`], for
/// the first `lag` samples the not-a-knot spline through every sample seen so far, exactly
/// as the offline [`crate::detect`] treats the start of a record. The two agree to
/// `O(rho^lag)` once aligned.
///
/// Since the residual of sample `i` waits for sample `i + lag` anyway, the observer and
/// the healthy model run `lag` samples behind the input at no extra latency; the samples in
/// between wait in a small ring.
///
/// **Dropouts.** A sample with a non-finite value (or one so large that `w_hat`
/// overflows) is a dropout, counted in
/// [`Detector::dropped_samples`]. Until a valid sample arrives it is held (the previous
/// sample repeated); when one does, every missing sample still waiting in the ring is
/// replaced by linear interpolation between the valid samples on either side. The
/// interpolated chord has the right mean slope, so the observer's force estimate
/// integrates to the right velocity change and the healthy model is barely disturbed,
/// where a hold would feed it a wrong acceleration for the whole gap. A gap longer than
/// `lag` reaches the pipeline before it closes: that part is held. Residuals whose spline
/// window `[i - lag, i + lag]` contains a reconstructed sample are flagged
/// ([`Detector::last_output_valid`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Detector {
    params: IsolatorParams,
    gains: DetectorGains,
    pipeline: Pipeline,
    lag: usize,
    dt: f64,
    taps: [f64; MAX_LAG],
    raw: [Measurement; RAW_RING],
    w_hat: [f64; 2 * W_RING],
    received: u64,
    last_valid: Option<u64>,
    dropped: u64,
    last_dropout: Option<u64>,
    last_output_valid: bool,
    signals: SampleSignals,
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
        let range = format!("an integer in [{MIN_LAG}, {MAX_LAG}]");
        check_param(
            "lag",
            lag as f64,
            |l| (MIN_LAG as f64..=MAX_LAG as f64).contains(&l),
            &range,
        )?;
        let mut taps = [0.0; MAX_LAG];
        streaming_taps(dt, &mut taps[..lag]);
        Ok(Self {
            params: *params,
            gains: *gains,
            pipeline: Pipeline::new(params, gains, dt),
            lag,
            dt,
            taps,
            raw: [Measurement::default(); RAW_RING],
            w_hat: [0.0; 2 * W_RING],
            received: 0,
            last_valid: None,
            dropped: 0,
            last_dropout: None,
            last_output_valid: false,
            signals: SampleSignals::default(),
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

    /// The parameters it was built with.
    pub fn params(&self) -> &IsolatorParams {
        &self.params
    }

    /// The gains it was built with.
    pub fn gains(&self) -> &DetectorGains {
        &self.gains
    }

    /// Samples taken in since construction or the last [`Detector::reset`].
    pub fn samples_seen(&self) -> u64 {
        self.received
    }

    /// Samples that arrived with a non-finite value (dropouts).
    pub fn dropped_samples(&self) -> u64 {
        self.dropped
    }

    /// Whether the last residual returned came from a spline window free of dropouts.
    /// `false` before the first residual.
    pub fn last_output_valid(&self) -> bool {
        self.last_output_valid
    }

    /// The observer's and healthy model's signals at the sample of the last residual
    /// (`f_hat`, `y_hat`, `y_hat'`, `x_h`, `y_h`, `w_h`, `w_hat`, `w_h'`); all zero before it.
    pub fn last_signals(&self) -> &SampleSignals {
        &self.signals
    }

    /// The sample `(x, v, Phi)` of the last residual as the pipeline took it in (after
    /// dropout repair): with [`Detector::last_signals`], what a [`crate::FaultEstimator`]
    /// needs (`v` and `y_hat'`).
    pub fn last_input(&self) -> Measurement {
        self.pipeline.previous()
    }

    /// The time [s] (from the first sample) at which the detector diverged, if it has.
    pub fn diverged_at(&self) -> Option<f64> {
        match &self.diverged {
            Some(Error::Diverged { time, .. }) => Some(*time),
            _ => None,
        }
    }

    /// Back to the freshly constructed state.
    pub fn reset(&mut self) {
        self.pipeline.reset();
        self.raw = [Measurement::default(); RAW_RING];
        self.w_hat = [0.0; 2 * W_RING];
        self.received = 0;
        self.last_valid = None;
        self.dropped = 0;
        self.last_dropout = None;
        self.last_output_valid = false;
        self.signals = SampleSignals::default();
        self.diverged = None;
    }

    /// Takes in one sample `(x [m], v [m/s], Phi [N])`; returns the residual of the sample
    /// `lag` steps back, or `None` while fewer than `lag + 1` samples have been seen.
    /// A sample with a non-finite value is a dropout (see the type's docs).
    ///
    /// Errors: `Diverged` when the detector's states leave their bounds (every later call
    /// repeats that error until [`Detector::reset`]).
    #[inline]
    pub fn step(&mut self, x: f64, v: f64, phi: f64) -> Result<Option<f64>> {
        if let Some(e) = &self.diverged {
            return Err(e.clone());
        }
        let k = self.received as usize;
        self.received += 1;
        let sample = Measurement { x, v, phi };
        // A sample is usable if its values and the w_hat they give are finite (finite
        // values near f64's limit can still overflow eq (2)).
        let w_hat = self.pipeline.w_hat_of(&sample);
        if x.is_finite() && v.is_finite() && w_hat.is_finite() {
            self.store_with(k, sample, w_hat);
            self.bridge_gap(k);
            self.last_valid = Some(k as u64);
        } else {
            // Hold the newest sample until the gap closes (zeros before the first).
            let held = if k == 0 {
                Measurement::default()
            } else {
                self.raw[(k - 1) % RAW_RING]
            };
            self.store(k, held);
            self.dropped += 1;
            self.last_dropout = Some(k as u64);
        }
        if k < self.lag {
            return Ok(None);
        }

        // The pipeline takes in sample i, whose residual is due now.
        let i = k - self.lag;
        self.signals = match self.pipeline.advance(self.raw[i % RAW_RING]) {
            Ok(s) => s,
            Err(e) => {
                self.diverged = Some(e.clone());
                return Err(e);
            }
        };
        let w_hat_dot = if i >= self.lag {
            self.filtered_slope(i)
        } else {
            self.warm_up_slope(i, k)
        };
        // The window [i - lag, k] is free of dropouts iff the latest one is older.
        let lag = self.lag as u64;
        self.last_output_valid = self.last_dropout.is_none_or(|d| d + lag < i as u64);
        let r = self.gains.k_residual * (w_hat_dot - self.signals.w_h_dot); // (16)
        if !r.is_finite() {
            // Finite inputs so large that f64 arithmetic overflows: as good as divergence.
            let e = Error::Diverged {
                time: i as f64 * self.dt,
                reason: format!(
                    "the residual overflowed ({r}): inputs near sample {i} are too large"
                ),
            };
            self.diverged = Some(e.clone());
            return Err(e);
        }
        Ok(Some(r))
    }

    /// Feeds a block; `out[j]` gets the residual of input `j - lag` (NaN while warming up)
    /// and, if given, `valid[j]` its [`Detector::last_output_valid`] flag (false while
    /// warming up). Stops at the first error, with the outputs filled before the failing
    /// sample.
    pub fn step_many(
        &mut self,
        x: &[f64],
        v: &[f64],
        phi: &[f64],
        out: &mut [f64],
        mut valid: Option<&mut [bool]>,
    ) -> Result<()> {
        let n = x.len();
        let valid_len = valid.as_ref().map_or(n, |m| m.len());
        let lengths = [
            ("v", v.len()),
            ("phi", phi.len()),
            ("out", out.len()),
            ("valid", valid_len),
        ];
        for (name, len) in lengths {
            if len != n {
                return Err(Error::Input {
                    name,
                    problem: format!("has length {len}, must match x ({n})"),
                });
            }
        }
        for j in 0..n {
            let r = self.step(x[j], v[j], phi[j])?;
            out[j] = r.unwrap_or(f64::NAN);
            if let Some(m) = valid.as_deref_mut() {
                m[j] = r.is_some() && self.last_output_valid;
            }
        }
        Ok(())
    }

    /// Puts sample `k` in the rings.
    #[inline]
    fn store(&mut self, k: usize, y: Measurement) {
        let w_hat = self.pipeline.w_hat_of(&y); // eq (2)
        self.store_with(k, y, w_hat);
    }

    /// Puts sample `k` and its `w_hat` (already computed) in the rings.
    #[inline]
    fn store_with(&mut self, k: usize, y: Measurement, w_hat: f64) {
        self.raw[k % RAW_RING] = y;
        self.w_hat[k % W_RING] = w_hat;
        self.w_hat[k % W_RING + W_RING] = w_hat;
    }

    /// After a valid sample `k`, replaces the held samples since the last valid one by
    /// linear interpolation, as far back as the pipeline has not taken them in yet.
    fn bridge_gap(&mut self, k: usize) {
        let Some(last_valid) = self.last_valid else {
            // Dropouts before the first valid sample: nothing to interpolate from, so the
            // first valid sample is held backwards over those still waiting.
            let first_waiting = k.saturating_sub(self.lag);
            let y = self.raw[k % RAW_RING];
            for j in first_waiting..k {
                self.store(j, y);
            }
            return;
        };
        let last_valid = last_valid as usize;
        if last_valid + 1 == k {
            return;
        }
        // The anchor is the last valid sample, or, if the pipeline has already taken in
        // held samples after it, the last of those.
        let anchor = last_valid.max((k + 1).saturating_sub(self.lag + 1).max(1) - 1);
        let (a, b) = (self.raw[anchor % RAW_RING], self.raw[k % RAW_RING]);
        let span = (k - anchor) as f64;
        for j in anchor + 1..k {
            let s = (j - anchor) as f64 / span;
            let y = Measurement {
                x: a.x + s * (b.x - a.x),
                v: a.v + s * (b.v - a.v),
                phi: a.phi + s * (b.phi - a.phi),
            };
            self.store(j, y);
        }
    }

    /// `w_hat'(i) = sum_m b_m (w_hat(i+m) - w_hat(i-m))`, the fixed-lag spline filter, as
    /// two dot products over the contiguous window `w_hat[i - lag ..= i + lag]`.
    #[inline]
    fn filtered_slope(&self, i: usize) -> f64 {
        let lag = self.lag;
        let start = (i - lag) % W_RING;
        let before = &self.w_hat[start..start + lag]; // w_hat(i - lag) .. w_hat(i - 1)
        let after = &self.w_hat[start + lag + 1..start + 2 * lag + 1]; // w_hat(i + 1) ..
        let taps = &self.taps[..lag];
        let forward: f64 = taps.iter().zip(after).map(|(b, w)| b * w).sum();
        let backward: f64 = taps
            .iter()
            .zip(before.iter().rev())
            .map(|(b, w)| b * w)
            .sum();
        forward - backward
    }

    /// `w_hat'(i)` from the not-a-knot spline through samples `0..=k`, for `i < lag`
    /// (nothing older exists to filter with). At most `2 lag` samples, on the stack.
    fn warm_up_slope(&self, i: usize, k: usize) -> f64 {
        let n = k + 1;
        let mut y = [0.0; 2 * MAX_LAG];
        let mut slopes = [0.0; 2 * MAX_LAG];
        let mut scratch = [0.0; 2 * MAX_LAG];
        for (j, yj) in y[..n].iter_mut().enumerate() {
            *yj = self.w_hat[j % W_RING];
        }
        not_a_knot_slopes(&y[..n], self.dt, &mut slopes[..n], &mut scratch[..n]);
        slopes[i]
    }

    /// A copy of everything a checkpoint needs.
    pub(crate) fn state(&self) -> DetectorState {
        DetectorState {
            params: self.params,
            gains: self.gains,
            dt: self.dt,
            lag: self.lag,
            pipeline: self.pipeline.snapshot(),
            raw: self.raw,
            w_hat: self.w_hat[..W_RING]
                .try_into()
                .expect("the first copy of the ring"),
            received: self.received,
            last_valid: self.last_valid,
            dropped: self.dropped,
            last_dropout: self.last_dropout,
            last_output_valid: self.last_output_valid,
            signals: self.signals,
            diverged_at: self.diverged_at(),
        }
    }

    /// Puts back a state taken by [`Detector::state`] into a detector built with the same
    /// parameters, gains, `dt` and lag.
    pub(crate) fn restore(&mut self, s: DetectorState) {
        self.pipeline.restore(&s.pipeline);
        self.raw = s.raw;
        self.w_hat[..W_RING].copy_from_slice(&s.w_hat);
        self.w_hat[W_RING..].copy_from_slice(&s.w_hat);
        self.received = s.received;
        self.last_valid = s.last_valid;
        self.dropped = s.dropped;
        self.last_dropout = s.last_dropout;
        self.last_output_valid = s.last_output_valid;
        self.signals = s.signals;
        self.diverged = s.diverged_at.map(|time| Error::Diverged {
            time,
            reason: "restored from the checkpoint of a diverged detector".into(),
        });
    }
}
