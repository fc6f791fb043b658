//! The sensor model: its noise is white Gaussian of the stated standard deviation, the
//! three channels are independent, the streams are reproducible to the bit, and bias,
//! quantisation, decimation and pass-through do exactly what they say.
//!
//! Statistical bounds are 5 standard errors of the estimator for `N = 10^6` samples
//! (a correct generator breaks one with probability 6e-7; every run here is seeded, so a
//! pass or a failure is the same on every run).

mod common;

use common::synthetic_quake;
use mrfault_core::{
    simulate, ChannelNoise, IsolatorParams, SensorNoise, SensorNoiseSettings, Simulation,
};

const N: usize = 1_000_000;
/// Bounds in standard errors of the estimator.
const Z: f64 = 5.0;

/// `n` measurements of a zero signal on all three channels: the noise itself.
fn noise_of(settings: &SensorNoiseSettings, n: usize) -> [Vec<f64>; 3] {
    let mut sensors = SensorNoise::new(settings).unwrap();
    let zeros = vec![0.0; n];
    let (x, v, phi) = sensors.apply(&zeros, &zeros, &zeros).unwrap();
    [x, v, phi]
}

fn mean(a: &[f64]) -> f64 {
    a.iter().sum::<f64>() / a.len() as f64
}

/// Central moment of order `k` about the sample mean.
fn central_moment(a: &[f64], k: i32) -> f64 {
    let m = mean(a);
    a.iter().map(|x| (x - m).powi(k)).sum::<f64>() / a.len() as f64
}

