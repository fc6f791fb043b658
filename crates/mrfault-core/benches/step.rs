//! Cost of one detector step and one plant step against the 1 kHz real-time budget (1 ms).
//!
//! `cargo bench -p mrfault-core --bench step`: criterion's statistics, then a summary of
//! medians over repeated runs, each beside the budget.

mod common;

use common::median_ns;

use std::hint::black_box;

use criterion::{criterion_group, Criterion, Throughput};
use mrfault_core::{
    detect, detect_into, simulate, simulate_detect, simulate_detect_into, simulate_into,
    BlockColumns, Detection, Detector, DetectorGains, Fault, FaultKind, GroundMotion,
    IsolatorParams, Monitor, Sample, SequentialSettings, Simulation,
};

const BUDGET_NS: f64 = 1e6; // one sample at 1 kHz

/// Samples per block of the block rows: one second of a 1 kHz DAQ loop, as
/// `benches/monitor_block.py` feeds `update_many`.
const BLOCK: usize = 1000;

/// `Detector::step_many` over the record in blocks of [`BLOCK`] (what `Detector.update_many`
/// runs), never inlined so that callgrind names it.
#[inline(never)]
fn detector_blocks(det: &mut Detector, sim: &Simulation, out: &mut [f64]) {
    det.reset();
    for start in (0..sim.t.len()).step_by(BLOCK) {
        let end = (start + BLOCK).min(sim.t.len());
        let r = &mut out[start..end];
        det.step_many(
            &sim.x[start..end],
            &sim.v[start..end],
            &sim.phi[start..end],
            r,
            None,
        )
        .unwrap();
    }
    black_box(out);
}

/// `Monitor::update_block_with` over the record in blocks of [`BLOCK`], each into a fresh
/// block result as `Monitor.update_many` makes it, every column.
#[inline(never)]
fn monitor_blocks_all(monitor: &mut Monitor, sim: &Simulation) {
    monitor_blocks(monitor, sim, BlockColumns::All);
}

/// The same with the decision columns only (`signals=False`).
#[inline(never)]
fn monitor_blocks_light(monitor: &mut Monitor, sim: &Simulation) {
    monitor_blocks(monitor, sim, BlockColumns::Decisions);
}

#[inline(always)]
fn monitor_blocks(monitor: &mut Monitor, sim: &Simulation, columns: BlockColumns) {
    monitor.reset();
    for start in (0..sim.t.len()).step_by(BLOCK) {
        let end = (start + BLOCK).min(sim.t.len());
        let mut out = Detection::for_block(end - start, columns);
        let (x, v, phi) = (&sim.x[start..end], &sim.v[start..end], &sim.phi[start..end]);
        monitor
            .update_block_with(x, v, phi, None, &mut out, columns)
            .unwrap();
        black_box(&out);
    }
}

fn scenario() -> (GroundMotion, Fault, Simulation) {
    let gm = common::chirp(3001); // 30 s
    let fault = Fault::step(FaultKind::Stiffness, -0.2, 10.0, 20.0).unwrap();
    let sim = simulate(&gm, &IsolatorParams::default(), Some(&fault), 1e-3, None).unwrap();
    (gm, fault, sim)
}

fn benches(c: &mut Criterion) {
    let (gm, fault, sim) = scenario();
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let n = sim.t.len();

    let mut group = c.benchmark_group("per_step");
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function("detector_step", |b| {
        let mut det = Detector::new(&p, &g, 1e-3, 20).unwrap();
        b.iter(|| {
            det.reset();
            let mut sum = 0.0;
            for k in 0..n {
                if let Some(r) = det.step(sim.x[k], sim.v[k], sim.phi[k]).unwrap() {
                    sum += r;
                }
            }
            black_box(sum)
        })
    });
    group.bench_function("simulate_step", |b| {
        b.iter(|| black_box(simulate(&gm, &p, Some(&fault), 1e-3, None).unwrap()))
    });
    group.bench_function("detect_sample", |b| {
        b.iter(|| black_box(detect(&sim.t, &sim.x, &sim.v, &sim.phi, &p, &g).unwrap()))
    });
    group.bench_function("simulate_detect_step", |b| {
        b.iter(|| black_box(simulate_detect(&gm, &p, Some(&fault), 1e-3, None, &g).unwrap()))
    });
    group.finish();
}

