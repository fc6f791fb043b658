//! The offline detector: the same stages as the streaming [`crate::Monitor`] over a whole
//! recorded array of measurements, with the differentiator's offline form (the spline
//! through every sample) in place of its streaming window.
//!
//! Dropouts (non-finite samples) are repaired exactly as in the streaming detector
//! ([`crate::detector::input_window`]), with the differentiator's lag: the pipeline takes in the
//! same samples in both, so `f_hat`, the healthy model and the decisions' inputs agree, and
//! the residuals agree to the streaming differentiator's truncation error.

use crate::decision::alarm::{record_event, AlarmEvent};
use crate::decision::monitor::Monitor;
use crate::decision::monitor::{BlockColumns, MonitorStep};
use crate::decision::sequential::SequentialSettings;
use crate::decision::verdict::Verdict;
use crate::detector::spline::DEFAULT_LAG;
use crate::detector::spline::MIN_SPLINE_SAMPLES;
use crate::error::{check_finite, Error, Result};
use crate::model::params::{DetectorGains, IsolatorParams};
use crate::sample::Sample;
use crate::stages::{
    DecisionInput, DecisionStage, Differentiator, DisturbanceObserver, HealthyModel, IsolatorModel,
};

/// How far a time stamp may stray from the uniform grid, as a fraction of `dt`. Time
/// columns of CSV files are often printed with few decimals (`0.001234` for 1 kHz data
/// carries 1e-6 s of rounding, 1e-3 of dt); anything larger is a real gap or jitter.
pub const TIME_GRID_TOLERANCE: f64 = 1e-3;

/// Alarm events reserved up front by [`detect_with`].
const EVENTS_RESERVED: usize = 16;

/// Every signal of the detector and every decision at every sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Detection {
    /// Time [s].
    pub t: Vec<f64>,
    /// Seismic force estimate `f_hat` [N], eq (11).
    pub f_hat: Vec<f64>,
    /// Filtered velocity `y_hat` [m/s].
    pub y_hat: Vec<f64>,
    /// Acceleration estimate `y_hat'` [m/s^2], eq (9).
    pub y_hat_dot: Vec<f64>,
    /// Healthy-model displacement [m].
    pub x_h: Vec<f64>,
    /// Healthy-model velocity [m/s].
    pub y_h: Vec<f64>,
    /// Healthy-model Bouc-Wen variable [-].
    pub w_h: Vec<f64>,
    /// `w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)` [-].
    pub w_hat: Vec<f64>,
    /// Derivative of `w_hat` from the differentiator [1/s].
    pub w_hat_dot: Vec<f64>,
    /// Healthy-model rate `w_h'` [1/s], eq (15).
    pub w_h_dot: Vec<f64>,
    /// Residual `r = K (w_hat' - w_h')` [1/s], eq (16).
    pub residual: Vec<f64>,
    /// The decision stage's smoothed regressed signal [1/s] (the readable residual; NaN
    /// for a stage without one).
    pub smoothed_residual: Vec<f64>,
    /// Whether the residual's differentiator window was free of dropouts.
    pub valid: Vec<bool>,
    /// Estimated stiffness fault size `dA` [-] (NaN while undetermined).
    pub stiffness: Vec<f64>,
    /// Estimated damping fault size `dA` [-] (NaN while undetermined).
    pub damping: Vec<f64>,
    /// The verdict at each sample.
    pub verdict: Vec<Verdict>,
    /// Whether the verdict names a fault.
    pub alarm: Vec<bool>,
    /// The alarm events, in order (the last one may be open).
    pub events: Vec<AlarmEvent>,
    /// Samples that were dropouts.
    pub dropped: u64,
}

impl Detection {
    /// Appends one decided sample: its time, residual, validity and decision, and with
    /// [`BlockColumns::All`] the observer's and healthy model's signals too (with
    /// [`BlockColumns::Decisions`] those columns are left as they are: empty in a block
    /// result). Its events go through [`Detection::push_events`].
    #[inline(always)]
    pub(crate) fn push_step(&mut self, step: &MonitorStep, columns: BlockColumns) {
        let o = &step.output;
        self.t.push(o.time);
        if columns == BlockColumns::All {
            let s = &o.signals;
            self.f_hat.push(s.f_hat);
            self.y_hat.push(s.y_hat);
            self.y_hat_dot.push(s.y_hat_dot);
            self.x_h.push(s.x_h);
            self.y_h.push(s.y_h);
            self.w_h.push(s.w_h);
            self.w_hat.push(s.w_hat);
            self.w_hat_dot.push(o.w_hat_dot);
            self.w_h_dot.push(s.w_h_dot);
        }
        self.residual.push(o.residual);
        self.valid.push(o.valid);
        self.push_decision(step);
    }

