//! The number types the stages are written over: `f64` for the scalar paths and [`F64x8`],
//! eight scenarios side by side, for the sweep kernel ([`crate::sweep::kernel`]). Every
//! equation of the plant, the detector and the decision stage's linear part is written
//! once, generic over [`Real`], and runs on both.
//!
//! Why the lanes give the scalar bits: IEEE 754 `+ - * / sqrt` are correctly rounded in
//! every lane of every instruction set, Rust never fuses `a * b + c` into an FMA on its
//! own, and every [`F64x8`] operation is the `f64` operation lane by lane, in the order the
//! generic code writes it. So the baseline (SSE2), AVX2 and AVX-512F builds of one generic
//! function agree with the scalar path bit for bit (`tests/sweep.rs`). An [`F64x8`] is
//! passed and returned by value and every operation is `#[inline(always)]`, so inside a
//! `#[target_feature]` function (the kernel's runtime dispatch) the lanes compile to that
//! level's vector instructions and stay in registers. The `wide` crate would not do here:
//! it picks its backend when it is compiled, not at run time.

use std::fmt::Debug;
use std::ops::{Add, BitAnd, BitOr, BitXor, Div, Index, IndexMut, Mul, Neg, Not, Shl, Shr, Sub};

/// Scenarios per lane group: one AVX-512 register of `f64`, two of AVX2.
pub const LANES: usize = 8;

/// The arithmetic the stages use: `f64`, or eight of them ([`F64x8`]). Constants enter
/// through [`Real::splat`], so that a scalar operand keeps its place in each operation
/// (IEEE results do not depend on the operand order of `+` and `*`, but NaN payloads do).
pub trait Real:
    Copy
    + Debug
    + PartialEq
    + Default
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    /// The outcome of a comparison: `bool`, or one per lane.
    type Mask: Copy + Debug + BitAnd<Output = Self::Mask>;
    /// Lanes in a value (1 for `f64`).
    const WIDTH: usize;
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// Lane `l` is `f(l)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// `|x|`.
    fn abs(self) -> Self;
    /// `f64::max` per lane (a NaN operand gives the other).
    fn max(self, other: Self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// `f64::round_ties_even` per lane (one instruction from SSE4.1 on).
    fn round_ties_even(self) -> Self;
    /// `f64::powi` per lane (a library call: see [`crate::model::bouc_wen`]).
    fn powi(self, k: i32) -> Self;
    /// `f64::powf` per lane (a library call).
    fn powf(self, e: f64) -> Self;
    /// `self > other`.
    fn gt(self, other: Self) -> Self::Mask;
    /// `self >= other`.
    fn ge(self, other: Self) -> Self::Mask;
    /// `self < other`.
    fn lt(self, other: Self) -> Self::Mask;
    /// `self <= other`.
    fn le(self, other: Self) -> Self::Mask;
    /// `self != other`.
    fn ne(self, other: Self) -> Self::Mask;
    /// Whether finite.
    fn is_finite(self) -> Self::Mask;
    /// `if mask { a } else { b }`, per lane.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
}

