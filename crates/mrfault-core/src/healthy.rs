//! The healthy model, eqs (13)-(15): the structure without a fault, driven by the
//! observer's `f_hat` and stabilised towards the measurements by the control law `u`.

use crate::bouc_wen::BoucWen;
use crate::observer::Measurement;
use crate::params::IsolatorParams;

/// Healthy-model constants. States: `x_h`, `y_h` (velocity), `w_h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HealthyModel {
    inv_m: f64,
    c: f64,
    elastic: f64,
    hysteretic: f64,
    law: BoucWen,
}

impl HealthyModel {
    /// The model for validated parameters.
    pub fn new(params: &IsolatorParams) -> Self {
        Self {
            inv_m: 1.0 / params.m,
            c: params.c,
            elastic: params.elastic_stiffness(),
            hysteretic: params.hysteretic_force(),
            law: BoucWen::new(params),
        }
    }

    /// Control law, eq after (15): `u = -(Phi - alpha0 kappa x)/m + ((1-alpha0) D kappa/m) w_h`,
    /// i.e. `-((1-alpha0) D kappa/m) (w - w_h)` written with measured quantities.
    #[inline(always)]
    pub fn control(&self, w_h: f64, y: &Measurement) -> f64 {
        (-(y.phi - self.elastic * y.x) + self.hysteretic * w_h) * self.inv_m
    }

    /// `[x_h', y_h', w_h']`, eqs (13)-(15).
    #[inline(always)]
    pub fn derivative(
        &self,
        x_h: f64,
        y_h: f64,
        w_h: f64,
        f_hat: f64,
        y: &Measurement,
    ) -> [f64; 3] {
        let u = self.control(w_h, y);
        // (14): f_hat/m - (c/m) y_h - (alpha0 kappa/m) x_h - ((1-alpha0) D kappa/m) w_h + u
        let y_h_rate =
            (f_hat - self.c * y_h - self.elastic * x_h - self.hysteretic * w_h) * self.inv_m + u;
        [y_h, y_h_rate, self.w_rate(y_h, w_h)]
    }

    /// `w_h' = (A y_h - beta0 |y_h| |w_h|^(n-1) w_h - lam y_h |w_h|^n) / D`, eq (15): the
    /// model's own velocity drives its hysteresis.
    #[inline(always)]
    pub fn w_rate(&self, y_h: f64, w_h: f64) -> f64 {
        self.law.rate(y_h, w_h)
    }
}
