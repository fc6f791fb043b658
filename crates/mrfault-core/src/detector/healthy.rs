//! The healthy model, eqs (13)-(15): the structure without a fault, driven by the
//! observer's `f_hat` and stabilised towards the measurements by the control law `u`.

use crate::lane::Real;
use crate::model::isolator::BoucWenIsolator;
use crate::model::params::IsolatorParams;
use crate::sample::{Measured, Sample};
use crate::stages::{HealthyModel, IsolatorModel};

/// Healthy-model constants over an isolator model `M`. States: `x_h`, `y_h` (velocity),
/// `w_h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoucWenHealthyModel<M: IsolatorModel = BoucWenIsolator> {
    inv_m: f64,
    c: f64,
    isolator: M,
}

impl BoucWenHealthyModel<BoucWenIsolator> {
    /// The paper's model for validated parameters.
    pub fn new(params: &IsolatorParams) -> Self {
        Self::with_isolator(params, BoucWenIsolator::new(params))
    }
}

impl<M: IsolatorModel> BoucWenHealthyModel<M> {
    /// The model of the structure `params` (mass and damping) on the isolator `isolator`.
    pub fn with_isolator(params: &IsolatorParams, isolator: M) -> Self {
        Self {
            inv_m: 1.0 / params.m,
            c: params.c,
            isolator,
        }
    }

    /// Control law, eq after (15): `u = -(Phi - alpha0 kappa x)/m + ((1-alpha0) D kappa/m) w_h`,
    /// i.e. `-((1-alpha0) D kappa/m) (w - w_h)` written with measured quantities.
    #[inline(always)]
    pub fn control(&self, w_h: f64, y: &Sample) -> f64 {
        let elastic = self.isolator.elastic_stiffness(y.u);
        let hysteretic = self.isolator.hysteretic_force(y.u);
        self.control_of([elastic, hysteretic], w_h, &y.measured())
    }

    /// [`Self::control`] in the number type `T`, with the isolator's coefficients
    /// `[alpha0 kappa, (1 - alpha0) D kappa]` of eq (2).
    #[inline(always)]
    pub(crate) fn control_of<T: Real>(&self, coefficients: [T; 2], w_h: T, y: &Measured<T>) -> T {
        let [elastic, hysteretic] = coefficients;
        (-(y.phi - elastic * y.x) + hysteretic * w_h) * self.inv_m
    }

    /// `y_h'`, eq (14): `f_hat/m - (c/m) y_h - (alpha0 kappa/m) x_h - ((1-alpha0) D kappa/m) w_h + u`,
    /// in the number type `T`, with the isolator's coefficients of eq (2).
    #[inline(always)]
    pub(crate) fn velocity_rate_of<T: Real>(
        &self,
        coefficients: [T; 2],
        s: &[T; 3],
        f_hat: T,
        y: &Measured<T>,
    ) -> T {
        let [x_h, y_h, w_h] = *s;
        let [elastic, hysteretic] = coefficients;
        let u = self.control_of(coefficients, w_h, y);
        (f_hat - T::splat(self.c) * y_h - elastic * x_h - hysteretic * w_h) * self.inv_m + u
    }
}

impl<M: IsolatorModel> HealthyModel for BoucWenHealthyModel<M> {
    type Isolator = M;

    fn isolator(&self) -> &M {
        &self.isolator
    }

    /// `[x_h', y_h', w_h']`, eqs (13)-(15).
    #[inline(always)]
    fn rates(&self, s: &[f64; 3], f_hat: f64, y: &Sample) -> [f64; 3] {
        let coefficients = [
            self.isolator.elastic_stiffness(y.u),
            self.isolator.hysteretic_force(y.u),
        ];
        let y_h_rate = self.velocity_rate_of(coefficients, s, f_hat, &y.measured()); // (14)
        [s[1], y_h_rate, self.hysteresis_rate(s, y)]
    }

    /// `w_h' = (A y_h - beta0 |y_h| |w_h|^(n-1) w_h - lam y_h |w_h|^n) / D`, eq (15): the
    /// model's own velocity drives its hysteresis.
    #[inline(always)]
    fn hysteresis_rate(&self, s: &[f64; 3], y: &Sample) -> f64 {
        self.isolator.hysteresis_rate(s[1], s[2], y.u)
    }
}
