//! Sums of products of regression rows over a set of samples, and the least-squares fits
//! of eq (I1) that follow from them: the building block of the GLR stage's sliding
//! windows and its onset-anchored fit.

use crate::decision::integral_regression::IntegralRow;

/// `[n, Σy, Σs, Σd, Σyy, Σys, Σyd, Σss, Σsd, Σdd]` of rows `(y - y_ref, xs, xd)`: `y_ref`
/// keeps the sums of squares of a slowly drifting `Y` free of cancellation.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct RowSums {
    pub(crate) s: [f64; 10],
    pub(crate) y_ref: f64,
}

/// The centred second moments of a window (intercept removed), relative to a baseline:
/// `c_yy`, `c_y = [c_ys, c_yd]`, `c = [c_ss, c_sd, c_dd]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moments {
    pub(crate) yy: f64,
    pub(crate) y: [f64; 2],
    pub(crate) c: [f64; 3],
    pub(crate) n: f64,
}

/// A two-regressor fit: sizes, the sum of squares they explain and `det C`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    pub(crate) theta: [f64; 2],
    pub(crate) explained: f64,
    pub(crate) det: f64,
}

/// Collinearity floor of a fit: `det C` against `c_ss c_dd`, as the forgetting
/// estimator's ([`crate::FaultEstimator`]).
const COLLINEAR: f64 = 1e-9;

impl RowSums {
    /// Empty sums measuring `y` from `y_ref`.
    #[inline(always)]
    pub fn new(y_ref: f64) -> Self {
        Self {
            s: [0.0; 10],
            y_ref,
        }
    }

    /// One row's terms `[1, y, s, d, yy, ys, yd, ss, sd, dd]`, `y` measured from `y_ref`:
    /// computed once per row and kept, so that each window adds and removes them
    /// without recomputing the products (the same bits as computing them per window).
    #[inline(always)]
    pub fn terms(row: &IntegralRow, y_ref: f64) -> [f64; 10] {
        let y = row.y - y_ref;
        let (s, d) = (row.xs, row.xd);
        [1.0, y, s, d, y * y, y * s, y * d, s * s, s * d, d * d]
    }

    /// Adds one row.
    #[inline(always)]
    pub fn add(&mut self, row: &IntegralRow) {
        self.add_terms(&Self::terms(row, self.y_ref));
    }

    /// Adds one row's [`terms`](Self::terms) (measured from this sum's `y_ref`).
    #[inline(always)]
    pub fn add_terms(&mut self, terms: &[f64; 10]) {
        for (t, p) in self.s.iter_mut().zip(terms) {
            *t += p;
        }
    }

    /// Adds one row's terms and removes another's, `(t + added) - removed` per sum (one
    /// pass over the sums, the row added first).
    #[inline(always)]
    pub fn slide(&mut self, added: &[f64; 10], removed: &[f64; 10]) {
        for j in 0..10 {
            self.s[j] = (self.s[j] + added[j]) - removed[j];
        }
    }

    /// Samples in.
    #[inline(always)]
    pub fn count(&self) -> f64 {
        self.s[0]
    }

    /// Mean of `xd^2`: the mean squared velocity over `D^2`.
    #[inline(always)]
    pub fn mean_xd2(&self) -> f64 {
        self.s[9] / self.s[0].max(1.0)
    }

