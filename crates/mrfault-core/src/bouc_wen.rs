//! The Bouc-Wen hysteresis law, eq (3) without the fault term.

use crate::params::IsolatorParams;

/// `|w|^(n-1)`, with `powi` when `n` is an integer (the common case, `n = 3` in the paper):
/// `powf` costs several times more and `n` is fixed for the life of a model.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Exponent {
    Integer(i32),
    Real(f64),
}

/// Bouc-Wen rate `w' = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D` for fixed
/// parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoucWen {
    a_over_d: f64,
    beta0_over_d: f64,
    lam_over_d: f64,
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
            Exponent::Integer(nm1 as i32)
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

    /// `w'` for velocity `v` and internal variable `w`, eq (3) with `Delta = 0`.
    #[inline(always)]
    pub fn rate(&self, v: f64, w: f64) -> f64 {
        let abs_w = w.abs();
        // |w|^(n-1); |w|^n is that times |w|, so one power serves both terms.
        let abs_w_nm1 = match self.exponent_minus_one {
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
    fn integer_and_real_paths_agree() {
        let p = IsolatorParams::default();
        let integer = BoucWen::new(&p);
        let real = BoucWen {
            exponent_minus_one: Exponent::Real(p.n - 1.0),
            ..integer
        };
        assert_eq!(integer.exponent_minus_one, Exponent::Integer(2));
        for &(v, w) in &[(0.3, 0.9), (-0.2, -1.1), (0.1, -0.5), (0.0, 1.0)] {
            let (a, b) = (integer.rate(v, w), real.rate(v, w));
            assert!((a - b).abs() <= 1e-14 * a.abs().max(1.0), "{a} vs {b}");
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
