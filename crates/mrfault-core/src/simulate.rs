//! The plant alone driven by a ground-motion record: the "real building" of the paper's
//! experiment, whose sampled `x, v, Phi` feed the detector.

use crate::error::{check_param, Error, Result};
use crate::fault::{Fault, FaultKind};
use crate::ground_motion::GroundMotion;
use crate::params::{check_dt, IsolatorParams};
use crate::pipeline::{MAX_SUBSTEPS, Z_MAX};
use crate::plant::{Plant, PlantInputs, PlantStep};
use crate::rk4::{rk4_step, State};
use crate::sample::Sample;

/// The plant's signals on the integration grid `t[k] = k dt`, all of one length.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Simulation {
    /// Time [s].
    pub t: Vec<f64>,
    /// Displacement `x` [m].
    pub x: Vec<f64>,
    /// Velocity `v` [m/s].
    pub v: Vec<f64>,
    /// Bouc-Wen variable `w` [-].
    pub w: Vec<f64>,
    /// Restoring force `Phi` [N], eq (2).
    pub phi: Vec<f64>,
    /// Seismic force `f = -m a_g` [N].
    pub f: Vec<f64>,
    /// Fault size `dA(t)` [-] (zero without a fault).
    pub delta_a: Vec<f64>,
}

/// How far `|w|` may exceed the largest bound the Bouc-Wen model guarantees before the run
/// is declared divergent. A healthy or stiffness-faulted plant stays below its bound; a
/// damping fault adds `dA v / D`, well under this margin for any physical velocity, while an
/// unstable run grows exponentially and crosses it within a few periods.
pub const DIVERGENCE_FACTOR: f64 = 10.0;

/// Longest simulation, in steps: 2^32 (50 days at 1 kHz), far beyond any record, and a
/// bound that keeps `duration / dt` from overflowing the index type.
pub const MAX_SAMPLES: u64 = 1 << 32;

/// Relative slack on `dt / record dt` before rounding up, so that a step that is a whole
/// multiple of the record's (0.05 s over 0.01 s, 5.000000000000001 in floating point) takes
/// that many sub-steps and not one more.
const RATIO_SLACK: f64 = 1e-9;

/// The plant's fastest linear rate [1/s], an upper bound on `|lambda|` of its Jacobian at
/// rest for every fault size the profile reaches, as long as the plant is stable:
/// `sqrt(k / m) + c_eff / m`, with the initial stiffness `k = kappa (alpha0 + (1 - alpha0)
/// (A + max dA))` (stiffness fault) and `c_eff = c + (1 - alpha0) kappa max(dA, 0)` (a
/// damping fault is this viscous term, docs/method.md §2). The roots of
/// `lambda^2 + (c/m) lambda + k/m` have modulus at most `max(c/m, sqrt(k/m))`; the third
/// eigenvalue is 0 (hysteretic memory). A negative damping fault removes damping: beyond
/// `-c / ((1 - alpha0) kappa)` (-0.0083 with the paper's values) the plant itself is
/// unstable and its run ends in `Diverged`, as it physically must, so it adds nothing here.
/// With the paper's values 6.33 1/s (`|lambda|` = 6.20), 9.41 with a damping fault of 0.2.
pub fn plant_fastest_rate(params: &IsolatorParams, fault: Option<&Fault>) -> f64 {
    let (mut a_max, mut c_eff) = (params.a, params.c);
    match fault {
        Some(Fault {
            kind: FaultKind::Stiffness,
            profile,
        }) => a_max += profile.max().max(0.0),
        Some(Fault {
            kind: FaultKind::Damping,
            profile,
        }) => c_eff += (1.0 - params.alpha0) * params.kappa * profile.max().max(0.0),
        Some(_) | None => {}
    }
    let k = params.kappa * (params.alpha0 + (1.0 - params.alpha0) * a_max);
    (k / params.m).sqrt() + c_eff / params.m
}

