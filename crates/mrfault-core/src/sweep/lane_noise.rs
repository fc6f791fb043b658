//! The sensors of the sweep kernel ([`crate::sweep::kernel`]): each lane's three noise
//! streams ([`crate::SensorNoise`]'s, bit for bit), drawn in SIMD across the eight lanes.
//!
//! Marsaglia's polar method ([`crate::sensors::rng::Gaussian`]) draws points `(u, w)`
//! until one falls inside the unit disc, then returns `u f, w f` with `f = sqrt(-2 ln s /
//! s)`, `s = u^2 + w^2`. Each lane's stream is sequential, but the eight lanes' streams
//! are independent, so [`LaneStreams`] steps the eight xoshiro256++ generators of a
//! channel side by side (the integer state as eight words per state word: shifts, xors
//! and adds in vector registers) and draws a candidate point in every lane per round. A
//! lane keeps its accepted points in its generator's order and stops (its state is held,
//! by a select) once it has the [`PAIRS`] points of a chunk; the rounds go on until every
//! lane has them. Then the factors `f` run over each lane's points in one vectorised loop,
//! and the chunk's deviates are laid out per sample in lanes ([`LaneNoise::normals`]).
//!
//! Every candidate is the scalar generator's ([`Xoshiro256PlusPlus::step`],
//! [`symmetric_unit`], [`polar_accepts`], [`polar_factor`]: one definition each), so the
//! `k`-th deviate of every lane's stream has the scalar stream's bits; only when it is
//! computed changes, which nothing outside the stream sees. The measurement is
//! [`crate::sensors::noise::measured`], over [`F64x8`] (`tests/sweep.rs` compares the
//! kernel against [`crate::SensorNoise::measure`]).

// Lane code indexes several arrays by one lane index, as the kernel does.
#![allow(clippy::needless_range_loop)]

use crate::lane::{F64x8, U64x8, Word, LANES};
use crate::sensors::noise::{measured, ChannelNoise, SensorNoise, Steps};
use crate::sensors::rng::{polar_accepts, polar_factor, symmetric_unit, Xoshiro256PlusPlus};

/// Samples per chunk: one deviate per sample and noisy channel.
pub(crate) const CHUNK: usize = 128;
/// Accepted points per lane and chunk (two deviates each).
const PAIRS: usize = CHUNK / 2;

/// One channel's eight generators, stepped side by side.
#[derive(Debug, Clone)]
struct LaneStreams {
    /// State word `i` of the eight lanes: `state[i]`.
    state: [U64x8; 4],
}

/// One chunk's accepted points of each lane, in its generator's order (one spare slot,
/// written by a lane that already has its points and never read).
struct Points {
    u: [[f64; PAIRS + 1]; LANES],
    w: [[f64; PAIRS + 1]; LANES],
    s: [[f64; PAIRS + 1]; LANES],
}

/// The eight lanes' words as [`LaneStreams::draw`] steps them: [`U64x8`] (plain lane
/// loops, for the baseline level) or [`avx2::Avx2Words`] (AVX2 instructions, written out:
/// LLVM costs the 64-bit rotations of the plain loops as scalar and leaves the whole
/// generator lane by lane).
pub(crate) trait LaneWords: Word<Float = F64x8> {
    /// From the lanes.
    fn load(words: U64x8) -> Self;
    /// To the lanes.
    fn store(self) -> U64x8;
}

impl LaneWords for U64x8 {
    #[inline(always)]
    fn load(words: U64x8) -> Self {
        words
    }
    #[inline(always)]
    fn store(self) -> U64x8 {
        self
    }
}

impl LaneStreams {
    fn new(rngs: [Xoshiro256PlusPlus; LANES]) -> Self {
        let states = rngs.map(|r| r.state());
        Self {
            state: std::array::from_fn(|i| U64x8(std::array::from_fn(|l| states[l][i]))),
        }
    }

    /// Every lane's next word and state; a lane whose `hold` is all ones keeps its state
    /// (its word is not used).
    #[inline(always)]
    fn next_word<W: LaneWords>(state: &mut [W; 4], hold: W) -> W {
        let (new, word) = Xoshiro256PlusPlus::step(*state);
        for i in 0..4 {
            state[i] = (state[i] & hold) | (new[i] & !hold);
        }
        word
    }