    #[inline(always)]
    fn push_decision(&mut self, step: &MonitorStep) {
        self.smoothed_residual.push(step.decision.smoothed);
        self.stiffness.push(step.decision.stiffness);
        self.damping.push(step.decision.damping);
        self.verdict.push(step.decision.verdict);
        self.alarm.push(step.decision.alarm());
    }

    /// Records the events a step closed or opened (`open` is the monitor's open event).
    #[inline(always)]
    pub(crate) fn push_events(&mut self, step: &MonitorStep, open: Option<&AlarmEvent>) {
        if let Some(closed) = step.change.closed {
            record_event(&mut self.events, closed);
        }
        if step.change.opened {
            if let Some(open) = open {
                record_event(&mut self.events, *open);
            }
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether it holds no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Empty columns with room for `n` samples.
    pub fn with_capacity(n: usize) -> Self {
        let column = || Vec::with_capacity(n);
        Self {
            t: column(),
            f_hat: column(),
            y_hat: column(),
            y_hat_dot: column(),
            x_h: column(),
            y_h: column(),
            w_h: column(),
            w_hat: column(),
            w_hat_dot: column(),
            w_h_dot: column(),
            residual: column(),
            smoothed_residual: column(),
            valid: Vec::with_capacity(n),
            stiffness: column(),
            damping: column(),
            verdict: Vec::with_capacity(n),
            alarm: Vec::with_capacity(n),
            events: Vec::with_capacity(EVENTS_RESERVED),
            dropped: 0,
        }
    }

    /// Empty columns with room for a block of `n` samples in the `columns` a monitor's
    /// block fills ([`crate::Monitor::update_block_with`]), none in the others.
    pub fn for_block(n: usize, columns: BlockColumns) -> Self {
        if columns == BlockColumns::All {
            return Self::with_capacity(n);
        }
        let column = || Vec::with_capacity(n);
        Self {
            t: column(),
            residual: column(),
            smoothed_residual: column(),
            valid: Vec::with_capacity(n),
            stiffness: column(),
            damping: column(),
            verdict: Vec::with_capacity(n),
            alarm: Vec::with_capacity(n),
            events: Vec::with_capacity(EVENTS_RESERVED),
            ..Self::default()
        }
    }
}

/// What a verdict column holds: the [`Verdict`] itself, or its integer code (`i8`, the
/// NumPy column of the Python bindings).
pub trait VerdictSlot: Copy + Default {
    /// The slot's value for `verdict`.
    fn from_verdict(verdict: Verdict) -> Self;
}

impl VerdictSlot for Verdict {
    #[inline(always)]
    fn from_verdict(verdict: Verdict) -> Self {
        verdict
    }
}

impl VerdictSlot for i8 {
    #[inline(always)]
    fn from_verdict(verdict: Verdict) -> Self {
        verdict.code()
    }
}

/// Rows a [`BlockAppend`] gathers before it appends them to the columns.
const APPEND_ROWS: usize = 64;

/// Steps appended to a [`Detection`] as [`Detection::push_step`] and
/// [`Detection::push_events`] append them, bit for bit, but gathered [`APPEND_ROWS`] at a
/// time in fixed arrays and appended a slice per column: a sample costs a store per
/// column instead of a `push` with its capacity check and length update. The rows
/// gathered reach the columns at [`BlockAppend::finish`] (and whenever the arrays are
/// full); the events go to the result at once.
pub(crate) struct BlockAppend<'a> {
    out: &'a mut Detection,
    columns: BlockColumns,
    /// Rows gathered and not yet appended.
    filled: usize,
    /// The signal columns' rows (with [`BlockColumns::All`]): `f_hat`, `y_hat`,
    /// `y_hat_dot`, `x_h`, `y_h`, `w_h`, `w_hat`, `w_hat_dot`, `w_h_dot`.
    signals: [[f64; APPEND_ROWS]; 9],
    /// `t`, `residual`, `smoothed_residual`, `stiffness`, `damping`.
    values: [[f64; APPEND_ROWS]; 5],
    valid: [bool; APPEND_ROWS],
    verdict: [Verdict; APPEND_ROWS],
    alarm: [bool; APPEND_ROWS],
}

impl Detection {
    /// An appender of steps to this result's `columns` (see [`BlockAppend`]).
    pub(crate) fn append_steps(&mut self, columns: BlockColumns) -> BlockAppend<'_> {
        BlockAppend {
            out: self,
            columns,
            filled: 0,
            signals: [[0.0; APPEND_ROWS]; 9],
            values: [[0.0; APPEND_ROWS]; 5],
            valid: [false; APPEND_ROWS],
            verdict: [Verdict::default(); APPEND_ROWS],
            alarm: [false; APPEND_ROWS],
        }
    }
}

