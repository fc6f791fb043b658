//! The samples a detector holds between their arrival and their use: the newest `lag + 1`
//! raw samples (the pipeline runs `lag` samples behind the input) and the `2 lag + 1`
//! values of `w_hat` the differentiator looks at; sensor dropouts are repaired here, the
//! same way for the streaming and the offline detector.
//!
//! **Dropouts.** A sample with a non-finite value (or one so large that `w_hat`
//! overflows) is a dropout. Until a valid sample arrives it is held (the previous sample
//! repeated); when one does, every missing sample the pipeline has not taken in yet is
//! replaced by linear interpolation between the valid samples on either side. The
//! interpolated chord has the right mean slope, so the observer's force estimate
//! integrates to the right velocity change, where a hold would feed it a wrong
//! acceleration for the whole gap. A gap longer than `lag` reaches the pipeline before it
//! closes: that part stays held.

use std::num::NonZeroU64;

use serde::{Deserialize, Serialize};

use crate::detector::spline::MAX_LAG;
use crate::sample::Sample;
use crate::stages::IsolatorModel;

/// Ring of `w_hat`: exactly the `2 MAX_LAG + 1` samples the differentiator looks at
/// (indices wrap with `%` by this constant, which compiles to a multiply and a shift). It
/// is stored twice over (`w_hat[j]` and `w_hat[j + W_RING]`), so that every window is one
/// contiguous slice.
pub(crate) const W_RING: usize = 2 * MAX_LAG + 1;
/// Ring of raw samples from the last one the pipeline took in (`k - lag - 1`, the anchor
/// of a gap's interpolation) to the newest (`k`).
pub(crate) const RAW_RING: usize = MAX_LAG + 2;

/// A sample index that may be absent, in 8 bytes (`index + 1`, zero for none).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct MaybeIndex(Option<NonZeroU64>);

impl MaybeIndex {
    #[inline(always)]
    fn get(self) -> Option<u64> {
        self.0.map(|i| i.get() - 1)
    }
    #[inline(always)]
    fn of(index: Option<u64>) -> Self {
        Self(index.and_then(|i| NonZeroU64::new(i.wrapping_add(1))))
    }
}

/// The rings and the dropout bookkeeping.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct InputWindow {
    raw: [Sample; RAW_RING],
    w_hat: [f64; 2 * W_RING],
    received: u64,
    last_valid: MaybeIndex,
    dropped: u64,
    last_dropout: MaybeIndex,
}

/// Everything an [`InputWindow`] holds, for checkpoints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct InputWindowSnapshot {
    pub(crate) raw: Vec<Sample>,
    pub(crate) w_hat: Vec<f64>,
    pub(crate) received: u64,
    pub(crate) last_valid: Option<u64>,
    pub(crate) dropped: u64,
    pub(crate) last_dropout: Option<u64>,
}

impl InputWindow {
    /// An empty window. Every method that needs the lag (`1..=MAX_LAG`, checked by the
    /// caller) takes it, so that it is stored once, by the differentiator.
    pub(crate) fn new() -> Self {
        Self {
            raw: [Sample::default(); RAW_RING],
            w_hat: [0.0; 2 * W_RING],
            received: 0,
            last_valid: MaybeIndex::default(),
            dropped: 0,
            last_dropout: MaybeIndex::default(),
        }
    }

    /// Forgets every sample.
    pub(crate) fn reset(&mut self) {
        *self = Self::new();
    }

    /// Samples received.
    pub(crate) fn received(&self) -> u64 {
        self.received
    }

    /// Dropouts received.
    pub(crate) fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Takes in sample `k = received` (repairing a gap it closes); returns `k`.
    #[inline]
    pub(crate) fn push<M: IsolatorModel>(&mut self, y: Sample, model: &M, lag: usize) -> usize {
        let k = self.received as usize;
        self.received += 1;
        // A sample is usable if its values and the w_hat they give are finite (finite
        // values near f64's limit can still overflow eq (2)).
        let w_hat = model.hysteretic_state(&y);
        if y.x.is_finite() && y.v.is_finite() && y.u.is_finite() && w_hat.is_finite() {
            self.store_with(k, y, w_hat);
            self.bridge_gap(k, model, lag);
            self.last_valid = MaybeIndex::of(Some(k as u64));
        } else {
            // Hold the newest sample until the gap closes (zeros before the first).
            let held = if k == 0 {
                Sample::default()
            } else {
                self.raw[(k - 1) % RAW_RING]
            };
            self.store(k, held, model);
            self.dropped += 1;
            self.last_dropout = MaybeIndex::of(Some(k as u64));
        }
        k
    }

