//! The sensor front ends: the paper's set passes bits through, the lab derivative and the
//! building's complementary filter recover `v`, the base shear is exact, the offline
//! baseline correction removes an accelerometer offset, streaming equals offline for the
//! causal sets, a non-finite channel is a dropout, and checkpoints resume bit-identically.

mod common;

use common::synthetic_quake;
use mrfault_core::model::superstructure::Superstructure;
use mrfault_core::offline::simulate_building::simulate_building;
use mrfault_core::sensors::accelerometers::baseline_corrected;
use mrfault_core::sensors::front_end::{Channel, Channels, FrontEnd, SensorSet, MAX_FLOORS};
use mrfault_core::sensors::lab::LabFrontEnd;
use mrfault_core::sensors::monitor::SensorMonitor;
use mrfault_core::sensors::offline::{observer_inputs, ChannelColumns};
use mrfault_core::sensors::sets::SensorFrontEnd;
use mrfault_core::{
    detect_with, simulate, DetectorGains, IsolatorParams, Monitor, SequentialSettings,
};

const DT: f64 = 1e-3;

fn monitor() -> Monitor {
    Monitor::new(
        &IsolatorParams::default(),
        &DetectorGains::default(),
        DT,
        20,
        &SequentialSettings::default(),
    )
    .unwrap()
}

#[test]
fn lab_slope_of_a_sine_is_its_derivative_within_the_window_bias() {
    // The slope of a line fit over +-T attenuates a sine by about (omega T)^2 / 10.
    let (l, omega) = (20, 2.0 * std::f64::consts::PI * 2.0);
    let t_half = l as f64 * DT;
    let bias_bound = 1.2 * (omega * t_half).powi(2) / 10.0 * omega; // 20 % slack on the series
    let mut front = LabFrontEnd::new(DT, l).unwrap();
    let mut worst = 0.0_f64;
    for k in 0..2000 {
        let t = k as f64 * DT;
        let ch = Channels {
            x: (omega * t).sin(),
            phi: 1.0,
            ..Channels::default()
        };
        if let Some(s) = front.push(&ch) {
            let i = k - l;
            if i >= l {
                let exact = omega * (omega * i as f64 * DT).cos();
                worst = worst.max((s.v - exact).abs());
            }
        }
    }
    assert!(
        worst < bias_bound,
        "slope error {worst} beyond {bias_bound}"
    );
    assert!(worst > 0.0, "a line fit cannot be exact on a sine");
}

#[test]
fn lab_noise_matches_the_least_squares_formula() {
    // sigma_v = sigma_x sqrt(12 / (N (N^2 - 1))) / dt for white noise on x.
    use mrfault_core::{SensorNoise, SensorNoiseSettings};
    let (l, sigma) = (20usize, 1e-4);
    let n_window = (2 * l + 1) as f64;
    let expected = sigma * (12.0 / (n_window * (n_window * n_window - 1.0))).sqrt() / DT;
    let mut noise = SensorNoise::new(&SensorNoiseSettings::white(sigma, 0.0, 0.0, 7)).unwrap();
    let mut front = LabFrontEnd::new(DT, l).unwrap();
    let (mut sum2, mut count) = (0.0, 0usize);
    for k in 0..200_000 {
        let (x, _, _) = noise.sample(0.0, 0.0, 0.0);
        if let Some(s) = front.push(&Channels {
            x,
            phi: 0.0,
            ..Channels::default()
        }) {
            if k >= 3 * l {
                sum2 += s.v * s.v;
                count += 1;
            }
        }
    }
    let rms = (sum2 / count as f64).sqrt();
    // 2e5 correlated samples (window 41): the rms is known to about 1 %.
    assert!(
        (rms / expected - 1.0).abs() < 0.03,
        "rms {rms}, formula {expected}"
    );
}

