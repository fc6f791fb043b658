//! The plant's time steps: a step fault switching on the grid keeps RK4's fourth order, and
//! an output step coarser than the record (or than RK4's stability allows) is sub-stepped
//! so that the plant still sees every sample of the record (docs/method.md §1).

mod common;

use common::synthetic_quake;
use mrfault_core::{
    plant_fastest_rate, plant_substeps, simulate, Error, Fault, FaultKind, GroundMotion,
    IsolatorParams, MAX_SUBSTEPS, Z_MAX,
};

/// Halving the step (10 ms to 5 ms) must cut the error at least this much: fourth order
/// gives 16 (measured 15.3 with the damping fault, 14.1 with the stiffness fault), while an
/// end stage that sees the fault *at* a step's end leaks `h/6` of it into the step before
/// the onset, a first-order error that only halves (measured 2.0, the rule before).
const ORDER_RATIO: f64 = 8.0;
/// A coarse step that is a whole number of the record's steps matches the fine run on the
/// common grid up to the rounding of the stage times, an ulp of `t` each: measured 0 at
/// 20 ms and 3e-15 of the peak at 50 ms; 1e-10 leaves a margin for other platforms' libm.
const SAME_GRID_RTOL: f64 = 1e-10;

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

fn peak(a: &[f64]) -> f64 {
    a.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

#[test]
fn a_fault_switching_on_the_grid_keeps_fourth_order() {
    let p = IsolatorParams::default();
    let gm = synthetic_quake(11, 20.0, 0.01, 3.0);
    for kind in [FaultKind::Damping, FaultKind::Stiffness] {
        let size = if kind == FaultKind::Damping {
            0.2
        } else {
            -0.2
        };
        let fault = Fault::step(kind, size, 5.0, 15.0).unwrap();
        let fine = simulate(&gm, &p, Some(&fault), 1.25e-4, None).unwrap();
        let error = |dt: f64| {
            let sim = simulate(&gm, &p, Some(&fault), dt, None).unwrap();
            let every = (dt / 1.25e-4).round() as usize;
            let reference: Vec<f64> = fine.x.iter().step_by(every).copied().collect();
            max_abs_diff(&sim.x, &reference) / peak(&fine.x)
        };
        let (coarse, finer) = (error(1e-2), error(5e-3));
        eprintln!(
            "{kind:?}: x error {coarse:.2e} at 10 ms, {finer:.2e} at 5 ms, ratio {:.1}",
            coarse / finer
        );
        assert!(
            coarse / finer >= ORDER_RATIO,
            "{kind:?}: {}",
            coarse / finer
        );
    }
}

#[test]
fn sub_steps_follow_the_rule() {
    let p = IsolatorParams::default();
    // The paper's isolator: 6.20 1/s exactly (sqrt(6e6 / 156e3)) plus c / m.
    let rate = plant_fastest_rate(&p, None);
    assert!((rate - (6e6_f64 / 156e3).sqrt() - 2e4 / 156e3).abs() < 1e-12);
    let damping = Fault::step(FaultKind::Damping, 0.2, 1.0, 2.0).unwrap();
    let with_fault = plant_fastest_rate(&p, Some(&damping));
    assert!((with_fault - rate - 0.4 * 6e6 * 0.2 / 156e3).abs() < 1e-12);
    // A negative damping fault adds nothing: beyond -0.0083 the plant itself diverges.
    let negative = Fault::step(FaultKind::Damping, -0.2, 1.0, 2.0).unwrap();
    assert_eq!(plant_fastest_rate(&p, Some(&negative)), rate);
    // A 100 Hz record: one step up to its interval, then one sub-step per record sample.
    let gm = synthetic_quake(1, 2.0, 0.01, 1.0);
    for (dt, n) in [
        (1e-4, 1),
        (1e-3, 1),
        (5e-3, 1),
        (0.01, 1),
        (0.02, 2),
        (0.05, 5),
    ] {
        assert_eq!(plant_substeps(&gm, &p, None, dt).unwrap(), n, "dt {dt}");
    }
    // A coarse record: stability binds, rate h <= Z_MAX.
    let coarse = GroundMotion::new(vec![0.0; 10], 0.5, "coarse").unwrap();
    let n = plant_substeps(&coarse, &p, None, 0.5).unwrap();
    assert_eq!(n, (rate * 0.5 / Z_MAX).ceil() as u64);
    assert!(rate * 0.5 / n as f64 <= Z_MAX);
    // A plant beyond MAX_SUBSTEPS for stability is refused, saying what would work: a
    // damping fault of +1e4 (rate 1.5e5 1/s, 308 sub-steps) at 1 ms.
    let absurd = Fault::step(FaultKind::Damping, 1e4, 1.0, 2.0).unwrap();
    let fastest = plant_fastest_rate(&p, Some(&absurd));
    let limit = f64::from(MAX_SUBSTEPS) * Z_MAX / fastest;
    for e in [
        plant_substeps(&gm, &p, Some(&absurd), 1e-3).unwrap_err(),
        simulate(&gm, &p, Some(&absurd), 1e-3, None).unwrap_err(),
    ] {
        match e {
            Error::Parameter { name, bound, .. } => {
                assert_eq!(name, "dt");
                assert!(bound.contains(&format!("at most {limit:e} s")), "{bound}");
            }
            other => panic!("expected a dt ParameterError, got {other:?}"),
        }
    }
    let sim = simulate(&gm, &p, Some(&absurd), 0.9 * limit, None).unwrap();
    assert!(sim.x.iter().all(|x| x.is_finite()));
}

#[test]
fn a_coarse_step_sees_every_sample_of_the_record() {
    let p = IsolatorParams::default();
    let gm = synthetic_quake(3, 30.0, 0.01, 3.0);
    let fault = Fault::step(FaultKind::Stiffness, -0.2, 10.0, 20.0).unwrap();
    let fine = simulate(&gm, &p, Some(&fault), 0.01, None).unwrap();
    for every in [2_usize, 5] {
        let dt = every as f64 * 0.01;
        let sim = simulate(&gm, &p, Some(&fault), dt, None).unwrap();
        for (name, coarse, reference) in [("x", &sim.x, &fine.x), ("phi", &sim.phi, &fine.phi)] {
            let reference: Vec<f64> = reference.iter().step_by(every).copied().collect();
            let error = max_abs_diff(coarse, &reference) / peak(&reference);
            eprintln!("dt {dt}: {name} differs from the 10 ms run by {error:.1e} of its peak");
            assert!(error <= SAME_GRID_RTOL, "dt {dt} {name}: {error}");
        }
    }
    // Beyond RK4's stability region in one step (omega h = 3.1 at 0.5 s, which diverged
    // within 3 s before sub-steps): stable, and as the step 0.5 s / n.
    let t: Vec<f64> = (0..121).map(|k| 3.0 * (0.6 * k as f64).sin()).collect();
    let slow = GroundMotion::new(t, 0.5, "slow").unwrap();
    let sim = simulate(&slow, &p, None, 0.5, None).unwrap();
    let n = plant_substeps(&slow, &p, None, 0.5).unwrap() as usize;
    let fine = simulate(&slow, &p, None, 0.5 / n as f64, None).unwrap();
    let reference: Vec<f64> = fine.x.iter().step_by(n).copied().collect();
    assert!(max_abs_diff(&sim.x, &reference) <= SAME_GRID_RTOL * peak(&reference));
}
