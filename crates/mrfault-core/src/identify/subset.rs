//! The default calibration: which parameters a record can identify, chosen from the record
//! itself (docs/calibration-and-files.md).
//!
//! A fit that frees more than the record determines does not fail loudly: it reproduces
//! the force on that record and hands the detector parameters that are wrong elsewhere.
//! El Centro 1940 (180) with the paper's isolator drives `w` to 0.23 of its bound `w0`;
//! the four-parameter fit under the sensor noise moved `alpha0` to 0.37 of its
//! value and the detector then sized a -0.1 stiffness fault at -0.05, where `kappa` alone
//! sizes it at -0.099. So [`identify_auto`] frees only what the excitation `max|w| / w0`
//! (eq 3 driven by the measured `v`, at the design values) supports, and among the subsets
//! it supports takes the richest whose fit is reliable (no warning):
//!
//! | `max|w| / w0`            | tried, in order                                       |
//! |--------------------------|-------------------------------------------------------|
//! | below [`MIN_EXCITATION`] | `kappa`                                               |
//! | up to [`MIN_YIELDING`]   | `kappa, alpha0, beta0, lam`; `kappa`                  |
//! | from [`MIN_YIELDING`]    | `+ n` (from several starts); `kappa, alpha0, beta0, lam`; `kappa` |
//!
//! `D` and `A` stay at their design values throughout (they pin the Bouc-Wen scaling
//! redundancy, [`check_normalisation`](super::fit::check_normalisation)); `m` and `c` are
//! not in eqs (2)-(3). When even `kappa` alone draws a warning, that fit is returned with
//! its warnings: the caller (the command line) refuses it unless told to go on.

use crate::error::Result;
use crate::identify::fit::{identify, Identification, IdentifySettings, Param, MIN_EXCITATION};
use crate::model::params::IsolatorParams;

/// From this excitation the isolator yields (`w` within a tenth of its bound): the
/// sharpness of the knee, the exponent `n`, is then in the record. Below it the knee is
/// hardly visited and `n` trades with `beta0` and `lam`.
pub const MIN_YIELDING: f64 = 0.9;

/// Starting values of `n` for the fit with `n` free: Levenberg-Marquardt from one start
/// can slide to a degenerate valley (from the design's `n` = 2, a plant of `n` = 10 on
/// Northridge (Sylmar 360) went to `n` = 1.13 with `beta0`, `lam` near 0); the start of
/// least force error among the reliable fits wins. Bouc-Wen exponents of real bearings
/// are quoted from 1 to about 25.
pub const N_STARTS: [f64; 6] = [1.5, 2.0, 3.0, 5.0, 10.0, 20.0];

/// The parameters kept at their design values in each tier, richest first.
const SHAPE_AND_N: [Param; 4] = [Param::M, Param::C, Param::D, Param::A];
const SHAPE: [Param; 5] = [Param::M, Param::C, Param::D, Param::A, Param::N];
const KAPPA_ONLY: [Param; 8] = [
    Param::M,
    Param::C,
    Param::D,
    Param::A,
    Param::N,
    Param::Alpha0,
    Param::Beta0,
    Param::Lam,
];

/// The subset tried for each tier and why it was chosen, for the fit's `choice`.
fn tiers(excitation: f64) -> Vec<(&'static [Param], String)> {
    let e = format!("max|w|/w0 = {excitation:.3}");
    let kappa = (
        &KAPPA_ONLY[..],
        if excitation < MIN_EXCITATION {
            format!("{e} < {MIN_EXCITATION}: the hysteresis is barely excited, kappa alone")
        } else {
            format!("{e}: the richer fits were unreliable, kappa alone")
        },
    );
    if excitation < MIN_EXCITATION {
        return vec![kappa];
    }
    let shape = (
        &SHAPE[..],
        if excitation < MIN_YIELDING {
            format!("{e} in [{MIN_EXCITATION}, {MIN_YIELDING}): kappa, alpha0 and the shape (beta0, lam), n at its design value")
        } else {
            format!("{e} >= {MIN_YIELDING}: the isolator yields, but the fit with n free was unreliable; n at its design value")
        },
    );
    if excitation < MIN_YIELDING {
        return vec![shape, kappa];
    }
    vec![
        (
            &SHAPE_AND_N[..],
            format!(
                "{e} >= {MIN_YIELDING}: the isolator yields, its shape (beta0, lam, n) is free"
            ),
        ),
        shape,
        kappa,
    ]
}

/// The result of [`identify_auto`]: the fit and why its parameters were the free ones.
#[derive(Debug, Clone, PartialEq)]
pub struct AutoIdentification {
    /// The chosen fit.
    pub fit: Identification,
    /// One line: the excitation and the subset it allowed (and any fallback).
    pub choice: String,
}

/// Fits the parameters the record can identify ([module docs](self)); `settings.fixed` is
/// ignored (the tiers decide it), every other setting applies to each fit.
///
/// Errors: as [`identify`].
pub fn identify_auto(
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    initial: &IsolatorParams,
    settings: &IdentifySettings,
) -> Result<AutoIdentification> {
    let with = |fixed: &[Param]| IdentifySettings {
        fixed: fixed.to_vec(),
        ..settings.clone()
    };
    // kappa alone first: the fallback of every tier, and it measures the excitation.
    let kappa = identify(t, x, v, phi, initial, &with(&KAPPA_ONLY))?;
    let tiers = tiers(kappa.excitation);
    for (fixed, choice) in &tiers {
        let fit = if fixed.len() == KAPPA_ONLY.len() {
            kappa.clone()
        } else if fixed.contains(&Param::N) {
            identify(t, x, v, phi, initial, &with(fixed))?
        } else {
            best_over_n_starts(t, x, v, phi, initial, &with(fixed))?
        };
        if fit.warnings.is_empty() || fixed.len() == KAPPA_ONLY.len() {
            return Ok(AutoIdentification {
                fit,
                choice: choice.clone(),
            });
        }
    }
    unreachable!("the last tier is kappa alone, which is always returned")
}

/// The reliable fit of least force error over the starts [`N_STARTS`] (and the design's
/// `n`), or the design start's fit if none is reliable. The prior, if any, stays centred
/// on the design values except `n`, whose design value is then a guess at the shape, not
/// a measurement: it is centred on each start.
fn best_over_n_starts(
    t: &[f64],
    x: &[f64],
    v: &[f64],
    phi: &[f64],
    initial: &IsolatorParams,
    settings: &IdentifySettings,
) -> Result<Identification> {
    let design = identify(t, x, v, phi, initial, settings)?;
    let mut best: Option<Identification> = design.warnings.is_empty().then(|| design.clone());
    for n in N_STARTS {
        if n == initial.n {
            continue;
        }
        let start = IsolatorParams { n, ..*initial };
        // A start at which eq (3) overflows is no candidate, not an error.
        let Ok(fit) = identify(t, x, v, phi, &start, settings) else {
            continue;
        };
        let better = best
            .as_ref()
            .is_none_or(|b| fit.rms_force_error < b.rms_force_error);
        if fit.warnings.is_empty() && better {
            best = Some(fit);
        }
    }
    Ok(best.unwrap_or(design))
}