#[test]
fn base_shear_of_the_building_plant_is_its_restoring_force() {
    let p = IsolatorParams::default();
    let gm = synthetic_quake(3, 10.0, 0.01, 3.0);
    let storeys = Superstructure::uniform(p.m, 5, 0.5, 0.05).unwrap();
    let run = simulate_building(&gm, &p, &storeys, None, DT, None).unwrap();
    let mut masses = vec![p.m - storeys.total_mass()];
    masses.extend_from_slice(storeys.masses());
    let front =
        SensorFrontEnd::new(SensorSet::Building, DT, &p, 20, 5, Some(&masses), None).unwrap();
    let SensorFrontEnd::Building(b) = front else {
        unreachable!()
    };
    let peak = run.sim.phi.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    for k in 0..run.sim.t.len() {
        let mut ch = Channels {
            a_base: run.a_base[k],
            ..Channels::default()
        };
        ch.a_floors[..5].copy_from_slice(&run.a_floors[k * 5..k * 5 + 5]);
        let phi = b.shear().restoring_force(&ch, run.sim.v[k]);
        // Rounding of a sum of six products of size m a: 1e-12 of the peak.
        assert!(
            (phi - run.sim.phi[k]).abs() <= 1e-12 * peak * 1e3,
            "sample {k}"
        );
    }
}

#[test]
fn building_filter_tracks_the_velocity() {
    let p = IsolatorParams::default();
    let gm = synthetic_quake(4, 20.0, 0.01, 3.0);
    let sim = simulate(&gm, &p, None, DT, None).unwrap();
    let mut front = SensorFrontEnd::new(SensorSet::Building, DT, &p, 20, 0, None, None).unwrap();
    let peak_v = sim.v.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut worst = 0.0_f64;
    for k in 0..sim.t.len() {
        let a_ground = gm.accel_at(sim.t[k]);
        let a_base = -(p.c * sim.v[k] + sim.phi[k]) / p.m;
        let s = front
            .push(&Channels {
                x: sim.x[k],
                a_base,
                a_ground,
                ..Channels::default()
            })
            .unwrap();
        worst = worst.max((s.v - sim.v[k]).abs());
    }
    // Noise-free, consistent channels: only the trapezoid's O(dt^2) error is left.
    assert!(worst < 1e-3 * peak_v, "worst {worst} of peak {peak_v}");
}

#[test]
fn offline_baseline_correction_removes_an_accelerometer_offset() {
    let p = IsolatorParams::default();
    let gm = synthetic_quake(5, 20.0, 0.01, 3.0);
    let sim = simulate(&gm, &p, None, DT, None).unwrap();
    let a_rel = |offset: f64| -> Vec<f64> {
        (0..sim.t.len())
            .map(|k| -(p.c * sim.v[k] + sim.phi[k]) / p.m - gm.accel_at(sim.t[k]) + offset)
            .collect()
    };
    let corrected = |a: &[f64]| {
        let (mut x, mut v) = (vec![0.0; a.len()], vec![0.0; a.len()]);
        baseline_corrected(DT, a, &mut x, &mut v);
        x
    };
    let (clean, offset) = (corrected(&a_rel(0.0)), corrected(&a_rel(0.02)));
    let peak_x = sim.x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    // An offset integrates to a ramp in v (exact under the trapezoid), which the line fit
    // removes exactly: what is left is rounding, 4 m of uncorrected drift cancelled.
    for (a, b) in clean.iter().zip(&offset) {
        assert!((a - b).abs() < 1e-9 * peak_x);
    }
    // Against the truth: what a line fit cannot remove is the response's own trend,
    // 13 % of the peak rms on this synthetic record that ends in strong motion (2-5 mm of
    // 150-400 mm on the PEER records, benches/eval_sensors.py); 20 % fails a broken fit.
    let rms = (clean
        .iter()
        .zip(&sim.x)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / clean.len() as f64)
        .sqrt();
    assert!(rms < 0.2 * peak_x, "rms x error {rms} of peak {peak_x}");
}