fn budget_summary() {
    let (gm, fault, sim) = scenario();
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let n = sim.t.len();
    let mut det = Detector::new(&p, &g, 1e-3, 20).unwrap();
    let mut monitor = Monitor::new(&p, &g, 1e-3, 20, &SequentialSettings::default()).unwrap();
    // Outputs reused from run to run, as `out=` does in Python: after the first run every
    // store lands in memory that is already mapped.
    let (mut sim_out, mut det_out) = (Simulation::default(), Detection::default());
    let (mut fused_sim, mut fused_det) = (Simulation::default(), Detection::default());
    let mut residuals = vec![0.0; n];
    let runs = 31;
    let rows = [
        (
            "Detector::step",
            median_ns(runs, n, || {
                det.reset();
                for k in 0..n {
                    black_box(det.step(sim.x[k], sim.v[k], sim.phi[k]).unwrap());
                }
            }),
        ),
        (
            "Monitor::update",
            median_ns(runs, n, || {
                monitor.reset();
                for k in 0..n {
                    let sample = Sample::passive(sim.x[k], sim.v[k], sim.phi[k]);
                    black_box(monitor.update(sample).unwrap());
                }
            }),
        ),
        (
            "Detector::step_many",
            median_ns(runs, n, || detector_blocks(&mut det, &sim, &mut residuals)),
        ),
        (
            "Monitor block, all",
            median_ns(runs, n, || monitor_blocks_all(&mut monitor, &sim)),
        ),
        (
            "Monitor block, light",
            median_ns(runs, n, || monitor_blocks_light(&mut monitor, &sim)),
        ),
        (
            "simulate, per step",
            median_ns(runs, n, || {
                black_box(simulate(&gm, &p, Some(&fault), 1e-3, None).unwrap());
            }),
        ),
        (
            "detect, per sample",
            median_ns(runs, n, || {
                black_box(detect(&sim.t, &sim.x, &sim.v, &sim.phi, &p, &g).unwrap());
            }),
        ),
        (
            "simulate_detect, /step",
            median_ns(runs, n, || {
                black_box(simulate_detect(&gm, &p, Some(&fault), 1e-3, None, &g).unwrap());
            }),
        ),
        (
            "simulate_into, reused",
            median_ns(runs, n, || {
                simulate_into(&gm, &p, Some(&fault), 1e-3, None, &mut sim_out).unwrap();
                black_box(&sim_out);
            }),
        ),
        (
            "detect_into, reused",
            median_ns(runs, n, || {
                detect_into(&sim.t, &sim.x, &sim.v, &sim.phi, &p, &g, &mut det_out).unwrap();
                black_box(&det_out);
            }),
        ),
        (
            "simulate_detect_into",
            median_ns(runs, n, || {
                simulate_detect_into(
                    &gm,
                    &p,
                    Some(&fault),
                    1e-3,
                    None,
                    &g,
                    &mut fused_sim,
                    &mut fused_det,
                )
                .unwrap();
                black_box((&fused_sim, &fused_det));
            }),
        ),
    ];
    println!("\nReal-time budget at 1 kHz: {BUDGET_NS:.0} ns per sample (medians of {runs} runs of {n} steps)");
    println!(
        "{:<22} {:>10} {:>14} {:>16}",
        "", "ns/step", "% of budget", "x real time"
    );
    for (name, ns) in rows {
        println!(
            "{name:<22} {ns:>10.1} {:>13.4}% {:>15.0}x",
            100.0 * ns / BUDGET_NS,
            BUDGET_NS / ns
        );
    }
    // Measured in this run, so the ratio survives a loaded machine better than the times.
    let (sim_ns, det_ns, fused_ns) = (rows[5].1, rows[6].1, rows[7].1);
    println!(
        "simulate + detect / simulate_detect: {:.2} ({:.1} ns against {fused_ns:.1} ns per step)",
        (sim_ns + det_ns) / fused_ns,
        sim_ns + det_ns
    );
    let ratio = |fresh: f64, reused: f64| fresh / reused;
    println!(
        "fresh / reused outputs: simulate {:.2}, detect {:.2}, simulate_detect {:.2}",
        ratio(rows[5].1, rows[8].1),
        ratio(rows[6].1, rows[9].1),
        ratio(rows[7].1, rows[10].1)
    );
    // Issue 19's block target: the monitor's block path at most 1.5x the detector's.
    println!(
        "Monitor block / Detector::step_many: all columns {:.2}, decisions only {:.2}",
        rows[3].1 / rows[2].1,
        rows[4].1 / rows[2].1
    );
}

criterion_group!(step_benches, benches);

fn main() {
    // MRFAULT_BUDGET_ONLY=1 prints the budget table alone, for before/after runs
    // alternated with another build (criterion's groups take minutes).
    if std::env::var_os("MRFAULT_BUDGET_ONLY").is_none() {
        step_benches();
        Criterion::default().configure_from_args().final_summary();
    }
    budget_summary();
}
