//! The streaming controlled monitor against the offline `detect_controlled` on the same
//! runs under the Lyapunov law: the voltage test bit for bit on every sample, the passive
//! part bit for bit against a separately composed `VoltageTest` + `Monitor` (the offline
//! spline differs from the fixed-lag one by O(rho^lag), tests/streaming_vs_offline.rs),
//! the first alarm's kind equal and its time within a few samples, every alarm sample
//! named as the fault; a checkpoint
//! split equal to the unsplit run; `update` equal to `update_block`.

mod common;

use common::synthetic_quake;
use mrfault_core::{
    detect_controlled, simulate_controlled, ControlLaw, ControlledMonitor, ControlledSimulation,
    Detection, DetectorGains, Fault, FaultKind, IsolatorParams, Monitor, MrDamper,
    SequentialSettings, Verdict, VoltageTest, VoltageTestSettings, VoltageTrace,
};

const DT: f64 = 1e-3;
const LAG: usize = 20;
/// The fault's onset [s] in the 16 s synthetic record.
const ONSET: f64 = 6.0;
/// Issue #12's naming delay for a voltage fault [s].
const NAMING_DELAY: f64 = 0.5;
/// Streaming first alarms within this many samples of the offline ones: the merge holds a
/// bearing alarm back only, it never moves a voltage alarm.
const FIRST_ALARM_SAMPLES: f64 = 3.0;

fn setup() -> (IsolatorParams, DetectorGains, MrDamper) {
    let p = IsolatorParams::default();
    (p, DetectorGains::default(), MrDamper::scaled_to(&p))
}

fn run(fault: Option<&Fault>) -> ControlledSimulation {
    let (p, _, damper) = setup();
    let gm = synthetic_quake(3, 16.0, 0.01, 3.0);
    simulate_controlled(&gm, &p, &damper, &ControlLaw::Lyapunov, fault, DT, None).unwrap()
}

fn streaming() -> ControlledMonitor {
    let (p, g, damper) = setup();
    ControlledMonitor::new(
        &p,
        &g,
        DT,
        LAG,
        &SequentialSettings::default(),
        &damper,
        &VoltageTestSettings::default(),
    )
    .unwrap()
}

fn offline(r: &ControlledSimulation) -> (Detection, VoltageTrace) {
    let (p, g, damper) = setup();
    let monitor = Monitor::new(&p, &g, DT, LAG, &SequentialSettings::default()).unwrap();
    let s = &r.sim;
    detect_controlled(
        &monitor,
        &p,
        &damper,
        &VoltageTestSettings::default(),
        &s.t,
        &s.x,
        &s.v,
        &s.phi,
        &r.voltage,
    )
    .unwrap()
}

/// Streams the whole run: the decided samples, the voltage trace and the merged events.
fn stream(r: &ControlledSimulation) -> (Detection, VoltageTrace) {
    let mut m = streaming();
    let mut out = Detection::with_capacity(r.sim.t.len());
    let mut trace = VoltageTrace::default();
    let s = &r.sim;
    m.update_block(&s.x, &s.v, &s.phi, &r.voltage, &mut out, &mut trace)
        .unwrap();
    (out, trace)
}

/// The passive Monitor fed by the VoltageTest by hand: residuals and raw verdicts.
fn composed(r: &ControlledSimulation) -> (Vec<f64>, Vec<Verdict>) {
    let (p, g, damper) = setup();
    let mut monitor = Monitor::new(&p, &g, DT, LAG, &SequentialSettings::default()).unwrap();
    let mut test = VoltageTest::new(&p, &damper, DT, &VoltageTestSettings::default());
    let s = &r.sim;
    let (mut residual, mut verdict) = (Vec::new(), Vec::new());
    for k in 0..s.t.len() {
        let d = test.update(s.x[k], s.v[k], s.phi[k], r.voltage[k]);
        if let Some(step) = monitor.update(d.passive).unwrap() {
            residual.push(step.output.residual);
            verdict.push(step.decision.verdict);
        }
    }
    (residual, verdict)
}