    /// The centred moments of `Y - theta_b . X` (the baseline `theta_b` removed).
    #[inline(always)]
    pub fn moments(&self, baseline: [f64; 2]) -> Moments {
        let t = &self.s;
        let n = t[0].max(1.0);
        let (my, ms, md) = (t[1] / n, t[2] / n, t[3] / n);
        let yy = t[4] - my * t[1];
        let ys = t[5] - my * t[2];
        let yd = t[6] - my * t[3];
        let c = [t[7] - ms * t[2], t[8] - ms * t[3], t[9] - md * t[3]];
        let [b0, b1] = baseline;
        if b0 == 0.0 && b1 == 0.0 {
            // The model's baseline: nothing to remove (the terms below would be zeros).
            return Moments {
                yy,
                y: [ys, yd],
                c,
                n: t[0],
            };
        }
        // y' = y - b0 s - b1 d, centred.
        let cy = [ys - b0 * c[0] - b1 * c[1], yd - b0 * c[1] - b1 * c[2]];
        let yy =
            yy - 2.0 * (b0 * ys + b1 * yd) + b0 * b0 * c[0] + 2.0 * b0 * b1 * c[1] + b1 * b1 * c[2];
        Moments {
            yy,
            y: cy,
            c,
            n: t[0],
        }
    }
}

impl Moments {
    /// The least-squares fit on both regressors, `None` when they are collinear.
    #[inline(always)]
    pub fn fit(&self) -> Option<Fit> {
        let c = self.c;
        let det = c[0] * c[2] - c[1] * c[1];
        if !(det > COLLINEAR * c[0] * c[2]) {
            return None;
        }
        let theta = [
            (c[2] * self.y[0] - c[1] * self.y[1]) / det,
            (c[0] * self.y[1] - c[1] * self.y[0]) / det,
        ];
        Some(Fit {
            theta,
            explained: theta[0] * self.y[0] + theta[1] * self.y[1],
            det,
        })
    }

    /// Sum of squares explained by regressor `k` alone (0 stiffness, 1 damping).
    #[inline(always)]
    pub fn explained_by(&self, k: usize) -> f64 {
        let ckk = if k == 0 { self.c[0] } else { self.c[2] };
        if ckk > 0.0 {
            self.y[k] * self.y[k] / ckk
        } else {
            0.0
        }
    }

    /// `RSS(theta) - RSS(0)`: how much worse the sizes `theta` explain the window than
    /// none (negative: better).
    #[inline(always)]
    pub fn worse_than_none(&self, theta: [f64; 2]) -> f64 {
        let c = self.c;
        -2.0 * (theta[0] * self.y[0] + theta[1] * self.y[1])
            + theta[0] * theta[0] * c[0]
            + 2.0 * theta[0] * theta[1] * c[1]
            + theta[1] * theta[1] * c[2]
    }
}

impl Fit {
    /// `min (theta_hat - theta_0)^T C (theta_hat - theta_0)` over the box
    /// `|theta_0| <= rho` (both sizes): the GLR's explained sum of squares against "no
    /// change larger than `rho`" (an indifference zone), 0 inside the box. The quadratic
    /// is convex, so outside the box its minimum lies on an edge: each edge's 1-D
    /// minimum, clamped to the edge.
    #[inline(always)]
    pub fn beyond(&self, m: &Moments, rho: f64) -> f64 {
        let [ts, td] = self.theta;
        if ts.abs() <= rho && td.abs() <= rho {
            return 0.0;
        }
        let c = m.c;
        let q = |a: f64, b: f64| c[0] * a * a + 2.0 * c[1] * a * b + c[2] * b * b;
        let mut best = f64::INFINITY;
        for edge in [-rho, rho] {
            // theta_0s = edge, theta_0d free: b* = -c_sd a / c_dd.
            let a = ts - edge;
            let t0d = (td + c[1] * a / c[2]).clamp(-rho, rho);
            best = best.min(q(a, td - t0d));
            // theta_0d = edge, theta_0s free.
            let b = td - edge;
            let t0s = (ts + c[1] * b / c[0]).clamp(-rho, rho);
            best = best.min(q(ts - t0s, b));
        }
        best
    }

    /// Standard errors of the sizes for white noise of variance `sigma2`: `sigma2 C^-1`.
    #[inline(always)]
    pub fn stderr(&self, m: &Moments, sigma2: f64) -> [f64; 2] {
        [
            (sigma2 * m.c[2] / self.det).sqrt(),
            (sigma2 * m.c[0] / self.det).sqrt(),
        ]
    }
}
