//! Real sensors are noisy. Differentiating an interpolating spline amplifies white noise
//! on `w_hat` by about `1/dt`, so at realistic noise levels the paper's raw residual is
//! buried (docs/method.md §7). The fault estimator projects the residual on the fault's own
//! regressors `K v / D`, `K v' / D` over its memory: white noise is uncorrelated with them
//! and averages out over the ~1000 samples of a 1 s memory, so the fault is still found.

mod common;

use common::{rms_between, synthetic_quake};
use mrfault_core::Verdict;
use mrfault_core::{
    detect, estimate_faults, simulate, DetectorGains, EstimatorSettings, Fault, FaultKind,
    IsolatorParams,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Sensor noise (standard deviations): a good LVDT (0.1 mm), a velocity transducer
/// (1 mm/s) and a load cell at 0.1 % of a 1 MN range (1 kN).
const NOISE_X: f64 = 1e-4;
const NOISE_V: f64 = 1e-3;
const NOISE_PHI: f64 = 1e3;

#[test]
fn noise_buries_the_residual_but_not_the_estimate() {
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let fault = Fault::step(FaultKind::Stiffness, -0.2, 10.0, 20.0).unwrap();
    let sim = simulate(
        &synthetic_quake(7, 40.0, 0.01, 3.0),
        &p,
        Some(&fault),
        1e-3,
        None,
    )
    .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2010);
    let mut gauss = |sigma: f64| {
        // Box-Muller.
        let (u, v): (f64, f64) = (
            rng.random_range(f64::MIN_POSITIVE..1.0),
            rng.random_range(0.0..1.0),
        );
        sigma * (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    };
    let x: Vec<f64> = sim.x.iter().map(|a| a + gauss(NOISE_X)).collect();
    let v: Vec<f64> = sim.v.iter().map(|a| a + gauss(NOISE_V)).collect();
    let phi: Vec<f64> = sim.phi.iter().map(|a| a + gauss(NOISE_PHI)).collect();
    let res = detect(&sim.t, &x, &v, &phi, &p, &g).unwrap();

    let before = rms_between(&sim.t, &res.residual, 0.0, 10.0);
    let during = rms_between(&sim.t, &res.residual, 10.0, 20.0);
    eprintln!("noisy residual rms: before {before:.2}, during {during:.2}");
    // Without noise this ratio is about 17 (tests/paper_claims.rs); with it, barely above 1.
    assert!(during < 1.2 * before);

    let est = estimate_faults(
        &EstimatorSettings::default(),
        g.k_residual,
        p.d,
        1e-3,
        &res.residual,
        &v,
        &res.y_hat_dot,
    )
    .unwrap();
    let at = |time: f64| est[(time * 1e3) as usize];
    eprintln!(
        "estimates: 8 s {:?}, 15 s {:?}, 30 s {:?}",
        at(8.0),
        at(15.0),
        at(30.0)
    );
    // The same 0.04 as without noise (tests/fault_estimation.rs): noise adds little.
    for time in [15.0, 19.9] {
        assert!((at(time).stiffness + 0.2).abs() < 0.04 && at(time).verdict == Verdict::Stiffness);
    }
    for time in [8.0, 30.0] {
        assert!(at(time).stiffness.abs() < 0.04 && at(time).verdict == Verdict::Healthy);
    }
}
