//! A window-limited generalized likelihood ratio test (Willsky & Jones 1976; Basseville &
//! Nikiforov, *Detection of Abrupt Changes*, 1993, section 2.4) on the integral form of the
//! fault equation ([`crate::decision::integral_regression`], eq (I1)): a decision stage
//! that needs no derivative. See docs/decision-stages.md for the equations and figures.
//!
//! **The test.** For an abrupt change of unknown sizes `theta = (theta_s, theta_d)` whose
//! onset is the start of a window of `N` rows, with the level of `Y` before it unknown,
//! the log-likelihood ratio against no change, maximised over `theta`, is
//!
//! ```text
//! (G1)  S_N = (RSS_0 - RSS_1) / sigma^2 = c_y^T C^-1 c_y / sigma^2
//! ```
//!
//! `C` and `c_y` the window's centred moments of the regressors and of `Y`, `sigma^2` the
//! noise variance of `Y`. Without a change `S_N` is chi-square with 2 degrees of freedom
//! whatever the regressors, `P(S_N > h) = exp(-h/2)`. The onsets tried are the starts of
//! windows of 0.05, 0.1, 0.2 and 0.4 s ([`WINDOW_SECONDS`]) and the test is their
//! maximum; an alarm `FAULT` rises when it reaches `h2`.
//!
//! **The threshold from a false-alarm rate.** Counting every sample and window as a test
//! of its own (Bonferroni; the windows overlap, so the true rate is lower), the mean time
//! between false alarms is at least `tau` when
//!
//! ```text
//! (G2)  n_windows exp(-h2 / 2) / dt = 1 / tau,   h2 = 2 ln(n_windows tau / dt)
//! ```
//!
//! `tau` is [`GlrSettings::false_alarm_interval`]; `sigma^2` is measured on the data as
//! half the mean squared increment of `Y` (a fault adds `theta dX` per sample, four
//! hundred times below the noise at 1 kHz).
//!
//! **Naming the kind.** Over a tenth of a second `x` and `v` are nearly parallel, so the
//! alarm first says only that the isolator changed. From the onset the change dates
//! (the start of the window that raised it), one growing fit takes in every row; the
//! evidence for each kind given the other is a one-degree-of-freedom likelihood ratio,
//!
//! ```text
//! (G3)  L_s = (RSS_d-only - RSS_1) / sigma^2,   L_d = (RSS_s-only - RSS_1) / sigma^2
//! ```
//!
//! and a kind is named when its `L` reaches `h1` while the other's does not, over at least
//! the shortest window's rows, `h1` the
//! chi-square(1) level of the same per-sample rate, `P(chi2_1 > h1) = dt / tau` (Mills'
//! bound, conservative). A named kind is revised only when the other's evidence reaches
//! `h1` and its own falls below it.
//!
//! **Clearing.** Once the longest window lies after the onset, the alarm clears when the
//! data of that window are explained worse by the alarm's sizes than by none, by `h1`
//! (a likelihood ratio in favour of the healthy building). A new alarm then only counts
//! windows that start after the clearing.
//!
//! **Sizes.** While an alarm is raised, the onset-anchored fit's sizes and standard
//! errors (white noise of the measured `sigma^2`: the rows' noise is white, so these
//! are the estimate's own), frozen at the last row the 0.1 s window was explained
//! better by them than by half of them (so that the rows after a fault's end, while the
//! alarm waits to clear, do not dilute them: the longest window's test let in 0.2 s of
//! them, 2.5 % of an 8 s fault's size); the event's size is its
//! kind's. (The named kind's fit alone was 2.5 % low on a -0.05 stiffness fault: the
//! other regressor absorbs what the model misses.) Otherwise the longest window's fit, when the building moves (rms `v` at
//! least `min_velocity`).
//!
//! **Baseline.** [`Baseline::Model`] tests against the model (`theta = 0` is healthy);
//! [`Baseline::Learned`] first learns the building's own healthy sizes `theta_b` from
//! the rows it sees (the verdict is undetermined until both standard errors are at most
//! `LEARNED_INDIFFERENCE / sqrt(h1)`: the baseline's own error then leaves the zone no
//! more often than the test's level allows; a first version with 0.005 learned from the
//! first weak shaking and raised false alarms and onsets 0.4 s early) and then tests `Y - theta_b . X` for a change of more than
//! [`LEARNED_INDIFFERENCE`] from them: (G1) with `RSS_0` the best fit inside that box
//! (the statistic is then at most chi-square(2) for every change inside it, so `h2`
//! keeps its meaning).
//!
//! **Onset.** When the alarm rises, the onset is re-estimated by maximum likelihood over
//! the last 0.4 s of rows: for each candidate row `j` the regressors are `X_i - X_j` from
//! `j` on and zero before (G4), the `Y` level free; the `j` whose fit explains most is
//! the onset, and the anchored fit starts [`ONSET_GUARD`] after it.

