//! The detector's step under semi-active control against the passive one, measured side by
//! side in one run: `cargo bench -p mrfault-core --bench controlled_step` prints the
//! medians and their ratio (issue #12's target: at most 1.3).
//!
//! Passive: `Monitor::update` on the paper's isolator. Controlled: the MR damper's front end
//! and voltage test (`VoltageTest::update`: the driver's lag, the equivalent passive force,
//! the voltage regression) and then the same `Monitor::update`, on a run under the
//! Lyapunov law. Streaming: `ControlledMonitor::update`, the same two and the merge (the
//! voltage ring and the merged alarm events) on the same run.

mod common;

use common::median_ns;

use std::hint::black_box;

use mrfault_core::{
    simulate, simulate_controlled, ControlLaw, ControlledMonitor, ControlledSimulation,
    DetectorGains, IsolatorParams, Monitor, MrDamper, Sample, SequentialSettings, VoltageTest,
    VoltageTestSettings,
};

// One function per pass, never inlined, so that callgrind's inclusive counts name each:
// `valgrind --tool=callgrind target/release/deps/controlled_step-*`, each count divided by
// 31 runs of 30 001 steps.

/// The passive `Monitor::update` over the passive run.
#[inline(never)]
fn passive_pass(monitor: &mut Monitor, sim: &mrfault_core::Simulation) {
    monitor.reset();
    for k in 0..sim.t.len() {
        let sample = Sample::passive(sim.x[k], sim.v[k], sim.phi[k]);
        black_box(monitor.update(sample).unwrap());
    }
}

/// `VoltageTest::update` then `Monitor::update`, composed by hand, over the controlled run.
#[inline(never)]
fn composed_pass(monitor: &mut Monitor, test: &mut VoltageTest, run: &ControlledSimulation) {
    monitor.reset();
    test.reset();
    let s = &run.sim;
    for k in 0..s.t.len() {
        let d = test.update(s.x[k], s.v[k], s.phi[k], run.voltage[k]);
        black_box(monitor.update(d.passive).unwrap());
    }
}

/// `ControlledMonitor::update` (the same two and the merge) over the controlled run.
#[inline(never)]
fn streaming_pass(monitor: &mut ControlledMonitor, run: &ControlledSimulation) {
    monitor.reset();
    let s = &run.sim;
    for k in 0..s.t.len() {
        black_box(
            monitor
                .update(s.x[k], s.v[k], s.phi[k], run.voltage[k])
                .unwrap(),
        );
    }
}

fn main() {
    let gm = common::chirp(3001); // 30 s
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let damper = MrDamper::scaled_to(&p);
    let passive = simulate(&gm, &p, None, 1e-3, None).unwrap();
    let run =
        simulate_controlled(&gm, &p, &damper, &ControlLaw::Lyapunov, None, 1e-3, None).unwrap();
    let n = passive.t.len();
    let settings = SequentialSettings::default();
    let mut monitor = Monitor::new(&p, &g, 1e-3, 20, &settings).unwrap();
    let mut controlled = Monitor::new(&p, &g, 1e-3, 20, &settings).unwrap();
    let mut test = VoltageTest::new(&p, &damper, 1e-3, &VoltageTestSettings::default());
    let mut streaming = ControlledMonitor::new(
        &p,
        &g,
        1e-3,
        20,
        &settings,
        &damper,
        &VoltageTestSettings::default(),
    )
    .unwrap();
    let runs = 31;
    // Alternate the two within each repetition so that both see the same machine load.
    let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..runs {
        a.push(median_ns(1, n, || passive_pass(&mut monitor, &passive)));
        b.push(median_ns(1, n, || {
            composed_pass(&mut controlled, &mut test, &run)
        }));
        c.push(median_ns(1, n, || streaming_pass(&mut streaming, &run)));
    }
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    c.sort_by(f64::total_cmp);
    let (passive_ns, controlled_ns, streaming_ns) = (a[runs / 2], b[runs / 2], c[runs / 2]);
    println!("Detector step under control, medians of {runs} alternated runs of {n} samples:");
    println!("  passive    Monitor::update                      {passive_ns:8.1} ns/step");
    println!("  controlled VoltageTest::update + Monitor::update {controlled_ns:8.1} ns/step");
    println!("  streaming  ControlledMonitor::update             {streaming_ns:8.1} ns/step");
    println!(
        "  ratio controlled / passive: {:.3}",
        controlled_ns / passive_ns
    );
    println!(
        "  ratio streaming / passive: {:.3}, streaming / controlled: {:.3}",
        streaming_ns / passive_ns,
        streaming_ns / controlled_ns
    );
}
