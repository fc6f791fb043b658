//! A detector that watches a building for years: sensor dropouts do not corrupt it, and a
//! checkpoint taken at any sample resumes bit-identically.

mod common;

use common::{rms_between, synthetic_quake};
use mrfault_core::{
    simulate, Detector, DetectorGains, Fault, FaultKind, IsolatorParams, Simulation,
    CHECKPOINT_VERSION,
};

const LAG: usize = 20;

fn stream() -> Simulation {
    let fault = Fault::step(FaultKind::Stiffness, -0.2, 12.0, 18.0).unwrap();
    simulate(
        &synthetic_quake(21, 30.0, 0.01, 3.0),
        &IsolatorParams::default(),
        Some(&fault),
        1e-3,
        None,
    )
    .unwrap()
}

fn detector(lag: usize) -> Detector {
    Detector::new(
        &IsolatorParams::default(),
        &DetectorGains::default(),
        1e-3,
        lag,
    )
    .unwrap()
}

/// Residuals aligned with their samples: `out[i]` is the residual of sample `i`, with its
/// validity flag.
fn residuals(
    det: &mut Detector,
    sim: &Simulation,
    dropout: std::ops::Range<usize>,
) -> (Vec<f64>, Vec<bool>) {
    let n = sim.t.len();
    let lag = det.lag();
    let (mut out, mut valid) = (vec![f64::NAN; n], vec![false; n]);
    for k in 0..n {
        let x = if dropout.contains(&k) {
            f64::NAN
        } else {
            sim.x[k]
        };
        if let Some(r) = det.step(x, sim.v[k], sim.phi[k]).unwrap() {
            out[k - lag] = r;
            valid[k - lag] = det.last_output_valid();
        }
    }
    (out, valid)
}

const DROPOUT_START: usize = 5000; // t = 5 s, strong shaking
const DROPOUT_LEN: usize = 50;

/// (healthy residual rms, rms of clean - dropout residual 1-3 s after, 10-24 s after).
fn dropout_effect(lag: usize) -> (f64, f64, f64) {
    let sim = stream();
    let (clean, _) = residuals(&mut detector(lag), &sim, 0..0);
    let mut det = detector(lag);
    let dropout = DROPOUT_START..DROPOUT_START + DROPOUT_LEN;
    let (dirty, valid) = residuals(&mut det, &sim, dropout.clone());
    assert_eq!(det.dropped_samples(), DROPOUT_LEN as u64);
    // Exactly the residuals whose spline window touches a dropout are flagged.
    for (i, v) in valid.iter().enumerate().take(sim.t.len() - lag) {
        let touches = i + lag >= dropout.start && i < dropout.end + lag;
        assert_eq!(*v, !touches, "lag {lag}, sample {i}");
    }
    assert!(dirty[..sim.t.len() - lag].iter().all(|r| r.is_finite()));
    assert_eq!(dirty[..DROPOUT_START - lag], clean[..DROPOUT_START - lag]);

    let t = &sim.t;
    let diff: Vec<f64> = clean.iter().zip(&dirty).map(|(a, b)| a - b).collect();
    let floor = rms_between(t, &clean, 0.0, 12.0);
    let soon = rms_between(t, &diff, 6.05, 8.0);
    let later = rms_between(t, &diff, 15.05, 29.0);
    eprintln!("lag {lag}: residual floor {floor:.3e}; clean - dropout rms 1-3 s after {soon:.3e}, 10-24 s after {later:.3e}");
    (floor, soon, later)
}

