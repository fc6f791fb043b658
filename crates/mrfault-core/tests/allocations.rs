//! Zero heap allocation per step, counted by a global allocator in this test binary
//! alone. Set-up happens before counting starts.
//!
//! The binary has no test harness (`harness = false` in Cargo.toml): libtest's own
//! thread allocates while a test runs (its "has been running for over 60 seconds" note
//! on a loaded machine), and the global count would take that for the stepping's.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use common::synthetic_quake;
use mrfault_core::{
    detect, detect_into, simulate, simulate_controlled, simulate_detect, simulate_detect_into,
    simulate_into, sweep, ControlLaw, ControlledMonitor, Detection, Detector, DetectorGains, Fault,
    FaultKind, GlrSettings, GlrTest, IsolatorParams, Monitor, MrDamper, Sample, Scoring,
    SensorNoise, SensorNoiseSettings, SequentialSettings, Simulation, SweepScenario, SweepSetup,
    SweepStage, VoltageTest, VoltageTestSettings,
};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    f();
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

fn main() {
    stepping_allocates_nothing_and_batches_allocate_only_their_outputs();
    every_sensor_set_steps_without_allocating();
    the_glr_behind_a_front_end_steps_without_allocating();
    eprintln!("allocations: every check passed");
}

/// One function on the main thread, so that no other thread allocates while it counts.
fn stepping_allocates_nothing_and_batches_allocate_only_their_outputs() {
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let gm = synthetic_quake(1, 12.0, 0.01, 3.0);
    let fault = Fault::step(FaultKind::Stiffness, -0.2, 2.0, 8.0).unwrap();
    let sim = simulate(&gm, &p, Some(&fault), 1e-3, None).unwrap();
    let mut det = Detector::new(&p, &g, 1e-3, 20).unwrap();

    // 10^5 detector steps, including warm-ups and resets. (A rejected non-finite sample
    // builds its error message, one allocation, and is not counted here.)
    let count = allocations_during(|| {
        let mut sum = 0.0;
        for j in 0..100_000 {
            let k = j % sim.t.len();
            if k == 0 {
                det.reset();
            }
            if let Some(r) = det.step(sim.x[k], sim.v[k], sim.phi[k]).unwrap() {
                sum += r;
            }
        }
        std::hint::black_box(sum);
    });
    eprintln!("detector: {count} allocations in 1e5 steps");
    assert_eq!(count, 0);

    // The monitor (detector + fault estimator + alarm events) likewise, through the
    // fault's alarm events opening and closing.
    let mut monitor = Monitor::new(&p, &g, 1e-3, 20, &SequentialSettings::default()).unwrap();
    let mut alarms = 0;
    let count = allocations_during(|| {
        for j in 0..100_000 {
            let k = j % sim.t.len();
            if k == 0 {
                monitor.reset();
            }
            let sample = Sample::passive(sim.x[k], sim.v[k], sim.phi[k]);
            if let Some(step) = monitor.update(sample).unwrap() {
                alarms += usize::from(step.change.opened);
            }
        }
    });
    eprintln!("monitor: {count} allocations in 1e5 steps, {alarms} alarm events");
    assert!(
        alarms > 0,
        "the fault must raise alarms, so that events are exercised"
    );
    assert_eq!(count, 0);

    // Its block path (`Monitor.update_many`): into results made with room for the block,
    // as the bindings make them, both column choices; nothing per sample or per block.
    for columns in [
        mrfault_core::BlockColumns::All,
        mrfault_core::BlockColumns::Decisions,
    ] {
        let n = sim.t.len();
        let mut out = mrfault_core::Detection::for_block(n, columns);
        monitor.reset();
        let count = allocations_during(|| {
            monitor
                .update_block_with(&sim.x, &sim.v, &sim.phi, None, &mut out, columns)
                .unwrap();
        });
        eprintln!(
            "monitor, update_block_with {columns:?}: {count} allocations for {n} samples, {} events",
            out.events.len()
        );
        assert!(!out.events.is_empty(), "the block raised no alarm");
        assert_eq!(out.t.len(), n - 20);
        assert_eq!(count, 0, "the monitor's block path allocates");
    }

    // The GLR decision stage likewise (its ring is allocated when it is built).
    let mut monitor = Monitor::<_, _, _, GlrTest>::with_stages(
        Detector::new(&p, &g, 1e-3, 20).unwrap(),
        &GlrSettings::default(),
    )
    .unwrap();
    let mut alarms = 0;
    let count = allocations_during(|| {
        for j in 0..100_000 {
            let k = j % sim.t.len();
            if k == 0 {
                monitor.reset();
            }
            let sample = Sample::passive(sim.x[k], sim.v[k], sim.phi[k]);
            if let Some(step) = monitor.update(sample).unwrap() {
                alarms += usize::from(step.change.opened);
            }
        }
    });
    eprintln!("glr monitor: {count} allocations in 1e5 steps, {alarms} alarm events");
    assert!(alarms > 0, "the fault must raise GLR alarms too");
    assert_eq!(count, 0);

    // Its bounded list of closed events, kept to 2 so that it fills and lets the oldest
    // go: the record replayed back to back without a reset, in a clone of the monitor
    // (whose ring must be whole too).
    let mut bounded = Monitor::new(&p, &g, 1e-3, 20, &SequentialSettings::default())
        .unwrap()
        .with_event_capacity(2)
        .unwrap()
        .clone();
    let count = allocations_during(|| {
        for j in 0..100_000 {
            let k = j % sim.t.len();
            let sample = Sample::passive(sim.x[k], sim.v[k], sim.phi[k]);
            bounded.update(sample).unwrap();
        }
    });
    let log = bounded.closed_events();
    eprintln!(
        "monitor, 2 events kept: {count} allocations in 1e5 steps, {} kept, {} let go",
        log.len(),
        log.let_go()
    );
    assert!(log.let_go() > 0, "the log must have let events go");
    assert_eq!(count, 0);

    // The sensor model, streaming: 10^5 samples with noise, bias and quantisation on
    // every channel, through resets.
    let mut settings = SensorNoiseSettings::white(1e-4, 1e-3, 1e3, 42);
    settings.x.bias = 1e-3;
    settings.phi.step = 100.0;
    let mut sensors = SensorNoise::new(&settings).unwrap();
    let count = allocations_during(|| {
        let mut sum = 0.0;
        for j in 0..100_000 {
            let k = j % sim.t.len();
            if k == 0 {
                sensors.reset();
            }
            let (x, v, phi) = sensors.sample(sim.x[k], sim.v[k], sim.phi[k]);
            sum += x + v + phi;
        }
        std::hint::black_box(sum);
    });
    eprintln!("sensor noise: {count} allocations in 1e5 samples");
    assert_eq!(count, 0);

    // Detection under control: the MR damper's front end and voltage test in front of the
    // monitor, through a coil fault's alarm.
    let damper = MrDamper::scaled_to(&p);
    let coil = Fault::voltage(FaultKind::Coil, 0.0, 6.0, f64::INFINITY).unwrap();
    let controlled = simulate_controlled(
        &gm,
        &p,
        &damper,
        &ControlLaw::Lyapunov,
        Some(&coil),
        1e-3,
        None,
    )
    .unwrap();
    let mut test = VoltageTest::new(&p, &damper, 1e-3, &VoltageTestSettings::default());
    let mut voltage_alarms = 0;
    let count = allocations_during(|| {
        for j in 0..100_000 {
            let k = j % controlled.sim.t.len();
            if k == 0 {
                test.reset();
                monitor.reset();
            }
            let s = &controlled.sim;
            let d = test.update(s.x[k], s.v[k], s.phi[k], controlled.voltage[k]);
            voltage_alarms += usize::from(d.verdict.is_fault());
            std::hint::black_box(monitor.update(d.passive).unwrap());
        }
    });
    eprintln!(
        "controlled monitor: {count} allocations in 1e5 steps, {voltage_alarms} alarm samples"
    );
    assert!(voltage_alarms > 0, "the coil fault must be named");
    assert_eq!(count, 0);

    // The streaming ControlledMonitor (the same, its voltage ring and merged alarm events)
    // through the coil fault's merged alarm opening and closing at each reset.
    let mut streaming = ControlledMonitor::new(
        &p,
        &g,
        1e-3,
        20,
        &SequentialSettings::default(),
        &damper,
        &VoltageTestSettings::default(),
    )
    .unwrap();
    let mut merged_alarms = 0;
    let count = allocations_during(|| {
        for j in 0..100_000 {
            let k = j % controlled.sim.t.len();
            if k == 0 {
                streaming.reset();
            }
            let s = &controlled.sim;
            let step = streaming
                .update(s.x[k], s.v[k], s.phi[k], controlled.voltage[k])
                .unwrap();
            merged_alarms += usize::from(step.is_some_and(|c| c.alarm()));
        }
    });
    eprintln!(
        "streaming controlled monitor: {count} allocations in 1e5 steps, \
         {merged_alarms} alarm samples"
    );
    assert!(merged_alarms > 0, "the coil fault must be named");
    assert_eq!(count, 0);
    let controlled_allocs = |duration: f64| {
        allocations_during(|| {
            std::hint::black_box(
                simulate_controlled(
                    &gm,
                    &p,
                    &damper,
                    &ControlLaw::Lyapunov,
                    Some(&coil),
                    1e-3,
                    Some(duration),
                )
                .unwrap(),
            );
        })
    };
    let (short, long) = (controlled_allocs(0.099), controlled_allocs(9.999));
    eprintln!("simulate_controlled: {short} allocations for 100 steps, {long} for 10 000");
    assert_eq!(short, long);

    // Batch calls: 100 and 10 000 steps allocate the same number of times (the outputs).
    let simulate_allocs = |duration: f64| {
        allocations_during(|| {
            std::hint::black_box(simulate(&gm, &p, Some(&fault), 1e-3, Some(duration)).unwrap());
        })
    };
    let (short, long) = (simulate_allocs(0.099), simulate_allocs(9.999));
    eprintln!("simulate: {short} allocations for 100 steps, {long} for 10 000");
    assert_eq!(short, long);
    let detect_allocs = |n: usize| {
        allocations_during(|| {
            std::hint::black_box(
                detect(&sim.t[..n], &sim.x[..n], &sim.v[..n], &sim.phi[..n], &p, &g).unwrap(),
            );
        })
    };
    let (short, long) = (detect_allocs(100), detect_allocs(10_000));
    eprintln!("detect: {short} allocations for 100 samples, {long} for 10 000");
    assert_eq!(short, long);
    let simulate_detect_allocs = |duration: f64| {
        allocations_during(|| {
            std::hint::black_box(
                simulate_detect(&gm, &p, Some(&fault), 1e-3, Some(duration), &g).unwrap(),
            );
        })
    };
    let (short, long) = (simulate_detect_allocs(0.099), simulate_detect_allocs(9.999));
    eprintln!("simulate_detect: {short} allocations for 100 steps, {long} for 10 000");
    assert_eq!(short, long);

    // Outputs reused (`out=`): a run of the length of the last one allocates nothing for
    // its columns. simulate_into then allocates nothing at all; detect_into and
    // simulate_detect_into only their monitor's copy, as often for 100 samples as for
    // 10 000.
    let mut sim_out = Simulation::default();
    simulate_into(&gm, &p, Some(&fault), 1e-3, Some(9.999), &mut sim_out).unwrap();
    let reused = allocations_during(|| {
        simulate_into(&gm, &p, Some(&fault), 1e-3, Some(9.999), &mut sim_out).unwrap();
    });
    eprintln!("simulate_into, reused: {reused} allocations for 10 000 steps");
    assert_eq!(reused, 0);
    let detect_reused = |n: usize| {
        let (t, x, v, phi) = (&sim.t[..n], &sim.x[..n], &sim.v[..n], &sim.phi[..n]);
        let mut out = Detection::default();
        detect_into(t, x, v, phi, &p, &g, &mut out).unwrap();
        allocations_during(|| detect_into(t, x, v, phi, &p, &g, &mut out).unwrap())
    };
    let (short, long) = (detect_reused(100), detect_reused(10_000));
    eprintln!("detect_into, reused: {short} allocations for 100 samples, {long} for 10 000");
    assert_eq!(short, long);
    let fused_reused = |duration: f64| {
        let (mut s, mut d) = (Simulation::default(), Detection::default());
        simulate_detect_into(
            &gm,
            &p,
            Some(&fault),
            1e-3,
            Some(duration),
            &g,
            &mut s,
            &mut d,
        )
        .unwrap();
        allocations_during(|| {
            simulate_detect_into(
                &gm,
                &p,
                Some(&fault),
                1e-3,
                Some(duration),
                &g,
                &mut s,
                &mut d,
            )
            .unwrap();
        })
    };
    let (short, long) = (fused_reused(0.099), fused_reused(9.999));
    eprintln!("simulate_detect_into, reused: {short} allocations for 100 steps, {long} for 10 000");
    assert_eq!(short, long);

    // The sweep kernel: its buffers are sized once per call, not per step, so a record four
    // times longer allocates as often.
    let scenario = SweepScenario {
        plant: p,
        fault: Some(fault.clone()),
        noise: SensorNoiseSettings::white(1e-4, 1e-3, 1e3, 1),
        scoring: Scoring {
            onset: 2.0,
            duration: 6.0,
            window: 3.0,
            sustained: 0.5,
            warmup: 0.5,
            kind: Some(FaultKind::Stiffness),
            delta_a: -0.2,
        },
    };
    let sweep_allocs = |stage: SweepStage, seconds: f64, warm: bool| {
        let ground = synthetic_quake(1, seconds, 0.01, 3.0);
        let setup = SweepSetup {
            ground: &ground,
            model: p,
            gains: g,
            lag: 20,
            settings: SequentialSettings::default(),
            stage,
            dt: 1e-3,
        };
        let cases = vec![scenario.clone(); if warm { 64 } else { 8 }];
        allocations_during(|| {
            std::hint::black_box(sweep(&setup, &cases, None).unwrap());
        })
    };
    // Both decision stages (the GLR's lanes copy a fresh stage, ring and all, per group).
    for stage in [
        SweepStage::Sequential,
        SweepStage::Glr(mrfault_core::GlrSettings::default()),
    ] {
        // Every thread of the global pool gets buffers for the longer record first.
        for _ in 0..3 {
            sweep_allocs(stage, 12.0, true);
        }
        // The fewest of a few calls: rayon's queues allocate now and then whatever the
        // work.
        let fewest = |seconds: f64| {
            (0..5)
                .map(|_| sweep_allocs(stage, seconds, false))
                .min()
                .unwrap()
        };
        let (short, long) = (fewest(3.0), fewest(12.0));
        eprintln!("sweep {stage:?}: {short} allocations for 3 s of 8 scenarios, {long} for 12 s");
        assert_eq!(short, long);
    }
}

