//! The plant with the semi-active MR damper under a control law: the simulator of
//! [`crate::offline::simulate`] with the isolator of [`crate::model::mr_damper`], a control stage called
//! once per sample and the current driver's lag.
//!
//! At each sample `k` the control law sees the measured state (`x`, `v`, and `w` from the
//! damper's force), commands `V[k]`, saturated; a voltage fault replaces the driver's
//! input; the effective voltage moves on by (D4) solved over the interval, and the plant
//! takes its RK4 sub-steps with `u` linear between `u[k]` and `u[k+1]`.

use crate::error::{check_param, Error, Result};
use crate::model::bouc_wen::DIVERGENCE_FACTOR;
use crate::model::control::ControlLaw;
use crate::model::fault::Fault;
use crate::model::ground_motion::GroundMotion;
use crate::model::mr_damper::{MrDamper, MrIsolator};
use crate::model::params::{check_dt, IsolatorParams};
use crate::model::plant::{Plant, PlantInputs, PlantStep};
use crate::offline::simulate::{
    bouc_wen_bound, check_state, plant_substeps, Simulation, MAX_SAMPLES,
};
use crate::rk4::{rk4_step, State};

/// A controlled run: the plant's signals and the damper's.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ControlledSimulation {
    /// `t, x, v, w, phi, f, delta_a` as [`crate::offline::simulate`] gives them (`phi` includes
    /// the damper's force, (D1)).
    pub sim: Simulation,
    /// Commanded voltage `V[k]` [V], after saturation (what a detector is given).
    pub voltage: Vec<f64>,
    /// Effective voltage `u[k]` at the damper [V] (after the driver's lag and any fault).
    pub u: Vec<f64>,
    /// The controllable force `u (alpha_b w + c0_b v)` [N].
    pub damper_force: Vec<f64>,
}

/// Runs the plant `params` with the damper `damper` under the control law `control`
/// from rest, as [`crate::offline::simulate`] does (same grid, sub-steps, fault timing and
/// divergence test). A voltage fault ([`crate::FaultKind::Coil`],
/// [`crate::FaultKind::StuckVoltage`]) replaces the driver's input while it acts.
///
/// Errors: as [`crate::offline::simulate`], plus `Parameter` for an invalid damper and `Input` for
/// a voltage record that is not one finite value per sample.
pub fn simulate_controlled(
    ground: &GroundMotion,
    params: &IsolatorParams,
    damper: &MrDamper,
    control: &ControlLaw,
    fault: Option<&Fault>,
    dt: f64,
    duration: Option<f64>,
) -> Result<ControlledSimulation> {
    params.validate()?;
    damper.validate()?;
    check_dt(dt)?;
    let duration = duration.unwrap_or_else(|| ground.duration());
    check_param("duration", duration, |v| v >= 0.0, ">= 0")?;
    let bearing_fault = fault.filter(|f| !f.is_voltage_fault());
    let w_limit = DIVERGENCE_FACTOR * bouc_wen_bound(params, bearing_fault)?;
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
    control.check_len(len)?;
    // Sub-steps for the stiffest and most damped setting (V_max): kappa scaled so that
    // the small-amplitude stiffness is that of alpha(V_max), c raised by c0_b V_max.
    let k0 = params.small_amplitude_stiffness();
    let k_max = k0 + damper.alpha_b * damper.v_max * params.a / params.d;
    let stiffest = IsolatorParams {
        kappa: params.kappa * k_max / k0,
        c: params.c + damper.c0_b * damper.v_max,
        ..*params
    };
    let substeps = plant_substeps(ground, &stiffest, bearing_fault, dt)?;

    let mut out = ControlledSimulation::default();
    let sim = &mut out.sim;
    for column in [
        &mut sim.t,
        &mut sim.x,
        &mut sim.v,
        &mut sim.w,
        &mut sim.phi,
        &mut sim.f,
        &mut sim.delta_a,
        &mut out.voltage,
        &mut out.u,
        &mut out.damper_force,
    ] {
        column
            .try_reserve_exact(len)
            .map_err(|_| Error::Parameter {
                name: "duration",
                value: duration,
                bound: format!("small enough for {len} samples of 10 signals to fit in memory"),
            })?;
    }
    let isolator = MrIsolator::new(params, damper);
    let plant = Plant::with_isolator(params, isolator);
    let force_at = |time: f64| -params.m * ground.accel_at(time);
    let split_at = |time: f64| bearing_fault.map_or((0.0, 0.0), |f| f.split_at(time));
    let inputs = |force: f64, (stiffness_delta, damping_delta): (f64, f64), u: f64| PlantInputs {
        force,
        stiffness_delta,
        damping_delta,
        u,
    };
    let decay = damper.decay(dt);
    let mut y = State::<3>::zeros();
    let mut u = 0.0;
    for k in 0..len {
        let time = k as f64 * dt;
        let phi = plant.restoring_force(&y, u);
        if !phi.is_finite() {
            return Err(Error::Diverged {
                time,
                reason: format!(
                    "the restoring force overflowed (x = {:e}, w = {:e})",
                    y[0], y[2]
                ),
            });
        }
        let per_volt = isolator.force_per_volt(y[1], y[2]);
        let commanded = damper.saturate(control.command(k, damper.v_max, y[1], per_volt, u));
        let split = split_at(time);
        sim.t.push(time);
        sim.x.push(y[0]);
        sim.v.push(y[1]);
        sim.w.push(y[2]);
        sim.phi.push(phi);
        sim.f.push(force_at(time));
        sim.delta_a.push(split.0 + split.1);
        out.voltage.push(commanded);
        out.u.push(u);
        out.damper_force.push(u * per_volt);
        if k == steps {
            break;
        }
        // The driver's input: the command, or what a voltage fault imposes.
        let driven = fault
            .and_then(|f| f.voltage_override_at(time))
            .map_or(commanded, |level| damper.saturate(level));
        let u_next = MrDamper::next_voltage(u, driven, decay);
        let n = substeps as f64;
        let mut start = inputs(force_at(time), split, u);
        for j in 0..substeps {
            let at = |fraction: f64| (k as f64 + fraction) * dt;
            let end_time = if j + 1 == substeps {
                (k + 1) as f64 * dt
            } else {
                at((j + 1) as f64 / n)
            };
            let lerp = |s: f64| u + s * (u_next - u);
            let u_end = if j + 1 == substeps {
                u_next
            } else {
                lerp((j + 1) as f64 / n)
            };
            let end_force = force_at(end_time);
            let before = bearing_fault.map_or((0.0, 0.0), |f| f.split_before(end_time));
            let mid = at((j as f64 + 0.5) / n);
            let step = PlantStep {
                plant: &plant,
                inputs: [
                    start,
                    inputs(force_at(mid), split_at(mid), lerp((j as f64 + 0.5) / n)),
                    inputs(end_force, before, u_end),
                ],
            };
            y = rk4_step(&step, &y, dt / n);
            check_state(&y, w_limit, end_time)?;
            start = inputs(end_force, split_at(end_time), u_end);
        }
        u = u_next;
    }
    Ok(out)
}
