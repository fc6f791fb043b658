//! Checkpoints of a streaming [`Detector`], [`Monitor`] with the paper's stages, or
//! [`ControlledMonitor`]: a
//! versioned, checksummed envelope around a serde encoding of the state, so that a
//! monitoring process can restart and go on exactly where it stopped.
//!
//! Envelope (little-endian): magic `b"MRFAULT\0"`, format version `u32`, kind `u32`
//! (`1` detector, `2` monitor, `3` controlled monitor, `4` monitor behind a sensor front
//! end, `5` GLR monitor, `6` monitor behind the redundant set's front end, `7` GLR monitor
//! behind a sensor front end, `8` GLR monitor behind the redundant set's front end),
//! payload length `u32`, payload, FNV-1a 64-bit checksum `u64`
//! of everything before it. The payload is [`bincode`] (fixed-width little-endian
//! integers) of a struct that derives serde: the construction arguments (from which every
//! derived constant is rebuilt) followed by what evolves. Loading checks the envelope,
//! decodes, and re-validates everything, so a corrupted, truncated, foreign or
//! unknown-version checkpoint is an error, never garbage.
//!
//! **Versions.** Version 8 is the current one. A version-7 checkpoint is read as it is,
//! except a GLR monitor's (kind 5), which is migrated ([`v7`]: version 8 keeps the GLR's
//! prefix sums instead of its windows' sums); a version-6 checkpoint (mrfault 0.1 after
//! session 6) is migrated on load ([`v6`]): a service upgraded in place keeps its open
//! event and its learned state. Older ones are refused. Adding a field to version 8
//! (before it ships) means appending it to its payload struct below and giving it its
//! value for a migrated checkpoint in [`v6`]'s and [`v7`]'s `migrate` functions.

use serde::{Deserialize, Serialize};

mod v6;
mod v7;

use crate::decision::alarm::AlarmTracker;
use crate::decision::controlled_monitor::{ControlledMonitor, MergeState, VoltageStep};
use crate::decision::event_log::{EventLog, EventLogSnapshot};
use crate::decision::glr::{GlrSettings, GlrSnapshot, GlrTest};
use crate::decision::monitor::Monitor;
use crate::decision::sequential::{SequentialSettings, SequentialSnapshot};
use crate::decision::voltage_test::{VoltageState, VoltageTestSettings};
use crate::detector::input_window::InputWindowSnapshot;
use crate::detector::pipeline::PipelineSnapshot;
use crate::detector::streaming::Detector;
use crate::error::{Error, Result};
use crate::model::mr_damper::MrDamper;
use crate::model::params::{DetectorGains, IsolatorParams};
use crate::sensors::monitor::SensorMonitor;
use crate::sensors::redundant::{RedundantFrontEnd, RedundantMonitor, RedundantSnapshot};
use crate::sensors::sets::SensorFrontEnd;