    /// The (repaired) sample `i`, for `i` within the last `lag + 1` received.
    #[inline(always)]
    pub(crate) fn sample(&self, i: usize) -> Sample {
        self.raw[i % RAW_RING]
    }

    /// `w_hat[i - lag ..= i + lag]` as one slice, for `i >= lag`.
    #[inline(always)]
    pub(crate) fn window(&self, i: usize, lag: usize) -> &[f64] {
        let start = (i - lag) % W_RING;
        &self.w_hat[start..start + 2 * lag + 1]
    }

    /// `w_hat[0..n]` for `n <= 2 lag` (the start of a stream, before the ring wraps).
    #[inline]
    pub(crate) fn head(&self, n: usize) -> &[f64] {
        &self.w_hat[..n]
    }

    /// Whether `[i - lag, i + lag]` is free of dropouts, given what has been received.
    #[inline(always)]
    pub(crate) fn window_is_clean(&self, i: usize, lag: usize) -> bool {
        self.last_dropout
            .get()
            .is_none_or(|d| d + (lag as u64) < i as u64)
    }

    #[inline]
    fn store<M: IsolatorModel>(&mut self, k: usize, y: Sample, model: &M) {
        let w_hat = model.hysteretic_state(&y); // eq (2)
        self.store_with(k, y, w_hat);
    }

    #[inline]
    fn store_with(&mut self, k: usize, y: Sample, w_hat: f64) {
        self.raw[k % RAW_RING] = y;
        self.w_hat[k % W_RING] = w_hat;
        self.w_hat[k % W_RING + W_RING] = w_hat;
    }

    /// After a valid sample `k`, replaces the held samples since the last valid one by
    /// linear interpolation, as far back as the pipeline has not taken them in yet.
    fn bridge_gap<M: IsolatorModel>(&mut self, k: usize, model: &M, lag: usize) {
        let Some(last_valid) = self.last_valid.get() else {
            // Dropouts before the first valid sample: nothing to interpolate from, so the
            // first valid sample is held backwards over those still waiting.
            let first_waiting = k.saturating_sub(lag);
            let y = self.raw[k % RAW_RING];
            for j in first_waiting..k {
                self.store(j, y, model);
            }
            return;
        };
        let last_valid = last_valid as usize;
        if last_valid + 1 == k {
            return;
        }
        // The anchor is the last valid sample, or, if the pipeline has already taken in
        // held samples after it, the last of those.
        let anchor = last_valid.max((k + 1).saturating_sub(lag + 1).max(1) - 1);
        let (a, b) = (self.raw[anchor % RAW_RING], self.raw[k % RAW_RING]);
        let span = (k - anchor) as f64;
        for j in anchor + 1..k {
            let s = (j - anchor) as f64 / span;
            self.store(j, a.lerp(&b, s), model);
        }
    }

    /// Everything held.
    pub(crate) fn snapshot(&self) -> InputWindowSnapshot {
        InputWindowSnapshot {
            raw: self.raw.to_vec(),
            w_hat: self.w_hat[..W_RING].to_vec(),
            received: self.received,
            last_valid: self.last_valid.get(),
            dropped: self.dropped,
            last_dropout: self.last_dropout.get(),
        }
    }

    /// Puts back a snapshot, or says what is wrong with it (rings of the wrong length, a
    /// non-finite value, inconsistent counters).
    pub(crate) fn restore(&mut self, s: &InputWindowSnapshot) -> Result<(), &'static str> {
        let raw: [Sample; RAW_RING] = s
            .raw
            .as_slice()
            .try_into()
            .map_err(|_| "has rings of the wrong length")?;
        let w_hat: [f64; W_RING] = s
            .w_hat
            .as_slice()
            .try_into()
            .map_err(|_| "has rings of the wrong length")?;
        if !(raw.iter().all(|y| y.is_finite()) && w_hat.iter().all(|w| w.is_finite())) {
            return Err("holds a non-finite state value");
        }
        let index_ok = |i: Option<u64>| i.is_none_or(|i| i < s.received);
        if s.dropped > s.received || !index_ok(s.last_valid) || !index_ok(s.last_dropout) {
            return Err("holds inconsistent counters");
        }
        self.raw = raw;
        self.w_hat[..W_RING].copy_from_slice(&w_hat);
        self.w_hat[W_RING..].copy_from_slice(&w_hat);
        self.received = s.received;
        self.last_valid = MaybeIndex::of(s.last_valid);
        self.dropped = s.dropped;
        self.last_dropout = MaybeIndex::of(s.last_dropout);
        Ok(())
    }
}
