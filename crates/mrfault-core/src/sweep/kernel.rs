//! The fused sweep kernel: many scenarios of one record, plant -> sensors -> detector ->
//! decision per step, each reduced to its [`ScenarioMetrics`] without storing its
//! trajectory.
//!
//! A scenario is a plant (its parameters may differ from the detector's model), a step
//! fault or none, seeded sensor noise ([`crate::SensorNoise`]) and its scoring rules.
//! Eight scenarios run side by side, one [`F64x8`] per signal, through the stages' own
//! generic code (the plant `model::plant::PassivePlant`, the detector
//! `detector::pipeline::PaperPipeline`, the decision stage's `Smoothing` and
//! [`crate::FaultEstimator`], all written over [`crate::lane::Real`]):
//!
//! 1. **Fused pass, in SIMD lanes.** Per sample: the plant's RK4 step (eqs 4-8), the
//!    restoring force (2), the sensors (each lane its own noise streams, the eight lanes'
//!    generators stepped side by side in chunks, [`crate::sweep::lane_noise`]; skipped when
//!    every lane measures exactly), `w_hat` and the
//!    observer and healthy model's RK4 step (9)-(15). Kept are the four signals the
//!    decision stage reads (`w_hat` per lane, contiguous for its spline; `w_h'`, `y_hat'`
//!    and the measured `v` per sample in lanes: 32 bytes per scenario-sample in place of
//!    the 144 of `simulate` + `detect`, in per-thread buffers reused from group to group
//!    and call to call).
//! 2. **The decisions.** Per lane, the differentiator's offline not-a-knot spline over
//!    `w_hat` (its back-substitution runs from the record's end, so `w_hat` must be
//!    whole: this is why pass 1 keeps it); then sample by sample the residual (16) and the
//!    default decision stage's filters and least squares in lanes, its test
//!    ([`crate::SequentialTest`], with its
//!    branches) and the alarm events per lane in scalar code, reduced on the fly
//!    ([`MetricsAccumulator`]).
//!
//! Every lane computes exactly what [`crate::offline::simulate`] -> [`SensorNoise::measure`] ->
//! [`crate::detect_with`] compute for its scenario, bit for bit (`tests/sweep.rs`), on
//! every dispatch level ([`Dispatch`]): pass 1 is one generic function compiled three
//! times, for the baseline target, AVX2 and AVX-512F, chosen at run time. A lane whose
//! plant or detector diverges, whose residual overflows or whose samples are dropouts is
//! flagged and its scenario re-run on the scalar path, which returns its error (with its
//! time) or its metrics ([`ScenarioMetrics::scalar`]); so is a scenario that does not fit
//! the lanes (a piecewise-linear fault, a plant whose sub-steps or Bouc-Wen exponent
//! differ from its group's, a detector with sub-steps).
//!
//! Lane groups run in parallel on rayon.

// Lane code indexes several arrays by one lane index, as the scalar code names fields.
#![allow(clippy::needless_range_loop)]

// Every `*_generic` function here is `#[inline(always)]` into its dispatch level's
// `#[target_feature]` function, with the stages it calls, so that each level compiles
// the generic stages for its own instructions.

use std::cell::RefCell;

use rayon::prelude::*;

use crate::decision::alarm::{record_event, AlarmEvent, AlarmTracker};
use crate::decision::glr::{GlrSettings, GlrTest};
use crate::decision::monitor::Monitor;
use crate::decision::sequential::{EstimatedSizes, SequentialSettings, SequentialTest};
use crate::detector::healthy::BoucWenHealthyModel;
use crate::detector::observer::LyapunovObserver;
use crate::detector::pipeline::PaperPipeline;
use crate::detector::spline::CubicSplineDifferentiator;
use crate::detector::streaming::Detector;
use crate::error::{Error, Result};
use crate::lane::{F64x8, Mask8, Real, U64x8, LANES};
use crate::model::bouc_wen::DIVERGENCE_FACTOR;
use crate::model::fault::{Fault, FaultKind, Profile};
use crate::model::ground_motion::GroundMotion;
use crate::model::params::{check_dt, DetectorGains, IsolatorParams};
use crate::model::plant::{Forcing, PassivePlant};
use crate::offline::detect::{detect_with, uniform_step};
use crate::offline::simulate::{bouc_wen_bound, plant_substeps, simulate};
use crate::sample::Measured;
use crate::sensors::noise::{SensorNoise, SensorNoiseSettings};
use crate::stages::{DecisionStage, Differentiator};
pub use crate::sweep::dispatch::Dispatch;
use crate::sweep::glr_lanes::{decide_glr_lanes, GlrInputs, GlrLanes, GlrOutputs};
use crate::sweep::lane_health::LaneHealth;
#[cfg(target_arch = "x86_64")]
use crate::sweep::lane_noise::avx2::Avx2Words;
use crate::sweep::lane_noise::{LaneNoise, CHUNK};
use crate::sweep::scenario_metrics::{
    MetricsAccumulator, ScenarioMetrics, Scoring, EVENTS_RESERVED,
};

