//! The detector's dynamic part: a [`DisturbanceObserver`] (eqs 9-11) and a
//! [`HealthyModel`] (eqs 13-15) integrated together from sample to sample, shared by the
//! streaming [`crate::Detector`] and the offline [`crate::offline::detect`] so that both follow
//! exactly the same arithmetic.
//!
//! The detector sees only sampled measurements, as in a building. Between two samples its
//! inputs are interpolated linearly, so the RK4 midpoint stage uses the mean of the two
//! samples.
//!
//! **Sub-steps.** The observer's error decays at `lambda = max(k1, k2)` (eqs 9-10), far
//! faster than the structure moves. RK4 on `y' = -lambda y` multiplies by
//! `R(z) = 1 - z + z^2/2 - z^3/6 + z^4/24`, `z = lambda h`, which is stable only for
//! `z < 2.785` and matches `exp(-z)` to `z^5/120` for small `z`. The paper's design
//! (`k = 400` at 1 kHz) runs at `z = 0.4`; at 100 Hz one step per sample would be `z = 4`,
//! outside the stability region, and the detector diverges within 0.1 s. So each sampling
//! interval is split into `n = ceil(lambda dt / Z_MAX)` RK4 steps, `Z_MAX = 0.5`: every
//! rate runs at least as accurately as in the paper's own configuration (local error
//! `exp(-z) - R(z)` at most 2.8e-4 of the error, against 6.7e-5 at `z = 0.4`), and the
//! paper's 1 kHz configuration keeps one step per sample, bit for bit. 200 Hz takes 4
//! sub-steps, 100 Hz 8, 50 Hz 16. Inputs inside the interval are the same linear
//! interpolation of the two samples.

use serde::{Deserialize, Serialize};

use crate::detector::healthy::BoucWenHealthyModel;
use crate::detector::observer::LyapunovObserver;
use crate::error::{Error, Result};
use crate::lane::Real;
use crate::model::bouc_wen::{BoucWen, DIVERGENCE_FACTOR};
use crate::model::isolator::BoucWenIsolator;
use crate::rk4::{rk4, rk4_step, Rates, Stage, State, System, MAX_SUBSTEPS, Z_MAX};
use crate::sample::{Measured, Sample};
use crate::stages::{DisturbanceObserver, HealthyModel, IsolatorModel};

/// Pipeline state `[observer (2), healthy model (3)]`, `[y_hat, z, x_h, y_h, w_h]` for the
/// paper's blocks.
pub(crate) type PipelineState = State<5>;

/// What the pipeline knows at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SampleSignals {
    /// Seismic force estimate `f_hat` [N], eq (11).
    pub f_hat: f64,
    /// Filtered velocity `y_hat` [m/s].
    pub y_hat: f64,
    /// Acceleration estimate `y_hat'` [m/s^2], eq (9).
    pub y_hat_dot: f64,
    /// Healthy-model displacement `x_h` [m].
    pub x_h: f64,
    /// Healthy-model velocity `y_h` [m/s].
    pub y_h: f64,
    /// Healthy-model Bouc-Wen variable `w_h` [-].
    pub w_h: f64,
    /// Bouc-Wen variable recovered from the measurements, `w_hat` [-] (eq 2 inverted).
    pub w_hat: f64,
    /// Healthy-model rate `w_h'` [1/s], eq (15).
    pub w_h_dot: f64,
}

/// The evolving part of a [`Pipeline`]; the rest follows from its stages and `dt`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct PipelineSnapshot {
    pub(crate) state: [f64; 5],
    pub(crate) w_limit: f64,
}

/// Observer and healthy model with their state. The samples themselves (the previous one
/// included) are the caller's, kept in its [`crate::detector::input_window::InputWindow`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Pipeline<O, H> {
    observer: O,
    healthy: H,
    dt: f64,
    /// RK4 steps per sampling interval, and their length `dt / substeps`.
    substeps: u32,
    h: f64,
    state: PipelineState,
    w_limit: f64,
}

