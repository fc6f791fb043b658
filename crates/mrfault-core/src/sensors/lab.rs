//! The laboratory's set `x, Phi` (an LVDT and a load cell): `v` is the least-squares
//! slope of `x` over a centred window of `2 L + 1` samples (`L` the look-ahead), the
//! derivative a laboratory computes from its displacement record.
//!
//! **Noise it adds.** White noise `sigma_x` on `x` gives the slope a white error of
//! `sigma_v = sigma_x sqrt(12 / (N (N^2 - 1))) / dt` with `N = 2 L + 1`: 1.3 mm/s for an
//! LVDT of 0.1 mm at 1 kHz with `L = 20`, 2.6 mm/s at 200 Hz with `L = 4` (the default
//! window, [`default_lookahead`]: 20 ms each side). **Bias:** the slope of a line fit
//! over `+-T` attenuates a sinusoid of angular frequency `omega` by about
//! `(omega T)^2 / 10`: 0.02 % at the isolator's 0.5 Hz, 0.6 % at 3 Hz, with `T = 20 ms`.
//!
//! **Cost.** A full window's two sums (`sum d x`, `sum x`) slide by one sample per
//! output, recomputed every `2 L + 1` outputs and after a dropout: O(1) per sample.

use serde::{Deserialize, Serialize};

use crate::error::{check_param, Result};
use crate::sample::Sample;
use crate::sensors::front_end::{Channels, FrontEnd, DROPOUT, MAX_LOOKAHEAD};

/// Half-width of the default derivative window [s].
pub const DEFAULT_HALF_WINDOW: f64 = 0.02;

/// The lab set's default `min_velocity` [m/s]: three times the paper set's 0.01, so an
/// anchored fit needs 0.15 m/s rms smoothed velocity at 200 Hz (0.067 m/s at 1 kHz).
/// The derived `v` carries 1.3-2.6 mm/s of noise (1 kHz-200 Hz, an LVDT of 0.1 mm),
/// up to 2.6 times a velocity sensor's 1 mm/s, and the one false alarm of this set in
/// 1.19 healthy hours at 200 Hz came at 0.11 m/s rms (El Centro 270, seed 8, a
/// stiffness size of 0.02 named by a short anchored fit). Measured
/// (`benches/eval_sensors.py`): 0.02 keeps it, 0.03 removes it and finds 102 of 108
/// faults within 0.5 s at 200 Hz (101 with 0.01), 105 at 1 kHz (106).
pub const LAB_MIN_VELOCITY: f64 = 0.03;

/// The default look-ahead at step `dt`: `round(DEFAULT_HALF_WINDOW / dt)`, at least 1
/// and at most `max` (the detector's lag).
pub fn default_lookahead(dt: f64, max: usize) -> usize {
    let l = (DEFAULT_HALF_WINDOW / dt).round();
    let l = if l.is_finite() && l >= 1.0 {
        l as usize
    } else {
        1
    };
    l.clamp(1, max.max(1))
}

/// `v` from `x` over a centred window; `x` and `Phi` passed through, `lookahead` late.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LabFrontEnd {
    dt: f64,
    lookahead: usize,
    /// The last `len = 2 lookahead + 1` samples of `x`, sample `k` at `k % len` and again
    /// at `k % len + len` (a mirrored ring: every window is one contiguous slice), and of
    /// `Phi` at `k % len`.
    x: Vec<f64>,
    phi: Vec<f64>,
    /// Samples pushed.
    pushed: u64,
    /// Samples returned.
    returned: u64,
    /// `[sum d x_(i+d), sum x_(i+d)]` over the full window centred on `sums_centre`
    /// (`d = -L..=L`), slid by one sample per output and recomputed every `len` outputs
    /// (so that rounding cannot accumulate) or after a non-finite `x` left the window.
    sums: [f64; 2],
    sums_centre: Option<u64>,
    /// Index of the last non-finite `x` pushed.
    last_bad: Option<u64>,
}