/// What every scenario of a sweep shares: the record, the detector and its rate.
#[derive(Debug, Clone)]
pub struct SweepSetup<'a> {
    /// The record.
    pub ground: &'a GroundMotion,
    /// The detector's model of the isolator.
    pub model: IsolatorParams,
    /// The detector's gains.
    pub gains: DetectorGains,
    /// The differentiator's lag [samples].
    pub lag: usize,
    /// The sequential decision stage's settings.
    pub settings: SequentialSettings,
    /// The decision stage.
    pub stage: SweepStage,
    /// Simulation and sampling step [s] (the sensors measure every simulated sample).
    pub dt: f64,
}

/// The decision stage a sweep scores, as `detect(stage=...)` names it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SweepStage {
    /// The sequential test ([`SequentialTest`]) with the setup's `settings`.
    #[default]
    Sequential,
    /// The GLR on the integrated equation ([`GlrTest`]) with these settings (the setup's
    /// `settings` are then only checked).
    Glr(GlrSettings),
}

/// One scenario: the plant, its fault, its sensors and how it is scored.
#[derive(Debug, Clone)]
pub struct SweepScenario {
    /// The plant's parameters (the model's, or a mismatch).
    pub plant: IsolatorParams,
    /// The fault, if any.
    pub fault: Option<Fault>,
    /// The sensors, with this scenario's seed.
    pub noise: SensorNoiseSettings,
    /// The scoring rules.
    pub scoring: Scoring,
}

/// [`sweep_with`] at the widest dispatch level available.
pub fn sweep(
    setup: &SweepSetup<'_>,
    scenarios: &[SweepScenario],
    threads: Option<usize>,
) -> Result<Vec<Result<ScenarioMetrics>>> {
    sweep_with(setup, scenarios, threads, Dispatch::best())
}

/// Every scenario's metrics, in their order, on `threads` threads (default: rayon's
/// global pool) with the fused pass built for `dispatch`.
///
/// Errors: the setup's (`Parameter` for the model, gains, `dt`, lag or settings; the
/// detector's sub-step bound), `Parameter` naming `threads` or `dispatch` (a level this
/// processor lacks). A scenario's own error (its plant diverged, a bad fault or noise
/// setting) is its entry's.
pub fn sweep_with(
    setup: &SweepSetup<'_>,
    scenarios: &[SweepScenario],
    threads: Option<usize>,
    dispatch: Dispatch,
) -> Result<Vec<Result<ScenarioMetrics>>> {
    if !Dispatch::available().contains(&dispatch) {
        return Err(Error::Parameter {
            name: "dispatch",
            value: f64::NAN,
            bound: format!(
                "a level this processor has ({:?}), not {}",
                Dispatch::available(),
                dispatch.name()
            ),
        });
    }
    let grid = Grid::new(setup)?;
    let groups: Vec<&[SweepScenario]> = scenarios.chunks(LANES).collect();
    let run = || -> Vec<Vec<Result<ScenarioMetrics>>> {
        groups
            .par_iter()
            .map(|group| run_group(setup, &grid, group, dispatch))
            .collect()
    };
    let results = match threads {
        None => run(),
        Some(n) => {
            if n == 0 {
                return Err(Error::Parameter {
                    name: "threads",
                    value: 0.0,
                    bound: "at least 1".into(),
                });
            }
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Error::Parameter {
                    name: "threads",
                    value: n as f64,
                    bound: format!("a thread count the system can start ({e})"),
                })?
                .install(run)
        }
    };
    Ok(results.into_iter().flatten().collect())
}

