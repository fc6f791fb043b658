//! The window-limited GLR on the integrated equation (`decision/glr.rs`), on seeded
//! synthetic earthquakes with realistic sensor noise: no alarm on a healthy building, a
//! fault raised within a tenth of a second or so and named, sizes that contain the truth,
//! the learned baseline absorbing a constant model error.

mod common;

use common::synthetic_quake;
use mrfault_core::{
    detect_with, simulate, Baseline, BoucWenHealthyModel, CubicSplineDifferentiator, Detection,
    Detector, DetectorGains, Fault, FaultKind, GlrSettings, GlrTest, IsolatorParams,
    LyapunovObserver, Monitor, SensorNoise, SensorNoiseSettings, Simulation, Verdict,
};

/// Sensor noise of issue 21's protocol: 0.1 mm, 1 mm/s, 1 kN.
const NOISE: (f64, f64, f64) = (1e-4, 1e-3, 1e3);
/// Onset of the faults [s] on the 20 s synthetic records.
const ONSET: f64 = 8.0;
/// The median |dA| = 0.05 change must be raised within this [s] of its onset at 1 kHz:
/// the target is 0.10 s to the returned alarm; the stage's own part, without the
/// monitor's lag, must leave room for the 20 ms lag.
const PROMPT: f64 = 0.08;
/// Every run must be raised within this [s]: the 0.5 s, less the 20 ms lag.
const WITHIN: f64 = 0.48;
/// The median kind must be named within this [s] (the 0.2 s target, less the lag).
const NAMED_WITHIN: f64 = 0.18;
/// An event's size must be this close to the truth: issue 21's median size error target.
const SIZE_TOLERANCE: f64 = 0.003;

type GlrMonitor =
    Monitor<LyapunovObserver, BoucWenHealthyModel, CubicSplineDifferentiator, GlrTest>;

fn monitor(dt: f64, baseline: Baseline) -> GlrMonitor {
    let (p, g) = (IsolatorParams::default(), DetectorGains::default());
    Monitor::with_stages(
        Detector::new(&p, &g, dt, 20).unwrap(),
        &GlrSettings {
            baseline,
            ..GlrSettings::default()
        },
    )
    .unwrap()
}

fn noisy(sim: &Simulation, seed: u64, every: usize) -> mrfault_core::Measurement {
    let settings = SensorNoiseSettings::white(NOISE.0, NOISE.1, NOISE.2, seed);
    SensorNoise::new(&settings)
        .unwrap()
        .measure(sim, every)
        .unwrap()
}

fn run(
    fault: Option<&Fault>,
    quake: u64,
    seed: u64,
    every: usize,
    p: &IsolatorParams,
) -> Detection {
    let gm = synthetic_quake(quake, 20.0, 0.01, 3.0);
    let sim = simulate(&gm, p, fault, 1e-3, None).unwrap();
    let m = noisy(&sim, seed, every);
    detect_with(
        &monitor(1e-3 * every as f64, Baseline::Model),
        &m.t,
        &m.x,
        &m.v,
        &m.phi,
        None,
    )
    .unwrap()
}

/// The first sample at or after `from` whose verdict satisfies `pred`, as a time.
fn first(det: &Detection, from: f64, pred: impl Fn(Verdict) -> bool) -> Option<f64> {
    det.t
        .iter()
        .zip(&det.verdict)
        .find(|(&t, &v)| t >= from && pred(v))
        .map(|(&t, _)| t)
}

#[test]
fn healthy_noisy_runs_raise_nothing() {
    let p = IsolatorParams::default();
    for (quake, seed) in [(1, 11), (2, 12), (3, 13)] {
        for every in [1, 5] {
            let det = run(None, quake, seed, every, &p);
            assert!(
                det.events.is_empty(),
                "quake {quake} every {every}: {:?}",
                det.events
            );
            assert!(det.verdict.contains(&Verdict::Healthy));
        }
    }
}