use serde::{Deserialize, Serialize};

use crate::decision::integral_regression::{IntegralRegression, IntegralRow, IntegralState};
use crate::decision::verdict::Verdict;
use crate::decision::window_sums::{Fit, Moments, RowSums};
use crate::error::{check_param, Result};
use crate::model::bouc_wen::BoucWen;
use crate::stages::{Decision, DecisionContext, DecisionInput, DecisionStage};

/// The window lengths [s] whose starts are the onsets tried (eq G1): octaves from 0.05 s,
/// so that any onset is within a factor 2 of a tried one; 0.4 s spans about half an
/// isolated building's period, where `x` and `v` are no longer parallel.
pub const WINDOW_SECONDS: [f64; 4] = [0.05, 0.1, 0.2, 0.4];

/// The onsets a window of `n` rows tries are `n * ONSET_SPACING` rows apart (at least
/// one): its statistic is evaluated every that many rows. A window moves by one row per
/// row, so its statistic changes slowly; onsets 2 % of its length apart keep every onset
/// within 1 % of its length of a tried one, far inside the factor 2 between the windows
/// themselves (eq G1's octave grid), and delay a detection by that window by at most 2 %
/// of its length (8 ms for 0.4 s at 1 kHz; no spacing at 200 Hz, where the shortest
/// window has 10 rows). The sizes outside an alarm, the longest window's fit, are
/// refreshed at its own tests and held between them.
pub const ONSET_SPACING: f64 = 0.02;

/// Least rows in a window: its fit has three parameters (level and two sizes).
const MIN_WINDOW_ROWS: usize = 4;

/// Seconds after the dated onset (G4) whose rows the anchored fit leaves out: half the
/// shortest window. The onset trades off against a large stiffness size over a few rows
/// (the two regressors nearly parallel), and was dated up to 20 ms early on the records
/// (damping faults at 200 Hz); rows from before the true onset in the anchored fit then
/// named a damping fault stiffness (sizes of 2 to 20) for up to 0.2 s.
pub const ONSET_GUARD: f64 = 0.5 * WINDOW_SECONDS[0];

/// The time constant [s] of the noise variance's running mean: long against the
/// windows, so the threshold is steady, short against a record, so it follows the sensors.
const NOISE_MEMORY: f64 = 10.0;

/// The indifference zone of the learned baseline's test: changes of at most this in
/// either size are no alarm (Basseville & Nikiforov's GLR with a minimum magnitude of
/// change): a fifth of the smallest change the field cares about (`|dA| = 0.05`), room
/// for a model error that drifts with the amplitude (0.0035 with `kappa` 3 % off).
pub const LEARNED_INDIFFERENCE: f64 = 0.01;

/// What "healthy" is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Baseline {
    /// The model's: sizes zero (the default).
    #[default]
    Model,
    /// The building's own healthy sizes, learned from the shaking seen first.
    Learned,
}

/// Settings of the [`GlrTest`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GlrSettings {
    /// The mean time [s] between false alarms the thresholds guarantee at least (eq G2),
    /// > 1 s.
    pub false_alarm_interval: f64,
    /// Least rms velocity [m/s] over the longest window for sizes outside an alarm, >= 0.
    pub min_velocity: f64,
    /// Seconds of rows before the first verdict (the noise variance's warm-up), > 0.
    pub warmup: f64,
    /// Model or learned baseline.
    pub baseline: Baseline,
}

impl Default for GlrSettings {
    /// One false alarm in a year at most (3.15e7 s), min velocity 0.01 m/s, warm-up
    /// 0.5 s, the model's baseline.
    fn default() -> Self {
        Self {
            false_alarm_interval: 3.15e7,
            min_velocity: 0.01,
            warmup: 0.5,
            baseline: Baseline::Model,
        }
    }
}

impl GlrSettings {
    /// Checks the settings that do not depend on the sampling step.
    pub fn validate(&self) -> Result<()> {
        check_param(
            "false_alarm_interval",
            self.false_alarm_interval,
            |v| v > 1.0,
            "> 1 [s]",
        )?;
        check_param(
            "min_velocity",
            self.min_velocity,
            |v| v >= 0.0,
            ">= 0 [m/s]",
        )?;
        check_param("warmup", self.warmup, |v| v > 0.0, "> 0 [s]")?;
        Ok(())
    }
}

/// `h2` of eq (G2): the chi-square(2) level of `n_windows` tests per sample.
pub fn two_dof_threshold(false_alarm_interval: f64, dt: f64) -> f64 {
    2.0 * (WINDOW_SECONDS.len() as f64 * false_alarm_interval / dt).ln()
}

