//! Parallel batches give exactly the single-scenario results, in order.

mod common;

use common::synthetic_quake;
use mrfault_core::{
    detect, detect_many, simulate, simulate_many, DetectionCase, DetectorGains, Error, Fault,
    FaultKind, IsolatorParams, SimulationCase,
};

#[test]
fn batches_match_single_runs_in_order_and_keep_errors_in_place() {
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let records: Vec<_> = (0..6)
        .map(|seed| synthetic_quake(seed, 15.0, 0.01, 2.0 + seed as f64 * 0.3))
        .collect();
    let faults: Vec<_> = (0..6)
        .map(|i| Fault::step(FaultKind::Stiffness, -0.05 * i as f64 - 0.01, 5.0, 10.0).unwrap())
        .collect();
    let diverging = Fault::step(FaultKind::Damping, -0.2, 2.0, 14.0).unwrap();
    let mut cases: Vec<SimulationCase> = records
        .iter()
        .zip(&faults)
        .map(|(ground, fault)| SimulationCase {
            ground,
            params: &p,
            fault: Some(fault),
            dt: 1e-3,
            duration: None,
        })
        .collect();
    cases.insert(
        3,
        SimulationCase {
            fault: Some(&diverging),
            ..cases[0]
        },
    );

    let batch = simulate_many(&cases);
    assert_eq!(batch.len(), cases.len());
    for (case, result) in cases.iter().zip(&batch) {
        let single = simulate(case.ground, case.params, case.fault, case.dt, case.duration);
        assert_eq!(&single, result);
    }
    assert!(matches!(batch[3], Err(Error::Diverged { .. })));

    let sims: Vec<_> = batch.into_iter().filter_map(Result::ok).collect();
    let detection_cases: Vec<DetectionCase> = sims
        .iter()
        .map(|s| DetectionCase {
            t: &s.t,
            x: &s.x,
            v: &s.v,
            phi: &s.phi,
            params: &p,
            gains: &g,
        })
        .collect();
    for (case, result) in detection_cases.iter().zip(detect_many(&detection_cases)) {
        // Compared through Debug: undetermined estimates are NaN, which `==` never matches.
        let single = detect(case.t, case.x, case.v, case.phi, case.params, case.gains);
        assert_eq!(format!("{single:?}"), format!("{result:?}"));
    }
}
