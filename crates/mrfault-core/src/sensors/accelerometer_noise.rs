//! Accelerometer noise: white Gaussian noise of one standard deviation on every
//! accelerometer (ground, base slab, each floor), each accelerometer its own stream.
//!
//! **Streams.** The seed's SplitMix64 sequence gives the `x`, `v` and `Phi` streams of
//! [`super::noise::SensorNoise`] first (words 0-11); accelerometer `k` takes the 4
//! words after those of accelerometer `k - 1` (`k = 0` the ground, `1` the base slab,
//! `2 + i` floor `i + 1`). So adding accelerometers changes neither the other channels'
//! noise nor that of the accelerometers before them.

use crate::error::{check_param, Result};
use crate::sensors::rng::{Gaussian, SplitMix64, Xoshiro256PlusPlus};

/// Streams before the first accelerometer's: `x`, `v`, `Phi`.
const CHANNELS_BEFORE: usize = 3;

/// Accelerometer `ACCEL_GROUND`'s stream: the ground's.
pub const ACCEL_GROUND: usize = 0;
/// The base slab's stream.
pub const ACCEL_BASE: usize = 1;
/// Floor 1's stream (floor `i` is `ACCEL_FLOOR_1 + i - 1`).
pub const ACCEL_FLOOR_1: usize = 2;

/// The normal stream of accelerometer `index` for `seed`.
pub fn accelerometer_stream(seed: u64, index: usize) -> Gaussian {
    let mut seeder = SplitMix64::new(seed);
    for _ in 0..CHANNELS_BEFORE + index {
        Xoshiro256PlusPlus::from_splitmix(&mut seeder);
    }
    Gaussian::new(Xoshiro256PlusPlus::from_splitmix(&mut seeder))
}

/// `values` (one accelerometer's record) plus white noise of `sigma` [m/s^2] from the
/// stream of accelerometer `index`, in place. Every sample takes the next number of the
/// stream, so that a dropout (a non-finite value, which stays non-finite) does not shift
/// the noise of the samples after it.
///
/// Errors: `Parameter` naming `a` if `sigma` is negative or not finite.
pub fn add_accelerometer_noise(
    values: &mut [f64],
    sigma: f64,
    seed: u64,
    index: usize,
) -> Result<()> {
    check_param("a", sigma, |s| s >= 0.0, ">= 0 (a standard deviation)")?;
    if sigma == 0.0 {
        return Ok(());
    }
    let mut stream = accelerometer_stream(seed, index);
    for v in values {
        let n = stream.next_normal();
        *v += sigma * n;
    }
    Ok(())
}