/// RK4 sub-steps per output step `dt` of the plant:
/// `n = max(ceil(dt / record dt), ceil(rate dt / Z_MAX))`.
///
/// - **The record's resolution.** `a_g` is linear between the record's samples; RK4 sees it
///   only at its stage times, so a step longer than the record's interval skips samples
///   (at 0.05 s on a 100 Hz record it never sees four of every five) and integrates a
///   different, aliased earthquake: 0.25 mm of El Centro 270's 91 mm peak and 2.9 mm of
///   Loma Prieta 090's 160 mm off at 50 ms (measured, `tests/test_native_rates.py`).
///   Sub-steps no longer than the record's interval see every sample; their cost is that
///   of simulating at the record's own rate.
/// - **Stability**, as in the detector ([`crate::pipeline`]): every sub-step keeps
///   `rate h <= Z_MAX` with [`plant_fastest_rate`], well inside RK4's stability region
///   (`|z| < 2.8` on both axes). With the paper's isolator that binds only above
///   `dt = 0.079 s`; without it one step diverges from `dt = 0.5 s` (`omega h = 3.1`).
///   The hysteretic contraction `n |w|^(n-1) (beta0 |v| + lam v sgn w) / D` is state
///   dependent and not in the bound: 6 1/s at `w0` and 1.5 m/s, within `Z_MAX`'s
///   margin. More than [`MAX_SUBSTEPS`] for stability (a plant far stiffer or more
///   damped than any isolator, or a step far too coarse for it) is refused with the step
///   that would work, as the detector refuses its gains.
///
/// At `dt` up to the record's interval (and up to 0.079 s for the paper's isolator) this is
/// 1: one RK4 step per output sample, as before sub-steps existed.
///
/// Errors: `Parameter` naming `dt` when stability needs more than [`MAX_SUBSTEPS`].
pub fn plant_substeps(
    ground: &GroundMotion,
    params: &IsolatorParams,
    fault: Option<&Fault>,
    dt: f64,
) -> Result<u64> {
    let rate = plant_fastest_rate(params, fault);
    let stability = (rate * dt / Z_MAX).ceil();
    if !(stability <= f64::from(MAX_SUBSTEPS)) {
        return Err(Error::Parameter {
            name: "dt",
            value: dt,
            bound: format!(
                "at most {:e} s for this plant, whose fastest rate is {rate:.4e} 1/s \
                 (sqrt(kappa (alpha0 + (1 - alpha0) A) / m) + c / m, with the fault's \
                 largest dA; {MAX_SUBSTEPS} RK4 sub-steps of rate x step <= {Z_MAX})",
                f64::from(MAX_SUBSTEPS) * Z_MAX / rate
            ),
        });
    }
    let resolution = (dt / ground.dt() * (1.0 - RATIO_SLACK)).ceil();
    let n = resolution.max(stability).max(1.0);
    // Saturates for absurd ratios; the caller refuses the grid then.
    Ok(if n < u64::MAX as f64 {
        n as u64
    } else {
        u64::MAX
    })
}

/// Runs the plant, eqs (1)-(8), from rest with fixed-step RK4 up to `duration` (default:
/// the record's duration), returning it on `t[k] = k dt`. Each output step takes
/// [`plant_substeps`] RK4 steps (one unless `dt` is coarser than the record or than the
/// plant's stability allows). `a_g` is interpolated linearly from the record at every
/// RK4 stage time and is zero after the record ends. A step's end stage sees the fault's
/// limit from the left ([`Profile::before`](crate::Profile::before)), so that a step fault
/// starting or ending on a step boundary keeps RK4's fourth order instead of leaking
/// `h/6` of the fault into the step before it (an O(dt) error: 5e-4 of the peak
/// displacement at dt = 1 ms with a damping fault of 0.2, 3e-10 with the limit).
///
/// Errors: `Parameter` for invalid `params`, `dt`, `duration` or a stiffness fault that
/// makes `A + dA <= 0`; `Diverged` (with the time) when a state becomes non-finite or `|w|`
/// exceeds [`DIVERGENCE_FACTOR`] times the Bouc-Wen bound.
pub fn simulate(
    ground: &GroundMotion,
    params: &IsolatorParams,
    fault: Option<&Fault>,
    dt: f64,
    duration: Option<f64>,
) -> Result<Simulation> {
    PlantRun::new(ground, params, fault, dt, duration)?.run(|_, _| {})
}

