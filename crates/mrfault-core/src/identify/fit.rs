//! Commissioning calibration: the isolator's Bouc-Wen parameters fitted to a healthy record
//! of measured `t, x, v, Phi` (docs/identification.md).
//!
//! Given the measured displacement and velocity, eq (3) driven by the measured `v` (the
//! cubic spline through its samples, one RK4 step per sample: see [`velocity_midpoints`])
//! yields the Bouc-Wen variable `w`, and eq (2)
//! the predicted restoring force. The free parameters minimise the squared force error by
//! Levenberg-Marquardt; the Jacobian comes from the forward sensitivities `dw/dtheta`,
//! integrated alongside `w` in the same RK4 step, so that one pass over the record costs
//! O(N p) and gives the residual, `J^T J` and `J^T r` exactly (to RK4's accuracy).
//!
//! # What x, v and Phi can identify
//!
//! `m` and `c` do not enter eqs (2)-(3) at all: they are not identifiable from `x, v, Phi`
//! and must stay fixed (they matter to the detector's observer, eqs 9-10). Among the other
//! seven, eqs (2)-(3) are invariant under a two-parameter group: with `q, s > 0`,
//!
//! ```text
//! D -> q D,  A -> q A / s,  beta0 -> q s^(n-1) beta0,  lam -> q s^(n-1) lam,
//! alpha0 kappa unchanged,   (1 - alpha0) kappa -> s (1 - alpha0) kappa / q,   (w -> w / s)
//! ```
//!
//! so two of them must be pinned. The default pins `D` and `A` at their design values
//! (with `n`, which is poorly identifiable): what remains, `kappa, alpha0, beta0, lam`, is
//! identifiable from a record that makes the hysteresis yield. A `fixed` set that leaves a
//! direction of the group free is refused ([`check_normalisation`]).

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::detector::spline::{not_a_knot_slopes, MIN_SPLINE_SAMPLES};
use crate::error::{check_finite, check_param, Error, Result};
use crate::model::params::IsolatorParams;
use crate::offline::detect::uniform_step;

/// One parameter of [`IsolatorParams`], by its public name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Param {
    /// Isolated mass `m` (never identifiable from `x, v, Phi`).
    M,
    /// Viscous damping `c` (never identifiable from `x, v, Phi`).
    C,
    /// Pre-yield stiffness `kappa`.
    Kappa,
    /// Stiffness ratio `alpha0`.
    Alpha0,
    /// Yield displacement `D`.
    D,
    /// Bouc-Wen `A`.
    A,
    /// Bouc-Wen `beta0`.
    Beta0,
    /// Bouc-Wen `lambda`.
    Lam,
    /// Bouc-Wen exponent `n`.
    N,
}

impl Param {
    /// Every parameter, in the order of [`IsolatorParams`]' fields.
    pub const ALL: [Param; 9] = [
        Param::M,
        Param::C,
        Param::Kappa,
        Param::Alpha0,
        Param::D,
        Param::A,
        Param::Beta0,
        Param::Lam,
        Param::N,
    ];

    /// The public name (`m`, `c`, `kappa`, `alpha0`, `D`, `A`, `beta0`, `lam`, `n`).
    pub fn name(self) -> &'static str {
        match self {
            Param::M => "m",
            Param::C => "c",
            Param::Kappa => "kappa",
            Param::Alpha0 => "alpha0",
            Param::D => "D",
            Param::A => "A",
            Param::Beta0 => "beta0",
            Param::Lam => "lam",
            Param::N => "n",
        }
    }

    /// The parameter of that public name, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// Its value in `params`.
    pub fn get(self, params: &IsolatorParams) -> f64 {
        match self {
            Param::M => params.m,
            Param::C => params.c,
            Param::Kappa => params.kappa,
            Param::Alpha0 => params.alpha0,
            Param::D => params.d,
            Param::A => params.a,
            Param::Beta0 => params.beta0,
            Param::Lam => params.lam,
            Param::N => params.n,
        }
    }

    /// Sets its value in `params`.
    pub fn set(self, params: &mut IsolatorParams, value: f64) {
        match self {
            Param::M => params.m = value,
            Param::C => params.c = value,
            Param::Kappa => params.kappa = value,
            Param::Alpha0 => params.alpha0 = value,
            Param::D => params.d = value,
            Param::A => params.a = value,
            Param::Beta0 => params.beta0 = value,
            Param::Lam => params.lam = value,
            Param::N => params.n = value,
        }
    }
}

/// The parameters kept at their initial (design) values by default: `m` and `c` (not in
/// eqs 2-3), `D` and `A` (the normalisation that removes the Bouc-Wen redundancy) and `n`
/// (poorly identifiable, and an integer `n` keeps the detector on its fast path).
pub const DEFAULT_FIXED: [Param; 5] = [Param::M, Param::C, Param::D, Param::A, Param::N];

/// Most free parameters a fit can have: the seven of eqs (2)-(3).
pub const MAX_FREE: usize = 7;

/// Below this share of the Bouc-Wen bound, `max |w| / w0`, the record is reported as too
/// weak to identify the hysteresis. The Bouc-Wen terms remove about `(|w| / w0)^n` of the
/// linear rate `A v / D`; at 0.25 (n = 3) that is 1.6 % at the largest excursion and far
/// less on average, which is where, on the test records, the standard errors of `beta0`
/// and `lam` grow beyond 10 % under realistic sensor noise (docs/identification.md).
pub const MIN_EXCITATION: f64 = 0.25;

/// Largest acceptable condition number of `J^T J` normalised to a unit diagonal (the
/// correlation form). Beyond it two free parameters are nearly redundant on this record
/// and their individual values mean little (the force may still be reproduced well).
pub const MAX_CONDITION: f64 = 1e8;

/// Largest acceptable relative standard error of a free parameter.
pub const MAX_RELATIVE_STDERR: f64 = 0.1;

/// Initial Levenberg-Marquardt damping, relative to the diagonal of `J^T J`. Small, so
/// that the first step is nearly Gauss-Newton: `Phi` is linear in `kappa`, and a larger
/// damping shortens that well-determined step and pushes the remainder of the force
/// error into the poorly determined shape parameters, from where the fit needs many
/// iterations to come back (or lands on the bound `beta0 + lam > 0`).
pub const INITIAL_DAMPING: f64 = 1e-9;

/// Eigenvalues of the correlation form of `J^T J` below this fraction of the largest are
/// treated as zero in a step (their directions left unchanged): the accumulation over the
/// record rounds the matrix to about 1e-14 of its largest eigenvalue.
pub const EIGEN_CUTOFF: f64 = 1e-12;