#[test]
fn streaming_equals_offline_for_the_causal_sets_and_the_lab_interior() {
    let p = IsolatorParams::default();
    let gm = synthetic_quake(6, 8.0, 0.01, 3.0);
    let sim = simulate(&gm, &p, None, DT, None).unwrap();
    let n = sim.t.len();
    let a_ground: Vec<f64> = sim.t.iter().map(|&t| gm.accel_at(t)).collect();
    let a_base: Vec<f64> = (0..n)
        .map(|k| -(p.c * sim.v[k] + sim.phi[k]) / p.m)
        .collect();
    for set in [
        SensorSet::Lab,
        SensorSet::Building,
        SensorSet::Accelerometers,
    ] {
        let mut front = SensorFrontEnd::new(set, DT, &p, 20, 0, None, None).unwrap();
        let columns = ChannelColumns {
            x: Some(&sim.x),
            phi: Some(&sim.phi),
            a_base: Some(&a_base),
            a_ground: Some(&a_ground),
            ..ChannelColumns::default()
        };
        let [x, v, phi] = observer_inputs(&mut front, &columns, n, DT, false).unwrap();
        let offline = detect_with(&monitor(), &sim.t, &x, &v, &phi, None).unwrap();
        let mut streaming = SensorMonitor::new(front.clone(), monitor());
        let lag = streaming.lag();
        let mut decided = 0;
        for k in 0..n {
            let ch = Channels {
                x: sim.x[k],
                phi: sim.phi[k],
                a_base: a_base[k],
                a_ground: a_ground[k],
                ..Channels::default()
            };
            if let Some(step) = streaming.update(&ch).unwrap() {
                let i = k - lag;
                assert_eq!(
                    step.output.input.v.to_bits(),
                    v[i].to_bits(),
                    "{set:?} v at {i}"
                );
                assert_eq!(
                    step.decision.verdict, offline.verdict[i],
                    "{set:?} verdict at {i}"
                );
                decided += 1;
            }
        }
        assert_eq!(decided, n - lag);
    }
}

#[test]
fn a_non_finite_channel_is_a_dropout() {
    let p = IsolatorParams::default();
    for set in [
        SensorSet::Lab,
        SensorSet::Building,
        SensorSet::Accelerometers,
    ] {
        let mut front = SensorFrontEnd::new(set, DT, &p, 20, 0, None, None).unwrap();
        let l = front.lookahead();
        let mut outputs = Vec::new();
        for k in 0..100 {
            let bad = if k == 50 { f64::NAN } else { 0.001 * k as f64 };
            let ch = match set {
                SensorSet::Lab => Channels {
                    x: 0.001,
                    phi: bad,
                    ..Channels::default()
                },
                _ => Channels {
                    x: 0.0,
                    a_base: bad,
                    a_ground: 0.0,
                    ..Channels::default()
                },
            };
            outputs.extend(front.push(&ch));
        }
        assert!(
            !outputs[50].is_finite(),
            "{set:?}: the sample with a NaN channel"
        );
        assert!(
            outputs[49].is_finite() && outputs[51].is_finite(),
            "{set:?}: its neighbours"
        );
        assert_eq!(outputs.len(), 100 - l);
    }
}

/// The channel combination `bits` (bit `i` for `Channel::ALL[i]`) as names.
fn combination(bits: u32) -> Vec<&'static str> {
    Channel::ALL
        .iter()
        .enumerate()
        .filter(|(i, _)| bits >> i & 1 == 1)
        .map(|(_, c)| c.name())
        .collect()
}

