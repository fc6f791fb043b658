//! The streaming detector under semi-active control: what a DAQ loop holds when each
//! sample comes with the damper's commanded voltage.
//!
//! Per sample `(x, v, Phi, V)` the [`VoltageTest`] rebuilds the effective voltage and
//! hands the passive [`Monitor`] the equivalent passive force (D5); the Monitor's decision
//! about sample `j` comes `lag` samples later, so the voltage test's decisions wait in a
//! ring of `lag + 1` entries (allocated at construction) and the two are merged on the
//! same sample `j`.
//!
//! **The causal merge.** The offline [`crate::detect_controlled`] sees the whole record:
//! it drops every bearing (stiffness/damping) event that overlaps a voltage event or the
//! second before it. A stream cannot retract what it has announced, so at sample `j`:
//!
//! 1. a voltage fault (coil, stuck voltage) confirmed at `j` names the sample; if a
//!    bearing event is open it is closed there and the voltage event opens, with the
//!    onset where the voltage test's exceedance began (as offline);
//! 2. a bearing verdict that would open a bearing event is held back (reported healthy)
//!    while the voltage test has an exceedance running, at `j` or at the newest sample
//!    `j + lag`, or has an alarm raised at the newest sample: a coil failure is not first
//!    announced as damping. A bearing event already announced goes on (offline it stays
//!    unless a voltage event follows), and a held-back one is announced once the test
//!    lets go without an alarm, its onset the decision stage's;
//! 3. a bearing run that overlapped a voltage event stays held back until its verdict
//!    stops naming a fault (offline the whole overlapping event is dropped).
//!
//! What remains different from offline: bearing alarms raised before the voltage test's
//! exceedance begins (more than `lag` samples before) are announced, and closed, not
//! removed, when a voltage event replaces them (offline drops bearing events that start up
//! to 1 s before a voltage event, and their verdicts); bearing verdicts held back while the
//! test's exceedance runs without an alarm, which offline keeps.

use serde::{Deserialize, Serialize};

use crate::decision::alarm::{AlarmEvent, AlarmTracker};
use crate::decision::event_log::EventLog;
use crate::decision::monitor::{BlockColumns, Monitor, MonitorStep};
use crate::decision::sequential::SequentialSettings;
use crate::decision::verdict::Verdict;
use crate::decision::voltage_test::{
    VoltageDecision, VoltageTest, VoltageTestSettings, VoltageTrace,
};
use crate::error::{Error, Result};
use crate::model::mr_damper::MrDamper;
use crate::model::params::{DetectorGains, IsolatorParams};
use crate::stages::Decision;

/// The voltage test's decision about one sample, as it waits for the Monitor's.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct VoltageStep {
    /// Effective voltage the detector assumed [V].
    pub u: f64,
    /// Voltage the damper acts with, estimated (NaN while undetermined) [V].
    pub u_hat: f64,
    /// The voltage it should act with, under the same weights [V] (NaN likewise).
    pub u_bar: f64,
    /// The voltage test's own verdict.
    pub verdict: Verdict,
    /// How long its threshold has been exceeded [s].
    pub since: f64,
    /// A voltage event's size: the last finite `u_hat` up to the sample [V].
    pub level: f64,
}

/// Everything decided about one sample under control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlledStep {
    /// The merged decision: the Monitor's detector output and fault sizes, the merged
    /// verdict, and what it did to the merged alarm events.
    pub step: MonitorStep,
    /// The voltage test at the same sample.
    pub voltage: VoltageStep,
    /// The passive Monitor's own verdict, before the merge.
    pub bearing: Verdict,
}

impl ControlledStep {
    /// Whether the merged verdict names a fault.
    pub fn alarm(&self) -> bool {
        self.step.alarm()
    }
}

/// The merge's evolving state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct MergeState {
    /// Samples taken in.
    pub(crate) seen: u64,
    /// The last finite `u_hat` taken in (NaN before one).
    pub(crate) level: f64,
    /// Seconds the voltage verdict has named a fault at the merged sample.
    pub(crate) run: f64,
    /// Whether the current bearing run is held back.
    pub(crate) holding: bool,
    /// The merged alarm events.
    pub(crate) alarms: AlarmTracker,
}

impl Default for MergeState {
    fn default() -> Self {
        Self {
            seen: 0,
            level: f64::NAN,
            run: 0.0,
            holding: false,
            alarms: AlarmTracker::default(),
        }
    }
}

