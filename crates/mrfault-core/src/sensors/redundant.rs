//! The redundant set `x, phi, a_base, a_ground` (and floors with masses): a load cell and
//! accelerometers both measure the isolator's force. The front end feeds the detector the
//! lab set's `v` (the least-squares slope of `x`, [`super::lab`]: from the LVDT alone,
//! so that neither force sensor's fault reaches it; the building set's fusion with
//! `a_base - a_ground` carried a base accelerometer's 2 % gain into `v` and raised a
//! stiffness alarm of -0.018 on El Centro) and the force of the path the sensor test
//! ([`super::force_paths`]) trusts: the load cell's, unless the test names the load cell
//! faulty, then the accelerations' (`-sum(m_i a_i) - c v`, [`super::base_shear`]). The sensor alarms it raises are its own
//! events ([`SensorAlarm`]); the isolator's come from the monitor behind it.
//!
//! **How the two kinds of alarm coexist.** A sensor alarm and an isolator alarm are
//! separate events, each opened and closed by its own test, and both may be open at once.
//! While a sensor alarm is open the isolator is judged on the other path (single-fault
//! assumption: the named sensor is the only faulty one), so an isolator fault during a
//! sensor alarm is still found. The per-sample verdict names the isolator's fault when
//! there is one, else [`Verdict::Sensor`] while a sensor alarm is open at that sample,
//! else the isolator's verdict ([`merged_verdict`]).
//!
//! **The isolator's verdict waits while the paths are in dispute.** From the sample the
//! paths disagree until the test names a sensor or lets the disagreement go
//! ([`RedundantFrontEnd::disputed`]), a sensor is faulty under the single-fault
//! assumption, so the isolator's decision stage holds (it takes the samples decided then
//! as invalid, as a dropout's; [`RedundantMonitor::update`], and offline
//! [`held_decisions`] with [`crate::offline::detect::detect_with_hold`]). Without it, on
//! Loma Prieta 000 at 200 Hz a load cell's +2 % raised a stiffness alarm 0.29 s after
//! the change, while the test, disputing from 0.05 s, named the load cell only 2.6 s
//! later (both paths' gains strayed 0.013 from commissioning as strong shaking began).
//! An isolator fault moves both paths together: no dispute, nothing held.
//!
//! Causal within the lag: the front end looks the lab slope's `L` samples ahead (at most
//! the detector's lag), so the verdict on a sample combines the monitor's decision on it
//! (`lag + L` samples later) with the sensor test's state at it.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::decision::alarm::AlarmEvent;
use crate::decision::event_log::{DEFAULT_EVENT_CAPACITY, MAX_EVENT_CAPACITY};
use crate::decision::glr::GlrTest;
use crate::decision::monitor::{BlockColumns, MonitorStep};
use crate::decision::sequential::SequentialTest;
use crate::decision::verdict::Verdict;
use crate::detector::spline::MAX_LAG;
use crate::error::{Error, Result};
use crate::model::params::IsolatorParams;
use crate::sample::Sample;
use crate::sensors::base_shear::BaseShear;
use crate::sensors::force_paths::{ForcePathState, ForcePathTest, PathDecision, SensorChannel};
use crate::sensors::front_end::{Channels, FrontEnd, DROPOUT};
use crate::sensors::lab::{default_lookahead, LabFrontEnd};
use crate::sensors::monitor::PaperMonitor;
use crate::sensors::offline::ChannelColumns;
use crate::stages::DecisionStage;

/// Two-sided 95 % quantile of the normal distribution, for the gain's interval.
const Z_95: f64 = 1.959_963_984_540_054;

/// One sensor alarm: the channel named and the event (kind [`Verdict::Sensor`], `delta_a`
/// the named path's relative gain change estimate, `ci` its 95 % interval).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorAlarm {
    /// The sensor named.
    pub channel: SensorChannel,
    /// The event; `start` is `raised` (the test dates no onset).
    pub event: AlarmEvent,
}

/// The verdict on a sample: the isolator's fault if it names one, else
/// [`Verdict::Sensor`] while a sensor alarm is open at the sample, else the isolator's.
#[inline(always)]
pub fn merged_verdict(isolator: Verdict, sensor_open: bool) -> Verdict {
    if sensor_open && !isolator.is_fault() {
        Verdict::Sensor
    } else {
        isolator
    }
}

