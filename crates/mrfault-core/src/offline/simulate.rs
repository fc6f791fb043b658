//! The plant alone driven by a ground-motion record: the "real building" of the paper's
//! experiment, whose sampled `x, v, Phi` feed the detector.

use crate::error::{check_param, Error, Result};
use crate::model::bouc_wen::DIVERGENCE_FACTOR;
use crate::model::fault::{Fault, FaultKind, Profile};
use crate::model::ground_motion::GroundMotion;
use crate::model::params::{check_dt, IsolatorParams};
use crate::model::plant::{Plant, PlantInputs, PlantStep};
use crate::rk4::{rk4_step, State, MAX_SUBSTEPS, Z_MAX};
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

/// The columns of a [`Simulation`] as caller-owned slices, all of one length: where
/// [`simulate_into_columns`] writes a run (the Python bindings hand it the buffers of the
/// NumPy arrays of an earlier result, so that a repeated run writes into memory that is
/// already mapped).
#[derive(Debug)]
pub struct SimulationColumns<'a> {
    /// Time [s].
    pub t: &'a mut [f64],
    /// Displacement `x` [m].
    pub x: &'a mut [f64],
    /// Velocity `v` [m/s].
    pub v: &'a mut [f64],
    /// Bouc-Wen variable `w` [-].
    pub w: &'a mut [f64],
    /// Restoring force `Phi` [N], eq (2).
    pub phi: &'a mut [f64],
    /// Seismic force `f = -m a_g` [N].
    pub f: &'a mut [f64],
    /// Fault size `dA(t)` [-].
    pub delta_a: &'a mut [f64],
}

impl SimulationColumns<'_> {
    /// `Err(Input)` naming `out` unless every column holds `len` samples.
    fn check_len(&self, len: usize) -> Result<()> {
        let lengths = [
            ("t", self.t.len()),
            ("x", self.x.len()),
            ("v", self.v.len()),
            ("w", self.w.len()),
            ("phi", self.phi.len()),
            ("f", self.f.len()),
            ("delta_a", self.delta_a.len()),
        ];
        match lengths.iter().find(|(_, l)| *l != len) {
            None => Ok(()),
            Some((column, l)) => Err(Error::Input {
                name: "out",
                problem: format!(
                    "column `{column}` has length {l}, this run has {len} samples \
                     (floor(duration / dt) + 1)"
                ),
            }),
        }
    }
}

impl Simulation {
    /// Its columns as slices, for [`simulate_into_columns`].
    pub fn columns_mut(&mut self) -> SimulationColumns<'_> {
        SimulationColumns {
            t: &mut self.t,
            x: &mut self.x,
            v: &mut self.v,
            w: &mut self.w,
            phi: &mut self.phi,
            f: &mut self.f,
            delta_a: &mut self.delta_a,
        }
    }

    /// Gives every column `len` samples in place: a longer column is truncated, a
    /// shorter one grows, reallocating only when its capacity is short of `len`. A column
    /// already of that length is left as it is (its values are overwritten by the run).
    ///
    /// Errors: `Parameter` naming `duration` (its value given) if memory runs out.
    fn set_len(&mut self, len: usize, duration: f64) -> Result<()> {
        for column in [
            &mut self.t,
            &mut self.x,
            &mut self.v,
            &mut self.w,
            &mut self.phi,
            &mut self.f,
            &mut self.delta_a,
        ] {
            column.truncate(len);
            column
                .try_reserve_exact(len - column.len())
                .map_err(|_| Error::Parameter {
                    name: "duration",
                    value: duration,
                    bound: format!("small enough for {len} samples of 7 signals to fit in memory"),
                })?;
            column.resize(len, 0.0);
        }
        Ok(())
    }
}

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
/// - **Stability**, as in the detector ([`crate::detector::pipeline`]): every sub-step keeps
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
    let mut out = Simulation::default();
    simulate_into(ground, params, fault, dt, duration, &mut out)?;
    Ok(out)
}

