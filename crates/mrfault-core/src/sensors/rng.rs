//! Seeded random numbers that are bit-identical on every run and every platform: the
//! sensor model's noise ([`crate::sensors::noise`]) and, later, Monte Carlo runs that must
//! reproduce a failing scenario from its seed alone.
//!
//! * [`SplitMix64`] (Steele, Lea & Flood 2014) turns one `u64` seed into well-mixed words;
//!   it only seeds the main generator, as that generator's authors recommend.
//! * [`Xoshiro256PlusPlus`] (Blackman & Vigna 2021, "Scrambled linear pseudorandom number
//!   generators") is the generator: 256 bits of state, period `2^256 - 1`, a few integer
//!   operations per draw and no known statistical weakness in its `++` output.
//! * [`Gaussian`] draws standard normal deviates from it with Marsaglia's polar method.
//!
//! Why bit-identical everywhere: the integer parts are exact by construction, and the
//! floating-point part uses only `+ - * /` and `sqrt`, which IEEE 754 requires to be
//! correctly rounded, so every conforming platform gets the same bits (Rust never fuses
//! `a * b + c` into an FMA on its own). The logarithm of the polar method is the one
//! transcendental function needed; the platform's `ln` comes from its C library, whose
//! last bit may differ between glibc, macOS and Windows, so [`ln`] here is computed from
//! those basic operations alone.

use crate::lane::{Real, Word};

/// SplitMix64: a Weyl sequence (`state += golden gamma`) through a bijective 64-bit mixer.
/// Consecutive outputs are distinct and never all zero, which is what seeding
/// [`Xoshiro256PlusPlus`] needs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// `2^64 / phi`, rounded to odd: the Weyl increment.
    const GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;

    /// The sequence that starts from `seed` (any value, zero included).
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next word.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(Self::GAMMA);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// xoshiro256++: the state is four words updated by shifts, rotations and xors (a linear
/// map of period `2^256 - 1` over GF(2)); the output `rotl(s0 + s3, 23) + s0` scrambles it
/// non-linearly.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Xoshiro256PlusPlus {
    s: [u64; 4],
}

impl Xoshiro256PlusPlus {
    /// The generator with its state taken from the next four words of `seeder`.
    pub fn from_splitmix(seeder: &mut SplitMix64) -> Self {
        Self::from_state([
            seeder.next_u64(),
            seeder.next_u64(),
            seeder.next_u64(),
            seeder.next_u64(),
        ])
    }

    /// The generator with exactly this state, for known-answer tests.
    ///
    /// # Panics
    /// If the state is all zero, the one state the generator never leaves.
    pub fn from_state(s: [u64; 4]) -> Self {
        assert!(s != [0; 4], "xoshiro256++ needs a non-zero state");
        Self { s }
    }

    /// The state, for the sweep kernel's lane streams ([`crate::sweep::lane_noise`]).
    pub(crate) fn state(&self) -> [u64; 4] {
        self.s
    }

    /// One step of the generator from state `s`: the next state and the output. The one
    /// definition of xoshiro256++, for [`Self::next_u64`] and the sweep's eight lane
    /// streams side by side ([`Word`]).
    #[inline(always)]
    pub(crate) fn step<W: Word>(s: [W; 4]) -> ([W; 4], W) {
        let [s0, s1, s2, s3] = s;
        let out = s0.wrapping_add(s3).rotate_left(23).wrapping_add(s0);
        let t = s1 << 17;
        let s2 = s2 ^ s0;
        let s3 = s3 ^ s1;
        let s1 = s1 ^ s2;
        let s0 = s0 ^ s3;
        ([s0, s1, s2 ^ t, s3.rotate_left(45)], out)
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let (next, out) = Self::step(self.s);
        self.s = next;
        out
    }

    /// A uniform deviate on `(-1, 1)` in steps of `2^-52` ([`symmetric_unit`] of the next
    /// word).
    #[inline]
    pub(crate) fn symmetric_unit(&mut self) -> f64 {
        symmetric_unit(self.next_u64())
    }
}

/// The uniform deviate of the word `bits` on `(-1, 1)` in steps of `2^-52`: its top 53 bits
/// as an integer `k`, then `(k - 2^52) 2^-52`, exact in f64 (no rounding anywhere). `-1`
/// itself can come out; the polar method rejects it with the rest of the square's corners.
///
/// `k` is converted by its two halves, each through the bits of a float (`2^52 + lo` and
/// `2^84 + hi 2^32` are floats whose mantissa is the half): `(hi 2^32 - 2^52) + lo` is
/// then exact, as each partial result is an integer below `2^53` in magnitude. This is
/// `(k - 2^52) as f64` without an integer-to-float instruction, which AVX2 lacks for 64-bit
/// integers, so the sweep's lane streams run it in vector registers.
#[inline(always)]
pub(crate) fn symmetric_unit<W: Word>(bits: W) -> W::Float {
    const LOW: u64 = 0x4330_0000_0000_0000; // 2^52
    const HIGH: u64 = 0x4530_0000_0000_0000; // 2^84
    const TWO_52: f64 = f64::from_bits(LOW);
    const TWO_84_PLUS_52: f64 = f64::from_bits(HIGH | 1 << 20); // 2^84 + 2^20 2^32
    let k = bits >> 11;
    let hi = (W::splat_word(HIGH) | (k >> 32)).float_from_bits() - TWO_84_PLUS_52; // hi 2^32 - 2^52
    let lo = (W::splat_word(LOW) | (k & W::splat_word(0xffff_ffff))).float_from_bits() - TWO_52; // lo
    (hi + lo) * f64::EPSILON // EPSILON = 2^-52
}