/// The front end of the redundant set, with its sensor test and sensor alarms.
#[derive(Debug, PartialEq)]
pub struct RedundantFrontEnd {
    /// The slope of `x` with the load cell's force carried along, and the inertia
    /// `sum m_i a_i` delayed in step with it ([`LabFrontEnd::carry`]: the same `x`, so
    /// the one slope serves both paths; computing it twice cost 280 instructions per
    /// sample).
    load: LabFrontEnd,
    inertia: LabFrontEnd,
    shear: BaseShear,
    test: ForcePathTest,
    dt: f64,
    index: u64,
    open: Option<SensorAlarm>,
    closed: VecDeque<SensorAlarm>,
    capacity: usize,
    let_go: u64,
}

impl Clone for RedundantFrontEnd {
    // Keep the whole ring, so that the copy does not allocate while it records.
    fn clone(&self) -> Self {
        let mut closed = VecDeque::with_capacity(self.capacity);
        closed.extend(self.closed.iter().copied());
        Self {
            load: self.load.clone(),
            inertia: self.inertia.clone(),
            closed,
            ..*self
        }
    }
}

/// A [`RedundantFrontEnd`] as a checkpoint stores it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RedundantSnapshot {
    /// The slope of `x` carrying the load cell's force, settings and state.
    pub load: LabFrontEnd,
    /// The inertia `sum m_i a_i` delayed in step with `load` (its slope sums unused).
    pub inertia: LabFrontEnd,
    /// The masses and damping of the acceleration path.
    pub shear: BaseShear,
    /// The sensor test's false-alarm interval [s].
    pub false_alarm_interval: f64,
    /// The sensor test's state.
    pub test: ForcePathState,
    /// Samples taken in.
    pub index: u64,
    /// The open sensor alarm.
    pub open: Option<SensorAlarm>,
    /// Closed sensor alarms kept, oldest first, their capacity and how many were let go.
    pub closed: Vec<SensorAlarm>,
    /// How many closed alarms are kept.
    pub capacity: u64,
    /// How many older ones were let go.
    pub let_go: u64,
}

impl RedundantFrontEnd {
    /// The front end at step `dt` for a detector of `params` and lag `lag`: `masses` as
    /// the building set's ([`BaseShear::new`]; `None`: the paper's single mass), the
    /// lab slope's default half-window ([`default_lookahead`], at most `lag`), the sensor
    /// test's false alarms at most once per `false_alarm_interval` seconds.
    ///
    /// Errors: `Input` naming `masses` (see [`BaseShear::new`]); `Parameter` naming
    /// `false_alarm_interval` unless finite and above `dt`.
    pub fn new(
        dt: f64,
        params: &IsolatorParams,
        lag: usize,
        masses: Option<&[f64]>,
        false_alarm_interval: f64,
    ) -> Result<Self> {
        if !(false_alarm_interval.is_finite() && false_alarm_interval > dt) {
            return Err(Error::Parameter {
                name: "false_alarm_interval",
                value: false_alarm_interval,
                bound: format!("finite and above the step dt = {dt} s"),
            });
        }
        let shear = BaseShear::new(params.m, params.c, masses)?;
        let lab = LabFrontEnd::new(dt, default_lookahead(dt, lag))?;
        Ok(Self {
            load: lab.clone(),
            inertia: lab,
            shear,
            test: ForcePathTest::new(params, dt, false_alarm_interval),
            dt,
            index: 0,
            open: None,
            closed: VecDeque::with_capacity(DEFAULT_EVENT_CAPACITY),
            capacity: DEFAULT_EVENT_CAPACITY,
            let_go: 0,
        })
    }

    /// Floor accelerometers it reads.
    pub fn floors(&self) -> usize {
        self.shear.floors
    }

    /// The sensor test.
    pub fn test(&self) -> &ForcePathTest {
        &self.test
    }

    /// The open sensor alarm.
    pub fn open_alarm(&self) -> Option<&SensorAlarm> {
        self.open.as_ref()
    }

