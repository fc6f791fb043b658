//! The sweep's pass 2 for the GLR stage ([`crate::GlrTest`], `stage="glr"`): the rows of
//! the integral equation (I1) in lanes, the test per lane.
//!
//! The GLR reads no derivative, so this pass needs no spline: per sample, the rows of
//! eight scenarios at once from the measured `x`, `v` and `w_hat` that pass 1 kept
//! ([`IntegralRegression`] over [`F64x8`]: the scalar stage's own arithmetic, branch-free,
//! so each lane's row has the scalar row's bits), then each lane's row through its own
//! [`GlrTest::decide_row`], its alarm events and its metrics, as
//! [`crate::detect_with`] makes them for that scenario with the GLR stage.
//!
//! The test stays scalar per lane: its onsets, its naming of the kind and its clearing
//! branch on each lane's own history (an alarm raised in one lane dates an onset over its
//! ring there and nowhere else), and its window statistics are read only when due. The
//! ring and prefix sums are the stage's state, kept per lane with it.

// Lane code indexes several arrays by one lane index, as the scalar code names fields.
#![allow(clippy::needless_range_loop)]

use crate::decision::alarm::{record_event, AlarmEvent, AlarmTracker};
use crate::decision::glr::{GlrSettings, GlrTest};
use crate::decision::integral_regression::IntegralRegression;
use crate::error::Result;
use crate::lane::{F64x8, Real, LANES};
use crate::model::bouc_wen::BoucWen;
use crate::stages::{Decision, DecisionContext, DecisionStage};
use crate::sweep::dispatch::Dispatch;
use crate::sweep::scenario_metrics::{
    MetricsAccumulator, ScenarioMetrics, Scoring, EVENTS_RESERVED,
};

/// How much larger than `max |w_hat| / dt` the spline's slopes can be, at the very most.
/// The not-a-knot slopes solve a tridiagonal system whose right side is `3 / dt` times
/// differences of `w_hat` and whose inverse has a norm of a few units, so the slopes are
/// within a few tens of `max |w_hat| / dt`; a million leaves a wide margin.
const SLOPE_GAIN: f64 = 1e6;

/// The residual bound below which the scalar path's residual (16) is surely finite (far
/// under `f64::MAX`, 1.8e308, with room for the factor [`SLOPE_GAIN`] bounds).
const RESIDUAL_BOUND: f64 = 1e300;

/// What pass 1 kept that the GLR reads, per sample: the measured `x` and `v` in lanes,
/// each lane's `w_hat`, and `w_h'` (in `signals[i][1]`: only its size is read, to know
/// that the scalar path's residual (16) would not overflow).
pub(crate) struct GlrInputs<'a> {
    pub(crate) x: &'a [F64x8],
    pub(crate) v: &'a [F64x8],
    pub(crate) w_hat: &'a [Vec<f64>; LANES],
    pub(crate) signals: &'a [[F64x8; 2]],
}

/// Where the lanes' events and metrics are kept (the kernel's per-thread buffers).
pub(crate) struct GlrOutputs<'a> {
    pub(crate) events: &'a mut [Vec<AlarmEvent>; LANES],
    pub(crate) metrics: &'a mut [MetricsAccumulator; LANES],
}

/// The stage as the sweep's scalar path builds it, and the constants the lanes share.
#[derive(Debug, Clone)]
pub(crate) struct GlrLanes {
    /// A freshly built stage (every lane starts from a copy).
    fresh: GlrTest,
    /// The rows' law and constants, the detector's model in every lane.
    law: BoucWen,
    d: f64,
    dt: f64,
    k_residual: f64,
}

impl GlrLanes {
    /// The stage of `settings` for the sweep's detector (`context`, as its monitor
    /// would build it). Errors: the settings' `Parameter`.
    pub(crate) fn new(settings: &GlrSettings, context: &DecisionContext) -> Result<Self> {
        Ok(Self {
            fresh: GlrTest::build(settings, context)?,
            law: BoucWen::new(&context.params),
            d: context.d,
            dt: context.dt,
            k_residual: context.k_residual,
        })
    }
}