/// `h1`: the chi-square(1) level exceeded with probability `p = dt / tau`, from Mills'
/// bound `P(chi2_1 > z^2) = 2 Q(z) <= 2 phi(z) / z` (so at least as high as the exact
/// level), solved by bisection.
pub fn one_dof_threshold(false_alarm_interval: f64, dt: f64) -> f64 {
    let p = (dt / false_alarm_interval).min(0.5);
    let bound = |z: f64| 2.0 * (-0.5 * z * z).exp() / (z * (2.0 * std::f64::consts::PI).sqrt());
    let (mut lo, mut hi) = (0.5, 40.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if bound(mid) > p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi * hi
}

/// The prefix sums of the terms ([`RowSums::terms`], from `y_ref`) of a ring's rows
/// after `rows` rows, from its oldest row `origin` on (the slot before `origin` holds
/// zeros): the recomputation once per ring length, and a version-7 checkpoint's migration.
pub(crate) fn fill_prefix(prefix: &mut [[f64; 10]], ring: &[IntegralRow], rows: u64, y_ref: f64) {
    let cap = ring.len() as u64;
    let slots = prefix.len() as u64;
    let origin = rows.saturating_sub(cap);
    let mut p = [0.0; 10];
    if origin > 0 {
        prefix[((origin - 1) % slots) as usize] = p;
    }
    // Slots of row `origin` in the ring and in the prefix sums, then stepped.
    let (mut at, mut to) = ((origin % cap) as usize, (origin % slots) as usize);
    for _ in origin..rows {
        let terms = RowSums::terms(&ring[at], y_ref);
        for (p, t) in p.iter_mut().zip(&terms) {
            *p += t;
        }
        prefix[to] = p;
        at = if at + 1 == ring.len() { 0 } else { at + 1 };
        to = if to + 1 == prefix.len() { 0 } else { to + 1 };
    }
}

/// A window's moments and its fit (`None`: collinear).
type LongestFit = (Moments, Option<Fit>);

/// The evolving state of a [`GlrTest`] besides its rows.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub(crate) struct GlrState {
    /// Rows taken in.
    pub(crate) rows: u64,
    /// Row at which the prefix sums were last recomputed from the ring.
    pub(crate) rebased: u64,
    /// Running noise variance of `Y` and the increments it has seen.
    pub(crate) sigma2: f64,
    pub(crate) noise_n: f64,
    pub(crate) last_y: f64,
    /// The `y_ref` of the prefix sums ([`RowSums::terms`]).
    pub(crate) y_ref: f64,
    /// The alarm: 0 none, 1 the isolator changed, 2 stiffness, 3 damping.
    pub(crate) alarm: u8,
    /// Row index of the alarm's onset, and the rows since it (the anchored fit).
    pub(crate) onset: u64,
    pub(crate) anchored: RowSums,
    /// The anchored sums as they were at the last row the 0.1 s window still supported
    /// the alarm's sizes: the event's size, free of the rows after the fault
    /// ended.
    pub(crate) supported: RowSums,
    /// Windows may only start at or after this row (after a clearing).
    pub(crate) fresh_from: u64,
    /// The learned baseline: its sums, its sizes, whether learned and when (rows).
    pub(crate) learning: RowSums,
    pub(crate) baseline: [f64; 2],
    pub(crate) learned: bool,
    pub(crate) learned_at: u64,
    /// The sizes outside an alarm (`[theta_s, theta_d, se_s, se_d]`), refreshed at the
    /// longest window's tests; whether the building moved enough for them; whether they
    /// are set (not after an alarm's rise or clearing, or a reset).
    pub(crate) held: [f64; 4],
    pub(crate) held_moving: bool,
    pub(crate) held_valid: bool,
}

/// The window-limited GLR on the integral equation (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct GlrTest {
    settings: GlrSettings,
    dt: f64,
    /// `h2` (eq G2) and `h1` (eq G3).
    h2: f64,
    h1: f64,
    /// Window lengths in rows.
    lengths: [usize; 4],
    /// Rows between a window's tests ([`ONSET_SPACING`]).
    steps: [u64; 4],
    /// The prefix slot of the last row (derived from the row count).
    head: usize,
    warmup_rows: u64,
    /// Rows after the dated onset that the anchored fit leaves out ([`ONSET_GUARD`]).
    guard_rows: u64,
    /// The indifference zone of the test (0 against the model).
    indifference: f64,
    /// The standard error a learned baseline must reach: `LEARNED_INDIFFERENCE /
    /// sqrt(h1)`.
    baseline_precision: f64,
    min_xd2: f64,
    noise_weight_floor: f64,
    integral: IntegralRegression,
    /// The last `max(lengths)` rows.
    ring: Vec<IntegralRow>,
    /// Prefix sums of the rows' terms ([`RowSums::terms`], from `y_ref`) since the last
    /// recomputation, one more than the ring (row `k - longest` is still needed): each
    /// window's sums are a difference of two of them, so a row costs one addition of
    /// terms, not two per window.
    prefix: Vec<[f64; 10]>,
    state: GlrState,
}

