//! Beyond the paper: the residual turned into fault sizes and a verdict recovers the
//! injected fault's kind and size on earthquake-like inputs.

mod common;

use common::synthetic_quake;
use mrfault_core::Verdict;
use mrfault_core::{
    detect, estimate_faults, simulate, DetectorGains, EstimatorSettings, Fault, FaultEstimate,
    FaultKind, IsolatorParams,
};

const SEEDS: [u64; 3] = [3, 7, 11];

fn estimates(kind: FaultKind, delta_a: f64, seed: u64) -> Vec<FaultEstimate> {
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let fault = Fault::step(kind, delta_a, 10.0, 20.0).unwrap();
    let sim = simulate(
        &synthetic_quake(seed, 40.0, 0.01, 3.0),
        &p,
        Some(&fault),
        1e-3,
        None,
    )
    .unwrap();
    let res = detect(&sim.t, &sim.x, &sim.v, &sim.phi, &p, &g).unwrap();
    let settings = EstimatorSettings::default();
    estimate_faults(
        &settings,
        g.k_residual,
        p.d,
        1e-3,
        &res.residual,
        &sim.v,
        &res.y_hat_dot,
    )
    .unwrap()
}

/// Fraction of the samples in `[from, to)` s (1 ms apart) whose verdict is `expected`.
fn share(est: &[FaultEstimate], from: f64, to: f64, expected: Verdict) -> f64 {
    let range = (from * 1e3) as usize..(to * 1e3) as usize;
    range
        .clone()
        .filter(|&k| est[k].verdict == expected)
        .count() as f64
        / range.len() as f64
}

#[test]
fn kind_and_size_of_the_papers_faults_are_recovered() {
    // Sizes: the median over the last 8 s of the fault within 0.03 of the truth (the
    // healthy floor of the estimate on these inputs is about 0.03; single samples stray
    // further as the shaking decays).
    const SIZE_TOLERANCE: f64 = 0.03;
    for seed in SEEDS {
        for (kind, delta_a, expected) in [
            (FaultKind::Stiffness, -0.2, Verdict::Stiffness),
            (FaultKind::Damping, 0.2, Verdict::Damping),
        ] {
            let est = estimates(kind, delta_a, seed);
            let late = &est[12_000..20_000];
            let mut sizes: Vec<f64> = late
                .iter()
                .map(|e| {
                    if kind == FaultKind::Stiffness {
                        e.stiffness
                    } else {
                        e.damping
                    }
                })
                .collect();
            sizes.sort_by(f64::total_cmp);
            let median = sizes[sizes.len() / 2];
            eprintln!("seed {seed} {kind:?}: median estimate {median:+.3}");
            assert!(
                (median - delta_a).abs() < SIZE_TOLERANCE,
                "seed {seed} {kind:?}: {median}"
            );
            // Verdicts: right during the fault from 2 s in; healthy before it (once the
            // shaking has built up) and from 2 s after it; no false alarm ever.
            let during = share(&est, 12.0, 20.0, expected);
            let healthy = share(&est, 2.0, 10.0, Verdict::Healthy).min(share(
                &est,
                22.0,
                40.0,
                Verdict::Healthy,
            ));
            let false_alarms = [Verdict::Stiffness, Verdict::Damping]
                .iter()
                .map(|&v| share(&est, 0.0, 10.0, v) + share(&est, 22.0, 40.0, v))
                .sum::<f64>();
            eprintln!("seed {seed} {kind:?}: right verdict during {during:.3}, healthy outside {healthy:.3}, false alarms {false_alarms:.4}");
            assert!(during > 0.95, "seed {seed} {kind:?}: {during}");
            assert!(healthy > 0.99, "seed {seed} {kind:?}: {healthy}");
            assert_eq!(false_alarms, 0.0, "seed {seed} {kind:?}");
        }
    }
}

#[test]
fn no_motion_no_verdict() {
    let settings = EstimatorSettings::default();
    let est = estimate_faults(
        &settings,
        45.0,
        0.6,
        1e-3,
        &[0.0; 500],
        &[0.0; 500],
        &[0.0; 500],
    )
    .unwrap();
    assert!(est
        .iter()
        .all(|e| e.verdict == Verdict::Undetermined && e.stiffness.is_nan()));
    let bad = EstimatorSettings {
        memory: 0.0,
        ..settings
    };
    assert!(estimate_faults(&bad, 45.0, 0.6, 1e-3, &[], &[], &[])
        .unwrap_err()
        .to_string()
        .contains("`memory`"));
    let e = estimate_faults(
        &settings,
        45.0,
        0.6,
        1e-3,
        &[0.0, f64::NAN],
        &[0.0; 2],
        &[0.0; 2],
    )
    .unwrap_err();
    assert!(e.to_string().contains("index 1"), "{e}");
}

#[test]
fn streaming_estimates_match_offline_ones() {
    use mrfault_core::{Detector, FaultEstimator};
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let fault = Fault::step(FaultKind::Damping, 0.2, 5.0, 10.0).unwrap();
    let sim = simulate(
        &synthetic_quake(7, 15.0, 0.01, 3.0),
        &p,
        Some(&fault),
        1e-3,
        None,
    )
    .unwrap();
    let res = detect(&sim.t, &sim.x, &sim.v, &sim.phi, &p, &g).unwrap();
    let settings = EstimatorSettings::default();
    let offline = estimate_faults(
        &settings,
        g.k_residual,
        p.d,
        1e-3,
        &res.residual,
        &sim.v,
        &res.y_hat_dot,
    )
    .unwrap();
    let mut det = Detector::new(&p, &g, 1e-3, 20).unwrap();
    let mut est = FaultEstimator::new(&settings, g.k_residual, p.d, 1e-3).unwrap();
    for k in 0..sim.t.len() {
        if let Some(r) = det.step(sim.x[k], sim.v[k], sim.phi[k]).unwrap() {
            let e = est
                .update(r, det.last_input().v, det.last_signals().y_hat_dot)
                .unwrap();
            let i = k - 20;
            assert_eq!(det.last_input().v, sim.v[i]);
            // The residuals agree to ~1e-11 (tests/streaming_vs_offline.rs); so do these.
            if !e.stiffness.is_nan() {
                assert!(
                    (e.stiffness - offline[i].stiffness).abs() < 1e-8,
                    "sample {i}"
                );
                assert!((e.damping - offline[i].damping).abs() < 1e-8, "sample {i}");
            }
            assert_eq!(e.verdict, offline[i].verdict, "sample {i}");
        }
    }
}