/// Whether the polar method keeps the point with `s = u^2 + w^2`: inside the unit disc and
/// not its centre (then `s >= 2^-104`, so [`ln`] stays on normal numbers).
#[inline(always)]
pub(crate) fn polar_accepts<R: Real>(s: R) -> R::Mask {
    s.lt(R::splat(1.0)) & s.gt(R::splat(0.0))
}

/// The polar method's factor `f = sqrt(-2 ln s / s)`: the point `(u, w)` gives the normals
/// `u f, w f`.
#[inline(always)]
pub(crate) fn polar_factor(s: f64) -> f64 {
    (-2.0 * ln(s) / s).sqrt()
}

/// Standard normal deviates by Marsaglia's polar method (Marsaglia & Bray 1964): a point
/// `(u, w)` uniform in the unit disc gives two independent normals
/// `u f, w f` with `f = sqrt(-2 ln s / s)`, `s = u^2 + w^2`. Points outside the disc (a
/// fraction `1 - pi/4`) are drawn again. The second normal is kept for the next call, so
/// the `k`-th call always returns the `k`-th normal of the stream, whoever calls.
#[derive(Debug, Clone, PartialEq)]
pub struct Gaussian {
    rng: Xoshiro256PlusPlus,
    spare: Option<f64>,
}

impl Gaussian {
    /// Normals drawn from `rng`.
    pub fn new(rng: Xoshiro256PlusPlus) -> Self {
        Self { rng, spare: None }
    }

    /// The next standard normal deviate (mean 0, variance 1).
    #[inline]
    pub fn next_normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        loop {
            let u = self.rng.symmetric_unit();
            let w = self.rng.symmetric_unit();
            let s = u * u + w * w;
            if polar_accepts(s) {
                let f = polar_factor(s);
                self.spare = Some(w * f);
                return u * f;
            }
        }
    }
}

/// `1 / (2k + 1)` for `k = 1..=10`: the atanh series of [`ln`]. Ten terms reach 2^-53:
/// with `|z| <= (sqrt 2 - 1) / (sqrt 2 + 1)`, `z^2 <= 0.0295`, and the first term left
/// out, `z^22 / 23`, is below `1e-17` of `z`.
const ATANH_SERIES: [f64; 10] = {
    let mut c = [0.0; 10];
    let mut k = 0;
    while k < 10 {
        c[k] = 1.0 / (2 * k + 3) as f64;
        k += 1;
    }
    c
};