/// Sample correlation of `a[i]` with `b[i + lag]`.
fn correlation(a: &[f64], b: &[f64], lag: usize) -> f64 {
    let (a, b) = (&a[..a.len() - lag], &b[lag..]);
    let (ma, mb) = (mean(a), mean(b));
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

#[test]
fn the_noise_is_gaussian_with_the_stated_sigma() {
    // Standard errors for N normal samples of variance s^2: mean s/sqrt(N); variance
    // s^2 sqrt(2/N); 4th moment (3 s^4) s^4 sqrt(96/N); fraction within k sigma p(1-p)/N.
    let sigmas = [1e-4, 1e-3, 1e3];
    let noise = noise_of(
        &SensorNoiseSettings::white(sigmas[0], sigmas[1], sigmas[2], 7),
        N,
    );
    let n = N as f64;
    // P(|Z| < 1), P(|Z| < 2), P(|Z| < 3) of the standard normal (erf(k / sqrt 2)).
    let within = [
        (1.0, 0.682_689_492_137_086),
        (2.0, 0.954_499_736_103_642),
        (3.0, 0.997_300_203_936_740),
    ];
    for (channel, (samples, s)) in ["x", "v", "phi"].iter().zip(noise.iter().zip(sigmas)) {
        let m = mean(samples) / s;
        let var = central_moment(samples, 2) / (s * s);
        let m4 = central_moment(samples, 4) / s.powi(4);
        eprintln!(
            "{channel}: mean {m:+.2e} sigma (bound {:.1e}), variance {var:.5} sigma^2 \
             (bound 1 +- {:.1e}), 4th moment {m4:.4} (3 +- {:.1e})",
            Z / n.sqrt(),
            Z * (2.0 / n).sqrt(),
            Z * (96.0 / n).sqrt()
        );
        assert!(m.abs() < Z / n.sqrt(), "{channel}: mean {m}");
        assert!(
            (var - 1.0).abs() < Z * (2.0 / n).sqrt(),
            "{channel}: variance {var}"
        );
        assert!(
            (m4 - 3.0).abs() < Z * (96.0 / n).sqrt(),
            "{channel}: 4th moment {m4}"
        );
        for (k, p) in within {
            let frac = samples.iter().filter(|z| z.abs() < k * s).count() as f64 / n;
            let se = (p * (1.0 - p) / n).sqrt();
            assert!(
                (frac - p).abs() < Z * se,
                "{channel}: P(|n| < {k}) = {frac}, not {p}"
            );
        }
    }
}

#[test]
fn the_noise_is_white_and_the_channels_independent() {
    // Sample correlations of independent series have standard error 1/sqrt(N).
    let noise = noise_of(&SensorNoiseSettings::white(1.0, 1.0, 1.0, 11), N);
    let bound = Z / (N as f64).sqrt();
    let mut worst: f64 = 0.0;
    for (i, a) in noise.iter().enumerate() {
        for lag in [1, 2, 10] {
            let r = correlation(a, a, lag);
            assert!(
                r.abs() < bound,
                "channel {i}: lag-{lag} autocorrelation {r}"
            );
            worst = worst.max(r.abs());
        }
        for (j, b) in noise.iter().enumerate().skip(i + 1) {
            for lag in [0, 1] {
                let r = correlation(a, b, lag);
                assert!(
                    r.abs() < bound,
                    "channels {i}, {j}: correlation {r} at lag {lag}"
                );
                worst = worst.max(r.abs());
            }
        }
    }
    eprintln!("largest |correlation| {worst:.2e}, bound {bound:.1e}");
}

#[test]
fn a_seed_gives_the_same_bits_every_time_and_everywhere() {
    let settings = SensorNoiseSettings::white(1.0, 1.0, 1.0, 2010);
    let a = noise_of(&settings, 1000);
    let b = noise_of(&settings, 1000);
    for (a, b) in a.iter().zip(&b) {
        assert!(a.iter().zip(b).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
    // The first normals of each stream, pinned (the same figures in
    // tests/test_sensor_noise.py): a platform or a change of the generator that alters a
    // single bit fails here. They come from this implementation; its integer core is
    // pinned to its authors' outputs in src/rng.rs.
    for (channel, want) in a.iter().zip(PINNED) {
        let got: Vec<u64> = channel[..3].iter().map(|z| z.to_bits()).collect();
        let want: Vec<u64> = want.iter().map(|z| z.to_bits()).collect();
        assert_eq!(got, want, "first normals {:?}", &channel[..3]);
    }
    // Another seed, other noise.
    let other = noise_of(&SensorNoiseSettings::white(1.0, 1.0, 1.0, 2011), 1000);
    assert!(other[0].iter().zip(&a[0]).all(|(p, q)| p != q));
}

/// The first three normals of the `x`, `v` and `Phi` streams of seed 2010.
const PINNED: [[f64; 3]; 3] = [
    [-1.1516543510329358, -1.3981422915177855, 0.7338782026435142],
    [0.3393675694003633, -1.3815008612420867, 1.5885664734845093],
    [-0.1331264696676564, 0.446558827907559, 0.8585873575664904],
];

#[test]
fn each_channel_has_its_own_stream() {
    // Changing sigma_v (to zero or otherwise), its bias or its step leaves x's and phi's
    // noise as they were, bit for bit.
    let base = SensorNoiseSettings::white(1e-4, 1e-3, 1e3, 5);
    let reference = noise_of(&base, 10_000);
    for v in [
        ChannelNoise::default(),
        ChannelNoise::white(0.5),
        ChannelNoise {
            sigma: 2e-3,
            bias: 0.1,
            step: 1e-4,
        },
    ] {
        let changed = noise_of(&SensorNoiseSettings { v, ..base }, 10_000);
        for i in [0, 2] {
            assert!(changed[i]
                .iter()
                .zip(&reference[i])
                .all(|(p, q)| p.to_bits() == q.to_bits()));
        }
    }
    // Scaling sigma scales the noise exactly (one multiplication by sigma).
    let doubled = noise_of(&SensorNoiseSettings::white(2e-4, 1e-3, 1e3, 5), 10_000);
    assert!(doubled[0]
        .iter()
        .zip(&reference[0])
        .all(|(p, q)| *p == 2.0 * q));
}

fn quake_sim() -> Simulation {
    simulate(
        &synthetic_quake(3, 6.0, 0.01, 3.0),
        &IsolatorParams::default(),
        None,
        1e-3,
        None,
    )
    .unwrap()
}

#[test]
fn a_noiseless_channel_passes_its_input_through_bit_for_bit() {
    let sim = quake_sim();
    let mut signal = sim.phi.clone();
    signal[10] = -0.0;
    signal[11] = f64::NAN;
    signal[12] = f64::INFINITY;
    signal[13] = f64::MIN_POSITIVE / 4.0;
    let settings = SensorNoiseSettings::white(1e-4, 1e-3, 0.0, 1);
    let (_, _, phi) = SensorNoise::new(&settings)
        .unwrap()
        .apply(&sim.x, &sim.v, &signal)
        .unwrap();
    assert!(phi
        .iter()
        .zip(&signal)
        .all(|(p, q)| p.to_bits() == q.to_bits()));
    // A noisy channel keeps dropouts as dropouts.
    let mut x = sim.x.clone();
    x[5] = f64::NAN;
    let (mx, _, _) = SensorNoise::new(&settings)
        .unwrap()
        .apply(&x, &sim.v, &signal)
        .unwrap();
    assert!(mx[5].is_nan() && mx.iter().filter(|m| m.is_nan()).count() == 1);
}

#[test]
fn bias_adds_exactly_after_the_noise() {
    let sim = quake_sim();
    let noisy = SensorNoiseSettings::white(1e-4, 1e-3, 1e3, 4);
    let biased = SensorNoiseSettings {
        x: ChannelNoise {
            bias: 2e-3,
            ..noisy.x
        },
        v: ChannelNoise {
            bias: -0.01,
            ..noisy.v
        },
        phi: ChannelNoise {
            bias: 5e3,
            ..noisy.phi
        },
        ..noisy
    };
    let (x0, v0, p0) = SensorNoise::new(&noisy)
        .unwrap()
        .apply(&sim.x, &sim.v, &sim.phi)
        .unwrap();
    let (x1, v1, p1) = SensorNoise::new(&biased)
        .unwrap()
        .apply(&sim.x, &sim.v, &sim.phi)
        .unwrap();
    for (a, b, bias) in [(&x0, &x1, 2e-3), (&v0, &v1, -0.01), (&p0, &p1, 5e3)] {
        assert!(a.iter().zip(b).all(|(p, q)| *q == *p + bias));
    }
}

#[test]
fn quantisation_is_exact_to_the_step() {
    // Every measured value is an integer multiple of the step, within half a step of the
    // noisy value (plus the one rounding of `k * step`), and the nearest such multiple.
    let sim = quake_sim();
    let steps = [1e-5, 1e-4, 100.0]; // 10 um, 0.1 mm/s, 100 N: 16-bit ADCs on typical ranges
    let noisy = SensorNoiseSettings::white(1e-4, 1e-3, 1e3, 8);
    let mut quantised = noisy;
    quantised.x.step = steps[0];
    quantised.v.step = steps[1];
    quantised.phi.step = steps[2];
    let raw = SensorNoise::new(&noisy)
        .unwrap()
        .apply(&sim.x, &sim.v, &sim.phi)
        .unwrap();
    let q = SensorNoise::new(&quantised)
        .unwrap()
        .apply(&sim.x, &sim.v, &sim.phi)
        .unwrap();
    for ((raw, q), step) in [(&raw.0, &q.0), (&raw.1, &q.1), (&raw.2, &q.2)]
        .into_iter()
        .zip(steps)
    {
        for (&y, &m) in raw.iter().zip(q) {
            let k = (y / step).round_ties_even();
            assert_eq!(m, k * step, "not the nearest multiple");
            assert!((m - y).abs() <= 0.5 * step * (1.0 + 1e-12) + f64::EPSILON * y.abs());
        }
        let levels: std::collections::BTreeSet<i64> =
            q.iter().map(|m| (m / step).round() as i64).collect();
        assert!(levels.len() > 50, "the signal spans many levels");
    }
}

#[test]
fn streaming_equals_batch_and_decimation_takes_every_kth_sample() {
    let sim = quake_sim();
    let settings = SensorNoiseSettings {
        x: ChannelNoise {
            sigma: 1e-4,
            bias: 1e-3,
            step: 1e-5,
        },
        ..SensorNoiseSettings::white(1e-4, 1e-3, 1e3, 99)
    };
    let batch = SensorNoise::new(&settings)
        .unwrap()
        .apply(&sim.x, &sim.v, &sim.phi)
        .unwrap();
    let mut stream = SensorNoise::new(&settings).unwrap();
    for k in 0..sim.t.len() {
        let (x, v, phi) = stream.sample(sim.x[k], sim.v[k], sim.phi[k]);
        assert_eq!(
            (x.to_bits(), v.to_bits(), phi.to_bits()),
            (
                batch.0[k].to_bits(),
                batch.1[k].to_bits(),
                batch.2[k].to_bits()
            )
        );
    }
    stream.reset();
    assert_eq!(stream, SensorNoise::new(&settings).unwrap());

    // every = 1: the whole record; every = 5 (1 kHz -> 200 Hz): decimate, then measure.
    let full = SensorNoise::new(&settings)
        .unwrap()
        .measure(&sim, 1)
        .unwrap();
    assert_eq!((full.x, full.v, full.phi), batch);
    assert_eq!(full.t, sim.t);
    let every = 5;
    let coarse = SensorNoise::new(&settings)
        .unwrap()
        .measure(&sim, every)
        .unwrap();
    let pick = |a: &[f64]| a.iter().step_by(every).copied().collect::<Vec<_>>();
    let expected = SensorNoise::new(&settings)
        .unwrap()
        .apply(&pick(&sim.x), &pick(&sim.v), &pick(&sim.phi))
        .unwrap();
    assert_eq!(coarse.t, pick(&sim.t));
    assert_eq!(coarse.t.len(), sim.t.len().div_ceil(every));
    assert_eq!((coarse.x, coarse.v, coarse.phi), expected);
    assert!((coarse.t[1] - coarse.t[0] - 5e-3).abs() < 1e-15);
}

#[test]
fn bad_arguments_are_named() {
    let settings = SensorNoiseSettings::white(1e-4, 1e-3, 1e3, 0);
    let mut sensors = SensorNoise::new(&settings).unwrap();
    let err = sensors
        .apply(&[0.0; 3], &[0.0; 2], &[0.0; 3])
        .unwrap_err()
        .to_string();
    assert_eq!(err, "input `v` is invalid: has length 2, must match x (3)");
    let err = sensors
        .apply(&[0.0; 3], &[0.0; 3], &[0.0; 4])
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        "input `phi` is invalid: has length 4, must match x (3)"
    );
    let err = sensors
        .measure_signals(&[0.0; 3], &[0.0; 3], &[0.0; 3], &[0.0; 1], 1)
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        "input `phi` is invalid: has length 1, must match t (3)"
    );
    let err = sensors.measure(&quake_sim(), 0).unwrap_err().to_string();
    assert_eq!(
        err,
        "parameter `every` = 0 is invalid: must be an integer >= 1"
    );
    let bad = SensorNoiseSettings {
        phi: ChannelNoise {
            step: -1.0,
            ..settings.phi
        },
        ..settings
    };
    let err = SensorNoise::new(&bad).unwrap_err().to_string();
    assert_eq!(
        err,
        "parameter `phi_step` = -1 is invalid: must be finite and >= 0 (0: no quantisation)"
    );
    // Empty records are fine.
    assert_eq!(
        sensors.apply(&[], &[], &[]).unwrap(),
        (vec![], vec![], vec![])
    );
}