/// [`simulate`] into a caller-owned `out`, typically the result of an earlier run reused:
/// every column is set to the run's length in place (truncated or grown; no reallocation
/// while its capacity suffices, so a run of the same length as the last allocates
/// nothing and writes into memory that is already mapped), then overwritten. The values
/// are those [`simulate`] returns, bit for bit.
///
/// Errors: as [`simulate`]. After an argument error `out` is unchanged; after `Diverged`
/// its columns have the run's length and hold the samples up to the divergence, the rest
/// is unspecified.
pub fn simulate_into(
    ground: &GroundMotion,
    params: &IsolatorParams,
    fault: Option<&Fault>,
    dt: f64,
    duration: Option<f64>,
    out: &mut Simulation,
) -> Result<()> {
    let run = PlantRun::new(ground, params, fault, dt, duration)?;
    run.prepare(out)?;
    run.run(out.columns_mut(), |_, _| {})
}

/// [`simulate`] into caller-owned slices, each of exactly the run's length
/// (`floor(duration / dt) + 1`, what [`simulate`] returns).
///
/// Errors: as [`simulate`], and `Input` naming `out` when a column's length differs from
/// the run's (checked before anything is written). After `Diverged` the columns hold the
/// samples up to the divergence, the rest is unspecified.
pub fn simulate_into_columns(
    ground: &GroundMotion,
    params: &IsolatorParams,
    fault: Option<&Fault>,
    dt: f64,
    duration: Option<f64>,
    out: SimulationColumns<'_>,
) -> Result<()> {
    let run = PlantRun::new(ground, params, fault, dt, duration)?;
    out.check_len(run.len())?;
    run.check_record()?;
    run.run(out, |_, _| {})
}

/// A plant run whose arguments [`simulate`] has checked, before its first step: the
/// shared front of [`simulate`] and [`crate::offline::simulate_detect`], so that both refuse the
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

    /// Sizes `out` for the run ([`Simulation::set_len`]) and checks the record
    /// ([`PlantRun::check_record`]), the checks [`simulate`] makes before its first step.
    pub(crate) fn prepare(&self, out: &mut Simulation) -> Result<()> {
        out.set_len(self.len(), self.duration)?;
        self.check_record()
    }

    /// `Err(Input)` naming `accel` if `m a_g` overflows at a sample of the record.
    pub(crate) fn check_record(&self) -> Result<()> {
        let (ground, m) = (self.ground, self.params.m);
        match ground.accel().iter().position(|a| !(m * a).is_finite()) {
            None => Ok(()),
            Some(i) => Err(Error::Input {
                name: "accel",
                problem: format!(
                    "m a_g overflows f64 at sample {i} (a_g = {:e})",
                    ground.accel()[i]
                ),
            }),
        }
    }

    /// Integrates the plant into `out` (columns of [`PlantRun::len`] samples each, which
    /// the caller has checked, as it has the record), handing every output sample `k`
    /// (its `x, v, Phi`, `u = 0`) to `each` as soon as it is on the grid, before the step
    /// that leaves it: a consumer sees the samples in order while they are still in
    /// registers and cache.
    ///
    /// The loop writes through slices cut to the run's length, so that no store is
    /// bounds-checked, and its divergence checks are single predicted branches whose
    /// errors are built out of line ([`diverged`], [`phi_overflowed`]).
    #[inline(always)]
    pub(crate) fn run(
        &self,
        out: SimulationColumns<'_>,
        mut each: impl FnMut(usize, &Sample),
    ) -> Result<()> {
        let Self {
            ground,
            params,
            fault,
            dt,
            steps,
            substeps,
            w_limit,
            ..
        } = *self;
        let len = steps + 1;
        let SimulationColumns {
            t: t_out,
            x: x_out,
            v: v_out,
            w: w_out,
            phi: phi_out,
            f: f_out,
            delta_a: delta_a_out,
        } = out;
        let (t_out, x_out, v_out, w_out) = (
            &mut t_out[..len],
            &mut x_out[..len],
            &mut v_out[..len],
            &mut w_out[..len],
        );
        let (phi_out, f_out, delta_a_out) = (
            &mut phi_out[..len],
            &mut f_out[..len],
            &mut delta_a_out[..len],
        );

        let plant = Plant::new(params);
        let split = FaultSplit::new(fault);
        let inputs = |force: f64, (stiffness_delta, damping_delta): (f64, f64)| PlantInputs {
            force,
            stiffness_delta,
            damping_delta,
            u: 0.0,
        };
        let force_at = |time: f64| -params.m * ground.accel_at(time);
        let inputs_at = |time: f64| inputs(force_at(time), split.at(time));
        let mut y = State::<3>::zeros();
        let mut start = inputs_at(0.0);
        for k in 0..len {
            let time = k as f64 * dt;
            let phi = plant.restoring_force(&y, 0.0);
            if !phi.is_finite() {
                return Err(phi_overflowed(&y, time));
            }
            t_out[k] = time;
            x_out[k] = y[0];
            v_out[k] = y[1];
            w_out[k] = y[2];
            phi_out[k] = phi;
            f_out[k] = start.force;
            delta_a_out[k] = start.stiffness_delta + start.damping_delta;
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
                let step = PlantStep {
                    plant: &plant,
                    inputs: [
                        start,
                        inputs_at(at((j as f64 + 0.5) / n)),
                        inputs(end_force, split.before(end_time)),
                    ],
                };
                y = rk4_step(&step, &y, dt / n);
                if !state_is_bounded(&y, w_limit) {
                    return Err(diverged(&y, w_limit, end_time));
                }
                start = inputs(end_force, split.at(end_time));
            }
        }
        Ok(())
    }
}

