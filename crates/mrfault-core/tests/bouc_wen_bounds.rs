//! Bouc-Wen properties (Ikhouane, Manosa & Rodellar 2007): `|w|` stays below
//! `w0 = (A / (beta0 + lam))^(1/n)` from rest, approaches it at large amplitude, and the
//! hysteresis loop encloses positive area (the isolator dissipates energy).

mod common;

use common::harmonic_force;
use mrfault_core::{simulate, IsolatorParams};

/// RK4 may overshoot the invariant bound by its local error, O(h^5); 1e-9 is far above that
/// and far below any real violation.
const BOUND_SLACK: f64 = 1e-9;

#[test]
fn w_stays_below_w0_and_approaches_it_at_large_amplitude() {
    let p = IsolatorParams::default();
    let w0 = p.w0();
    // 6 MN at 2 rad/s drives the isolator far past yield: |x| ≈ F / (alpha0 kappa - m omega^2)
    // ≈ 2 m, several D = 0.6 m, so the loading branches saturate.
    let gm = harmonic_force(&p, 6e6, 2.0, 120.0, 1e-3);
    let sim = simulate(&gm, &p, None, 1e-3, None).unwrap();
    let max_w = sim.w.iter().fold(0.0_f64, |m, w| m.max(w.abs()));
    eprintln!("max |w| = {max_w}, w0 = {w0}");
    assert!(max_w <= w0 + BOUND_SLACK);
    // "Approaches": within 2 % (the loading branch tends to w0 exponentially in x / D).
    assert!(max_w > 0.98 * w0);

    // A weak load stays far inside the bound.
    let weak = simulate(
        &harmonic_force(&p, 1e4, 3.0, 20.0, 1e-3),
        &p,
        None,
        1e-3,
        None,
    )
    .unwrap();
    assert!(weak.w.iter().all(|w| w.abs() < 0.1 * w0));
}

#[test]
fn hysteresis_loop_dissipates_energy() {
    let p = IsolatorParams::default();
    let omega = 2.0;
    let gm = harmonic_force(&p, 3e6, omega, 120.0, 1e-3);
    let sim = simulate(&gm, &p, None, 1e-3, None).unwrap();
    // Energy dissipated over the last whole period: ∮ Phi dx (trapezoids). The elastic part
    // alpha0 kappa x integrates to zero over a closed loop; the hysteretic part must not.
    let period = 2.0 * std::f64::consts::PI / omega;
    let last = sim.t.len() - 1;
    let first = sim
        .t
        .iter()
        .position(|&t| t >= sim.t[last] - period)
        .unwrap();
    let mut work = 0.0;
    for k in first..last {
        work += 0.5 * (sim.phi[k] + sim.phi[k + 1]) * (sim.x[k + 1] - sim.x[k]);
    }
    // Energy balance over a steady cycle: the force's work = loop area + viscous loss
    // (kinetic energy returns to its value). 1 %: trapezoids at 1 ms and a loop that is
    // closed only as far as the transient has died (c gives zeta ≈ 0.01 over 120 s).
    let (mut input, mut viscous) = (0.0, 0.0);
    for k in first..last {
        let h = sim.t[k + 1] - sim.t[k];
        input += 0.5 * (sim.f[k] * sim.v[k] + sim.f[k + 1] * sim.v[k + 1]) * h;
        viscous += 0.5 * p.c * (sim.v[k].powi(2) + sim.v[k + 1].powi(2)) * h;
    }
    eprintln!("loop area {work:.4e} J, viscous {viscous:.4e} J, force work {input:.4e} J");
    assert!(work > 0.0);
    assert!(((work + viscous) / input - 1.0).abs() < 0.01);
}