/// Largest acceptable ratio of the fit's rms force error to the sensors' noise floor
/// ([`noise_floor`]). A model that holds leaves the noise and a little more: with the
/// paper's isolator on the eight horizontal records, four noise seeds each (the issue's
/// sensors), 1.02 to 3.2. The excess is what the floor does not count: `w(0)` inverted
/// from one noisy sample of `Phi`, and the velocity's noise integrated by eq (3), which
/// drift on a weakly excited record. A lead-rubber bearing of exponent 10 fitted with the
/// model's 2 leaves 7.3 to 9.6 on the six records that make it yield: the shape is
/// wrong, and no choice of the free parameters hides it. 5 lies between the two; an
/// exponent of 3 against 2 (2.7 to 4.2) is not caught by this test.
pub const MAX_NOISE_RATIO: f64 = 5.0;

/// The sensors' noise as it reaches the force error [N]: white noise of rms `s` has
/// second differences of rms `s sqrt(6)`, while a smooth signal's second differences are
/// `dt^2` times its curvature (4 N for the paper's isolator at 1 kHz), so
/// `sigma^2 = mean((Delta^2 phi)^2) / 6` estimates the load cell's noise, and the same of
/// `x`, times the elastic stiffness `alpha0 kappa`, the LVDT's share of eq (2).
pub fn noise_floor(x: &[f64], phi: &[f64], params: &IsolatorParams) -> f64 {
    fn second_difference_variance(a: &[f64]) -> f64 {
        if a.len() < 3 {
            return 0.0;
        }
        let sum: f64 = a
            .windows(3)
            .map(|w| (w[2] - 2.0 * w[1] + w[0]).powi(2))
            .sum();
        sum / (6.0 * (a.len() - 2) as f64)
    }
    let k_e = params.elastic_stiffness();
    (second_difference_variance(phi) + k_e * k_e * second_difference_variance(x)).sqrt()
}

/// Fewest samples a fit accepts.
pub const MIN_SAMPLES: usize = 16;

/// How the fit is set up.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifySettings {
    /// Parameters kept at their initial values; the others are fitted. Must contain `m`
    /// and `c` and pin the Bouc-Wen scaling ([`check_normalisation`]).
    pub fixed: Vec<Param>,
    /// Most Levenberg-Marquardt iterations (each one pass over the record), >= 1.
    pub max_iterations: usize,
    /// Convergence when the step, scaled by the parameters' initial magnitudes, is below
    /// this (in (0, 1)).
    pub tolerance: f64,
    /// Initial Bouc-Wen variable `w(0)`; `None` inverts eq (2) at the first sample,
    /// `w(0) = (Phi(0) - alpha0 kappa x(0)) / ((1 - alpha0) D kappa)`, for the parameters
    /// being tried.
    pub w_init: Option<f64>,
    /// Relative width of a Gaussian prior centred on the initial (design) values, or
    /// `None` for plain least squares. A final stage minimises
    /// `|Phi_pred - Phi|^2 / sigma^2 + sum_j ((theta_j - theta0_j) / (prior theta0_j))^2`,
    /// `sigma^2` the residual variance of the plain fit: directions the record determines
    /// follow the data, the poorly determined ones (on a weak record, the trade of
    /// `alpha0` against `beta0 + lam`) stay near the design instead of wandering along a
    /// valley of equal force error. Noise-free, `sigma` vanishes and so does the prior.
    pub prior: Option<f64>,
}

/// Default relative width of the prior: manufacturing spreads of isolators are quoted at
/// +-10 to 15 %, so 0.2 (one sigma) constrains only what the record leaves undetermined.
pub const DEFAULT_PRIOR: f64 = 0.2;

impl Default for IdentifySettings {
    fn default() -> Self {
        Self {
            fixed: DEFAULT_FIXED.to_vec(),
            max_iterations: 100,
            tolerance: 1e-10,
            w_init: None,
            prior: Some(DEFAULT_PRIOR),
        }
    }
}

/// The result of [`identify`].
#[derive(Debug, Clone, PartialEq)]
pub struct Identification {
    /// The identified parameters (the fixed ones as given).
    pub params: IsolatorParams,
    /// The fitted parameters, in the order of [`Param::ALL`].
    pub free: Vec<Param>,
    /// Standard error of each fitted parameter (aligned with `free`), from the
    /// Gauss-Newton covariance `sigma^2 (J^T J)^-1` at the optimum with `sigma^2` the
    /// residual variance. Optimistic when the residual is autocorrelated (it is, for model
    /// error and for filtered noise): read them as lower bounds. Infinite when `J^T J` is
    /// singular.
    pub stderr: Vec<f64>,
    /// Root mean square of `Phi_predicted - Phi` over the record [N].
    pub rms_force_error: f64,
    /// `rms_force_error / max |Phi|` [-].
    pub relative_force_error: f64,
    /// Levenberg-Marquardt iterations taken.
    pub iterations: usize,
    /// Whether the step or the cost converged within `max_iterations`.
    pub converged: bool,
    /// Condition number of `J^T J` in correlation form at the optimum.
    pub condition_number: f64,
    /// `max |w| / w0` over the record for the initial (design) parameters: how far the
    /// record drives the hysteresis towards its bound (1 = fully yielded).
    pub excitation: f64,
    /// `rms_force_error` over the sensors' [`noise_floor`]: about 1 where the model
    /// reproduces the force to the noise; above [`MAX_NOISE_RATIO`], a warning.
    pub noise_ratio: f64,
    /// Problems found (poor excitation, ill-conditioning, poorly determined parameters,
    /// a force error far above the noise, no convergence); empty when the fit is
    /// trustworthy.
    pub warnings: Vec<String>,
}

impl Identification {
    /// The standard error of `param`, if it was fitted.
    pub fn stderr_of(&self, param: Param) -> Option<f64> {
        self.free
            .iter()
            .position(|&p| p == param)
            .map(|i| self.stderr[i])
    }
}