#[test]
fn a_dropout_is_bridged_flagged_and_forgotten() {
    // lag 50 >= the dropout: every missing sample is interpolated before the pipeline
    // takes it in. What remains is the interpolation error's kick to the healthy model's
    // velocity error, a lightly damped oscillation (zeta ≈ 0.013 at 4.8 rad/s: it decays by
    // e^-0.064 per second, so "forgotten" is slow by the paper's own design). Measured: 12 %
    // and 5 % of the healthy residual's rms; asserted with margin for other seeds.
    let (floor, soon, later) = dropout_effect(50);
    assert!(soon < 0.2 * floor);
    assert!(later < 0.1 * floor);
    assert!(later < soon);
    // lag 20 < the dropout: 30 samples reach the pipeline held, a wrong acceleration for
    // 30 ms. Bridging what it can is still far better than holding would be (measured 13x).
    let (_, soon_held, _) = dropout_effect(20);
    assert!(soon_held > 5.0 * soon);
}

#[test]
fn checkpoint_resumes_bit_identically_at_any_split() {
    let sim = stream();
    let n = 3000;
    let mut reference = detector(LAG);
    let expected: Vec<Option<f64>> = (0..n)
        .map(|k| reference.step(sim.x[k], sim.v[k], sim.phi[k]).unwrap())
        .collect();
    for split in [
        0,
        1,
        3,
        LAG - 1,
        LAG,
        LAG + 1,
        2 * LAG,
        2 * LAG + 1,
        1234,
        n - 1,
    ] {
        let mut first = detector(LAG);
        let mut got: Vec<Option<f64>> = (0..split)
            .map(|k| first.step(sim.x[k], sim.v[k], sim.phi[k]).unwrap())
            .collect();
        let bytes = first.to_bytes();
        drop(first);
        let mut resumed = Detector::from_bytes(&bytes).unwrap();
        assert_eq!(resumed.samples_seen(), split as u64);
        got.extend((split..n).map(|k| resumed.step(sim.x[k], sim.v[k], sim.phi[k]).unwrap()));
        let same = expected
            .iter()
            .zip(&got)
            .all(|(a, b)| a.map(f64::to_bits) == b.map(f64::to_bits));
        assert!(same, "split at {split} changed the residuals");
    }
}

#[test]
fn corrupted_truncated_or_foreign_checkpoints_are_refused() {
    let sim = stream();
    let mut det = detector(LAG);
    for k in 0..500 {
        det.step(sim.x[k], sim.v[k], sim.phi[k]).unwrap();
    }
    let bytes = det.to_bytes();
    assert_eq!(Detector::from_bytes(&bytes).unwrap(), det);

    let refused = |b: &[u8]| -> String { Detector::from_bytes(b).unwrap_err().to_string() };
    for len in 0..bytes.len() {
        assert!(
            refused(&bytes[..len]).contains("`checkpoint`"),
            "truncated to {len}"
        );
    }
    // Every single-byte corruption is caught (magic, version, length or checksum).
    for i in 0..bytes.len() {
        let mut spoiled = bytes.clone();
        spoiled[i] ^= 0x5a;
        assert!(refused(&spoiled).contains("`checkpoint`"), "byte {i}");
    }
    assert!(refused(b"definitely not a checkpoint, just some text").contains("magic"));
    let mut newer = bytes.clone();
    newer[8..12].copy_from_slice(&(CHECKPOINT_VERSION + 1).to_le_bytes());
    assert!(refused(&newer).contains("version"));
}

#[test]
fn a_diverged_detectors_checkpoint_restores_as_diverged() {
    let (p, g) = (IsolatorParams::default(), DetectorGains::default());
    let mut sim = stream();
    sim.x[500] = 1e6; // a glitch of 10^6 m: w_h runs far beyond its bound
    let mut det = Detector::new(&p, &g, 1e-3, LAG).unwrap();
    let k = (0..sim.t.len())
        .find(|&k| det.step(sim.x[k], sim.v[k], sim.phi[k]).is_err())
        .unwrap();
    let restored = Detector::from_bytes(&det.to_bytes()).unwrap();
    assert_eq!(restored.diverged_at(), det.diverged_at());
    let mut restored = restored;
    assert!(restored
        .step(sim.x[k + 1], sim.v[k + 1], sim.phi[k + 1])
        .is_err());
}
