//! The paper's claims (Section 4) on an earthquake-like input: the residual is small when
//! healthy, large during a stiffness fault dA = -0.2, small again after it, while
//! `|w - w_h|` keeps an offset; and a strong negative damping fault is reported as a
//! divergence, never as NaN arrays.

mod common;

use common::{mean_abs_between, rms_between, synthetic_quake};
use mrfault_core::{
    detect, simulate, Detection, DetectorGains, Error, Fault, FaultKind, GroundMotion,
    IsolatorParams, Simulation,
};

const FAULT_START: f64 = 10.0;
const FAULT_END: f64 = 20.0;
const DELTA_A: f64 = -0.2;
const DURATION: f64 = 40.0;

fn run(gm: &GroundMotion, fault: Option<&Fault>) -> (Simulation, Detection) {
    let p = IsolatorParams::default();
    let sim = simulate(gm, &p, fault, 1e-3, None).unwrap();
    let res = detect(
        &sim.t,
        &sim.x,
        &sim.v,
        &sim.phi,
        &p,
        &DetectorGains::default(),
    )
    .unwrap();
    (sim, res)
}

fn w_error(sim: &Simulation, res: &Detection) -> Vec<f64> {
    sim.w.iter().zip(&res.w_h).map(|(w, w_h)| w - w_h).collect()
}

#[test]
fn residual_detects_a_stiffness_fault_and_returns_after_it() {
    let gm = synthetic_quake(7, DURATION, 0.01, 3.0);
    let fault = Fault::step(FaultKind::Stiffness, DELTA_A, FAULT_START, FAULT_END).unwrap();
    let (healthy_sim, healthy) = run(&gm, None);
    let (faulty_sim, faulty) = run(&gm, Some(&fault));
    let t = &faulty.t;

    let healthy_rms = rms_between(t, &healthy.residual, 0.0, DURATION);
    let before = rms_between(t, &faulty.residual, 0.0, FAULT_START);
    let during = rms_between(t, &faulty.residual, FAULT_START, FAULT_END);
    // One second for the healthy model's velocity error to settle after the step.
    let after = rms_between(t, &faulty.residual, FAULT_END + 1.0, DURATION);
    eprintln!("residual rms: healthy {healthy_rms:.3} before {before:.3} during {during:.3} after {after:.3}");

    // Before the fault the plant is the healthy one, sample for sample; the residual too,
    // but for the spline's coupling, which decays as rho^k (rho^50 ≈ 1e-29).
    let onset = t.iter().position(|&tk| tk >= FAULT_START).unwrap();
    assert_eq!(healthy_sim.w[..onset], faulty_sim.w[..onset]);
    for k in 0..onset - 50 {
        assert!(
            (healthy.residual[k] - faulty.residual[k]).abs() < 1e-9,
            "sample {k}"
        );
    }
    // The healthy floor comes from v - y_h, driven by the observer's lag f - f_hat
    // (measured here: about 1/15 of the fault's residual); "large" means well above it.
    assert!(
        during > 8.0 * healthy_rms,
        "during {during} vs healthy {healthy_rms}"
    );
    // Back to the no-fault level once the fault vanishes.
    assert!(after < 1.5 * before, "after {after} vs before {before}");

    // Size tracks the fault: r ≈ K dA v / D (docs/method.md §5). 10 %: the healthy floor adds in
    // quadrature (< 1 %) and the offset w - w_h perturbs the Bouc-Wen terms by a few %.
    let v_rms = rms_between(t, &faulty_sim.v, FAULT_START, FAULT_END);
    let predicted = 45.0 * DELTA_A.abs() * v_rms / 0.6;
    assert!(
        (during / predicted - 1.0).abs() < 0.1,
        "during {during} vs predicted {predicted}"
    );

    // Hysteresis memory: w - w_h keeps an offset after the fault, unlike the residual.
    let offset_faulty = mean_abs_between(t, &w_error(&faulty_sim, &faulty), 30.0, DURATION);
    let offset_healthy = mean_abs_between(t, &w_error(&healthy_sim, &healthy), 30.0, DURATION);
    eprintln!("|w - w_h| after: faulty {offset_faulty:.3e} healthy {offset_healthy:.3e}");
    assert!(offset_faulty > 5.0 * offset_healthy);
}

#[test]
fn residual_tracks_a_damping_fault() {
    let gm = synthetic_quake(11, DURATION, 0.01, 3.0);
    let fault = Fault::step(FaultKind::Damping, 0.2, FAULT_START, FAULT_END).unwrap();
    let (sim, res) = run(&gm, Some(&fault));
    let t = &res.t;
    let before = rms_between(t, &res.residual, 0.0, FAULT_START);
    let during = rms_between(t, &res.residual, FAULT_START, FAULT_END);
    // r ≈ K dA v' / D with v' the plant's acceleration, here from Phi and f.
    let accel: Vec<f64> = (0..sim.t.len())
        .map(|k| (sim.f[k] - 2e4 * sim.v[k] - sim.phi[k]) / 156e3)
        .collect();
    let predicted = 45.0 * 0.2 * rms_between(t, &accel, FAULT_START, FAULT_END) / 0.6;
    eprintln!("damping fault: before {before:.3} during {during:.3} predicted {predicted:.3}");
    assert!(during > 8.0 * before);
    assert!(
        (during / predicted - 1.0).abs() < 0.2,
        "during {during} vs predicted {predicted}"
    );
}

#[test]
fn negative_damping_fault_diverges_with_its_time() {
    let gm = synthetic_quake(7, DURATION, 0.01, 3.0);
    let fault = Fault::step(FaultKind::Damping, -0.2, FAULT_START, FAULT_END).unwrap();
    match simulate(&gm, &IsolatorParams::default(), Some(&fault), 1e-3, None) {
        Err(Error::Diverged { time, reason }) => {
            eprintln!("diverged at {time} s: {reason}");
            assert!(time > FAULT_START && time < DURATION, "time {time}");
        }
        other => panic!("expected divergence, got {other:?}"),
    }
}