impl Real for f64 {
    type Mask = bool;
    const WIDTH: usize = 1;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn round_ties_even(self) -> Self {
        f64::round_ties_even(self)
    }
    #[inline(always)]
    fn powi(self, k: i32) -> Self {
        f64::powi(self, k)
    }
    #[inline(always)]
    fn powf(self, e: f64) -> Self {
        f64::powf(self, e)
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn ge(self, other: Self) -> bool {
        self >= other
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn ne(self, other: Self) -> bool {
        self != other
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn select(mask: bool, a: Self, b: Self) -> Self {
        if mask {
            a
        } else {
            b
        }
    }
}

/// Eight `f64`, one per scenario, aligned to a cache line (one AVX-512 register).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(64))]
pub struct F64x8(pub [f64; LANES]);

/// Eight comparison outcomes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Mask8(pub [bool; LANES]);

/// `[f(0), .., f(7)]` for an expression of the lane index, as a plain loop (no closure:
/// inside a `target_feature` function a closure may stay an out-of-line call).
macro_rules! each {
    ($t:ident, |$l:ident| $body:expr) => {{
        let mut out = $t::default();
        for $l in 0..LANES {
            out.0[$l] = $body;
        }
        out
    }};
}

macro_rules! lane_binop {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F64x8 {
            type Output = F64x8;
            #[inline(always)]
            fn $method(self, o: F64x8) -> F64x8 {
                each!(F64x8, |l| self.0[l] $op o.0[l])
            }
        }
        impl $trait<f64> for F64x8 {
            type Output = F64x8;
            #[inline(always)]
            fn $method(self, o: f64) -> F64x8 {
                each!(F64x8, |l| self.0[l] $op o)
            }
        }
    };
}

lane_binop!(Add, add, +);
lane_binop!(Sub, sub, -);
lane_binop!(Mul, mul, *);
lane_binop!(Div, div, /);

impl Neg for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn neg(self) -> F64x8 {
        each!(F64x8, |l| -self.0[l])
    }
}

impl BitAnd for Mask8 {
    type Output = Mask8;
    #[inline(always)]
    fn bitand(self, o: Mask8) -> Mask8 {
        each!(Mask8, |l| self.0[l] & o.0[l])
    }
}

impl Index<usize> for F64x8 {
    type Output = f64;
    #[inline(always)]
    fn index(&self, l: usize) -> &f64 {
        &self.0[l]
    }
}

impl IndexMut<usize> for F64x8 {
    #[inline(always)]
    fn index_mut(&mut self, l: usize) -> &mut f64 {
        &mut self.0[l]
    }
}

impl Real for F64x8 {
    type Mask = Mask8;
    const WIDTH: usize = LANES;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F64x8([x; LANES])
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        each!(F64x8, |l| f(l))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        each!(F64x8, |l| self.0[l].abs())
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        each!(F64x8, |l| self.0[l].max(o.0[l]))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        each!(F64x8, |l| self.0[l].sqrt())
    }
    #[inline(always)]
    fn round_ties_even(self) -> Self {
        each!(F64x8, |l| self.0[l].round_ties_even())
    }
    #[inline(always)]
    fn powi(self, k: i32) -> Self {
        each!(F64x8, |l| self.0[l].powi(k))
    }
    #[inline(always)]
    fn powf(self, e: f64) -> Self {
        each!(F64x8, |l| self.0[l].powf(e))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Mask8 {
        each!(Mask8, |l| self.0[l] > o.0[l])
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Mask8 {
        each!(Mask8, |l| self.0[l] >= o.0[l])
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Mask8 {
        each!(Mask8, |l| self.0[l] < o.0[l])
    }
    #[inline(always)]
    fn le(self, o: Self) -> Mask8 {
        each!(Mask8, |l| self.0[l] <= o.0[l])
    }
    #[inline(always)]
    fn ne(self, o: Self) -> Mask8 {
        each!(Mask8, |l| self.0[l] != o.0[l])
    }
    #[inline(always)]
    fn is_finite(self) -> Mask8 {
        each!(Mask8, |l| self.0[l].is_finite())
    }
    #[inline(always)]
    fn select(mask: Mask8, a: Self, b: Self) -> Self {
        each!(F64x8, |l| if mask.0[l] { a.0[l] } else { b.0[l] })
    }
}

/// The integer operations of the noise generator and of the conversion of its words to
/// floats ([`crate::sensors::rng`]): `u64`, or eight of them ([`U64x8`]), so that the
/// scalar streams and the sweep's eight lane streams run one definition.
pub trait Word:
    Copy
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
    + BitXor<Output = Self>
    + Not<Output = Self>
    + Shl<u32, Output = Self>
    + Shr<u32, Output = Self>
{
    /// The floats of the same width.
    type Float: Real;
    /// `x` in every lane.
    fn splat_word(x: u64) -> Self;
    /// `u64::wrapping_add` per lane.
    fn wrapping_add(self, other: Self) -> Self;
    /// `u64::rotate_left` per lane.
    fn rotate_left(self, k: u32) -> Self;
    /// `f64::from_bits` per lane.
    fn float_from_bits(self) -> Self::Float;
}

impl Word for u64 {
    type Float = f64;
    #[inline(always)]
    fn splat_word(x: u64) -> Self {
        x
    }
    #[inline(always)]
    fn wrapping_add(self, other: Self) -> Self {
        u64::wrapping_add(self, other)
    }
    #[inline(always)]
    fn rotate_left(self, k: u32) -> Self {
        u64::rotate_left(self, k)
    }
    #[inline(always)]
    fn float_from_bits(self) -> f64 {
        f64::from_bits(self)
    }
}

/// Eight `u64`, one per scenario (the lane streams' generator state).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[repr(C, align(64))]
pub struct U64x8(pub [u64; LANES]);

macro_rules! word_binop {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for U64x8 {
            type Output = U64x8;
            #[inline(always)]
            fn $method(self, o: U64x8) -> U64x8 {
                each!(U64x8, |l| self.0[l] $op o.0[l])
            }
        }
    };
}

word_binop!(BitAnd, bitand, &);
word_binop!(BitOr, bitor, |);
word_binop!(BitXor, bitxor, ^);

impl Not for U64x8 {
    type Output = U64x8;
    #[inline(always)]
    fn not(self) -> U64x8 {
        each!(U64x8, |l| !self.0[l])
    }
}

impl Shl<u32> for U64x8 {
    type Output = U64x8;
    #[inline(always)]
    fn shl(self, k: u32) -> U64x8 {
        each!(U64x8, |l| self.0[l] << k)
    }
}

impl Shr<u32> for U64x8 {
    type Output = U64x8;
    #[inline(always)]
    fn shr(self, k: u32) -> U64x8 {
        each!(U64x8, |l| self.0[l] >> k)
    }
}

impl Word for U64x8 {
    type Float = F64x8;
    #[inline(always)]
    fn splat_word(x: u64) -> Self {
        U64x8([x; LANES])
    }
    #[inline(always)]
    fn wrapping_add(self, o: Self) -> Self {
        each!(U64x8, |l| self.0[l].wrapping_add(o.0[l]))
    }
    #[inline(always)]
    fn rotate_left(self, k: u32) -> Self {
        // Two shifts and an or, with the right shift's count hidden from the optimiser:
        // seen as a rotation, it is costed as AVX2's missing 64-bit rotate instruction and
        // left in scalar registers, lane by lane.
        let right = std::hint::black_box(64 - k);
        each!(U64x8, |l| (self.0[l] << k) | (self.0[l] >> right))
    }
    #[inline(always)]
    fn float_from_bits(self) -> F64x8 {
        each!(F64x8, |l| f64::from_bits(self.0[l]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_lane_is_the_scalar_operation() {
        // Opaque to the compiler: constant folding makes other NaN bits than the
        // processor does (lane 5's 0/0), and the processor is what the kernel runs on.
        let a = std::hint::black_box(F64x8([1.5, -2.0, 0.0, f64::NAN, 3.0, -0.0, 1e300, 7.0]));
        let b = std::hint::black_box(F64x8([
            0.5,
            4.0,
            -1.0,
            1.0,
            f64::INFINITY,
            0.0,
            1e300,
            -7.0,
        ]));
        let bits = |x: F64x8| x.0.map(f64::to_bits);
        for l in 0..LANES {
            let (x, y) = std::hint::black_box((a.0[l], b.0[l]));
            assert_eq!(bits(a + b)[l], (x + y).to_bits());
            assert_eq!(bits(a - b)[l], (x - y).to_bits());
            assert_eq!(bits(a * b)[l], (x * y).to_bits());
            assert_eq!(bits(a / b)[l], (x / y).to_bits());
            assert_eq!(bits(Real::max(a, b))[l], x.max(y).to_bits());
            assert_eq!(bits(Real::sqrt(a.abs()))[l], x.abs().sqrt().to_bits());
            assert_eq!(bits(a.powi(3))[l], x.powi(3).to_bits());
            assert_eq!(
                bits((a * 0.5).round_ties_even())[l],
                (x * 0.5).round_ties_even().to_bits()
            );
            assert_eq!(a.gt(b).0[l], x > y);
            let (p, q) = (U64x8(a.0.map(f64::to_bits)), U64x8(b.0.map(f64::to_bits)));
            let (i, j) = (x.to_bits(), y.to_bits());
            assert_eq!(p.wrapping_add(q).0[l], i.wrapping_add(j));
            assert_eq!(Word::rotate_left(p, 23).0[l], i.rotate_left(23));
            assert_eq!(
                (!p ^ (q << 17) | (p >> 11) & q).0[l],
                !i ^ (j << 17) | (i >> 11) & j
            );
            assert_eq!(a.ne(b).0[l], x != y);
            assert_eq!(a.is_finite().0[l], x.is_finite());
            assert_eq!(
                bits(F64x8::select(a.ge(b), a, b))[l],
                if x >= y { x } else { y }.to_bits()
            );
        }
    }
}
