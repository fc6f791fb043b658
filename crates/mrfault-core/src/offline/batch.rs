//! Many scenarios at once, in parallel on every core (rayon): Monte Carlo studies over
//! records, parameters and faults. Each scenario runs exactly as the single-scenario call
//! would, so results do not depend on the number of threads.

use rayon::prelude::*;

use crate::error::Result;
use crate::model::fault::Fault;
use crate::model::ground_motion::GroundMotion;
use crate::model::params::{DetectorGains, IsolatorParams};
use crate::offline::detect::{detect, Detection};
use crate::offline::simulate::{simulate, Simulation};

/// One plant run: what [`simulate`] takes.
#[derive(Debug, Clone, Copy)]
pub struct SimulationCase<'a> {
    /// The record.
    pub ground: &'a GroundMotion,
    /// The plant.
    pub params: &'a IsolatorParams,
    /// The fault, if any.
    pub fault: Option<&'a Fault>,
    /// Integration step [s].
    pub dt: f64,
    /// End time [s]; `None` for the record's duration.
    pub duration: Option<f64>,
}

/// One detector run: what [`detect`] takes.
#[derive(Debug, Clone, Copy)]
pub struct DetectionCase<'a> {
    /// Sample times [s].
    pub t: &'a [f64],
    /// Displacement [m].
    pub x: &'a [f64],
    /// Velocity [m/s].
    pub v: &'a [f64],
    /// Restoring force [N].
    pub phi: &'a [f64],
    /// The nominal plant.
    pub params: &'a IsolatorParams,
    /// The detector's gains.
    pub gains: &'a DetectorGains,
}

/// [`simulate`] for every case, in parallel; results in the order of the cases.
pub fn simulate_many(cases: &[SimulationCase<'_>]) -> Vec<Result<Simulation>> {
    cases
        .par_iter()
        .map(|c| simulate(c.ground, c.params, c.fault, c.dt, c.duration))
        .collect()
}

/// [`detect`] for every case, in parallel; results in the order of the cases.
pub fn detect_many(cases: &[DetectionCase<'_>]) -> Vec<Result<Detection>> {
    cases
        .par_iter()
        .map(|c| detect(c.t, c.x, c.v, c.phi, c.params, c.gains))
        .collect()
}
