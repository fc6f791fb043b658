//! Model parameters of the base-isolated structure (docs/method.md §1) and the detector's design
//! gains (§3-5), with their admissible ranges.

use serde::{Deserialize, Serialize};

use crate::error::{check_param, Error, Result};

/// Physical parameters of the base-isolated structure, eqs (1)-(3).
///
/// `m x'' + c x' + Phi = f`, `Phi = alpha0 kappa x + (1 - alpha0) D kappa w`,
/// `w' = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IsolatorParams {
    /// Isolated mass `m` [kg], > 0.
    pub m: f64,
    /// Viscous damping `c` [N s/m], >= 0.
    pub c: f64,
    /// Pre-yield stiffness `kappa` [N/m], > 0.
    pub kappa: f64,
    /// Post- to pre-yield stiffness ratio `alpha0` [-], in (0, 1).
    pub alpha0: f64,
    /// Yield displacement `D` [m], > 0.
    pub d: f64,
    /// Bouc-Wen `A` [-], > 0.
    pub a: f64,
    /// Bouc-Wen `beta0` [-]; `beta0 + lam > 0`.
    pub beta0: f64,
    /// Bouc-Wen `lambda` [-]; `beta0 + lam > 0`.
    pub lam: f64,
    /// Bouc-Wen exponent `n` [-], >= 1.
    pub n: f64,
}

impl Default for IsolatorParams {
    /// The paper's nominal values (Section 4).
    fn default() -> Self {
        Self {
            m: 156e3,
            c: 2e4,
            kappa: 6e6,
            alpha0: 0.6,
            d: 0.6,
            a: 1.0,
            beta0: 0.1,
            lam: 0.5,
            n: 3.0,
        }
    }
}

impl IsolatorParams {
    /// Checks every range of docs/method.md §1, including the Bouc-Wen bounded class of
    /// Ikhouane, Manosa & Rodellar (2007): `A > 0` and `beta0 + lam > 0`.
    pub fn validate(&self) -> Result<()> {
        check_param("m", self.m, |v| v > 0.0, "> 0")?;
        check_param("c", self.c, |v| v >= 0.0, ">= 0")?;
        check_param("kappa", self.kappa, |v| v > 0.0, "> 0")?;
        check_param("alpha0", self.alpha0, |v| v > 0.0 && v < 1.0, "in (0, 1)")?;
        check_param("D", self.d, |v| v > 0.0, "> 0")?;
        check_param("A", self.a, |v| v > 0.0, "> 0 (Bouc-Wen bounded class)")?;
        check_param("beta0", self.beta0, |_| true, "a real number")?;
        check_param("lam", self.lam, |_| true, "a real number")?;
        check_param("n", self.n, |v| v >= 1.0, ">= 1")?;
        // The products the equations use must be representable too (eq 2's coefficients).
        for (name, value) in [
            ("alpha0 kappa", self.elastic_stiffness()),
            ("(1 - alpha0) D kappa", self.hysteretic_force()),
            ("A / D", self.a / self.d),
            ("c / m", self.c / self.m),
        ] {
            if !value.is_finite() {
                return Err(Error::Parameter {
                    name,
                    value,
                    bound: "finite (the parameters' product overflows f64)".into(),
                });
            }
        }
        let sum = self.beta0 + self.lam;
        if sum <= 0.0 {
            return Err(Error::Parameter {
                name: "beta0 + lam",
                value: sum,
                bound: "> 0 (Bouc-Wen bounded class, Ikhouane et al. 2007: otherwise w is \
                        unbounded)"
                    .into(),
            });
        }
        Ok(())
    }

    /// `w0 = (A / (beta0 + lam))^(1/n)`: the bound that `|w|` approaches at large amplitude.
    pub fn w0(&self) -> f64 {
        (self.a / (self.beta0 + self.lam)).powf(1.0 / self.n)
    }

