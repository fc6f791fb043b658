//! Fingerprints of every output column of `simulate`, `detect` and `simulate_detect` on
//! fixed scenarios, pinned from mrfault 0.1.0 at commit 2eca1de (before the scalar path
//! wrote into caller-owned columns): a rewrite of the step loops that changes one bit of
//! one sample of one column changes its fingerprint. Rust does not reassociate or fuse
//! floating-point operations, so the bits are the same on every conforming platform.

mod common;

use common::synthetic_quake;
use mrfault_core::{
    detect_with, simulate, simulate_detect_with, uniform_step, BoucWenHealthyModel,
    CubicSplineDifferentiator, Detection, Detector, DetectorGains, Fault, FaultKind, GroundMotion,
    IsolatorParams, LyapunovObserver, Monitor, Result, SequentialSettings, SequentialTest,
    Simulation, DEFAULT_LAG,
};

/// The pinned stages, named rather than taken as the defaults (a new default stage must
/// not move these prints): the paper's detector and the sequential test with its default
/// settings, as `detect` and `simulate_detect` ran them when the prints were taken.
type PinnedMonitor =
    Monitor<LyapunovObserver, BoucWenHealthyModel, CubicSplineDifferentiator, SequentialTest>;

fn pinned_monitor(p: &IsolatorParams, g: &DetectorGains, dt: f64) -> Result<PinnedMonitor> {
    PinnedMonitor::with_stages(
        Detector::new(p, g, dt, DEFAULT_LAG)?,
        &SequentialSettings::default(),
    )
}

/// FNV-1a over 64-bit words: order-sensitive, and enough to tell two runs apart.
#[derive(Clone, Copy)]
struct Fingerprint(u64);

impl Fingerprint {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    fn new() -> Self {
        Self(Self::OFFSET)
    }

    fn word(&mut self, w: u64) {
        for byte in w.to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }

    fn floats(mut self, column: &[f64]) -> Self {
        self.word(column.len() as u64);
        column.iter().for_each(|v| self.word(v.to_bits()));
        self
    }
}

fn simulation_prints(sim: &Simulation) -> Vec<(&'static str, u64)> {
    let f = |c: &[f64]| Fingerprint::new().floats(c).0;
    vec![
        ("t", f(&sim.t)),
        ("x", f(&sim.x)),
        ("v", f(&sim.v)),
        ("w", f(&sim.w)),
        ("phi", f(&sim.phi)),
        ("f", f(&sim.f)),
        ("delta_a", f(&sim.delta_a)),
    ]
}

fn detection_prints(d: &Detection) -> Vec<(&'static str, u64)> {
    let f = |c: &[f64]| Fingerprint::new().floats(c).0;
    let flags = |c: &[bool]| {
        let mut p = Fingerprint::new();
        c.iter().for_each(|&b| p.word(u64::from(b)));
        p.0
    };
    let mut verdict = Fingerprint::new();
    d.verdict.iter().for_each(|v| verdict.word(v.code() as u64));
    let mut events = Fingerprint::new();
    events.word(d.dropped);
    for e in &d.events {
        events.word(e.kind.code() as u64);
        for v in [
            e.start,
            e.end.unwrap_or(f64::NAN),
            e.delta_a,
            e.ci.0,
            e.ci.1,
        ] {
            events.word(v.to_bits());
        }
    }
    vec![
        ("t", f(&d.t)),
        ("f_hat", f(&d.f_hat)),
        ("y_hat", f(&d.y_hat)),
        ("y_hat_dot", f(&d.y_hat_dot)),
        ("x_h", f(&d.x_h)),
        ("y_h", f(&d.y_h)),
        ("w_h", f(&d.w_h)),
        ("w_hat", f(&d.w_hat)),
        ("w_hat_dot", f(&d.w_hat_dot)),
        ("w_h_dot", f(&d.w_h_dot)),
        ("residual", f(&d.residual)),
        ("smoothed_residual", f(&d.smoothed_residual)),
        ("valid", flags(&d.valid)),
        ("stiffness", f(&d.stiffness)),
        ("damping", f(&d.damping)),
        ("verdict", verdict.0),
        ("alarm", flags(&d.alarm)),
        ("events", events.0),
    ]
}