/// Refuses a `fixed` set that leaves the fit structurally unidentifiable: `m` or `c` free
/// (they are not in eqs 2-3), or a direction of the two-parameter Bouc-Wen scaling group
/// (module docs) along which every free parameter can move without changing `Phi`.
///
/// In `(q, s)` coordinates the group moves `D` by `(1, 0)`, `A` by `(1, -1)`, `beta0` by
/// `beta0 (1, n-1)`, `lam` by `lam (1, n-1)` and `kappa`, `alpha0` along `(-1, 1)` (all
/// relative); the fixed parameters must pin both coordinates, i.e. their rows have rank 2.
pub fn check_normalisation(fixed: &[Param], params: &IsolatorParams) -> Result<()> {
    for p in [Param::M, Param::C] {
        if !fixed.contains(&p) {
            return Err(Error::Input {
                name: "fixed",
                problem: format!(
                    "must contain `{}`: it does not enter eqs (2)-(3), so x, v and Phi carry \
                     no information about it (keep it at its design value)",
                    p.name()
                ),
            });
        }
    }
    let nm1 = params.n - 1.0;
    let rows = fixed.iter().filter_map(|p| match p {
        Param::D => Some([1.0, 0.0]),
        Param::A => Some([1.0, -1.0]),
        Param::Beta0 => Some([params.beta0, params.beta0 * nm1]),
        Param::Lam => Some([params.lam, params.lam * nm1]),
        Param::Kappa | Param::Alpha0 => Some([-1.0, 1.0]),
        _ => None,
    });
    // Rank 2 of the rows <=> their Gram matrix is non-singular.
    let mut gram = [0.0; 3];
    for [a, b] in rows {
        gram[0] += a * a;
        gram[1] += a * b;
        gram[2] += b * b;
    }
    let det = gram[0] * gram[2] - gram[1] * gram[1];
    let scale = (gram[0] + gram[2]).powi(2);
    if !(det > 1e-12 * scale) {
        let free: Vec<&str> = Param::ALL
            .iter()
            .filter(|p| !fixed.contains(p))
            .map(|p| p.name())
            .collect();
        return Err(Error::Input {
            name: "fixed",
            problem: format!(
                "leaves the Bouc-Wen scaling redundancy unpinned: the free parameters ({}) can \
                 trade against each other without changing Phi (w -> w / s with A -> A / s, \
                 beta0, lam -> s^(n-1) beta0, lam and (1 - alpha0) kappa -> s (1 - alpha0) \
                 kappa; or D -> q D with A, beta0, lam -> q A, q beta0, q lam); fix two of \
                 them, e.g. `D` and `A` (the default)",
                free.join(", ")
            ),
        });
    }
    Ok(())
}

/// `w` from a measured `x` and `Phi` by eq (2) inverted.
pub fn w_from_force(params: &IsolatorParams, x: f64, phi: f64) -> f64 {
    (phi - params.elastic_stiffness() * x) / params.hysteretic_force()
}

/// The velocity at the midpoints of the sampling intervals, where RK4's middle stages
/// evaluate eq (3): the not-a-knot cubic spline through `v` (step `h`) there,
/// `(v_k + v_{k+1}) / 2 + h (s_k - s_{k+1}) / 8` with the spline's slopes `s`, and the
/// mean of the two samples for fewer than [`MIN_SPLINE_SAMPLES`] samples.
///
/// The mean alone, i.e. `v` linear between samples, is off by `h^2 v'' / 8`: nothing at
/// 1 kHz, but at an accelerograph's 100-200 Hz that error, which follows the acceleration,
/// is fitted by the poorly determined shape parameters. Noise-free, a kappa +8 % plant
/// sampled at 200 Hz on Loma Prieta (Corralitos 090) gave `alpha0` +26 %, `beta0` +67 %,
/// `lam` +65 % and a stiffness fault of -0.1 sized -0.164 with the mean; +0.5 % and -0.087
/// (as with the true parameters) with the spline, whose midpoint error is O(h^4)
/// (`tests/test_native_rates.py`).
pub fn velocity_midpoints(v: &[f64], h: f64) -> Vec<f64> {
    let n = v.len();
    if n < MIN_SPLINE_SAMPLES {
        return v.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    }
    let (mut slopes, mut scratch) = (vec![0.0; n], vec![0.0; n]);
    not_a_knot_slopes(v, h, &mut slopes, &mut scratch);
    (0..n - 1)
        .map(|k| 0.5 * (v[k] + v[k + 1]) + 0.125 * h * (slopes[k] - slopes[k + 1]))
        .collect()
}

/// The restoring force eq (2) predicts for measured `x, v` sampled at `t` (uniform), with
/// `w` from eq (3) driven by `v` (the cubic spline through its samples,
/// [`velocity_midpoints`]; one RK4 step per sample) from `w(0) = w_init`.
///
/// Errors: `Parameter` for invalid `params` or `w_init`; `Input` for arrays of unequal
/// length, non-finite, too short (< 2) or a non-uniform `t`; `Diverged` if `w` overflows.
pub fn predict_force(
    t: &[f64],
    x: &[f64],
    v: &[f64],
    params: &IsolatorParams,
    w_init: f64,
) -> Result<Vec<f64>> {
    params.validate()?;
    check_param("w_init", w_init, |_| true, "a real number")?;
    let dt = check_signals(t, x, v, None, 2)?;
    let mut out = Vec::with_capacity(t.len());
    let pass = Pass::new(params, &[], dt);
    let v_mid = velocity_midpoints(v, dt);
    pass.run(x, v, &v_mid, w_init, &[0.0; MAX_FREE], |_, phi, _, _| {
        out.push(phi)
    })
    .ok_or_else(|| diverged(t, &out))?;
    Ok(out)
}

/// The predicted force of [`predict_force`] and its sensitivities `dPhi/dtheta` [N per
/// unit of the parameter] to each of `free` at every sample (`jacobian[k][j]`), with `w(0)`
/// from `w_init` or, if `None`, from eq (2) inverted at the first sample of `phi` (whose
/// dependence on the parameters is then part of the sensitivities).
pub fn force_sensitivities(
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    params: &IsolatorParams,
    free: &[Param],
    w_init: Option<f64>,
) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    params.validate()?;
    check_free(free)?;
    let dt = check_signals(t, x, v, Some(phi), 2)?;
    let pass = Pass::new(params, free, dt);
    let (w0, s0) = pass.initial_state(x[0], phi[0], w_init);
    let mut force = Vec::with_capacity(t.len());
    let mut jacobian = Vec::with_capacity(t.len());
    let v_mid = velocity_midpoints(v, dt);
    pass.run(x, v, &v_mid, w0, &s0, |_, f, grad, _| {
        force.push(f);
        jacobian.push(grad[..free.len()].to_vec());
    })
    .ok_or_else(|| diverged(t, &force))?;
    Ok((force, jacobian))
}