#[test]
fn the_sets_are_read_from_one_table() {
    // `SensorSet::takes` is the table `from_channels` (the monitor's constructor and
    // detect) and the bindings' per-sample check both read: every set is found from the
    // channels it takes, with and without its optional ones, and no combination of
    // channels names two sets.
    for (i, c) in Channel::ALL.iter().enumerate() {
        assert_eq!(*c as usize, i, "Channel::ALL is in declaration order");
    }
    for set in SensorSet::ALL {
        let needed = Channel::ALL
            .iter()
            .filter(|c| set.takes(**c) && !c.optional());
        let names: Vec<&str> = needed.map(|c| c.name()).collect();
        assert_eq!(
            SensorSet::from_channels(names.iter().copied()).unwrap(),
            (set, false)
        );
        let with_floors = names.iter().copied().chain(["a_floors"]);
        let floors = SensorSet::from_channels(with_floors);
        assert_eq!(
            floors.ok(),
            set.takes(Channel::AFloors).then_some((set, true))
        );
    }
    for bits in 0..1u32 << Channel::ALL.len() {
        let names = combination(bits);
        let sets = SensorSet::ALL
            .iter()
            .filter(|s| {
                Channel::ALL.iter().enumerate().all(|(i, c)| {
                    let given = bits >> i & 1 == 1;
                    given == s.takes(*c) || (c.optional() && !given)
                })
            })
            .count();
        assert!(sets <= 1, "{names:?} names {sets} sets");
        assert_eq!(
            SensorSet::from_channels(names.iter().copied()).is_ok(),
            sets == 1,
            "{names:?}"
        );
    }
    // The refusal lists the sets as docs/sensors.md does.
    let Err(mrfault_core::Error::Input { problem, .. }) = SensorSet::from_channels(["x"]) else {
        panic!("[x] is no set");
    };
    assert!(
        problem.ends_with(
            "the sets are (x, v, phi) [paper], (x, phi) [lab], (x, a_base, \
             a_ground[, a_floors]) [building] and (a_base, a_ground[, a_floors]) \
             [accelerometers]"
        ),
        "{problem}"
    );
}

#[test]
fn channel_sets_and_masses_are_checked() {
    let p = IsolatorParams::default();
    assert_eq!(
        SensorSet::from_channels(["x", "phi"]).unwrap(),
        (SensorSet::Lab, false)
    );
    assert_eq!(
        SensorSet::from_channels(["a_ground", "a_base", "a_floors", "x"]).unwrap(),
        (SensorSet::Building, true)
    );
    for bad in [
        &["x"][..],
        &["x", "v"],
        &["x", "phi", "a_base"],
        &["x", "x", "phi"],
        &["y"],
    ] {
        assert!(
            SensorSet::from_channels(bad.iter().copied()).is_err(),
            "{bad:?}"
        );
    }
    let within = [p.m * 0.5, p.m * 0.5 * (1.0 + 0.5e-6)];
    assert!(SensorFrontEnd::new(SensorSet::Building, DT, &p, 20, 1, Some(&within), None).is_ok());
    let off = [p.m * 0.5, p.m * 0.5 * 1.03];
    let err = SensorFrontEnd::new(SensorSet::Building, DT, &p, 20, 1, Some(&off), None);
    assert!(format!("{}", err.unwrap_err()).contains("params.m"));
    assert!(SensorFrontEnd::new(SensorSet::Building, DT, &p, 20, 2, Some(&within), None).is_err());
    let too_many = vec![1.0; MAX_FLOORS + 2];
    assert!(SensorFrontEnd::new(
        SensorSet::Building,
        DT,
        &p,
        20,
        MAX_FLOORS + 1,
        Some(&too_many),
        None
    )
    .is_err());
    assert!(SensorFrontEnd::new(SensorSet::Lab, DT, &p, 20, 0, None, Some(21)).is_err());
}

#[test]
fn a_sensor_monitor_checkpoint_resumes_bit_identically() {
    let p = IsolatorParams::default();
    let gm = synthetic_quake(8, 6.0, 0.01, 3.0);
    let sim = simulate(&gm, &p, None, DT, None).unwrap();
    for set in [
        SensorSet::Lab,
        SensorSet::Building,
        SensorSet::Accelerometers,
    ] {
        let front = SensorFrontEnd::new(set, DT, &p, 20, 0, None, None).unwrap();
        let mut a = SensorMonitor::new(front, monitor());
        let channels = |k: usize| Channels {
            x: sim.x[k],
            phi: sim.phi[k],
            a_base: -(p.c * sim.v[k] + sim.phi[k]) / p.m,
            a_ground: gm.accel_at(sim.t[k]),
            ..Channels::default()
        };
        let half = sim.t.len() / 2;
        for k in 0..half {
            a.update(&channels(k)).unwrap();
        }
        let bytes = a.to_bytes();
        assert!(SensorMonitor::is_checkpoint(&bytes));
        let mut b = SensorMonitor::from_bytes(&bytes).unwrap();
        for k in half..sim.t.len() {
            let (sa, sb) = (
                a.update(&channels(k)).unwrap(),
                b.update(&channels(k)).unwrap(),
            );
            // Debug text, so that the NaN fields of an undetermined decision compare.
            assert_eq!(format!("{sa:?}"), format!("{sb:?}"), "{set:?} at {k}");
        }
        let mut corrupted = bytes.clone();
        corrupted[30] ^= 1;
        assert!(SensorMonitor::from_bytes(&corrupted).is_err());
    }
}

