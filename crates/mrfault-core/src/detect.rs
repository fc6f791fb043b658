//! The offline detector: the same stages as the streaming [`crate::Monitor`] over a whole
//! recorded array of measurements, with the differentiator's offline form (the spline
//! through every sample) in place of its streaming window.
//!
//! Dropouts (non-finite samples) are repaired exactly as in the streaming detector
//! ([`crate::input_window`]), with the differentiator's lag: the pipeline takes in the
//! same samples in both, so `f_hat`, the healthy model and the decisions' inputs agree, and
//! the residuals agree to the streaming differentiator's truncation error.

use crate::alarm::{record_event, AlarmEvent};
use crate::detector::DEFAULT_LAG;
use crate::error::{check_finite, Error, Result};
use crate::monitor::Monitor;
use crate::monitor::MonitorStep;
use crate::params::{DetectorGains, IsolatorParams};
use crate::sample::Sample;
use crate::sequential::SequentialSettings;
use crate::spline::MIN_SPLINE_SAMPLES;
use crate::stages::{
    DecisionStage, Differentiator, DisturbanceObserver, HealthyModel, IsolatorModel,
};
use crate::verdict::Verdict;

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
    /// Appends one decided sample to every column; its events through
    /// [`Detection::push_events`].
    #[inline(always)]
    pub(crate) fn push_step(&mut self, step: &MonitorStep) {
        let o = &step.output;
        let s = &o.signals;
        self.t.push(o.time);
        self.f_hat.push(s.f_hat);
        self.y_hat.push(s.y_hat);
        self.y_hat_dot.push(s.y_hat_dot);
        self.x_h.push(s.x_h);
        self.y_h.push(s.y_h);
        self.w_h.push(s.w_h);
        self.w_hat.push(s.w_hat);
        self.w_hat_dot.push(o.w_hat_dot);
        self.w_h_dot.push(s.w_h_dot);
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

    /// Empty columns for the offline detector's pipeline pass over `n` samples: `w_hat'`
    /// already at its length (the spline writes it in place), the decisions' columns
    /// reserved by [`finish_offline`].
    pub(crate) fn for_offline(n: usize) -> Self {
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
            w_hat_dot: vec![0.0; n],
            w_h_dot: column(),
            residual: column(),
            valid: Vec::with_capacity(n),
            // Room for the events of a typical record up front, so that a record with a
            // few events allocates no more often than one without.
            events: Vec::with_capacity(EVENTS_RESERVED),
            ..Detection::default()
        }
    }

    /// Appends the pipeline's signals at one sample.
    #[inline(always)]
    pub(crate) fn push_signals(&mut self, s: &crate::SampleSignals) {
        self.f_hat.push(s.f_hat);
        self.y_hat.push(s.y_hat);
        self.y_hat_dot.push(s.y_hat_dot);
        self.x_h.push(s.x_h);
        self.y_h.push(s.y_h);
        self.w_h.push(s.w_h);
        self.w_hat.push(s.w_hat);
        self.w_h_dot.push(s.w_h_dot);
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
    crate::params::check_dt(dt)?;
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
    run_offline(&monitor, t, x, v, phi, None, GridChecked::Yes)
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
    run_offline(monitor, t, x, v, phi, u, GridChecked::No)
}

