//! Accelerograph rates: the detector sub-steps its RK4 so that the observer stays inside
//! RK4's stability region at any sampling rate from 50 Hz up, and at 100-200 Hz gives the
//! residual and fault estimates of the 1 kHz detector at the same instants.

mod common;

use common::synthetic_quake;
use mrfault_core::{
    detect, simulate, Detector, DetectorGains, Error, Fault, FaultKind, IsolatorParams,
    MAX_SUBSTEPS, Z_MAX,
};

/// Residual agreement across rates, as a fraction of the residual's rms during the fault:
/// 1/50 of the fault's own signature, far below what moves a decision (measured 0.3 % at
/// 200 Hz and 0.5 % at 100 Hz on a synthetic record).
const RESIDUAL_FRACTION: f64 = 0.02;
/// Median fault-size estimates over the fault agree with the 1 kHz detector's to 0.01,
/// a tenth of the verdict threshold.
const ESTIMATE_AGREEMENT: f64 = 0.01;

#[test]
fn sub_steps_follow_the_rule() {
    let (p, g) = (IsolatorParams::default(), DetectorGains::default());
    // n = ceil(max(k1, k2) dt / Z_MAX): the paper's 1 kHz keeps one step per sample.
    for (dt, n) in [
        (1e-4, 1),
        (1e-3, 1),
        (2e-3, 2),
        (5e-3, 4),
        (0.01, 8),
        (0.02, 16),
    ] {
        let det = Detector::new(&p, &g, dt, 20).unwrap();
        assert_eq!(det.substeps(), n, "dt {dt}");
        assert!(400.0 * dt / f64::from(n) <= Z_MAX);
    }
    // Too coarse for the gains: refused at construction, saying what would work.
    let coarse = 1.01 * f64::from(MAX_SUBSTEPS) * Z_MAX / 400.0;
    match Detector::new(&p, &g, coarse, 20) {
        Err(Error::Parameter { name, bound, .. }) => {
            assert_eq!(name, "dt");
            assert!(bound.contains("sample faster or lower k1, k2"), "{bound}");
            assert!(bound.contains("at most 8e-2 s"), "{bound}");
        }
        other => panic!("expected a dt ParameterError, got {other:?}"),
    }
}

#[test]
fn accelerograph_rates_reproduce_the_1_khz_detector() {
    let (p, g) = (IsolatorParams::default(), DetectorGains::default());
    let gm = synthetic_quake(7, 30.0, 0.01, 3.0);
    let fault = Fault::step(FaultKind::Stiffness, -0.2, 10.0, 20.0).unwrap();
    let sim = simulate(&gm, &p, Some(&fault), 1e-3, None).unwrap();
    let fine = detect(&sim.t, &sim.x, &sim.v, &sim.phi, &p, &g).unwrap();
    let median = |values: Vec<f64>| {
        let mut v = values;
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let during = |t: f64| (13.0..20.0).contains(&t);
    let fine_size = median(
        (0..sim.t.len())
            .filter(|&k| during(sim.t[k]))
            .map(|k| fine.stiffness[k])
            .collect(),
    );
    for every in [5, 10] {
        let pick = |a: &[f64]| a.iter().step_by(every).copied().collect::<Vec<f64>>();
        let (t, x, v, phi) = (pick(&sim.t), pick(&sim.x), pick(&sim.v), pick(&sim.phi));
        let coarse = detect(&t, &x, &v, &phi, &p, &g).unwrap();
        let (mut diff2, mut fault2, mut count, mut in_fault) = (0.0, 0.0, 0, 0);
        for (i, &ti) in t.iter().enumerate() {
            let reference = fine.residual[i * every];
            diff2 += (coarse.residual[i] - reference).powi(2);
            count += 1;
            if (10.0..20.0).contains(&ti) {
                fault2 += reference * reference;
                in_fault += 1;
            }
        }
        let diff = (diff2 / f64::from(count)).sqrt();
        let signature = (fault2 / f64::from(in_fault)).sqrt();
        eprintln!("every {every}: residual rms difference {diff:.4}, fault rms {signature:.3}");
        assert!(
            diff <= RESIDUAL_FRACTION * signature,
            "every {every}: {diff}"
        );
        let size = median(
            (0..t.len())
                .filter(|&i| during(t[i]))
                .map(|i| coarse.stiffness[i])
                .collect(),
        );
        eprintln!("every {every}: median stiffness {size:.4} (1 kHz {fine_size:.4})");
        assert!((size - fine_size).abs() <= ESTIMATE_AGREEMENT);
    }
}