const MAGIC: &[u8; 8] = b"MRFAULT\0";
/// Bumped whenever the payload changes; the previous version is migrated, older ones are
/// refused, not guessed at. Version 1 (mrfault 0.1.0) was a hand-laid-out detector state;
/// 4 added the anchored fit's velocity sum to the sequential test, 5 the controlled
/// monitor (kind 3; the detector's and monitor's payloads are version 4's), 6 the alarm
/// events' raised time, 7 the closed events (a bounded [`EventLog`]) and the sensor-set
/// monitor (kind 4: a monitor's payload and its sensor front end) and the GLR monitor
/// (kind 5), 8 the GLR's prefix sums (kinds 1-4 unchanged from 7) and the redundant-set
/// monitor (kind 6); then, in the same version, the GLR monitor behind a sensor front end
/// (kind 7) and behind the redundant set's (kind 8), new kinds whose payloads are the
/// GLR monitor's (kind 5) and the front end's as kinds 4 and 6 store them.
pub const CHECKPOINT_VERSION: u32 = 8;
/// The version [`v7`] migrates (a GLR monitor's; the other kinds' payloads are version 8's).
const VERSION_7: u32 = 7;
/// The version [`v6`] migrates.
const PREVIOUS_VERSION: u32 = 6;
const HEADER_LEN: usize = 8 + 4 + 4 + 4;
const CHECKSUM_LEN: usize = 8;
const DETECTOR_KIND: u32 = 1;
const MONITOR_KIND: u32 = 2;
const CONTROLLED_KIND: u32 = 3;
/// A [`SensorMonitor`]: the monitor's payload, then its front end's state (new with the
/// sensor sets, in the version that brought them; the other kinds' payloads unchanged).
const SENSOR_KIND: u32 = 4;
/// A monitor with the GLR decision stage (new in version 7; its version-7 payload is migrated by [`v7`]).
const GLR_MONITOR_KIND: u32 = 5;
/// A [`RedundantMonitor`]: the monitor's payload, then the redundant front end with its
/// sensor test and sensor alarms, then the sensor state of the samples awaiting their
/// decision (new in version 8, so it has no migration).
const REDUNDANT_KIND: u32 = 6;
/// A [`SensorMonitor`] with the GLR stage: kind 4's layout with kind 5's monitor (new in
/// version 8, no migration).
const GLR_SENSOR_KIND: u32 = 7;
/// A [`RedundantMonitor`] with the GLR stage: kind 6's layout with kind 5's monitor (new
/// in version 8, no migration).
const GLR_REDUNDANT_KIND: u32 = 8;

/// A detector's checkpoint payload.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct DetectorPayload {
    params: IsolatorParams,
    gains: DetectorGains,
    dt: f64,
    lag: u64,
    pipeline: PipelineSnapshot,
    window: InputWindowSnapshot,
    diverged_at: Option<f64>,
}

/// A monitor's checkpoint payload: its detector's, then the decision stage and alarms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct MonitorPayload {
    detector: DetectorPayload,
    settings: SequentialSettings,
    decision: SequentialSnapshot,
    alarms: AlarmTracker,
    events: EventLogSnapshot,
}

/// A GLR monitor's checkpoint payload: its detector's, the GLR stage (with its learned
/// baseline) and the alarms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct GlrMonitorPayload {
    detector: DetectorPayload,
    settings: GlrSettings,
    decision: GlrSnapshot,
    alarms: AlarmTracker,
    events: EventLogSnapshot,
}

/// A controlled monitor's checkpoint payload: its passive monitor's, the damper and
/// voltage test, the ring of voltage decisions waiting for the monitor's, the merge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct ControlledPayload {
    monitor: MonitorPayload,
    damper: MrDamper,
    settings: VoltageTestSettings,
    test: VoltageState,
    ring: Vec<VoltageStep>,
    merge: MergeState,
    events: EventLogSnapshot,
}

/// A sensor-set monitor's payload: its monitor's, then the front end (construction
/// arguments and state together: it is plain data).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct SensorPayload {
    monitor: MonitorPayload,
    front: SensorFrontEnd,
}

/// A redundant-set monitor's payload.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct RedundantPayload {
    monitor: MonitorPayload,
    front: RedundantSnapshot,
    ring: Vec<bool>,
}

/// A GLR sensor-set monitor's payload (kind 7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct GlrSensorPayload {
    monitor: GlrMonitorPayload,
    front: SensorFrontEnd,
}

/// A GLR redundant-set monitor's payload (kind 8).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct GlrRedundantPayload {
    monitor: GlrMonitorPayload,
    front: RedundantSnapshot,
    ring: Vec<bool>,
}

/// FNV-1a, 64 bit: small, dependency-free, and catches any corrupted byte.
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

fn corrupt(problem: impl Into<String>) -> Error {
    Error::Input {
        name: "checkpoint",
        problem: problem.into(),
    }
}