    /// The closed sensor alarms kept, oldest first.
    pub fn closed_alarms(&self) -> impl ExactSizeIterator<Item = &SensorAlarm> + '_ {
        self.closed.iter()
    }

    /// How many closed sensor alarms were let go to keep the capacity.
    pub fn let_go(&self) -> u64 {
        self.let_go
    }

    /// Whether a sensor alarm is open now.
    pub fn sensor_open(&self) -> bool {
        self.open.is_some()
    }

    /// Whether the force paths disagree and the sensor test is still naming the sensor:
    /// the isolator's verdict waits meanwhile ([`RedundantMonitor::update`]).
    #[inline(always)]
    pub fn disputed(&self) -> bool {
        self.test.disputed()
    }

    /// The same front end keeping `capacity` closed sensor alarms (the monitor's
    /// `max_events`); any it held are forgotten.
    ///
    /// Errors: `Parameter` naming `max_events` above [`MAX_EVENT_CAPACITY`].
    pub fn with_event_capacity(mut self, capacity: usize) -> Result<Self> {
        if capacity > MAX_EVENT_CAPACITY {
            return Err(Error::Parameter {
                name: "max_events",
                value: capacity as f64,
                bound: format!("at most {MAX_EVENT_CAPACITY}"),
            });
        }
        self.closed = VecDeque::with_capacity(capacity);
        self.capacity = capacity;
        self.let_go = 0;
        Ok(self)
    }

    fn record(&mut self, alarm: SensorAlarm) {
        if self.capacity == 0 {
            self.let_go += 1;
            return;
        }
        if self.closed.len() == self.capacity {
            self.closed.pop_front();
            self.let_go += 1;
        }
        self.closed.push_back(alarm);
    }

    /// The open alarm's event brought to the test's latest estimate.
    fn sized(event: AlarmEvent, d: &PathDecision) -> AlarmEvent {
        if !d.gain.is_finite() {
            return event;
        }
        AlarmEvent {
            delta_a: d.gain,
            ci: (d.gain - Z_95 * d.stderr, d.gain + Z_95 * d.stderr),
            ..event
        }
    }

    fn follow(&mut self, time: f64, d: &PathDecision) {
        if d.cleared {
            if let Some(open) = self.open.take() {
                self.record(SensorAlarm {
                    event: AlarmEvent {
                        end: Some(time),
                        ..open.event
                    },
                    ..open
                });
            }
        }
        if let (true, Some(channel)) = (d.raised, d.faulty) {
            let event = AlarmEvent {
                kind: Verdict::Sensor,
                start: time,
                raised: time,
                end: None,
                delta_a: f64::NAN,
                ci: (f64::NAN, f64::NAN),
            };
            self.open = Some(SensorAlarm {
                channel,
                event: Self::sized(event, d),
            });
        } else if let Some(open) = &mut self.open {
            open.event = Self::sized(open.event, d);
        }
    }

    /// The front end as a checkpoint stores it.
    pub fn snapshot(&self) -> RedundantSnapshot {
        RedundantSnapshot {
            load: self.load.clone(),
            inertia: self.inertia.clone(),
            shear: self.shear,
            false_alarm_interval: self.test.settings().2,
            test: *self.test.state(),
            index: self.index,
            open: self.open,
            closed: self.closed.iter().copied().collect(),
            capacity: self.capacity as u64,
            let_go: self.let_go,
        }
    }

    /// The front end a checkpoint describes, for a monitor of `params` at `dt`, checked;
    /// else what is wrong.
    pub fn restore(
        snapshot: &RedundantSnapshot,
        params: &IsolatorParams,
        dt: f64,
    ) -> std::result::Result<Self, String> {
        let bad = || "holds a redundant front end inconsistent with its settings".to_string();
        if !(snapshot.load.is_consistent(dt)
            && snapshot.inertia.is_consistent(dt)
            && snapshot.load.lookahead() == snapshot.inertia.lookahead()
            && snapshot.shear.is_consistent())
        {
            return Err(bad());
        }
        let interval = snapshot.false_alarm_interval;
        if !(interval.is_finite() && interval > dt) {
            return Err(bad());
        }
        let capacity = usize::try_from(snapshot.capacity)
            .ok()
            .filter(|&c| c <= MAX_EVENT_CAPACITY && snapshot.closed.len() <= c)
            .ok_or_else(bad)?;
        let test = ForcePathTest::new(params, dt, interval)
            .with_state(snapshot.test)
            .ok_or_else(bad)?;
        let alarm_ok = |a: &SensorAlarm| {
            a.event.kind == Verdict::Sensor
                && a.event.start.is_finite()
                && a.event.raised.is_finite()
        };
        let open_ok = snapshot
            .open
            .as_ref()
            .is_none_or(|a| alarm_ok(a) && a.event.end.is_none());
        let closed_ok = snapshot
            .closed
            .iter()
            .all(|a| alarm_ok(a) && a.event.end.is_some());
        if !(open_ok && closed_ok && snapshot.open.is_some() == test.state().faulty.is_some()) {
            return Err(bad());
        }
        let mut closed = VecDeque::with_capacity(capacity);
        closed.extend(snapshot.closed.iter().copied());
        Ok(Self {
            load: snapshot.load.clone(),
            inertia: snapshot.inertia.clone(),
            shear: snapshot.shear,
            test,
            dt,
            index: snapshot.index,
            open: snapshot.open,
            closed,
            capacity,
            let_go: snapshot.let_go,
        })
    }
}