/// Fits the free parameters (all but `settings.fixed`) of `initial` to a healthy record of
/// measured `x` [m], `v` [m/s] and `Phi` [N] sampled at times `t` [s] (uniform), by
/// Levenberg-Marquardt on the force error of eq (2) with `w` from eq (3) driven by `v`.
///
/// Errors: `Parameter` for invalid `initial` or settings; `Input` for arrays of unequal
/// length, non-finite values, fewer than [`MIN_SAMPLES`] samples, a non-uniform `t`, a
/// `Phi` that is zero throughout, or a `fixed` set that leaves the fit unidentifiable
/// ([`check_normalisation`]) or fixes every parameter; `Diverged` if eq (3) overflows at
/// the initial parameters.
pub fn identify(
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    initial: &IsolatorParams,
    settings: &IdentifySettings,
) -> Result<Identification> {
    initial.validate()?;
    if settings.max_iterations == 0 {
        return Err(Error::Parameter {
            name: "max_iterations",
            value: 0.0,
            bound: ">= 1".into(),
        });
    }
    check_param(
        "tolerance",
        settings.tolerance,
        |v| v > 0.0 && v < 1.0,
        "in (0, 1)",
    )?;
    if let Some(w) = settings.w_init {
        check_param("w_init", w, |_| true, "a real number")?;
    }
    if let Some(width) = settings.prior {
        check_param("prior", width, |v| v > 0.0, "> 0 (or None for no prior)")?;
    }
    let dt = check_signals(t, x, v, Some(phi), MIN_SAMPLES)?;
    let peak = phi.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
    if !(peak > 0.0) {
        return Err(Error::Input {
            name: "phi",
            problem: "is zero at every sample: there is no force to fit".into(),
        });
    }
    check_normalisation(&settings.fixed, initial)?;
    let free: Vec<Param> = Param::ALL
        .into_iter()
        .filter(|p| !settings.fixed.contains(p))
        .collect();
    if free.is_empty() {
        return Err(Error::Input {
            name: "fixed",
            problem: "fixes every parameter: nothing is left to fit (free at least one of \
                      kappa, alpha0, beta0, lam, n)"
                .into(),
        });
    }
    let p = free.len();
    let n = t.len();

    let record = Record {
        x,
        v,
        v_mid: velocity_midpoints(v, dt),
        phi,
        dt,
        w_init: settings.w_init,
    };
    // How far the record drives the design model's hysteresis: judged at the initial
    // parameters, because along a poorly determined valley the fitted w0 can move a lot.
    let excitation = match record.evaluate(initial, &free) {
        Some(normal) => normal.max_abs_w / initial.w0(),
        None => {
            return Err(Error::Diverged {
                time: t[0],
                reason: "eq (3) overflowed at the initial parameters".into(),
            })
        }
    };
    // Stage 1: kappa alone. Phi is linear in kappa (for w(0) = 0), so this is one
    // Gauss-Newton step; it removes the dominant part of the force error before the shape
    // parameters move, which would otherwise absorb what the damping leaves of it.
    let mut iterations = 0;
    let mut start = *initial;
    if free.contains(&Param::Kappa) && p > 1 {
        let stage = levenberg_marquardt(&record, &start, &[Param::Kappa], settings, 10, None);
        iterations += stage.iterations;
        start = stage.params;
    }
    // Stage 2: every free parameter, plain least squares.
    let budget = settings.max_iterations.saturating_sub(iterations).max(1);
    let mut fit = levenberg_marquardt(&record, &start, &free, settings, budget, None);
    iterations += fit.iterations;
    // Stage 3: with the prior around the design values, weighted by the noise variance
    // the plain fit leaves, from the kappa-only point (the plain fit may have wandered).
    let dof = n.saturating_sub(p).max(1) as f64;
    if let Some(width) = settings.prior {
        let sigma2 = 2.0 * fit.normal.data_cost / dof;
        let prior = Prior {
            centre: initial,
            width,
            weight: sigma2,
        };
        let budget = settings.max_iterations.saturating_sub(iterations).max(1);
        let regularised =
            levenberg_marquardt(&record, &start, &free, settings, budget, Some(&prior));
        iterations += regularised.iterations;
        fit = regularised;
    }
    let converged = fit.converged;
    let params = fit.params;
    let current = fit.normal;
    let scale = fit.scale;

    // Statistics at the optimum: covariance sigma^2 (J^T J + prior precision)^-1.
    let sigma2 = 2.0 * current.data_cost / dof;
    let stderr = covariance_diagonal(&current.jtj)
        .iter()
        .zip(&scale)
        .map(|(c, s)| (sigma2 * c).sqrt() * s)
        .collect::<Vec<_>>();
    // Conditioning of what the data alone determine.
    let condition_number = correlation_condition(&current.data_jtj);
    let rms_force_error = (2.0 * current.data_cost / n as f64).sqrt();
    let relative_force_error = rms_force_error / peak;
    let floor = noise_floor(x, phi, &params);
    let noise_ratio = if floor > 0.0 {
        rms_force_error / floor
    } else if rms_force_error > 0.0 {
        f64::INFINITY
    } else {
        0.0
    };

    let mut warnings = Vec::new();
    if !converged {
        warnings.push(format!(
            "Levenberg-Marquardt did not converge in {iterations} iterations (max_iterations); \
             the parameters are the best found"
        ));
    }
    // kappa alone is determined by any record that moves the isolator (Phi is linear in
    // it): weak excitation only undermines the shape and the split of kappa.
    let shape_free = free.iter().any(|&q| q != Param::Kappa);
    if excitation < MIN_EXCITATION && shape_free {
        let yield_x = initial.d * initial.w0() / initial.a;
        let max_x = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        warnings.push(format!(
            "the record barely excites the hysteresis: max |w| reaches {excitation:.3} of the \
             Bouc-Wen bound w0 = {:.4} (max |x| = {max_x:.4} m against the yield \
             displacement D w0 / A = {yield_x:.4} m); below {MIN_EXCITATION} the shape \
             parameters and the split of kappa into alpha0 kappa and (1 - alpha0) kappa are \
             poorly determined, above all under sensor noise: calibrate on a stronger \
             record, or fit kappa alone (add alpha0, beta0 and lam to `fixed`)",
            initial.w0()
        ));
    }
    if noise_ratio > MAX_NOISE_RATIO {
        warnings.push(format!(
            "the model does not reproduce the force to the sensors' noise: rms force error \
             {rms_force_error:.4e} N is {noise_ratio:.2} times the noise floor \
             {floor:.4e} N (> {MAX_NOISE_RATIO}); the hysteresis of this isolator differs \
             from the model's shape (free `n` on a record that makes it yield), or the \
             record is not of the healthy isolator"
        ));
    }
    if condition_number > MAX_CONDITION {
        warnings.push(format!(
            "J^T J is ill-conditioned (condition number {condition_number:.3e} > \
             {MAX_CONDITION:e}): on this record the free parameters are nearly redundant"
        ));
    }
    for (j, q) in free.iter().enumerate() {
        let value = q.get(&params).abs();
        let relative = stderr[j] / value;
        if !(relative <= MAX_RELATIVE_STDERR) {
            warnings.push(format!(
                "`{}` is poorly determined: standard error {:.3e} is {:.3} of its value \
                 {:.6e} (> {MAX_RELATIVE_STDERR})",
                q.name(),
                stderr[j],
                relative,
                q.get(&params)
            ));
        }
    }

    Ok(Identification {
        params,
        free,
        stderr,
        rms_force_error,
        relative_force_error,
        iterations,
        converged,
        condition_number,
        excitation,
        noise_ratio,
        warnings,
    })
}