/// The pipeline over one sampling interval, its inputs at the stage instants.
struct PipelineStep<'a, O, H> {
    observer: &'a O,
    healthy: &'a H,
    inputs: [Sample; 3],
}

impl<O: DisturbanceObserver, H: HealthyModel> System<5> for PipelineStep<'_, O, H> {
    #[inline(always)]
    fn derivative(&self, stage: Stage, s: &PipelineState) -> PipelineState {
        let y = match stage {
            Stage::Start => &self.inputs[0],
            Stage::Mid => &self.inputs[1],
            Stage::End => &self.inputs[2],
        };
        let observed = [s[0], s[1]];
        let f_hat = self.observer.force_estimate(&observed, y); // (11)
        let [y_hat_dot, z_dot] = self.observer.rates(&observed, f_hat, y); // (9), (10)
        let [x_h_dot, y_h_dot, w_h_dot] = self.healthy.rates(&[s[2], s[3], s[4]], f_hat, y); // (13)-(15)
        PipelineState::from([y_hat_dot, z_dot, x_h_dot, y_h_dot, w_h_dot])
    }
}

impl<O: DisturbanceObserver, H: HealthyModel> Pipeline<O, H> {
    /// The RK4 steps per sampling interval `dt` for an observer relaxing at `rate`, or
    /// `Err(Parameter)` naming `dt` and what would work.
    pub(crate) fn substeps_for(rate: f64, dt: f64) -> Result<u32> {
        let n = (rate * dt / Z_MAX).ceil().max(1.0);
        if !(n <= f64::from(MAX_SUBSTEPS)) {
            return Err(Error::Parameter {
                name: "dt",
                value: dt,
                bound: format!(
                    "at most {:e} s for observer gains up to {rate} 1/s ({MAX_SUBSTEPS} RK4 \
                     sub-steps of rate x step <= {Z_MAX}); sample faster or lower k1, k2",
                    f64::from(MAX_SUBSTEPS) * Z_MAX / rate
                ),
            });
        }
        Ok(n as u32)
    }

    /// A pipeline of validated stages for sampling step `dt` (checked with
    /// [`Pipeline::substeps_for`] by the caller).
    pub(crate) fn new(observer: O, healthy: H, dt: f64) -> Self {
        let substeps = Self::substeps_for(observer.fastest_rate(), dt).unwrap_or(MAX_SUBSTEPS);
        Self {
            observer,
            healthy,
            dt,
            substeps,
            h: dt / f64::from(substeps),
            state: PipelineState::zeros(),
            w_limit: DIVERGENCE_FACTOR * healthy.isolator().w_bound().max(1.0),
        }
    }

    /// The isolator model of the healthy model.
    #[inline(always)]
    pub(crate) fn isolator(&self) -> &H::Isolator {
        self.healthy.isolator()
    }

    /// `w_hat`, eq (2) inverted.
    #[inline(always)]
    pub(crate) fn w_hat_of(&self, y: &Sample) -> f64 {
        self.healthy.isolator().hysteretic_state(y)
    }

    /// Forgets every sample seen.
    pub(crate) fn reset(&mut self) {
        self.state = PipelineState::zeros();
    }

    /// The sampling step [s].
    #[inline(always)]
    pub(crate) fn dt(&self) -> f64 {
        self.dt
    }

    /// RK4 steps per sampling interval.
    pub(crate) fn substeps(&self) -> u32 {
        self.substeps
    }

    /// Everything that evolves, for a checkpoint.
    pub(crate) fn snapshot(&self) -> PipelineSnapshot {
        PipelineSnapshot {
            state: self.state.into(),
            w_limit: self.w_limit,
        }
    }

