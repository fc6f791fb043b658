//! The paper's passive isolator as an [`IsolatorModel`]: the Bouc-Wen law (3) with
//! constant parameters and the force split (2). The control input is ignored.

use crate::model::bouc_wen::BoucWen;
use crate::model::params::IsolatorParams;
use crate::sample::Sample;
use crate::stages::IsolatorModel;

/// Bouc-Wen isolator with constant parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoucWenIsolator {
    law: BoucWen,
    /// `alpha0 kappa` [N/m].
    elastic: f64,
    /// `(1 - alpha0) D kappa` [N].
    hysteretic: f64,
    /// `1 / ((1 - alpha0) D kappa)`, for `w_hat` without a division.
    inv_hysteretic: f64,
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

    /// The law and `(alpha0 kappa, (1 - alpha0) D kappa, 1 / that)`, for the lane kernel
    /// ([`crate::sweep::lanes`]), which repeats eqs (2)-(3) lane by lane.
    #[inline]
    pub(crate) fn parts(&self) -> (&BoucWen, [f64; 3]) {
        (
            &self.law,
            [self.elastic, self.hysteretic, self.inv_hysteretic],
        )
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

    /// `w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)`, eq (2) inverted.
    #[inline(always)]
    fn hysteretic_state(&self, y: &Sample) -> f64 {
        (y.phi - self.elastic * y.x) * self.inv_hysteretic
    }

    /// Computed when asked (it is needed once, for the divergence bound), not stored.
    fn w_bound(&self) -> f64 {
        self.law.w0()
    }
}
