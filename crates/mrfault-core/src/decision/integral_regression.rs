//! The fault equation integrated instead of differentiated: one regression row per sample,
//! from measured signals only, with no derivative (docs/decision-stages.md, eq (I1)).
//!
//! The faults enter the Bouc-Wen law additively (eqs 3, 7, 8). On the measured state,
//! `w_hat' = h(v, w_hat) + theta_s v / D + theta_d v' / D` with `h` the healthy rate of eq
//! (3); integrated from any `t - T` to `t` for sizes constant over the interval:
//!
//! ```text
//! (I1)  Y(t) - Y(t - T) = theta_s (x(t) - x(t - T)) / D + theta_d (v(t) - v(t - T)) / D,
//!       Y(t) = w_hat(t) - ∫_0^t h(v, w_hat) ds
//! ```
//!
//! so `Y` regressed on `[1, x / D, v / D]` over a window gives the sizes, the intercept
//! absorbing `Y(t - T)`. The noise of `w_hat` (about 7e-4 per sample with a 1 kN load
//! cell, eq 16) enters `Y` once, white; the integral carries the velocity noise as a
//! random walk of `dt |A| sigma_v / D` per step, far smaller. The integral is the
//! trapezoid rule on the samples.
//!
//! **Instruments.** `w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)` carries the
//! displacement noise of the same sample, `-alpha0 / ((1 - alpha0) D)` times it, so a
//! regressor `x_k / D` is correlated with the noise of `Y_k`: at low excitation the fit
//! explains noise with it (errors in variables; on healthy noisy runs the test statistic's
//! mean was 18 instead of the 2 of its chi-square law). The regressors are therefore the
//! neighbours' mean, `(x_{k-1} + x_{k+1}) / (2 D)` and likewise for `v`, whose noise is
//! independent of `Y_k`'s: the statistic's mean is back at 2.0 (measured, 6 runs). That
//! costs one sample of delay: the row of sample `k - 1` is complete when sample `k` arrives.

use crate::lane::Real;
use crate::model::bouc_wen::BoucWen;

/// One regression row of eq (I1): the integrated signal and the two instruments (in
/// `T`: `f64`, or one row per lane of [`crate::lane::F64x8`] in the sweep).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct IntegralRow<T = f64> {
    /// `Y = w_hat - ∫ h(v, w_hat) dt` [-].
    pub y: T,
    /// Stiffness regressor `x / D` (the neighbours' mean) [-].
    pub xs: T,
    /// Damping regressor `v / D` (the neighbours' mean) [1/s].
    pub xd: T,
}

impl IntegralRow<crate::lane::F64x8> {
    /// Lane `l`'s row.
    #[inline(always)]
    pub(crate) fn lane(&self, l: usize) -> IntegralRow {
        IntegralRow {
            y: self.y[l],
            xs: self.xs[l],
            xd: self.xd[l],
        }
    }
}

/// The evolving state of an [`IntegralRegression`].
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct IntegralState<T = f64> {
    /// Samples taken in.
    pub(crate) seen: u64,
    /// `∫ h dt` up to the last sample.
    pub(crate) integral: T,
    /// The healthy rate at the last sample.
    pub(crate) last_rate: T,
    /// `Y` of the last sample (its row waits for the next sample's instruments).
    pub(crate) last_y: T,
    /// `x`, `v` of the last two samples, newest last.
    pub(crate) x: [T; 2],
    pub(crate) v: [T; 2],
}

/// Builds the rows of eq (I1) sample by sample, allocation-free; in `T` (`f64`, or eight
/// scenarios side by side in the sweep's lanes: the same operations, branch-free, so
/// every lane's row has the scalar row's bits).
#[derive(Debug, Clone, PartialEq)]
pub struct IntegralRegression<T = f64> {
    law: BoucWen<T>,
    inv_d: T,
    half_dt: T,
    pub(crate) state: IntegralState<T>,
}

impl IntegralRegression {
    /// Rows for samples `dt` apart of an isolator with hysteresis law `law` and yield
    /// displacement `d`.
    pub fn new(law: BoucWen, d: f64, dt: f64) -> Self {
        Self::splat(&law, d, dt)
    }
}

impl<T: Real> IntegralRegression<T> {
    /// The rows of [`IntegralRegression::new`] in every lane of `T` (one model, shared).
    pub(crate) fn splat(law: &BoucWen, d: f64, dt: f64) -> Self {
        Self {
            law: BoucWen::splat(law),
            inv_d: T::splat(1.0 / d),
            half_dt: T::splat(0.5 * dt),
            state: IntegralState::default(),
        }
    }

    /// Forgets everything.
    pub fn reset(&mut self) {
        self.state = IntegralState::default();
    }

    /// Takes in one sample's measured `x`, `v` and recovered `w_hat`; returns the row of
    /// the sample before it (none for the first sample).
    #[inline(always)]
    pub fn push(&mut self, x: T, v: T, w_hat: T) -> Option<IntegralRow<T>> {
        let s = &mut self.state;
        let rate = self.law.rate(v, w_hat);
        if s.seen > 0 {
            s.integral = s.integral + self.half_dt * (s.last_rate + rate);
        }
        let y = w_hat - s.integral;
        let half = T::splat(0.5);
        let row = match s.seen {
            0 => None,
            // The first row has no earlier neighbour: the next sample alone.
            1 => Some(IntegralRow {
                y: s.last_y,
                xs: x * self.inv_d,
                xd: v * self.inv_d,
            }),
            _ => Some(IntegralRow {
                y: s.last_y,
                xs: half * (s.x[0] + x) * self.inv_d,
                xd: half * (s.v[0] + v) * self.inv_d,
            }),
        };
        s.x = [s.x[1], x];
        s.v = [s.v[1], v];
        s.last_rate = rate;
        s.last_y = y;
        s.seen += 1;
        row
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::IsolatorParams;

    /// A simulated healthy isolator's rows have a constant `Y` (to the trapezoid rule's
    /// error), and a stiffness fault's `Y` moves by `dA dx / D`.
    #[test]
    fn y_is_constant_when_healthy_and_follows_a_stiffness_fault() {
        let p = IsolatorParams::default();
        let law = BoucWen::new(&p);
        let dt = 1e-3;
        for d_a in [0.0, -0.05] {
            let mut reg = IntegralRegression::new(law, p.d, dt);
            let (mut w, mut rows) = (0.0, Vec::new());
            for k in 0..4000 {
                let t = k as f64 * dt;
                let omega = 2.0 * std::f64::consts::PI * 0.7;
                let x = 0.05 * (omega * t).sin();
                let v = 0.05 * omega * (omega * t).cos();
                if let Some(row) = reg.push(x, v, w) {
                    rows.push((row, x));
                }
                // The plant's own w, RK2 on a fine grid: close to the trapezoid's.
                let rate = |w: f64, v: f64| law.rate(v, w) + d_a * v / p.d;
                let v1 = 0.05 * omega * (omega * (t + dt)).cos();
                let k1 = rate(w, v);
                let k2 = rate(w + dt * k1, v1);
                w += 0.5 * dt * (k1 + k2);
            }
            let (first, last) = (rows[10].0, rows[3900].0);
            let moved = last.y - first.y;
            let expected = d_a * (last.xs - first.xs);
            // RK2 and the trapezoid rule differ by O(dt^2) per period: 1e-5 is generous.
            const TOLERANCE: f64 = 1e-5;
            assert!(
                (moved - expected).abs() < TOLERANCE,
                "dA {d_a}: Y moved {moved}, expected {expected}"
            );
        }
    }
}