/// The measured record a fit runs on.
struct Record<'a> {
    x: &'a [f64],
    v: &'a [f64],
    /// `v` at the intervals' midpoints, [`velocity_midpoints`].
    v_mid: Vec<f64>,
    phi: &'a [f64],
    dt: f64,
    w_init: Option<f64>,
}

impl Record<'_> {
    /// The normal equations at `params` for the parameters `free`, in units of `scale`
    /// (`None` if eq (3) overflows).
    fn evaluate_scaled(
        &self,
        params: &IsolatorParams,
        free: &[Param],
        scale: &[f64],
    ) -> Option<Normal> {
        let mut normal = Normal::new(free.len(), scale);
        let pass = Pass::new(params, free, self.dt);
        let (w0, s0) = pass.initial_state(self.x[0], self.phi[0], self.w_init);
        let phi = self.phi;
        pass.run(self.x, self.v, &self.v_mid, w0, &s0, |k, f, grad, w| {
            normal.add(f - phi[k], grad, w)
        })?;
        normal.finish()
    }

    fn evaluate(&self, params: &IsolatorParams, free: &[Param]) -> Option<Normal> {
        self.evaluate_scaled(params, free, &scales(params, free))
    }
}

/// `|theta_j|` (1 where zero): the unit of each unknown, so that steps are relative.
fn scales(params: &IsolatorParams, free: &[Param]) -> Vec<f64> {
    free.iter()
        .map(|q| {
            let v = q.get(params).abs();
            if v > 0.0 {
                v
            } else {
                1.0
            }
        })
        .collect()
}

/// A Gaussian prior on the free parameters around `centre`, of relative `width`, in units
/// of the force error's variance `weight` [N^2].
struct Prior<'a> {
    centre: &'a IsolatorParams,
    width: f64,
    weight: f64,
}

impl Prior<'_> {
    /// Adds `weight ((theta_j - theta0_j) / (width |theta0_j|))^2 / 2` to the cost and its
    /// derivatives (in units of `scale`) to the normal equations.
    fn add_to(&self, normal: &mut Normal, params: &IsolatorParams, free: &[Param], scale: &[f64]) {
        for (j, q) in free.iter().enumerate() {
            let centre = q.get(self.centre);
            let unit = self.width * if centre != 0.0 { centre.abs() } else { 1.0 };
            let residual = (q.get(params) - centre) / unit;
            let slope = scale[j] / unit; // d residual / d u_j
            normal.cost += 0.5 * self.weight * residual * residual;
            normal.jtj[(j, j)] += self.weight * slope * slope;
            normal.jtr[j] += self.weight * slope * residual;
        }
    }
}

/// The outcome of one Levenberg-Marquardt run.
struct Fit {
    params: IsolatorParams,
    normal: Normal,
    scale: Vec<f64>,
    iterations: usize,
    converged: bool,
}

/// Largest number of halvings of a step that leaves the admissible parameter region
/// (`alpha0` in (0, 1), `beta0 + lam > 0`, ...), which is convex in each bound, before the
/// step is given up and the damping raised.
const MAX_BACKTRACKS: usize = 30;

/// Levenberg-Marquardt on the parameters `free` from `start`, with Marquardt's diagonal
/// scaling, Nielsen's damping update, and steps pulled back into the admissible region.
fn levenberg_marquardt(
    record: &Record<'_>,
    start: &IsolatorParams,
    free: &[Param],
    settings: &IdentifySettings,
    max_iterations: usize,
    prior: Option<&Prior<'_>>,
) -> Fit {
    let p = free.len();
    let scale = scales(start, free);
    let evaluate = |params: &IsolatorParams| {
        let mut normal = record.evaluate_scaled(params, free, &scale)?;
        if let Some(prior) = prior {
            prior.add_to(&mut normal, params, free, &scale);
        }
        Some(normal)
    };
    let params_at = |u: &DVector<f64>| {
        let mut params = *start;
        for (j, q) in free.iter().enumerate() {
            q.set(&mut params, u[j] * scale[j]);
        }
        params
    };
    let mut u = DVector::from_iterator(p, (0..p).map(|j| free[j].get(start) / scale[j]));
    let mut params = *start;
    let mut current = evaluate(&params).expect("the caller evaluated the start");
    let mut mu = INITIAL_DAMPING;
    let mut nu = 2.0;
    let mut iterations = 0;
    let mut converged = p == 0 || current.cost == 0.0;
    while !converged && iterations < max_iterations {
        iterations += 1;
        let Some(mut step) = current.damped_step(mu) else {
            mu *= nu;
            nu *= 2.0;
            continue;
        };
        if step.norm() <= settings.tolerance * (u.norm() + settings.tolerance) {
            converged = true;
            break;
        }
        let mut trial_params = params_at(&(&u + &step));
        for _ in 0..MAX_BACKTRACKS {
            if trial_params.validate().is_ok() {
                break;
            }
            step *= 0.5;
            trial_params = params_at(&(&u + &step));
        }
        let trial = trial_params
            .validate()
            .ok()
            .and_then(|()| evaluate(&trial_params));
        // Decrease the linear model predicts: -g.h - h.(J^T J).h / 2 for cost |r|^2 / 2.
        let predicted = -current.jtr.dot(&step) - 0.5 * step.dot(&(&current.jtj * &step));
        match trial {
            Some(trial) if trial.cost < current.cost && predicted > 0.0 => {
                let rho = (current.cost - trial.cost) / predicted;
                mu *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                nu = 2.0;
                let relative_decrease = (current.cost - trial.cost) / current.cost;
                u += step;
                params = trial_params;
                current = trial;
                if relative_decrease < 1e-14 || current.cost == 0.0 {
                    converged = true;
                }
            }
            _ => {
                mu *= nu;
                nu *= 2.0;
                if !(mu < 1e30) {
                    // No step decreases the cost: at the optimum to rounding.
                    converged = true;
                }
            }
        }
    }
    Fit {
        params,
        normal: current,
        scale,
        iterations,
        converged,
    }
}