    /// The next [`PAIRS`] accepted points of every lane.
    #[inline(always)]
    fn draw<W: LaneWords>(&mut self, points: &mut Points) {
        let mut state = self.state.map(W::load);
        let mut count = [0u64; LANES];
        loop {
            let mut hold = U64x8::default();
            for l in 0..LANES {
                hold.0[l] = 0u64.wrapping_sub((count[l] >= PAIRS as u64) as u64);
            }
            if hold.0 == [u64::MAX; LANES] {
                break;
            }
            let held = W::load(hold);
            let a = Self::next_word(&mut state, held);
            let b = Self::next_word(&mut state, held);
            let (u, w) = (symmetric_unit(a), symmetric_unit(b));
            let s = u * u + w * w;
            let kept = polar_accepts(s);
            for l in 0..LANES {
                // Written at the lane's count whether kept or not: a branch-free append.
                let at = (count[l] as usize).min(PAIRS);
                (points.u[l][at], points.w[l][at], points.s[l][at]) = (u[l], w[l], s[l]);
                count[l] += (kept.0[l] & (hold.0[l] == 0)) as u64;
            }
        }
        self.state = state.map(W::store);
    }
}

/// The three sensors of the eight lanes: their settings in lanes, their streams, and the
/// current chunk's deviates.
pub(crate) struct LaneNoise {
    /// `sigma`, bias and step of `x`, `v`, `Phi` in lanes.
    channels: [[F64x8; 3]; 3],
    /// The measurement steps that apply to each channel in some lane.
    steps: [Steps; 3],
    streams: [LaneStreams; 3],
    /// Whether a channel is noisy in some lane (else its stream is never drawn).
    drawn: [bool; 3],
    /// Whether every channel of every lane passes its value through unchanged.
    exact: bool,
    /// The chunk's deviates: sample `k` of the chunk, channel `c`.
    normals: Box<[[F64x8; 3]; CHUNK]>,
    points: Box<Points>,
}

impl LaneNoise {
    /// The sensors of each lane, at the start of their streams.
    pub(crate) fn new(noise: [&SensorNoise; LANES]) -> Self {
        let settings = noise.map(|n| *n.settings());
        let channel = |pick: fn(&crate::SensorNoiseSettings) -> ChannelNoise| {
            let c = settings.map(|s| pick(&s));
            [
                F64x8(c.map(|c| c.sigma)),
                F64x8(c.map(|c| c.bias)),
                F64x8(c.map(|c| c.step)),
            ]
        };
        let channels = [channel(|s| s.x), channel(|s| s.v), channel(|s| s.phi)];
        let steps = |pick: fn(&crate::SensorNoiseSettings) -> ChannelNoise| {
            settings
                .iter()
                .map(|s| Steps::of(&pick(s)))
                .reduce(Steps::union)
                .expect("eight lanes")
        };
        let steps = [steps(|s| s.x), steps(|s| s.v), steps(|s| s.phi)];
        let generators = settings.map(|s| SensorNoise::generators(s.seed));
        let exact = settings
            .iter()
            .all(|s| [s.x, s.v, s.phi].iter().all(ChannelNoise::is_exact));
        Self {
            channels,
            steps,
            streams: std::array::from_fn(|c| {
                LaneStreams::new(std::array::from_fn(|l| generators[l][c].clone()))
            }),
            drawn: steps.map(|s| s.noisy),
            exact,
            normals: Box::new([[F64x8::default(); 3]; CHUNK]),
            points: Box::new(Points {
                u: [[0.0; PAIRS + 1]; LANES],
                w: [[0.0; PAIRS + 1]; LANES],
                s: [[0.0; PAIRS + 1]; LANES],
            }),
        }
    }

    /// Whether every channel passes its value through unchanged in every lane.
    pub(crate) fn is_exact(&self) -> bool {
        self.exact
    }