/// One scenario's fingerprints: simulate, detect on it (with `dropouts` samples of `v`
/// made NaN, to take the streaming window's repair), and the fused call.
fn scenario_prints(fault: Option<&Fault>, dt: f64, dropouts: &[usize]) -> Vec<u64> {
    let gm: GroundMotion = synthetic_quake(11, 12.0, 0.01, 3.0);
    let (p, g) = (IsolatorParams::default(), DetectorGains::default());
    let sim = simulate(&gm, &p, fault, dt, None).unwrap();
    let mut v = sim.v.clone();
    for &k in dropouts {
        v[k] = f64::NAN;
    }
    let monitor = pinned_monitor(&p, &g, uniform_step(&sim.t).unwrap()).unwrap();
    let det = detect_with(&monitor, &sim.t, &sim.x, &v, &sim.phi, None).unwrap();
    let (fused_sim, fused_det) = simulate_detect_with(&gm, &p, fault, dt, None, |step| {
        pinned_monitor(&p, &g, step)
    })
    .unwrap();
    let mut all: Vec<u64> = Vec::new();
    for (_, print) in simulation_prints(&sim)
        .into_iter()
        .chain(detection_prints(&det))
        .chain(simulation_prints(&fused_sim))
        .chain(detection_prints(&fused_det))
    {
        all.push(print);
    }
    all
}

/// The scenarios: a stiffness step at 1 kHz (the benches' case), a damping fault through a
/// piecewise-linear profile, a healthy plant at 50 Hz (sub-steps in both the plant and the
/// detector), and the stiffness step with dropouts.
fn scenarios() -> Vec<(&'static str, Vec<u64>)> {
    let stiffness = Fault::step(FaultKind::Stiffness, -0.2, 4.0, 8.0).unwrap();
    let damping =
        Fault::piecewise_linear(FaultKind::Damping, vec![3.0, 5.0, 9.0], vec![0.0, 0.2, 0.1])
            .unwrap();
    vec![
        (
            "stiffness step, 1 ms",
            scenario_prints(Some(&stiffness), 1e-3, &[]),
        ),
        (
            "damping ramp, 1 ms",
            scenario_prints(Some(&damping), 1e-3, &[]),
        ),
        ("healthy, 20 ms", scenario_prints(None, 0.02, &[])),
        (
            "stiffness step, dropouts",
            scenario_prints(Some(&stiffness), 1e-3, &[500, 501, 5000, 9000]),
        ),
    ]
}

/// One fingerprint per scenario, over its 50 column fingerprints.
fn combined(prints: &[u64]) -> u64 {
    let mut p = Fingerprint::new();
    prints.iter().for_each(|&w| p.word(w));
    p.0
}

/// Printed by `cargo test --test bit_identity -- --nocapture` on the pinned version.
const PINNED: [(&str, u64); 4] = [
    ("stiffness step, 1 ms", 0xa84f81a02c4bf8f9),
    ("damping ramp, 1 ms", 0x72922873ab2218a5),
    ("healthy, 20 ms", 0x2f33252700400551),
    ("stiffness step, dropouts", 0xe6aac00f922a4a3b),
];

#[test]
fn every_column_is_bit_identical_to_the_pinned_version() {
    let got = scenarios();
    for (name, prints) in &got {
        eprintln!("(\"{name}\", {:#018x}),", combined(prints));
    }
    for ((name, prints), (pinned_name, pinned)) in got.iter().zip(PINNED) {
        let print = combined(prints);
        assert_eq!(*name, pinned_name);
        assert_eq!(
            print, pinned,
            "{name}: outputs changed (column prints {prints:x?})"
        );
    }
}