impl BlockAppend<'_> {
    /// Appends one step as `push_step` then `push_events` would (`open` is the monitor's
    /// open event).
    #[inline(always)]
    pub(crate) fn push(&mut self, step: &MonitorStep, open: Option<&AlarmEvent>) {
        if self.filled == APPEND_ROWS {
            self.flush();
        }
        let i = self.filled;
        let (o, d) = (&step.output, &step.decision);
        if self.columns == BlockColumns::All {
            let s = &o.signals;
            let row = [
                s.f_hat,
                s.y_hat,
                s.y_hat_dot,
                s.x_h,
                s.y_h,
                s.w_h,
                s.w_hat,
                o.w_hat_dot,
                s.w_h_dot,
            ];
            for (column, value) in self.signals.iter_mut().zip(row) {
                column[i] = value;
            }
        }
        let row = [o.time, o.residual, d.smoothed, d.stiffness, d.damping];
        for (column, value) in self.values.iter_mut().zip(row) {
            column[i] = value;
        }
        self.valid[i] = o.valid;
        self.verdict[i] = d.verdict;
        self.alarm[i] = d.alarm();
        self.filled = i + 1;
        if let Some(closed) = step.change.closed {
            record_event(&mut self.out.events, closed);
        }
        if step.change.opened {
            if let Some(open) = open {
                record_event(&mut self.out.events, *open);
            }
        }
    }

    /// Appends the rows gathered to the columns.
    #[inline(never)]
    fn flush(&mut self) {
        let (n, out) = (self.filled, &mut *self.out);
        if self.columns == BlockColumns::All {
            let signals = [
                &mut out.f_hat,
                &mut out.y_hat,
                &mut out.y_hat_dot,
                &mut out.x_h,
                &mut out.y_h,
                &mut out.w_h,
                &mut out.w_hat,
                &mut out.w_hat_dot,
                &mut out.w_h_dot,
            ];
            for (column, rows) in signals.into_iter().zip(&self.signals) {
                column.extend_from_slice(&rows[..n]);
            }
        }
        let values = [
            &mut out.t,
            &mut out.residual,
            &mut out.smoothed_residual,
            &mut out.stiffness,
            &mut out.damping,
        ];
        for (column, rows) in values.into_iter().zip(&self.values) {
            column.extend_from_slice(&rows[..n]);
        }
        out.valid.extend_from_slice(&self.valid[..n]);
        out.verdict.extend_from_slice(&self.verdict[..n]);
        out.alarm.extend_from_slice(&self.alarm[..n]);
        self.filled = 0;
    }

    /// Appends what is still gathered: the columns as `push_step` would have left them.
    pub(crate) fn finish(mut self) {
        self.flush();
    }
}