impl RedundantFrontEnd {
    /// The sample `lookahead` back from the two slopes: the sensor test on it, its alarm
    /// events, and the detector's input with the trusted force.
    #[inline(always)]
    fn emit(&mut self, load: Sample, inertia: f64) -> Sample {
        let time = self.index as f64 * self.dt;
        self.index += 1;
        // A dropout of the slope (NaN v) makes the acceleration path's force NaN too.
        let phi_accel = -inertia - self.shear.c * load.v;
        let decision = self.test.update(load.x, load.v, load.phi, phi_accel);
        self.follow(time, &decision);
        if !(load.is_finite() && phi_accel.is_finite()) {
            return DROPOUT;
        }
        let phi = match decision.faulty {
            Some(SensorChannel::Phi) => phi_accel,
            _ => load.phi,
        };
        Sample::passive(load.x, load.v, phi)
    }
}

impl FrontEnd for RedundantFrontEnd {
    fn lookahead(&self) -> usize {
        self.load.lookahead()
    }

    #[inline]
    fn push(&mut self, c: &Channels) -> Option<Sample> {
        let floors_ok = super::front_end::all_finite(&c.a_floors[..self.shear.floors]);
        let inertia = if floors_ok && c.a_ground.is_finite() {
            self.shear.inertia(c)
        } else {
            f64::NAN
        };
        // Both take every sample, in step: the inertia comes out with its sample's slope.
        let carried = self.inertia.carry(c.x, inertia);
        let load = self.load.push(c)?;
        Some(self.emit(load, carried.unwrap_or(f64::NAN)))
    }

    fn drain(&mut self) -> Option<Sample> {
        let load = self.load.drain()?;
        let carried = self.inertia.drain_carried().unwrap_or(f64::NAN);
        Some(self.emit(load, carried))
    }

    fn reset(&mut self) {
        self.load.reset();
        self.inertia.reset();
        self.test.reset();
        self.index = 0;
        self.open = None;
        self.closed.clear();
        self.let_go = 0;
    }
}

/// Samples whose sensor state the monitor remembers until their decision: more than the
/// longest lag.
const RING: usize = MAX_LAG + 1;

/// The redundant front end before a monitor, the verdicts merged ([`merged_verdict`]);
/// generic over the monitor's decision stage (checkpoint kind 6 with the sequential
/// test, 8 with the GLR). The sensor test runs before the decision stage, so a sensor's
/// gain change is named [`Verdict::Sensor`] and the isolator judged on the other path,
/// whether the stage tests against the model or against a learned baseline.
#[derive(Debug, Clone, PartialEq)]
pub struct RedundantMonitor<Dc = SequentialTest> {
    /// The front end and its sensor test.
    pub front: RedundantFrontEnd,
    /// The isolator's monitor.
    pub monitor: PaperMonitor<Dc>,
    /// Whether a sensor alarm was open at each of the last [`RING`] samples.
    pub(crate) ring: [bool; RING],
}

impl<Dc: DecisionStage> RedundantMonitor<Dc> {
    /// `monitor` fed by `front`.
    pub fn new(front: RedundantFrontEnd, monitor: PaperMonitor<Dc>) -> Self {
        Self {
            front,
            monitor,
            ring: [false; RING],
        }
    }

    /// Samples between an input and its decision.
    pub fn lag(&self) -> usize {
        self.monitor.lag() + self.front.lookahead()
    }

