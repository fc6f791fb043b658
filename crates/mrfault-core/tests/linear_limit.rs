//! At small amplitude `w ≈ A x / D`, so the isolator is a linear spring of stiffness
//! `kappa (alpha0 + (1 - alpha0) A)` and the plant a linear SDOF oscillator whose
//! steady-state response to `F sin(omega t)` is known in closed form.

mod common;

use common::harmonic_force;
use mrfault_core::{simulate, IsolatorParams};

/// Relative tolerance on amplitude and absolute [rad] on phase. The neglected effects are
/// far smaller: Bouc-Wen nonlinearity `(beta0 + lam) |w|^2 ≈ 1e-10` at |w| ≈ 1e-5, the
/// linear interpolation of the 1 ms force (`(omega h)^2 / 8 ≈ 2e-6`), RK4's error
/// (`(omega h)^4 ≈ 3e-10`) and the start-up transient, damped by `exp(-25)` by the window.
/// A wrong spring (A = 1 instead of 0.5 in the stiffness) would be off by 25 %.
const AMPLITUDE_TOLERANCE: f64 = 1e-4;
const PHASE_TOLERANCE: f64 = 1e-4;

#[test]
fn weak_harmonic_force_gives_the_linear_sdof_response() {
    // A = 0.5 makes the linear stiffness (0.8 kappa) differ from kappa; a heavier damping
    // than the paper's shortens the transient (zeta ≈ 0.12).
    let p = IsolatorParams {
        a: 0.5,
        c: 2e5,
        ..IsolatorParams::default()
    };
    let (force, omega) = (50.0, 4.0); // [N], [rad/s]: |x| ≈ 1e-5 m, |w| ≈ 1e-5
    let dt = 1e-3;
    let duration = 60.0;
    let gm = harmonic_force(&p, force, omega, duration, dt);
    let sim = simulate(&gm, &p, None, dt, None).unwrap();

    // Closed form: X = F / sqrt((k - m omega^2)^2 + (c omega)^2), lag atan2(c omega, k - m omega^2).
    let k = p.small_amplitude_stiffness();
    let real = k - p.m * omega * omega;
    let imag = p.c * omega;
    let amplitude = force / real.hypot(imag);
    let lag = imag.atan2(real);

    // Least-squares fit x ≈ a sin(omega t) + b cos(omega t) over whole periods at the end
    // (exact for a pure sinusoid on whole periods).
    let period = 2.0 * std::f64::consts::PI / omega;
    let from = duration - 5.0 * period;
    let (mut ss, mut sc, mut cc, mut xs, mut xc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (t, x) in sim.t.iter().zip(&sim.x).filter(|(t, _)| **t >= from) {
        let (s, c) = (omega * t).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        xs += x * s;
        xc += x * c;
    }
    let det = ss * cc - sc * sc;
    let a = (xs * cc - xc * sc) / det;
    let b = (xc * ss - xs * sc) / det;
    // x = X sin(omega t - lag) = X cos(lag) sin - X sin(lag) cos.
    let fitted_amplitude = a.hypot(b);
    let fitted_lag = (-b).atan2(a);
    eprintln!(
        "amplitude {fitted_amplitude:.6e} vs {amplitude:.6e}, lag {fitted_lag:.6} vs {lag:.6}"
    );
    assert!((fitted_amplitude / amplitude - 1.0).abs() < AMPLITUDE_TOLERANCE);
    assert!((fitted_lag - lag).abs() < PHASE_TOLERANCE);
}