/// The passive [`Monitor`] on the equivalent passive force, the [`VoltageTest`], and their
/// verdicts merged sample by sample, without allocating.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlledMonitor {
    pub(crate) monitor: Monitor,
    pub(crate) test: VoltageTest,
    pub(crate) damper: MrDamper,
    pub(crate) settings: VoltageTestSettings,
    /// The voltage decisions of the last `lag + 1` samples, sample `k` at `k % (lag + 1)`.
    pub(crate) ring: Vec<VoltageStep>,
    pub(crate) merge: MergeState,
    /// The merged events closed, bounded.
    pub(crate) events: EventLog,
}

impl ControlledMonitor {
    /// The paper's detector and sequential decision stage (as [`Monitor::new`]) with the
    /// voltage test of `damper` (validated).
    pub fn new(
        params: &IsolatorParams,
        gains: &DetectorGains,
        dt: f64,
        lag: usize,
        sequential: &SequentialSettings,
        damper: &MrDamper,
        settings: &VoltageTestSettings,
    ) -> Result<Self> {
        let monitor = Monitor::new(params, gains, dt, lag, sequential)?;
        Self::around(monitor, damper, settings)
    }

    /// The controlled monitor around a fresh passive `monitor`.
    pub(crate) fn around(
        monitor: Monitor,
        damper: &MrDamper,
        settings: &VoltageTestSettings,
    ) -> Result<Self> {
        damper.validate()?;
        let d = monitor.detector();
        let test = VoltageTest::new(d.params(), damper, d.dt(), settings);
        let ring = vec![VoltageStep::default(); monitor.lag() + 1];
        Ok(Self {
            monitor,
            test,
            damper: *damper,
            settings: *settings,
            ring,
            merge: MergeState::default(),
            events: EventLog::default(),
        })
    }

    /// The same monitor keeping the most recent `max_events` closed merged events (as
    /// [`Monitor::with_event_capacity`], which the passive monitor inside gets too).
    ///
    /// Errors as [`Monitor::with_event_capacity`].
    pub fn with_event_capacity(mut self, max_events: usize) -> Result<Self> {
        self.events = EventLog::new(max_events)?;
        self.monitor = self.monitor.with_event_capacity(max_events)?;
        Ok(self)
    }

    /// The merged alarm events closed and kept (the most recent, oldest first) and how
    /// many older ones were let go.
    pub fn closed_events(&self) -> &EventLog {
        &self.events
    }

    /// The passive Monitor inside (its detector, parameters, raw bearing events).
    pub fn monitor(&self) -> &Monitor {
        &self.monitor
    }

    /// The passive monitor's alarm thresholds changed in place
    /// ([`Monitor::set_thresholds`]); the voltage test and the merged events go on.
    ///
    /// Errors: `Parameter` naming the threshold that is not finite and > 0.
    pub fn set_thresholds(&mut self, thresholds: [f64; 2]) -> Result<()> {
        self.monitor.set_thresholds(thresholds)
    }

    /// The damper.
    pub fn damper(&self) -> &MrDamper {
        &self.damper
    }

    /// The voltage test's settings.
    pub fn voltage_settings(&self) -> &VoltageTestSettings {
        &self.settings
    }

    /// The merged alarm event open now, if any.
    pub fn open_event(&self) -> Option<&AlarmEvent> {
        self.merge.alarms.open()
    }

    /// Samples between an input and its decision.
    pub fn lag(&self) -> usize {
        self.monitor.lag()
    }

    /// The sampling step [s].
    pub fn dt(&self) -> f64 {
        self.monitor.dt()
    }

    /// Back to the freshly constructed state.
    pub fn reset(&mut self) {
        self.monitor.reset();
        self.test.reset();
        self.merge = MergeState::default();
        self.events.clear();
    }