    /// `w1 = (A / (lam - beta0))^(1/n)` when `beta0 < lam`: `w` stays bounded only while
    /// `|w(0)| <= w1`. `None` when `beta0 >= lam` (bounded for every `w(0)`).
    pub fn w1(&self) -> Option<f64> {
        (self.beta0 < self.lam).then(|| (self.a / (self.lam - self.beta0)).powf(1.0 / self.n))
    }

    /// Initial-stiffness of the isolator in the linear limit (`w ≈ A x / D`):
    /// `kappa (alpha0 + (1 - alpha0) A)` [N/m].
    pub fn small_amplitude_stiffness(&self) -> f64 {
        self.kappa * (self.alpha0 + (1.0 - self.alpha0) * self.a)
    }

    /// Elastic coefficient of `x` in `Phi`: `alpha0 kappa` [N/m].
    pub(crate) fn elastic_stiffness(&self) -> f64 {
        self.alpha0 * self.kappa
    }

    /// Coefficient of `w` in `Phi`: `(1 - alpha0) D kappa` [N].
    pub(crate) fn hysteretic_force(&self) -> f64 {
        (1.0 - self.alpha0) * self.d * self.kappa
    }

    /// Restoring force, eq (2): `Phi = alpha0 kappa x + (1 - alpha0) D kappa w`.
    pub fn restoring_force(&self, x: f64, w: f64) -> f64 {
        self.elastic_stiffness() * x + self.hysteretic_force() * w
    }
}

/// Design gains of the detector: observer gains `k1`, `k2` (eqs 9-10) and residual weight
/// `K` (eq 16).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DetectorGains {
    /// Velocity-error gain `k1` [1/s], > 0.
    pub k1: f64,
    /// Disturbance-error gain `k2` [1/s], > 0.
    pub k2: f64,
    /// Residual weight `K` [-], > 0 (the residual `K (w_hat' - w_h')` is then in 1/s).
    pub k_residual: f64,
}

impl Default for DetectorGains {
    /// The paper's design values: `k1 = k2 = 400`, `K = 45`.
    fn default() -> Self {
        Self {
            k1: 400.0,
            k2: 400.0,
            k_residual: 45.0,
        }
    }
}

impl DetectorGains {
    /// Checks that every gain is finite and positive (Theorem 1 needs `k1, k2 > 0`).
    pub fn validate(&self) -> Result<()> {
        check_param("k1", self.k1, |v| v > 0.0, "> 0")?;
        check_param("k2", self.k2, |v| v > 0.0, "> 0")?;
        check_param("K", self.k_residual, |v| v > 0.0, "> 0")?;
        Ok(())
    }
}

/// Checks a time step [s].
pub(crate) fn check_dt(dt: f64) -> Result<()> {
    check_param("dt", dt, |v| v > 0.0, "> 0")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_bounds_match_paper_md() {
        // docs/method.md §1 quotes w0 = 1.1856 and w1 = 1.3572 to four decimals.
        let p = IsolatorParams::default();
        assert!((p.w0() - 1.1856).abs() < 5e-5);
        assert!((p.w1().unwrap() - 1.3572).abs() < 5e-5);
    }

    #[test]
    fn each_bound_is_enforced_and_named() {
        type Spoil = fn(&mut IsolatorParams);
        let cases: &[(&str, Spoil)] = &[
            ("`m`", |p| p.m = 0.0),
            ("`c`", |p| p.c = -1.0),
            ("`kappa`", |p| p.kappa = f64::NAN),
            ("`alpha0`", |p| p.alpha0 = 1.0),
            ("`D`", |p| p.d = -0.1),
            ("`A`", |p| p.a = 0.0),
            ("`n`", |p| p.n = 0.5),
            ("`beta0 + lam`", |p| p.lam = -0.2),
            ("`beta0`", |p| p.beta0 = f64::INFINITY),
            ("`(1 - alpha0) D kappa`", |p| {
                p.kappa = 1e300;
                p.d = 1e10;
            }),
        ];
        for (name, spoil) in cases {
            let mut p = IsolatorParams::default();
            spoil(&mut p);
            let msg = p.validate().unwrap_err().to_string();
            assert!(msg.contains(name), "{msg} should name {name}");
        }
    }
}