    /// The next chunk's deviates of every noisy channel, the generators stepped as `W`.
    #[inline(always)]
    pub(crate) fn refill<W: LaneWords>(&mut self) {
        for c in 0..3 {
            if !self.drawn[c] {
                continue;
            }
            self.streams[c].draw::<W>(&mut self.points);
            let p = &*self.points;
            for l in 0..LANES {
                let mut f = [0.0; PAIRS];
                for j in 0..PAIRS {
                    f[j] = polar_factor(p.s[l][j]);
                }
                for j in 0..PAIRS {
                    self.normals[2 * j][c][l] = p.u[l][j] * f[j];
                    self.normals[2 * j + 1][c][l] = p.w[l][j] * f[j];
                }
            }
        }
    }

    /// Sample `at` of the chunk (`at < CHUNK`), `(x, v, Phi)` in lanes, as each lane's
    /// [`SensorNoise::sample`] measures it.
    #[inline(always)]
    pub(crate) fn sample(&self, at: usize, signals: [F64x8; 3]) -> [F64x8; 3] {
        let z = &self.normals[at];
        let channel = |c: usize| measured(signals[c], z[c], self.channels[c], self.steps[c]);
        // Not `array::from_fn`: it stayed an out-of-line call.
        [channel(0), channel(1), channel(2)]
    }
}