/// [`detect_with`], the time grid checked unless the caller did.
pub(crate) fn run_offline<O, H, Df, Dc>(
    monitor: &Monitor<O, H, Df, Dc>,
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    u: Option<&[f64]>,
    grid: GridChecked,
) -> Result<Detection>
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
    let sample = |k: usize| Sample {
        x: x[k],
        v: v[k],
        phi: phi[k],
        u: u.map_or(0.0, |u| u[k]),
    };
    // A record of dropouts only would be bridged into zeros: refuse it, naming the first
    // bad value (or, for finite values that overflow eq (2), the first sample).
    let isolator = *monitor.detector.parts().pipeline.isolator();
    let usable = |y: &Sample| y.is_finite() && isolator.hysteretic_state(y).is_finite();
    if !(0..n).any(|k| usable(&sample(k))) {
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

    let mut out = Detection::for_offline(n);
    out.t.extend_from_slice(t);
    let mut monitor = monitor.clone();
    monitor.reset();
    let detector = &mut monitor.detector;
    let lag = detector.lag();
    let diverged_at = |i: usize| {
        move |e| match e {
            Error::Diverged { reason, .. } => Error::Diverged { time: t[i], reason },
            other => other,
        }
    };
    // The velocity each decision sees: the measured one, or its repair.
    let v_used: std::borrow::Cow<'_, [f64]> = if (0..n).all(|k| usable(&sample(k))) {
        // No dropout: the ring would hand every sample over unchanged, so the pipeline
        // reads the arrays directly (the same arithmetic, bit for bit, without the copies).
        let pipeline = detector.parts_mut().pipeline;
        let mut previous = Sample::default();
        for i in 0..n {
            let input = sample(i);
            let s = pipeline
                .advance(i as u64, &previous, input)
                .map_err(diverged_at(i))?;
            out.push_signals(&s);
            previous = input;
        }
        out.valid.resize(n, true);
        std::borrow::Cow::Borrowed(v)
    } else {
        // The same ring and repair as streaming: sample k arrives, sample k - lag is taken
        // in; after the last arrival the waiting samples are taken in as they are.
        let mut repaired = Vec::with_capacity(n);
        for k in 0..n + lag {
            let parts = detector.parts_mut();
            if k < n {
                parts.window.push(sample(k), parts.pipeline.isolator(), lag);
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
                .map_err(diverged_at(i))?;
            out.valid.push(parts.window.window_is_clean(i, lag));
            repaired.push(input.v);
            out.push_signals(&s);
        }
        std::borrow::Cow::Owned(repaired)
    };
    finish_offline(&mut monitor, &v_used, &mut out)?;
    Ok(out)
}

/// The offline stages after the pipeline pass: `out` holds the pipeline's signals and
/// validity at every sample (`out.t` the times), `v_used` the velocity each decision sees.
/// Fills in the spline's `w_hat'`, the residual (16), the decisions and the events.
pub(crate) fn finish_offline<O, H, Df, Dc>(
    monitor: &mut Monitor<O, H, Df, Dc>,
    v_used: &[f64],
    out: &mut Detection,
) -> Result<()>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
{
    out.dropped = monitor.detector.dropped_samples();
    let n = out.t.len();
    let k_residual = monitor.detector.gains().k_residual;
    // The residual column doubles as the differentiator's scratch before it is filled.
    out.residual.resize(n, 0.0);
    monitor
        .detector
        .differentiator()
        .slopes(&out.w_hat, &mut out.w_hat_dot, &mut out.residual);
    for k in 0..n {
        out.residual[k] = k_residual * (out.w_hat_dot[k] - out.w_h_dot[k]); // (16)
    }
    if let Some(k) = out.residual.iter().position(|r| !r.is_finite()) {
        // Finite inputs so large that f64 arithmetic overflows: as good as divergence.
        return Err(Error::Diverged {
            time: out.t[k],
            reason: format!("the residual overflowed: inputs near sample {k} are too large"),
        });
    }

    // Decisions in sample order, as the monitor makes them.
    out.smoothed_residual.reserve_exact(n);
    out.stiffness.reserve_exact(n);
    out.damping.reserve_exact(n);
    out.verdict.reserve_exact(n);
    out.alarm.reserve_exact(n);
    for (i, &v) in v_used.iter().enumerate() {
        // Only what the decision stage reads: residual, validity, v, y_hat', w_hat, w_hat'.
        let output = crate::detector::DetectorOutput {
            index: i as u64,
            time: out.t[i],
            residual: out.residual[i],
            valid: out.valid[i],
            w_hat_dot: out.w_hat_dot[i],
            signals: crate::SampleSignals {
                y_hat_dot: out.y_hat_dot[i],
                w_hat: out.w_hat[i],
                ..Default::default()
            },
            input: Sample {
                v,
                ..Sample::default()
            },
        };
        let step = monitor.decide(output);
        out.push_decision(&step);
        out.push_events(&step, monitor.open_event());
    }
    if let Some(open) = monitor.open_event() {
        record_event(&mut out.events, *open);
    }
    Ok(())
}
