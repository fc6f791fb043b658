//! `simulate` refuses impossible grids with a typed error instead of aborting the process
//! on a huge allocation or returning an empty result.

mod common;

use common::synthetic_quake;
use mrfault_core::{simulate, Error, IsolatorParams};

#[test]
fn absurd_durations_are_parameter_errors_not_crashes() {
    let p = IsolatorParams::default();
    let gm = synthetic_quake(1, 2.0, 0.01, 1.0);
    for (dt, duration) in [(1e-3, 1e12), (1e-300, 1.0), (1e-3, f64::INFINITY)] {
        let e = simulate(&gm, &p, None, dt, Some(duration)).unwrap_err();
        assert!(
            matches!(
                e,
                Error::Parameter {
                    name: "duration",
                    ..
                }
            ),
            "{e}"
        );
    }
    // The last sample of a full-length run is the record's last sample, not zero.
    let sim = simulate(&gm, &p, None, 1e-3, None).unwrap();
    assert_eq!(*sim.f.last().unwrap(), -p.m * gm.accel().last().unwrap());
}

#[test]
fn a_stated_dt_must_agree_with_the_time_column() {
    let t: Vec<f64> = (0..100).map(|k| k as f64 * 1e-3).collect();
    assert_eq!(
        mrfault_core::check_step(&t, 1e-3).unwrap(),
        1e-3 * (99.0 * 1e-3 / 99e-3)
    );
    let e = mrfault_core::check_step(&t, 2e-3).unwrap_err().to_string();
    assert!(e.contains("`dt`") && e.contains("disagrees"), "{e}");
    assert!(mrfault_core::check_step(&t, -1.0)
        .unwrap_err()
        .to_string()
        .contains("`dt`"));
}
