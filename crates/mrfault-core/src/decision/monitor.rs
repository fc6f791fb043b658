//! The object a DAQ loop holds: samples in, decisions out. A [`Detector`] (residual) feeds
//! a [`DecisionStage`] (fault sizes and verdict) built from the detector's own `dt`, `K`
//! and `D`, an [`AlarmTracker`] (the open event) and an [`EventLog`] (the most recent
//! closed ones, bounded); one sample in, at most one [`MonitorStep`] out, with no
//! allocation.

use crate::decision::alarm::{AlarmChange, AlarmEvent, AlarmTracker};
use crate::decision::event_log::EventLog;
use crate::decision::sequential::{SequentialSettings, SequentialTest};
use crate::detector::healthy::BoucWenHealthyModel;
use crate::detector::observer::LyapunovObserver;
use crate::detector::spline::CubicSplineDifferentiator;
use crate::detector::streaming::{Detector, DetectorOutput};
use crate::error::Result;
use crate::model::params::{DetectorGains, IsolatorParams};
use crate::sample::Sample;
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

/// Which columns a streaming monitor's block result ([`Monitor::update_block_with`])
/// fills.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BlockColumns {
    /// Every column of a [`crate::Detection`].
    #[default]
    All,
    /// What a data-acquisition loop acts on: `t`, `residual`, `smoothed_residual`,
    /// `valid`, the sizes, `verdict`, `alarm` (and the events); the observer's and healthy
    /// model's signals (`f_hat` to `w_h_dot`) stay empty. A fifth of the columns' memory
    /// traffic, which is what a block result costs beyond the decisions themselves.
    Decisions,
}

/// Detector + decision stage + alarm events, generic over every stage.
#[derive(Debug, Clone, PartialEq)]
pub struct Monitor<
    O = LyapunovObserver,
    H = BoucWenHealthyModel,
    Df = CubicSplineDifferentiator,
    Dc = SequentialTest,
> {
    pub(crate) detector: Detector<O, H, Df>,
    pub(crate) decision: Dc,
    pub(crate) alarms: AlarmTracker,
    pub(crate) events: EventLog,
}

impl Monitor {
    /// The paper's detector with the sequential decision stage for noisy sensors.
    pub fn new(
        params: &IsolatorParams,
        gains: &DetectorGains,
        dt: f64,
        lag: usize,
        settings: &SequentialSettings,
    ) -> Result<Self> {
        Monitor::with_stages(Detector::new(params, gains, dt, lag)?, settings)
    }
}

