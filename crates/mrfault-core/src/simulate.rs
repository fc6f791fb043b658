//! The plant alone driven by a ground-motion record: the "real building" of the paper's
//! experiment, whose sampled `x, v, Phi` feed the detector.

use crate::error::{check_param, Error, Result};
use crate::fault::{Fault, FaultKind};
use crate::ground_motion::GroundMotion;
use crate::params::{check_dt, IsolatorParams};
use crate::plant::{Plant, PlantInputs, PlantStep};
use crate::rk4::{rk4_step, State};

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

/// Runs the plant, eqs (1)-(8), from rest with fixed-step RK4 on `t[k] = k dt` up to
/// `duration` (default: the record's duration). `a_g` is interpolated linearly from the
/// record at every RK4 stage time and is zero after the record ends.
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
    let inputs_at = |time: f64| {
        let (stiffness_delta, damping_delta) = fault.map_or((0.0, 0.0), |f| f.split_at(time));
        PlantInputs {
            force: -params.m * ground.accel_at(time),
            stiffness_delta,
            damping_delta,
            u: 0.0,
        }
    };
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
        if k == steps {
            break;
        }
        // Stage times as multiples of dt, so that the end of step k is exactly the grid
        // time t[k + 1] (`k dt + dt` can differ from `(k + 1) dt` by an ulp, enough to move
        // a fault's onset by a stage).
        let end_time = (k + 1) as f64 * dt;
        let end = inputs_at(end_time);
        let step = PlantStep {
            plant: &plant,
            inputs: [start, inputs_at((k as f64 + 0.5) * dt), end],
        };
        y = rk4_step(&step, &y, dt);
        check_state(&y, w_limit, end_time)?;
        start = end;
    }
    Ok(out)
}

/// The largest `|w|` the Bouc-Wen model guarantees for this plant and fault:
/// `w0 = (A_max / (beta0 + lam))^(1/n)`, with `A_max = A + max dA` for a stiffness fault.
fn bouc_wen_bound(params: &IsolatorParams, fault: Option<&Fault>) -> Result<f64> {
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
fn check_state(y: &State<3>, w_limit: f64, time: f64) -> Result<()> {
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