impl LabFrontEnd {
    /// A front end at step `dt` [s] looking `lookahead` samples ahead (1 to
    /// [`MAX_LOOKAHEAD`]).
    ///
    /// Errors: `Parameter` naming `dt` or `lookahead`.
    pub fn new(dt: f64, lookahead: usize) -> Result<Self> {
        crate::model::params::check_dt(dt)?;
        check_param(
            "lookahead",
            lookahead as f64,
            |l| (1.0..=MAX_LOOKAHEAD as f64).contains(&l),
            &format!("1 to {MAX_LOOKAHEAD} samples (the detector's largest lag)"),
        )?;
        let len = 2 * lookahead + 1;
        Ok(Self {
            dt,
            lookahead,
            x: vec![f64::NAN; 2 * len],
            phi: vec![f64::NAN; len],
            pushed: 0,
            returned: 0,
            sums: [0.0; 2],
            sums_centre: None,
            last_bad: None,
        })
    }

    /// Sample `i`, whose full window `i - L..=i + L` is held, from the sliding sums;
    /// `x_out` is `x_(i - L - 1)`, the value that just left the ring (NaN before the
    /// first full window).
    #[inline]
    fn sample_full(&mut self, i: u64, x_out: f64) -> Sample {
        let l = self.lookahead as u64;
        let len = self.phi.len();
        let slot_i = (i % len as u64) as usize;
        let (xi, phi) = (self.x[slot_i], self.phi[slot_i]);
        if self.last_bad.is_some_and(|b| b + l >= i) {
            // A non-finite x in the window: a dropout, and the sums start again after it.
            self.sums_centre = None;
            return DROPOUT;
        }
        let lf = self.lookahead as f64;
        let x_in = self.x[((i + l) % len as u64) as usize];
        let [s, t] = self.sums;
        self.sums = match self.sums_centre {
            Some(c) if c + 1 == i && i % len as u64 != 0 => {
                // S_i = S_(i-1) + L x_(i-L-1) + (L+1) x_(i+L) - T_i.
                let t_new = t - x_out + x_in;
                [s + lf * x_out + (lf + 1.0) * x_in - t_new, t_new]
            }
            _ => {
                let start = ((i - l) % len as u64) as usize;
                let window = &self.x[start..start + len];
                let (mut s, mut t) = (0.0, 0.0);
                for (j, &x) in window.iter().enumerate() {
                    s += (j as f64 - lf) * x;
                    t += x;
                }
                [s, t]
            }
        };
        self.sums_centre = Some(i);
        if !(xi.is_finite() && phi.is_finite()) {
            return DROPOUT;
        }
        // sum d^2 over d = -L..=L.
        let den = lf * (lf + 1.0) * (2.0 * lf + 1.0) / 3.0;
        let v = self.sums[0] / (den * self.dt);
        if !v.is_finite() {
            return DROPOUT;
        }
        Sample::passive(xi, v, phi)
    }

    /// Whether a decoded front end fits a monitor at `dt` and its own look-ahead.
    pub(crate) fn is_consistent(&self, dt: f64) -> bool {
        let len = 2 * self.lookahead + 1;
        self.dt == dt
            && (1..=MAX_LOOKAHEAD).contains(&self.lookahead)
            && self.x.len() == 2 * len
            && self.phi.len() == len
            && self.returned <= self.pushed
            && self.sums.iter().all(|v| v.is_finite())
            && self.sums_centre.is_none_or(|c| c < self.pushed)
    }