impl<O, H, Df> Monitor<O, H, Df, SequentialTest> {
    /// The sequential test's alarm thresholds `[stiffness, damping]` changed in place
    /// ([`SequentialTest::set_thresholds`]): the detector, the test's state and the open
    /// alarm go on; a checkpoint taken afterwards holds the new thresholds.
    ///
    /// Errors: `Parameter` naming the threshold that is not finite and > 0.
    pub fn set_thresholds(&mut self, thresholds: [f64; 2]) -> Result<()> {
        self.decision.set_thresholds(thresholds)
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
            events: EventLog::default(),
        })
    }

    /// The same monitor keeping the most recent `max_events` closed events (default
    /// [`crate::decision::event_log::DEFAULT_EVENT_CAPACITY`]); any it held are forgotten.
    ///
    /// Errors: `Parameter` naming `max_events` above
    /// [`crate::decision::event_log::MAX_EVENT_CAPACITY`].
    pub fn with_event_capacity(mut self, max_events: usize) -> Result<Self> {
        self.events = EventLog::new(max_events)?;
        Ok(self)
    }

    /// The closed alarm events kept (the most recent, oldest first) and how many older
    /// ones were let go.
    pub fn closed_events(&self) -> &EventLog {
        &self.events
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
        self.events.clear();
    }

    /// Takes in one sample; returns what is decided about the sample `lag` steps back, or
    /// `None` while warming up. Errors as [`Detector::step`].
    #[inline(always)]
    pub fn update(&mut self, sample: Sample) -> Result<Option<MonitorStep>> {
        let Some(output) = self.detector.advance(sample)? else {
            return Ok(None);
        };
        Ok(Some(self.decide(output)))
    }

    /// Feeds a block of samples (`u` zero if `None`), appending what is decided to `out`
    /// (the samples decided now: `lag` fewer than given on a fresh monitor) and the events
    /// that changed to `out.events`, the open one as it stands at the block's end. Stops
    /// at the first error, with `out` holding every sample decided before it.
    pub fn update_block(
        &mut self,
        x: &[f64],
        v: &[f64],
        phi: &[f64],
        u: Option<&[f64]>,
        out: &mut crate::Detection,
    ) -> Result<()> {
        self.update_block_with(x, v, phi, u, out, BlockColumns::All)
    }

    /// [`Monitor::update_block`] filling only the `columns` chosen of `out` (the others
    /// are left as they are); the decisions and events are the same.
    pub fn update_block_with(
        &mut self,
        x: &[f64],
        v: &[f64],
        phi: &[f64],
        u: Option<&[f64]>,
        out: &mut crate::Detection,
        columns: BlockColumns,
    ) -> Result<()> {
        let n = x.len();
        let u_len = u.map_or(n, <[f64]>::len);
        for (name, len) in [("v", v.len()), ("phi", phi.len()), ("u", u_len)] {
            if len != n {
                return Err(crate::Error::Input {
                    name,
                    problem: format!("has length {len}, must match x ({n})"),
                });
            }
        }
        let dropped_before = self.detector.dropped_samples();
        // The steps gathered a few dozen rows at a time and appended a slice per column.
        let mut block = out.append_steps(columns);
        let result = (|| {
            for j in 0..n {
                let sample = Sample {
                    x: x[j],
                    v: v[j],
                    phi: phi[j],
                    u: u.map_or(0.0, |u| u[j]),
                };
                if let Some(step) = self.update(sample)? {
                    block.push(&step, self.alarms.open());
                }
            }
            Ok(())
        })();
        block.finish();
        if let Some(open) = self.alarms.open() {
            crate::decision::alarm::record_event(&mut out.events, *open);
        }
        out.dropped += self.detector.dropped_samples() - dropped_before;
        result
    }

    /// [`Self::update`], the decision stage taking the sample decided as invalid (it
    /// holds) if `hold`; the output's `valid` stays the detector's.
    #[inline(always)]
    pub(crate) fn update_held(
        &mut self,
        sample: Sample,
        hold: bool,
    ) -> Result<Option<MonitorStep>> {
        let Some(output) = self.detector.advance(sample)? else {
            return Ok(None);
        };
        Ok(Some(self.decide_held(output, hold)))
    }

    /// The decision and alarm change for one detector output.
    #[inline(always)]
    pub(crate) fn decide(&mut self, output: DetectorOutput) -> MonitorStep {
        self.decide_held(output, false)
    }

    /// [`Self::decide`], holding the decision stage if `hold`.
    #[inline(always)]
    fn decide_held(&mut self, output: DetectorOutput, hold: bool) -> MonitorStep {
        let (decision, change) = self.decide_input(
            output.time,
            &DecisionInput {
                residual: output.residual,
                valid: output.valid && !hold,
                v: output.input.v,
                x: output.input.x,
                accel: output.signals.y_hat_dot,
                w_hat: output.signals.w_hat,
                w_hat_dot: output.w_hat_dot,
            },
        );
        MonitorStep {
            output,
            decision,
            change,
        }
    }

    /// The decision on one sample's decision input at `time` and what it did to the
    /// alarm events: [`Self::decide`] without a detector output around it (offline
    /// `detect` has its columns, not outputs).
    #[inline(always)]
    pub(crate) fn decide_input(
        &mut self,
        time: f64,
        input: &DecisionInput,
    ) -> (Decision, AlarmChange) {
        let decision = self.decision.decide(input);
        let change = self.alarms.update(time, &decision);
        if let Some(closed) = change.closed {
            self.events.record(closed);
        }
        (decision, change)
    }
}