fn first_alarm(d: &Detection) -> Option<(f64, Verdict)> {
    let i = d.alarm.iter().position(|&a| a)?;
    Some((d.t[i], d.verdict[i]))
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() <= b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[test]
fn streaming_matches_offline_under_control() {
    let scenarios: [(&str, Option<Fault>, Option<Verdict>); 4] = [
        ("healthy", None, None),
        (
            "coil",
            Some(Fault::voltage(FaultKind::Coil, 0.0, ONSET, f64::INFINITY).unwrap()),
            Some(Verdict::Coil),
        ),
        (
            "stuck 0.5 V",
            Some(Fault::voltage(FaultKind::StuckVoltage, 0.5, ONSET, f64::INFINITY).unwrap()),
            Some(Verdict::StuckVoltage),
        ),
        (
            "stiffness -0.1",
            Some(Fault::step(FaultKind::Stiffness, -0.1, ONSET, 12.0).unwrap()),
            Some(Verdict::Stiffness),
        ),
    ];
    for (name, fault, kind) in scenarios {
        let r = run(fault.as_ref());
        let (off, off_trace) = offline(&r);
        let (on, on_trace) = stream(&r);
        let n = on.t.len();
        assert_eq!(n, r.sim.t.len() - LAG, "{name}");
        // The passive part is the composed one, the voltage test the offline one.
        let (residual, bearing) = composed(&r);
        assert!(same_bits(&on.residual, &residual), "{name}: residual");
        let held = (0..n)
            .filter(|&i| bearing[i].is_fault() && !on.verdict[i].is_fault())
            .count();
        assert!(same_bits(&on_trace.u, &off_trace.u), "{name}: u");
        assert!(
            same_bits(&on_trace.u_hat, &off_trace.u_hat),
            "{name}: u_hat"
        );
        assert!(
            same_bits(&on_trace.u_bar, &off_trace.u_bar),
            "{name}: u_bar"
        );
        assert_eq!(on_trace.verdict[..], off_trace.verdict[..n], "{name}");
        let differ = (0..n).filter(|&i| on.verdict[i] != off.verdict[i]).count();
        let (f_on, f_off) = (first_alarm(&on), first_alarm(&off));
        eprintln!(
            "{name}: first alarm streaming {f_on:?}, offline {f_off:?}; {differ} of {n} \
             verdicts differ, {held} bearing alarm samples held back; events streaming {:?}, offline {:?}",
            on.events
                .iter()
                .map(|e| (e.kind, e.start))
                .collect::<Vec<_>>(),
            off.events
                .iter()
                .map(|e| (e.kind, e.start))
                .collect::<Vec<_>>(),
        );
        match kind {
            None => {
                assert!(f_on.is_none() && on.events.is_empty(), "{name}: {f_on:?}");
            }
            Some(kind) => {
                let (t_on, k_on) = f_on.expect("an alarm");
                let (t_off, k_off) = f_off.expect("an offline alarm");
                assert_eq!((k_on, k_off), (kind, kind), "{name}");
                assert!((t_on - t_off).abs() <= FIRST_ALARM_SAMPLES * DT, "{name}");
                assert!((ONSET..=ONSET + NAMING_DELAY).contains(&t_on), "{name}");
                let named: Vec<Verdict> = (0..n)
                    .filter(|&i| on.alarm[i])
                    .map(|i| on.verdict[i])
                    .collect();
                assert!(named.iter().all(|&v| v == kind), "{name}: {named:?}");
            }
        }
    }
}

#[test]
fn a_checkpoint_split_continues_bit_identically_and_blocks_equal_samples() {
    let r = run(Some(
        &Fault::voltage(FaultKind::Coil, 0.0, ONSET, f64::INFINITY).unwrap(),
    ));
    let s = &r.sim;
    let whole: Vec<String> = {
        let mut m = streaming();
        (0..s.t.len())
            .map(|k| {
                format!(
                    "{:?}",
                    m.update(s.x[k], s.v[k], s.phi[k], r.voltage[k]).unwrap()
                )
            })
            .collect()
    };
    // Split inside the alarm (and, separately, before it), restore, compare every output.
    for split in [3_000, 6_250] {
        let mut m = streaming();
        let mut outputs = Vec::new();
        for k in 0..split {
            outputs.push(format!(
                "{:?}",
                m.update(s.x[k], s.v[k], s.phi[k], r.voltage[k]).unwrap()
            ));
        }
        let bytes = m.to_bytes();
        let mut restored = ControlledMonitor::from_bytes(&bytes).unwrap();
        // (Debug, not ==: the default settings hold NaN for "derive from the damper".)
        assert!(
            format!("{restored:?}") == format!("{m:?}"),
            "restored state"
        );
        assert!(Monitor::from_bytes(&bytes).is_err());
        for k in split..s.t.len() {
            outputs.push(format!(
                "{:?}",
                restored
                    .update(s.x[k], s.v[k], s.phi[k], r.voltage[k])
                    .unwrap()
            ));
        }
        assert!(outputs == whole, "split at {split}");
    }
    // update_block equals update, sample by sample.
    let (block, trace) = stream(&r);
    let mut m = streaming();
    let mut j = 0;
    for k in 0..s.t.len() {
        if let Some(c) = m.update(s.x[k], s.v[k], s.phi[k], r.voltage[k]).unwrap() {
            assert_eq!(c.step.decision.verdict, block.verdict[j]);
            assert_eq!(
                c.step.output.residual.to_bits(),
                block.residual[j].to_bits()
            );
            assert_eq!(c.voltage.u_hat.to_bits(), trace.u_hat[j].to_bits());
            j += 1;
        }
    }
    assert_eq!(j, block.t.len());
}

#[test]
fn a_non_finite_command_is_refused_and_takes_nothing_in() {
    let mut m = streaming();
    let before = m.clone();
    let err = m.update(0.0, 0.0, 0.0, f64::NAN).unwrap_err().to_string();
    assert!(err.contains("`u`"), "{err}");
    assert!(format!("{m:?}") == format!("{before:?}"), "state changed");
    // A dropped sample is bridged by the detector; the voltage test holds through it.
    let r = run(None);
    let s = &r.sim;
    for k in 0..4_000 {
        let x = if k == 2_000 { f64::NAN } else { s.x[k] };
        m.update(x, s.v[k], s.phi[k], r.voltage[k]).unwrap();
    }
    assert_eq!(m.monitor().detector().dropped_samples(), 1);
    assert!(m.open_event().is_none());
}
