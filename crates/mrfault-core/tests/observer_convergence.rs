//! Theorem 1: for a constant seismic force the observer's `f_hat` converges to it
//! exponentially. The error dynamics are linear, `e_f' = -k2 e_f - e_v`,
//! `e_v' = e_f / m - k1 e_v`; with `1/m` tiny the rates are `k2` and `k1`, so with
//! `k1 >> k2` the force error decays at rate `k2`.

mod common;

use mrfault_core::{detect, simulate, DetectorGains, GroundMotion, IsolatorParams};

/// 1 %: RK4's per-step amplification error at k2 dt = 0.2 is (0.2)^5 / 120 ≈ 3e-6 of the
/// decay per step, i.e. 1e-5 relative on the rate, and the linearly interpolated
/// measurements perturb the error dynamics by O(h^2) of the plant's accelerations.
const RATE_TOLERANCE: f64 = 0.01;

#[test]
fn force_estimate_converges_at_rate_k2() {
    let p = IsolatorParams::default();
    let gains = DetectorGains {
        k1: 2000.0,
        k2: 200.0,
        k_residual: 45.0,
    };
    let force = 1e5; // [N] constant from t = 0
    let dt = 1e-3;
    let gm = GroundMotion::new(vec![-force / p.m; 2001], dt, "step").unwrap();
    let sim = simulate(&gm, &p, None, dt, None).unwrap();
    let res = detect(&sim.t, &sim.x, &sim.v, &sim.phi, &p, &gains).unwrap();

    let error = |k: usize| (sim.f[k] - res.f_hat[k]).abs();
    // Fit the slope of log|e_f| between 2 ms (the fast k1 mode down to e^-4 of a start that
    // was 1e-4 of e_f's anyway) and 25 ms (e_f ≈ e^-5 F ≈ 700 N, still 100x above the floor
    // left by sampled measurements, see below).
    let (a, b) = (2, 25);
    let rate = (error(a).ln() - error(b).ln()) / ((b - a) as f64 * dt);
    eprintln!("measured rate {rate:.3} 1/s vs k2 = {}", gains.k2);
    assert!((rate / gains.k2 - 1.0).abs() < RATE_TOLERANCE);
    // It converges to a floor set by the sampling: between samples the observer sees the
    // chord of v, so f_hat tracks m (dv/dt of the chord) + c v + Phi, an O(h f') error
    // (about 1e-4 F here). 1e-3 F bounds it with margin; the initial error was F.
    assert!((100..2000).all(|k| error(k) < 1e-3 * force));
}
