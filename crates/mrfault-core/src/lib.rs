//! # mrfault-core
//!
//! Observer-based fault detection for magnetorheological dampers and hysteretic
//! base isolators, after Y. Vidal, L. Acho, F. Pozo, *Fault Detection for
//! Magnetorheological Dampers in Base-Isolation Systems*, NOLCOS 2010.
//!
//! Equations (numbered as in the paper):
//!
//! ```text
//! (1)     m x'' + c x' + Phi = f(t),             f = -m a_g
//! (2)     Phi = alpha0 kappa x + (1 - alpha0) D kappa w
//! (3)     w'  = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D + Delta(t)
//! (7)     stiffness fault  Delta = dA(t) v  / D
//! (8)     damping fault    Delta = dA(t) v' / D
//! (9)     y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m
//! (10)    z'     = -k2 z - y_hat + (k2 c - k2^2 m) v - k2 x + k2 Phi
//! (11)    f_hat  = z + x + k2 m v
//! (13-15) x_h' = y_h,
//!         y_h' = f_hat/m - (c/m) y_h - (alpha0 kappa/m) x_h - ((1-alpha0) D kappa/m) w_h + u,
//!         w_h' = (A y_h - beta0 |y_h| |w_h|^(n-1) w_h - lam y_h |w_h|^n) / D,
//!         u    = -(Phi - alpha0 kappa x)/m + ((1-alpha0) D kappa/m) w_h
//! (16)    r = K (w_hat' - w_h'),   w_hat = (Phi - alpha0 kappa x) / ((1-alpha0) D kappa)
//! ```
//!
//! * [`simulate`] integrates the plant (1)-(8) under a [`GroundMotion`] and a [`Fault`].
//! * [`Monitor`] runs the detector sample by sample with a fixed lag and no allocation per
//!   step, and turns residuals into fault sizes, verdicts and alarm events; [`Detector`]
//!   is its residual-only part.
//! * [`detect`] / [`detect_with`] run the same stages offline over a whole record;
//!   [`simulate_detect`] simulates and detects one trajectory in a single pass.
//! * Each block is a trait in [`stages`] with the paper's block as the default:
//!   [`IsolatorModel`] ([`BoucWenIsolator`]), [`DisturbanceObserver`]
//!   ([`LyapunovObserver`]), [`HealthyModel`] ([`BoucWenHealthyModel`]),
//!   [`Differentiator`] ([`CubicSplineDifferentiator`]) and [`DecisionStage`]
//!   ([`FaultEstimator`], beyond the paper: least squares on the regressors `K v / D` and
//!   `K v' / D`).
//! * [`SensorNoise`] measures a simulation as real sensors would (white noise, bias,
//!   quantisation, decimation), from a seed, bit-identically on every platform ([`rng`]).
//!
//! All integration is fixed-step RK4 ([`rk4`]) over stack-allocated nalgebra vectors.

pub mod alarm;
pub mod batch;
pub mod bouc_wen;
pub mod checkpoint;
pub mod control;
pub mod controlled;
pub mod controlled_monitor;
pub(crate) mod decision_lanes;
pub mod detect;
pub mod detector;
pub mod error;
pub mod estimator;
pub mod fault;
pub mod ground_motion;
pub mod healthy;
pub mod identify;
pub mod input_window;
pub mod isolator;
pub mod lanes;
pub mod lowpass;
pub mod monitor;
pub mod mr_damper;
pub(crate) mod normal_blocks;
pub mod observer;
pub mod params;
pub mod pipeline;
pub mod plant;
pub mod rk4;
pub mod rng;
pub mod sample;
pub mod scenario_metrics;
pub mod sensor_noise;
pub mod sequential;
pub mod simulate;
pub mod simulate_detect;
pub mod spline;
pub mod stages;
pub mod sweep;
pub mod verdict;
pub mod voltage_test;

pub use alarm::{AlarmChange, AlarmEvent, AlarmTracker};
pub use batch::{detect_many, simulate_many, DetectionCase, SimulationCase};
pub use checkpoint::CHECKPOINT_VERSION;
pub use control::ControlLaw;
pub use controlled::{simulate_controlled, ControlledSimulation};
pub use controlled_monitor::{ControlledMonitor, ControlledStep, VoltageStep};
pub use detect::{
    check_step, detect, detect_into, detect_with, detect_with_columns, detect_with_into,
    uniform_step, Detection, DetectionColumns, VerdictSlot, TIME_GRID_TOLERANCE,
};
pub use detector::{Detector, DetectorOutput, DEFAULT_LAG, MAX_LAG, MIN_LAG};
pub use error::{Error, Result};
pub use estimator::{estimate_faults, EstimatorSettings, FaultEstimate, FaultEstimator};
pub use fault::{Fault, FaultKind, Profile};
pub use ground_motion::GroundMotion;
pub use healthy::BoucWenHealthyModel;
pub use identify::{identify, predict_force, Identification, IdentifySettings, Param};
pub use isolator::BoucWenIsolator;
pub use monitor::{Monitor, MonitorStep};
pub use mr_damper::{MrDamper, MrIsolator};
pub use observer::LyapunovObserver;
pub use params::{DetectorGains, IsolatorParams};
pub use pipeline::{SampleSignals, MAX_SUBSTEPS, Z_MAX};
pub use sample::Sample;
pub use scenario_metrics::{MetricsAccumulator, ScenarioMetrics, Scoring};
pub use sensor_noise::{ChannelNoise, Measurement, SensorNoise, SensorNoiseSettings};
pub use sequential::{Acceleration, Regression, SequentialSettings, SequentialTest};
pub use simulate::{
    plant_fastest_rate, plant_substeps, simulate, simulate_into, simulate_into_columns, Simulation,
    SimulationColumns, DIVERGENCE_FACTOR,
};
pub use simulate_detect::{
    simulate_detect, simulate_detect_into, simulate_detect_with, simulate_detect_with_into,
};
pub use spline::CubicSplineDifferentiator;
pub use stages::{
    Decision, DecisionContext, DecisionInput, DecisionStage, Differentiator, DisturbanceObserver,
    HealthyModel, IsolatorModel,
};
pub use sweep::{score_scalar, sweep, sweep_with, Dispatch, SweepScenario, SweepSetup};
pub use verdict::Verdict;
pub use voltage_test::{
    detect_controlled, VoltageDecision, VoltageTest, VoltageTestSettings, VoltageTrace,
};