/// One scenario on the scalar path: [`simulate`], [`SensorNoise::measure`] and
/// [`detect_with`] (the paper's detector and the setup's stage with its options), then the
/// same reduction. The reference the kernel is tested against, and its fallback.
pub fn score_scalar(setup: &SweepSetup<'_>, scenario: &SweepScenario) -> Result<ScenarioMetrics> {
    let sim = simulate(
        setup.ground,
        &scenario.plant,
        scenario.fault.as_ref(),
        setup.dt,
        None,
    )?;
    let m = SensorNoise::new(&scenario.noise)?.measure(&sim, 1)?;
    let step = uniform_step(&m.t)?;
    let d = match &setup.stage {
        SweepStage::Sequential => {
            detect_with(&sweep_monitor(setup, step)?, &m.t, &m.x, &m.v, &m.phi, None)?
        }
        SweepStage::Glr(settings) => {
            let detector = Detector::new(&setup.model, &setup.gains, step, setup.lag)?;
            let monitor = GlrSweepMonitor::with_stages(detector, settings)?;
            detect_with(&monitor, &m.t, &m.x, &m.v, &m.phi, None)?
        }
    };
    let mut acc = MetricsAccumulator::default();
    acc.start(&scenario.scoring);
    for i in 0..d.len() {
        acc.push(
            d.t[i],
            d.verdict[i],
            [d.stiffness[i], d.damping[i]],
            d.smoothed_residual[i],
        );
    }
    Ok(ScenarioMetrics {
        scalar: true,
        ..acc.finish(&d.events)
    })
}

/// The stages the kernel runs in lanes, named (not the crate's defaults): the paper's
/// detector and the sequential test. `tests/sweep.rs` compares the kernel with
/// [`score_scalar`] on these stages.
type SweepMonitor =
    Monitor<LyapunovObserver, BoucWenHealthyModel, CubicSplineDifferentiator, SequentialTest>;

/// The same detector with the GLR stage ([`SweepStage::Glr`]).
type GlrSweepMonitor =
    Monitor<LyapunovObserver, BoucWenHealthyModel, CubicSplineDifferentiator, GlrTest>;

/// The monitor of `setup` for samples `step` apart.
fn sweep_monitor(setup: &SweepSetup<'_>, step: f64) -> Result<SweepMonitor> {
    SweepMonitor::with_stages(
        Detector::new(&setup.model, &setup.gains, step, setup.lag)?,
        &setup.settings,
    )
}

/// The sample grid and the detector every lane shares.
struct Grid {
    /// Output steps: samples `0..=steps`, `t[k] = k dt`.
    steps: usize,
    /// The detector's step as `detect` derives it from the time column.
    step: f64,
    monitor: SweepMonitor,
    /// The GLR's lanes when the setup's stage is the GLR (pass 1 then keeps `x`).
    glr: Option<GlrLanes>,
    /// Whether the detector takes one RK4 step per sample (else: scalar path only).
    lanes_fit: bool,
}

impl Grid {
    fn new(setup: &SweepSetup<'_>) -> Result<Self> {
        setup.model.validate()?;
        setup.gains.validate()?;
        check_dt(setup.dt)?;
        // simulate's grid: the same rounding allowance on duration / dt.
        let duration = setup.ground.duration();
        let steps = (duration / setup.dt * (1.0 + 1e-12)).floor() as usize;
        // uniform_step on t[k] = k dt: (t[last] - t[0]) / last.
        let step = if steps > 0 {
            (steps as f64 * setup.dt - 0.0) / steps as f64
        } else {
            setup.dt
        };
        let monitor = sweep_monitor(setup, step)?;
        let glr = match &setup.stage {
            SweepStage::Sequential => None,
            SweepStage::Glr(settings) => Some(GlrLanes::new(
                settings,
                &monitor.detector().decision_context(),
            )?),
        };
        let lanes_fit = monitor.detector().substeps() == 1
            && steps + 1 >= crate::detector::spline::MIN_SPLINE_SAMPLES
            && steps < u32::MAX as usize;
        Ok(Self {
            steps,
            step,
            monitor,
            glr,
            lanes_fit,
        })
    }
}