/// A plant run whose arguments [`simulate`] has checked, before its first step: the
/// shared front of [`simulate`] and [`crate::simulate_detect`], so that both refuse the
/// same arguments with the same errors and step the plant with the same arithmetic.
pub(crate) struct PlantRun<'a> {
    ground: &'a GroundMotion,
    params: &'a IsolatorParams,
    fault: Option<&'a Fault>,
    dt: f64,
    duration: f64,
    steps: usize,
    substeps: u64,
    w_limit: f64,
}

impl<'a> PlantRun<'a> {
    /// Every check [`simulate`] makes before it allocates, in its order.
    pub(crate) fn new(
        ground: &'a GroundMotion,
        params: &'a IsolatorParams,
        fault: Option<&'a Fault>,
        dt: f64,
        duration: Option<f64>,
    ) -> Result<Self> {
        params.validate()?;
        check_dt(dt)?;
        let duration = duration.unwrap_or_else(|| ground.duration());
        check_param("duration", duration, |v| v >= 0.0, ">= 0")?;
        let w_limit = DIVERGENCE_FACTOR * bouc_wen_bound(params, fault)?;

        // Grid t[k] = k dt; the small allowance keeps a duration that is a multiple of dt
        // (54.0 / 1e-3) from losing its last sample to rounding.
        let steps_f = (duration / dt * (1.0 + 1e-12)).floor();
        if !(steps_f < MAX_SAMPLES as f64) {
            return Err(Error::Parameter {
                name: "duration",
                value: duration,
                bound: format!("at most {MAX_SAMPLES} steps of dt = {dt} s, not {steps_f:e}"),
            });
        }
        let steps = steps_f as usize;
        let substeps = plant_substeps(ground, params, fault, dt)?;
        if !(steps_f * (substeps as f64) < MAX_SAMPLES as f64) {
            return Err(Error::Parameter {
                name: "duration",
                value: duration,
                bound: format!(
                    "at most {MAX_SAMPLES} RK4 steps, not {steps_f:e} steps of dt = {dt} s with \
                     {substeps} sub-steps each (dt / record dt = {:e})",
                    dt / ground.dt()
                ),
            });
        }
        Ok(Self {
            ground,
            params,
            fault,
            dt,
            duration,
            steps,
            substeps,
            w_limit,
        })
    }

    /// Output samples of the run, `steps + 1`.
    pub(crate) fn len(&self) -> usize {
        self.steps + 1
    }

    /// The output step.
    pub(crate) fn dt(&self) -> f64 {
        self.dt
    }