/// The columns of a [`Detection`] as caller-owned slices, all of one length (the
/// record's), and its events and dropout count: where [`detect_with_columns`] writes (the
/// Python bindings hand it the buffers of the NumPy arrays of an earlier result).
#[derive(Debug)]
pub struct DetectionColumns<'a, V: VerdictSlot = Verdict> {
    /// Time [s].
    pub t: &'a mut [f64],
    /// `f_hat` [N], eq (11).
    pub f_hat: &'a mut [f64],
    /// `y_hat` [m/s].
    pub y_hat: &'a mut [f64],
    /// `y_hat'` [m/s^2], eq (9).
    pub y_hat_dot: &'a mut [f64],
    /// Healthy-model displacement [m].
    pub x_h: &'a mut [f64],
    /// Healthy-model velocity [m/s].
    pub y_h: &'a mut [f64],
    /// Healthy-model Bouc-Wen variable [-].
    pub w_h: &'a mut [f64],
    /// `w_hat` [-].
    pub w_hat: &'a mut [f64],
    /// `w_hat'` [1/s].
    pub w_hat_dot: &'a mut [f64],
    /// `w_h'` [1/s], eq (15).
    pub w_h_dot: &'a mut [f64],
    /// Residual [1/s], eq (16).
    pub residual: &'a mut [f64],
    /// Smoothed regressed signal [1/s].
    pub smoothed_residual: &'a mut [f64],
    /// Differentiator window free of dropouts.
    pub valid: &'a mut [bool],
    /// Stiffness fault size [-].
    pub stiffness: &'a mut [f64],
    /// Damping fault size [-].
    pub damping: &'a mut [f64],
    /// Verdicts.
    pub verdict: &'a mut [V],
    /// Whether the verdict names a fault.
    pub alarm: &'a mut [bool],
    /// The alarm events, replaced by the run's.
    pub events: &'a mut Vec<AlarmEvent>,
    /// Samples that were dropouts, replaced by the run's count.
    pub dropped: &'a mut u64,
}

impl<V: VerdictSlot> DetectionColumns<'_, V> {
    /// `Err(Input)` naming `out` unless every column holds `n` samples.
    pub(crate) fn check_len(&self, n: usize) -> Result<()> {
        let lengths = [
            ("t", self.t.len()),
            ("f_hat", self.f_hat.len()),
            ("y_hat", self.y_hat.len()),
            ("y_hat_dot", self.y_hat_dot.len()),
            ("x_h", self.x_h.len()),
            ("y_h", self.y_h.len()),
            ("w_h", self.w_h.len()),
            ("w_hat", self.w_hat.len()),
            ("w_hat_dot", self.w_hat_dot.len()),
            ("w_h_dot", self.w_h_dot.len()),
            ("residual", self.residual.len()),
            ("smoothed_residual", self.smoothed_residual.len()),
            ("valid", self.valid.len()),
            ("stiffness", self.stiffness.len()),
            ("damping", self.damping.len()),
            ("verdict", self.verdict.len()),
            ("alarm", self.alarm.len()),
        ];
        match lengths.iter().find(|(_, l)| *l != n) {
            None => Ok(()),
            Some((column, l)) => Err(Error::Input {
                name: "out",
                problem: format!("column `{column}` has length {l}, the input has {n} samples"),
            }),
        }
    }

    /// Writes the pipeline's signals at sample `i`.
    #[inline(always)]
    pub(crate) fn set_signals(&mut self, i: usize, s: &crate::SampleSignals) {
        self.f_hat[i] = s.f_hat;
        self.y_hat[i] = s.y_hat;
        self.y_hat_dot[i] = s.y_hat_dot;
        self.x_h[i] = s.x_h;
        self.y_h[i] = s.y_h;
        self.w_h[i] = s.w_h;
        self.w_hat[i] = s.w_hat;
        self.w_h_dot[i] = s.w_h_dot;
    }
}

impl Detection {
    /// Its columns as slices, for [`detect_with_columns`].
    pub fn columns_mut(&mut self) -> DetectionColumns<'_> {
        DetectionColumns {
            t: &mut self.t,
            f_hat: &mut self.f_hat,
            y_hat: &mut self.y_hat,
            y_hat_dot: &mut self.y_hat_dot,
            x_h: &mut self.x_h,
            y_h: &mut self.y_h,
            w_h: &mut self.w_h,
            w_hat: &mut self.w_hat,
            w_hat_dot: &mut self.w_hat_dot,
            w_h_dot: &mut self.w_h_dot,
            residual: &mut self.residual,
            smoothed_residual: &mut self.smoothed_residual,
            valid: &mut self.valid,
            stiffness: &mut self.stiffness,
            damping: &mut self.damping,
            verdict: &mut self.verdict,
            alarm: &mut self.alarm,
            events: &mut self.events,
            dropped: &mut self.dropped,
        }
    }

    /// Gives every column `n` samples in place (truncated or grown, reallocating only when
    /// a column's capacity is short of `n`), and room for a typical record's events.
    pub(crate) fn set_len(&mut self, n: usize) {
        for column in [
            &mut self.t,
            &mut self.f_hat,
            &mut self.y_hat,
            &mut self.y_hat_dot,
            &mut self.x_h,
            &mut self.y_h,
            &mut self.w_h,
            &mut self.w_hat,
            &mut self.w_hat_dot,
            &mut self.w_h_dot,
            &mut self.residual,
            &mut self.smoothed_residual,
            &mut self.stiffness,
            &mut self.damping,
        ] {
            resize_in_place(column, n, 0.0);
        }
        resize_in_place(&mut self.valid, n, false);
        resize_in_place(&mut self.alarm, n, false);
        resize_in_place(&mut self.verdict, n, Verdict::default());
        // Room for the events of a typical record up front, so that a record with a
        // few events allocates no more often than one without.
        self.events.clear();
        self.events.reserve(EVENTS_RESERVED);
    }
}

