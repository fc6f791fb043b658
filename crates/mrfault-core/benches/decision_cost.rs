//! The decision stage's cost per sample, side by side in one run: the sequential test
//! (`SequentialTest`, smoothed equation error + CUSUM) and the GLR on the integrated
//! equation (`GlrTest`), fed the same decision inputs of a noisy run with a fault.
//! `cargo bench -p mrfault-core --bench decision_cost` prints the medians and their
//! ratio (issue 21's target: at most 2); for instruction counts run the binary under
//! `valgrind --tool=callgrind` and divide each pass's inclusive count by
//! `RUNS * samples` (printed).

mod common;

use common::median_ns;

use std::hint::black_box;

use mrfault_core::{
    detect, simulate, Decision, DecisionInput, DecisionStage, DetectorGains, Fault, FaultKind,
    GlrSettings, GlrTest, IsolatorParams, Monitor, SensorNoise, SensorNoiseSettings,
    SequentialSettings, SequentialTest,
};

const RUNS: usize = 11;

/// One pass of `stage.decide` over every input, never inlined (callgrind names it).
#[inline(never)]
fn sequential_pass(stage: &mut SequentialTest, inputs: &[DecisionInput]) {
    stage.reset();
    for input in inputs {
        black_box::<Decision>(stage.decide(black_box(input)));
    }
}

/// The same for the GLR.
#[inline(never)]
fn glr_pass(stage: &mut GlrTest, inputs: &[DecisionInput]) {
    stage.reset();
    for input in inputs {
        black_box::<Decision>(stage.decide(black_box(input)));
    }
}

fn main() {
    let p = IsolatorParams::default();
    let g = DetectorGains::default();
    let gm = common::chirp(3001); // 30 s
    let fault = Fault::step(FaultKind::Stiffness, -0.05, 12.0, 22.0).unwrap();
    let sim = simulate(&gm, &p, Some(&fault), 1e-3, None).unwrap();
    let m = SensorNoise::new(&SensorNoiseSettings::white(1e-4, 1e-3, 1e3, 5))
        .unwrap()
        .measure(&sim, 1)
        .unwrap();
    let det = detect(&m.t, &m.x, &m.v, &m.phi, &p, &g).unwrap();
    let inputs: Vec<DecisionInput> = (0..det.t.len())
        .map(|i| DecisionInput {
            residual: det.residual[i],
            valid: det.valid[i],
            v: m.v[i],
            x: m.x[i],
            accel: det.y_hat_dot[i],
            w_hat: det.w_hat[i],
            w_hat_dot: det.w_hat_dot[i],
        })
        .collect();
    let context = Monitor::new(&p, &g, 1e-3, 20, &SequentialSettings::default())
        .unwrap()
        .detector()
        .decision_context();
    let mut sequential = SequentialTest::build(&SequentialSettings::default(), &context).unwrap();
    let mut glr = GlrTest::build(&GlrSettings::default(), &context).unwrap();
    let n = inputs.len();
    let seq_ns = median_ns(RUNS, n, || sequential_pass(&mut sequential, &inputs));
    let glr_ns = median_ns(RUNS, n, || glr_pass(&mut glr, &inputs));
    println!(
        "samples per pass: {n}, passes: {RUNS} each (+ callgrind: divide by {})",
        RUNS * n
    );
    println!("sequential: {seq_ns:.1} ns/sample");
    println!("glr:        {glr_ns:.1} ns/sample");
    println!("ratio glr / sequential: {:.2}", glr_ns / seq_ns);
}