fn kind_name(kind: u32) -> &'static str {
    match kind {
        DETECTOR_KIND => "a detector",
        MONITOR_KIND => "a monitor",
        CONTROLLED_KIND => "a controlled monitor",
        SENSOR_KIND => "a sensor-set monitor",
        GLR_MONITOR_KIND => "a GLR monitor",
        REDUNDANT_KIND => "a redundant-set monitor",
        GLR_SENSOR_KIND => "a GLR sensor-set monitor",
        GLR_REDUNDANT_KIND => "a GLR redundant-set monitor",
        _ => "an unknown kind of",
    }
}

/// The envelope around a payload.
fn seal<T: Serialize>(kind: u32, payload: &T) -> Vec<u8> {
    let payload = bincode::serialize(payload).expect("plain data always serialises");
    seal_bytes(CHECKPOINT_VERSION, kind, &payload)
}

/// The envelope around an encoded payload, of any version.
fn seal_bytes(version: u32, kind: u32, payload: &[u8]) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(HEADER_LEN + payload.len() + CHECKSUM_LEN);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&version.to_le_bytes());
    bytes.extend_from_slice(&kind.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    bytes.extend_from_slice(payload);
    let checksum = fnv1a(&bytes);
    bytes.extend_from_slice(&checksum.to_le_bytes());
    bytes
}

/// The version and encoded payload inside a checked envelope of the expected kind.
fn open(bytes: &[u8], kind: u32) -> Result<(u32, &[u8])> {
    if bytes.len() < HEADER_LEN + CHECKSUM_LEN || &bytes[..8] != MAGIC {
        return Err(corrupt(
            "is not an mrfault checkpoint (bad magic or too short)",
        ));
    }
    let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
    let version = word(8);
    if ![PREVIOUS_VERSION, VERSION_7, CHECKPOINT_VERSION].contains(&version) {
        return Err(corrupt(format!(
            "has format version {version}, this build reads versions {PREVIOUS_VERSION} \
             to {CHECKPOINT_VERSION} (older checkpoints do not carry over: start a fresh \
             detector)"
        )));
    }
    let found = word(12);
    if found != kind {
        return Err(corrupt(format!(
            "is {} checkpoint, not {} one",
            kind_name(found),
            kind_name(kind)
        )));
    }
    let payload_len = word(16) as usize;
    if bytes.len() != HEADER_LEN + payload_len + CHECKSUM_LEN {
        return Err(corrupt(format!(
            "is {} bytes long but its header announces a payload of {payload_len} \
             ({} in all): truncated or padded",
            bytes.len(),
            HEADER_LEN + payload_len + CHECKSUM_LEN
        )));
    }
    let (body, tail) = bytes.split_at(HEADER_LEN + payload_len);
    let stored = u64::from_le_bytes(tail.try_into().expect("8 bytes"));
    if fnv1a(body) != stored {
        return Err(corrupt("checksum mismatch: the bytes were corrupted"));
    }
    Ok((version, &body[HEADER_LEN..]))
}

/// A payload decoded, all of it.
fn decode<T: for<'de> Deserialize<'de>>(payload: &[u8]) -> Result<T> {
    let mut reader = payload;
    let decoded: T = bincode::deserialize_from(&mut reader)
        .map_err(|e| corrupt(format!("does not decode ({e})")))?;
    if !reader.is_empty() {
        return Err(corrupt("has bytes after its payload"));
    }
    Ok(decoded)
}

impl DetectorPayload {
    fn of(detector: &Detector) -> Self {
        let parts = detector.parts();
        Self {
            params: *detector.params(),
            gains: *detector.gains(),
            dt: detector.dt(),
            lag: detector.lag() as u64,
            pipeline: parts.pipeline.snapshot(),
            window: parts.window.snapshot(),
            diverged_at: parts.diverged_at,
        }
    }