/// `column` at length `n`: truncated, or grown with `fill`, reallocating (to exactly `n`)
/// only if its capacity is short.
fn resize_in_place<T: Copy>(column: &mut Vec<T>, n: usize, fill: T) {
    column.truncate(n);
    column.reserve_exact(n - column.len());
    column.resize(n, fill);
}

/// Checks that `t` is a uniform increasing grid (within [`TIME_GRID_TOLERANCE`]) and
/// returns its step.
pub fn uniform_step(t: &[f64]) -> Result<f64> {
    check_finite("t", t)?;
    if t.len() < 2 {
        return Err(Error::Input {
            name: "t",
            problem: format!(
                "has {} sample(s), needs at least 2 to define a step",
                t.len()
            ),
        });
    }
    let n = t.len();
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    if !(dt > 0.0) {
        return Err(Error::Input {
            name: "t",
            problem: format!(
                "must be increasing, but t[0] = {} and t[{}] = {}",
                t[0],
                n - 1,
                t[n - 1]
            ),
        });
    }
    for (k, &tk) in t.iter().enumerate() {
        let expected = t[0] + k as f64 * dt;
        if (tk - expected).abs() > TIME_GRID_TOLERANCE * dt {
            return Err(Error::Input {
                name: "t",
                problem: format!(
                    "must be uniformly spaced: t[{k}] = {tk} is {:.3e} s off the grid of step \
                     {dt} s (tolerance {TIME_GRID_TOLERANCE} dt)",
                    tk - expected
                ),
            });
        }
    }
    Ok(dt)
}

/// Checks that `t` is a uniform grid whose step agrees with the stated `dt` (within
/// [`TIME_GRID_TOLERANCE`] of `dt`), for callers that know their sampling rate.
pub fn check_step(t: &[f64], dt: f64) -> Result<f64> {
    crate::model::params::check_dt(dt)?;
    let step = uniform_step(t)?;
    if (step - dt).abs() > TIME_GRID_TOLERANCE * dt {
        return Err(Error::Input {
            name: "dt",
            problem: format!(
                "= {dt} s disagrees with the step of `t`, {step} s (tolerance {TIME_GRID_TOLERANCE} dt)"
            ),
        });
    }
    Ok(step)
}

/// Runs the paper's detector (default lag) and sequential decision stage (default settings) on
/// measured `x [m], v [m/s], Phi [N]` of a passive isolator sampled at times `t` [s]
/// (uniform): observer (9)-(11), healthy model (13)-(15), `w_hat` from eq (2), its
/// derivative from the not-a-knot cubic spline through all samples, the residual (16) and
/// the decisions. See [`detect_with`] for other stages.
pub fn detect(
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    params: &IsolatorParams,
    gains: &DetectorGains,
) -> Result<Detection> {
    let mut out = Detection::default();
    detect_into(t, x, v, phi, params, gains, &mut out)?;
    Ok(out)
}

/// [`detect`] into a caller-owned `out`, typically the result of an earlier call reused:
/// every column is set to the record's length in place (truncated or grown; no
/// reallocation while its capacity suffices, so a record of the same length as the last
/// allocates nothing and writes into memory that is already mapped), then overwritten.
/// The values are those [`detect`] returns, bit for bit.
///
/// Errors: as [`detect`]. After an argument error `out` is unchanged; after `Diverged`
/// its contents are unspecified.
pub fn detect_into(
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    params: &IsolatorParams,
    gains: &DetectorGains,
    out: &mut Detection,
) -> Result<()> {
    params.validate()?;
    gains.validate()?;
    let dt = uniform_step(t)?;
    let monitor = Monitor::new(
        params,
        gains,
        dt,
        DEFAULT_LAG,
        &SequentialSettings::default(),
    )?;
    run_offline_into(&monitor, t, x, v, phi, None, GridChecked::Yes, out)
}

