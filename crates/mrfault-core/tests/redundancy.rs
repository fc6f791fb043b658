//! The redundant set `x, phi, a_base, a_ground`: a gain change of the load cell or of the
//! base accelerometer after commissioning is named that channel and never an isolator
//! fault; an isolator fault is named isolator; a healthy run stays quiet; a checkpoint
//! taken mid-alarm continues bit-identically. Seeded synthetic quakes, the noise
//! (LVDT 0.1 mm, load cell 1 kN, accelerometers 0.01 m/s^2 rms).

mod common;

use common::synthetic_quake;
use mrfault_core::sensors::force_paths::SensorChannel;
use mrfault_core::sensors::front_end::Channels;
use mrfault_core::sensors::redundant::{RedundantFrontEnd, RedundantMonitor};
use mrfault_core::sensors::rng::{Gaussian, SplitMix64, Xoshiro256PlusPlus};
use mrfault_core::{
    simulate, DetectorGains, Fault, FaultKind, IsolatorParams, Monitor, MonitorStep,
    SequentialSettings, Simulation, Verdict,
};

const DT: f64 = 1e-3;
/// The sensor noise [m, N, m/s^2].
const NOISE: (f64, f64, f64) = (1e-4, 1e3, 1e-2);
/// When the sensor or isolator changes [s]: after the quake's first strong shaking.
const CHANGE: f64 = 6.0;
/// The sensor test's false-alarm interval: a year, the monitor's default.
const YEAR: f64 = 3.15e7;

/// A sensor gain: which channel, by how much, from [`CHANGE`] on.
#[derive(Clone, Copy)]
enum Change {
    None,
    LoadCell(f64),
    BaseAccelerometer(f64),
}

fn channels(sim: &Simulation, p: &IsolatorParams, change: Change, seed: u64) -> Vec<Channels> {
    let mut seeder = SplitMix64::new(seed);
    let mut streams: Vec<Gaussian> = (0..4)
        .map(|_| Gaussian::new(Xoshiro256PlusPlus::from_splitmix(&mut seeder)))
        .collect();
    (0..sim.t.len())
        .map(|k| {
            let after = sim.t[k] >= CHANGE;
            let (gl, ga) = match change {
                Change::LoadCell(g) if after => (g, 0.0),
                Change::BaseAccelerometer(g) if after => (0.0, g),
                _ => (0.0, 0.0),
            };
            // Eq (1): the isolated mass's absolute acceleration; the ground's from f = -m a_g.
            let a_base = -(p.c * sim.v[k] + sim.phi[k]) / p.m;
            let a_ground = -sim.f[k] / p.m;
            Channels {
                x: sim.x[k] + NOISE.0 * streams[0].next_normal(),
                phi: (1.0 + gl) * sim.phi[k] + NOISE.1 * streams[1].next_normal(),
                a_base: (1.0 + ga) * a_base + NOISE.2 * streams[2].next_normal(),
                a_ground: a_ground + NOISE.2 * streams[3].next_normal(),
                ..Channels::default()
            }
        })
        .collect()
}

fn monitor(p: &IsolatorParams) -> RedundantMonitor {
    let front = RedundantFrontEnd::new(DT, p, 20, None, YEAR).unwrap();
    let monitor = Monitor::new(
        p,
        &DetectorGains::default(),
        DT,
        20,
        &SequentialSettings::default(),
    )
    .unwrap();
    RedundantMonitor::new(front, monitor)
}

/// Runs a record; returns the steps and the monitor at the end.
fn run(ch: &[Channels], p: &IsolatorParams) -> (Vec<MonitorStep>, RedundantMonitor) {
    let mut mon = monitor(p);
    let steps = ch.iter().filter_map(|c| mon.update(c).unwrap()).collect();
    (steps, mon)
}

fn sensor_alarms(mon: &RedundantMonitor) -> Vec<(SensorChannel, f64)> {
    mon.front
        .closed_alarms()
        .chain(mon.front.open_alarm())
        .map(|a| (a.channel, a.event.raised))
        .collect()
}

fn isolator_events(mon: &RedundantMonitor) -> Vec<(Verdict, f64)> {
    mon.monitor
        .closed_events()
        .iter()
        .chain(mon.monitor.open_event())
        .map(|e| (e.kind, e.raised))
        .collect()
}

fn quake(seed: u64) -> (IsolatorParams, Simulation) {
    let p = IsolatorParams::default();
    let gm = synthetic_quake(seed, 16.0, 0.01, 3.0);
    (p, simulate(&gm, &p, None, DT, None).unwrap())
}

#[test]
fn a_gain_change_is_named_its_channel_and_never_an_isolator_fault() {
    for seed in 1..=2 {
        let (p, sim) = quake(seed);
        for (change, named) in [
            (Change::LoadCell(0.02), SensorChannel::Phi),
            (Change::LoadCell(-0.02), SensorChannel::Phi),
            (Change::BaseAccelerometer(0.02), SensorChannel::ABase),
            (Change::BaseAccelerometer(-0.02), SensorChannel::ABase),
        ] {
            let (steps, mon) = run(&channels(&sim, &p, change, 10 + seed), &p);
            let alarms = sensor_alarms(&mon);
            assert!(!alarms.is_empty(), "seed {seed}: no sensor alarm");
            assert!(
                alarms.iter().all(|&(c, t)| c == named && t >= CHANGE),
                "seed {seed}: {alarms:?}, expected {named:?} after {CHANGE} s"
            );
            assert!(
                isolator_events(&mon).is_empty(),
                "seed {seed} {named:?}: isolator events {:?}",
                isolator_events(&mon)
            );
            // The merged verdict says SENSOR from the alarm on.
            let raised = alarms[0].1;
            assert!(steps
                .iter()
                .filter(|s| s.output.time > raised + 0.01)
                .take(1000)
                .all(|s| s.decision.verdict == Verdict::Sensor));
        }
    }
}

