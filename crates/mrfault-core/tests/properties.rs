//! Property tests: random parameters inside and outside their ranges, random input streams
//! with NaN/inf bursts and extreme magnitudes. Nothing may panic; every call returns a
//! value that is finite or a typed error. `PROPTEST_CASES=100000` runs a long campaign.

use mrfault_core::{
    detect, simulate, Detector, DetectorGains, Error, Fault, FaultKind, GroundMotion,
    IsolatorParams,
};
use proptest::prelude::*;

/// A float that is often ordinary, sometimes extreme, zero, negative or non-finite.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0..10.0f64,
        1 => Just(0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => prop::num::f64::NORMAL,
        1 => Just(1e300),
        1 => Just(-1e-300),
    ]
}

fn params() -> impl Strategy<Value = IsolatorParams> {
    // Each field is either near its nominal value or wild.
    let near = |nominal: f64| prop_oneof![3 => (0.5 * nominal)..(1.5 * nominal), 1 => wild()];
    (
        near(156e3),
        near(2e4),
        near(6e6),
        near(0.6),
        near(0.6),
        near(1.0),
        near(0.1),
        near(0.5),
        near(3.0),
    )
        .prop_map(
            |(m, c, kappa, alpha0, d, a, beta0, lam, n)| IsolatorParams {
                m,
                c,
                kappa,
                alpha0,
                d,
                a,
                beta0,
                lam,
                n,
            },
        )
}

fn in_range(p: &IsolatorParams) -> bool {
    let finite = [p.m, p.c, p.kappa, p.alpha0, p.d, p.a, p.beta0, p.lam, p.n]
        .iter()
        .all(|v| v.is_finite());
    finite
        && p.m > 0.0
        && p.c >= 0.0
        && p.kappa > 0.0
        && p.alpha0 > 0.0
        && p.alpha0 < 1.0
        && p.d > 0.0
        && p.a > 0.0
        && p.n >= 1.0
        && p.beta0 + p.lam > 0.0
        && [
            p.alpha0 * p.kappa,
            (1.0 - p.alpha0) * p.d * p.kappa,
            p.a / p.d,
            p.c / p.m,
        ]
        .iter()
        .all(|v| v.is_finite())
}

/// A finite result is all finite; an error is one of the typed ones.
fn finite_or_typed<T>(result: &Result<T, Error>, values: impl Fn(&T) -> Vec<f64>) -> bool {
    match result {
        Ok(v) => values(v).iter().all(|x| x.is_finite()),
        Err(Error::Parameter { .. } | Error::Input { .. } | Error::Diverged { .. }) => true,
    }
}

proptest! {
    #[test]
    fn validation_accepts_exactly_the_documented_ranges(p in params()) {
        prop_assert_eq!(p.validate().is_ok(), in_range(&p));
    }

    #[test]
    fn simulate_returns_finite_arrays_or_a_typed_error(
        p in params(),
        accel in prop::collection::vec(prop_oneof![9 => -5.0..5.0f64, 1 => wild()], 1..60),
        delta_a in -2.0..2.0f64,
        damping in any::<bool>(),
    ) {
        let Ok(gm) = GroundMotion::new(accel, 0.02, "random") else { return Ok(()) };
        let kind = if damping { FaultKind::Damping } else { FaultKind::Stiffness };
        let fault = Fault::step(kind, delta_a, 0.1, 0.5).unwrap();
        let result = simulate(&gm, &p, Some(&fault), 1e-3, None);
        prop_assert!(finite_or_typed(&result, |s| [s.x.clone(), s.v.clone(), s.w.clone(), s.phi.clone()].concat()));
        if !in_range(&p) {
            let is_parameter_error = matches!(result, Err(Error::Parameter { .. }));
            prop_assert!(is_parameter_error, "invalid params accepted");
        }
    }

    #[test]
    fn detect_returns_finite_arrays_or_a_typed_error(
        p in params(),
        samples in prop::collection::vec((wild(), wild(), wild()), 0..80),
        jitter in prop_oneof![3 => Just(0.0), 1 => -1.0..1.0f64],
    ) {
        let n = samples.len();
        let mut t: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
        if n > 2 {
            t[n / 2] += jitter * 1e-3;
        }
        let (x, (v, phi)): (Vec<f64>, (Vec<f64>, Vec<f64>)) = samples.into_iter().map(|(a, b, c)| (a * 0.1, (b * 0.1, c * 1e5))).unzip();
        let result = detect(&t, &x, &v, &phi, &p, &DetectorGains::default());
        prop_assert!(finite_or_typed(&result, |d| [d.f_hat.clone(), d.w_h.clone(), d.residual.clone()].concat()));
    }

    #[test]
    fn streaming_survives_bursts_of_garbage(
        stream in prop::collection::vec((wild(), wild(), wild()), 0..400),
        lag in 3usize..=50,
        // Up to the sub-step budget at 1 kHz (64 steps of k1 h <= 0.5): 3.2e4 1/s.
        k1 in prop_oneof![3 => Just(400.0), 1 => 1.0..3.2e4f64],
    ) {
        let gains = DetectorGains { k1, ..DetectorGains::default() };
        let mut det = Detector::new(&IsolatorParams::default(), &gains, 1e-3, lag).unwrap();
        let mut dropped = 0;
        for (k, (x, v, phi)) in stream.iter().enumerate() {
            let (x, v, phi) = (x * 0.01, v * 0.01, phi * 1e4);
            // As the detector decides it: non-finite values, or w_hat overflowing eq (2).
            let w_hat = (phi - 0.6 * 6e6 * x) / (0.4 * 0.6 * 6e6);
            if !(x.is_finite() && v.is_finite() && w_hat.is_finite()) {
                dropped += 1;
            }
            match det.step(x, v, phi) {
                Ok(Some(r)) => prop_assert!(r.is_finite()),
                Ok(None) => prop_assert!(k < lag),
                Err(Error::Diverged { time, .. }) => {
                    prop_assert!(time.is_finite());
                    prop_assert!(det.step(0.0, 0.0, 0.0).is_err());
                    return Ok(());
                }
                Err(other) => prop_assert!(false, "unexpected error {other}"),
            }
        }
        prop_assert_eq!(det.dropped_samples(), dropped);
        // And a checkpoint of whatever state it reached restores.
        prop_assert_eq!(Detector::from_bytes(&det.to_bytes()).unwrap(), det);
    }
}
