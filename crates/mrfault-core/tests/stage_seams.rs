//! The seams of the detector: a second, deliberately simple differentiator and decision
//! stage, written here, plug into the same `Monitor` and offline `detect_with` as the
//! paper's. One generic check runs over every implementation: the streaming monitor and
//! the offline detector agree once aligned, with and without dropouts.

mod common;

use common::synthetic_quake;
use mrfault_core::{
    detect_with, simulate, BoucWenHealthyModel, CubicSplineDifferentiator, Decision,
    DecisionContext, DecisionInput, DecisionStage, Detection, Detector, DetectorGains,
    Differentiator, DisturbanceObserver, EstimatorSettings, Fault, FaultEstimator, FaultKind,
    GlrSettings, GlrTest, HealthyModel, IsolatorParams, LyapunovObserver, Monitor, Sample,
    SequentialSettings, SequentialTest, Simulation, Verdict,
};

/// Central differences: `(y[i+1] - y[i-1]) / 2h` with a lag of one sample; one-sided at
/// the ends of a record (and at the very start of a stream).
#[derive(Debug, Clone, Copy)]
struct CentralDifference {
    h: f64,
}

impl Differentiator for CentralDifference {
    fn lag(&self) -> usize {
        1
    }
    fn slope_in_window(&self, w: &[f64]) -> f64 {
        (w[2] - w[0]) / (2.0 * self.h)
    }
    fn slope_near_start(&self, y: &[f64], i: usize) -> f64 {
        assert_eq!(i, 0, "only the first sample precedes a lag of one");
        (y[1] - y[0]) / self.h
    }
    fn slopes(&self, y: &[f64], slopes: &mut [f64], _scratch: &mut [f64]) {
        let n = y.len();
        slopes[0] = (y[1] - y[0]) / self.h;
        for i in 1..n - 1 {
            slopes[i] = self.slope_in_window(&y[i - 1..=i + 1]);
        }
        slopes[n - 1] = (y[n - 1] - y[n - 2]) / self.h;
    }
}

/// A decision on the residual alone: its exponentially weighted mean square against a
/// fixed level, no fault size (NaN) and no kind (a fault reads as stiffness).
#[derive(Debug, Clone)]
struct ResidualEnergy {
    forget: f64,
    level: f64,
    mean_square: f64,
}

impl DecisionStage for ResidualEnergy {
    /// The rms residual [1/s] above which the verdict is a fault.
    type Settings = f64;
    fn build(level: &f64, context: &DecisionContext) -> mrfault_core::Result<Self> {
        Ok(Self {
            forget: (-context.dt / 0.5).exp(),
            level: *level,
            mean_square: 0.0,
        })
    }
    fn decide(&mut self, input: &DecisionInput) -> Decision {
        if input.valid {
            let r2 = input.residual * input.residual;
            self.mean_square = self.forget * self.mean_square + (1.0 - self.forget) * r2;
        }
        let verdict = if self.mean_square.sqrt() > self.level {
            Verdict::Stiffness
        } else {
            Verdict::Healthy
        };
        Decision {
            verdict,
            ..Decision::UNDETERMINED
        }
    }
    fn reset(&mut self) {
        self.mean_square = 0.0;
    }
}

fn record() -> Simulation {
    let p = IsolatorParams::default();
    let gm = synthetic_quake(11, 16.0, 0.01, 3.0);
    let fault = Fault::step(FaultKind::Stiffness, -0.2, 6.0, 11.0).unwrap();
    simulate(&gm, &p, Some(&fault), 1e-3, None).unwrap()
}

/// `x` with dropouts: a burst longer than any lag here and two single samples.
fn with_dropouts(x: &[f64]) -> Vec<f64> {
    let mut x = x.to_vec();
    for k in (4000..4060).chain([7000, 9001]) {
        x[k] = f64::NAN;
    }
    x
}

/// Streams the record through `monitor` and compares every decided sample with the
/// offline detection over the same stages: the pipeline's signals bit for bit, the
/// residual to `residual_tolerance` (the streaming differentiator's truncation), the
/// validity flags exactly, and the verdicts exactly when the residuals are bit-identical;
/// otherwise a verdict edge may move by one sample (a statistic that differs in its last
/// bits reaches a latch level a sample earlier or later), so at most one sample per edge
/// of the offline verdicts may differ.
fn streaming_matches_offline<O, H, Df, Dc>(
    monitor: &Monitor<O, H, Df, Dc>,
    sim: &Simulation,
    x: &[f64],
    residual_tolerance: f64,
) where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
{
    let offline: Detection = detect_with(monitor, &sim.t, x, &sim.v, &sim.phi, None).unwrap();
    let mut streaming = monitor.clone();
    let lag = monitor.lag();
    let (mut compared, mut verdicts_apart, mut invalid) = (0, 0, 0);
    let samples = x.iter().zip(&sim.v).zip(&sim.phi);
    for (k, ((&xk, &vk), &phik)) in samples.enumerate() {
        let step = streaming.update(Sample::passive(xk, vk, phik)).unwrap();
        let Some(step) = step else {
            assert!(k < lag, "no output at sample {k}");
            continue;
        };
        let i = step.output.index as usize;
        assert_eq!(i, k - lag);
        let s = &step.output.signals;
        assert_eq!(
            s.f_hat.to_bits(),
            offline.f_hat[i].to_bits(),
            "f_hat at {i}"
        );
        assert_eq!(s.w_h.to_bits(), offline.w_h[i].to_bits(), "w_h at {i}");
        assert_eq!(step.output.valid, offline.valid[i], "validity at {i}");
        if step.output.valid {
            let diff = (step.output.residual - offline.residual[i]).abs();
            assert!(diff <= residual_tolerance, "residual at {i}: {diff:e}");
        } else {
            invalid += 1;
        }
        verdicts_apart += usize::from(step.decision.verdict != offline.verdict[i]);
        compared += 1;
    }
    assert!(compared > sim.t.len() - 2 * lag);
    let has_gaps = x.iter().any(|v| v.is_nan());
    assert_eq!(
        invalid > 0,
        has_gaps,
        "dropouts must flag residuals, and only they"
    );
    let edges = offline.verdict.windows(2).filter(|w| w[0] != w[1]).count();
    let slack = if residual_tolerance > 0.0 { edges } else { 0 };
    assert!(
        verdicts_apart <= slack,
        "verdicts differ at {verdicts_apart} samples (allowed {slack})"
    );
}