#[test]
fn accelerometers_streaming_drift_stays_bounded() {
    // Ten minutes of accelerometer noise alone at 200 Hz: a plain double integration would
    // wander sigma_a sqrt(dt) T^1.5 / sqrt(3) = 0.6 m; the high-pass keeps it at
    // sigma_a sqrt(dt) / (2 omega_h^1.5), 63 mm rms at 0.005 Hz. 4 times that bounds the
    // peak of a record this long with margin; a missing leak fails it tenfold.
    use mrfault_core::sensors::accelerometers::HIGH_PASS_HZ;
    use mrfault_core::sensors::rng::{Gaussian, SplitMix64, Xoshiro256PlusPlus};
    let (dt, sigma) = (5e-3, 1e-2);
    let p = IsolatorParams::default();
    let mut front =
        SensorFrontEnd::new(SensorSet::Accelerometers, dt, &p, 20, 0, None, None).unwrap();
    let mut normals = Gaussian::new(Xoshiro256PlusPlus::from_splitmix(&mut SplitMix64::new(5)));
    let mut peak = 0.0_f64;
    for _ in 0..(600.0 / dt) as usize {
        let ch = Channels {
            a_base: sigma * normals.next_normal(),
            a_ground: sigma * normals.next_normal(),
            ..Channels::default()
        };
        peak = peak.max(front.push(&ch).unwrap().x.abs());
    }
    let omega = 2.0 * std::f64::consts::PI * HIGH_PASS_HZ;
    // Two accelerometers: the relative acceleration's noise is sqrt(2) sigma.
    let steady = std::f64::consts::SQRT_2 * sigma * dt.sqrt() / (2.0 * omega.powf(1.5));
    assert!(
        peak < 4.0 * steady,
        "peak drift {peak} m, steady rms {steady} m"
    );
}

#[test]
fn lab_sliding_sums_equal_the_direct_slope() {
    // The streaming slope slides its sums (recomputed every window); the direct sum over
    // the window is the definition. Rounding only: 1e-9 of the peak velocity, over 2e4
    // samples with a dropout in the middle (the sums restart after it).
    let l = 20usize;
    let omega = 2.0 * std::f64::consts::PI * 0.7;
    let x: Vec<f64> = (0..20_000)
        .map(|k| {
            if k == 9_000 {
                f64::NAN
            } else {
                0.2 * (omega * k as f64 * DT).sin() + 0.05
            }
        })
        .collect();
    let mut front = LabFrontEnd::new(DT, l).unwrap();
    let den: f64 = (1..=l).map(|d| 2.0 * (d * d) as f64).sum();
    let peak_v = 0.2 * omega;
    let mut checked = 0;
    for (k, &xk) in x.iter().enumerate() {
        let Some(s) = front.push(&Channels {
            x: xk,
            phi: 1.0,
            ..Channels::default()
        }) else {
            continue;
        };
        let i = k - l;
        if i < l {
            continue;
        }
        let window = &x[i - l..=i + l];
        if window.iter().any(|v| !v.is_finite()) {
            assert!(!s.v.is_finite(), "dropout expected at {i}");
            continue;
        }
        let direct: f64 = window
            .iter()
            .enumerate()
            .map(|(j, v)| (j as f64 - l as f64) * v)
            .sum::<f64>()
            / (den * DT);
        assert!(
            (s.v - direct).abs() < 1e-9 * peak_v,
            "sample {i}: {} vs {direct}",
            s.v
        );
        checked += 1;
    }
    assert!(checked > 19_000);
}