#[test]
fn healthy_runs_stay_quiet_and_isolator_faults_are_named_isolator() {
    for seed in 3..=4 {
        let (p, sim) = quake(seed);
        let (_, mon) = run(&channels(&sim, &p, Change::None, 20 + seed), &p);
        assert!(sensor_alarms(&mon).is_empty(), "seed {seed}: sensor alarm");
        assert!(
            isolator_events(&mon).is_empty(),
            "seed {seed}: isolator alarm"
        );
        let gm = synthetic_quake(seed, 16.0, 0.01, 3.0);
        for (kind, size, verdict) in [
            (FaultKind::Stiffness, -0.1, Verdict::Stiffness),
            (FaultKind::Damping, 0.1, Verdict::Damping),
        ] {
            let fault = Fault::step(kind, size, CHANGE, 16.0).unwrap();
            let faulty = simulate(&gm, &p, Some(&fault), DT, None).unwrap();
            let (_, mon) = run(&channels(&faulty, &p, Change::None, 30 + seed), &p);
            assert!(
                sensor_alarms(&mon).is_empty(),
                "seed {seed} {kind:?}: a sensor named {:?}",
                sensor_alarms(&mon)
            );
            let events = isolator_events(&mon);
            assert!(
                events.iter().any(|&(k, t)| k == verdict && t >= CHANGE),
                "seed {seed} {kind:?}: {events:?}"
            );
        }
    }
}

#[test]
fn a_checkpoint_mid_alarm_continues_bit_identically() {
    let (p, sim) = quake(5);
    let ch = channels(&sim, &p, Change::LoadCell(0.02), 50);
    let (whole, end) = run(&ch, &p);
    let raised = sensor_alarms(&end)[0].1;
    let cut = ((raised + 1.0) / DT) as usize;
    let mut first = monitor(&p);
    let mut steps: Vec<MonitorStep> = ch[..cut]
        .iter()
        .filter_map(|c| first.update(c).unwrap())
        .collect();
    assert!(
        first.front.open_alarm().is_some(),
        "the alarm is open at the cut"
    );
    let bytes = first.to_bytes();
    let mut restored = RedundantMonitor::from_bytes(&bytes).unwrap();
    steps.extend(ch[cut..].iter().filter_map(|c| restored.update(c).unwrap()));
    // Bit for bit (NaN sizes while undetermined compare by their bits).
    let key = |s: &MonitorStep| {
        (
            s.output.index,
            s.output.residual.to_bits(),
            s.decision.stiffness.to_bits(),
            s.decision.damping.to_bits(),
            s.decision.verdict,
        )
    };
    assert_eq!(steps.len(), whole.len());
    assert!(steps.iter().zip(&whole).all(|(a, b)| key(a) == key(b)));
    assert_eq!(sensor_alarms(&restored), sensor_alarms(&end));
    // A corrupted sensor state is refused by name, not loaded.
    let mut other = bytes.clone();
    let last = other.len() - 9;
    other[last] ^= 1;
    let err = RedundantMonitor::from_bytes(&other)
        .unwrap_err()
        .to_string();
    assert!(err.contains("checkpoint"), "{err}");
    // Another kind's loader refuses it by kind.
    assert!(Monitor::from_bytes(&bytes).is_err());
}

#[test]
fn offline_inputs_equal_the_streaming_front_end() {
    use mrfault_core::sensors::offline::ChannelColumns;
    use mrfault_core::sensors::redundant::redundant_inputs;
    let (p, sim) = quake(6);
    let ch = channels(&sim, &p, Change::BaseAccelerometer(0.02), 60);
    let col = |f: fn(&Channels) -> f64| ch.iter().map(f).collect::<Vec<f64>>();
    let (x, phi, ab, ag) = (
        col(|c| c.x),
        col(|c| c.phi),
        col(|c| c.a_base),
        col(|c| c.a_ground),
    );
    let columns = ChannelColumns {
        x: Some(&x),
        phi: Some(&phi),
        a_base: Some(&ab),
        a_ground: Some(&ag),
        ..ChannelColumns::default()
    };
    let mut front = RedundantFrontEnd::new(DT, &p, 20, None, YEAR).unwrap();
    let offline = redundant_inputs(&mut front, &columns, ch.len()).unwrap();
    let (_, end) = run(&ch, &p);
    let streamed: Vec<(SensorChannel, f64)> = offline
        .alarms
        .iter()
        .map(|a| (a.channel, a.event.raised))
        .collect();
    assert_eq!(streamed, sensor_alarms(&end));
    use mrfault_core::sensors::front_end::FrontEnd;
    let mut again = RedundantFrontEnd::new(DT, &p, 20, None, YEAR).unwrap();
    let mut k = 0;
    for c in &ch {
        if let Some(s) = again.push(c) {
            assert_eq!(s.phi.to_bits(), offline.observer[2][k].to_bits());
            assert_eq!(again.sensor_open(), offline.sensor_open[k]);
            k += 1;
        }
    }
    assert_eq!(k, ch.len() - again.lookahead());
}

#[test]
fn a_decision_holds_where_the_paths_were_in_dispute_when_it_was_made() {
    use mrfault_core::sensors::redundant::held_decisions;
    // The decision on sample j is made when sample j + lag has come in; the last lag
    // samples take the record's last state.
    let disputed = [false, false, true, true, false, false, true];
    assert_eq!(
        held_decisions(&disputed, 2),
        [true, true, false, false, true, true, true]
    );
    assert_eq!(held_decisions(&disputed, 0), disputed);
    assert!(held_decisions(&[], 3).is_empty());
}