/// Every sensor front end behind a monitor: 10^5 samples each, resets included, counted
/// after construction (the lab set's window is allocated once, by its constructor).
fn every_sensor_set_steps_without_allocating() {
    use mrfault_core::model::superstructure::Superstructure;
    use mrfault_core::offline::simulate_building::simulate_building;
    use mrfault_core::sensors::front_end::{Channels, SensorSet};
    use mrfault_core::sensors::monitor::SensorMonitor;
    use mrfault_core::sensors::sets::SensorFrontEnd;

    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let gm = synthetic_quake(2, 12.0, 0.01, 3.0);
    let storeys = Superstructure::uniform(p.m, 5, 0.5, 0.05).unwrap();
    let run = simulate_building(&gm, &p, &storeys, None, 1e-3, None).unwrap();
    let mut masses = vec![p.m - storeys.total_mass()];
    masses.extend_from_slice(storeys.masses());
    let cases: [(SensorSet, usize, Option<&[f64]>); 5] = [
        (SensorSet::Paper, 0, None),
        (SensorSet::Lab, 0, None),
        (SensorSet::Building, 0, None),
        (SensorSet::Building, 5, Some(&masses)),
        (SensorSet::Accelerometers, 5, Some(&masses)),
    ];
    for (set, floors, masses) in cases {
        let front = SensorFrontEnd::new(set, 1e-3, &p, 20, floors, masses, None).unwrap();
        let monitor = Monitor::new(&p, &g, 1e-3, 20, &SequentialSettings::default()).unwrap();
        let mut sensors = SensorMonitor::new(front, monitor);
        let n = run.sim.t.len();
        let count = allocations_during(|| {
            let mut alarms = 0usize;
            for j in 0..100_000 {
                let k = j % n;
                if k == 0 {
                    sensors.reset();
                }
                let mut ch = Channels {
                    x: run.sim.x[k],
                    v: run.sim.v[k],
                    phi: run.sim.phi[k],
                    a_base: run.a_base[k],
                    a_ground: run.a_ground[k],
                    ..Channels::default()
                };
                ch.a_floors[..floors].copy_from_slice(&run.a_floors[k * 5..k * 5 + floors]);
                if let Some(step) = sensors.update(&ch).unwrap() {
                    alarms += usize::from(step.alarm());
                }
            }
            std::hint::black_box(alarms);
        });
        eprintln!(
            "{} set ({floors} floors): {count} allocations in 1e5 samples",
            set.name()
        );
        assert_eq!(count, 0, "{} set allocates", set.name());

        // The block form (`Monitor.update_many` of a sensor set): the buffers are the
        // caller's, made before counting; pushing the record through allocates nothing.
        use mrfault_core::sensors::monitor::push_block;
        use mrfault_core::sensors::offline::ChannelColumns;
        let columns = ChannelColumns {
            x: Some(&run.sim.x),
            v: Some(&run.sim.v),
            phi: Some(&run.sim.phi),
            a_base: Some(&run.a_base),
            a_ground: Some(&run.a_ground),
            a_floors: (floors > 0).then_some(&run.a_floors[..]),
        };
        let (mut x, mut v, mut phi) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        sensors.reset();
        let count = allocations_during(|| {
            let made = push_block(&mut sensors.front, &columns, n, [&mut x, &mut v, &mut phi]);
            std::hint::black_box(made.unwrap());
        });
        eprintln!(
            "{} set ({floors} floors), push_block: {count} allocations",
            set.name()
        );
        assert_eq!(count, 0, "{} set's push_block allocates", set.name());
    }

    // The redundant set (load cell and accelerometers, with its sensor test), through a
    // load-cell gain change that raises and keeps a sensor alarm.
    use mrfault_core::sensors::redundant::{RedundantFrontEnd, RedundantMonitor};
    let front = RedundantFrontEnd::new(1e-3, &p, 20, Some(&masses), 3.15e7).unwrap();
    let monitor = Monitor::new(&p, &g, 1e-3, 20, &SequentialSettings::default()).unwrap();
    let mut redundant = RedundantMonitor::new(front, monitor);
    let n = run.sim.t.len();
    let mut sensor_alarms = 0usize;
    let count = allocations_during(|| {
        for j in 0..100_000 {
            let k = j % n;
            if k == 0 {
                redundant.reset();
            }
            let gain = if run.sim.t[k] > 6.0 { 1.05 } else { 1.0 };
            let mut ch = Channels {
                x: run.sim.x[k],
                phi: gain * run.sim.phi[k],
                a_base: run.a_base[k],
                a_ground: run.a_ground[k],
                ..Channels::default()
            };
            ch.a_floors[..5].copy_from_slice(&run.a_floors[k * 5..k * 5 + 5]);
            if let Some(step) = redundant.update(&ch).unwrap() {
                sensor_alarms +=
                    usize::from(step.decision.verdict == mrfault_core::Verdict::Sensor);
            }
        }
    });
    eprintln!(
        "redundant set: {count} allocations in 1e5 samples ({sensor_alarms} sensor-alarm samples)"
    );
    assert!(sensor_alarms > 0, "the gain change raised no sensor alarm");
    assert_eq!(count, 0, "the redundant set allocates");

    // Its block form (`Monitor.update_many` of the redundant set): the outputs made
    // before counting with room for the record, the same gain change; none per sample.
    use mrfault_core::decision::monitor::BlockColumns;
    use mrfault_core::sensors::offline::ChannelColumns;
    use mrfault_core::Detection;
    let phi: Vec<f64> = (run.sim.t.iter().zip(&run.sim.phi))
        .map(|(&t, &f)| if t > 6.0 { 1.05 * f } else { f })
        .collect();
    let columns = ChannelColumns {
        x: Some(&run.sim.x),
        phi: Some(&phi),
        a_base: Some(&run.a_base),
        a_ground: Some(&run.a_ground),
        a_floors: Some(&run.a_floors),
        ..ChannelColumns::default()
    };
    let mut out = Detection::for_block(n, BlockColumns::Decisions);
    let mut alarms = Vec::with_capacity(16);
    redundant.reset();
    let count = allocations_during(|| {
        let result = redundant.update_block_with(
            &columns,
            n,
            &mut out,
            &mut alarms,
            BlockColumns::Decisions,
        );
        result.unwrap();
    });
    eprintln!(
        "redundant set, update_block_with: {count} allocations for {n} samples ({} sensor alarms)",
        alarms.len()
    );
    assert!(!alarms.is_empty(), "the block raised no sensor alarm");
    // The block's sensor alarms are the front end's own (none was let go here).
    assert_eq!(redundant.front.let_go(), 0);
    let kept: Vec<_> = (redundant.front.closed_alarms())
        .chain(redundant.front.open_alarm())
        .copied()
        .collect();
    assert_eq!(alarms, kept);
    assert_eq!(count, 0, "the redundant set's block path allocates");
}