/// Whether the caller has already checked `t` against the monitor's `dt`.
#[derive(PartialEq)]
pub(crate) enum GridChecked {
    Yes,
    No,
}

/// The offline detector over the stages of `monitor` (a fresh one: its state is not
/// used), on samples `x, v, Phi` and optional control input `u` at times `t`, which must
/// be the uniform grid of the monitor's `dt`.
///
/// Errors: `Input` for mismatched lengths, too few samples, a bad time grid, or a record
/// without a single valid sample; `Diverged` with the time of the sample.
pub fn detect_with<O, H, Df, Dc>(
    monitor: &Monitor<O, H, Df, Dc>,
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    u: Option<&[f64]>,
) -> Result<Detection>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
{
    let mut out = Detection::default();
    run_offline_into(monitor, t, x, v, phi, u, GridChecked::No, &mut out)?;
    Ok(out)
}

/// [`detect_with`] with the decision stage holding where `hold` is true (it takes those
/// samples as invalid, as a dropout's; the `valid` column stays the detector's): the
/// redundant set's isolator verdict waiting while its force paths are in dispute
/// ([`crate::sensors::redundant`]).
///
/// Errors: as [`detect_with`], and `Input` naming `hold` unless it has the length of `t`.
pub fn detect_with_hold<O, H, Df, Dc>(
    monitor: &Monitor<O, H, Df, Dc>,
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    hold: &[bool],
) -> Result<Detection>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
{
    check_offline_inputs(monitor, t, x, v, phi, None, GridChecked::No)?;
    if hold.len() != t.len() {
        return Err(Error::Input {
            name: "hold",
            problem: format!("has length {}, must match t ({})", hold.len(), t.len()),
        });
    }
    let mut out = Detection::default();
    out.set_len(t.len());
    offline_pass(monitor, t, x, v, phi, None, Some(hold), out.columns_mut())?;
    Ok(out)
}

/// [`detect_with`] into a caller-owned `out`, resized in place as [`detect_into`] does.
///
/// Errors: as [`detect_with`]; after an argument error `out` is unchanged.
pub fn detect_with_into<O, H, Df, Dc>(
    monitor: &Monitor<O, H, Df, Dc>,
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    u: Option<&[f64]>,
    out: &mut Detection,
) -> Result<()>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
{
    run_offline_into(monitor, t, x, v, phi, u, GridChecked::No, out)
}

/// [`detect_with`] into caller-owned slices, each of the length of `t`.
///
/// Errors: as [`detect_with`], and `Input` naming `out` when a column's length differs
/// from `t`'s (checked after the inputs, before anything is written). After `Diverged`
/// the contents are unspecified.
pub fn detect_with_columns<O, H, Df, Dc, V>(
    monitor: &Monitor<O, H, Df, Dc>,
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    u: Option<&[f64]>,
    out: DetectionColumns<'_, V>,
) -> Result<()>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
    V: VerdictSlot,
{
    check_offline_inputs(monitor, t, x, v, phi, u, GridChecked::No)?;
    out.check_len(t.len())?;
    offline_pass(monitor, t, x, v, phi, u, None, out)
}

/// [`detect_with`] into a [`Detection`], the time grid checked unless the caller did.
#[allow(clippy::too_many_arguments)] // the signals, the grid's state and the output
pub(crate) fn run_offline_into<O, H, Df, Dc>(
    monitor: &Monitor<O, H, Df, Dc>,
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    u: Option<&[f64]>,
    grid: GridChecked,
    out: &mut Detection,
) -> Result<()>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
{
    check_offline_inputs(monitor, t, x, v, phi, u, grid)?;
    out.set_len(t.len());
    offline_pass(monitor, t, x, v, phi, u, None, out.columns_mut())
}

/// The samples of the offline detector's inputs, cut to the record's length.
#[derive(Clone, Copy)]
struct OfflineInputs<'a> {
    x: &'a [f64],
    v: &'a [f64],
    phi: &'a [f64],
    u: Option<&'a [f64]>,
}

impl OfflineInputs<'_> {
    #[inline(always)]
    fn sample(&self, k: usize) -> Sample {
        Sample {
            x: self.x[k],
            v: self.v[k],
            phi: self.phi[k],
            u: self.u.map_or(0.0, |u| u[k]),
        }
    }
}

