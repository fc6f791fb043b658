//! The plant with a superstructure ([`Superstructure`]) above the isolated slab: what a
//! building's accelerometers record from a structure that is not rigid. The isolator,
//! its fault and the ground motion are those of [`crate::simulate`] (eqs 1-8, the slab in
//! the place of the paper's single mass, its mass `m` minus the storeys'), integrated by
//! the same fixed-step RK4 with sub-steps sized for the storeys too.

use crate::error::{check_param, Error, Result};
use crate::model::bouc_wen::DIVERGENCE_FACTOR;
use crate::model::fault::{Fault, FaultKind};
use crate::model::ground_motion::GroundMotion;
use crate::model::isolator::BoucWenIsolator;
use crate::model::params::{check_dt, IsolatorParams};
use crate::model::superstructure::Superstructure;
use crate::offline::simulate::{bouc_wen_bound, plant_substeps, Simulation, MAX_SAMPLES};
use crate::rk4::Z_MAX;
use crate::stages::IsolatorModel;

/// A simulated building: the isolator's signals and the absolute accelerations.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BuildingSimulation {
    /// The isolator's signals (`x, v, w, Phi` of the isolator under the slab; `f = -m
    /// a_g` with the isolated total `m`).
    pub sim: Simulation,
    /// Ground acceleration at the grid times [m/s^2].
    pub a_ground: Vec<f64>,
    /// Absolute acceleration of the base slab [m/s^2].
    pub a_base: Vec<f64>,
    /// Absolute floor accelerations [m/s^2], row-major `len x storeys`.
    pub a_floors: Vec<f64>,
    /// Storeys.
    pub storeys: usize,
}

/// The building's equations: `y = [x_0, v_0, w, x_1..x_N, v_1..v_N]` to its rates, and
/// the slab's relative acceleration.
struct Building<'a> {
    params: &'a IsolatorParams,
    isolator: BoucWenIsolator,
    storeys: &'a Superstructure,
    slab: f64,
}

impl Building<'_> {
    /// Rates of `y` into `dy` under ground acceleration `a_g` and fault split `(dA_s,
    /// dA_d)`.
    fn rates(&self, y: &[f64], a_g: f64, (ds, dd): (f64, f64), dy: &mut [f64]) {
        let n = self.storeys.storeys();
        let (k, c) = (self.storeys.stiffness(), self.storeys.damping());
        let (x0, v0, w) = (y[0], y[1], y[2]);
        let pos = |i: usize| if i == 0 { x0 } else { y[2 + i] };
        let vel = |i: usize| if i == 0 { v0 } else { y[2 + n + i] };
        // F_i for i = 1..=N between level i-1 and i.
        let force = |i: usize| k[i - 1] * (pos(i) - pos(i - 1)) + c[i - 1] * (vel(i) - vel(i - 1));
        let phi = self.isolator.restoring_force(x0, v0, w, 0.0);
        let a0 = (-self.slab * a_g - self.params.c * v0 - phi + force(1)) / self.slab;
        dy[0] = v0;
        dy[1] = a0;
        dy[2] = self.isolator.hysteresis_rate(v0, w, 0.0) + (ds * v0 + dd * a0) / self.params.d;
        for i in 1..=n {
            let above = if i < n { force(i + 1) } else { 0.0 };
            let m = self.storeys.masses()[i - 1];
            dy[2 + i] = vel(i);
            dy[2 + n + i] = (-m * a_g - force(i) + above) / m;
        }
    }
}