impl GlrTest {
    /// The stage for samples `context.dt` apart from a detector with the isolator of
    /// `context`.
    pub fn new(settings: &GlrSettings, context: &DecisionContext) -> Result<Self> {
        settings.validate()?;
        let dt = context.dt;
        let lengths = WINDOW_SECONDS.map(|s| ((s / dt).round() as usize).max(MIN_WINDOW_ROWS));
        let longest = lengths[lengths.len() - 1];
        let v_floor = settings.min_velocity / context.d;
        Ok(Self {
            settings: *settings,
            dt,
            h2: two_dof_threshold(settings.false_alarm_interval, dt),
            h1: one_dof_threshold(settings.false_alarm_interval, dt),
            baseline_precision: LEARNED_INDIFFERENCE
                / one_dof_threshold(settings.false_alarm_interval, dt).sqrt(),
            lengths,
            steps: lengths.map(|n| ((n as f64 * ONSET_SPACING).floor() as u64).max(1)),
            head: 0,
            warmup_rows: (settings.warmup / dt).ceil() as u64,
            guard_rows: (ONSET_GUARD / dt).round() as u64,
            indifference: match settings.baseline {
                Baseline::Model => 0.0,
                Baseline::Learned => LEARNED_INDIFFERENCE,
            },
            min_xd2: v_floor * v_floor,
            noise_weight_floor: dt / NOISE_MEMORY,
            integral: IntegralRegression::new(BoucWen::new(&context.params), context.d, dt),
            ring: vec![IntegralRow::default(); longest],
            prefix: vec![[0.0; 10]; longest + 1],
            state: GlrState::default(),
        })
    }

    /// Its settings.
    pub fn settings(&self) -> &GlrSettings {
        &self.settings
    }

    /// The thresholds `[h2, h1]` of eqs (G2) and (G3).
    pub fn thresholds(&self) -> [f64; 2] {
        [self.h2, self.h1]
    }

    /// The measured noise standard deviation of `Y` (NaN before any increment).
    pub fn noise(&self) -> f64 {
        if self.state.noise_n > 0.0 {
            self.state.sigma2.sqrt()
        } else {
            f64::NAN
        }
    }

    /// The learned baseline `[theta_s, theta_d]` and the time [s] (from the first
    /// sample) it was learned at, once learned.
    pub fn baseline(&self) -> Option<([f64; 2], f64)> {
        let s = &self.state;
        s.learned.then(|| {
            let at = if s.learned_at == 0 {
                0.0
            } else {
                (s.learned_at + 1) as f64 * self.dt
            };
            (s.baseline, at)
        })
    }

    fn longest(&self) -> usize {
        self.lengths[self.lengths.len() - 1]
    }

    /// The ring row of row index `i` (within the last `longest` rows).
    #[inline(always)]
    fn row(&self, i: u64) -> &IntegralRow {
        &self.ring[(i % self.ring.len() as u64) as usize]
    }

    /// Takes one row into the ring, the window sums and the noise estimate.
    #[inline(always)]
    fn take_in(&mut self, row: IntegralRow) {
        let k = self.state.rows;
        let cap = self.ring.len();
        if k > 0 {
            let d = row.y - self.state.last_y;
            let s = &mut self.state;
            s.noise_n += 1.0;
            let weight = (1.0 / s.noise_n).max(self.noise_weight_floor);
            s.sigma2 += weight * (0.5 * d * d - s.sigma2);
        }
        self.state.last_y = row.y;
        self.ring[(k % cap as u64) as usize] = row;
        self.state.rows = k + 1;
        if k >= self.state.rebased + cap as u64 || k == 0 {
            // Recomputed from the ring once per ring length (amortised one pass per row),
            // so that the prefix sums stay the size of a ring's rows.
            self.state.rebased = k;
            self.state.y_ref = row.y;
            self.rebuild_prefix();
        } else {
            let slots = self.prefix.len();
            let slot = (k % slots as u64) as usize;
            let before = if slot == 0 { slots - 1 } else { slot - 1 };
            let terms = RowSums::terms(&row, self.state.y_ref);
            let mut p = self.prefix[before];
            for (p, t) in p.iter_mut().zip(&terms) {
                *p += t;
            }
            self.prefix[slot] = p;
        }
        self.head = (k % self.prefix.len() as u64) as usize;
    }

    /// The prefix sums recomputed from the ring ([`fill_prefix`]).
    fn rebuild_prefix(&mut self) {
        fill_prefix(
            &mut self.prefix,
            &self.ring,
            self.state.rows,
            self.state.y_ref,
        );
    }