/// Every check of the offline detector's inputs before it writes anything, in
/// [`detect_with`]'s order: lengths, the spline's minimum, the grid (unless checked), and
/// at least one usable sample.
fn check_offline_inputs<O, H, Df, Dc>(
    monitor: &Monitor<O, H, Df, Dc>,
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    u: Option<&[f64]>,
    grid: GridChecked,
) -> Result<()>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
{
    let n = t.len();
    let u_len = u.map_or(n, <[f64]>::len);
    for (name, len) in [
        ("x", x.len()),
        ("v", v.len()),
        ("phi", phi.len()),
        ("u", u_len),
    ] {
        if len != n {
            return Err(Error::Input {
                name,
                problem: format!("has length {len}, must match t ({n})"),
            });
        }
    }
    if n < MIN_SPLINE_SAMPLES {
        return Err(Error::Input {
            name: "t",
            problem: format!(
                "has {n} samples, the cubic spline needs at least {MIN_SPLINE_SAMPLES}"
            ),
        });
    }
    if grid == GridChecked::No {
        check_step(t, monitor.dt())?;
    }
    let inputs = OfflineInputs { x, v, phi, u };
    // A record of dropouts only would be bridged into zeros: refuse it, naming the first
    // bad value (or, for finite values that overflow eq (2), the first sample).
    let isolator = *monitor.detector.parts().pipeline.isolator();
    if !(0..n).any(|k| usable(&isolator, &inputs.sample(k))) {
        check_finite("x", x)?;
        check_finite("v", v)?;
        check_finite("phi", phi)?;
        if let Some(u) = u {
            check_finite("u", u)?;
        }
        return Err(Error::Input {
            name: "phi",
            problem: format!(
                "no sample is usable: w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa) \
                 overflows at every one (x[0] = {:e}, phi[0] = {:e})",
                x[0], phi[0]
            ),
        });
    }
    Ok(())
}

/// Whether a sample is taken in as it is (finite, and `w_hat` of it finite), not as a
/// dropout.
#[inline(always)]
fn usable<I: IsolatorModel>(isolator: &I, y: &Sample) -> bool {
    y.is_finite() && isolator.hysteretic_state(y).is_finite()
}

/// The offline detector over inputs [`check_offline_inputs`] has accepted, into columns
/// of their length (the decision stage holding where `hold` is true).
#[allow(clippy::too_many_arguments)] // the signals, the holds and the output
fn offline_pass<O, H, Df, Dc, V>(
    monitor: &Monitor<O, H, Df, Dc>,
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    u: Option<&[f64]>,
    hold: Option<&[bool]>,
    mut out: DetectionColumns<'_, V>,
) -> Result<()>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
    V: VerdictSlot,
{
    let n = t.len();
    let inputs = OfflineInputs {
        x: &x[..n],
        v: &v[..n],
        phi: &phi[..n],
        u: u.map(|u| &u[..n]),
    };
    out.t.copy_from_slice(t);
    let mut monitor = monitor.clone();
    monitor.reset();
    let detector = &mut monitor.detector;
    let lag = detector.lag();
    let isolator = *detector.parts().pipeline.isolator();
    // The displacement and velocity each decision sees: the measured ones, or their repair.
    let (x_used, v_used): (std::borrow::Cow<'_, [f64]>, std::borrow::Cow<'_, [f64]>) =
        if (0..n).all(|k| usable(&isolator, &inputs.sample(k))) {
            // No dropout: the ring would hand every sample over unchanged, so the pipeline
            // reads the arrays directly (the same arithmetic, bit for bit, without the
            // copies).
            let pipeline = detector.parts_mut().pipeline;
            let mut previous = Sample::default();
            for (i, &time) in t.iter().enumerate() {
                let input = inputs.sample(i);
                match pipeline.advance(i as u64, &previous, input) {
                    Ok(s) => out.set_signals(i, &s),
                    Err(e) => return Err(at_sample(e, time)),
                }
                previous = input;
            }
            out.valid.fill(true);
            (
                std::borrow::Cow::Borrowed(inputs.x),
                std::borrow::Cow::Borrowed(inputs.v),
            )
        } else {
            // The same ring and repair as streaming: sample k arrives, sample k - lag is
            // taken in; after the last arrival the waiting samples are taken in as they are.
            let mut repaired = Vec::with_capacity(n);
            let mut repaired_x = Vec::with_capacity(n);
            for k in 0..n + lag {
                let parts = detector.parts_mut();
                if k < n {
                    parts
                        .window
                        .push(inputs.sample(k), parts.pipeline.isolator(), lag);
                }
                let Some(i) = k.checked_sub(lag) else {
                    continue;
                };
                let input = parts.window.sample(i);
                let previous = if i == 0 {
                    Sample::default()
                } else {
                    parts.window.sample(i - 1)
                };
                let s = parts
                    .pipeline
                    .advance(i as u64, &previous, input)
                    .map_err(|e| at_sample(e, t[i]))?;
                out.valid[i] = parts.window.window_is_clean(i, lag);
                repaired.push(input.v);
                repaired_x.push(input.x);
                out.set_signals(i, &s);
            }
            (
                std::borrow::Cow::Owned(repaired_x),
                std::borrow::Cow::Owned(repaired),
            )
        };
    finish_offline(&mut monitor, &x_used, &v_used, hold, out)
}