/// A fault's `dA` split by kind, the kind resolved once per run: the plant's inputs at
/// a stage are a match on this (always the same arm, so a predicted branch) and, for a
/// step profile, two comparisons, all inlined into the step loop. The values are those
/// of [`Fault::split_at`] and [`Fault::split_before`], bit for bit.
#[derive(Clone, Copy)]
enum FaultSplit<'a> {
    /// No fault, or one that acts on a damper's voltage: `(0, 0)`.
    Healthy,
    /// `(dA, 0)`.
    Stiffness(&'a Profile),
    /// `(0, dA)`.
    Damping(&'a Profile),
}

impl<'a> FaultSplit<'a> {
    fn new(fault: Option<&'a Fault>) -> Self {
        match fault {
            Some(Fault {
                kind: FaultKind::Stiffness,
                profile,
            }) => Self::Stiffness(profile),
            Some(Fault {
                kind: FaultKind::Damping,
                profile,
            }) => Self::Damping(profile),
            Some(_) | None => Self::Healthy,
        }
    }

    /// `(stiffness dA, damping dA)` at `time`.
    #[inline(always)]
    fn at(self, time: f64) -> (f64, f64) {
        match self {
            Self::Healthy => (0.0, 0.0),
            Self::Stiffness(p) => (p.at(time), 0.0),
            Self::Damping(p) => (0.0, p.at(time)),
        }
    }

    /// The same, the limit from the left ([`Profile::before`]).
    #[inline(always)]
    fn before(self, time: f64) -> (f64, f64) {
        match self {
            Self::Healthy => (0.0, 0.0),
            Self::Stiffness(p) => (p.before(time), 0.0),
            Self::Damping(p) => (0.0, p.before(time)),
        }
    }
}

/// The `Diverged` error of a restoring force that overflowed at `time`.
#[cold]
#[inline(never)]
fn phi_overflowed(y: &State<3>, time: f64) -> Error {
    Error::Diverged {
        time,
        reason: format!(
            "the restoring force overflowed (x = {:e}, w = {:e})",
            y[0], y[2]
        ),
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

/// Whether the state is finite and `|w|` within `w_limit` (the test [`check_state`] makes).
#[inline(always)]
pub(crate) fn state_is_bounded(y: &State<3>, w_limit: f64) -> bool {
    y[2].abs() <= w_limit && y[0].is_finite() && y[1].is_finite()
}

/// `Err(Diverged)` if the state is non-finite or `|w|` is beyond `w_limit`.
#[inline]
pub(crate) fn check_state(y: &State<3>, w_limit: f64, time: f64) -> Result<()> {
    if !state_is_bounded(y, w_limit) {
        return Err(diverged(y, w_limit, time));
    }
    Ok(())
}

/// The `Diverged` error of a state that left its bounds at `time`.
#[cold]
#[inline(never)]
fn diverged(y: &State<3>, w_limit: f64, time: f64) -> Error {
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
    Error::Diverged { time, reason }
}
