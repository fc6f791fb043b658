//! The sensor front ends' cost per sample against `Monitor::update`, side by side in one
//! run: `cargo bench -p mrfault-core --bench front_end` prints the medians and ratios
//! (issue 20's target: a front end at most 25 % of `Monitor::update`).
//!
//! For instruction counts: `valgrind --tool=callgrind target/release/deps/front_end-*`,
//! then `callgrind_annotate --inclusive=yes`: each `*_pass` function's count divided by
//! its samples (`RUNS` runs of the record's 12 001).

mod common;

use common::{chirp, median_ns};

use std::hint::black_box;

use mrfault_core::model::superstructure::Superstructure;
use mrfault_core::offline::simulate_building::{simulate_building, BuildingSimulation};
use mrfault_core::sensors::front_end::{Channels, FrontEnd, SensorSet};
use mrfault_core::sensors::redundant::RedundantFrontEnd;
use mrfault_core::sensors::sets::SensorFrontEnd;
use mrfault_core::{DetectorGains, IsolatorParams, Monitor, Sample, SequentialSettings};

const RUNS: usize = 11;

fn channels(run: &BuildingSimulation, k: usize, floors: usize) -> Channels {
    let mut ch = Channels {
        x: run.sim.x[k],
        v: run.sim.v[k],
        phi: run.sim.phi[k],
        a_base: run.a_base[k],
        a_ground: run.a_ground[k],
        ..Channels::default()
    };
    ch.a_floors[..floors].copy_from_slice(&run.a_floors[k * 5..k * 5 + floors]);
    ch
}

/// `Monitor::update` over the record.
#[inline(never)]
fn monitor_pass(monitor: &mut Monitor, run: &BuildingSimulation) {
    monitor.reset();
    let s = &run.sim;
    for k in 0..s.t.len() {
        black_box(
            monitor
                .update(Sample::passive(s.x[k], s.v[k], s.phi[k]))
                .unwrap(),
        );
    }
}

/// One front end's `push` over the record (channels built outside the count as in a DAQ
/// loop, here inside: the copy is part of what a caller pays).
#[inline(always)]
fn front_pass(front: &mut SensorFrontEnd, run: &BuildingSimulation, floors: usize, tag: u8) {
    // A distinct constant per caller, so that the linker folds no two passes into one.
    black_box(tag);
    front.reset();
    for k in 0..run.sim.t.len() {
        black_box(front.push(&channels(run, k, floors)));
    }
}

#[inline(never)]
fn lab_pass(f: &mut SensorFrontEnd, r: &BuildingSimulation) {
    front_pass(f, r, 0, 0)
}
#[inline(never)]
fn building_pass(f: &mut SensorFrontEnd, r: &BuildingSimulation) {
    front_pass(f, r, 0, 1)
}
#[inline(never)]
fn building5_pass(f: &mut SensorFrontEnd, r: &BuildingSimulation) {
    front_pass(f, r, 5, 2)
}
#[inline(never)]
fn accelerometers_pass(f: &mut SensorFrontEnd, r: &BuildingSimulation) {
    front_pass(f, r, 0, 3)
}

/// The redundant set's front end (two slopes of `x` and the sensor test) over the record.
#[inline(never)]
fn redundant_pass(f: &mut RedundantFrontEnd, r: &BuildingSimulation) {
    f.reset();
    for k in 0..r.sim.t.len() {
        black_box(f.push(&channels(r, k, 0)));
    }
}

fn main() {
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let gm = chirp(1201);
    let storeys = Superstructure::uniform(p.m, 5, 0.5, 0.05).unwrap();
    let run = simulate_building(&gm, &p, &storeys, None, 1e-3, None).unwrap();
    let mut masses = vec![p.m - storeys.total_mass()];
    masses.extend_from_slice(storeys.masses());
    let mut monitor = Monitor::new(&p, &g, 1e-3, 20, &SequentialSettings::default()).unwrap();
    let new = |set, floors, m: Option<&[f64]>| {
        SensorFrontEnd::new(set, 1e-3, &p, 20, floors, m, None).unwrap()
    };
    let mut lab = new(SensorSet::Lab, 0, None);
    let mut building = new(SensorSet::Building, 0, None);
    let mut building5 = new(SensorSet::Building, 5, Some(&masses));
    let mut accelerometers = new(SensorSet::Accelerometers, 0, None);
    let mut redundant = RedundantFrontEnd::new(1e-3, &p, 20, None, 3.15e7).unwrap();
    let n = run.sim.t.len();
    let per = |ns: f64| ns;
    let base = per(median_ns(RUNS, n, || monitor_pass(&mut monitor, &run)));
    println!("Monitor::update            {base:8.1} ns/sample");
    for (name, ns) in [
        (
            "lab (x, phi)",
            per(median_ns(RUNS, n, || lab_pass(&mut lab, &run))),
        ),
        (
            "building (x, a_b, a_g)",
            per(median_ns(RUNS, n, || building_pass(&mut building, &run))),
        ),
        (
            "building, 5 floors",
            per(median_ns(RUNS, n, || building5_pass(&mut building5, &run))),
        ),
        (
            "accelerometers",
            per(median_ns(RUNS, n, || {
                accelerometers_pass(&mut accelerometers, &run)
            })),
        ),
        (
            "redundant (x, phi, a_b, a_g)",
            per(median_ns(RUNS, n, || redundant_pass(&mut redundant, &run))),
        ),
    ] {
        println!(
            "{name:26} {ns:8.1} ns/sample  {:5.1} % of Monitor::update",
            100.0 * ns / base
        );
    }
}