/// A scenario's constants for its lane, if it fits the lanes.
struct LaneScenario {
    plant: IsolatorParams,
    /// `dA`, onset and end of a step fault (0, +inf, +inf when healthy).
    fault: [f64; 3],
    stiffness: bool,
    noise: SensorNoise,
    w_limit: f64,
    substeps: u64,
}

fn lane_scenario(setup: &SweepSetup<'_>, s: &SweepScenario) -> Option<LaneScenario> {
    s.plant.validate().ok()?;
    let (fault, stiffness) = match &s.fault {
        None => ([0.0, f64::INFINITY, f64::INFINITY], true),
        Some(Fault {
            kind,
            profile:
                Profile::Step {
                    delta_a,
                    start,
                    end,
                },
        }) if matches!(kind, FaultKind::Stiffness | FaultKind::Damping) => {
            ([*delta_a, *start, *end], *kind == FaultKind::Stiffness)
        }
        // Piecewise profiles, and the MR damper's voltage faults (which act on no
        // passive plant), go to the scalar path.
        Some(_) => return None,
    };
    let w_limit = DIVERGENCE_FACTOR * bouc_wen_bound(&s.plant, s.fault.as_ref()).ok()?;
    let substeps = plant_substeps(setup.ground, &s.plant, s.fault.as_ref(), setup.dt).ok()?;
    let m = s.plant.m;
    if setup.ground.accel().iter().any(|a| !(m * a).is_finite()) {
        return None;
    }
    Some(LaneScenario {
        plant: s.plant,
        fault,
        stiffness,
        noise: SensorNoise::new(&s.noise).ok()?,
        w_limit,
        substeps,
    })
}

/// Per-thread buffers, kept between groups and calls (their pages stay mapped).
#[derive(Default)]
struct Buffers {
    /// `y_hat'` and `w_h'` per sample, in lanes.
    signals: Vec<[F64x8; 2]>,
    v: Vec<F64x8>,
    /// The measured `x` per sample, in lanes (kept for the GLR only).
    x: Vec<F64x8>,
    /// Each lane's `w_hat`, contiguous for its spline (written per lane in pass 1: a
    /// strided pass per lane over the samples cost more than the spline).
    w_hat: Box<[Vec<f64>; LANES]>,
    /// Each lane's spline slopes `w_hat'`. The per-lane arrays are boxed: a thread-local
    /// this large no longer fits the static TLS block of a library loaded by `dlopen`
    /// (the Python extension fails to import).
    slopes: Box<[Vec<f64>; LANES]>,
    scratch: Vec<f64>,
    events: Box<[Vec<AlarmEvent>; LANES]>,
    metrics: Box<[MetricsAccumulator; LANES]>,
}

thread_local! {
    static BUFFERS: RefCell<Buffers> = RefCell::new(Buffers::default());
}