    /// Puts back what [`Pipeline::snapshot`] took.
    pub(crate) fn restore(&mut self, snapshot: &PipelineSnapshot) {
        self.state = PipelineState::from(snapshot.state);
        self.w_limit = snapshot.w_limit;
    }

    /// Takes in sample number `index` (finite values; `previous` is sample `index - 1`,
    /// ignored for the first) and returns the signals at it.
    ///
    /// The first sample sets the initial conditions: the observer's own (for the paper's,
    /// `y_hat = v` and `f_hat = Phi + c v`, the force that holds the structure at zero
    /// acceleration, exact for a building at rest), and the healthy model starts on the
    /// measured state `x_h = x`, `y_h = v`, `w_h = w_hat`.
    #[inline]
    pub(crate) fn advance(
        &mut self,
        index: u64,
        previous: &Sample,
        y: Sample,
    ) -> Result<SampleSignals> {
        let w_hat = self.w_hat_of(&y);
        if index == 0 {
            let [s0, s1] = self.observer.initial_state(&y);
            self.state = PipelineState::from([s0, s1, y.x, y.v, w_hat]);
            self.w_limit = self.w_limit.max(DIVERGENCE_FACTOR * w_hat.abs());
        } else if self.substeps == 1 {
            let step = PipelineStep {
                observer: &self.observer,
                healthy: &self.healthy,
                inputs: [*previous, previous.midpoint(&y), y],
            };
            let next = rk4_step(&step, &self.state, self.dt);
            self.check(index, &next)?;
            self.state = next;
        } else {
            let n = f64::from(self.substeps);
            let mut next = self.state;
            let mut start = *previous;
            for j in 1..=self.substeps {
                let end = if j == self.substeps {
                    y
                } else {
                    previous.lerp(&y, f64::from(j) / n)
                };
                let step = PipelineStep {
                    observer: &self.observer,
                    healthy: &self.healthy,
                    inputs: [start, previous.lerp(&y, (f64::from(j) - 0.5) / n), end],
                };
                next = rk4_step(&step, &next, self.h);
                start = end;
            }
            self.check(index, &next)?;
            self.state = next;
        }
        Ok(self.signals_at(&y, w_hat))
    }

    /// The signals at the current state for the sample `y` it was advanced to, whose
    /// `w_hat` is given (recomputing them gives the same bits as [`Pipeline::advance`]).
    #[inline(always)]
    pub(crate) fn signals_at(&self, y: &Sample, w_hat: f64) -> SampleSignals {
        let s = &self.state;
        let observed = [s[0], s[1]];
        let modelled = [s[2], s[3], s[4]];
        let f_hat = self.observer.force_estimate(&observed, y);
        SampleSignals {
            f_hat,
            y_hat: self.observer.filtered_velocity(&observed),
            y_hat_dot: self.observer.acceleration_estimate(&observed, f_hat, y),
            x_h: s[2],
            y_h: s[3],
            w_h: s[4],
            w_hat,
            w_h_dot: self.healthy.hysteresis_rate(&modelled, y),
        }
    }

    /// `Err(Diverged)` if a state is non-finite or `|w_h|` is far beyond the Bouc-Wen bound:
    /// the gains or the data drove the observer or the healthy model unstable.
    fn check(&self, index: u64, next: &PipelineState) -> Result<()> {
        if next.iter().all(|s| s.is_finite()) && next[4].abs() <= self.w_limit {
            return Ok(());
        }
        Err(Error::Diverged {
            time: index as f64 * self.dt,
            reason: format!(
                "detector state left its bounds (y_hat = {:e}, z = {:e}, x_h = {:e}, y_h = {:e}, \
                 w_h = {:e}; |w_h| limit {:.3}); check the gains against dt",
                next[0], next[1], next[2], next[3], next[4], self.w_limit
            ),
        })
    }
}