    /// The detector it describes, rebuilt from its arguments (validated) and restored.
    fn restore(&self) -> Result<Detector> {
        let lag = usize::try_from(self.lag).map_err(|_| corrupt("lag out of range"))?;
        let mut detector = Detector::new(&self.params, &self.gains, self.dt, lag)?;
        let p = &self.pipeline;
        if p.state.iter().chain(&[p.w_limit]).any(|v| !v.is_finite()) {
            return Err(corrupt("holds a non-finite state value"));
        }
        if self.diverged_at.is_some_and(|t| !t.is_finite()) {
            return Err(corrupt("holds inconsistent counters"));
        }
        let parts = detector.parts_mut();
        parts.window.restore(&self.window).map_err(corrupt)?;
        parts.pipeline.restore(p);
        *parts.diverged = self.diverged_at.map(|time| {
            Box::new(Error::Diverged {
                time,
                reason: "restored from the checkpoint of a diverged detector".into(),
            })
        });
        Ok(detector)
    }
}

impl Detector {
    /// The detector's complete state as bytes (see the module docs for the format).
    pub fn to_bytes(&self) -> Vec<u8> {
        seal(DETECTOR_KIND, &DetectorPayload::of(self))
    }

    /// A detector restored from [`Detector::to_bytes`]; it continues bit-identically.
    ///
    /// Errors: `Input` naming `checkpoint` for a foreign, truncated, corrupted or
    /// other-version byte string; `Parameter` if the stored parameters are invalid.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self> {
        // A detector's payload is the same in versions 6 to 8.
        let (_, payload) = open(bytes, DETECTOR_KIND)?;
        decode::<DetectorPayload>(payload)?.restore()
    }
}

impl MonitorPayload {
    fn of(monitor: &Monitor) -> Self {
        Self {
            detector: DetectorPayload::of(&monitor.detector),
            settings: *monitor.decision.settings(),
            decision: monitor.decision.snapshot(),
            alarms: monitor.alarms,
            events: monitor.events.snapshot(),
        }
    }

    /// The monitor it describes, rebuilt and restored.
    fn restore(&self) -> Result<Monitor> {
        let detector = self.detector.restore()?;
        let mut monitor: Monitor = Monitor::with_stages(detector, &self.settings)?;
        if !self.decision.is_finite() {
            return Err(corrupt("holds a non-finite state value"));
        }
        monitor.decision.restore(&self.decision);
        monitor.alarms = self.alarms;
        monitor.events = EventLog::restore(&self.events).map_err(corrupt)?;
        Ok(monitor)
    }
}

impl Monitor {
    /// The monitor's complete state as bytes (see the module docs for the format).
    pub fn to_bytes(&self) -> Vec<u8> {
        seal(MONITOR_KIND, &MonitorPayload::of(self))
    }

    /// A monitor restored from [`Monitor::to_bytes`]; it continues bit-identically.
    ///
    /// Errors as [`Detector::from_bytes`].
    pub fn from_bytes(bytes: &[u8]) -> Result<Self> {
        let (version, payload) = open(bytes, MONITOR_KIND)?;
        match version {
            PREVIOUS_VERSION => v6::monitor(payload)?.restore(),
            _ => decode::<MonitorPayload>(payload)?.restore(),
        }
    }
}

/// The passive monitor with the GLR decision stage.
type GlrMonitor = Monitor<
    crate::detector::observer::LyapunovObserver,
    crate::detector::healthy::BoucWenHealthyModel,
    crate::detector::spline::CubicSplineDifferentiator,
    GlrTest,
>;

impl GlrMonitor {
    /// Whether `bytes` announce a GLR monitor's checkpoint (its kind field; the rest is
    /// checked by [`Self::from_glr_bytes`]). (Named apart from [`Monitor::from_bytes`]:
    /// associated functions of two instantiations of one type would be ambiguous.)
    pub fn is_glr_checkpoint(bytes: &[u8]) -> bool {
        bytes.len() >= HEADER_LEN
            && &bytes[..8] == MAGIC
            && bytes[12..16] == GLR_MONITOR_KIND.to_le_bytes()
    }