/// Up to [`LANES`] scenarios: those that fit in lanes through the kernel, the others (and
/// flagged lanes) on the scalar path.
fn run_group(
    setup: &SweepSetup<'_>,
    grid: &Grid,
    group: &[SweepScenario],
    dispatch: Dispatch,
) -> Vec<Result<ScenarioMetrics>> {
    let mut fits: Vec<Option<LaneScenario>> = group
        .iter()
        .map(|s| grid.lanes_fit.then(|| lane_scenario(setup, s)).flatten())
        .collect();
    // The lanes share the sub-step count and the Bouc-Wen exponent of the first fit.
    let first = fits
        .iter()
        .flatten()
        .next()
        .map(|s| (s.substeps, s.plant.n));
    if let Some((substeps, n)) = first {
        for f in &mut fits {
            if f.as_ref()
                .is_some_and(|s| s.substeps != substeps || s.plant.n != n)
            {
                *f = None;
            }
        }
    }
    let mut flagged = [true; LANES];
    let mut out: Vec<Option<Result<ScenarioMetrics>>> = vec![None; group.len()];
    if let Some(lead) = fits.iter().position(Option::is_some) {
        // Empty lanes repeat the lead scenario; their results are dropped.
        let pick = |l: usize| {
            fits.get(l)
                .and_then(Option::as_ref)
                .unwrap_or_else(|| fits[lead].as_ref().expect("lead fits"))
        };
        let lanes = GroupLanes::new(setup, &std::array::from_fn(pick), dispatch);
        if let Some(mut lanes) = lanes {
            BUFFERS.with(|cell| {
                let buffers = &mut *cell.borrow_mut();
                flagged = fused_pass(dispatch, &mut lanes, setup, grid, buffers);
                for (l, fit) in fits.iter().enumerate() {
                    flagged[l] |= fit.is_none();
                }
                let scoring: [Option<&Scoring>; LANES] =
                    std::array::from_fn(|l| group.get(l).map(|s| &s.scoring));
                // The seam that chooses the stage.
                let decided = match &grid.glr {
                    None => decide_lanes(dispatch, setup, grid, &scoring, &flagged, buffers),
                    Some(glr) => decide_glr_lanes(
                        dispatch,
                        glr,
                        setup.dt,
                        &scoring,
                        &flagged,
                        &GlrInputs {
                            x: &buffers.x,
                            v: &buffers.v,
                            w_hat: &buffers.w_hat,
                            signals: &buffers.signals,
                        },
                        &mut GlrOutputs {
                            events: &mut buffers.events,
                            metrics: &mut buffers.metrics,
                        },
                    ),
                };
                for (l, metrics) in decided.into_iter().enumerate() {
                    if let Some(metrics) = metrics {
                        out[l] = Some(Ok(metrics));
                    }
                }
            });
        }
    }
    out.into_iter()
        .enumerate()
        .map(|(l, r)| r.unwrap_or_else(|| score_scalar(setup, &group[l])))
        .collect()
}

/// The eight lanes' constants and their sensors.
struct GroupLanes {
    plant: PassivePlant<F64x8>,
    pipeline: PaperPipeline<F64x8>,
    mass: F64x8,
    fault: [F64x8; 3],
    stiffness: Mask8,
    w_limit: F64x8,
    substeps: u64,
    noise: LaneNoise,
    /// [`LaneNoise::refill`] built for the pass's dispatch level.
    refill: fn(&mut LaneNoise),
}

impl GroupLanes {
    fn new(setup: &SweepSetup<'_>, s: &[&LaneScenario; LANES], dispatch: Dispatch) -> Option<Self> {
        let observer = LyapunovObserver::new(&setup.model, &setup.gains);
        let healthy = BoucWenHealthyModel::new(&setup.model);
        Some(Self {
            plant: PassivePlant::gather(&s.map(|s| s.plant))?,
            pipeline: PaperPipeline::new(&observer, &healthy),
            mass: F64x8(s.map(|s| s.plant.m)),
            fault: std::array::from_fn(|i| F64x8(s.map(|s| s.fault[i]))),
            stiffness: Mask8(s.map(|s| s.stiffness)),
            w_limit: F64x8(s.map(|s| s.w_limit)),
            substeps: s[0].substeps,
            noise: LaneNoise::new(s.map(|s| &s.noise)),
            refill: noise_refill(dispatch),
        })
    }

    /// The seismic force `-m a_g` of every lane at `time`.
    #[inline(always)]
    fn force(&self, ground: &GroundMotion, time: f64) -> F64x8 {
        -self.mass * ground.accel_at(time)
    }

    /// The plant's inputs at `time`: the fault's value there (`before`: its limit from the
    /// left, [`Profile::before`]) split by kind, as `Fault::split_at` splits it. Selects,
    /// not branches, so that the lanes stay in vector registers.
    #[inline(always)]
    fn inputs(&self, force: F64x8, time: f64, before: bool) -> Forcing<F64x8> {
        let [delta, start, end] = self.fault;
        let time = F64x8::splat(time);
        let on = if before {
            time.gt(start) & time.le(end)
        } else {
            time.ge(start) & time.lt(end)
        };
        let zero = F64x8::splat(0.0);
        let da = F64x8::select(on, delta, zero);
        Forcing {
            force,
            stiffness_delta: F64x8::select(self.stiffness, da, zero),
            damping_delta: F64x8::select(self.stiffness, zero, da),
        }
    }
}

