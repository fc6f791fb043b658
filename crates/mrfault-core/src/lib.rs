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

pub mod checkpoint;
pub mod decision;
pub mod detector;
pub mod error;
pub mod identify;
pub mod lane;
pub mod model;
pub mod offline;
pub mod rk4;
pub mod sample;
pub mod sensors;
pub mod stages;
pub mod sweep;

pub use checkpoint::CHECKPOINT_VERSION;
pub use decision::alarm::{AlarmChange, AlarmEvent, AlarmTracker};
pub use decision::controlled_monitor::{ControlledMonitor, ControlledStep, VoltageStep};
pub use decision::estimator::{estimate_faults, EstimatorSettings, FaultEstimate, FaultEstimator};
pub use decision::event_log::{EventLog, DEFAULT_EVENT_CAPACITY, MAX_EVENT_CAPACITY};
pub use decision::glr::{Baseline, GlrSettings, GlrTest};
pub use decision::monitor::{BlockColumns, Monitor, MonitorStep};
pub use decision::sequential::{Acceleration, Regression, SequentialSettings, SequentialTest};
pub use decision::verdict::Verdict;
pub use decision::voltage_test::{
    detect_controlled, VoltageDecision, VoltageTest, VoltageTestSettings, VoltageTrace,
};
pub use detector::healthy::BoucWenHealthyModel;
pub use detector::observer::LyapunovObserver;
pub use detector::pipeline::SampleSignals;
pub use detector::spline::CubicSplineDifferentiator;
pub use detector::streaming::{Detector, DetectorOutput, DEFAULT_LAG, MAX_LAG, MIN_LAG};
pub use error::{Error, Result};
pub use identify::fit::{identify, predict_force, Identification, IdentifySettings, Param};
pub use identify::subset::{identify_auto, AutoIdentification};
pub use model::bouc_wen::DIVERGENCE_FACTOR;
pub use model::control::ControlLaw;
pub use model::fault::{Fault, FaultKind, Profile};
pub use model::ground_motion::GroundMotion;
pub use model::isolator::BoucWenIsolator;
pub use model::mr_damper::{MrDamper, MrIsolator};
pub use model::params::{DetectorGains, IsolatorParams};
pub use offline::batch::{detect_many, simulate_many, DetectionCase, SimulationCase};
pub use offline::detect::{
    check_step, detect, detect_into, detect_with, detect_with_columns, detect_with_into,
    uniform_step, Detection, DetectionColumns, VerdictSlot, TIME_GRID_TOLERANCE,
};
pub use offline::simulate::{
    plant_fastest_rate, plant_substeps, simulate, simulate_into, simulate_into_columns, Simulation,
    SimulationColumns,
};
pub use offline::simulate_controlled::{simulate_controlled, ControlledSimulation};
pub use offline::simulate_detect::{
    simulate_detect, simulate_detect_into, simulate_detect_with, simulate_detect_with_into,
};
pub use rk4::{MAX_SUBSTEPS, Z_MAX};
pub use sample::Sample;
pub use sensors::noise::{ChannelNoise, Measurement, SensorNoise, SensorNoiseSettings};
pub use stages::{
    Decision, DecisionContext, DecisionInput, DecisionStage, Differentiator, DisturbanceObserver,
    HealthyModel, IsolatorModel,
};
pub use sweep::kernel::{
    score_scalar, sweep, sweep_with, Dispatch, SweepScenario, SweepSetup, SweepStage,
};
pub use sweep::scenario_metrics::{MetricsAccumulator, ScenarioMetrics, Scoring};
