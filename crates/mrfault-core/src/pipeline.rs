//! The detector's dynamic part: observer (9)-(11) and healthy model (13)-(15) integrated
//! together from sample to sample, shared by the streaming [`crate::Detector`] and the
//! offline [`crate::detect`] so that both follow exactly the same arithmetic.
//!
//! The detector sees only sampled measurements `x, v, Phi`, as in a building. Between two
//! samples its inputs are interpolated linearly, so the RK4 midpoint stage uses the mean of
//! the two samples; one RK4 step spans one sampling interval.

use crate::error::{Error, Result};
use crate::healthy::HealthyModel;
use crate::observer::{Measurement, Observer};
use crate::params::{DetectorGains, IsolatorParams};
use crate::rk4::{rk4_step, Stage, State, System};
use crate::simulate::DIVERGENCE_FACTOR;

/// Pipeline state `[y_hat, z, x_h, y_h, w_h]`.
pub(crate) type PipelineState = State<5>;

/// What the pipeline knows at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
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

/// The evolving part of a [`Pipeline`]; the rest follows from parameters, gains and `dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PipelineSnapshot {
    pub(crate) state: [f64; 5],
    pub(crate) previous: Measurement,
    pub(crate) samples: u64,
    pub(crate) w_limit: f64,
}

/// Observer and healthy model with their state and the last sample seen.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Pipeline {
    params: IsolatorParams,
    observer: Observer,
    healthy: HealthyModel,
    dt: f64,
    state: PipelineState,
    previous: Measurement,
    samples: u64,
    w_limit: f64,
    /// `alpha0 kappa` and `1 / ((1 - alpha0) D kappa)`, for `w_hat` without a division.
    elastic: f64,
    inv_hysteretic: f64,
}

/// The pipeline over one sampling interval, its inputs at the stage instants.
struct PipelineStep<'a> {
    observer: &'a Observer,
    healthy: &'a HealthyModel,
    inputs: [Measurement; 3],
}

impl System<5> for PipelineStep<'_> {
    #[inline(always)]
    fn derivative(&self, stage: Stage, s: &PipelineState) -> PipelineState {
        let y = match stage {
            Stage::Start => &self.inputs[0],
            Stage::Mid => &self.inputs[1],
            Stage::End => &self.inputs[2],
        };
        let (y_hat, z) = (s[0], s[1]);
        let f_hat = self.observer.force_estimate(z, y); // (11)
        let [x_h_dot, y_h_dot, w_h_dot] = self.healthy.derivative(s[2], s[3], s[4], f_hat, y);
        PipelineState::from([
            self.observer.y_hat_rate(y_hat, f_hat, y), // (9)
            self.observer.z_rate(y_hat, z, y),         // (10)
            x_h_dot,                                   // (13)
            y_h_dot,                                   // (14)
            w_h_dot,                                   // (15)
        ])
    }
}

impl Pipeline {
    /// A pipeline for validated parameters, gains and sampling step.
    pub(crate) fn new(params: &IsolatorParams, gains: &DetectorGains, dt: f64) -> Self {
        Self {
            params: *params,
            observer: Observer::new(params, gains),
            healthy: HealthyModel::new(params),
            dt,
            state: PipelineState::zeros(),
            previous: Measurement::default(),
            samples: 0,
            w_limit: DIVERGENCE_FACTOR * params.w0().max(1.0),
            elastic: params.elastic_stiffness(),
            inv_hysteretic: 1.0 / params.hysteretic_force(),
        }
    }

    /// `w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)`, eq (2) inverted.
    #[inline(always)]
    pub(crate) fn w_hat_of(&self, y: &Measurement) -> f64 {
        (y.phi - self.elastic * y.x) * self.inv_hysteretic
    }

    /// Forgets every sample seen.
    pub(crate) fn reset(&mut self) {
        self.state = PipelineState::zeros();
        self.previous = Measurement::default();
        self.samples = 0;
    }

    /// The last sample taken in (zeros before the first).
    pub(crate) fn previous(&self) -> Measurement {
        self.previous
    }

    /// Everything that evolves, for a checkpoint.
    pub(crate) fn snapshot(&self) -> PipelineSnapshot {
        PipelineSnapshot {
            state: self.state.into(),
            previous: self.previous,
            samples: self.samples,
            w_limit: self.w_limit,
        }
    }

    /// Puts back what [`Pipeline::snapshot`] took.
    pub(crate) fn restore(&mut self, snapshot: &PipelineSnapshot) {
        self.state = PipelineState::from(snapshot.state);
        self.previous = snapshot.previous;
        self.samples = snapshot.samples;
        self.w_limit = snapshot.w_limit;
    }

    /// Takes in the next sample (finite values) and returns the signals at it.
    ///
    /// The first sample sets the initial conditions: `y_hat = v`, `f_hat = Phi + c v`
    /// (the force that holds the structure at zero acceleration, exact for a building at
    /// rest), and the healthy model starts on the measured state `x_h = x`, `y_h = v`,
    /// `w_h = w_hat`.
    #[inline]
    pub(crate) fn advance(&mut self, y: Measurement) -> Result<SampleSignals> {
        let w_hat = self.w_hat_of(&y);
        if self.samples == 0 {
            let f0 = y.phi + self.params.c * y.v;
            self.state =
                PipelineState::from([y.v, self.observer.z_for_force(f0, &y), y.x, y.v, w_hat]);
            self.w_limit = self.w_limit.max(DIVERGENCE_FACTOR * w_hat.abs());
        } else {
            let step = PipelineStep {
                observer: &self.observer,
                healthy: &self.healthy,
                inputs: [self.previous, self.previous.midpoint(&y), y],
            };
            let next = rk4_step(&step, &self.state, self.dt);
            self.check(&next)?;
            self.state = next;
        }
        self.previous = y;
        self.samples += 1;
        let s = &self.state;
        let f_hat = self.observer.force_estimate(s[1], &y);
        Ok(SampleSignals {
            f_hat,
            y_hat: s[0],
            y_hat_dot: self.observer.y_hat_rate(s[0], f_hat, &y),
            x_h: s[2],
            y_h: s[3],
            w_h: s[4],
            w_hat,
            w_h_dot: self.healthy.w_rate(s[3], s[4]),
        })
    }

    /// `Err(Diverged)` if a state is non-finite or `|w_h|` is far beyond the Bouc-Wen bound:
    /// the gains or the data drove the observer or the healthy model unstable.
    fn check(&self, next: &PipelineState) -> Result<()> {
        if next.iter().all(|s| s.is_finite()) && next[4].abs() <= self.w_limit {
            return Ok(());
        }
        Err(Error::Diverged {
            time: self.samples as f64 * self.dt,
            reason: format!(
                "detector state left its bounds (y_hat = {:e}, z = {:e}, x_h = {:e}, y_h = {:e}, \
                 w_h = {:e}; |w_h| limit {:.3}); check the gains against dt",
                next[0], next[1], next[2], next[3], next[4], self.w_limit
            ),
        })
    }
}