    /// The monitor's complete state as bytes, its learned baseline included.
    pub fn to_bytes(&self) -> Vec<u8> {
        seal(GLR_MONITOR_KIND, &GlrMonitorPayload::of(self))
    }

    /// A GLR monitor restored from [`Self::to_bytes`]; it continues bit-identically.
    ///
    /// Errors as [`Detector::from_bytes`].
    pub fn from_glr_bytes(bytes: &[u8]) -> Result<Self> {
        let (version, payload) = open(bytes, GLR_MONITOR_KIND)?;
        if version == PREVIOUS_VERSION {
            return Err(corrupt(
                "is a version-6 GLR checkpoint, which never existed",
            ));
        }
        let payload = if version == VERSION_7 {
            v7::glr_monitor(payload)?
        } else {
            decode::<GlrMonitorPayload>(payload)?
        };
        payload.restore()
    }
}

impl GlrMonitorPayload {
    fn of(monitor: &GlrMonitor) -> Self {
        Self {
            detector: DetectorPayload::of(&monitor.detector),
            settings: *monitor.decision.settings(),
            decision: monitor.decision.snapshot(),
            alarms: monitor.alarms,
            events: monitor.events.snapshot(),
        }
    }

    /// The GLR monitor it describes, rebuilt and restored.
    fn restore(&self) -> Result<GlrMonitor> {
        let detector = self.detector.restore()?;
        let mut monitor = GlrMonitor::with_stages(detector, &self.settings)?;
        if !self.decision.is_finite() {
            return Err(corrupt("holds a non-finite state value"));
        }
        monitor.decision.restore(&self.decision).map_err(corrupt)?;
        monitor.alarms = self.alarms;
        monitor.events = EventLog::restore(&self.events).map_err(corrupt)?;
        Ok(monitor)
    }
}

/// `Err` for a kind new in version 8 found in an older version's envelope.
fn new_in_version_8(version: u32, what: &str) -> Result<()> {
    if version == CHECKPOINT_VERSION {
        return Ok(());
    }
    Err(corrupt(format!(
        "is a version-{version} {what} checkpoint, a kind that version did not have"
    )))
}

impl SensorMonitor<SensorFrontEnd, GlrTest> {
    /// Whether `bytes` announce a GLR sensor-set monitor's checkpoint (kind 7; the rest
    /// is checked by [`Self::from_glr_bytes`]).
    pub fn is_glr_checkpoint(bytes: &[u8]) -> bool {
        has_kind(bytes, GLR_SENSOR_KIND)
    }

    /// The complete state of the GLR `monitor` behind `front` as bytes, its learned
    /// baseline included.
    pub fn glr_checkpoint(monitor: &GlrMonitor, front: &SensorFrontEnd) -> Vec<u8> {
        seal(
            GLR_SENSOR_KIND,
            &GlrSensorPayload {
                monitor: GlrMonitorPayload::of(monitor),
                front: front.clone(),
            },
        )
    }

    /// Its complete state as bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        Self::glr_checkpoint(&self.monitor, &self.front)
    }

    /// A GLR sensor-set monitor restored from [`Self::to_bytes`]; it continues
    /// bit-identically. (Named apart from [`SensorMonitor::from_bytes`], as
    /// [`GlrMonitor::from_glr_bytes`] is.)
    ///
    /// Errors as [`SensorMonitor::from_bytes`].
    pub fn from_glr_bytes(bytes: &[u8]) -> Result<Self> {
        let (version, payload) = open(bytes, GLR_SENSOR_KIND)?;
        new_in_version_8(version, "GLR sensor-set")?;
        let payload = decode::<GlrSensorPayload>(payload)?;
        let monitor = payload.monitor.restore()?;
        payload
            .front
            .check_restored(monitor.dt())
            .map_err(corrupt)?;
        Ok(SensorMonitor::new(payload.front, monitor))
    }
}

