//! What the cargo benches share: their deterministic record and their median timer.
// Each bench uses what it needs of this module.
#![allow(dead_code)]

use std::time::Instant;

use mrfault_core::GroundMotion;

/// A deterministic earthquake-like record of `samples` samples at 0.01 s: a chirp with a
/// rise-decay envelope (the benches need no randomness, only realistic amplitudes).
pub fn chirp(samples: usize) -> GroundMotion {
    let accel = (0..samples)
        .map(|k| {
            let t = k as f64 * 0.01;
            3.0 * (t / 3.0).min(1.0)
                * (-(t - 10.0).max(0.0) / 8.0).exp()
                * (2.0 * (1.0 + 0.1 * t) * t).sin()
        })
        .collect();
    GroundMotion::new(accel, 0.01, "chirp").unwrap()
}

/// Median over `runs` of the time per element [ns] of `f`, which processes `elements`
/// items.
pub fn median_ns(runs: usize, elements: usize, mut f: impl FnMut()) -> f64 {
    let mut samples: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_nanos() as f64 / elements as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[runs / 2]
}