/// Pass 2 with the GLR at the chosen level: each unflagged lane's metrics, `None` for the
/// others and for a lane whose residual the scalar path might find overflowing (it then
/// reports it).
pub(crate) fn decide_glr_lanes(
    dispatch: Dispatch,
    lanes: &GlrLanes,
    sample_dt: f64,
    scoring: &[Option<&Scoring>; LANES],
    flagged: &[bool; LANES],
    inputs: &GlrInputs<'_>,
    out: &mut GlrOutputs<'_>,
) -> [Option<ScenarioMetrics>; LANES] {
    match dispatch {
        Dispatch::Baseline => decide_generic(lanes, sample_dt, scoring, flagged, inputs, out),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `sweep_with` only passes a level `Dispatch::available` detected.
        Dispatch::Avx2 => unsafe { decide_avx2(lanes, sample_dt, scoring, flagged, inputs, out) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Dispatch::Avx512 => unsafe {
            decide_avx512(lanes, sample_dt, scoring, flagged, inputs, out)
        },
        #[cfg(not(target_arch = "x86_64"))]
        _ => decide_generic(lanes, sample_dt, scoring, flagged, inputs, out),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn decide_avx2(
    lanes: &GlrLanes,
    sample_dt: f64,
    scoring: &[Option<&Scoring>; LANES],
    flagged: &[bool; LANES],
    inputs: &GlrInputs<'_>,
    out: &mut GlrOutputs<'_>,
) -> [Option<ScenarioMetrics>; LANES] {
    decide_generic(lanes, sample_dt, scoring, flagged, inputs, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn decide_avx512(
    lanes: &GlrLanes,
    sample_dt: f64,
    scoring: &[Option<&Scoring>; LANES],
    flagged: &[bool; LANES],
    inputs: &GlrInputs<'_>,
    out: &mut GlrOutputs<'_>,
) -> [Option<ScenarioMetrics>; LANES] {
    decide_generic(lanes, sample_dt, scoring, flagged, inputs, out)
}

/// Sample by sample: the rows in lanes, then per lane the test, its alarm events and
/// metrics, as `detect` makes them (sample `i` at `i * sample_dt`).
#[inline(always)]
fn decide_generic(
    lanes: &GlrLanes,
    sample_dt: f64,
    scoring: &[Option<&Scoring>; LANES],
    flagged: &[bool; LANES],
    inputs: &GlrInputs<'_>,
    out: &mut GlrOutputs<'_>,
) -> [Option<ScenarioMetrics>; LANES] {
    let len = inputs.v.len();
    let mut live = [false; LANES];
    for l in 0..LANES {
        live[l] = !flagged[l] && scoring[l].is_some();
    }
    let mut rows = IntegralRegression::<F64x8>::splat(&lanes.law, lanes.d, lanes.dt);
    let mut tests: [GlrTest; LANES] = std::array::from_fn(|_| lanes.fresh.clone());
    let mut alarms: [AlarmTracker; LANES] = std::array::from_fn(|_| AlarmTracker::default());
    for l in 0..LANES {
        out.events[l].clear();
        out.events[l].reserve(EVENTS_RESERVED);
        if let Some(scoring) = scoring[l] {
            out.metrics[l].start(scoring);
            out.metrics[l].reserve(len);
        }
    }
    // The largest |w_hat| and |w_h'| per lane (a non-finite w_h' counts as infinite).
    let mut w_hat_max = F64x8::splat(0.0);
    let mut w_h_dot_max = F64x8::splat(0.0);
    let infinite = F64x8::splat(f64::INFINITY);
    for i in 0..len {
        let w_hat = F64x8::from_fn(|l| inputs.w_hat[l][i]);
        let w_h_dot = inputs.signals[i][1];
        w_hat_max = w_hat_max.max(w_hat.abs());
        w_h_dot_max = w_h_dot_max.max(F64x8::select(w_h_dot.is_finite(), w_h_dot.abs(), infinite));
        let row = rows.push(inputs.x[i], inputs.v[i], w_hat);
        let time = i as f64 * sample_dt;
        for l in 0..LANES {
            if !live[l] {
                continue;
            }
            // The first sample completes no row: the scalar stage returns this too.
            let d = match &row {
                Some(row) => tests[l].decide_row(row.lane(l)),
                None => Decision::UNDETERMINED,
            };
            let change = alarms[l].update(time, &d);
            if let Some(closed) = change.closed {
                record_event(&mut out.events[l], closed);
            }
            if change.opened {
                if let Some(open) = alarms[l].open() {
                    record_event(&mut out.events[l], *open);
                }
            }
            out.metrics[l].push(time, d.verdict, [d.stiffness, d.damping], d.smoothed);
        }
    }
    let k = lanes.k_residual.abs();
    std::array::from_fn(|l| {
        // The scalar path computes the spline's slopes and the residual (16), and fails
        // if it overflows: a lane that comes anywhere near is left to it.
        let bound = k * (SLOPE_GAIN * (w_hat_max[l] / lanes.dt) + w_h_dot_max[l]);
        if !live[l] || !(bound < RESIDUAL_BOUND) {
            return None;
        }
        if let Some(open) = alarms[l].open() {
            record_event(&mut out.events[l], *open);
        }
        Some(out.metrics[l].finish(&out.events[l]))
    })
}