    /// Takes in one sample and its commanded voltage `commanded` [V] (saturated to
    /// `[0, V_max]`); returns what is decided about the sample `lag` steps back, or `None`
    /// while warming up. A non-finite `x`, `v` or `Phi` is a dropout (the voltage test
    /// holds, [`VoltageTest::hold`]).
    ///
    /// Errors: `Input` naming `u` for a non-finite command (nothing is taken in); else as
    /// [`Monitor::update`].
    #[inline]
    pub fn update(
        &mut self,
        x: f64,
        v: f64,
        phi: f64,
        commanded: f64,
    ) -> Result<Option<ControlledStep>> {
        if !commanded.is_finite() {
            return Err(Error::Input {
                name: "u",
                problem: format!("the commanded voltage {commanded} is not finite"),
            });
        }
        let d: VoltageDecision = if x.is_finite() && v.is_finite() && phi.is_finite() {
            self.test.update(x, v, phi, commanded)
        } else {
            self.test.hold(x, v, phi, commanded)
        };
        if d.u_hat.is_finite() {
            self.merge.level = d.u_hat;
        }
        let latest = VoltageStep {
            u: d.u,
            u_hat: d.u_hat,
            u_bar: d.u_bar,
            verdict: d.verdict,
            since: d.since,
            level: self.merge.level,
        };
        let len = self.ring.len() as u64;
        self.ring[(self.merge.seen % len) as usize] = latest;
        self.merge.seen += 1;
        let Some(step) = self.monitor.update(d.passive)? else {
            return Ok(None);
        };
        debug_assert!(step.output.index + len >= self.merge.seen);
        let voltage = self.ring[(step.output.index % len) as usize];
        Ok(Some(self.merged(step, voltage, &latest)))
    }

    /// The merge of the module docs on the Monitor's `step` and the voltage decision
    /// about the same sample, `latest` the newest one.
    #[inline(always)]
    fn merged(
        &mut self,
        step: MonitorStep,
        voltage: VoltageStep,
        latest: &VoltageStep,
    ) -> ControlledStep {
        let dt = self.monitor.dt();
        let bearing = step.decision.verdict;
        let m = &mut self.merge;
        m.run = if voltage.verdict.is_fault() {
            m.run + dt
        } else {
            0.0
        };
        let decision = if voltage.verdict.is_fault() {
            m.holding = bearing.is_fault();
            // The onset where the exceedance began, as offline.
            Decision {
                verdict: voltage.verdict,
                since: m.run + self.settings.confirm - dt,
                event_size: [voltage.level, f64::NAN],
                ..step.decision
            }
        } else if bearing.is_fault() {
            let pending = voltage.since > 0.0 || latest.since > 0.0 || latest.verdict.is_fault();
            let announced = m
                .alarms
                .open()
                .is_some_and(|e| matches!(e.kind, Verdict::Stiffness | Verdict::Damping));
            if m.holding || (pending && !announced) {
                Decision {
                    verdict: Verdict::Healthy,
                    ..step.decision
                }
            } else {
                step.decision
            }
        } else {
            m.holding = false;
            step.decision
        };
        let change = m.alarms.update(step.output.time, &decision);
        if let Some(closed) = change.closed {
            self.events.record(closed);
        }
        ControlledStep {
            step: MonitorStep {
                decision,
                change,
                ..step
            },
            voltage,
            bearing,
        }
    }

    /// Feeds a block of samples with their commanded voltages, appending what is decided
    /// to `out` and `trace` and the merged events that changed to `out.events` (as
    /// [`Monitor::update_block`]). Stops at the first error, with `out` and `trace`
    /// holding every sample decided before it.
    pub fn update_block(
        &mut self,
        x: &[f64],
        v: &[f64],
        phi: &[f64],
        commanded: &[f64],
        out: &mut crate::Detection,
        trace: &mut VoltageTrace,
    ) -> Result<()> {
        self.update_block_with(x, v, phi, commanded, out, trace, BlockColumns::All)
    }