/// The step of `t` after checking that the signals are finite, of one length and at least
/// `min_len` long.
fn check_signals(
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: Option<&[f64]>,
    min_len: usize,
) -> Result<f64> {
    let n = t.len();
    let mut lens = vec![("x", x.len()), ("v", v.len())];
    if let Some(phi) = phi {
        lens.push(("phi", phi.len()));
    }
    for (name, len) in lens {
        if len != n {
            return Err(Error::Input {
                name,
                problem: format!("has length {len}, must match t ({n})"),
            });
        }
    }
    if n < min_len {
        return Err(Error::Input {
            name: "t",
            problem: format!("has {n} samples, needs at least {min_len}"),
        });
    }
    let dt = uniform_step(t)?;
    check_finite("x", x)?;
    check_finite("v", v)?;
    if let Some(phi) = phi {
        check_finite("phi", phi)?;
    }
    Ok(dt)
}

fn check_free(free: &[Param]) -> Result<()> {
    for (i, p) in free.iter().enumerate() {
        if matches!(p, Param::M | Param::C) {
            return Err(Error::Input {
                name: "free",
                problem: format!("`{}` does not enter eqs (2)-(3)", p.name()),
            });
        }
        if free[..i].contains(p) {
            return Err(Error::Input {
                name: "free",
                problem: format!("`{}` appears twice", p.name()),
            });
        }
    }
    Ok(())
}

fn diverged(t: &[f64], done: &[f64]) -> Error {
    Error::Diverged {
        time: t[done.len().min(t.len() - 1)],
        reason: "the Bouc-Wen variable w of eq (3) overflowed".into(),
    }
}

/// One pass of eq (3) over the record, with the sensitivities of `w` to the free
/// parameters carried along in the same RK4 step.
struct Pass<'a> {
    params: IsolatorParams,
    free: &'a [Param],
    dt: f64,
    inv_d: f64,
    /// `n - 1` when it is a small integer (multiplications), else `None` (`powf`).
    integer_nm1: Option<i32>,
}

/// `w` and its sensitivities `dw/dtheta_j`.
type Augmented = (f64, [f64; MAX_FREE]);

impl<'a> Pass<'a> {
    fn new(params: &IsolatorParams, free: &'a [Param], dt: f64) -> Self {
        let nm1 = params.n - 1.0;
        Self {
            params: *params,
            free,
            dt,
            inv_d: 1.0 / params.d,
            integer_nm1: (nm1.fract() == 0.0 && nm1 <= 8.0).then_some(nm1 as i32),
        }
    }

    /// `w(0)` and `dw(0)/dtheta`: given, or eq (2) inverted at the first sample.
    fn initial_state(&self, x0: f64, phi0: f64, w_init: Option<f64>) -> Augmented {
        let mut s = [0.0; MAX_FREE];
        if let Some(w) = w_init {
            return (w, s);
        }
        let p = &self.params;
        let w = w_from_force(p, x0, phi0);
        let f_h = p.hysteretic_force();
        for (j, q) in self.free.iter().enumerate() {
            // w0 = (Phi0 - k_e x0) / F_h: dw0 = -(x0 dk_e + w0 dF_h) / F_h.
            let (dk_e, df_h) = coefficient_partials(p, *q);
            s[j] = -(x0 * dk_e + w * df_h) / f_h;
        }
        (w, s)
    }

    /// `|w|^(n-1)`.
    #[inline]
    fn power_nm1(&self, abs_w: f64) -> f64 {
        match self.integer_nm1 {
            Some(0) => 1.0,
            Some(1) => abs_w,
            Some(2) => abs_w * abs_w,
            Some(k) => abs_w.powi(k),
            None => abs_w.powf(self.params.n - 1.0),
        }
    }

    /// `(w', dS/dt)` at velocity `v`: eq (3) and its forward sensitivity equations
    /// `S_j' = (dg/dw) S_j + dg/dtheta_j`.
    #[inline]
    fn rates(&self, v: f64, y: &Augmented) -> Augmented {
        let (w, s) = (y.0, &y.1);
        let p = &self.params;
        let abs_w = w.abs();
        let abs_v = v.abs();
        let pw = self.power_nm1(abs_w); // |w|^(n-1)
        let beta_term = abs_v * pw * w; // |v| |w|^(n-1) w
        let lam_term = v * pw * abs_w; // v |w|^n
        let g = (p.a * v - p.beta0 * beta_term - p.lam * lam_term) * self.inv_d;
        let mut ds = [0.0; MAX_FREE];
        if !self.free.is_empty() {
            let sign_w = if w > 0.0 {
                1.0
            } else if w < 0.0 {
                -1.0
            } else {
                0.0
            };
            let dg_dw = -p.n * pw * (p.beta0 * abs_v + p.lam * v * sign_w) * self.inv_d;
            for (j, q) in self.free.iter().enumerate() {
                let direct = match q {
                    Param::A => v * self.inv_d,
                    Param::Beta0 => -beta_term * self.inv_d,
                    Param::Lam => -lam_term * self.inv_d,
                    Param::D => -g * self.inv_d,
                    Param::N if abs_w > 0.0 => {
                        -(p.beta0 * beta_term + p.lam * lam_term) * abs_w.ln() * self.inv_d
                    }
                    _ => 0.0,
                };
                ds[j] = dg_dw * s[j] + direct;
            }
        }
        (g, ds)
    }

