//! Version 6 of the checkpoint format, frozen, and its migration to the current version:
//! the same state without the closed events (version 6 kept only the open one, so a
//! migrated monitor's [`EventLog`] starts empty, with the default capacity).
//!
//! These structs are version 6's layout and must not change. A type they hold that
//! changes in a later version must first be copied here in its version-6 form.

use serde::Deserialize;

use super::{decode, ControlledPayload, DetectorPayload, MonitorPayload};
use crate::decision::alarm::AlarmTracker;
use crate::decision::controlled_monitor::{MergeState, VoltageStep};
use crate::decision::event_log::EventLog;
use crate::decision::sequential::{SequentialSettings, SequentialSnapshot};
use crate::decision::voltage_test::{VoltageState, VoltageTestSettings};
use crate::detector::input_window::InputWindowSnapshot;
use crate::detector::pipeline::PipelineSnapshot;
use crate::error::Result;
use crate::model::mr_damper::MrDamper;
use crate::model::params::{DetectorGains, IsolatorParams};

/// A detector's version-6 payload.
#[derive(Deserialize)]
#[cfg_attr(test, derive(serde::Serialize))]
struct DetectorV6 {
    params: IsolatorParams,
    gains: DetectorGains,
    dt: f64,
    lag: u64,
    pipeline: PipelineSnapshot,
    window: InputWindowSnapshot,
    diverged_at: Option<f64>,
}

/// A monitor's version-6 payload.
#[derive(Deserialize)]
#[cfg_attr(test, derive(serde::Serialize))]
struct MonitorV6 {
    detector: DetectorV6,
    settings: SequentialSettings,
    decision: SequentialSnapshot,
    alarms: AlarmTracker,
}

/// A controlled monitor's version-6 payload.
#[derive(Deserialize)]
#[cfg_attr(test, derive(serde::Serialize))]
struct ControlledV6 {
    monitor: MonitorV6,
    damper: MrDamper,
    settings: VoltageTestSettings,
    test: VoltageState,
    ring: Vec<VoltageStep>,
    merge: MergeState,
}

impl DetectorV6 {
    fn migrate(self) -> DetectorPayload {
        DetectorPayload {
            params: self.params,
            gains: self.gains,
            dt: self.dt,
            lag: self.lag,
            pipeline: self.pipeline,
            window: self.window,
            diverged_at: self.diverged_at,
        }
    }
}

impl MonitorV6 {
    fn migrate(self) -> MonitorPayload {
        MonitorPayload {
            detector: self.detector.migrate(),
            settings: self.settings,
            decision: self.decision,
            alarms: self.alarms,
            // Version 6 did not keep closed events.
            events: EventLog::default().snapshot(),
        }
    }
}

/// A version-6 monitor payload, migrated.
pub(super) fn monitor(payload: &[u8]) -> Result<MonitorPayload> {
    Ok(decode::<MonitorV6>(payload)?.migrate())
}

/// A version-6 controlled monitor payload, migrated.
pub(super) fn controlled(payload: &[u8]) -> Result<ControlledPayload> {
    let old = decode::<ControlledV6>(payload)?;
    Ok(ControlledPayload {
        monitor: old.monitor.migrate(),
        damper: old.damper,
        settings: old.settings,
        test: old.test,
        ring: old.ring,
        merge: old.merge,
        events: EventLog::default().snapshot(),
    })
}

#[cfg(test)]
mod tests {
    //! Real version-6 byte strings, built by a generator from the version-6 layout: this
    //! generator's bytes were checked equal to `Monitor::to_bytes` of the version-6 build
    //! (main at 34e8cf3) on the same monitor before version 7 existed.

    use super::*;
    use crate::checkpoint::{fnv1a, seal_bytes, MONITOR_KIND};
    use crate::decision::monitor::Monitor;
    use crate::decision::verdict::Verdict;
    use crate::model::fault::{Fault, FaultKind};
    use crate::model::ground_motion::GroundMotion;
    use crate::offline::simulate::simulate;
    use crate::sample::Sample;

    /// A version-6 checkpoint of `monitor`, laid out field by field as version 6 did.
    fn v6_bytes(m: &Monitor) -> Vec<u8> {
        let d = &m.detector;
        let parts = d.parts();
        let old = MonitorV6 {
            detector: DetectorV6 {
                params: *d.params(),
                gains: *d.gains(),
                dt: d.dt(),
                lag: d.lag() as u64,
                pipeline: parts.pipeline.snapshot(),
                window: parts.window.snapshot(),
                diverged_at: parts.diverged_at,
            },
            settings: *m.decision.settings(),
            decision: m.decision.snapshot(),
            alarms: m.alarms,
        };
        let bytes = seal_bytes(6, MONITOR_KIND, &bincode::serialize(&old).unwrap());
        // The envelope as version 6 wrote it: magic, 6, kind 2, length, payload, FNV-1a.
        assert_eq!(&bytes[..12], b"MRFAULT\0\x06\0\0\0");
        let n = bytes.len();
        assert_eq!(fnv1a(&bytes[..n - 8]).to_le_bytes(), bytes[n - 8..]);
        bytes
    }