    /// [`ControlledMonitor::update_block`] filling only the `columns` chosen of `out`
    /// (the voltages of `trace` always); the decisions and events are the same.
    #[allow(clippy::too_many_arguments)] // the block's columns, its outputs and the choice
    pub fn update_block_with(
        &mut self,
        x: &[f64],
        v: &[f64],
        phi: &[f64],
        commanded: &[f64],
        out: &mut crate::Detection,
        trace: &mut VoltageTrace,
        columns: BlockColumns,
    ) -> Result<()> {
        let n = x.len();
        for (name, len) in [("v", v.len()), ("phi", phi.len()), ("u", commanded.len())] {
            if len != n {
                return Err(Error::Input {
                    name,
                    problem: format!("has length {len}, must match x ({n})"),
                });
            }
        }
        let dropped_before = self.monitor.detector().dropped_samples();
        let result = (|| {
            for j in 0..n {
                if let Some(c) = self.update(x[j], v[j], phi[j], commanded[j])? {
                    out.push_step(&c.step, columns);
                    out.push_events(&c.step, self.merge.alarms.open());
                    trace.u.push(c.voltage.u);
                    trace.u_hat.push(c.voltage.u_hat);
                    trace.u_bar.push(c.voltage.u_bar);
                    trace.verdict.push(c.voltage.verdict);
                }
            }
            Ok(())
        })();
        if let Some(open) = self.merge.alarms.open() {
            crate::decision::alarm::record_event(&mut out.events, *open);
        }
        out.dropped += self.monitor.detector().dropped_samples() - dropped_before;
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decision::alarm::AlarmChange;
    use crate::detector::streaming::DetectorOutput;
    use crate::sample::Sample;

    const DT: f64 = 1e-3;

    fn monitor() -> ControlledMonitor {
        let p = IsolatorParams::default();
        let settings = SequentialSettings::default();
        let damper = MrDamper::scaled_to(&p);
        let g = DetectorGains::default();
        ControlledMonitor::new(&p, &g, DT, 20, &settings, &damper, &Default::default()).unwrap()
    }

    /// The Monitor's step about sample `index` with the bearing verdict `verdict`.
    fn bearing(index: u64, verdict: Verdict) -> MonitorStep {
        MonitorStep {
            output: DetectorOutput {
                index,
                time: index as f64 * DT,
                residual: 0.0,
                valid: true,
                w_hat_dot: 0.0,
                signals: Default::default(),
                input: Sample::default(),
            },
            decision: Decision {
                verdict,
                stiffness: 0.05,
                damping: 0.05,
                ..Decision::UNDETERMINED
            },
            change: AlarmChange::default(),
        }
    }

    fn voltage(verdict: Verdict, since: f64) -> VoltageStep {
        VoltageStep {
            verdict,
            since,
            level: 0.0,
            ..VoltageStep::default()
        }
    }

    /// Each rule of the module docs on a made-up sequence of decisions.
    #[test]
    fn the_causal_merge_follows_its_rules() {
        use Verdict::{Coil, Damping, Healthy, Stiffness, StuckVoltage};
        let mut m = monitor();
        let quiet = voltage(Healthy, 0.0);
        let running = voltage(Healthy, 0.05);
        let confirm = m.settings.confirm;
        // (sample's bearing verdict, voltage decision at j, at j + lag) -> merged verdict.
        let script = [
            (Healthy, quiet, quiet, Healthy),
            // 2: not announced while the exceedance runs (at j, or only at j + lag) ...
            (Damping, running, running, Healthy),
            (Damping, quiet, running, Healthy),
            // ... announced once the test lets go without an alarm.
            (Damping, quiet, quiet, Damping),
            (Healthy, quiet, quiet, Healthy),
            // 1: a confirmed voltage fault names the sample, 3: the overlapping bearing run
            // stays held back after it, until the run ends.
            (Damping, running, running, Healthy),
            (Damping, voltage(Coil, confirm), quiet, Coil),
            (Damping, voltage(Coil, confirm + DT), quiet, Coil),
            (Damping, quiet, quiet, Healthy),
            (Healthy, quiet, quiet, Healthy),
            // An announced bearing event goes on through an exceedance, and is closed by the
            // voltage event that replaces it.
            (Stiffness, quiet, quiet, Stiffness),
            (Stiffness, running, running, Stiffness),
            (
                Stiffness,
                voltage(StuckVoltage, confirm),
                quiet,
                StuckVoltage,
            ),
        ];
        let mut events = Vec::new();
        for (j, (bear, at_j, newest, expect)) in script.into_iter().enumerate() {
            let c = m.merged(bearing(j as u64, bear), at_j, &newest);
            assert_eq!(c.step.decision.verdict, expect, "sample {j}");
            assert_eq!(c.bearing, bear);
            events.extend(c.step.change.closed.map(|e| (e.kind, e.start, e.end)));
        }
        let t = |j: usize| j as f64 * DT;
        // The coil event's onset is where its exceedance began, `confirm` before sample 6.
        let onset = |e: &(Verdict, f64, Option<f64>)| e.1;
        assert_eq!(events.len(), 3, "{events:?}");
        assert_eq!((events[0].0, events[0].2), (Damping, Some(t(4))));
        assert_eq!((events[1].0, events[1].2), (Coil, Some(t(8))));
        assert!((onset(&events[1]) - (t(6) - confirm)).abs() < 1e-12);
        assert_eq!((events[2].0, events[2].2), (Stiffness, Some(t(12))));
        assert_eq!(m.open_event().map(|e| e.kind), Some(StuckVoltage));
    }
}