    /// Integrates from `(w0, s0)`, calling `sink(k, Phi_k, dPhi_k/dtheta, w_k)` at every
    /// sample, with `v_mid[k]` the velocity at the middle of interval `k`
    /// ([`velocity_midpoints`]). `None` if `w` stops being finite.
    fn run(
        &self,
        x: &[f64],
        v: &[f64],
        v_mid: &[f64],
        w0: f64,
        s0: &[f64; MAX_FREE],
        mut sink: impl FnMut(usize, f64, &[f64; MAX_FREE], f64),
    ) -> Option<()> {
        let p = &self.params;
        let p_free = self.free.len();
        let (k_e, f_h) = (p.elastic_stiffness(), p.hysteretic_force());
        let partials: [(f64, f64); MAX_FREE] = std::array::from_fn(|j| {
            self.free
                .get(j)
                .map_or((0.0, 0.0), |q| coefficient_partials(p, *q))
        });
        let h = self.dt;
        let mut y: Augmented = (w0, *s0);
        let mut grad = [0.0; MAX_FREE];
        let n = x.len();
        for k in 0..n {
            let (w, s) = &y;
            if !w.is_finite() {
                return None;
            }
            let phi = k_e * x[k] + f_h * w;
            for j in 0..p_free {
                let (dk_e, df_h) = partials[j];
                grad[j] = dk_e * x[k] + df_h * w + f_h * s[j];
            }
            sink(k, phi, &grad, *w);
            if k + 1 == n {
                break;
            }
            let (v0, vm, v1) = (v[k], v_mid[k], v[k + 1]);
            let k1 = self.rates(v0, &y);
            let k2 = self.rates(vm, &axpy(&y, 0.5 * h, &k1, p_free));
            let k3 = self.rates(vm, &axpy(&y, 0.5 * h, &k2, p_free));
            let k4 = self.rates(v1, &axpy(&y, h, &k3, p_free));
            let mut next = y;
            next.0 += h / 6.0 * (k1.0 + 2.0 * (k2.0 + k3.0) + k4.0);
            for j in 0..p_free {
                next.1[j] += h / 6.0 * (k1.1[j] + 2.0 * (k2.1[j] + k3.1[j]) + k4.1[j]);
            }
            y = next;
        }
        Some(())
    }
}

/// `y + h k` over `w` and the first `p` sensitivities.
#[inline]
fn axpy(y: &Augmented, h: f64, k: &Augmented, p: usize) -> Augmented {
    let mut out = *y;
    out.0 += h * k.0;
    for j in 0..p {
        out.1[j] += h * k.1[j];
    }
    out
}

/// Partial derivatives of eq (2)'s coefficients `(alpha0 kappa, (1 - alpha0) D kappa)` with
/// respect to `param`.
fn coefficient_partials(p: &IsolatorParams, param: Param) -> (f64, f64) {
    match param {
        Param::Kappa => (p.alpha0, (1.0 - p.alpha0) * p.d),
        Param::Alpha0 => (p.kappa, -p.d * p.kappa),
        Param::D => (0.0, (1.0 - p.alpha0) * p.kappa),
        _ => (0.0, 0.0),
    }
}

/// The Gauss-Newton normal equations accumulated over one pass, in scaled unknowns.
struct Normal {
    p: usize,
    scale: [f64; MAX_FREE],
    /// The cost minimised: half the squared force error, plus the prior's term if any.
    cost: f64,
    /// Half the squared force error alone [N^2].
    data_cost: f64,
    /// `J^T J` of the force error alone.
    data_jtj: DMatrix<f64>,
    jtj: DMatrix<f64>,
    jtr: DVector<f64>,
    max_abs_w: f64,
    /// Upper triangle of `J^T J` during accumulation (row-major `p x p`, fixed size so the
    /// inner loop does not index a heap matrix).
    acc: [[f64; MAX_FREE]; MAX_FREE],
    acc_r: [f64; MAX_FREE],
}

impl Normal {
    fn new(p: usize, scale: &[f64]) -> Self {
        let mut s = [1.0; MAX_FREE];
        s[..p].copy_from_slice(scale);
        Self {
            p,
            scale: s,
            cost: 0.0,
            data_cost: 0.0,
            data_jtj: DMatrix::zeros(p, p),
            jtj: DMatrix::zeros(p, p),
            jtr: DVector::zeros(p),
            max_abs_w: 0.0,
            acc: [[0.0; MAX_FREE]; MAX_FREE],
            acc_r: [0.0; MAX_FREE],
        }
    }

    #[inline]
    fn add(&mut self, r: f64, grad: &[f64; MAX_FREE], w: f64) {
        self.cost += 0.5 * r * r;
        self.max_abs_w = self.max_abs_w.max(w.abs());
        let p = self.p;
        let g: [f64; MAX_FREE] = std::array::from_fn(|j| grad[j] * self.scale[j]);
        for (i, row) in self.acc.iter_mut().enumerate().take(p) {
            self.acc_r[i] += g[i] * r;
            for (slot, gj) in row.iter_mut().zip(&g).take(p).skip(i) {
                *slot += g[i] * gj;
            }
        }
    }

    fn finish(mut self) -> Option<Self> {
        if !self.cost.is_finite() {
            return None;
        }
        for i in 0..self.p {
            self.jtr[i] = self.acc_r[i];
            for j in i..self.p {
                self.jtj[(i, j)] = self.acc[i][j];
                self.jtj[(j, i)] = self.acc[i][j];
            }
        }
        self.data_cost = self.cost;
        self.data_jtj = self.jtj.clone();
        Some(self)
    }

    /// The Levenberg-Marquardt step for damping `mu`: `(J^T J + mu diag) step = -J^T r`,
    /// solved in correlation form (`C + mu I` with `C` of unit diagonal), whose condition
    /// is that of the correlations rather than of the parameters' disparate units.
    fn damped_step(&self, mu: f64) -> Option<DVector<f64>> {
        let d: Vec<f64> = self.floored_diagonal().iter().map(|v| v.sqrt()).collect();
        let p = self.p;
        let corr = DMatrix::from_fn(p, p, |i, j| self.jtj[(i, j)] / (d[i] * d[j]));
        let rhs = DVector::from_fn(p, |j, _| -self.jtr[j] / d[j]);
        // In the eigenbasis of the correlations, dropping directions below the rounding
        // of their accumulation (the pseudo-inverse there): such a direction's step would
        // be rounding error amplified by 1 / lambda.
        let eig = SymmetricEigen::new(corr);
        let max = eig.eigenvalues.iter().fold(0.0_f64, |m, &e| m.max(e));
        let mut y = DVector::zeros(p);
        for (i, &lambda) in eig.eigenvalues.iter().enumerate() {
            if lambda > EIGEN_CUTOFF * max {
                let v = eig.eigenvectors.column(i);
                y += v * (v.dot(&rhs) / (lambda + mu));
            }
        }
        let step = DVector::from_fn(p, |j, _| y[j] / d[j]);
        step.iter().all(|s| s.is_finite()).then_some(step)
    }

    /// The diagonal of `J^T J` with a floor of 1e-12 of its largest entry, so that a
    /// parameter the record does not see still gets a damped, finite step.
    fn floored_diagonal(&self) -> Vec<f64> {
        let max = (0..self.p).fold(0.0_f64, |m, j| m.max(self.jtj[(j, j)]));
        let floor = (1e-12 * max).max(f64::MIN_POSITIVE);
        (0..self.p).map(|j| self.jtj[(j, j)].max(floor)).collect()
    }
}