/// [`LaneWords`] in AVX2 registers.
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2 {
    use std::arch::x86_64::{
        __m256i, _mm256_add_epi64, _mm256_and_si256, _mm256_or_si256, _mm256_set1_epi64x,
        _mm256_sll_epi64, _mm256_srl_epi64, _mm256_xor_si256, _mm_cvtsi32_si128,
    };
    use std::ops::{BitAnd, BitOr, BitXor, Not, Shl, Shr};

    use super::LaneWords;
    use crate::lane::{F64x8, U64x8, Word};

    /// Eight `u64` in two AVX2 registers.
    ///
    /// Only for code that runs where AVX2 is available: every operation is an AVX2
    /// instruction (inlined into the caller's `#[target_feature(enable = "avx2")]`
    /// function). The kernel uses it only at the AVX2 and AVX-512F levels, which
    /// `Dispatch::available` detects.
    #[derive(Clone, Copy)]
    pub(crate) struct Avx2Words([__m256i; 2]);

    /// Both halves through the AVX2 operation `op`.
    macro_rules! halves {
        ($a:expr, $b:expr, $op:ident) => {
            // SAFETY: the type is only used where AVX2 is available (its notes).
            unsafe { Avx2Words([$op($a.0[0], $b.0[0]), $op($a.0[1], $b.0[1])]) }
        };
    }

    impl BitAnd for Avx2Words {
        type Output = Self;
        #[inline(always)]
        fn bitand(self, o: Self) -> Self {
            halves!(self, o, _mm256_and_si256)
        }
    }

    impl BitOr for Avx2Words {
        type Output = Self;
        #[inline(always)]
        fn bitor(self, o: Self) -> Self {
            halves!(self, o, _mm256_or_si256)
        }
    }

    impl BitXor for Avx2Words {
        type Output = Self;
        #[inline(always)]
        fn bitxor(self, o: Self) -> Self {
            halves!(self, o, _mm256_xor_si256)
        }
    }

    impl Not for Avx2Words {
        type Output = Self;
        #[inline(always)]
        fn not(self) -> Self {
            self ^ Self::splat_word(u64::MAX)
        }
    }

    impl Shl<u32> for Avx2Words {
        type Output = Self;
        #[inline(always)]
        fn shl(self, k: u32) -> Self {
            // SAFETY: as in `halves!`.
            unsafe {
                let count = _mm_cvtsi32_si128(k as i32);
                Avx2Words(self.0.map(|x| _mm256_sll_epi64(x, count)))
            }
        }
    }

    impl Shr<u32> for Avx2Words {
        type Output = Self;
        #[inline(always)]
        fn shr(self, k: u32) -> Self {
            // SAFETY: as in `halves!`.
            unsafe {
                let count = _mm_cvtsi32_si128(k as i32);
                Avx2Words(self.0.map(|x| _mm256_srl_epi64(x, count)))
            }
        }
    }

    impl Word for Avx2Words {
        type Float = F64x8;
        #[inline(always)]
        fn splat_word(x: u64) -> Self {
            // SAFETY: as in `halves!`.
            unsafe { Avx2Words([_mm256_set1_epi64x(x as i64); 2]) }
        }
        #[inline(always)]
        fn wrapping_add(self, o: Self) -> Self {
            halves!(self, o, _mm256_add_epi64)
        }
        #[inline(always)]
        fn rotate_left(self, k: u32) -> Self {
            (self << k) | (self >> (64 - k))
        }
        #[inline(always)]
        fn float_from_bits(self) -> F64x8 {
            F64x8(self.store().0.map(f64::from_bits))
        }
    }

    impl LaneWords for Avx2Words {
        #[inline(always)]
        fn load(words: U64x8) -> Self {
            // SAFETY: `[u64; 8]` and two `__m256i` have the same size, and every bit
            // pattern is valid for both.
            Avx2Words(unsafe { std::mem::transmute::<[u64; 8], [__m256i; 2]>(words.0) })
        }
        #[inline(always)]
        fn store(self) -> U64x8 {
            // SAFETY: as in `load`.
            U64x8(unsafe { std::mem::transmute::<[__m256i; 2], [u64; 8]>(self.0) })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lane::Real;
    use crate::SensorNoiseSettings;

    /// Eight lanes of different seeds and settings over several chunks (white noise, bias
    /// and quantisation, a silent channel, an exact lane), the generators stepped by
    /// `refill`, against each lane's [`SensorNoise::sample`].
    fn check_lanes_measure_as_sensor_noise(refill: fn(&mut LaneNoise)) {
        let settings: [SensorNoiseSettings; LANES] = std::array::from_fn(|l| {
            let mut s = SensorNoiseSettings::white(1e-4, 1e-3 * (l % 3) as f64, 1e3, l as u64);
            if l == 2 {
                s.x.bias = 2e-4;
                s.phi.step = 10.0;
            }
            if l == 5 {
                s = SensorNoiseSettings::default();
            }
            if l == 7 {
                s.seed = u64::MAX;
            }
            s
        });
        let mut reference = settings.map(|s| SensorNoise::new(&s).unwrap());
        let mut lanes = LaneNoise::new(std::array::from_fn(|l| &reference[l]));
        assert!(!lanes.is_exact());
        for k in 0..(5 * CHUNK + 3) {
            if k % CHUNK == 0 {
                refill(&mut lanes);
            }
            let t = k as f64 * 1e-3;
            let signal = |scale: f64, l: usize| scale * (t + l as f64).sin();
            let signals = [0.1, 0.3, 2e5].map(|scale| F64x8::from_fn(|l| signal(scale, l)));
            let got = lanes.sample(k % CHUNK, signals);
            for l in 0..LANES {
                let want = reference[l].sample(signals[0][l], signals[1][l], signals[2][l]);
                assert_eq!(
                    [got[0][l], got[1][l], got[2][l]].map(f64::to_bits),
                    [want.0, want.1, want.2].map(f64::to_bits),
                    "sample {k}, lane {l}"
                );
            }
        }
    }

    #[test]
    fn lanes_measure_as_each_lanes_sensor_noise() {
        check_lanes_measure_as_sensor_noise(|n| n.refill::<U64x8>());
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn avx2_lanes_measure_as_each_lanes_sensor_noise() {
        #[target_feature(enable = "avx2")]
        unsafe fn refill_avx2(noise: &mut LaneNoise) {
            noise.refill::<avx2::Avx2Words>();
        }
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this processor: the AVX2 lane streams are not tested");
            return;
        }
        // SAFETY: AVX2 was detected just above.
        check_lanes_measure_as_sensor_noise(|n| unsafe { refill_avx2(n) });
    }

    #[test]
    fn exact_sensors_are_recognised() {
        let exact = |settings: &SensorNoiseSettings| {
            let noise = SensorNoise::new(settings).unwrap();
            LaneNoise::new([&noise; LANES]).is_exact()
        };
        let mut settings = SensorNoiseSettings::default();
        assert!(exact(&settings));
        settings.v.bias = -0.0; // adds nothing: `measured` skips it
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