    /// Integrates the plant, handing every output sample `k` (its `x, v, Phi`, `u = 0`)
    /// to `each` as soon as it is on the grid, before the step that leaves it: a consumer
    /// sees the samples in order while they are still in registers and cache.
    #[inline(always)]
    pub(crate) fn run(&self, mut each: impl FnMut(usize, &Sample)) -> Result<Simulation> {
        let Self {
            ground,
            params,
            fault,
            dt,
            duration,
            steps,
            substeps,
            w_limit,
        } = *self;
        let len = steps + 1;
        let mut out = Simulation::default();
        for column in [
            &mut out.t,
            &mut out.x,
            &mut out.v,
            &mut out.w,
            &mut out.phi,
            &mut out.f,
            &mut out.delta_a,
        ] {
            column
                .try_reserve_exact(len)
                .map_err(|_| Error::Parameter {
                    name: "duration",
                    value: duration,
                    bound: format!("small enough for {len} samples of 7 signals to fit in memory"),
                })?;
        }

        let plant = Plant::new(params);
        let inputs = |force: f64, (stiffness_delta, damping_delta): (f64, f64)| PlantInputs {
            force,
            stiffness_delta,
            damping_delta,
            u: 0.0,
        };
        let force_at = |time: f64| -params.m * ground.accel_at(time);
        let split_at = |time: f64| fault.map_or((0.0, 0.0), |f| f.split_at(time));
        let inputs_at = |time: f64| inputs(force_at(time), split_at(time));
        if let Some(i) = ground
            .accel()
            .iter()
            .position(|a| !(params.m * a).is_finite())
        {
            return Err(Error::Input {
                name: "accel",
                problem: format!(
                    "m a_g overflows f64 at sample {i} (a_g = {:e})",
                    ground.accel()[i]
                ),
            });
        }
        let mut y = State::<3>::zeros();
        let mut start = inputs_at(0.0);
        for k in 0..len {
            let time = k as f64 * dt;
            let phi = plant.restoring_force(&y, 0.0);
            if !phi.is_finite() {
                return Err(Error::Diverged {
                    time,
                    reason: format!(
                        "the restoring force overflowed (x = {:e}, w = {:e})",
                        y[0], y[2]
                    ),
                });
            }
            out.t.push(time);
            out.x.push(y[0]);
            out.v.push(y[1]);
            out.w.push(y[2]);
            out.phi.push(phi);
            out.f.push(start.force);
            out.delta_a
                .push(start.stiffness_delta + start.damping_delta);
            each(
                k,
                &Sample {
                    x: y[0],
                    v: y[1],
                    phi,
                    u: 0.0,
                },
            );
            if k == steps {
                break;
            }
            // Stage times as multiples of dt, so that the end of step k is exactly the grid
            // time t[k + 1] (`k dt + dt` can differ from `(k + 1) dt` by an ulp, enough to
            // move a fault's onset by a stage); with one sub-step, (k + 1/2) dt as always.
            for j in 0..substeps {
                let at = |fraction: f64| (k as f64 + fraction) * dt;
                let n = substeps as f64;
                let end_time = if j + 1 == substeps {
                    (k + 1) as f64 * dt
                } else {
                    at((j + 1) as f64 / n)
                };
                let end_force = force_at(end_time);
                // The end stage sees the fault's limit from the left, the next step's start
                // its value at that time (they differ only at a step fault's onset or end).
                let before = fault.map_or((0.0, 0.0), |f| f.split_before(end_time));
                let step = PlantStep {
                    plant: &plant,
                    inputs: [
                        start,
                        inputs_at(at((j as f64 + 0.5) / n)),
                        inputs(end_force, before),
                    ],
                };
                y = rk4_step(&step, &y, dt / n);
                check_state(&y, w_limit, end_time)?;
                start = inputs(end_force, split_at(end_time));
            }
        }
        Ok(out)
    }
}

/// The largest `|w|` the Bouc-Wen model guarantees for this plant and fault:
/// `w0 = (A_max / (beta0 + lam))^(1/n)`, with `A_max = A + max dA` for a stiffness fault.
pub(crate) fn bouc_wen_bound(params: &IsolatorParams, fault: Option<&Fault>) -> Result<f64> {
    let mut a_max = params.a;
    if let Some(Fault {
        kind: FaultKind::Stiffness,
        profile,
    }) = fault
    {
        let a_min = params.a + profile.min();
        if a_min <= 0.0 {
            return Err(Error::Parameter {
                name: "delta_a",
                value: profile.min(),
                bound: format!(
                    "> -A = {} (a stiffness fault must keep A + dA > 0)",
                    -params.a
                ),
            });
        }
        a_max += profile.max();
    }
    let bound = IsolatorParams {
        a: a_max,
        ..*params
    }
    .w0();
    Ok(bound.max(1.0))
}

/// `Err(Diverged)` if the state is non-finite or `|w|` is beyond `w_limit`.
#[inline]
pub(crate) fn check_state(y: &State<3>, w_limit: f64, time: f64) -> Result<()> {
    if !(y[2].abs() <= w_limit) || !y[0].is_finite() || !y[1].is_finite() {
        let reason = if y.iter().all(|s| s.is_finite()) {
            format!(
                "|w| = {:.3e} exceeds {w_limit:.3} ({DIVERGENCE_FACTOR} x the Bouc-Wen bound)",
                y[2].abs()
            )
        } else {
            format!(
                "state became non-finite (x = {}, v = {}, w = {})",
                y[0], y[1], y[2]
            )
        };
        return Err(Error::Diverged { time, reason });
    }
    Ok(())
}