impl RedundantMonitor<GlrTest> {
    /// Whether `bytes` announce a GLR redundant-set monitor's checkpoint (kind 8; the
    /// rest is checked by [`Self::from_glr_bytes`]).
    pub fn is_glr_checkpoint(bytes: &[u8]) -> bool {
        has_kind(bytes, GLR_REDUNDANT_KIND)
    }

    /// Its complete state as bytes: the GLR monitor (its learned baseline included), the
    /// front end with its sensor test and sensor alarms, the sensor state of the samples
    /// awaiting their decision.
    pub fn to_bytes(&self) -> Vec<u8> {
        seal(
            GLR_REDUNDANT_KIND,
            &GlrRedundantPayload {
                monitor: GlrMonitorPayload::of(&self.monitor),
                front: self.front.snapshot(),
                ring: self.ring.to_vec(),
            },
        )
    }

    /// A GLR redundant-set monitor restored from [`Self::to_bytes`]; it continues
    /// bit-identically.
    ///
    /// Errors as [`RedundantMonitor::from_bytes`].
    pub fn from_glr_bytes(bytes: &[u8]) -> Result<Self> {
        let (version, payload) = open(bytes, GLR_REDUNDANT_KIND)?;
        new_in_version_8(version, "GLR redundant-set")?;
        let payload = decode::<GlrRedundantPayload>(payload)?;
        let monitor = payload.monitor.restore()?;
        let front =
            RedundantFrontEnd::restore(&payload.front, monitor.detector().params(), monitor.dt())
                .map_err(corrupt)?;
        let mut restored = RedundantMonitor::new(front, monitor);
        if payload.ring.len() != restored.ring.len() {
            return Err(corrupt("holds a sensor ring of the wrong length"));
        }
        restored.ring.copy_from_slice(&payload.ring);
        Ok(restored)
    }
}

/// Whether `bytes` start with the magic and carry `kind` in the kind field.
fn has_kind(bytes: &[u8], kind: u32) -> bool {
    bytes.len() >= HEADER_LEN && &bytes[..8] == MAGIC && bytes[12..16] == kind.to_le_bytes()
}

impl ControlledMonitor {
    /// Whether `bytes` announce a controlled monitor's checkpoint (its kind field; the
    /// rest is checked by [`ControlledMonitor::from_bytes`]).
    pub fn is_checkpoint(bytes: &[u8]) -> bool {
        bytes.len() >= HEADER_LEN
            && &bytes[..8] == MAGIC
            && bytes[12..16] == CONTROLLED_KIND.to_le_bytes()
    }

    /// The controlled monitor's complete state as bytes (see the module docs).
    pub fn to_bytes(&self) -> Vec<u8> {
        let payload = ControlledPayload {
            monitor: MonitorPayload::of(&self.monitor),
            damper: self.damper,
            settings: self.settings,
            test: *self.test.state(),
            ring: self.ring.clone(),
            merge: self.merge,
            events: self.events.snapshot(),
        };
        seal(CONTROLLED_KIND, &payload)
    }

    /// A controlled monitor restored from [`ControlledMonitor::to_bytes`]; it continues
    /// bit-identically.
    ///
    /// Errors as [`Detector::from_bytes`]; `Parameter` for an invalid stored damper.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self> {
        let payload = match open(bytes, CONTROLLED_KIND)? {
            (PREVIOUS_VERSION, payload) => v6::controlled(payload)?,
            (_, payload) => decode::<ControlledPayload>(payload)?,
        };
        let monitor = payload.monitor.restore()?;
        let mut restored = ControlledMonitor::around(monitor, &payload.damper, &payload.settings)?;
        if payload.ring.len() != restored.ring.len() {
            return Err(corrupt("holds a voltage ring of the wrong length"));
        }
        let m = &payload.merge;
        if !payload.test.is_finite() || !m.run.is_finite() || m.level.is_infinite() {
            return Err(corrupt("holds a non-finite state value"));
        }
        restored.test.set_state(payload.test);
        restored.ring.copy_from_slice(&payload.ring);
        restored.merge = payload.merge;
        restored.events = EventLog::restore(&payload.events).map_err(corrupt)?;
        Ok(restored)
    }
}