/// Runs the isolator under `storeys` from rest to `duration` (default the record's) on
/// `t[k] = k dt`.
///
/// Errors: as [`crate::simulate`], and `Parameter` naming `superstructure` when the
/// storeys weigh `params.m` or more (the slab must keep a mass), or `dt` when the
/// storeys need more than [`crate::MAX_SUBSTEPS`] sub-steps.
pub fn simulate_building(
    ground: &GroundMotion,
    params: &IsolatorParams,
    storeys: &Superstructure,
    fault: Option<&Fault>,
    dt: f64,
    duration: Option<f64>,
) -> Result<BuildingSimulation> {
    params.validate()?;
    check_dt(dt)?;
    if fault.is_some_and(Fault::is_voltage_fault) {
        return Err(Error::Input {
            name: "fault",
            problem: "a voltage fault needs a damper; the superstructure plant is passive".into(),
        });
    }
    let slab = params.m - storeys.total_mass();
    if !(slab > 0.0) {
        return Err(Error::Parameter {
            name: "superstructure",
            value: storeys.total_mass(),
            bound: format!(
                "storey masses summing to less than params.m = {} kg (the base slab is m minus them)",
                params.m
            ),
        });
    }
    let duration = duration.unwrap_or_else(|| ground.duration());
    check_param("duration", duration, |v| v >= 0.0, ">= 0")?;
    let steps_f = (duration / dt * (1.0 + 1e-12)).floor();
    if !(steps_f < MAX_SAMPLES as f64) {
        return Err(Error::Parameter {
            name: "duration",
            value: duration,
            bound: format!("at most {MAX_SAMPLES} steps of dt = {dt} s"),
        });
    }
    let steps = steps_f as usize;
    let w_limit = DIVERGENCE_FACTOR * bouc_wen_bound(params, fault)?;
    let plant = plant_substeps(ground, params, fault, dt)?;
    let rate = storeys.fastest_rate(slab);
    let stability = (rate * dt / Z_MAX).ceil();
    if !(stability <= f64::from(crate::MAX_SUBSTEPS)) {
        return Err(Error::Parameter {
            name: "dt",
            value: dt,
            bound: format!(
                "at most {:e} s for these storeys (fastest rate {rate:.4e} 1/s)",
                f64::from(crate::MAX_SUBSTEPS) * Z_MAX / rate
            ),
        });
    }
    let substeps = plant.max(stability as u64).max(1);
    let n = storeys.storeys();
    let dim = 3 + 2 * n;
    let len = steps + 1;
    let building = Building {
        params,
        isolator: BoucWenIsolator::new(params),
        storeys,
        slab,
    };
    let split = |time: f64, left: bool| match fault {
        Some(
            f @ Fault {
                kind: FaultKind::Stiffness,
                ..
            },
        ) => (
            if left {
                f.profile.before(time)
            } else {
                f.profile.at(time)
            },
            0.0,
        ),
        Some(
            f @ Fault {
                kind: FaultKind::Damping,
                ..
            },
        ) => (
            0.0,
            if left {
                f.profile.before(time)
            } else {
                f.profile.at(time)
            },
        ),
        _ => (0.0, 0.0),
    };
    let mut out = BuildingSimulation {
        storeys: n,
        a_floors: vec![0.0; len * n],
        a_ground: vec![0.0; len],
        a_base: vec![0.0; len],
        ..Default::default()
    };
    let s = &mut out.sim;
    for col in [
        &mut s.t,
        &mut s.x,
        &mut s.v,
        &mut s.w,
        &mut s.phi,
        &mut s.f,
        &mut s.delta_a,
    ] {
        *col = vec![0.0; len];
    }
    let mut y = vec![0.0; dim];
    let mut dy = vec![0.0; dim];
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; dim],
        vec![0.0; dim],
        vec![0.0; dim],
        vec![0.0; dim],
        vec![0.0; dim],
    );
    for k in 0..len {
        let time = k as f64 * dt;
        let a_g = ground.accel_at(time);
        let fs = split(time, false);
        building.rates(&y, a_g, fs, &mut dy);
        let s = &mut out.sim;
        s.t[k] = time;
        s.x[k] = y[0];
        s.v[k] = y[1];
        s.w[k] = y[2];
        s.phi[k] = building.isolator.restoring_force(y[0], y[1], y[2], 0.0);
        s.f[k] = -params.m * a_g;
        s.delta_a[k] = fs.0 + fs.1;
        out.a_ground[k] = a_g;
        out.a_base[k] = dy[1] + a_g;
        for i in 0..n {
            out.a_floors[k * n + i] = dy[3 + n + i] + a_g;
        }
        if k == steps {
            break;
        }
        let h = dt / substeps as f64;
        for j in 0..substeps {
            let at = |fraction: f64| (k as f64 + (j as f64 + fraction) / substeps as f64) * dt;
            let t_end = if j + 1 == substeps {
                (k + 1) as f64 * dt
            } else {
                at(1.0)
            };
            let (t0, tm) = (at(0.0), at(0.5));
            building.rates(&y, ground.accel_at(t0), split(t0, false), &mut k1);
            for d in 0..dim {
                tmp[d] = y[d] + 0.5 * h * k1[d];
            }
            building.rates(&tmp, ground.accel_at(tm), split(tm, false), &mut k2);
            for d in 0..dim {
                tmp[d] = y[d] + 0.5 * h * k2[d];
            }
            building.rates(&tmp, ground.accel_at(tm), split(tm, false), &mut k3);
            for d in 0..dim {
                tmp[d] = y[d] + h * k3[d];
            }
            building.rates(&tmp, ground.accel_at(t_end), split(t_end, true), &mut k4);
            for d in 0..dim {
                y[d] += h / 6.0 * (k1[d] + 2.0 * k2[d] + 2.0 * k3[d] + k4[d]);
            }
            if !(y[2].abs() <= w_limit && y.iter().all(|v| v.is_finite())) {
                return Err(Error::Diverged {
                    time: t_end,
                    reason: format!(
                        "the building's state left its bounds (|w| = {:.3e})",
                        y[2].abs()
                    ),
                });
            }
        }
    }
    Ok(out)
}
