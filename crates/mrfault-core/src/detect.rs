//! The offline detector: the paper's pipeline over a whole recorded array of measurements,
//! with the spline through every sample.

use crate::error::{check_finite, Error, Result};
use crate::observer::Measurement;
use crate::params::{DetectorGains, IsolatorParams};
use crate::pipeline::Pipeline;
use crate::spline::{not_a_knot_slopes, MIN_SPLINE_SAMPLES};

/// How far a time stamp may stray from the uniform grid, as a fraction of `dt`. Time
/// columns of CSV files are often printed with few decimals (`0.001234` for 1 kHz data
/// carries 1e-6 s of rounding, 1e-3 of dt); anything larger is a real gap or jitter.
pub const TIME_GRID_TOLERANCE: f64 = 1e-3;

/// Every signal of the detector at every sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Detection {
    /// Time [s].
    pub t: Vec<f64>,
    /// Seismic force estimate `f_hat` [N], eq (11).
    pub f_hat: Vec<f64>,
    /// Filtered velocity `y_hat` [m/s].
    pub y_hat: Vec<f64>,
    /// Acceleration estimate `y_hat'` [m/s^2], eq (9).
    pub y_hat_dot: Vec<f64>,
    /// Healthy-model displacement [m].
    pub x_h: Vec<f64>,
    /// Healthy-model velocity [m/s].
    pub y_h: Vec<f64>,
    /// Healthy-model Bouc-Wen variable [-].
    pub w_h: Vec<f64>,
    /// `w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)` [-].
    pub w_hat: Vec<f64>,
    /// Spline derivative of `w_hat` [1/s].
    pub w_hat_dot: Vec<f64>,
    /// Healthy-model rate `w_h'` [1/s], eq (15).
    pub w_h_dot: Vec<f64>,
    /// Residual `r = K (w_hat' - w_h')` [1/s], eq (16).
    pub residual: Vec<f64>,
}

/// Checks that `t` is a uniform increasing grid (within [`TIME_GRID_TOLERANCE`]) and
/// returns its step.
pub fn uniform_step(t: &[f64]) -> Result<f64> {
    check_finite("t", t)?;
    if t.len() < 2 {
        return Err(Error::Input {
            name: "t",
            problem: format!(
                "has {} sample(s), needs at least 2 to define a step",
                t.len()
            ),
        });
    }
    let n = t.len();
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    if !(dt > 0.0) {
        return Err(Error::Input {
            name: "t",
            problem: format!(
                "must be increasing, but t[0] = {} and t[{}] = {}",
                t[0],
                n - 1,
                t[n - 1]
            ),
        });
    }
    for (k, &tk) in t.iter().enumerate() {
        let expected = t[0] + k as f64 * dt;
        if (tk - expected).abs() > TIME_GRID_TOLERANCE * dt {
            return Err(Error::Input {
                name: "t",
                problem: format!(
                    "must be uniformly spaced: t[{k}] = {tk} is {:.3e} s off the grid of step \
                     {dt} s (tolerance {TIME_GRID_TOLERANCE} dt)",
                    tk - expected
                ),
            });
        }
    }
    Ok(dt)
}

/// Checks that `t` is a uniform grid whose step agrees with the stated `dt` (within
/// [`TIME_GRID_TOLERANCE`] of `dt`), for callers that know their sampling rate.
pub fn check_step(t: &[f64], dt: f64) -> Result<f64> {
    crate::params::check_dt(dt)?;
    let step = uniform_step(t)?;
    if (step - dt).abs() > TIME_GRID_TOLERANCE * dt {
        return Err(Error::Input {
            name: "dt",
            problem: format!(
                "= {dt} s disagrees with the step of `t`, {step} s (tolerance {TIME_GRID_TOLERANCE} dt)"
            ),
        });
    }
    Ok(step)
}

/// Runs the paper's detector on measured `x [m], v [m/s], Phi [N]` sampled at times `t`
/// [s] (uniform): observer (9)-(11), healthy model (13)-(15), `w_hat` from eq (2), its
/// derivative from the not-a-knot cubic spline through all samples, and the residual (16).
pub fn detect(
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    params: &IsolatorParams,
    gains: &DetectorGains,
) -> Result<Detection> {
    params.validate()?;
    gains.validate()?;
    let n = t.len();
    for (name, len) in [("x", x.len()), ("v", v.len()), ("phi", phi.len())] {
        if len != n {
            return Err(Error::Input {
                name,
                problem: format!("has length {len}, must match t ({n})"),
            });
        }
    }
    if n < MIN_SPLINE_SAMPLES {
        return Err(Error::Input {
            name: "t",
            problem: format!(
                "has {n} samples, the cubic spline needs at least {MIN_SPLINE_SAMPLES}"
            ),
        });
    }
    let dt = uniform_step(t)?;
    check_finite("x", x)?;
    check_finite("v", v)?;
    check_finite("phi", phi)?;

    let column = || Vec::with_capacity(n);
    let mut out = Detection {
        t: t.to_vec(),
        f_hat: column(),
        y_hat: column(),
        y_hat_dot: column(),
        x_h: column(),
        y_h: column(),
        w_h: column(),
        w_hat: column(),
        w_hat_dot: vec![0.0; n],
        w_h_dot: column(),
        residual: column(),
    };
    let mut pipeline = Pipeline::new(params, gains, dt);
    for k in 0..n {
        let s = pipeline
            .advance(Measurement {
                x: x[k],
                v: v[k],
                phi: phi[k],
            })
            .map_err(|e| match e {
                Error::Diverged { reason, .. } => Error::Diverged { time: t[k], reason },
                other => other,
            })?;
        out.f_hat.push(s.f_hat);
        out.y_hat.push(s.y_hat);
        out.y_hat_dot.push(s.y_hat_dot);
        out.x_h.push(s.x_h);
        out.y_h.push(s.y_h);
        out.w_h.push(s.w_h);
        out.w_hat.push(s.w_hat);
        out.w_h_dot.push(s.w_h_dot);
    }
    // The residual column doubles as the spline's scratch before it is filled.
    out.residual.resize(n, 0.0);
    not_a_knot_slopes(&out.w_hat, dt, &mut out.w_hat_dot, &mut out.residual);
    for k in 0..n {
        out.residual[k] = gains.k_residual * (out.w_hat_dot[k] - out.w_h_dot[k]);
        // (16)
    }
    if let Some(k) = out.residual.iter().position(|r| !r.is_finite()) {
        // Finite inputs so large that f64 arithmetic overflows: as good as divergence.
        return Err(Error::Diverged {
            time: t[k],
            reason: format!("the residual overflowed: inputs near sample {k} are too large"),
        });
    }
    Ok(out)
}