/// The paper's observer and healthy model, one model for every lane of the number type
/// `T` (the sweep kernel's eight scenarios share the detector; their plants may differ).
/// Its equations are the stages' own ([`LyapunovObserver::force_of`] and the rest, which
/// the [`DisturbanceObserver`] and [`HealthyModel`] implementations call), composed as
/// [`PipelineStep`] composes them for one passive sample with one RK4 step per interval.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PaperPipeline<T> {
    observer: LyapunovObserver,
    healthy: BoucWenHealthyModel,
    /// The model's isolator and law in every lane.
    isolator: BoucWenIsolator<T>,
    law: BoucWen<T>,
}

/// A [`PaperPipeline`] over one sampling interval, its inputs at the stage instants.
struct PaperPipelineStep<'a, T> {
    pipeline: &'a PaperPipeline<T>,
    inputs: [Measured<T>; 3],
}

impl<T: Real> Rates<T, 5> for PaperPipelineStep<'_, T> {
    #[inline(always)]
    fn rates(&self, stage: Stage, s: &[T; 5]) -> [T; 5] {
        self.pipeline.derivative(s, &self.inputs[stage.index()])
    }
}

impl<T: Real> PaperPipeline<T> {
    pub(crate) fn new(observer: &LyapunovObserver, healthy: &BoucWenHealthyModel) -> Self {
        let isolator = BoucWenIsolator::gather(&vec![*healthy.isolator(); T::WIDTH])
            .expect("one isolator has one exponent");
        Self {
            observer: *observer,
            healthy: *healthy,
            isolator,
            law: *isolator.law(),
        }
    }

    /// `w_hat`, eq (2) inverted.
    #[inline(always)]
    pub(crate) fn w_hat(&self, y: &Measured<T>) -> T {
        self.isolator.w_of(y.x, y.phi)
    }

    /// The state `[y_hat, z, x_h, y_h, w_h]` at the first sample (as [`Pipeline::advance`]).
    #[inline(always)]
    pub(crate) fn initial(&self, y: &Measured<T>, w_hat: T) -> [T; 5] {
        let [s0, s1] = self.observer.initial_of(y);
        [s0, s1, y.x, y.v, w_hat]
    }

    /// The right-hand side, eqs (9)-(11) and (13)-(15).
    #[inline(always)]
    fn derivative(&self, s: &[T; 5], y: &Measured<T>) -> [T; 5] {
        let f_hat = self.observer.force_of(s[1], y); // (11)
        let y_hat_dot = self.observer.acceleration_of(s[0], f_hat, y); // (9)
        let z_dot = self.observer.z_rate_of(s[0], s[1], y); // (10)
        let modelled = [s[2], s[3], s[4]];
        let coefficients = self.isolator.coefficients();
        let y_h_dot = self
            .healthy
            .velocity_rate_of(coefficients, &modelled, f_hat, y); // (14)
        let w_h_dot = self.law.rate(s[3], s[4]); // (15)
        [y_hat_dot, z_dot, s[3], y_h_dot, w_h_dot]
    }

    /// One RK4 step over a sampling interval from `previous` to `y`, inputs interpolated
    /// linearly as in [`Pipeline::advance`].
    #[inline(always)]
    pub(crate) fn step(
        &self,
        s: &[T; 5],
        previous: &Measured<T>,
        y: &Measured<T>,
        h: f64,
    ) -> [T; 5] {
        let step = PaperPipelineStep {
            pipeline: self,
            inputs: [*previous, previous.midpoint(y), *y],
        };
        rk4(&step, s, h)
    }

    /// `y_hat'` (9) and `w_h'` (15) at the sample `y` once the state `s` has reached it
    /// (as [`Pipeline::signals_at`]).
    #[inline(always)]
    pub(crate) fn signals(&self, s: &[T; 5], y: &Measured<T>) -> [T; 2] {
        let f_hat = self.observer.force_of(s[1], y);
        [
            self.observer.acceleration_of(s[0], f_hat, y),
            self.law.rate(s[3], s[4]),
        ]
    }
}