    /// Takes in one sample's channels; returns what is decided about the sample `lag()`
    /// back (its verdict merged), or `None` while warming up. Errors as
    /// [`crate::decision::monitor::Monitor::update`].
    #[inline]
    pub fn update(&mut self, channels: &Channels) -> Result<Option<MonitorStep>> {
        let Some(sample) = self.front.push(channels) else {
            return Ok(None);
        };
        // The sample emitted is number index - 1 (the monitor counts it from 0 as well).
        let index = (self.front.index - 1) as usize;
        self.ring[index % RING] = self.front.sensor_open();
        // While the paths are in dispute a sensor is faulty (single-fault assumption):
        // the isolator's decision stage holds until the test names it or lets it go.
        let held = self.front.disputed();
        let Some(mut step) = self.monitor.update_held(sample, held)? else {
            return Ok(None);
        };
        let open = self.ring[step.output.index as usize % RING];
        step.decision.verdict = merged_verdict(step.decision.verdict, open);
        Ok(Some(step))
    }

    /// Feeds a block of `n` samples' channels (`channels`: `x, phi, a_base, a_ground`,
    /// and `a_floors` with floors), as `n` calls of [`Self::update`]: each sample decided
    /// is appended to the `columns` chosen of `out`, the isolator's events that changed to
    /// `out.events` (as [`crate::decision::monitor::Monitor::update_block_with`]) and the sensor alarms that changed
    /// to `sensor_alarms` (opened as they stood when raised, closed, and the open one as
    /// it stands at the block's end; an alarm already there with the same onset is
    /// replaced). Stops at the first error, with `out` holding every sample decided before
    /// it. Nothing is allocated per sample beyond the outputs' growth.
    ///
    /// Errors: `Input` naming a column of the wrong length, or one the set takes and is
    /// not given, before any sample is taken in; then as [`crate::decision::monitor::Monitor::update`].
    pub fn update_block_with(
        &mut self,
        channels: &ChannelColumns<'_>,
        n: usize,
        out: &mut crate::Detection,
        sensor_alarms: &mut Vec<SensorAlarm>,
        columns: BlockColumns,
    ) -> Result<()> {
        let floors = self.front.floors();
        channels.check(n, floors)?;
        require_channels(channels)?;
        let dropped_before = self.monitor.detector().dropped_samples();
        let result = (|| {
            for i in 0..n {
                let open_before = self.front.open;
                let closed_before = self.front.closed.len() as u64 + self.front.let_go;
                let step = self.update(&channels.at(i, floors))?;
                self.push_sensor_changes(open_before, closed_before, sensor_alarms);
                if let Some(step) = step {
                    out.push_step(&step, columns);
                    out.push_events(&step, self.monitor.open_event());
                }
            }
            Ok(())
        })();
        if let Some(open) = self.monitor.open_event() {
            crate::decision::alarm::record_event(&mut out.events, *open);
        }
        if let Some(open) = self.front.open {
            record_sensor_alarm(sensor_alarms, open);
        }
        out.dropped += self.monitor.detector().dropped_samples() - dropped_before;
        result
    }

    /// The sensor alarms one sample closed or opened, given the open one and the closed
    /// count before it.
    #[inline(always)]
    fn push_sensor_changes(
        &self,
        open_before: Option<SensorAlarm>,
        closed_before: u64,
        sensor_alarms: &mut Vec<SensorAlarm>,
    ) {
        let front = &self.front;
        if front.closed.len() as u64 + front.let_go > closed_before {
            // The alarm open before closed at this sample (kept in the ring unless its
            // capacity is 0, when it is rebuilt as `follow` closed it).
            let closed = match (front.capacity, front.closed.back(), open_before) {
                (c, Some(last), _) if c > 0 => Some(*last),
                (_, _, Some(open)) => Some(SensorAlarm {
                    event: AlarmEvent {
                        end: Some((front.index - 1) as f64 * front.dt),
                        ..open.event
                    },
                    ..open
                }),
                _ => None,
            };
            if let Some(closed) = closed {
                record_sensor_alarm(sensor_alarms, closed);
            }
        }
        if let Some(open) = front.open {
            let new = open_before.is_none_or(|b| b.event.start != open.event.start);
            if new {
                record_sensor_alarm(sensor_alarms, open);
            }
        }
    }

    /// Back to the freshly constructed state.
    pub fn reset(&mut self) {
        self.front.reset();
        self.monitor.reset();
        self.ring = [false; RING];
    }
}