impl SensorMonitor {
    /// Whether `bytes` announce a sensor-set monitor's checkpoint (its kind field; the
    /// rest is checked by [`SensorMonitor::from_bytes`]).
    pub fn is_checkpoint(bytes: &[u8]) -> bool {
        bytes.len() >= HEADER_LEN
            && &bytes[..8] == MAGIC
            && bytes[12..16] == SENSOR_KIND.to_le_bytes()
    }

    /// The complete state of `monitor` behind `front` as bytes (see the module docs).
    pub fn checkpoint(monitor: &Monitor, front: &SensorFrontEnd) -> Vec<u8> {
        seal(
            SENSOR_KIND,
            &SensorPayload {
                monitor: MonitorPayload::of(monitor),
                front: front.clone(),
            },
        )
    }

    /// Its complete state as bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        Self::checkpoint(&self.monitor, &self.front)
    }

    /// A sensor-set monitor restored from [`SensorMonitor::to_bytes`]; it continues
    /// bit-identically.
    ///
    /// Errors as [`Detector::from_bytes`], and `Input` naming `checkpoint` for a front end
    /// whose state does not fit its settings or the monitor's step.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self> {
        let payload = match open(bytes, SENSOR_KIND)? {
            (PREVIOUS_VERSION, _) => {
                return Err(corrupt(format!(
                    "is a version-{PREVIOUS_VERSION} sensor-set checkpoint, a kind that \
                     version did not have"
                )))
            }
            (_, payload) => decode::<SensorPayload>(payload)?,
        };
        let monitor = payload.monitor.restore()?;
        payload
            .front
            .check_restored(monitor.dt())
            .map_err(corrupt)?;
        Ok(SensorMonitor::new(payload.front, monitor))
    }
}

impl RedundantMonitor {
    /// Whether `bytes` announce a redundant-set monitor's checkpoint (its kind field; the
    /// rest is checked by [`RedundantMonitor::from_bytes`]).
    pub fn is_checkpoint(bytes: &[u8]) -> bool {
        bytes.len() >= HEADER_LEN
            && &bytes[..8] == MAGIC
            && bytes[12..16] == REDUNDANT_KIND.to_le_bytes()
    }

    /// Its complete state as bytes: the monitor, the front end with its sensor test and
    /// sensor alarms, the sensor state of the samples awaiting their decision.
    pub fn to_bytes(&self) -> Vec<u8> {
        seal(
            REDUNDANT_KIND,
            &RedundantPayload {
                monitor: MonitorPayload::of(&self.monitor),
                front: self.front.snapshot(),
                ring: self.ring.to_vec(),
            },
        )
    }

    /// A redundant-set monitor restored from [`RedundantMonitor::to_bytes`]; it continues
    /// bit-identically.
    ///
    /// Errors as [`Detector::from_bytes`], and `Input` naming `checkpoint` for a front end
    /// or sensor test whose state does not fit its settings or the monitor's.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self> {
        let payload = match open(bytes, REDUNDANT_KIND)? {
            (version @ (PREVIOUS_VERSION | VERSION_7), _) => {
                return Err(corrupt(format!(
                    "is a version-{version} redundant-set checkpoint, a kind that \
                     version did not have"
                )))
            }
            (_, payload) => decode::<RedundantPayload>(payload)?,
        };
        let monitor = payload.monitor.restore()?;
        let front =
            RedundantFrontEnd::restore(&payload.front, monitor.detector().params(), monitor.dt())
                .map_err(corrupt)?;
        let mut restored = RedundantMonitor::new(front, monitor);
        if payload.ring.len() != restored.ring.len() {
            return Err(corrupt("holds a sensor ring of the wrong length"));
        }
        restored.ring.copy_from_slice(&payload.ring);
        Ok(restored)
    }
}
