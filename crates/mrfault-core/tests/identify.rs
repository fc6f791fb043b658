//! Commissioning calibration (`identify`): exact sensitivities, recovery of mismatched
//! plants from one seeded synthetic quake checked on another, the normalisation of the
//! Bouc-Wen redundancy, the poor-excitation warning and input validation. The real-record
//! targets are in tests/test_identify.py.

mod common;

use common::synthetic_quake;
use mrfault_core::identify::fit::{force_sensitivities, w_from_force, MIN_EXCITATION};
use mrfault_core::{
    identify, predict_force, simulate, Error, GroundMotion, IdentifySettings, IsolatorParams,
    Param, Simulation,
};

const DT: f64 = 1e-3;
/// Peak ground acceleration of the synthetic quakes [m/s^2]: El Centro's order (3.4 m/s^2),
/// enough to drive `w` past a third of its bound with the paper's isolator.
const PGA: f64 = 4.0;

fn quake(seed: u64) -> GroundMotion {
    synthetic_quake(seed, 30.0, 0.01, PGA)
}

fn run(gm: &GroundMotion, params: &IsolatorParams) -> Simulation {
    simulate(gm, params, None, DT, None).unwrap()
}

fn rms(a: &[f64], b: &[f64]) -> f64 {
    let sum: f64 = a.iter().zip(b).map(|(p, q)| (p - q).powi(2)).sum();
    (sum / a.len() as f64).sqrt()
}

