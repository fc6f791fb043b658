//! The fused sweep kernel against today's scalar path, side by side in one run.
//!
//! `cargo bench -p mrfault-core --bench sweep [-- MODE]`: 64 scenarios of a 53.71 s
//! earthquake-like record (El Centro's length and step; healthy, stiffness and damping
//! faults of four sizes, noise 0.1 mm / 1 mm/s / 1 kN, one seed each) at 1 kHz, through
//!
//! - `scalar`: `simulate` -> `SensorNoise::measure` -> `detect_with` -> the same metrics
//!   (the path `mf.evaluate` took before the kernel), one scenario at a time;
//! - `sweep-LEVEL-THREADS`: the kernel at a dispatch level on 1 or 2 threads;
//! - either with `-quiet` appended: exact sensors (no noise streams drawn);
//! - either with `-glr` appended (before `-quiet`): the GLR stage (`SweepStage::Glr`, its
//!   rows in lanes and its test per lane) instead of the sequential one.
//!
//! Without MODE it prints the median of 5 runs of each, in ns per scenario-step and as
//! a ratio against `scalar` measured in the same run, for both stages (the GLR's modes
//! with `-glr`, and the GLR over the sequential stage per mode). With MODE it runs that one once (for
//! `valgrind --tool=callgrind`, whose instruction counts do not depend on the load of this
//! shared machine).

mod common;

use std::time::Instant;

use std::hint::black_box;

use mrfault_core::{
    score_scalar, sweep_with, DetectorGains, Dispatch, Fault, FaultKind, GlrSettings,
    IsolatorParams, Scoring, SensorNoiseSettings, SequentialSettings, SweepScenario, SweepSetup,
    SweepStage,
};

const SCENARIOS: usize = 64;
const RUNS: usize = 5;

fn scenarios(noisy: bool) -> Vec<SweepScenario> {
    let (onset, duration) = (10.0, 10.0);
    (0..SCENARIOS)
        .map(|i| {
            let size = 0.02 * (1 + i % 4) as f64;
            let fault = match i % 9 {
                0 => None,
                k if k % 2 == 1 => Some((FaultKind::Stiffness, -size)),
                _ => Some((FaultKind::Damping, size)),
            };
            SweepScenario {
                plant: IsolatorParams::default(),
                fault: fault.map(|(k, d)| Fault::step(k, d, onset, onset + duration).unwrap()),
                noise: if noisy {
                    SensorNoiseSettings::white(1e-4, 1e-3, 1e3, i as u64)
                } else {
                    SensorNoiseSettings::default()
                },
                scoring: Scoring {
                    onset,
                    duration,
                    window: 3.0,
                    sustained: 0.5,
                    warmup: 0.5,
                    kind: fault.map(|f| f.0),
                    delta_a: fault.map_or(0.0, |f| f.1),
                },
            }
        })
        .collect()
}

fn modes() -> Vec<(String, Option<(Dispatch, usize)>)> {
    let mut out = vec![("scalar".to_owned(), None)];
    for level in Dispatch::available() {
        for threads in [1, 2] {
            out.push((
                format!("sweep-{}-{threads}", level.name()),
                Some((level, threads)),
            ));
        }
    }
    out
}

fn wanted_quiet() -> bool {
    std::env::args()
        .nth(1)
        .is_some_and(|a| a.ends_with("-quiet"))
}

/// The stage a mode's name asks for (`-glr` in it: the GLR).
fn stage_of(name: &str) -> SweepStage {
    if name.contains("-glr") {
        SweepStage::Glr(GlrSettings::default())
    } else {
        SweepStage::Sequential
    }
}

fn run(setup: &SweepSetup<'_>, cases: &[SweepScenario], mode: Option<(Dispatch, usize)>) {
    match mode {
        None => {
            for s in cases {
                black_box(score_scalar(setup, s).unwrap());
            }
        }
        Some((level, threads)) => {
            black_box(sweep_with(setup, cases, Some(threads), level).unwrap());
        }
    }
}

fn main() {
    // 53.71 s at 0.01 s: El Centro 1940's length and step (53 711 samples at 1 kHz).
    let gm = common::chirp(5372);
    let setup = SweepSetup {
        ground: &gm,
        model: IsolatorParams::default(),
        gains: DetectorGains::default(),
        lag: 20,
        settings: SequentialSettings::default(),
        stage: SweepStage::Sequential,
        dt: 1e-3,
    };
    // `MODE-quiet`: exact sensors, to separate the noise streams' share of a step.
    let quiet = wanted_quiet();
    let cases = scenarios(!quiet);
    let wanted: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let all = modes();
    if let Some(name) = wanted.first() {
        let setup = SweepSetup {
            stage: stage_of(name),
            ..setup.clone()
        };
        let name = &name
            .trim_end_matches("-quiet")
            .trim_end_matches("-glr")
            .to_owned();
        let (_, mode) = all.iter().find(|(n, _)| n == name).unwrap_or_else(|| {
            panic!(
                "unknown mode {name}; one of {:?}",
                all.iter().map(|m| &m.0).collect::<Vec<_>>()
            )
        });
        run(&setup, &cases, *mode);
        return;
    }
    let steps = (gm.duration() / 1e-3).round() as usize + 1;
    let elements = (SCENARIOS * steps) as f64;
    // Both stages' modes, the GLR's named with `-glr`.
    let glr_setup = SweepSetup {
        stage: stage_of("-glr"),
        ..setup.clone()
    };
    let all: Vec<(String, Option<(Dispatch, usize)>)> = all
        .iter()
        .cloned()
        .chain(all.iter().map(|(n, m)| (format!("{n}-glr"), *m)))
        .collect();
    let setup_of = |name: &str| {
        if name.ends_with("-glr") {
            &glr_setup
        } else {
            &setup
        }
    };
    // Interleaved runs: every mode sees the same share of the machine's load.
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); all.len()];
    run(&setup, &cases, all[1].1); // warm the per-thread buffers
    for _ in 0..RUNS {
        for (i, (name, mode)) in all.iter().enumerate() {
            let start = Instant::now();
            run(setup_of(name), &cases, *mode);
            times[i].push(start.elapsed().as_nanos() as f64 / elements);
        }
    }
    let medians: Vec<f64> = times
        .iter_mut()
        .map(|t| {
            t.sort_by(f64::total_cmp);
            t[t.len() / 2]
        })
        .collect();
    println!("{SCENARIOS} scenarios x {steps} steps, median of {RUNS} interleaved runs");
    println!(
        "{:<24} {:>14} {:>14} {:>16} {:>14}",
        "mode", "ns/scen-step", "x scalar", "x its 1 thread", "glr / seq"
    );
    for (i, (name, mode)) in all.iter().enumerate() {
        let one = match mode {
            Some((level, 2)) => all
                .iter()
                .position(|(n, m)| {
                    *m == Some((*level, 1)) && n.ends_with("-glr") == name.ends_with("-glr")
                })
                .map(|j| format!("{:.2}", medians[j] / medians[i]))
                .unwrap_or_default(),
            _ => String::new(),
        };
        // Against the same mode with the other stage (the scalar path's, for `scalar`).
        let over = name
            .strip_suffix("-glr")
            .and_then(|base| all.iter().position(|(n, _)| n == base))
            .map(|j| format!("{:.2}", medians[i] / medians[j]))
            .unwrap_or_default();
        let against = if name.ends_with("-glr") {
            all.len() / 2
        } else {
            0
        };
        println!(
            "{name:<24} {:>14.1} {:>14.2} {one:>16} {over:>14}",
            medians[i],
            medians[against] / medians[i]
        );
    }
}
