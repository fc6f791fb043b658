//! The Bouc-Wen hysteresis law, eq (3) without the fault term.

use crate::lane::Real;
use crate::model::params::IsolatorParams;

/// How far `|w|` may exceed the largest bound the Bouc-Wen model guarantees before the run
/// is declared divergent. A healthy or stiffness-faulted plant stays below its bound; a
/// damping fault adds `dA v / D`, well under this margin for any physical velocity, while an
/// unstable run grows exponentially and crosses it within a few periods.
pub const DIVERGENCE_FACTOR: f64 = 10.0;

/// How to raise `|w|` to `n - 1`. `n` is fixed for the life of a model and almost always
/// a small integer (`n = 3` in the paper), where plain multiplications beat both `powf`
/// and `powi` (which, with an exponent unknown at compile time, is a library call); the
/// branch on the variant is perfectly predictable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Exponent {
    /// `n = 1`: `|w|^0 = 1`.
    Zero,
    /// `n = 2`.
    One,
    /// `n = 3`.
    Two,
    /// Any other integer `n - 1 >= 3`.
    Integer(i32),
    /// Non-integer `n`.
    Real(f64),
}

/// Bouc-Wen rate `w' = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D` for fixed
/// parameters, in the number type `T` (`f64`, or one law per lane of
/// [`crate::lane::F64x8`], all with one exponent).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoucWen<T = f64> {
    a_over_d: T,
    beta0_over_d: T,
    lam_over_d: T,
    exponent_minus_one: Exponent,
}

/// Largest integer exponent taken on the `powi` path; beyond it `powi`'s repeated squaring
/// loses its edge and `n` that large is not a physical isolator anyway.
const MAX_INTEGER_EXPONENT: f64 = 64.0;

impl BoucWen {
    /// The law for validated `params`.
    pub fn new(params: &IsolatorParams) -> Self {
        let nm1 = params.n - 1.0;
        let exponent_minus_one = if nm1.fract() == 0.0 && nm1 <= MAX_INTEGER_EXPONENT {
            match nm1 as i32 {
                0 => Exponent::Zero,
                1 => Exponent::One,
                2 => Exponent::Two,
                k => Exponent::Integer(k),
            }
        } else {
            Exponent::Real(nm1)
        };
        Self {
            a_over_d: params.a / params.d,
            beta0_over_d: params.beta0 / params.d,
            lam_over_d: params.lam / params.d,
            exponent_minus_one,
        }
    }

    /// `w0 = (A / (beta0 + lam))^(1/n)`, the bound `|w|` approaches (from the stored
    /// ratios, so equal to [`IsolatorParams::w0`] up to rounding).
    pub fn w0(&self) -> f64 {
        let n = 1.0
            + match self.exponent_minus_one {
                Exponent::Zero => 0.0,
                Exponent::One => 1.0,
                Exponent::Two => 2.0,
                Exponent::Integer(k) => f64::from(k),
                Exponent::Real(e) => e,
            };
        (self.a_over_d / (self.beta0_over_d + self.lam_over_d)).powf(1.0 / n)
    }
}

impl<T: Real> BoucWen<T> {
    /// The laws `laws[0..T::WIDTH]` side by side, or `None` if their exponents differ.
    pub(crate) fn gather(laws: &[BoucWen]) -> Option<Self> {
        let exponent_minus_one = laws[0].exponent_minus_one;
        if laws[..T::WIDTH]
            .iter()
            .any(|law| law.exponent_minus_one != exponent_minus_one)
        {
            return None;
        }
        Some(Self {
            a_over_d: T::from_fn(|l| laws[l].a_over_d),
            beta0_over_d: T::from_fn(|l| laws[l].beta0_over_d),
            lam_over_d: T::from_fn(|l| laws[l].lam_over_d),
            exponent_minus_one,
        })
    }

    /// `law` in every lane.
    pub(crate) fn splat(law: &BoucWen) -> Self {
        Self {
            a_over_d: T::splat(law.a_over_d),
            beta0_over_d: T::splat(law.beta0_over_d),
            lam_over_d: T::splat(law.lam_over_d),
            exponent_minus_one: law.exponent_minus_one,
        }
    }

    /// `w'` for velocity `v` and internal variable `w`, eq (3) with `Delta = 0`.
    #[inline(always)]
    pub fn rate(&self, v: T, w: T) -> T {
        let abs_w = w.abs();
        // |w|^(n-1); |w|^n is that times |w|, so one power serves both terms. The
        // exponent's case is a branch, not a select: it is one for every lane (the lanes
        // of a group share `n`), so it is taken once for all of them; `powi` and `powf`
        // are library calls, made lane by lane.
        let abs_w_nm1 = match self.exponent_minus_one {
            Exponent::Zero => T::splat(1.0),
            Exponent::One => abs_w,
            Exponent::Two => abs_w * abs_w,
            Exponent::Integer(k) => abs_w.powi(k),
            Exponent::Real(e) => abs_w.powf(e),
        };
        self.a_over_d * v
            - abs_w_nm1 * (self.beta0_over_d * v.abs() * w + self.lam_over_d * v * abs_w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_fast_path_agrees_with_powf() {
        for (n, path) in [
            (1.0, Exponent::Zero),
            (2.0, Exponent::One),
            (3.0, Exponent::Two),
            (6.0, Exponent::Integer(5)),
            (2.5, Exponent::Real(1.5)),
        ] {
            let p = IsolatorParams {
                n,
                ..IsolatorParams::default()
            };
            let fast = BoucWen::new(&p);
            assert_eq!(fast.exponent_minus_one, path);
            let real = BoucWen {
                exponent_minus_one: Exponent::Real(n - 1.0),
                ..fast
            };
            for &(v, w) in &[
                (0.3, 0.9),
                (-0.2, -1.1),
                (0.1, -0.5),
                (0.0, 1.0),
                (0.4, 0.0),
            ] {
                let (a, b) = (fast.rate(v, w), real.rate(v, w));
                assert!(
                    (a - b).abs() <= 1e-14 * a.abs().max(1.0),
                    "n {n}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn rate_vanishes_at_the_bound_on_loading() {
        // On loading (v > 0, w > 0), w' = (v/D)(A - (beta0 + lam) w^n) = 0 at w = w0.
        let p = IsolatorParams::default();
        let law = BoucWen::new(&p);
        assert!(law.rate(0.5, p.w0()).abs() < 1e-12);
        assert!(law.rate(0.5, 0.0) > 0.0);
    }
}