fn peak(a: &[f64]) -> f64 {
    a.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// rms of the force that `params` predict on `sim`, driven by its `x` and `v`, relative to
/// max |Phi|.
fn relative_miss(sim: &Simulation, params: &IsolatorParams) -> f64 {
    let w0 = w_from_force(params, sim.x[0], sim.phi[0]);
    let predicted = predict_force(&sim.t, &sim.x, &sim.v, params, w0).unwrap();
    rms(&predicted, &sim.phi) / peak(&sim.phi)
}

/// The plant `p` expressed in the default normalisation (`A` and `D` at the design values):
/// the scaling `w -> w / s` with `s = A / A_design` maps it onto the member of its
/// equivalence class with `A = A_design` (module docs of `identify`).
fn normalised(p: &IsolatorParams, design: &IsolatorParams) -> IsolatorParams {
    let s = p.a / design.a;
    let k_e = p.alpha0 * p.kappa;
    let k_h = (1.0 - p.alpha0) * p.kappa * s;
    IsolatorParams {
        kappa: k_e + k_h,
        alpha0: k_e / (k_e + k_h),
        a: design.a,
        beta0: p.beta0 * s.powf(p.n - 1.0),
        lam: p.lam * s.powf(p.n - 1.0),
        ..*p
    }
}

#[test]
fn sensitivities_match_central_differences() {
    // Exact derivatives of the discrete RK4 map (the sensitivity equations are integrated
    // by the same RK4 step as eq 3), so central differences agree to their own error: with
    // a relative step of 1e-6 the truncation is ~1e-12 and the rounding ~1e-16 / 1e-6 of
    // the force, far below the tolerance.
    const TOLERANCE: f64 = 1e-6; // of max |dPhi/dtheta| over the record
    let nominal = IsolatorParams::default();
    let sim = run(&quake(7), &nominal);
    // Away from the nominal point, with every parameter of eqs (2)-(3) free.
    let at = IsolatorParams {
        kappa: 6.3e6,
        alpha0: 0.55,
        d: 0.62,
        a: 1.1,
        beta0: 0.12,
        lam: 0.45,
        n: 2.7,
        ..nominal
    };
    let free = [
        Param::Kappa,
        Param::Alpha0,
        Param::D,
        Param::A,
        Param::Beta0,
        Param::Lam,
        Param::N,
    ];
    for w_init in [None, Some(0.05)] {
        let (_, jac) =
            force_sensitivities(&sim.t, &sim.x, &sim.v, &sim.phi, &at, &free, w_init).unwrap();
        for (j, q) in free.iter().enumerate() {
            let h = 1e-6 * q.get(&at).abs();
            let force_at = |value: f64| {
                let mut p = at;
                q.set(&mut p, value);
                force_sensitivities(&sim.t, &sim.x, &sim.v, &sim.phi, &p, &[], w_init)
                    .unwrap()
                    .0
            };
            let (up, down) = (force_at(q.get(&at) + h), force_at(q.get(&at) - h));
            let exact: Vec<f64> = jac.iter().map(|row| row[j]).collect();
            let scale = peak(&exact);
            assert!(scale > 0.0, "{} has no effect", q.name());
            let worst = exact
                .iter()
                .zip(up.iter().zip(&down))
                .map(|(e, (u, d))| (e - (u - d) / (2.0 * h)).abs())
                .fold(0.0_f64, f64::max);
            assert!(
                worst <= TOLERANCE * scale,
                "{} (w_init {w_init:?}): worst {worst:e} vs scale {scale:e}",
                q.name()
            );
        }
    }
}

/// Plants up to 15 % off nominal: the mismatch cases of the tests (also in test_identify.py).
fn mismatched() -> Vec<(&'static str, IsolatorParams)> {
    let n = IsolatorParams::default();
    vec![
        (
            "kappa +8 %",
            IsolatorParams {
                kappa: 1.08 * n.kappa,
                ..n
            },
        ),
        (
            "alpha0 -10 %",
            IsolatorParams {
                alpha0: 0.9 * n.alpha0,
                ..n
            },
        ),
        ("A +15 %", IsolatorParams { a: 1.15 * n.a, ..n }),
        (
            "beta0 +15 %, lam -15 %",
            IsolatorParams {
                beta0: 1.15 * n.beta0,
                lam: 0.85 * n.lam,
                ..n
            },
        ),
        (
            "kappa -6 %, alpha0 +8 %, lam +12 %",
            IsolatorParams {
                kappa: 0.94 * n.kappa,
                alpha0: 1.08 * n.alpha0,
                lam: 1.12 * n.lam,
                ..n
            },
        ),
    ]
}

#[test]
fn mismatched_plants_are_recovered_and_reproduce_another_record() {
    // Targets of the issue: the calibrated model reproduces Phi on a different record to
    // 0.2 % of max |Phi| rms (noise-free); the nominal model misses kappa +8 % by > 1 %.
    const CROSS_RECORD_TARGET: f64 = 2e-3;
    const NOMINAL_MISS: f64 = 1e-2;
    // Noise-free, the fit is limited by the difference between the plant's RK4 (x, v, w
    // together, a_g interpolated) and eq (3) driven by the spline through the sampled v:
    // about 3e-11 of max |Phi| rms. The near-redundancy of alpha0 with beta0 and lam on a
    // record that drives w to ~0.4 of its bound amplifies that into parameter errors of up
    // to 4e-8 (measured, A +15 %); 1e-6 leaves a factor of 25. (With v linear between
    // samples the fit was limited at 1e-7 of the force and the errors reached 3e-4.)
    const PARAMETER_TOLERANCE: f64 = 1e-6;
    let nominal = IsolatorParams::default();
    let (fit_record, check_record) = (quake(1), quake(2));
    for (label, truth) in mismatched() {
        let fit = run(&fit_record, &truth);
        let check = run(&check_record, &truth);
        let ident = identify(
            &fit.t,
            &fit.x,
            &fit.v,
            &fit.phi,
            &nominal,
            &IdentifySettings::default(),
        )
        .unwrap();
        assert!(ident.converged, "{label}: {:?}", ident.warnings);
        assert!(ident.warnings.is_empty(), "{label}: {:?}", ident.warnings);
        let expected = normalised(&truth, &nominal);
        let mut errors = Vec::new();
        for q in &ident.free {
            let (got, want) = (q.get(&ident.params), q.get(&expected));
            let error = (got - want) / want;
            errors.push(format!("{} {error:+.2e}", q.name()));
            assert!(
                error.abs() <= PARAMETER_TOLERANCE,
                "{label}: {} = {got} against {want}",
                q.name()
            );
        }
        let calibrated = relative_miss(&check, &ident.params);
        let uncalibrated = relative_miss(&check, &nominal);
        println!(
            "{label}: {} iterations, cond {:.2e}, fit rms {:.2e} of max|Phi|, cross-record \
             {calibrated:.2e}, nominal {uncalibrated:.2e}; errors {}",
            ident.iterations,
            ident.condition_number,
            ident.relative_force_error,
            errors.join(", ")
        );
        assert!(calibrated <= CROSS_RECORD_TARGET, "{label}: {calibrated}");
        if label == "kappa +8 %" {
            assert!(uncalibrated > NOMINAL_MISS, "{label}: {uncalibrated}");
        }
    }
}

#[test]
fn a_redundant_fit_is_refused_and_another_normalisation_gives_the_same_force() {
    let nominal = IsolatorParams::default();
    let truth = IsolatorParams {
        a: 1.15,
        kappa: 6.3e6,
        ..nominal
    };
    let fit = run(&quake(3), &truth);
    let brief = IdentifySettings {
        fixed: vec![Param::M, Param::C, Param::D],
        ..IdentifySettings::default()
    };
    let err = identify(&fit.t, &fit.x, &fit.v, &fit.phi, &nominal, &brief).unwrap_err();
    assert!(matches!(err, Error::Input { name: "fixed", .. }), "{err}");
    // Pinning D and kappa instead frees A: the fit lands on another member of the class,
    // with the same force.
    let other = IdentifySettings {
        fixed: vec![Param::M, Param::C, Param::D, Param::Kappa, Param::N],
        ..IdentifySettings::default()
    };
    let a = identify(&fit.t, &fit.x, &fit.v, &fit.phi, &nominal, &other).unwrap();
    let b = identify(
        &fit.t,
        &fit.x,
        &fit.v,
        &fit.phi,
        &nominal,
        &IdentifySettings::default(),
    )
    .unwrap();
    assert!(a.relative_force_error < 1e-5 && b.relative_force_error < 1e-5);
    assert_eq!(a.params.kappa, nominal.kappa);
    assert_eq!(b.params.a, nominal.a);
    // Both are the truth up to scaling: alpha0 kappa agrees, and so do the invariants
    // F_h A / D (initial hysteretic stiffness) and beta0 / lam: with each other to the
    // convergence tolerance, with the truth to the discretisation-limited 1e-3 of the test
    // above.
    for (name, f) in [
        (
            "alpha0 kappa",
            (|p: &IsolatorParams| p.alpha0 * p.kappa) as fn(&_) -> f64,
        ),
        ("F_h A / D", |p| (1.0 - p.alpha0) * p.kappa * p.a),
        ("beta0 / lam", |p| p.beta0 / p.lam),
    ] {
        let (x, y, z) = (f(&a.params), f(&b.params), f(&truth));
        assert!(
            ((x - z) / z).abs() < 1e-3 && ((x - y) / z).abs() < 1e-7,
            "{name}: {x} {y} {z}"
        );
        println!(
            "{name}: {:+.2e} off the truth, {:+.2e} apart",
            (x - z) / z,
            (x - y) / z
        );
    }
}

#[test]
fn a_weak_record_is_flagged() {
    let nominal = IsolatorParams::default();
    let truth = IsolatorParams {
        kappa: 1.08 * nominal.kappa,
        ..nominal
    };
    let strong = quake(1);
    let weak = GroundMotion::new(
        strong.accel().iter().map(|a| 0.01 * a).collect(),
        strong.dt(),
        "weak",
    )
    .unwrap();
    let sim = run(&weak, &truth);
    let ident = identify(
        &sim.t,
        &sim.x,
        &sim.v,
        &sim.phi,
        &nominal,
        &IdentifySettings::default(),
    )
    .unwrap();
    assert!(ident.excitation < MIN_EXCITATION, "{}", ident.excitation);
    assert!(
        ident.warnings.iter().any(|w| w.contains("barely excites")),
        "{:?}",
        ident.warnings
    );
    let strong_sim = run(&strong, &truth);
    let good = identify(
        &strong_sim.t,
        &strong_sim.x,
        &strong_sim.v,
        &strong_sim.phi,
        &nominal,
        &IdentifySettings::default(),
    )
    .unwrap();
    assert!(good.excitation >= MIN_EXCITATION, "{}", good.excitation);
    println!(
        "excitation: weak {:.2e}, strong {:.3}; weak warnings {:?}",
        ident.excitation, good.excitation, ident.warnings
    );
}

#[test]
fn invalid_inputs_are_named() {
    let p = IsolatorParams::default();
    let sim = run(&quake(1), &p);
    let s = IdentifySettings::default();
    let short = &sim.t[..sim.t.len() - 1];
    let cases: Vec<(&str, Error)> = vec![
        (
            "`x`",
            identify(&sim.t, short, &sim.v, &sim.phi, &p, &s).unwrap_err(),
        ),
        (
            "`phi`",
            identify(&sim.t, &sim.x, &sim.v, &vec![0.0; sim.t.len()], &p, &s).unwrap_err(),
        ),
        (
            "`t`",
            identify(&sim.t[..3], &sim.x[..3], &sim.v[..3], &sim.phi[..3], &p, &s).unwrap_err(),
        ),
        ("`v`", {
            let mut v = sim.v.clone();
            v[100] = f64::NAN;
            identify(&sim.t, &sim.x, &v, &sim.phi, &p, &s).unwrap_err()
        }),
        (
            "`alpha0`",
            identify(
                &sim.t,
                &sim.x,
                &sim.v,
                &sim.phi,
                &IsolatorParams { alpha0: 1.5, ..p },
                &s,
            )
            .unwrap_err(),
        ),
        (
            "`max_iterations`",
            identify(
                &sim.t,
                &sim.x,
                &sim.v,
                &sim.phi,
                &p,
                &IdentifySettings {
                    max_iterations: 0,
                    ..s.clone()
                },
            )
            .unwrap_err(),
        ),
        (
            "`fixed`",
            identify(
                &sim.t,
                &sim.x,
                &sim.v,
                &sim.phi,
                &p,
                &IdentifySettings {
                    fixed: vec![Param::C, Param::D, Param::A],
                    ..s.clone()
                },
            )
            .unwrap_err(),
        ),
    ];
    for (name, err) in cases {
        assert!(err.to_string().contains(name), "{err} should name {name}");
    }
}

#[test]
fn the_prior_holds_what_a_weak_noisy_record_leaves_undetermined() {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr_free::gaussian;
    let nominal = IsolatorParams::default();
    let truth = IsolatorParams {
        kappa: 1.08 * nominal.kappa,
        ..nominal
    };
    // A quarter of the usual shaking: w reaches about a tenth of its bound.
    let sim = run(&synthetic_quake(11, 30.0, 0.01, PGA / 4.0), &truth);
    let mut rng = ChaCha8Rng::seed_from_u64(2010);
    // The sensors: 0.1 mm, 1 mm/s, 1 kN.
    let noisy = |values: &[f64], sigma: f64, rng: &mut ChaCha8Rng| -> Vec<f64> {
        values.iter().map(|v| v + sigma * gaussian(rng)).collect()
    };
    let x = noisy(&sim.x, 1e-4, &mut rng);
    let v = noisy(&sim.v, 1e-3, &mut rng);
    let phi = noisy(&sim.phi, 1e3, &mut rng);
    let fit = |prior| {
        identify(
            &sim.t,
            &x,
            &v,
            &phi,
            &nominal,
            &IdentifySettings {
                prior,
                ..IdentifySettings::default()
            },
        )
        .unwrap()
    };
    let with = fit(Some(0.2));
    let without = fit(None);
    println!(
        "with prior: {:?}\nwithout: {:?}\nexcitation {:.3}",
        with.params, without.params, with.excitation
    );
    assert!(with.excitation < MIN_EXCITATION);
    // kappa is determined by the data either way (to its noise-limited 1e-3).
    for ident in [&with, &without] {
        assert!((ident.params.kappa / truth.kappa - 1.0).abs() < 1e-3);
    }
    // With the prior (width 0.2), the shape parameters, which this record cannot
    // determine, stay within 2.5 widths of the design (measured +13 %, -1 %); without it
    // they wander off (measured beta0 x46, lam -2.0). alpha0 is not held: noise on x makes
    // the fit trade the noisy regressor alpha0 kappa x for the smooth (1 - alpha0) D kappa w,
    // a bias the data "determine" (measured 0.19 with the prior, 0.16 without; see
    // docs/identification.md).
    for q in [Param::Beta0, Param::Lam] {
        let relative = q.get(&with.params) / q.get(&nominal) - 1.0;
        assert!(relative.abs() < 0.5, "{}: {relative:+.3}", q.name());
    }
    let wandered = [Param::Beta0, Param::Lam]
        .iter()
        .map(|q| (q.get(&without.params) / q.get(&nominal) - 1.0).abs())
        .fold(0.0_f64, f64::max);
    assert!(wandered > 1.0, "{wandered}");
}

/// Standard normal deviates by Box-Muller (rand 0.9 without rand_distr).
mod rand_distr_free {
    use rand::Rng;
    pub fn gaussian(rng: &mut impl Rng) -> f64 {
        let u1: f64 = rng.random_range(f64::MIN_POSITIVE..1.0);
        let u2: f64 = rng.random();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// The default subset follows the record's excitation (identify/subset.rs): a weak quake
/// frees `kappa` alone, without a warning; the synthetic PGA-4 quake, which drives `w`
/// past a quarter of its bound without yielding, frees the shape with `n` pinned; a
/// quake strong enough to make the isolator yield frees `n` too and recovers a plant's
/// exponent off the design's.
#[test]
fn the_record_chooses_the_free_parameters() {
    use mrfault_core::identify::subset::MIN_YIELDING;
    use mrfault_core::identify_auto;
    // How close the exponent must come, noise-free: the fit converges to the plant
    // (measured below 1e-6 relative); 1e-3 leaves room for the RK4 sensitivities.
    const N_RTOL: f64 = 1e-3;
    let nominal = IsolatorParams::default();
    let s = IdentifySettings::default();
    let truth = IsolatorParams {
        kappa: 1.08 * nominal.kappa,
        ..nominal
    };
    let strong = quake(5);
    let weak = GroundMotion::new(
        strong.accel().iter().map(|a| 0.01 * a).collect(),
        strong.dt(),
        "weak",
    )
    .unwrap();
    let sim = run(&weak, &truth);
    let auto = identify_auto(&sim.t, &sim.x, &sim.v, &sim.phi, &nominal, &s).unwrap();
    assert_eq!(auto.fit.free, vec![Param::Kappa]);
    assert!(auto.fit.warnings.is_empty(), "{:?}", auto.fit.warnings);
    assert!(auto.choice.contains("barely excited"), "{}", auto.choice);
    assert!((auto.fit.params.kappa / truth.kappa - 1.0).abs() < 1e-6);

    let sim = run(&strong, &truth);
    let auto = identify_auto(&sim.t, &sim.x, &sim.v, &sim.phi, &nominal, &s).unwrap();
    assert!(auto.fit.excitation >= MIN_EXCITATION && auto.fit.excitation < MIN_YIELDING);
    assert_eq!(
        auto.fit.free,
        vec![Param::Kappa, Param::Alpha0, Param::Beta0, Param::Lam]
    );

    // Yielding: eight times the quake, and a plant whose exponent is not the design's.
    let yielding = GroundMotion::new(
        strong.accel().iter().map(|a| 8.0 * a).collect(),
        strong.dt(),
        "yielding",
    )
    .unwrap();
    let plant = IsolatorParams { n: 5.0, ..nominal };
    let design = IsolatorParams { n: 2.0, ..nominal };
    let sim = run(&yielding, &plant);
    let auto = identify_auto(&sim.t, &sim.x, &sim.v, &sim.phi, &design, &s).unwrap();
    println!("{}: n = {}", auto.choice, auto.fit.params.n);
    assert!(
        auto.fit.excitation >= MIN_YIELDING,
        "{}",
        auto.fit.excitation
    );
    assert!(auto.fit.free.contains(&Param::N), "{:?}", auto.fit.free);
    assert!(
        (auto.fit.params.n / plant.n - 1.0).abs() < N_RTOL,
        "{}",
        auto.fit.params.n
    );
}