impl RedundantMonitor<GlrTest> {
    /// Starts a new record (the next earthquake): the front end and its sensor test as
    /// freshly built (the test commissions its gains again on the new record), the
    /// monitor's [`crate::decision::monitor::Monitor::start_record`] (the GLR's learned
    /// baseline kept).
    pub fn start_record(&mut self) {
        self.front.reset();
        self.monitor.start_record();
        self.ring = [false; RING];
    }
}

/// Appends `alarm` to `alarms`, or replaces the last one if it is the same alarm (the
/// same onset and sensor), as [`crate::decision::alarm::record_event`] does for events.
fn record_sensor_alarm(alarms: &mut Vec<SensorAlarm>, alarm: SensorAlarm) {
    match alarms.last_mut() {
        Some(last) if last.channel == alarm.channel && last.event.start == alarm.event.start => {
            *last = alarm;
        }
        _ => alarms.push(alarm),
    }
}

/// `Err(Input)` naming the first channel the redundant set takes that `columns` lacks.
fn require_channels(columns: &ChannelColumns<'_>) -> Result<()> {
    for (name, c) in [
        ("x", columns.x),
        ("phi", columns.phi),
        ("a_base", columns.a_base),
        ("a_ground", columns.a_ground),
    ] {
        if c.is_none() {
            return Err(Error::Input {
                name,
                problem: "is missing: the redundant set takes it".into(),
            });
        }
    }
    Ok(())
}

/// What the redundant front end makes of a whole record: the detector's inputs, whether
/// a sensor alarm was open at each sample, and the sensor alarms (the last may be open).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RedundantInputs {
    /// `x`, `v`, the trusted path's `Phi`.
    pub observer: [Vec<f64>; 3],
    /// Whether a sensor alarm was open at each sample.
    pub sensor_open: Vec<bool>,
    /// Whether the force paths were in dispute after each sample
    /// ([`RedundantFrontEnd::disputed`]); the decision on sample `j` holds where it is
    /// true at sample `j + lag` ([`held_decisions`]), as the streaming monitor's.
    pub disputed: Vec<bool>,
    /// The sensor alarms in time order (closed ones, then the open one).
    pub alarms: Vec<SensorAlarm>,
}

/// The record `columns` of `n` samples through `front` (reset first, and after): the same
/// code, sample by sample, as the streaming [`RedundantMonitor`].
///
/// Errors: `Input` naming a column of the wrong length, or one the set needs and lacks.
pub fn redundant_inputs(
    front: &mut RedundantFrontEnd,
    columns: &ChannelColumns<'_>,
    n: usize,
) -> Result<RedundantInputs> {
    let floors = front.floors();
    columns.check(n, floors)?;
    require_channels(columns)?;
    front.reset();
    let mut out = RedundantInputs {
        observer: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
        sensor_open: vec![false; n],
        disputed: vec![false; n],
        alarms: Vec::new(),
    };
    let mut closed_before = 0;
    let mut k = 0;
    let mut store = |front: &RedundantFrontEnd, s: Sample, out: &mut RedundantInputs| {
        if k < n {
            out.observer[0][k] = s.x;
            out.observer[1][k] = s.v;
            out.observer[2][k] = s.phi;
            out.sensor_open[k] = front.sensor_open();
            out.disputed[k] = front.disputed();
        }
        k += 1;
        // Every closed alarm, even beyond the ring's capacity.
        let closed = front.closed.len() as u64 + front.let_go;
        if closed > closed_before {
            if let Some(last) = front.closed.back() {
                out.alarms.push(*last);
            }
            closed_before = closed;
        }
    };
    for i in 0..n {
        if let Some(s) = front.push(&columns.at(i, floors)) {
            store(front, s, &mut out);
        }
    }
    while let Some(s) = front.drain() {
        store(front, s, &mut out);
    }
    out.alarms.extend(front.open);
    front.reset();
    Ok(out)
}

/// Where the decision stage holds, per sample, for a detector of lag `lag`: the decision
/// on sample `j` is made when sample `j + lag` has come in, so it holds where the paths
/// were in dispute then (the streaming [`RedundantMonitor`]'s rule); the last `lag`
/// samples, decided after the record's end, take its last state.
pub fn held_decisions(disputed: &[bool], lag: usize) -> Vec<bool> {
    let last = disputed.last().copied().unwrap_or(false);
    (0..disputed.len())
        .map(|j| disputed.get(j + lag).copied().unwrap_or(last))
        .collect()
}
