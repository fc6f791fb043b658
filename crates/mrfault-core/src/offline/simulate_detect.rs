//! One trajectory simulated and detected in a single pass: the plant (1)-(8) hands every
//! sample to the detector's observer and healthy model (9)-(15) as soon as it is on the
//! grid, and the offline stages that need the whole record run after the last one.
//!
//! **What is fused, and what cannot be.** The offline detector's `w_hat'` is the
//! derivative of the not-a-knot cubic spline through *all* samples of `w_hat`: a global
//! tridiagonal solve, whose value at sample `k` depends on every later sample. So the
//! residual (16), and the decisions that read it, cannot be computed per step without
//! changing the result. What can be is everything before the spline: the observer, the
//! healthy model and `w_hat` (eq 2 inverted) take each plant sample while it is still in
//! registers, and the record is never read back from memory for them. The spline, the
//! residual and the decision stage then run over the columns exactly as in
//! [`crate::offline::detect`], through the same code.
//!
//! **Equal to simulate then detect, bit for bit.** The plant steps through the same code
//! as [`crate::offline::simulate`] ([`crate::offline::simulate::PlantRun`]); the detector's step is the one
//! `detect` would read from the simulated time column, `t[n-1] / (n - 1)`, which can differ
//! from `dt` by an ulp; the pipeline advances on the same samples in the same order. When
//! the fused pass cannot reproduce the sequential one (too few samples for the spline,
//! detector settings `detect` refuses, a sample whose `w_hat` overflows and would be a
//! dropout) the function runs the sequential path itself, so that results and errors
//! agree in every case. A plant error comes first, as it would from `simulate`: a detector
//! that diverges earlier is stopped, and its error is reported only once the plant has run
//! to the end.

use crate::decision::monitor::Monitor;
use crate::decision::sequential::SequentialSettings;
use crate::detector::spline::DEFAULT_LAG;
use crate::detector::spline::MIN_SPLINE_SAMPLES;
use crate::error::{Error, Result};
use crate::model::fault::Fault;
use crate::model::ground_motion::GroundMotion;
use crate::model::params::{DetectorGains, IsolatorParams};
use crate::offline::detect::{
    at_sample, finish_offline, run_offline_into, uniform_step, Detection, GridChecked,
};
use crate::offline::simulate::{PlantRun, Simulation};
use crate::sample::Sample;
use crate::stages::{
    DecisionStage, Differentiator, DisturbanceObserver, HealthyModel, IsolatorModel,
};

/// [`crate::offline::simulate`] followed by [`crate::offline::detect`] (default lag and decision settings),
/// fused per step; see [`simulate_detect_with`].
pub fn simulate_detect(
    ground: &GroundMotion,
    params: &IsolatorParams,
    fault: Option<&Fault>,
    dt: f64,
    duration: Option<f64>,
    gains: &DetectorGains,
) -> Result<(Simulation, Detection)> {
    let (mut sim, mut det) = (Simulation::default(), Detection::default());
    simulate_detect_into(
        ground, params, fault, dt, duration, gains, &mut sim, &mut det,
    )?;
    Ok((sim, det))
}

/// [`simulate_detect`] into caller-owned results, typically those of an earlier run
/// reused: their columns are set to the run's length in place, as [`crate::simulate_into`]
/// and [`crate::detect_into`] do (no reallocation while the capacity suffices), then
/// overwritten with the values [`simulate_detect`] returns, bit for bit.
///
/// Errors: as [`simulate_detect`]; after one the contents are unspecified.
#[allow(clippy::too_many_arguments)] // the plant's arguments, the gains and the two outputs
pub fn simulate_detect_into(
    ground: &GroundMotion,
    params: &IsolatorParams,
    fault: Option<&Fault>,
    dt: f64,
    duration: Option<f64>,
    gains: &DetectorGains,
    sim: &mut Simulation,
    det: &mut Detection,
) -> Result<()> {
    simulate_detect_with_into(
        ground,
        params,
        fault,
        dt,
        duration,
        |step| {
            Monitor::new(
                params,
                gains,
                step,
                DEFAULT_LAG,
                &SequentialSettings::default(),
            )
        },
        sim,
        det,
    )
}

