//! The sensors of the sweep kernel ([`crate::sweep::kernel`]): [`crate::SensorNoise`]'s streams
//! drawn ahead in blocks, so that the costly part of each normal deviate runs in SIMD.
//!
//! Marsaglia's polar method ([`crate::sensors::rng::Gaussian`]) draws points `(u, w)` until one
//! falls inside the unit disc, then returns `u f, w f` with `f = sqrt(-2 ln s / s)`,
//! `s = u^2 + w^2`. The rejection loop is sequential (each draw needs the generator's
//! previous state), but `f` is not: [`NormalBlocks`] draws the accepted points of
//! [`PAIRS`] pairs first, in the generator's order, and then computes their `f` in one
//! loop over the block, which the compiler vectorises (the logarithm, [`crate::sensors::rng::ln`],
//! is `+ - * /` and bit operations). Each deviate is the same operations on the same
//! numbers as [`crate::sensors::rng::Gaussian::next_normal`]'s, so the `k`-th deviate of the stream
//! has the same bits; only when it is computed changes, which nothing outside the stream
//! sees (`tests/sweep.rs` compares the kernel against [`crate::SensorNoise::measure`]).

use crate::sensors::noise::{ChannelNoise, SensorNoise, SensorNoiseSettings};
use crate::sensors::rng::{ln, NormalSource, Xoshiro256PlusPlus};

/// Pairs of deviates per block: 16 (32 deviates, 256 bytes); four AVX2 registers of `s`.
pub(crate) const PAIRS: usize = 16;

/// One normal stream, [`PAIRS`] pairs drawn at a time.
#[derive(Debug, Clone)]
pub(crate) struct NormalBlocks {
    rng: Xoshiro256PlusPlus,
    /// The block's deviates in stream order: `u_p f_p, w_p f_p` for pair `p`.
    normals: [f64; 2 * PAIRS],
    /// The next deviate's index in `normals` (`2 PAIRS`: the block is used up).
    next: usize,
}

impl NormalBlocks {
    /// The stream of `rng` from its start (as [`crate::sensors::rng::Gaussian::new`]).
    pub(crate) fn new(rng: Xoshiro256PlusPlus) -> Self {
        Self {
            rng,
            normals: [0.0; 2 * PAIRS],
            next: 2 * PAIRS,
        }
    }

    /// The next block: the accepted points in the generator's order, then their factors.
    #[inline(always)]
    fn refill(&mut self) {
        let (mut u, mut w, mut s) = ([0.0; PAIRS], [0.0; PAIRS], [0.0; PAIRS]);
        for p in 0..PAIRS {
            loop {
                let a = self.rng.symmetric_unit();
                let b = self.rng.symmetric_unit();
                let r = a * a + b * b;
                // As `Gaussian`: s >= 2^-104 whenever it is non-zero.
                if r < 1.0 && r > 0.0 {
                    (u[p], w[p], s[p]) = (a, b, r);
                    break;
                }
            }
        }
        for p in 0..PAIRS {
            let f = (-2.0 * ln(s[p]) / s[p]).sqrt();
            self.normals[2 * p] = u[p] * f;
            self.normals[2 * p + 1] = w[p] * f;
        }
        self.next = 0;
    }
}

impl NormalSource for NormalBlocks {
    #[inline(always)]
    fn next_normal(&mut self) -> f64 {
        if self.next == 2 * PAIRS {
            self.refill();
        }
        let z = self.normals[self.next];
        self.next += 1;
        z
    }
}

/// [`SensorNoise`] with its three streams drawn ahead in blocks: the same measurements,
/// bit for bit, sample for sample.
#[derive(Debug, Clone)]
pub(crate) struct BlockSensorNoise {
    settings: SensorNoiseSettings,
    streams: [NormalBlocks; 3],
}

impl BlockSensorNoise {
    /// The sensors of `noise`, at the start of their streams.
    pub(crate) fn new(noise: &SensorNoise) -> Self {
        let settings = *noise.settings();
        Self {
            settings,
            streams: SensorNoise::generators(settings.seed).map(NormalBlocks::new),
        }
    }

    /// Whether every channel passes its value through unchanged.
    pub(crate) fn is_exact(&self) -> bool {
        let s = &self.settings;
        [s.x, s.v, s.phi].iter().all(ChannelNoise::is_exact)
    }

    /// [`SensorNoise::sample`].
    #[inline(always)]
    pub(crate) fn sample(&mut self, x: f64, v: f64, phi: f64) -> (f64, f64, f64) {
        let s = &self.settings;
        let [nx, nv, nphi] = &mut self.streams;
        (
            s.x.measure(x, nx),
            s.v.measure(v, nv),
            s.phi.measure(phi, nphi),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensors::rng::{Gaussian, SplitMix64};

    #[test]
    fn blocks_give_the_gaussian_streams_bits() {
        // Across several block boundaries and seeds: every deviate equal to the one
        // `Gaussian` draws at the same position of the same stream.
        for seed in [0, 1, 42, u64::MAX] {
            let mut seeder = SplitMix64::new(seed);
            let rng = Xoshiro256PlusPlus::from_splitmix(&mut seeder);
            let mut reference = Gaussian::new(rng.clone());
            let mut blocks = NormalBlocks::new(rng);
            for k in 0..(10 * 2 * PAIRS + 3) {
                let (want, got) = (reference.next_normal(), blocks.next_normal());
                assert_eq!(got.to_bits(), want.to_bits(), "seed {seed}, deviate {k}");
            }
        }
    }

    #[test]
    fn block_sensors_measure_as_sensor_noise() {
        // White noise, bias and quantisation on the three channels, one channel silent.
        let mut settings = SensorNoiseSettings::white(1e-4, 0.0, 1e3, 7);
        settings.x.bias = 2e-4;
        settings.phi.step = 10.0;
        let mut reference = SensorNoise::new(&settings).unwrap();
        let mut blocks = BlockSensorNoise::new(&reference);
        for k in 0..500 {
            let t = k as f64 * 1e-3;
            let (x, v, phi) = (0.1 * t.sin(), 0.3 * t.cos(), 2e5 * (2.0 * t).sin());
            let want = reference.sample(x, v, phi);
            let got = blocks.sample(x, v, phi);
            assert_eq!(
                [got.0, got.1, got.2].map(f64::to_bits),
                [want.0, want.1, want.2].map(f64::to_bits),
                "sample {k}"
            );
        }
    }

    #[test]
    fn exact_sensors_are_recognised() {
        let exact = |settings: &SensorNoiseSettings| {
            BlockSensorNoise::new(&SensorNoise::new(settings).unwrap()).is_exact()
        };
        let mut settings = SensorNoiseSettings::default();
        assert!(exact(&settings));
        settings.v.bias = -0.0; // adds nothing: `ChannelNoise::measure` skips it
        assert!(exact(&settings));
        for spoil in [
            |s: &mut SensorNoiseSettings| s.x.sigma = 1e-9,
            |s: &mut SensorNoiseSettings| s.v.bias = 1e-9,
            |s: &mut SensorNoiseSettings| s.phi.step = 1.0,
        ] {
            let mut s = SensorNoiseSettings::default();
            spoil(&mut s);
            assert!(!exact(&s), "{s:?}");
        }
    }
}
