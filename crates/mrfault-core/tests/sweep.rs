//! The fused sweep kernel against the scalar path: every scenario's metrics, at every
//! dispatch level this processor has, equal those of `simulate` -> `SensorNoise::measure`
//! -> `detect_with` reduced the same way, bit for bit; diverging lanes and scenarios that
//! do not fit the lanes take the scalar path and say so.

mod common;

use mrfault_core::{
    score_scalar, sweep_with, Baseline, DetectorGains, Dispatch, Error, Fault, FaultKind,
    GlrSettings, IsolatorParams, ScenarioMetrics, Scoring, SensorNoiseSettings, SequentialSettings,
    SweepScenario, SweepSetup, SweepStage,
};

/// A grid of 21 scenarios (three lane groups, the last one partial): healthy and faulty,
/// both kinds, several sizes, seeds and one plant mismatch; noisy sensors, or exact ones
/// (which the kernel's pass skips).
fn scenarios(onset: f64, duration: f64, noisy: bool) -> Vec<SweepScenario> {
    let mut out = Vec::new();
    let mismatch = IsolatorParams {
        c: IsolatorParams::default().c * 1.1,
        ..IsolatorParams::default()
    };
    let faults = [
        None,
        Some((FaultKind::Stiffness, -0.2)),
        Some((FaultKind::Stiffness, -0.05)),
        Some((FaultKind::Damping, 0.2)),
        Some((FaultKind::Damping, 0.05)),
        Some((FaultKind::Damping, 0.1)),
        Some((FaultKind::Stiffness, -0.1)),
    ];
    for (i, fault) in faults.iter().enumerate() {
        for seed in 0..3u64 {
            let plant = if seed == 2 {
                mismatch
            } else {
                IsolatorParams::default()
            };
            out.push(SweepScenario {
                plant,
                fault: fault
                    .map(|(kind, d)| Fault::step(kind, d, onset, onset + duration).unwrap()),
                noise: if noisy {
                    SensorNoiseSettings::white(1e-4, 1e-3, 1e3, 17 * i as u64 + seed)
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
            });
        }
    }
    out
}

/// Everything but the path taken.
fn same(a: &ScenarioMetrics, b: &ScenarioMetrics) -> bool {
    let bits = |x: f64| x.to_bits();
    a.detected == b.detected
        && bits(a.delay) == bits(b.delay)
        && a.kind_right == b.kind_right
        && a.event_kind_right == b.event_kind_right
        && a.false_alarm_events == b.false_alarm_events
        && a.false_alarm_samples == b.false_alarm_samples
        && bits(a.delta_a_error) == bits(b.delta_a_error)
        && bits(a.residual_rms_ratio) == bits(b.residual_rms_ratio)
        && bits(a.seconds) == bits(b.seconds)
}

#[test]
fn every_dispatch_level_equals_the_scalar_path() {
    let ground = common::synthetic_quake(3, 16.0, 0.01, 3.0);
    let setup = SweepSetup {
        ground: &ground,
        model: IsolatorParams::default(),
        gains: DetectorGains::default(),
        lag: 20,
        settings: SequentialSettings::default(),
        stage: SweepStage::Sequential,
        dt: 1e-3,
    };
    for noisy in [true, false] {
        let cases = scenarios(4.0, 10.0, noisy);
        let reference: Vec<ScenarioMetrics> = cases
            .iter()
            .map(|s| score_scalar(&setup, s).unwrap())
            .collect();
        // The grid must exercise the metrics, not only agree on zeros.
        assert!(reference.iter().any(|m| m.detected), "{reference:?}");
        assert!(reference.iter().any(|m| m.delta_a_error.is_finite()));
        let levels = Dispatch::available();
        println!("dispatch levels on this machine: {levels:?}");
        for level in levels {
            for threads in [1, 2] {
                let got = sweep_with(&setup, &cases, Some(threads), level).unwrap();
                assert_eq!(got.len(), cases.len());
                for (i, (g, r)) in got.iter().zip(&reference).enumerate() {
                    let g = g.as_ref().unwrap();
                    assert!(
                        !g.scalar,
                        "{level:?}, noisy {noisy}: scenario {i} fell back to the scalar path"
                    );
                    assert!(
                        same(g, r),
                        "{level:?}, noisy {noisy}, scenario {i}:\n{g:?}\n{r:?}"
                    );
                }
            }
        }
    }
}

/// The GLR stage (`detect(stage="glr")`) in the kernel's lanes: the integral rows in
/// lanes, the test per lane; every level, both baselines, noisy and exact sensors.
#[test]
fn the_glr_stage_at_every_dispatch_level_equals_the_scalar_path() {
    let ground = common::synthetic_quake(3, 16.0, 0.01, 3.0);
    for baseline in [Baseline::Model, Baseline::Learned] {
        let setup = SweepSetup {
            ground: &ground,
            model: IsolatorParams::default(),
            gains: DetectorGains::default(),
            lag: 20,
            settings: SequentialSettings::default(),
            stage: SweepStage::Glr(GlrSettings {
                baseline,
                ..GlrSettings::default()
            }),
            dt: 1e-3,
        };
        for noisy in [true, false] {
            let cases = scenarios(4.0, 10.0, noisy);
            let reference: Vec<ScenarioMetrics> = cases
                .iter()
                .map(|s| score_scalar(&setup, s).unwrap())
                .collect();
            // The grid must exercise the GLR's metrics: detections and their delays,
            // the kind, sizes (not only agree on undetermined runs). With exact sensors
            // the noise variance the thresholds scale with is rounding, and every run
            // alarms from the start: bits to compare, not a detection to check.
            let detected = reference.iter().filter(|m| m.detected).count();
            println!(
                "{baseline:?}, noisy {noisy}: {detected} of {} detected",
                cases.len()
            );
            if noisy {
                assert!(detected > 0, "{baseline:?}: {reference:?}");
                assert!(reference.iter().any(|m| m.delta_a_error.is_finite()));
                // (The GLR's first alarm is FAULT, so `kind_right` is false: its event's
                // kind, named later, is the one to check.)
                assert!(reference.iter().any(|m| m.event_kind_right == Some(true)));
            }
            for level in Dispatch::available() {
                for threads in [1, 2] {
                    let got = sweep_with(&setup, &cases, Some(threads), level).unwrap();
                    assert_eq!(got.len(), cases.len());
                    for (i, (g, r)) in got.iter().zip(&reference).enumerate() {
                        let g = g.as_ref().unwrap();
                        assert!(
                            !g.scalar,
                            "{baseline:?} {level:?}, noisy {noisy}: scenario {i} fell back"
                        );
                        assert!(
                            same(g, r),
                            "{baseline:?} {level:?}, noisy {noisy}, scenario {i}:\n{g:?}\n{r:?}"
                        );
                    }
                }
            }
        }
    }
}

/// The GLR's kernel is not the sequential one: on the same scenarios the two stages give
/// different metrics (so a kernel that ignored the stage would fail the test above only
/// if the scalar path did too).
#[test]
fn the_glr_and_sequential_stages_give_different_metrics() {
    let ground = common::synthetic_quake(3, 16.0, 0.01, 3.0);
    let sequential = SweepSetup {
        ground: &ground,
        model: IsolatorParams::default(),
        gains: DetectorGains::default(),
        lag: 20,
        settings: SequentialSettings::default(),
        stage: SweepStage::Sequential,
        dt: 1e-3,
    };
    let glr = SweepSetup {
        stage: SweepStage::Glr(GlrSettings::default()),
        ..sequential.clone()
    };
    let cases = scenarios(4.0, 10.0, true);
    let a = sweep_with(&sequential, &cases, Some(1), Dispatch::best()).unwrap();
    let b = sweep_with(&glr, &cases, Some(1), Dispatch::best()).unwrap();
    let differ = a
        .iter()
        .zip(&b)
        .filter(|(a, b)| !same(a.as_ref().unwrap(), b.as_ref().unwrap()))
        .count();
    assert!(differ > cases.len() / 2, "only {differ} scenarios differ");
}

#[test]
fn a_diverging_lane_is_rerun_on_the_scalar_path_and_reports_its_error() {
    let ground = common::synthetic_quake(5, 12.0, 0.01, 3.0);
    let setup = SweepSetup {
        ground: &ground,
        model: IsolatorParams::default(),
        gains: DetectorGains::default(),
        lag: 20,
        settings: SequentialSettings::default(),
        stage: SweepStage::Sequential,
        dt: 1e-3,
    };
    let mut cases = scenarios(3.0, 6.0, true);
    cases.truncate(8);
    // A damping fault far below -c / ((1 - alpha0) kappa) makes the plant unstable.
    cases[3].fault = Some(Fault::step(FaultKind::Damping, -5.0, 3.0, 9.0).unwrap());
    // A piecewise-linear fault does not fit the lanes: scalar path, same metrics.
    cases[5].fault = Some(
        Fault::piecewise_linear(FaultKind::Stiffness, vec![3.0, 4.0], vec![0.0, -0.2]).unwrap(),
    );
    let got = sweep_with(&setup, &cases, Some(1), Dispatch::best()).unwrap();
    for (i, g) in got.iter().enumerate() {
        let expected = score_scalar(&setup, &cases[i]);
        match (g, &expected) {
            (Err(Error::Diverged { time, .. }), Err(Error::Diverged { time: t2, .. })) => {
                assert_eq!(i, 3);
                assert_eq!(time, t2);
            }
            (Ok(g), Ok(e)) => {
                assert!(same(g, e), "scenario {i}");
                assert_eq!(g.scalar, i == 5, "scenario {i}");
            }
            other => panic!("scenario {i}: {other:?}"),
        }
    }
}

#[test]
fn a_level_the_processor_lacks_and_zero_threads_are_refused() {
    let ground = common::synthetic_quake(5, 2.0, 0.01, 3.0);
    let setup = SweepSetup {
        ground: &ground,
        model: IsolatorParams::default(),
        gains: DetectorGains::default(),
        lag: 20,
        settings: SequentialSettings::default(),
        stage: SweepStage::Sequential,
        dt: 1e-3,
    };
    let e = sweep_with(&setup, &[], Some(0), Dispatch::Baseline).unwrap_err();
    assert!(e.to_string().contains("threads"), "{e}");
    for level in [Dispatch::Avx2, Dispatch::Avx512] {
        if !Dispatch::available().contains(&level) {
            let e = sweep_with(&setup, &[], None, level).unwrap_err();
            assert!(e.to_string().contains("dispatch"), "{e}");
        }
    }
}