/// The natural logarithm of a positive normal `x`, from `+ - * /` alone, so that it is
/// the same to the last bit on every IEEE 754 platform (see the module's notes); within a
/// few ulps of the correctly rounded value (tested against `f64::ln`).
///
/// `x = 2^e m` with `m` in `[sqrt(1/2), sqrt(2))`, so `ln x = e ln 2 + ln m` and
/// `ln m = 2 atanh z = 2 (z + z^3/3 + z^5/5 + ...)` with `z = (m - 1) / (m + 1)`, `|z| <
/// 0.172`. `m - 1` is exact (Sterbenz) and `m`, `e` come from the bits, exactly.
#[inline]
pub(crate) fn ln(x: f64) -> f64 {
    debug_assert!(
        x.is_normal() && x > 0.0,
        "ln is for positive normal numbers"
    );
    const MANTISSA: u64 = (1 << 52) - 1;
    const ONE_BITS: u64 = 0x3ff0_0000_0000_0000;
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i32 - 1023;
    let mut m = f64::from_bits((bits & MANTISSA) | ONE_BITS); // in [1, 2)
    if m >= std::f64::consts::SQRT_2 {
        m *= 0.5; // exact
        e += 1;
    }
    let z = (m - 1.0) / (m + 1.0);
    let z2 = z * z;
    let mut series = 0.0;
    for c in ATANH_SERIES.iter().rev() {
        series = series * z2 + c;
    }
    let ln_m = 2.0 * z + 2.0 * z * z2 * series;
    f64::from(e) * std::f64::consts::LN_2 + ln_m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_its_reference_output() {
        // The first outputs of the reference splitmix64.c from seed 0 (published, e.g. in
        // the test suites of several independent ports).
        let mut g = SplitMix64::new(0);
        for want in [
            0xe220_a839_7b1d_cdaf,
            0x6e78_9e6a_a1b9_65f4,
            0x06c4_5d18_8009_454f,
            0xf88b_b8a8_724c_81ec,
            0x1b39_896a_51a8_749b,
        ] {
            assert_eq!(g.next_u64(), want);
        }
    }

    #[test]
    fn xoshiro256plusplus_matches_its_reference_output() {
        // The authors' xoshiro256plusplus.c from the state {1, 2, 3, 4}; the first two
        // follow by hand: rotl(1 + 4, 23) + 1 = 5 * 2^23 + 1 = 41943041.
        let mut g = Xoshiro256PlusPlus::from_state([1, 2, 3, 4]);
        for want in [
            41_943_041,
            58_720_359,
            3_588_806_011_781_223,
            3_591_011_842_654_386,
            9_228_616_714_210_784_205,
            9_973_669_472_204_895_162,
            14_011_001_112_246_962_877,
            12_406_186_145_184_390_807,
            15_849_039_046_786_891_736,
            10_450_023_813_501_588_000,
        ] {
            assert_eq!(g.next_u64(), want);
        }
    }

    #[test]
    fn symmetric_unit_is_the_integer_conversion() {
        // The two halves' conversion against `(k - 2^52) as f64 2^-52` on the edges of
        // k (0, 2^52 - 1, 2^52, 2^52 + 1, 2^53 - 1, a carry across the halves) and on
        // random words.
        let reference = |bits: u64| ((bits >> 11) as i64 - (1 << 52)) as f64 * f64::EPSILON;
        let mut g = Xoshiro256PlusPlus::from_state([11, 12, 13, 14]);
        let edges = [
            0,
            (1 << 52) - 1,
            1 << 52,
            (1 << 52) + 1,
            (1 << 53) - 1,
            0xffff_ffff,
        ]
        .map(|k: u64| k << 11);
        for bits in edges.into_iter().chain((0..100_000).map(|_| g.next_u64())) {
            assert_eq!(
                symmetric_unit(bits).to_bits(),
                reference(bits).to_bits(),
                "{bits:#x}"
            );
        }
    }

    #[test]
    fn symmetric_unit_covers_minus_one_to_one_exactly() {
        // The state {0, 0, 0, 1} first outputs 2^23, whose top 53 bits are k = 2^12:
        // (2^12 - 2^52) 2^-52 = -1 + 2^-40.
        let mut small = Xoshiro256PlusPlus::from_state([0, 0, 0, 1]);
        assert_eq!(small.symmetric_unit(), -1.0 + 2f64.powi(-40));
        let mut g = Xoshiro256PlusPlus::from_state([1, 2, 3, 4]);
        for _ in 0..10_000 {
            let u = g.symmetric_unit();
            assert!((-1.0..1.0).contains(&u));
            assert_eq!((u / f64::EPSILON).fract(), 0.0, "a multiple of 2^-52");
        }
    }

    #[test]
    fn ln_agrees_with_the_platform_ln_to_a_few_ulps() {
        // Log-uniform arguments over the polar method's whole range (2^-104, 1) and
        // beyond, plus the edges of the reduction. The bound, 2 eps |ln x|, is 2 to 4
        // ulps: one rounding each in z, the series, the sum and the constant ln 2.
        let mut g = Xoshiro256PlusPlus::from_state([5, 6, 7, 8]);
        let mut worst: f64 = 0.0;
        let mut check = |x: f64| {
            let (ours, platform) = (ln(x), x.ln());
            let err = (ours - platform).abs() / (f64::EPSILON * platform.abs());
            assert!(
                err <= 2.0 || ours == platform,
                "ln({x:e}) = {ours:e}, platform {platform:e}"
            );
            if ours != platform {
                worst = worst.max(err);
            }
        };
        for _ in 0..200_000 {
            let exponent = -110.0 + 120.0 * (g.next_u64() >> 11) as f64 * 2f64.powi(-53);
            check(2f64.powf(exponent));
        }
        for x in [
            1.0,
            2.0,
            0.5,
            std::f64::consts::SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
            1.0 - f64::EPSILON,
            1.0 + f64::EPSILON,
            f64::MIN_POSITIVE,
            f64::MAX,
            2f64.powi(-104),
        ] {
            check(x);
        }
        assert_eq!(ln(1.0), 0.0);
        eprintln!("ln: worst error {worst:.2} eps |ln x| over 2e5 arguments");
    }

    #[test]
    fn the_spare_normal_is_served_before_a_new_pair() {
        let rng = Xoshiro256PlusPlus::from_splitmix(&mut SplitMix64::new(9));
        let mut a = Gaussian::new(rng.clone());
        let mut b = Gaussian::new(rng);
        let first: Vec<f64> = (0..6).map(|_| a.next_normal()).collect();
        // A clone taken mid-pair continues identically.
        let _ = b.next_normal();
        let mut c = b.clone();
        assert_eq!(b.next_normal().to_bits(), first[1].to_bits());
        assert_eq!(c.next_normal().to_bits(), first[1].to_bits());
        assert!(first.iter().all(|z| z.is_finite()));
    }
}
