//! `simulate_detect` against its definition: `simulate` followed by `detect`, compared
//! column by column for exact equality (the fused pass must not change one bit), and the
//! same errors for the same bad arguments.

mod common;

use common::synthetic_quake;
use mrfault_core::{
    detect, simulate, simulate_detect, DetectorGains, Error, Fault, FaultKind, GroundMotion,
    IsolatorParams,
};

/// A 12 s synthetic record at 100 Hz (seeded), peak 3 m/s^2: strong enough to yield the
/// isolator and to make either fault visible.
fn quake() -> GroundMotion {
    synthetic_quake(11, 12.0, 0.01, 3.0)
}

/// Runs both ways and asserts equality of every column of both results.
fn assert_fused_equals_sequential(fault: Option<&Fault>, dt: f64) {
    let (gm, params, gains) = (quake(), IsolatorParams::default(), DetectorGains::default());
    let sim = simulate(&gm, &params, fault, dt, None).unwrap();
    let det = detect(&sim.t, &sim.x, &sim.v, &sim.phi, &params, &gains).unwrap();
    let (fused_sim, fused_det) = simulate_detect(&gm, &params, fault, dt, None, &gains).unwrap();
    // PartialEq on f64 columns: NaN (undetermined sizes) would never compare equal, so
    // the float columns are compared as bit patterns.
    let bits = |c: &[f64]| c.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(fused_sim, sim);
    for (name, a, b) in [
        ("t", &fused_det.t, &det.t),
        ("f_hat", &fused_det.f_hat, &det.f_hat),
        ("y_hat", &fused_det.y_hat, &det.y_hat),
        ("y_hat_dot", &fused_det.y_hat_dot, &det.y_hat_dot),
        ("x_h", &fused_det.x_h, &det.x_h),
        ("y_h", &fused_det.y_h, &det.y_h),
        ("w_h", &fused_det.w_h, &det.w_h),
        ("w_hat", &fused_det.w_hat, &det.w_hat),
        ("w_hat_dot", &fused_det.w_hat_dot, &det.w_hat_dot),
        ("w_h_dot", &fused_det.w_h_dot, &det.w_h_dot),
        ("residual", &fused_det.residual, &det.residual),
        (
            "smoothed_residual",
            &fused_det.smoothed_residual,
            &det.smoothed_residual,
        ),
        ("stiffness", &fused_det.stiffness, &det.stiffness),
        ("damping", &fused_det.damping, &det.damping),
    ] {
        assert_eq!(bits(a), bits(b), "column {name} differs");
    }
    assert_eq!(fused_det.valid, det.valid);
    assert_eq!(fused_det.verdict, det.verdict);
    assert_eq!(fused_det.alarm, det.alarm);
    assert_eq!(fused_det.events, det.events);
    assert_eq!(fused_det.dropped, det.dropped);
}

#[test]
fn healthy_run_equals_simulate_then_detect() {
    assert_fused_equals_sequential(None, 1e-3);
}

#[test]
fn stiffness_fault_equals_simulate_then_detect() {
    let fault = Fault::step(FaultKind::Stiffness, -0.2, 4.0, 9.0).unwrap();
    assert_fused_equals_sequential(Some(&fault), 1e-3);
}

#[test]
fn damping_fault_equals_simulate_then_detect() {
    let fault = Fault::step(FaultKind::Damping, 0.2, 4.0, 9.0).unwrap();
    assert_fused_equals_sequential(Some(&fault), 1e-3);
}

#[test]
fn coarse_step_with_substeps_equals_simulate_then_detect() {
    // 5 ms: the detector's pipeline takes sub-steps (k = 400 at 200 Hz), and the step read
    // from the time column is not exactly dt.
    let fault = Fault::step(FaultKind::Stiffness, -0.3, 3.0, 8.0).unwrap();
    assert_fused_equals_sequential(Some(&fault), 5e-3);
}

/// The error both ways, as a string (Error is not PartialEq).
fn errors(
    params: &IsolatorParams,
    gains: &DetectorGains,
    dt: f64,
    duration: Option<f64>,
) -> (String, String) {
    let gm = quake();
    let sequential = simulate(&gm, params, None, dt, duration)
        .and_then(|sim| detect(&sim.t, &sim.x, &sim.v, &sim.phi, params, gains));
    let fused = simulate_detect(&gm, params, None, dt, duration, gains);
    (
        format!("{:?}", sequential.unwrap_err()),
        format!("{:?}", fused.unwrap_err()),
    )
}

#[test]
fn bad_arguments_give_the_same_errors() {
    let (p, g) = (IsolatorParams::default(), DetectorGains::default());
    let bad_params = IsolatorParams { m: -1.0, ..p };
    let bad_gains = DetectorGains { k1: -1.0, ..g };
    for (case, params, gains, dt, duration) in [
        ("bad dt", p, g, 0.0, None),
        ("bad duration", p, g, 1e-3, Some(-1.0)),
        ("bad params", bad_params, g, 1e-3, None),
        ("bad gains", p, bad_gains, 1e-3, None),
        ("one sample", p, g, 1e-3, Some(0.0)),
        (
            "three samples, too few for the spline",
            p,
            g,
            1e-3,
            Some(2e-3),
        ),
    ] {
        let (sequential, fused) = errors(&params, &gains, dt, duration);
        assert_eq!(fused, sequential, "{case}");
    }
}

#[test]
fn a_diverging_plant_is_reported_before_the_detector() {
    // A damping fault that removes more damping than the plant has (below -0.0083 with the
    // paper's values) makes the plant itself unstable: simulate's Diverged comes first.
    let (gm, p, g) = (quake(), IsolatorParams::default(), DetectorGains::default());
    let fault = Fault::step(FaultKind::Damping, -0.5, 1.0, 12.0).unwrap();
    let sequential = simulate(&gm, &p, Some(&fault), 1e-3, None).unwrap_err();
    let fused = simulate_detect(&gm, &p, Some(&fault), 1e-3, None, &g).unwrap_err();
    assert!(matches!(sequential, Error::Diverged { .. }));
    assert_eq!(format!("{fused:?}"), format!("{sequential:?}"));
}