    /// Window `w`'s sums at the last row: the prefix sum there less the one `n` rows
    /// before (all rows when fewer than `n`).
    #[inline(always)]
    fn window(&self, w: usize) -> RowSums {
        let n = self.lengths[w];
        let k = self.state.rows - 1;
        let slots = self.prefix.len();
        let slot = self.head;
        let mut sums = RowSums::new(self.state.y_ref);
        sums.s = self.prefix[slot];
        if k >= n as u64 {
            // The slot of row k - n, without a division.
            let old = if slot >= n {
                slot - n
            } else {
                slot + slots - n
            };
            for (s, p) in sums.s.iter_mut().zip(&self.prefix[old]) {
                *s -= p;
            }
        }
        sums
    }

    /// The largest statistic (G1) over the windows that are full and fresh, and the
    /// longest window's moments and fit when they were computed (the sizes outside an
    /// alarm are that fit's: computed once).
    #[inline(always)]
    fn largest_statistic(&self) -> (Option<f64>, Option<LongestFit>) {
        let s = &self.state;
        let last = self.lengths.len() - 1;
        let mut best: Option<f64> = None;
        let mut longest = None;
        for (w, &n) in self.lengths.iter().enumerate() {
            let n = n as u64;
            if s.rows < n || s.rows - n < s.fresh_from {
                break;
            }
            if s.rows % self.steps[w] != 0 {
                continue;
            }
            let m = self.window(w).moments(s.baseline);
            let fit = m.fit();
            if w == last {
                longest = Some((m, fit));
            }
            let Some(fit) = fit else { continue };
            let stat = if self.indifference > 0.0 {
                fit.beyond(&m, self.indifference)
            } else {
                fit.explained
            } / s.sigma2;
            if best.is_none_or(|b| stat > b) {
                best = Some(stat);
            }
        }
        (best, longest)
    }

    /// The learned-baseline mode's learning: every row until both standard errors are at
    /// most `baseline_precision`.
    fn learn(&mut self, row: &IntegralRow) {
        let s = &mut self.state;
        if s.learning.count() == 0.0 {
            s.learning = RowSums::new(row.y);
        }
        s.learning.add(row);
        if s.learning.count() < self.ring.len() as f64 {
            return;
        }
        let m = s.learning.moments([0.0; 2]);
        if let Some(fit) = m.fit() {
            let se = fit.stderr(&m, s.sigma2);
            if se[0] <= self.baseline_precision && se[1] <= self.baseline_precision {
                s.baseline = fit.theta;
                s.learned = true;
                s.learned_at = s.rows - 1;
            }
        }
    }

    /// Raises an alarm: dates its onset (eq G4) and starts the anchored fit there.
    fn raise(&mut self) {
        let onset = self.onset_estimate();
        let start = onset + self.guard_rows;
        let mut sums = RowSums::new(self.row(self.state.rows - 1).y);
        for i in start..self.state.rows {
            sums.add(self.row(i));
        }
        let s = &mut self.state;
        s.alarm = 1;
        s.held_valid = false;
        s.onset = onset;
        s.anchored = sums;
        s.supported = sums;
    }

    /// The onset of maximum likelihood over the ring's rows (eq G4): for each candidate
    /// row `j`, the regressors are `X_i - X_j` from `j` on and zero before it (the change
    /// starts there, the level of `Y` is free), and the onset is the `j` whose fit
    /// explains most. One backward pass of suffix sums, once per alarm.
    fn onset_estimate(&self) -> u64 {
        let k = self.state.rows;
        let first = k
            .saturating_sub(self.ring.len() as u64)
            .max(self.state.fresh_from);
        let m = (k - first) as f64;
        let [b0, b1] = self.state.baseline;
        let last = self.row(k - 1);
        let y_ref = last.y - b0 * last.xs - b1 * last.xd;
        let relative = |r: &IntegralRow| r.y - b0 * r.xs - b1 * r.xd - y_ref;
        let sy_all: f64 = (first..k).map(|i| relative(self.row(i))).sum();
        // Suffix sums from j to k - 1: n, s, d, y, ss, sd, dd, sy, dy.
        let mut t = [0.0f64; 9];
        let (mut best, mut best_j) = (f64::NEG_INFINITY, first);
        for j in (first..k).rev() {
            let r = self.row(j);
            let y = relative(r);
            t[0] += 1.0;
            t[1] += r.xs;
            t[2] += r.xd;
            t[3] += y;
            t[4] += r.xs * r.xs;
            t[5] += r.xs * r.xd;
            t[6] += r.xd * r.xd;
            t[7] += r.xs * y;
            t[8] += r.xd * y;
            if t[0] < MIN_WINDOW_ROWS as f64 {
                continue;
            }
            let (a, b, n) = (r.xs, r.xd, t[0]);
            // Sums of g = X - X_j over i >= j, their products and with y.
            let gs = t[1] - n * a;
            let gd = t[2] - n * b;
            let gss = t[4] - 2.0 * a * t[1] + n * a * a;
            let gsd = t[5] - a * t[2] - b * t[1] + n * a * b;
            let gdd = t[6] - 2.0 * b * t[2] + n * b * b;
            let gsy = t[7] - a * t[3];
            let gdy = t[8] - b * t[3];
            // Centred over the whole stretch (the intercept).
            let c = [gss - gs * gs / m, gsd - gs * gd / m, gdd - gd * gd / m];
            let cy = [gsy - gs * sy_all / m, gdy - gd * sy_all / m];
            let moments = Moments {
                yy: 0.0,
                y: cy,
                c,
                n: m,
            };
            if let Some(fit) = moments.fit() {
                if fit.explained > best {
                    best = fit.explained;
                    best_j = j;
                }
            }
        }
        best_j
    }

