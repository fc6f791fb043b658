//! Alarm thresholds changed in place (`Monitor::set_thresholds`): an operator reloading a
//! threshold during an aftershock keeps the detector's state and the open alarm; the
//! change is the same as building the monitor with the new thresholds; a checkpoint
//! carries them; a bad threshold is refused by name and changes nothing.

mod common;

use common::synthetic_quake;
use mrfault_core::{
    simulate, DetectorGains, Error, Fault, FaultKind, IsolatorParams, Monitor, MonitorStep, Sample,
    SequentialSettings, Simulation,
};

const DT: f64 = 1e-3;
const LAG: usize = 20;
/// The thresholds the monitors are built with, and those an operator reloads: a little
/// above the default 0.025, so that the paper's dA = -0.2 fault still raises its alarm.
const BUILT: [f64; 2] = [0.025, 0.025];
const RELOADED: [f64; 2] = [0.03, 0.035];

fn stream() -> Simulation {
    let fault = Fault::step(FaultKind::Stiffness, -0.2, 8.0, 14.0).unwrap();
    simulate(
        &synthetic_quake(22, 20.0, 0.01, 3.0),
        &IsolatorParams::default(),
        Some(&fault),
        DT,
        None,
    )
    .unwrap()
}

fn monitor(thresholds: [f64; 2]) -> Monitor {
    let settings = SequentialSettings {
        thresholds,
        ..SequentialSettings::default()
    };
    Monitor::new(
        &IsolatorParams::default(),
        &DetectorGains::default(),
        DT,
        LAG,
        &settings,
    )
    .unwrap()
}

fn sample(sim: &Simulation, k: usize) -> Sample {
    Sample::passive(sim.x[k], sim.v[k], sim.phi[k])
}

/// Every number of a step, as bits (NaN equals NaN), and its alarm change.
fn bits(step: &Option<MonitorStep>) -> String {
    format!("{step:?}")
}

#[test]
fn set_before_the_first_sample_equals_building_with_them() {
    let sim = stream();
    let mut built = monitor(RELOADED);
    let mut changed = monitor(BUILT);
    changed.set_thresholds(RELOADED).unwrap();
    assert_eq!(changed.decision_stage().settings().thresholds, RELOADED);
    for k in 0..sim.t.len() {
        let (a, b) = (
            built.update(sample(&sim, k)),
            changed.update(sample(&sim, k)),
        );
        assert_eq!(bits(&a.unwrap()), bits(&b.unwrap()), "sample {k}");
    }
    assert_eq!(
        format!("{:?}", built.closed_events()),
        format!("{:?}", changed.closed_events())
    );
}

#[test]
fn an_open_alarm_survives_a_change_and_a_checkpoint_keeps_the_new_thresholds() {
    let sim = stream();
    let n = sim.t.len();
    let mut mon = monitor(BUILT);
    let mut k = 0;
    while mon.open_event().is_none() {
        mon.update(sample(&sim, k)).unwrap();
        k += 1;
        assert!(k < n, "no alarm in the stream");
    }
    let open = *mon.open_event().unwrap();
    let seen = mon.detector().samples_seen();
    mon.set_thresholds(RELOADED).unwrap();
    // The state goes on: the same open alarm, the same clock, nothing warms up again.
    assert_eq!(mon.open_event(), Some(&open));
    assert_eq!(mon.detector().samples_seen(), seen);
    let step = mon.update(sample(&sim, k)).unwrap().unwrap();
    assert!(step.alarm(), "the alarm closed at the change");
    assert_eq!(mon.open_event().map(|e| e.start), Some(open.start));
    k += 1;

    let mut restored = Monitor::from_bytes(&mon.to_bytes()).unwrap();
    assert_eq!(restored.decision_stage().settings().thresholds, RELOADED);
    for j in k..n {
        let (a, b) = (
            mon.update(sample(&sim, j)),
            restored.update(sample(&sim, j)),
        );
        assert_eq!(bits(&a.unwrap()), bits(&b.unwrap()), "sample {j}");
    }
    // One event over the change, not two: it was neither closed nor reopened by it.
    let events: Vec<_> = mon.closed_events().iter().collect();
    assert_eq!(events.len(), 1, "{events:?}");
    assert_eq!(events[0].start, open.start);
    assert_eq!(events[0].raised, open.raised);
}

#[test]
fn a_bad_threshold_is_refused_by_name_and_changes_nothing() {
    let mut mon = monitor(BUILT);
    for (bad, name) in [
        ([0.0, 0.03], "threshold (stiffness)"),
        ([-1.0, 0.03], "threshold (stiffness)"),
        ([0.03, f64::NAN], "threshold (damping)"),
        ([0.03, f64::INFINITY], "threshold (damping)"),
    ] {
        match mon.set_thresholds(bad) {
            Err(Error::Parameter {
                name: got, bound, ..
            }) => {
                assert_eq!(got, name);
                assert!(bound.contains("> 0"), "{bound}");
            }
            other => panic!("{bad:?}: {other:?}"),
        }
        assert_eq!(mon.decision_stage().settings().thresholds, BUILT);
    }
}