/// The diagonal of `(J^T J)^-1`, infinite where `J^T J` is singular.
fn covariance_diagonal(jtj: &DMatrix<f64>) -> Vec<f64> {
    let p = jtj.nrows();
    // In correlation form first, so that singularity is judged on the correlations.
    let d: Vec<f64> = (0..p).map(|j| jtj[(j, j)].sqrt()).collect();
    if d.iter().any(|&x| !(x > 0.0)) {
        return vec![f64::INFINITY; p];
    }
    let corr = DMatrix::from_fn(p, p, |i, j| jtj[(i, j)] / (d[i] * d[j]));
    let eig = SymmetricEigen::new(corr);
    let max = eig.eigenvalues.iter().fold(0.0_f64, |m, &e| m.max(e));
    if eig.eigenvalues.iter().any(|&e| !(e > 1e-15 * max)) {
        return vec![f64::INFINITY; p];
    }
    (0..p)
        .map(|i| {
            let c: f64 = (0..p)
                .map(|k| eig.eigenvectors[(i, k)].powi(2) / eig.eigenvalues[k])
                .sum();
            c / (d[i] * d[i])
        })
        .collect()
}

/// Condition number of `J^T J` in correlation form (unit diagonal); infinite if singular.
fn correlation_condition(jtj: &DMatrix<f64>) -> f64 {
    let p = jtj.nrows();
    if p == 0 {
        return 1.0;
    }
    let d: Vec<f64> = (0..p).map(|j| jtj[(j, j)].sqrt()).collect();
    if d.iter().any(|&x| !(x > 0.0)) {
        return f64::INFINITY;
    }
    let corr = DMatrix::from_fn(p, p, |i, j| jtj[(i, j)] / (d[i] * d[j]));
    let eig = SymmetricEigen::new(corr);
    let (min, max) = eig
        .eigenvalues
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &e| {
            (lo.min(e), hi.max(e))
        });
    if min > 0.0 {
        max / min
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for p in Param::ALL {
            assert_eq!(Param::from_name(p.name()), Some(p));
            let mut params = IsolatorParams::default();
            p.set(&mut params, 0.123);
            assert_eq!(p.get(&params), 0.123);
        }
        assert_eq!(Param::from_name("lambda"), None);
    }

    #[test]
    fn velocity_midpoints_are_the_splines() {
        // The not-a-knot spline reproduces a cubic exactly: its midpoints are the cubic's,
        // where the mean of the two samples is off by h^2 v'' / 8.
        let h = 0.01;
        let cubic = |t: f64| 0.3 + 2.0 * t - 5.0 * t * t + 7.0 * t * t * t;
        let v: Vec<f64> = (0..40).map(|k| cubic(k as f64 * h)).collect();
        let mid = velocity_midpoints(&v, h);
        assert_eq!(mid.len(), v.len() - 1);
        let mut mean_error = 0.0_f64;
        for (k, m) in mid.iter().enumerate() {
            let exact = cubic((k as f64 + 0.5) * h);
            assert!((m - exact).abs() < 1e-12, "{k}: {m} vs {exact}");
            mean_error = mean_error.max((0.5 * (v[k] + v[k + 1]) - exact).abs());
        }
        assert!(mean_error > 1e-4); // h^2 max|v''| / 8 = 1.25e-4 here
                                    // Too short for a spline: the mean.
        assert_eq!(velocity_midpoints(&[1.0, 3.0, 5.0], h), vec![2.0, 4.0]);
    }

    #[test]
    fn normalisation_rule() {
        let p = IsolatorParams::default();
        use Param::*;
        assert!(check_normalisation(&DEFAULT_FIXED, &p).is_ok());
        // D alone leaves the w-scaling free; A alone the D-scaling.
        for fixed in [
            &[M, C, D][..],
            &[M, C, A],
            &[M, C, D, N],
            &[M, C, Kappa, Alpha0],
        ] {
            let msg = check_normalisation(fixed, &p).unwrap_err().to_string();
            assert!(
                msg.contains("`fixed`") && msg.contains("redundancy"),
                "{msg}"
            );
        }
        // Any two independent rows pin it.
        for fixed in [&[M, C, D, Kappa][..], &[M, C, A, Beta0], &[M, C, D, Lam]] {
            assert!(check_normalisation(fixed, &p).is_ok(), "{fixed:?}");
        }
        // With n = 1, beta0 and lam do not scale with w: D and beta0 leave s free.
        let linear = IsolatorParams { n: 1.0, ..p };
        assert!(check_normalisation(&[M, C, D, Beta0], &linear).is_err());
        // m and c are never free.
        let msg = check_normalisation(&[C, D, A], &p).unwrap_err().to_string();
        assert!(msg.contains("`m`"), "{msg}");
    }

    #[test]
    fn fixing_every_parameter_is_an_input_error_not_a_panic() {
        // Nothing free used to reach the eigen-decomposition of an empty J^T J (a panic).
        let n = 32;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * 1e-2).collect();
        let x: Vec<f64> = t.iter().map(|t| 0.01 * (3.0 * t).sin()).collect();
        let v: Vec<f64> = t.iter().map(|t| 0.03 * (3.0 * t).cos()).collect();
        let phi: Vec<f64> = x.iter().map(|x| 6e6 * x + 1.0).collect();
        let settings = IdentifySettings {
            fixed: Param::ALL.to_vec(),
            ..IdentifySettings::default()
        };
        let err = identify(&t, &x, &v, &phi, &IsolatorParams::default(), &settings).unwrap_err();
        match err {
            Error::Input { name, ref problem } => {
                assert_eq!(name, "fixed");
                assert!(problem.contains("nothing is left to fit"), "{problem}");
            }
            other => panic!("expected an input error, got {other:?}"),
        }
    }

    #[test]
    fn covariance_of_a_diagonal_matrix() {
        let m = DMatrix::from_row_slice(2, 2, &[4.0, 0.0, 0.0, 0.25]);
        let c = covariance_diagonal(&m);
        assert!((c[0] - 0.25).abs() < 1e-15 && (c[1] - 4.0).abs() < 1e-14);
        assert!((correlation_condition(&m) - 1.0).abs() < 1e-12);
        let singular = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        assert!(covariance_diagonal(&singular)[0].is_infinite());
        assert!(correlation_condition(&singular) > 1e15);
    }
}