    /// Names (or revises) the kind from the anchored fit (eq G3), and clears the alarm
    /// when the longest window, after the onset, favours the healthy building.
    fn follow(&mut self, anchored: &Moments) {
        let Some(fit) = anchored.fit() else { return };
        let sigma2 = self.state.sigma2;
        let evidence = [
            (fit.explained - anchored.explained_by(1)) / sigma2,
            (fit.explained - anchored.explained_by(0)) / sigma2,
        ];
        // No name from fewer rows than the shortest window: over a few rows the two
        // regressors are parallel, and a few samples' error in the onset's date leaks
        // into the other kind (damping faults were first named stiffness 7-15 ms after
        // the onset on four of six records).
        let span = anchored.n >= self.lengths[0] as f64;
        let significant = evidence.map(|l| span && l >= self.h1);
        let (longest, last) = (self.longest() as u64, self.lengths.len() - 1);
        // The longest window and the 0.1 s one, once the longest lies after the onset.
        let after_onset = (self.state.rows - self.state.onset >= longest)
            .then(|| (self.window(last), self.window(1)));
        let s = &mut self.state;
        s.alarm = match (s.alarm, significant) {
            (_, [true, false]) => 2,
            (_, [false, true]) => 3,
            // Both: the stronger (a change of both kinds, or a model error).
            (1, [true, true]) => {
                if evidence[0] >= evidence[1] {
                    2
                } else {
                    3
                }
            }
            (kind, _) => kind,
        };
        if let Some((longest_window, recent_window)) = after_onset {
            let m = longest_window.moments(s.baseline);
            // Healthy is better than the alarm's sizes by h1, and the window alone shows
            // no change (G1 below h2).
            let change = m.fit().map_or(0.0, |f| f.explained / sigma2);
            let against = m.worse_than_none(fit.theta) / sigma2;
            // The sizes still hold when the 0.1 s window is explained better by them
            // than by half of them: past a fault's end, at most a quarter of that window
            // (25 ms) can be after it.
            // And only while the longest window itself shows the change (G1 at least
            // h2): in quiet shaking after a fault's end both explain the noise alike,
            // and the sizes took in 0.7 s of fault-free rows (-0.045 for -0.05).
            // Better by a likelihood ratio of at least h1 (the level that names a kind):
            // in weak shaking after a fault's end the two explain the 0.1 s window alike,
            // and a comparison decided by the noise let in 0.1-0.3 s of fault-free rows
            // (0.0494 for a damping fault of 0.05, El Centro 270).
            let recent = recent_window.moments(s.baseline);
            let half = [0.5 * fit.theta[0], 0.5 * fit.theta[1]];
            let favours =
                (recent.worse_than_none(half) - recent.worse_than_none(fit.theta)) / sigma2;
            if favours >= self.h1 && change >= self.h2 {
                s.supported = s.anchored;
            }
            if against >= self.h1 && change < self.h2 {
                s.alarm = 0;
                s.held_valid = false;
                s.fresh_from = s.rows;
            }
        } else {
            s.supported = s.anchored;
        }
    }

    /// The decision on the rows so far (the last one being the sample before the input).
    #[inline(always)]
    fn decision(&self) -> Decision {
        let s = &self.state;
        let mut d = Decision::UNDETERMINED;
        if s.alarm != 0 {
            let m = s.supported.moments(s.baseline);
            if let Some(fit) = m.fit() {
                d.stiffness = fit.theta[0];
                d.damping = fit.theta[1];
                d.stderr = fit.stderr(&m, s.sigma2);
            }
            d.verdict = match s.alarm {
                2 => Verdict::Stiffness,
                3 => Verdict::Damping,
                _ => Verdict::Fault,
            };
            // The input is one sample after the last row; the onset is row `onset`.
            d.since = (s.rows - s.onset) as f64 * self.dt;
            return d;
        }
        if s.held_valid && s.held_moving {
            [d.stiffness, d.damping, d.stderr[0], d.stderr[1]] = s.held;
            d.verdict = Verdict::Healthy;
        } else if s.rows >= self.warmup_rows {
            d.verdict = Verdict::Healthy;
        }
        d
    }