/// The detector's divergence dated with the time of the sample it happened at.
#[cold]
pub(crate) fn at_sample(e: Error, time: f64) -> Error {
    match e {
        Error::Diverged { reason, .. } => Error::Diverged { time, reason },
        other => other,
    }
}

/// The offline stages after the pipeline pass: `out` holds the pipeline's signals and
/// validity at every sample (`out.t` the times), `x_used` and `v_used` the displacement
/// and velocity each decision sees.
/// Fills in the spline's `w_hat'`, the residual (16), the decisions, the events and the
/// dropout count. Where `hold` is true the decision stage takes the sample as invalid
/// (it holds; the `valid` column stays the detector's).
pub(crate) fn finish_offline<O, H, Df, Dc, V>(
    monitor: &mut Monitor<O, H, Df, Dc>,
    x_used: &[f64],
    v_used: &[f64],
    hold: Option<&[bool]>,
    out: DetectionColumns<'_, V>,
) -> Result<()>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
    V: VerdictSlot,
{
    *out.dropped = monitor.detector.dropped_samples();
    let n = out.t.len();
    let k_residual = monitor.detector.gains().k_residual;
    // The residual column doubles as the differentiator's scratch before it is filled.
    monitor
        .detector
        .differentiator()
        .slopes(out.w_hat, out.w_hat_dot, out.residual);
    let (residual, w_hat_dot, w_h_dot) = (
        &mut out.residual[..n],
        &out.w_hat_dot[..n],
        &out.w_h_dot[..n],
    );
    for k in 0..n {
        residual[k] = k_residual * (w_hat_dot[k] - w_h_dot[k]); // (16)
    }
    if let Some(k) = residual.iter().position(|r| !r.is_finite()) {
        // Finite inputs so large that f64 arithmetic overflows: as good as divergence.
        return Err(Error::Diverged {
            time: out.t[k],
            reason: format!("the residual overflowed: inputs near sample {k} are too large"),
        });
    }

    // Decisions in sample order, as the monitor makes them.
    let (t, valid, y_hat_dot, w_hat) = (
        &out.t[..n],
        &out.valid[..n],
        &out.y_hat_dot[..n],
        &out.w_hat[..n],
    );
    let (smoothed, stiffness, damping, verdict, alarm) = (
        &mut out.smoothed_residual[..n],
        &mut out.stiffness[..n],
        &mut out.damping[..n],
        &mut out.verdict[..n],
        &mut out.alarm[..n],
    );
    let (x_used, v_used) = (&x_used[..n], &v_used[..n]);
    let events = out.events;
    events.clear();
    for i in 0..n {
        // Straight from the columns: no whole detector output assembled per sample.
        let (d, change) = monitor.decide_input(
            t[i],
            &DecisionInput {
                residual: residual[i],
                valid: valid[i] && !hold.is_some_and(|h| h[i]),
                v: v_used[i],
                x: x_used[i],
                accel: y_hat_dot[i],
                w_hat: w_hat[i],
                w_hat_dot: w_hat_dot[i],
            },
        );
        smoothed[i] = d.smoothed;
        stiffness[i] = d.stiffness;
        damping[i] = d.damping;
        verdict[i] = V::from_verdict(d.verdict);
        alarm[i] = d.alarm();
        if let Some(closed) = change.closed {
            record_event(events, closed);
        }
        if change.opened {
            if let Some(open) = monitor.open_event() {
                record_event(events, *open);
            }
        }
    }
    if let Some(open) = monitor.open_event() {
        record_event(events, *open);
    }
    Ok(())
}
