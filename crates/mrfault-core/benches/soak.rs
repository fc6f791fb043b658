//! Soak: 10^8 streaming steps (about 28 hours at 1 kHz) of a seeded, stationary,
//! seismic-like input through the plant and the streaming detector, checking that nothing
//! drifts or becomes non-finite. Not a CI test: `cargo bench -p mrfault-core --bench soak`
//! (set `MRFAULT_SOAK_STEPS` for a shorter run).

use std::time::Instant;

use mrfault_core::model::plant::{Plant, PlantInputs, PlantStep};
use mrfault_core::rk4::{rk4_step, State};
use mrfault_core::{Detector, DetectorGains, IsolatorParams};

/// SplitMix64: a tiny seeded generator, enough for a noise source.
struct SplitMix(u64);

impl SplitMix {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// Running statistics of a signal over a window of samples.
#[derive(Default)]
struct Stats {
    n: u64,
    sum: f64,
    sum_sq: f64,
    max_abs: f64,
}

impl Stats {
    fn add(&mut self, x: f64) {
        self.n += 1;
        self.sum += x;
        self.sum_sq += x * x;
        self.max_abs = self.max_abs.max(x.abs());
    }
    fn mean(&self) -> f64 {
        self.sum / self.n as f64
    }
    fn rms(&self) -> f64 {
        (self.sum_sq / self.n as f64).sqrt()
    }
}

fn main() {
    let steps: u64 = std::env::var("MRFAULT_SOAK_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(100_000_000);
    let dt = 1e-3;
    let p = IsolatorParams::default();
    let plant = Plant::new(&p);
    let mut det = Detector::new(&p, &DetectorGains::default(), dt, 20).unwrap();
    let mut rng = SplitMix(20_101_001);
    // Kanai-Tajimi filter (omega_g = 15 rad/s, zeta_g = 0.6) of white noise, scaled to
    // ground accelerations peaking near 2 m/s^2 (0.2 g): stationary, strong, endless shaking.
    let (omega_g, zeta_g, gain) = (15.0_f64, 0.6_f64, 0.3);
    let (mut gx, mut gv) = (0.0_f64, 0.0_f64);
    let mut ground = |rng: &mut SplitMix| {
        let noise = gain * rng.uniform() / dt.sqrt();
        gv += dt * (-noise - 2.0 * zeta_g * omega_g * gv - omega_g * omega_g * gx);
        gx += dt * gv;
        omega_g * omega_g * gx
    };
    let mut y = State::<3>::zeros();
    let mut force = -p.m * ground(&mut rng);
    let window = steps.min(1_000_000);
    let (mut first, mut last) = (Stats::default(), Stats::default());
    let mut max_state = [0.0_f64; 6]; // |x|, |v|, |w|, |f_hat|, |y_h|, |w_h|
    let mut non_finite = 0u64;
    let start = Instant::now();
    for k in 0..steps {
        let phi = plant.restoring_force(&y, 0.0);
        if let Some(r) = det.step(y[0], y[1], phi).expect("detector diverged") {
            if !r.is_finite() {
                non_finite += 1;
            }
            if k < window + 20 {
                first.add(r);
            } else if k >= steps - window {
                last.add(r);
            }
        }
        let s = det.last_signals();
        for (m, v) in max_state
            .iter_mut()
            .zip([y[0], y[1], y[2], s.f_hat, s.y_h, s.w_h])
        {
            *m = m.max(v.abs());
        }
        // The record's force is held over each 1 ms step (a zero-order-hold DAQ).
        let next = -p.m * ground(&mut rng);
        let input = PlantInputs {
            force,
            ..PlantInputs::default()
        };
        let mid = PlantInputs {
            force: 0.5 * (force + next),
            ..input
        };
        let end = PlantInputs {
            force: next,
            ..input
        };
        y = rk4_step(
            &PlantStep {
                plant: &plant,
                inputs: [input, mid, end],
            },
            &y,
            dt,
        );
        force = next;
    }
    let elapsed = start.elapsed().as_secs_f64();
    println!("soak: {steps} steps ({:.1} h at 1 kHz) in {elapsed:.1} s ({:.1} ns per plant + detector step)", steps as f64 * dt / 3600.0, elapsed * 1e9 / steps as f64);
    println!(
        "non-finite residuals: {non_finite}; dropouts: {}",
        det.dropped_samples()
    );
    println!(
        "max |x| {:.3e} m, |v| {:.3e} m/s, |w| {:.4} (w0 = {:.4}), |f_hat| {:.3e} N, |y_h| {:.3e} m/s, |w_h| {:.4}",
        max_state[0], max_state[1], max_state[2], p.w0(), max_state[3], max_state[4], max_state[5]
    );
    println!(
        "residual, first {window} samples: mean {:+.3e}, rms {:.3e}, max |r| {:.3e}",
        first.mean(),
        first.rms(),
        first.max_abs
    );
    println!(
        "residual, last  {window} samples: mean {:+.3e}, rms {:.3e}, max |r| {:.3e}",
        last.mean(),
        last.rms(),
        last.max_abs
    );
}