    /// Refreshes the sizes outside an alarm from the longest window's fit (`longest`, if
    /// already computed for this row) at its tests, or when none are held.
    #[inline(always)]
    fn hold_sizes(&mut self, longest_fit: Option<LongestFit>) {
        let last = self.lengths.len() - 1;
        if self.state.held_valid && self.state.rows % self.steps[last] != 0 {
            return;
        }
        let longest = self.window(last);
        let moving =
            longest.count() as usize >= self.longest() && longest.mean_xd2() >= self.min_xd2;
        let s = &mut self.state;
        s.held_valid = true;
        s.held_moving = moving;
        s.held = [f64::NAN; 4];
        if s.held_moving {
            let (m, fit) = longest_fit.unwrap_or_else(|| {
                let m = longest.moments(s.baseline);
                (m, m.fit())
            });
            if let Some(fit) = fit {
                let se = fit.stderr(&m, s.sigma2);
                s.held = [fit.theta[0], fit.theta[1], se[0], se[1]];
            }
        }
    }
}

impl DecisionStage for GlrTest {
    type Settings = GlrSettings;

    fn build(settings: &GlrSettings, context: &DecisionContext) -> Result<Self> {
        Self::new(settings, context)
    }

    /// Every sample is taken in (a dropout's repair included: the integral needs every
    /// step); the decision comes with the next sample, whose neighbours' mean completes
    /// the row (see [`crate::decision::integral_regression`]).
    #[inline]
    fn decide(&mut self, input: &DecisionInput) -> Decision {
        if !(input.x.is_finite() && input.v.is_finite() && input.w_hat.is_finite()) {
            return self.decision();
        }
        let Some(row) = self.integral.push(input.x, input.v, input.w_hat) else {
            return Decision::UNDETERMINED;
        };
        self.decide_row(row)
    }

    fn reset(&mut self) {
        self.integral.reset();
        self.ring.fill(IntegralRow::default());
        self.prefix.fill([0.0; 10]);
        self.head = 0;
        self.state = GlrState::default();
    }
}

impl GlrTest {
    /// The decision on a row of eq (I1) built outside the stage (the sweep's lanes build
    /// eight samples' rows at once, [`IntegralRegression`] over `F64x8`): what
    /// [`DecisionStage::decide`] does once its own regression has made the row. The
    /// stage's own regression is then left untouched.
    #[inline]
    pub(crate) fn decide_row(&mut self, row: IntegralRow) -> Decision {
        self.take_in(row);
        if self.state.rows < self.warmup_rows {
            return Decision::UNDETERMINED;
        }
        if self.settings.baseline == Baseline::Learned && !self.state.learned {
            self.learn(&row);
            if !self.state.learned {
                return Decision::UNDETERMINED;
            }
            // Windows before the baseline was learned were part of learning it.
            self.state.fresh_from = self.state.rows;
        }
        let mut longest = None;
        if self.state.alarm == 0 {
            let (stat, fit) = self.largest_statistic();
            longest = fit;
            if stat.is_some_and(|stat| stat >= self.h2) {
                self.raise();
            }
        } else if self.state.rows > self.state.onset + self.guard_rows {
            self.state.anchored.add(&row);
        }
        if self.state.alarm != 0 {
            let m = self.state.anchored.moments(self.state.baseline);
            self.follow(&m);
        }
        if self.state.alarm == 0 {
            self.hold_sizes(longest);
        }
        self.decision()
    }
}

/// Everything a checkpoint keeps of a [`GlrTest`] (its learned baseline included).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct GlrSnapshot {
    pub(crate) integral: IntegralState,
    pub(crate) ring: Vec<IntegralRow>,
    /// The prefix sums (new in format version 8; version 7 kept the windows' sums).
    pub(crate) prefix: Vec<[f64; 10]>,
    pub(crate) state: GlrState,
}

impl GlrSnapshot {
    /// Whether every stored number is finite and the alarm code known (a corrupted
    /// checkpoint is refused).
    pub(crate) fn is_finite(&self) -> bool {
        let i = &self.integral;
        let s = &self.state;
        let sums = [&s.anchored, &s.supported, &s.learning]
            .iter()
            .all(|w| w.s.iter().chain([&w.y_ref]).all(|v| v.is_finite()))
            && self.prefix.iter().flatten().all(|v| v.is_finite());
        [
            i.integral,
            i.last_rate,
            i.last_y,
            s.sigma2,
            s.noise_n,
            s.last_y,
            s.y_ref,
        ]
        .iter()
        .chain(&i.x)
        .chain(&i.v)
        .chain(&s.baseline)
        .all(|v| v.is_finite())
            && self
                .ring
                .iter()
                .all(|r| r.y.is_finite() && r.xs.is_finite() && r.xd.is_finite())
            && sums
            && s.alarm <= 3
    }
}