#[test]
fn a_small_change_is_raised_at_once_and_named_later() {
    let p = IsolatorParams::default();
    let (mut raised_after, mut named_after) = (Vec::new(), Vec::new());
    for (kind, size) in [(FaultKind::Stiffness, -0.05), (FaultKind::Damping, 0.05)] {
        for quake in [1, 2, 3] {
            let fault = Fault::step(kind, size, ONSET, ONSET + 8.0).unwrap();
            let det = run(Some(&fault), quake, 7, 1, &p);
            let named = if kind == FaultKind::Stiffness {
                Verdict::Stiffness
            } else {
                Verdict::Damping
            };
            assert!(
                first(&det, 0.0, Verdict::is_fault).unwrap() >= ONSET,
                "early alarm"
            );
            let raised = first(&det, ONSET, Verdict::is_fault).expect("raised") - ONSET;
            let right = first(&det, ONSET, |v| v == named).expect("named") - ONSET;
            eprintln!("{kind:?} quake {quake}: raised {raised:.3} s, named {right:.3} s");
            assert!(
                raised <= WITHIN,
                "{kind:?} quake {quake}: raised after {raised}"
            );
            raised_after.push(raised);
            named_after.push(right);
            // The first name is the right one.
            let first_named = det
                .verdict
                .iter()
                .zip(&det.t)
                .find(|(v, &t)| t >= ONSET && matches!(v, Verdict::Stiffness | Verdict::Damping))
                .map(|(v, _)| *v);
            assert_eq!(first_named, Some(named));
            // The event's size: within the median size error target, and its
            // interval around it.
            let event = det.events.iter().find(|e| e.kind == named).unwrap();
            assert!(
                (event.delta_a - size).abs() <= SIZE_TOLERANCE,
                "{kind:?} quake {quake}: {} [{}, {}]",
                event.delta_a,
                event.ci.0,
                event.ci.1
            );
            assert!(event.ci.0 < event.delta_a && event.delta_a < event.ci.1);
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        0.5 * (v[v.len() / 2 - 1] + v[v.len() / 2])
    };
    let (raised, named) = (median(&mut raised_after), median(&mut named_after));
    eprintln!("median raised {raised:.3} s, named {named:.3} s");
    assert!(raised <= PROMPT, "median raised after {raised}");
    assert!(named <= NAMED_WITHIN, "median named after {named}");
}

/// A model whose `kappa` is 3 % off the device's: the model's baseline sees a stiffness
/// change from the start; the learned one absorbs it, says when, and then stays quiet.
#[test]
fn a_learned_baseline_absorbs_a_constant_model_error() {
    let device = IsolatorParams::default();
    let model = IsolatorParams {
        kappa: device.kappa * 1.03,
        ..device
    };
    let gm = synthetic_quake(4, 20.0, 0.01, 3.0);
    let sim = simulate(&gm, &device, None, 1e-3, None).unwrap();
    let m = noisy(&sim, 21, 1);
    let g = DetectorGains::default();
    let build = |baseline| {
        Monitor::<_, _, _, GlrTest>::with_stages(
            Detector::new(&model, &g, 1e-3, 20).unwrap(),
            &GlrSettings {
                baseline,
                ..GlrSettings::default()
            },
        )
        .unwrap()
    };
    let absolute = detect_with(&build(Baseline::Model), &m.t, &m.x, &m.v, &m.phi, None).unwrap();
    assert!(
        !absolute.events.is_empty(),
        "a 3 % kappa error must show against the model"
    );
    let mut relative = build(Baseline::Learned);
    let det = detect_with(&relative, &m.t, &m.x, &m.v, &m.phi, None).unwrap();
    // Streaming tells when it learned.
    for k in 0..m.t.len() {
        relative
            .update(mrfault_core::Sample::passive(m.x[k], m.v[k], m.phi[k]))
            .unwrap();
    }
    let (baseline, at) = relative.decision_stage().baseline().expect("learned");
    eprintln!("learned {baseline:?} at {at:.2} s");
    assert!(at < 10.0);
    assert!(det.events.is_empty(), "relative: {:?}", det.events);
}

/// A GLR monitor's checkpoint, taken mid-fault, continues bit-identically; a corrupted
/// one is refused; a sequential monitor's checkpoint is not a GLR one.
#[test]
fn a_glr_checkpoint_continues_bit_identically() {
    let p = IsolatorParams::default();
    let gm = synthetic_quake(5, 20.0, 0.01, 3.0);
    let fault = Fault::step(FaultKind::Stiffness, -0.1, ONSET, ONSET + 6.0).unwrap();
    let sim = simulate(&gm, &p, Some(&fault), 1e-3, None).unwrap();
    let m = noisy(&sim, 31, 1);
    let samples = |range: std::ops::Range<usize>| {
        range.map(|k| mrfault_core::Sample::passive(m.x[k], m.v[k], m.phi[k]))
    };
    let mut whole = monitor(1e-3, Baseline::Model);
    let expected: Vec<_> = samples(0..m.t.len())
        .filter_map(|s| whole.update(s).unwrap())
        .collect();
    let cut = ((ONSET + 0.05) / 1e-3) as usize;
    let mut first = monitor(1e-3, Baseline::Model);
    let mut got: Vec<_> = samples(0..cut)
        .filter_map(|s| first.update(s).unwrap())
        .collect();
    let bytes = first.to_bytes();
    let mut restored = GlrMonitor::from_glr_bytes(&bytes).unwrap();
    got.extend(samples(cut..m.t.len()).filter_map(|s| restored.update(s).unwrap()));
    // Bit for bit (NaN sizes included): compared as their debug prints.
    assert_eq!(format!("{got:?}"), format!("{expected:?}"));
    let mut corrupted = bytes.clone();
    corrupted[40] ^= 1;
    assert!(GlrMonitor::from_glr_bytes(&corrupted).is_err());
    let sequential = Monitor::new(
        &p,
        &DetectorGains::default(),
        1e-3,
        20,
        &mrfault_core::SequentialSettings::default(),
    )
    .unwrap();
    assert!(!GlrMonitor::is_glr_checkpoint(&sequential.to_bytes()));
    assert!(GlrMonitor::from_glr_bytes(&sequential.to_bytes()).is_err());
}