fn paper_monitor<Df: Differentiator, Dc: DecisionStage>(
    differentiator: Df,
    settings: &Dc::Settings,
) -> Monitor<LyapunovObserver, BoucWenHealthyModel, Df, Dc> {
    let (p, g) = (IsolatorParams::default(), DetectorGains::default());
    let detector = Detector::with_stages(
        &p,
        &g,
        1e-3,
        LyapunovObserver::new(&p, &g),
        BoucWenHealthyModel::new(&p),
        differentiator,
    )
    .unwrap();
    Monitor::with_stages(detector, settings).unwrap()
}

#[test]
fn every_differentiator_and_decision_agrees_streaming_and_offline() {
    let sim = record();
    let gappy = with_dropouts(&sim.x);
    let spline = CubicSplineDifferentiator::new(1e-3, 20).unwrap();
    let central = CentralDifference { h: 1e-3 };
    let estimator = EstimatorSettings::default();
    // Spline: the fixed-lag truncation, O(rho^20) of the slopes (see streaming_vs_offline).
    let spline_tolerance = 1e-9;
    // Central differences stream exactly what they compute offline: rounding only.
    let central_tolerance = 0.0;
    for x in [&sim.x, &gappy] {
        streaming_matches_offline(
            &paper_monitor::<_, FaultEstimator>(spline, &estimator),
            &sim,
            x,
            spline_tolerance,
        );
        streaming_matches_offline(
            &paper_monitor::<_, FaultEstimator>(central, &estimator),
            &sim,
            x,
            central_tolerance,
        );
        // The default stage (smoothed equation error, sequential test): likewise.
        let sequential = SequentialSettings::default();
        streaming_matches_offline(
            &paper_monitor::<_, SequentialTest>(spline, &sequential),
            &sim,
            x,
            spline_tolerance,
        );
        streaming_matches_offline(
            &paper_monitor::<_, SequentialTest>(central, &sequential),
            &sim,
            x,
            central_tolerance,
        );
        // The GLR on the integrated equation reads no derivative; behind central
        // differences (exact residuals both ways) its verdicts must agree exactly, and
        // behind the spline to the residual's truncation.
        let glr = GlrSettings::default();
        streaming_matches_offline(
            &paper_monitor::<_, GlrTest>(central, &glr),
            &sim,
            x,
            central_tolerance,
        );
        streaming_matches_offline(
            &paper_monitor::<_, GlrTest>(spline, &glr),
            &sim,
            x,
            spline_tolerance,
        );
        streaming_matches_offline(
            &paper_monitor::<_, ResidualEnergy>(spline, &2.0),
            &sim,
            x,
            spline_tolerance,
        );
        streaming_matches_offline(
            &paper_monitor::<_, ResidualEnergy>(central, &2.0),
            &sim,
            x,
            central_tolerance,
        );
    }
}

#[test]
fn a_simple_stage_really_changes_what_is_decided() {
    // The seam carries the stage's own behaviour, not the default's: central differences
    // amplify the residual's sampling noise differently from the spline, and the energy
    // rule names no size.
    let sim = record();
    let spline = detect_with(
        &paper_monitor::<_, FaultEstimator>(
            CubicSplineDifferentiator::new(1e-3, 20).unwrap(),
            &EstimatorSettings::default(),
        ),
        &sim.t,
        &sim.x,
        &sim.v,
        &sim.phi,
        None,
    )
    .unwrap();
    let central = detect_with(
        &paper_monitor::<_, ResidualEnergy>(CentralDifference { h: 1e-3 }, &2.0),
        &sim.t,
        &sim.x,
        &sim.v,
        &sim.phi,
        None,
    )
    .unwrap();
    let differs = spline
        .residual
        .iter()
        .zip(&central.residual)
        .filter(|(a, b)| a != b)
        .count();
    assert!(differs > sim.t.len() / 2, "{differs} residuals differ");
    assert!(central.stiffness.iter().all(|s| s.is_nan()));
    // Both see the fault on [6, 11) s: the energy rule alarms inside it and not before.
    let at = |t: f64| (t / 1e-3).round() as usize;
    assert!(central.alarm[at(9.0)], "the energy rule misses the fault");
    assert!(
        !central.alarm[at(4.0)],
        "the energy rule alarms before the fault"
    );
    assert!(spline.alarm[at(9.0)]);
}

#[test]
fn a_zero_control_input_changes_nothing() {
    let sim = record();
    let monitor = Monitor::new(
        &IsolatorParams::default(),
        &DetectorGains::default(),
        1e-3,
        20,
        &SequentialSettings::default(),
    )
    .unwrap();
    let zeros = vec![0.0; sim.t.len()];
    let without = detect_with(&monitor, &sim.t, &sim.x, &sim.v, &sim.phi, None).unwrap();
    let with = detect_with(&monitor, &sim.t, &sim.x, &sim.v, &sim.phi, Some(&zeros)).unwrap();
    assert_eq!(format!("{without:?}"), format!("{with:?}"));
}