/// Simulates the plant as [`crate::offline::simulate`] does and detects on its `x, v, Phi` as
/// [`crate::detect_with`] does with the monitor `monitor_for(step)` builds for the grid's
/// step, in one pass (module docs). The result equals
/// `simulate(ground, params, fault, dt, duration)` followed by
/// `detect_with(&monitor_for(uniform_step(&sim.t)?)?, &sim.t, &sim.x, &sim.v, &sim.phi,
/// None)`, results and errors alike.
///
/// `monitor_for` may be called more than once with the same step (it must be a pure
/// function of it).
pub fn simulate_detect_with<O, H, Df, Dc, F>(
    ground: &GroundMotion,
    params: &IsolatorParams,
    fault: Option<&Fault>,
    dt: f64,
    duration: Option<f64>,
    monitor_for: F,
) -> Result<(Simulation, Detection)>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
    F: Fn(f64) -> Result<Monitor<O, H, Df, Dc>>,
{
    let (mut sim, mut det) = (Simulation::default(), Detection::default());
    simulate_detect_with_into(
        ground,
        params,
        fault,
        dt,
        duration,
        monitor_for,
        &mut sim,
        &mut det,
    )?;
    Ok((sim, det))
}

/// [`simulate_detect_with`] into caller-owned results, resized in place as
/// [`simulate_detect_into`] does.
///
/// Errors: as [`simulate_detect_with`]; after one the contents are unspecified.
#[allow(clippy::too_many_arguments)] // the plant's arguments, the stages and the two outputs
pub fn simulate_detect_with_into<O, H, Df, Dc, F>(
    ground: &GroundMotion,
    params: &IsolatorParams,
    fault: Option<&Fault>,
    dt: f64,
    duration: Option<f64>,
    monitor_for: F,
    sim: &mut Simulation,
    det: &mut Detection,
) -> Result<()>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
    F: Fn(f64) -> Result<Monitor<O, H, Df, Dc>>,
{
    let plant = PlantRun::new(ground, params, fault, dt, duration)?;
    let n = plant.len();
    // The step detect reads from t = [0, dt, ..., (n - 1) dt], (t[n-1] - t[0]) / (n - 1)
    // with t[0] = 0. The grid passes detect's uniformity check by construction.
    let step = ((n - 1) as f64 * plant.dt()) / (n - 1) as f64;
    let monitor = match (n >= MIN_SPLINE_SAMPLES).then(|| monitor_for(step)) {
        Some(Ok(monitor)) => monitor,
        // detect would refuse this run: let the sequential path name why, after the
        // plant's own errors.
        _ => return sequential(&plant, monitor_for, sim, det),
    };
    let mut monitor = monitor;
    monitor.reset();
    plant.prepare(sim)?;
    det.set_len(n);
    let mut out = det.columns_mut();
    let mut state = Fused::Running;
    let mut previous = Sample::default();
    let pipeline = monitor.detector.parts_mut().pipeline;
    plant.run(sim.columns_mut(), |k, sample| {
        out.t[k] = k as f64 * dt;
        if matches!(state, Fused::Sequential) {
            return;
        }
        // A sample detect would treat as a dropout: its repair needs the streaming
        // window, which only the sequential path runs.
        if !(sample.is_finite() && pipeline.isolator().hysteretic_state(sample).is_finite()) {
            state = Fused::Sequential;
            return;
        }
        if !matches!(state, Fused::Running) {
            return;
        }
        match pipeline.advance(k as u64, &previous, *sample) {
            Ok(signals) => out.set_signals(k, &signals),
            Err(e) => state = Fused::Failed(at_sample(e, k as f64 * dt)),
        }
        previous = *sample;
    })?;
    match state {
        Fused::Running => {
            out.valid.fill(true);
            finish_offline(&mut monitor, &sim.x, &sim.v, None, out)
        }
        Fused::Failed(e) => Err(e),
        Fused::Sequential => {
            let monitor = monitor_for(step)?;
            run_offline_into(
                &monitor,
                &sim.t,
                &sim.x,
                &sim.v,
                &sim.phi,
                None,
                GridChecked::No,
                det,
            )
        }
    }
}

/// Where the fused pass stands.
enum Fused {
    /// Every sample so far taken in.
    Running,
    /// The detector diverged; the plant runs on, its errors first.
    Failed(Error),
    /// A sample needs the streaming window's repair: detect on the finished simulation.
    Sequential,
}

/// Simulate, then detect as `detect` does: for the runs the fused pass does not take.
fn sequential<O, H, Df, Dc, F>(
    plant: &PlantRun<'_>,
    monitor_for: F,
    sim: &mut Simulation,
    det: &mut Detection,
) -> Result<()>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
    F: Fn(f64) -> Result<Monitor<O, H, Df, Dc>>,
{
    plant.prepare(sim)?;
    plant.run(sim.columns_mut(), |_, _| {})?;
    let monitor = monitor_for(uniform_step(&sim.t)?)?;
    run_offline_into(
        &monitor,
        &sim.t,
        &sim.x,
        &sim.v,
        &sim.phi,
        None,
        GridChecked::No,
        det,
    )
}
