//! `Monitor::update_block_with` (the block path of `Monitor.update_many`) leaves exactly
//! what a loop of `Monitor::update` pushing each step would: every column bit for bit,
//! for both column choices and for blocks of any size (shorter than the lag, empty, one
//! sample, long), the events as one block over the whole record gives them, and on an
//! error every sample decided before it and nothing more.

mod common;

use common::synthetic_quake;
use mrfault_core::{
    simulate, BlockColumns, Detection, DetectorGains, Fault, FaultKind, IsolatorParams, Monitor,
    Sample, SequentialSettings, Simulation, Verdict,
};

/// The paper's monitor at 1 kHz with the default lag and sequential test.
fn monitor() -> Monitor {
    Monitor::new(
        &IsolatorParams::default(),
        &DetectorGains::default(),
        1e-3,
        20,
        &SequentialSettings::default(),
    )
    .unwrap()
}

/// 20 s of a synthetic quake (seed 11) with a stiffness fault from 8 s: raises an alarm.
fn record() -> Simulation {
    let gm = synthetic_quake(11, 20.0, 1e-3, 3.0);
    let fault = Fault::step(FaultKind::Stiffness, -0.2, 8.0, 20.0).unwrap();
    simulate(&gm, &IsolatorParams::default(), Some(&fault), 1e-3, None).unwrap()
}

/// Every column of a result as bits, the signal columns only with `All`.
fn column_bits(d: &Detection, columns: BlockColumns) -> Vec<Vec<u64>> {
    let mut floats = vec![
        &d.t,
        &d.residual,
        &d.smoothed_residual,
        &d.stiffness,
        &d.damping,
    ];
    if columns == BlockColumns::All {
        floats.extend([
            &d.f_hat,
            &d.y_hat,
            &d.y_hat_dot,
            &d.x_h,
            &d.y_h,
            &d.w_h,
            &d.w_hat,
            &d.w_hat_dot,
            &d.w_h_dot,
        ]);
    }
    let mut bits: Vec<Vec<u64>> = floats
        .iter()
        .map(|c| c.iter().map(|v| v.to_bits()).collect())
        .collect();
    bits.push(d.valid.iter().map(|&b| u64::from(b)).collect());
    bits.push(d.alarm.iter().map(|&b| u64::from(b)).collect());
    bits.push(d.verdict.iter().map(|v| v.code() as u64).collect());
    bits
}

/// Whether a result of `columns` left the signal columns as they were (empty).
fn signals_untouched(d: &Detection, columns: BlockColumns) -> bool {
    let signals = [
        &d.f_hat,
        &d.y_hat,
        &d.y_hat_dot,
        &d.x_h,
        &d.y_h,
        &d.w_h,
        &d.w_hat,
        &d.w_hat_dot,
        &d.w_h_dot,
    ];
    columns == BlockColumns::All || signals.iter().all(|c| c.is_empty())
}

/// The columns a loop of `update` over `sim` with the force `phi` gives, pushed step by
/// step, up to its first error.
fn stepped(sim: &Simulation, phi: &[f64]) -> Detection {
    let mut m = monitor();
    let mut out = Detection::default();
    for ((&x, &v), &phi) in sim.x.iter().zip(&sim.v).zip(phi) {
        let Ok(step) = m.update(Sample::passive(x, v, phi)) else {
            break;
        };
        if let Some(step) = step {
            let (o, d) = (&step.output, &step.decision);
            out.t.push(o.time);
            out.f_hat.push(o.signals.f_hat);
            out.y_hat.push(o.signals.y_hat);
            out.y_hat_dot.push(o.signals.y_hat_dot);
            out.x_h.push(o.signals.x_h);
            out.y_h.push(o.signals.y_h);
            out.w_h.push(o.signals.w_h);
            out.w_hat.push(o.signals.w_hat);
            out.w_hat_dot.push(o.w_hat_dot);
            out.w_h_dot.push(o.signals.w_h_dot);
            out.residual.push(o.residual);
            out.valid.push(o.valid);
            out.smoothed_residual.push(d.smoothed);
            out.stiffness.push(d.stiffness);
            out.damping.push(d.damping);
            out.verdict.push(d.verdict);
            out.alarm.push(d.alarm());
        }
    }
    out
}

#[test]
fn blocks_of_any_size_leave_what_update_pushes() {
    let sim = record();
    let n = sim.t.len();
    let want = stepped(&sim, &sim.phi);
    assert!(
        want.alarm.iter().any(|&a| a),
        "the record must raise an alarm"
    );
    // Sizes shorter than the lag, empty, single samples, and long blocks, cycled.
    let sizes = [7, 0, 1, 13, 333, 1000, 2, 4096];
    for columns in [BlockColumns::All, BlockColumns::Decisions] {
        let mut whole = Detection::default();
        monitor()
            .update_block_with(&sim.x, &sim.v, &sim.phi, None, &mut whole, columns)
            .unwrap();
        let mut m = monitor();
        let mut got = Detection::default();
        let (mut start, mut i) = (0, 0);
        while start < n {
            let end = (start + sizes[i % sizes.len()]).min(n);
            let (x, v, phi) = (&sim.x[start..end], &sim.v[start..end], &sim.phi[start..end]);
            m.update_block_with(x, v, phi, None, &mut got, columns)
                .unwrap();
            (start, i) = (end, i + 1);
        }
        assert_eq!(
            got.t.len(),
            n - 20,
            "{columns:?}: one sample per input after the lag"
        );
        assert_eq!(column_bits(&got, columns), column_bits(&want, columns));
        assert_eq!(column_bits(&whole, columns), column_bits(&want, columns));
        assert!(signals_untouched(&got, columns) && signals_untouched(&whole, columns));
        assert!(!whole.events.is_empty());
        assert_eq!(got.events, whole.events, "{columns:?}");
        assert_eq!(whole.events[0].kind, Verdict::Stiffness);
    }
}

#[test]
fn an_error_mid_block_keeps_every_sample_decided_before_it() {
    let sim = record();
    let bad = 5000;
    let mut phi = sim.phi.clone();
    phi[bad] = 1e300; // finite, so not a dropout: the pipeline diverges on it
    let want = stepped(&sim, &phi);
    let decided = want.t.len();
    assert!(decided > 0 && decided <= bad, "{decided}");
    for columns in [BlockColumns::All, BlockColumns::Decisions] {
        let mut got = Detection::default();
        let result = monitor().update_block_with(&sim.x, &sim.v, &phi, None, &mut got, columns);
        assert!(result.is_err(), "{columns:?}");
        assert_eq!(got.t.len(), decided, "{columns:?}");
        assert_eq!(column_bits(&got, columns), column_bits(&want, columns));
        assert!(signals_untouched(&got, columns));
    }
}