    /// The sample `i` from the window of samples `first..=last` (all held).
    #[inline]
    fn sample(&self, i: u64, first: u64, last: u64) -> Sample {
        let len = self.phi.len();
        let slot_i = (i % len as u64) as usize;
        let (xi, phi) = (self.x[slot_i], self.phi[slot_i]);
        if !(xi.is_finite() && phi.is_finite()) {
            return DROPOUT;
        }
        // The window is contiguous in the mirrored ring. Least-squares slope about its
        // mean index `centre`, values relative to x_i: sum (j - c)(x_j - x_i) / sum (j -
        // c)^2, the denominator in closed form, the sum in four independent partial sums.
        let start = (first % len as u64) as usize;
        let count = (last - first) as usize + 1;
        let window = &self.x[start..start + count];
        let centre = 0.5 * (count - 1) as f64;
        let mut partial = [0.0; 4];
        let chunks = window.chunks_exact(4);
        let rest = chunks.remainder();
        for (c, chunk) in chunks.enumerate() {
            for (lane, (&x, acc)) in chunk.iter().zip(&mut partial).enumerate() {
                let d = (4 * c + lane) as f64 - centre;
                *acc += d * (x - xi);
            }
        }
        let done = count - rest.len();
        let mut num = (partial[0] + partial[1]) + (partial[2] + partial[3]);
        for (j, &x) in rest.iter().enumerate() {
            num += ((done + j) as f64 - centre) * (x - xi);
        }
        let n = count as f64;
        let den = n * (n * n - 1.0) / 12.0;
        let v = num / (den * self.dt);
        if !v.is_finite() {
            return DROPOUT;
        }
        Sample::passive(xi, v, phi)
    }
}

impl LabFrontEnd {
    /// Takes in a sample's `x` and a value carried alongside it (held in the rings as
    /// [`FrontEnd::push`] holds them) and returns the value carried `lookahead` samples
    /// back, without a slope: a second payload in step with another front end's, which
    /// computes the one slope of the same `x`. `None` while filling, as `push`.
    #[inline(always)]
    pub(crate) fn carry(&mut self, x: f64, value: f64) -> Option<f64> {
        let len = self.phi.len();
        let slot = (self.pushed % len as u64) as usize;
        self.x[slot] = x;
        self.x[slot + len] = x;
        self.phi[slot] = value;
        self.pushed += 1;
        let l = self.lookahead as u64;
        if self.pushed <= l {
            return None;
        }
        self.returned += 1;
        Some(self.phi[((self.pushed - 1 - l) % len as u64) as usize])
    }

    /// The next value carried after the last sample, as [`FrontEnd::drain`] for
    /// [`Self::carry`].
    pub(crate) fn drain_carried(&mut self) -> Option<f64> {
        if self.returned >= self.pushed {
            return None;
        }
        let i = self.returned;
        self.returned += 1;
        Some(self.phi[(i % self.phi.len() as u64) as usize])
    }
}

impl FrontEnd for LabFrontEnd {
    fn lookahead(&self) -> usize {
        self.lookahead
    }

    #[inline]
    fn push(&mut self, c: &Channels) -> Option<Sample> {
        let len = self.phi.len();
        let slot = (self.pushed % len as u64) as usize;
        let x_out = self.x[slot];
        self.x[slot] = c.x;
        self.x[slot + len] = c.x;
        self.phi[slot] = c.phi;
        if !c.x.is_finite() {
            self.last_bad = Some(self.pushed);
        }
        self.pushed += 1;
        let l = self.lookahead as u64;
        if self.pushed <= l {
            return None;
        }
        let i = self.pushed - 1 - l;
        self.returned += 1;
        if i >= l {
            return Some(self.sample_full(i, x_out));
        }
        Some(self.sample(i, 0, self.pushed - 1))
    }

    fn drain(&mut self) -> Option<Sample> {
        if self.returned >= self.pushed {
            return None;
        }
        let i = self.returned;
        self.returned += 1;
        let l = self.lookahead as u64;
        let (first, last) = (i.saturating_sub(l), self.pushed - 1);
        if first == last {
            // One sample alone has no slope.
            return Some(DROPOUT);
        }
        Some(self.sample(i, first, last))
    }

    fn reset(&mut self) {
        self.x.fill(f64::NAN);
        self.phi.fill(f64::NAN);
        self.pushed = 0;
        self.returned = 0;
        self.sums = [0.0; 2];
        self.sums_centre = None;
        self.last_bad = None;
    }
}