/// The sensors' chunk refill at `dispatch`'s level, out of the pass (in it, LLVM kept the
/// generators' state in scalar registers).
fn noise_refill(dispatch: Dispatch) -> fn(&mut LaneNoise) {
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn refill_avx2(noise: &mut LaneNoise) {
        noise.refill::<Avx2Words>();
    }
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn refill_avx512(noise: &mut LaneNoise) {
        noise.refill::<Avx2Words>();
    }
    match dispatch {
        Dispatch::Baseline => |noise| noise.refill::<U64x8>(),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `sweep_with` only passes a level `Dispatch::available` detected.
        Dispatch::Avx2 => |noise| unsafe { refill_avx2(noise) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above (AVX-512F implies AVX2).
        Dispatch::Avx512 => |noise| unsafe { refill_avx512(noise) },
        #[cfg(not(target_arch = "x86_64"))]
        _ => |noise| noise.refill::<U64x8>(),
    }
}

/// Pass 1 at the chosen level; returns the lanes flagged for the scalar path.
fn fused_pass(
    dispatch: Dispatch,
    lanes: &mut GroupLanes,
    setup: &SweepSetup<'_>,
    grid: &Grid,
    buffers: &mut Buffers,
) -> [bool; LANES] {
    match dispatch {
        Dispatch::Baseline => fused_pass_generic(lanes, setup, grid, buffers),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `sweep_with` only passes a level `Dispatch::available` detected.
        Dispatch::Avx2 => unsafe { fused_pass_avx2(lanes, setup, grid, buffers) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Dispatch::Avx512 => unsafe { fused_pass_avx512(lanes, setup, grid, buffers) },
        #[cfg(not(target_arch = "x86_64"))]
        _ => fused_pass_generic(lanes, setup, grid, buffers),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn fused_pass_avx2(
    lanes: &mut GroupLanes,
    setup: &SweepSetup<'_>,
    grid: &Grid,
    buffers: &mut Buffers,
) -> [bool; LANES] {
    fused_pass_generic(lanes, setup, grid, buffers)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn fused_pass_avx512(
    lanes: &mut GroupLanes,
    setup: &SweepSetup<'_>,
    grid: &Grid,
    buffers: &mut Buffers,
) -> [bool; LANES] {
    fused_pass_generic(lanes, setup, grid, buffers)
}

/// Plant -> sensors -> observer and healthy model for every sample, in lanes, keeping
/// the decision stage's inputs. The scalar paths' operations in their order:
/// `simulate`'s loop (its stage times and the fault's left limits included), then
/// `detect`'s no-dropout loop over the measured samples.
#[inline(always)]
fn fused_pass_generic(
    g: &mut GroupLanes,
    setup: &SweepSetup<'_>,
    grid: &Grid,
    buffers: &mut Buffers,
) -> [bool; LANES] {
    let (dt, steps, len) = (setup.dt, grid.steps, grid.steps + 1);
    buffers.signals.clear();
    buffers.v.clear();
    buffers.x.clear();
    let keep_x = grid.glr.is_some();
    if keep_x {
        buffers.x.reserve(len);
    }
    for w in buffers.w_hat.iter_mut() {
        w.clear();
        w.reserve(len);
    }
    buffers.signals.reserve(len);
    buffers.v.reserve(len);
    let mut y = [F64x8::splat(0.0); 3];
    let mut start = g.inputs(g.force(setup.ground, 0.0), 0.0, false);
    let mut state = [F64x8::splat(0.0); 5];
    let mut previous = Measured::<F64x8>::default();
    let mut w_limit = F64x8::splat(DIVERGENCE_FACTOR * grid_w_bound(setup));
    let mut health = LaneHealth::default();
    let exact = g.noise.is_exact();
    let n = g.substeps as f64;
    for k in 0..len {
        let phi = g.plant.restoring_force(&y);
        let measured = if exact {
            Measured {
                x: y[0],
                v: y[1],
                phi,
            }
        } else {
            let at = k % CHUNK;
            if at == 0 {
                (g.refill)(&mut g.noise);
            }
            let [x, v, phi] = g.noise.sample(at, [y[0], y[1], phi]);
            Measured { x, v, phi }
        };
        let w_hat = g.pipeline.w_hat(&measured);
        health.require_finite(&[phi, measured.x, measured.v, measured.phi, w_hat]);
        if k == 0 {
            state = g.pipeline.initial(&measured, w_hat);
            w_limit = w_limit.max(F64x8::splat(DIVERGENCE_FACTOR) * w_hat.abs());
        } else {
            let next = g.pipeline.step(&state, &previous, &measured, grid.step);
            health.require_finite(&next);
            health.require_bounded(next[4], w_limit);
            state = next;
        }
        buffers.signals.push(g.pipeline.signals(&state, &measured));
        for l in 0..LANES {
            buffers.w_hat[l].push(w_hat[l]);
        }
        buffers.v.push(measured.v);
        if keep_x {
            buffers.x.push(measured.x);
        }
        previous = measured;
        if k == steps {
            break;
        }
        for j in 0..g.substeps {
            let at = |fraction: f64| (k as f64 + fraction) * dt;
            let end_time = if j + 1 == g.substeps {
                (k + 1) as f64 * dt
            } else {
                at((j + 1) as f64 / n)
            };
            let mid_time = at((j as f64 + 0.5) / n);
            let end_force = g.force(setup.ground, end_time);
            let inputs = [
                start,
                g.inputs(g.force(setup.ground, mid_time), mid_time, false),
                g.inputs(end_force, end_time, true),
            ];
            y = g.plant.step(&y, &inputs, dt / n);
            health.require_finite(&y);
            health.require_bounded(y[2], g.w_limit);
            start = g.inputs(end_force, end_time, false);
        }
    }
    health.flagged()
}

/// The detector's initial `|w_h|` bound, as its pipeline sets it.
fn grid_w_bound(setup: &SweepSetup<'_>) -> f64 {
    use crate::stages::IsolatorModel;
    crate::model::isolator::BoucWenIsolator::new(&setup.model)
        .w_bound()
        .max(1.0)
}

/// Pass 2 at the chosen level: each unflagged lane's metrics, `None` for the others and
/// for a lane whose residual or smoothed signals overflow (the scalar path then reports
/// it).
fn decide_lanes(
    dispatch: Dispatch,
    setup: &SweepSetup<'_>,
    grid: &Grid,
    scoring: &[Option<&Scoring>; LANES],
    flagged: &[bool; LANES],
    buffers: &mut Buffers,
) -> [Option<ScenarioMetrics>; LANES] {
    match dispatch {
        Dispatch::Baseline => decide_lanes_generic(setup, grid, scoring, flagged, buffers),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `sweep_with` only passes a level `Dispatch::available` detected.
        Dispatch::Avx2 => unsafe { decide_lanes_avx2(setup, grid, scoring, flagged, buffers) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Dispatch::Avx512 => unsafe { decide_lanes_avx512(setup, grid, scoring, flagged, buffers) },
        #[cfg(not(target_arch = "x86_64"))]
        _ => decide_lanes_generic(setup, grid, scoring, flagged, buffers),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn decide_lanes_avx2(
    setup: &SweepSetup<'_>,
    grid: &Grid,
    scoring: &[Option<&Scoring>; LANES],
    flagged: &[bool; LANES],
    buffers: &mut Buffers,
) -> [Option<ScenarioMetrics>; LANES] {
    decide_lanes_generic(setup, grid, scoring, flagged, buffers)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn decide_lanes_avx512(
    setup: &SweepSetup<'_>,
    grid: &Grid,
    scoring: &[Option<&Scoring>; LANES],
    flagged: &[bool; LANES],
    buffers: &mut Buffers,
) -> [Option<ScenarioMetrics>; LANES] {
    decide_lanes_generic(setup, grid, scoring, flagged, buffers)
}

/// Pass 2 for every lane: the spline's slopes per lane, then sample by sample the
/// residual (16) and the decision stage's filters and estimator in lanes
/// (`Smoothing`, [`crate::FaultEstimator`]) and its test, alarm events and metrics per lane, as `detect` makes
/// them.
#[inline(always)]
fn decide_lanes_generic(
    setup: &SweepSetup<'_>,
    grid: &Grid,
    scoring: &[Option<&Scoring>; LANES],
    flagged: &[bool; LANES],
    b: &mut Buffers,
) -> [Option<ScenarioMetrics>; LANES] {
    let len = b.signals.len();
    let mut live = [false; LANES];
    for l in 0..LANES {
        live[l] = !flagged[l] && scoring[l].is_some();
    }
    for l in 0..LANES {
        b.slopes[l].resize(len, 0.0);
    }
    b.scratch.resize(len, 0.0);
    for l in 0..LANES {
        if live[l] {
            grid.monitor.detector().differentiator().slopes(
                &b.w_hat[l],
                &mut b.slopes[l],
                &mut b.scratch,
            );
        }
    }
    let fresh = {
        let mut test = grid.monitor.decision_stage().clone();
        DecisionStage::reset(&mut test);
        test
    };
    let (mut smoothing, mut estimator) = fresh.linear_part_at_rest::<F64x8>();
    let mut tests: [SequentialTest; LANES] = std::array::from_fn(|_| fresh.clone());
    let mut alarms: [AlarmTracker; LANES] = std::array::from_fn(|_| AlarmTracker::default());
    for l in 0..LANES {
        b.events[l].clear();
        b.events[l].reserve(EVENTS_RESERVED);
        if let Some(scoring) = scoring[l] {
            b.metrics[l].start(scoring);
            b.metrics[l].reserve(len);
        }
    }
    let k_residual = F64x8::splat(setup.gains.k_residual);
    for i in 0..len {
        let [y_hat_dot, w_h_dot] = b.signals[i];
        let w_hat_dot = F64x8::from_fn(|l| b.slopes[l][i]);
        let w_hat = F64x8::from_fn(|l| b.w_hat[l][i]);
        let residual = k_residual * (w_hat_dot - w_h_dot); // (16)
        let [e, v, accel] = smoothing.smooth(w_hat_dot, residual, b.v[i], w_hat, y_hat_dot);
        let finite = e.is_finite() & v.is_finite() & accel.is_finite();
        // Every lane takes the sample in; a lane whose signals are not finite leaves the
        // lanes below (the scalar stage would hold).
        let mean_v2 = estimator.take_in(e, v, accel);
        let solution = estimator.solve(mean_v2);
        let weight = estimator.last_weight();
        let time = i as f64 * setup.dt;
        for l in 0..LANES {
            if !live[l] {
                continue;
            }
            // The scalar path reports an overflowing residual; a non-finite smoothed
            // signal would make the stage hold, which only the scalar stage does.
            if !residual[l].is_finite() || !finite.0[l] {
                live[l] = false;
                continue;
            }
            // Indexed, not `array::map`: the closures' copies cost 15 instructions a
            // scenario-step.
            let (theta, stderr) = (&solution.theta, &solution.stderr);
            let sizes = solution.determined.0[l].then_some(EstimatedSizes {
                theta: [theta[0][l], theta[1][l]],
                stderr: [stderr[0][l], stderr[1][l]],
            });
            let d = tests[l].decide_estimated(e[l], v[l], accel[l], sizes, weight[l]);
            let change = alarms[l].update(time, &d);
            if let Some(closed) = change.closed {
                record_event(&mut b.events[l], closed);
            }
            if change.opened {
                if let Some(open) = alarms[l].open() {
                    record_event(&mut b.events[l], *open);
                }
            }
            b.metrics[l].push(time, d.verdict, [d.stiffness, d.damping], d.smoothed);
        }
    }
    std::array::from_fn(|l| {
        if !live[l] {
            return None;
        }
        if let Some(open) = alarms[l].open() {
            record_event(&mut b.events[l], *open);
        }
        Some(b.metrics[l].finish(&b.events[l]))
    })
}
