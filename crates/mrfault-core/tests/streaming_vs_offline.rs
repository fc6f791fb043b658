//! The streaming detector agrees with the offline one once aligned: the fixed-lag spline
//! filter differs from the whole-record spline by O(rho^lag), rho = 2 - sqrt(3).

mod common;

use common::synthetic_quake;
use mrfault_core::detector::spline::RHO;
use mrfault_core::{detect, simulate, Detector, DetectorGains, Fault, FaultKind, IsolatorParams};

/// Rounding floor of the comparison: slopes are sums of terms of size |w|/h ≈ 1e3 with
/// relative rounding 1e-16 over ~50 terms, times K = 45: ~1e-12. 1e-10 leaves margin.
const ROUNDING_FLOOR: f64 = 1e-10;
/// The error after folding the tail (crate::spline) is rho^L times the data's departure
/// from a cubic over the window, a small fraction of |w'| for sampled seismic response:
/// measured 0.018 to 0.019 of K rho^L max|w'| at lags 3, 5 and 10 here (0.004 on El
/// Centro at lag 3); 0.05 leaves a factor of 2.6.
const TRUNCATION_FACTOR: f64 = 0.05;

#[test]
fn streaming_residual_matches_offline_after_alignment() {
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let gm = synthetic_quake(3, 30.0, 0.01, 3.0);
    let fault = Fault::step(FaultKind::Stiffness, -0.2, 10.0, 20.0).unwrap();
    let sim = simulate(&gm, &p, Some(&fault), 1e-3, None).unwrap();
    let offline = detect(&sim.t, &sim.x, &sim.v, &sim.phi, &p, &g).unwrap();
    let max_rate = offline
        .w_hat_dot
        .iter()
        .fold(0.0_f64, |m, r| m.max(r.abs()));

    for lag in [3, 5, 10, 20, 50] {
        let mut det = Detector::new(&p, &g, 1e-3, lag).unwrap();
        let mut worst = 0.0_f64;
        for k in 0..sim.t.len() {
            let out = det.step(sim.x[k], sim.v[k], sim.phi[k]).unwrap();
            if k < lag {
                assert!(out.is_none(), "lag {lag}: output at warm-up sample {k}");
                continue;
            }
            let r = out.expect("a residual once warmed up");
            worst = worst.max((r - offline.residual[k - lag]).abs());
            // The observer and healthy model follow the very same arithmetic offline.
            let s = det.last_signals();
            assert_eq!(
                s.f_hat.to_bits(),
                offline.f_hat[k - lag].to_bits(),
                "lag {lag}, sample {k}"
            );
            assert_eq!(
                s.w_h.to_bits(),
                offline.w_h[k - lag].to_bits(),
                "lag {lag}, sample {k}"
            );
        }
        let bound =
            TRUNCATION_FACTOR * g.k_residual * RHO.powi(lag as i32) * max_rate + ROUNDING_FLOOR;
        eprintln!("lag {lag:2}: max |streaming - offline| = {worst:.2e} (bound {bound:.2e})");
        assert!(worst <= bound, "lag {lag}: {worst} > {bound}");
    }
}

#[test]
fn reset_and_blocks_reproduce_a_fresh_stream() {
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let sim = simulate(&synthetic_quake(5, 5.0, 0.01, 2.0), &p, None, 1e-3, None).unwrap();
    let mut det = Detector::new(&p, &g, 1e-3, 20).unwrap();
    let first: Vec<Option<f64>> = (0..sim.t.len())
        .map(|k| det.step(sim.x[k], sim.v[k], sim.phi[k]).unwrap())
        .collect();
    det.reset();
    assert_eq!(det.samples_seen(), 0);
    let mut block = vec![0.0; sim.t.len()];
    det.step_many(&sim.x, &sim.v, &sim.phi, &mut block, None)
        .unwrap();
    for (k, (a, b)) in first.iter().zip(&block).enumerate() {
        match a {
            None => assert!(b.is_nan(), "sample {k}"),
            Some(a) => assert_eq!(a.to_bits(), b.to_bits(), "sample {k}"),
        }
    }
}

#[test]
fn a_sensor_glitch_is_reported_as_divergence() {
    let (p, g) = (IsolatorParams::default(), DetectorGains::default());
    let mut sim = simulate(&synthetic_quake(5, 5.0, 0.01, 2.0), &p, None, 1e-3, None).unwrap();
    // A finite but absurd displacement (10^6 m, a glitching transducer) drives the healthy
    // model's w_h far beyond the Bouc-Wen bound.
    sim.x[1000] = 1e6;
    let mut det = Detector::new(&p, &g, 1e-3, 20).unwrap();
    let error = (0..sim.t.len()).find_map(|k| det.step(sim.x[k], sim.v[k], sim.phi[k]).err());
    match error {
        Some(mrfault_core::Error::Diverged { time, .. }) => {
            assert!(time > 0.0 && time < 5.0);
            // Every later call repeats it until reset.
            assert!(det.step(0.0, 0.0, 0.0).is_err());
            det.reset();
            assert!(det.step(0.0, 0.0, 0.0).is_ok());
        }
        other => panic!("expected divergence, got {other:?}"),
    }
    let offline = detect(&sim.t, &sim.x, &sim.v, &sim.phi, &p, &g);
    assert!(matches!(offline, Err(mrfault_core::Error::Diverged { .. })));
}

/// The streaming detector fits in 4 KiB, so thousands of them (one per isolator of a
/// campus) stay in cache; the figure is printed for BENCHMARKS.md.
#[test]
fn a_detector_holds_at_most_4_kib() {
    let size = std::mem::size_of::<Detector>();
    eprintln!("size_of::<Detector>() = {size} bytes");
    assert!(size <= 4096, "{size} bytes");
}