impl GlrTest {
    pub(crate) fn snapshot(&self) -> GlrSnapshot {
        GlrSnapshot {
            integral: self.integral.state,
            ring: self.ring.clone(),
            prefix: self.prefix.clone(),
            state: self.state,
        }
    }

    /// Restores a snapshot of a stage with the same settings and step; `Err` names what
    /// does not fit.
    pub(crate) fn restore(&mut self, snapshot: &GlrSnapshot) -> std::result::Result<(), String> {
        if snapshot.ring.len() != self.ring.len() || snapshot.prefix.len() != self.prefix.len() {
            return Err("holds a GLR ring of the wrong length".into());
        }
        self.integral.state = snapshot.integral;
        self.ring.copy_from_slice(&snapshot.ring);
        self.prefix.copy_from_slice(&snapshot.prefix);
        self.state = snapshot.state;
        self.head = (self.state.rows.saturating_sub(1) % self.prefix.len() as u64) as usize;

        Ok(())
    }

    /// Back to the freshly built state, but keeping a learned baseline: for the next
    /// record (the next earthquake) of the same building, which is then tested against
    /// what the earlier shaking taught from its first rows on.
    pub fn reset_keeping_baseline(&mut self) {
        let kept = self.state;
        self.reset();
        if kept.learned {
            let s = &mut self.state;
            s.learned = true;
            s.baseline = kept.baseline;
            s.learned_at = 0;
            s.learning = kept.learning;
        }
    }
}

impl<O, H, Df> crate::Monitor<O, H, Df, GlrTest>
where
    O: crate::DisturbanceObserver,
    H: crate::HealthyModel,
    Df: crate::Differentiator,
{
    /// Starts a new record (the next earthquake): detector, alarms and events as freshly
    /// built, the GLR stage's learned baseline kept ([`GlrTest::reset_keeping_baseline`]).
    pub fn start_record(&mut self) {
        self.detector.reset();
        self.decision.reset_keeping_baseline();
        self.alarms.reset();
        self.events.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq (G2) at 1 kHz and a year: `2 ln(4 * 3.15e7 / 1e-3)`.
    #[test]
    fn thresholds_follow_the_false_alarm_rate() {
        let h2 = two_dof_threshold(3.15e7, 1e-3);
        assert!((h2 - 2.0 * (1.26e11f64).ln()).abs() < 1e-9);
        // h1: Mills' bound at the level must equal p (bisection to 1e-12 relative).
        let h1 = one_dof_threshold(3.15e7, 1e-3);
        let z = h1.sqrt();
        let bound = 2.0 * (-0.5 * z * z).exp() / (z * (2.0 * std::f64::consts::PI).sqrt());
        assert!((bound / (1e-3 / 3.15e7) - 1.0).abs() < 1e-6, "{h1} {bound}");
    }
}

#[cfg(test)]
mod sliding_sums {
    use super::*;
    use crate::sensors::rng::{Gaussian, SplitMix64, Xoshiro256PlusPlus};

    /// After any number of rows, every window's sliding sums equal the same window summed
    /// afresh from the last `n` rows (the longest window once removed its newest row
    /// instead of its oldest, and so only moved at the once-per-ring recomputation).
    #[test]
    fn every_window_holds_exactly_its_last_rows() {
        let p = crate::IsolatorParams::default();
        let context = DecisionContext {
            dt: 1e-3,
            k_residual: 1.0,
            d: p.d,
            params: p,
        };
        let mut glr = GlrTest::new(&GlrSettings::default(), &context).unwrap();
        let mut noise = Gaussian::new(Xoshiro256PlusPlus::from_splitmix(&mut SplitMix64::new(7)));
        let mut rows = Vec::new();
        // Rows past two ring lengths and a half, so that both paths (sliding and
        // recomputed) have run, and checked at a row between recomputations.
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            let row = IntegralRow {
                y: 0.3 + 1e-3 * noise.next_normal(),
                xs: (3.0 * t).sin(),
                xd: 3.0 * (3.0 * t).cos(),
            };
            glr.take_in(row);
            rows.push(row);
        }
        // Rounding of ~400 additions of O(1) terms, far below any real difference of one
        // row (a row's terms are O(1e-2) or more).
        const ROUNDING: f64 = 1e-9;
        for (w, &n) in glr.lengths.iter().enumerate() {
            let sums = glr.window(w);
            let mut fresh = RowSums::new(sums.y_ref);
            for r in &rows[rows.len() - n..] {
                fresh.add(r);
            }
            for j in 0..10 {
                assert!(
                    (sums.s[j] - fresh.s[j]).abs() <= ROUNDING * (1.0 + fresh.s[j].abs()),
                    "window {n}: term {j} is {} where its rows give {}",
                    sums.s[j],
                    fresh.s[j]
                );
            }
        }
    }
}
