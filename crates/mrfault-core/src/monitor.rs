//! The object a DAQ loop holds: samples in, decisions out. A [`Detector`] (residual) feeds
//! a [`DecisionStage`] (fault sizes and verdict) built from the detector's own `dt`, `K`
//! and `D`, and an [`AlarmTracker`] (events); one sample in, at most one [`MonitorStep`]
//! out, with no allocation.

use crate::alarm::{AlarmChange, AlarmEvent, AlarmTracker};
use crate::detector::{Detector, DetectorOutput};
use crate::error::Result;
use crate::estimator::{EstimatorSettings, FaultEstimator};
use crate::healthy::BoucWenHealthyModel;
use crate::observer::LyapunovObserver;
use crate::params::{DetectorGains, IsolatorParams};
use crate::sample::Sample;
use crate::spline::CubicSplineDifferentiator;
use crate::stages::{
    Decision, DecisionInput, DecisionStage, Differentiator, DisturbanceObserver, HealthyModel,
};

/// Everything decided about one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonitorStep {
    /// The detector's output: time, residual, validity, signals, the sample used.
    pub output: DetectorOutput,
    /// Fault sizes and verdict.
    pub decision: Decision,
    /// What the sample did to the alarm events.
    pub change: AlarmChange,
}

impl MonitorStep {
    /// Whether the verdict names a fault.
    pub fn alarm(&self) -> bool {
        self.decision.alarm()
    }
}

/// Detector + decision stage + alarm events, generic over every stage.
#[derive(Debug, Clone, PartialEq)]
pub struct Monitor<
    O = LyapunovObserver,
    H = BoucWenHealthyModel,
    Df = CubicSplineDifferentiator,
    Dc = FaultEstimator,
> {
    pub(crate) detector: Detector<O, H, Df>,
    pub(crate) decision: Dc,
    pub(crate) alarms: AlarmTracker,
}

impl Monitor {
    /// The paper's detector with the least-squares fault estimator.
    pub fn new(
        params: &IsolatorParams,
        gains: &DetectorGains,
        dt: f64,
        lag: usize,
        settings: &EstimatorSettings,
    ) -> Result<Self> {
        Monitor::with_stages(Detector::new(params, gains, dt, lag)?, settings)
    }
}

impl<O, H, Df, Dc> Monitor<O, H, Df, Dc>
where
    O: DisturbanceObserver,
    H: HealthyModel,
    Df: Differentiator,
    Dc: DecisionStage,
{
    /// A monitor over `detector` whose decision stage is built from `settings` and the
    /// detector's own `dt`, `K` and `D`, so that the two cannot disagree.
    pub fn with_stages(detector: Detector<O, H, Df>, settings: &Dc::Settings) -> Result<Self> {
        let decision = Dc::build(settings, &detector.decision_context())?;
        Ok(Self {
            detector,
            decision,
            alarms: AlarmTracker::default(),
        })
    }

    /// The detector.
    pub fn detector(&self) -> &Detector<O, H, Df> {
        &self.detector
    }

    /// The decision stage.
    pub fn decision_stage(&self) -> &Dc {
        &self.decision
    }

    /// The alarm event open now, if any.
    pub fn open_event(&self) -> Option<&AlarmEvent> {
        self.alarms.open()
    }

    /// Samples between an input and its decision.
    pub fn lag(&self) -> usize {
        self.detector.lag()
    }

    /// The sampling step [s].
    pub fn dt(&self) -> f64 {
        self.detector.dt()
    }

    /// Back to the freshly constructed state.
    pub fn reset(&mut self) {
        self.detector.reset();
        self.decision.reset();
        self.alarms.reset();
    }

    /// Takes in one sample; returns what is decided about the sample `lag` steps back, or
    /// `None` while warming up. Errors as [`Detector::step`].
    #[inline]
    pub fn update(&mut self, sample: Sample) -> Result<Option<MonitorStep>> {
        let Some(output) = self.detector.advance(sample)? else {
            return Ok(None);
        };
        Ok(Some(self.decide(output)))
    }

    /// The decision and alarm change for one detector output.
    #[inline]
    pub(crate) fn decide(&mut self, output: DetectorOutput) -> MonitorStep {
        let decision = self.decision.decide(&DecisionInput {
            residual: output.residual,
            valid: output.valid,
            v: output.input.v,
            accel: output.signals.y_hat_dot,
        });
        let change = self.alarms.update(output.time, &decision);
        MonitorStep {
            output,
            decision,
            change,
        }
    }
}
