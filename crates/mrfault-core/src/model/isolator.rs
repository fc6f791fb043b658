//! The paper's passive isolator as an [`IsolatorModel`]: the Bouc-Wen law (3) with
//! constant parameters and the force split (2). The control input is ignored.

use crate::lane::Real;
use crate::model::bouc_wen::BoucWen;
use crate::model::params::IsolatorParams;
use crate::sample::Sample;
use crate::stages::IsolatorModel;

/// Bouc-Wen isolator with constant parameters, in the number type `T` (`f64`, or one
/// isolator per lane of [`crate::lane::F64x8`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoucWenIsolator<T = f64> {
    law: BoucWen<T>,
    /// `alpha0 kappa` [N/m].
    elastic: T,
    /// `(1 - alpha0) D kappa` [N].
    hysteretic: T,
    /// `1 / ((1 - alpha0) D kappa)`, for `w_hat` without a division.
    inv_hysteretic: T,
}

impl BoucWenIsolator {
    /// The isolator for validated parameters.
    pub fn new(params: &IsolatorParams) -> Self {
        let hysteretic = params.hysteretic_force();
        Self {
            law: BoucWen::new(params),
            elastic: params.elastic_stiffness(),
            hysteretic,
            inv_hysteretic: 1.0 / hysteretic,
        }
    }
}

impl<T: Real> BoucWenIsolator<T> {
    /// The isolators `isolators[0..T::WIDTH]` side by side, or `None` if their Bouc-Wen
    /// exponents differ.
    pub(crate) fn gather(isolators: &[BoucWenIsolator]) -> Option<Self> {
        let laws: Vec<BoucWen> = isolators.iter().map(|i| i.law).collect();
        Some(Self {
            law: BoucWen::gather(&laws)?,
            elastic: T::from_fn(|l| isolators[l].elastic),
            hysteretic: T::from_fn(|l| isolators[l].hysteretic),
            inv_hysteretic: T::from_fn(|l| isolators[l].inv_hysteretic),
        })
    }

    /// The hysteresis law (3).
    #[inline(always)]
    pub(crate) fn law(&self) -> &BoucWen<T> {
        &self.law
    }

    /// `alpha0 kappa` and `(1 - alpha0) D kappa`, the coefficients of eq (2).
    #[inline(always)]
    pub(crate) fn coefficients(&self) -> [T; 2] {
        [self.elastic, self.hysteretic]
    }

    /// `Phi = alpha0 kappa x + (1 - alpha0) D kappa w`, eq (2).
    #[inline(always)]
    pub(crate) fn force(&self, x: T, w: T) -> T {
        self.elastic * x + self.hysteretic * w
    }

    /// `w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)`, eq (2) inverted.
    #[inline(always)]
    pub(crate) fn w_of(&self, x: T, phi: T) -> T {
        (phi - self.elastic * x) * self.inv_hysteretic
    }
}

impl IsolatorModel for BoucWenIsolator {
    #[inline(always)]
    fn hysteresis_rate(&self, v: f64, w: f64, _u: f64) -> f64 {
        self.law.rate(v, w)
    }

    #[inline(always)]
    fn elastic_stiffness(&self, _u: f64) -> f64 {
        self.elastic
    }

    #[inline(always)]
    fn hysteretic_force(&self, _u: f64) -> f64 {
        self.hysteretic
    }

    #[inline(always)]
    fn restoring_force(&self, x: f64, _v: f64, w: f64, _u: f64) -> f64 {
        self.force(x, w)
    }

    #[inline(always)]
    fn hysteretic_state(&self, y: &Sample) -> f64 {
        self.w_of(y.x, y.phi)
    }

    /// Computed when asked (it is needed once, for the divergence bound), not stored.
    fn w_bound(&self) -> f64 {
        self.law.w0()
    }
}