/// The GLR stage behind a sensor front end and behind the redundant set's, with a
/// learned baseline carried to each next pass of the record (`start_record`): nothing is
/// allocated per sample, nor by starting a record.
fn the_glr_behind_a_front_end_steps_without_allocating() {
    use mrfault_core::sensors::front_end::{Channels, SensorSet};
    use mrfault_core::sensors::monitor::SensorMonitor;
    use mrfault_core::sensors::redundant::{RedundantFrontEnd, RedundantMonitor};
    use mrfault_core::sensors::sets::SensorFrontEnd;
    use mrfault_core::{Baseline, Detector};

    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let gm = synthetic_quake(3, 12.0, 0.01, 3.0);
    let sim = mrfault_core::simulate(&gm, &p, None, 1e-3, None).unwrap();
    let n = sim.t.len();
    let settings = GlrSettings {
        baseline: Baseline::Learned,
        ..GlrSettings::default()
    };
    let glr = || {
        Monitor::<_, _, _, GlrTest>::with_stages(
            Detector::new(&p, &g, 1e-3, 20).unwrap(),
            &settings,
        )
        .unwrap()
    };
    let channels = |k: usize| Channels {
        x: sim.x[k],
        v: sim.v[k],
        phi: sim.phi[k],
        a_base: -(p.c * sim.v[k] + sim.phi[k]) / p.m,
        a_ground: -sim.f[k] / p.m,
        ..Channels::default()
    };
    let front = SensorFrontEnd::new(SensorSet::Lab, 1e-3, &p, 20, 0, None, None).unwrap();
    let mut lab = SensorMonitor::new(front, glr());
    let front = RedundantFrontEnd::new(1e-3, &p, 20, None, 3.15e7).unwrap();
    let mut redundant = RedundantMonitor::new(front, glr());
    let mut decided = 0usize;
    let count = allocations_during(|| {
        for j in 0..100_000 {
            let k = j % n;
            if k == 0 && j > 0 {
                lab.start_record();
                redundant.start_record();
            }
            let ch = channels(k);
            decided += usize::from(lab.update(&ch).unwrap().is_some());
            decided += usize::from(redundant.update(&ch).unwrap().is_some());
        }
        std::hint::black_box(decided);
    });
    eprintln!("glr behind the lab and redundant front ends: {count} allocations in 2e5 samples");
    assert!(
        lab.monitor.decision_stage().baseline().is_some(),
        "never learned"
    );
    assert_eq!(count, 0, "the GLR behind a front end allocates");
}
