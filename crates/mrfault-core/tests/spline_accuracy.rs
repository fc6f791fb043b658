//! The cubic-spline differentiator on a smooth signal at 1 kHz.

use mrfault_core::detector::spline::not_a_knot_slopes;
use std::f64::consts::PI;

/// The target. The interior slope error of a cubic spline is O(h^4 y^(5)), about
/// (omega h)^4 / 180 ≈ 1e-10 relative here; near the not-a-knot ends O(h^3), ≈ 1e-7.
const RELATIVE_TOLERANCE: f64 = 1e-6;

#[test]
fn derivative_of_a_sine_at_1khz() {
    let (h, omega) = (1e-3, 2.0 * PI * 2.0);
    let n = 2001;
    let y: Vec<f64> = (0..n).map(|k| (omega * k as f64 * h).sin()).collect();
    let (mut s, mut scratch) = (vec![0.0; n], vec![0.0; n]);
    not_a_knot_slopes(&y, h, &mut s, &mut scratch);
    let worst = (0..n)
        .map(|k| (s[k] - omega * (omega * k as f64 * h).cos()).abs() / omega)
        .fold(0.0_f64, f64::max);
    let interior = (10..n - 10)
        .map(|k| (s[k] - omega * (omega * k as f64 * h).cos()).abs() / omega)
        .fold(0.0_f64, f64::max);
    eprintln!("max relative error: everywhere {worst:.2e}, interior {interior:.2e}");
    assert!(worst < RELATIVE_TOLERANCE);
    // Interior: fourth order, so far below the end error.
    assert!(interior < 1e-9);
}

#[test]
fn slope_error_is_fourth_order_in_the_interior() {
    // Halving h divides the interior error by about 16.
    let error_at = |h: f64| {
        let omega = 2.0 * PI * 2.0;
        let n = (1.0 / h) as usize + 1;
        let y: Vec<f64> = (0..n).map(|k| (omega * k as f64 * h).sin()).collect();
        let (mut s, mut scratch) = (vec![0.0; n], vec![0.0; n]);
        not_a_knot_slopes(&y, h, &mut s, &mut scratch);
        let mid = n / 2;
        (s[mid] - omega * (omega * mid as f64 * h).cos()).abs()
    };
    let ratio = error_at(0.01) / error_at(0.005);
    eprintln!("interior error ratio {ratio:.2}");
    assert!((ratio - 16.0).abs() < 1.0);
}