    /// A monitor fed a stiffness fault until it has an alarm open.
    fn monitor_in_an_alarm() -> (Monitor, Vec<Sample>, usize) {
        let p = IsolatorParams::default();
        let accel = (0..40_000)
            .map(|k| {
                let t = k as f64 * 1e-3;
                3.0 * (6.0 * t).sin() * (0.7 * t).sin().abs()
            })
            .collect();
        let gm = GroundMotion::new(accel, 1e-3, "two bursts").unwrap();
        let fault = Fault::step(FaultKind::Stiffness, -0.3, 6.0, 12.0).unwrap();
        let sim = simulate(&gm, &p, Some(&fault), 1e-3, None).unwrap();
        let samples: Vec<Sample> = (0..sim.t.len())
            .map(|k| Sample {
                x: sim.x[k],
                v: sim.v[k],
                phi: sim.phi[k],
                u: 0.0,
            })
            .collect();
        let mut m = Monitor::new(
            &p,
            &DetectorGains::default(),
            1e-3,
            20,
            &SequentialSettings::default(),
        )
        .unwrap();
        let mut k = 0;
        while k < samples.len() {
            m.update(samples[k]).unwrap();
            k += 1;
            if m.open_event().is_some() {
                break;
            }
        }
        assert!(m.open_event().is_some(), "the fault must raise an alarm");
        (m, samples, k)
    }

    #[test]
    fn a_version_6_monitor_is_migrated_with_its_open_event_and_goes_on_identically() {
        let (mut m, samples, k) = monitor_in_an_alarm();
        let old = v6_bytes(&m);
        let mut migrated = Monitor::from_bytes(&old).unwrap();
        assert_eq!(migrated.open_event(), m.open_event());
        assert_eq!(migrated.open_event().unwrap().kind, Verdict::Stiffness);
        assert!(migrated.closed_events().is_empty());
        // Apart from the closed events version 6 did not hold, the state is the same.
        m.events = EventLog::default();
        assert_eq!(migrated, m);
        for s in &samples[k..] {
            let (a, b) = (m.update(*s).unwrap(), migrated.update(*s).unwrap());
            // Debug forms, bit for bit: the undetermined sizes are NaN in both.
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
        }
        assert!(
            !migrated.closed_events().is_empty(),
            "the open event closes later"
        );
        // And the migrated monitor's own checkpoint is the current version, with its events.
        let bytes = migrated.to_bytes();
        assert_eq!(bytes[8..12], crate::CHECKPOINT_VERSION.to_le_bytes());
        let again = Monitor::from_bytes(&bytes).unwrap();
        assert_eq!(again.closed_events(), migrated.closed_events());
        assert_eq!(again.to_bytes(), bytes);
    }

    #[test]
    fn a_version_6_controlled_monitor_is_migrated() {
        use crate::checkpoint::CONTROLLED_KIND;
        use crate::decision::controlled_monitor::ControlledMonitor;
        let (_, samples, _) = monitor_in_an_alarm();
        let p = IsolatorParams::default();
        let mut c = ControlledMonitor::new(
            &p,
            &DetectorGains::default(),
            1e-3,
            20,
            &SequentialSettings::default(),
            &MrDamper::scaled_to(&p),
            &VoltageTestSettings::default(),
        )
        .unwrap();
        let half = samples.len() / 2;
        for s in &samples[..half] {
            c.update(s.x, s.v, s.phi, 1.0).unwrap();
        }
        let m = &c.monitor;
        let parts = m.detector.parts();
        let old = ControlledV6 {
            monitor: MonitorV6 {
                detector: DetectorV6 {
                    params: *m.detector.params(),
                    gains: *m.detector.gains(),
                    dt: m.detector.dt(),
                    lag: m.detector.lag() as u64,
                    pipeline: parts.pipeline.snapshot(),
                    window: parts.window.snapshot(),
                    diverged_at: parts.diverged_at,
                },
                settings: *m.decision.settings(),
                decision: m.decision.snapshot(),
                alarms: m.alarms,
            },
            damper: c.damper,
            settings: c.settings,
            test: *c.test.state(),
            ring: c.ring.clone(),
            merge: c.merge,
        };
        let bytes = seal_bytes(6, CONTROLLED_KIND, &bincode::serialize(&old).unwrap());
        let mut migrated = ControlledMonitor::from_bytes(&bytes).unwrap();
        assert!(migrated.closed_events().is_empty());
        // (Debug forms: the coil event's interval is NaN.) The passive record read with a
        // commanded 1 V is a coil fault, open here.
        assert!(c.open_event().is_some());
        assert_eq!(
            format!("{:?}", migrated.open_event()),
            format!("{:?}", c.open_event())
        );
        // The original's closed events (if any) are what version 6 did not keep.
        c.events = EventLog::default();
        c.monitor.events = EventLog::default();
        assert_eq!(migrated.to_bytes(), c.to_bytes());
        for s in &samples[half..half + 2000] {
            let a = c.update(s.x, s.v, s.phi, 1.0).unwrap();
            let b = migrated.update(s.x, s.v, s.phi, 1.0).unwrap();
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
        }
    }

    #[test]
    fn a_version_5_checkpoint_is_still_refused() {
        let (m, _, _) = monitor_in_an_alarm();
        let mut old = v6_bytes(&m);
        old[8..12].copy_from_slice(&5u32.to_le_bytes());
        let n = old.len();
        let checksum = fnv1a(&old[..n - 8]);
        old[n - 8..].copy_from_slice(&checksum.to_le_bytes());
        let err = Monitor::from_bytes(&old).unwrap_err().to_string();
        assert!(err.contains("version 5"), "{err}");
    }
}
