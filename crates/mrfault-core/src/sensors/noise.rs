//! The sensors between the plant and the detector: each of `x`, `v` and `Phi` is measured
//! with white Gaussian noise, a constant bias and the rounding of an ADC, from a seed.
//!
//! For one channel with standard deviation `sigma`, bias `b` and resolution `q`,
//! sample `k` of the signal `s` is measured as
//!
//! ```text
//! s_meas[k] = q round((s[k] + sigma n[k] + b) / q)     (q = 0: no rounding)
//! ```
//!
//! evaluated in that order, with `n[k]` the `k`-th standard normal of that channel's
//! stream and `round` to the nearest integer, ties to even (as NumPy's `round`).
//!
//! **Streams.** The seed feeds a SplitMix64 sequence; its words 1-4 are the xoshiro256++
//! state of the `x` channel, words 5-8 that of `v`, words 9-12 that of `Phi`
//! ([`crate::sensors::rng`]). Each channel thus has its own stream, which only it consumes: the
//! noise on `x` is the same whatever `v` and `Phi` are set to, zero included. Three
//! starting points drawn at random in a cycle of `2^256 - 1`: two streams of `2^64` draws
//! overlap with probability about `2^-190`. The output is bit-identical on every run and
//! every IEEE 754 platform, because the generator uses integer operations and correctly
//! rounded floating-point operations only.
//!
//! **Pass-through.** A channel with `sigma = 0`, `b = 0` and `q = 0` returns its input
//! unchanged, bit for bit (`-0.0` and NaN included); non-finite samples (dropouts) stay
//! non-finite whatever the settings.

use serde::{Deserialize, Serialize};

use crate::error::{check_param, Error, Result};
use crate::lane::Real;
use crate::offline::simulate::Simulation;
use crate::sensors::rng::{Gaussian, SplitMix64, Xoshiro256PlusPlus};

/// How one signal is measured: noise, bias and resolution, in the signal's unit.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ChannelNoise {
    /// Standard deviation of the white Gaussian noise, >= 0.
    pub sigma: f64,
    /// Constant offset added to every sample (a zero error), finite.
    pub bias: f64,
    /// Resolution: the measured value is a multiple of it, >= 0 (0: not quantised).
    pub step: f64,
}

impl ChannelNoise {
    /// White noise of standard deviation `sigma`, no bias, no quantisation.
    pub fn white(sigma: f64) -> Self {
        Self {
            sigma,
            ..Self::default()
        }
    }

    /// `value` as this channel measures it, taking the next normal from `noise` when
    /// `sigma > 0` (and only then, so that a noiseless channel is a pure pass-through).
    #[inline(always)]
    pub(crate) fn measure(&self, value: f64, noise: &mut Gaussian) -> f64 {
        let normal = if self.sigma > 0.0 {
            noise.next_normal()
        } else {
            0.0
        };
        measured(
            value,
            normal,
            [self.sigma, self.bias, self.step],
            Steps::of(self),
        )
    }

    /// Whether [`Self::measure`] returns its value unchanged (none of its three steps
    /// applies), so that a caller may skip it.
    pub(crate) fn is_exact(&self) -> bool {
        let (noisy, quantised) = (self.sigma > 0.0, self.step > 0.0);
        !noisy && self.bias == 0.0 && !quantised
    }

    /// Every bound, naming the Python keyword arguments `names = [sigma, bias, step]`.
    fn validate(&self, names: [&'static str; 3]) -> Result<()> {
        check_param(
            names[0],
            self.sigma,
            |s| s >= 0.0,
            ">= 0 (a standard deviation)",
        )?;
        check_param(names[1], self.bias, |_| true, "a real number")?;
        check_param(
            names[2],
            self.step,
            |q| q >= 0.0,
            ">= 0 (0: no quantisation)",
        )?;
        Ok(())
    }
}

/// The module's equation, `q round((s + sigma n + b) / q)`, for one sample `value` and its
/// standard normal `normal`, each step taken only where it applies (`sigma > 0`,
/// `b != 0`, `q > 0`), so that a pass-through channel returns `value`'s bits. Over
/// [`Real`]: the scalar [`ChannelNoise::measure`] and the sweep kernel's eight lanes
/// (each its own settings) run this one definition, as selects. `steps` says which of the
/// three steps may apply in some lane ([`Steps`]); a step that applies in none is skipped,
/// which is what its select would give.
#[inline(always)]
pub(crate) fn measured<R: Real>(value: R, normal: R, channel: [R; 3], steps: Steps) -> R {
    let [sigma, bias, step] = channel;
    let zero = R::splat(0.0);
    let mut y = value;
    if steps.noisy {
        y = R::select(sigma.gt(zero), y + sigma * normal, y);
    }
    if steps.biased {
        y = R::select(bias.ne(zero), y + bias, y);
    }
    if steps.quantised {
        y = R::select(step.gt(zero), quantise(y, step), y);
    }
    y
}

/// Which of [`measured`]'s three steps apply in some lane: the scalar channel's own
/// conditions, or the union over the sweep's lanes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Steps {
    /// Some `sigma > 0`.
    pub(crate) noisy: bool,
    /// Some `bias != 0`.
    pub(crate) biased: bool,
    /// Some `step > 0`.
    pub(crate) quantised: bool,
}

impl Steps {
    /// The steps that apply to `channel`.
    #[inline(always)]
    pub(crate) fn of(channel: &ChannelNoise) -> Self {
        Self {
            noisy: channel.sigma > 0.0,
            biased: channel.bias != 0.0,
            quantised: channel.step > 0.0,
        }
    }

    /// The steps that apply to either.
    pub(crate) fn union(self, other: Self) -> Self {
        Self {
            noisy: self.noisy | other.noisy,
            biased: self.biased | other.biased,
            quantised: self.quantised | other.quantised,
        }
    }
}

/// `y` rounded to the nearest multiple of `step` (ties to even). Where `|y| / step`
/// reaches `2^52`, every float near `y` is already closer to `y` than `step / 2` allows
/// to resolve, and `y` is returned as it is (this also keeps an overflowing `y / step`
/// from turning a finite value into infinity); NaN and infinities pass.
#[inline(always)]
fn quantise<R: Real>(y: R, step: R) -> R {
    const EXACT_INTEGERS: f64 = 4_503_599_627_370_496.0; // 2^52
    let ratio = y / step;
    R::select(
        ratio.abs().lt(R::splat(EXACT_INTEGERS)),
        ratio.round_ties_even() * step,
        y,
    )
}

/// The sensors of `x` [m], `v` [m/s] and `Phi` [N], and the seed of their noise.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SensorNoiseSettings {
    /// Displacement sensor [m].
    pub x: ChannelNoise,
    /// Velocity sensor [m/s].
    pub v: ChannelNoise,
    /// Force sensor [N].
    pub phi: ChannelNoise,
    /// Seed of the three streams (see the module's notes): any `u64`.
    pub seed: u64,
}

impl SensorNoiseSettings {
    /// White noise of standard deviations `x`, `v`, `phi` and nothing else.
    pub fn white(x: f64, v: f64, phi: f64, seed: u64) -> Self {
        Self {
            x: ChannelNoise::white(x),
            v: ChannelNoise::white(v),
            phi: ChannelNoise::white(phi),
            seed,
        }
    }

    /// Every sigma and step finite and `>= 0`, every bias finite; the errors name the
    /// Python keyword arguments (`x`, `v_bias`, `phi_step`, ...).
    pub fn validate(&self) -> Result<()> {
        self.x.validate(["x", "x_bias", "x_step"])?;
        self.v.validate(["v", "v_bias", "v_step"])?;
        self.phi.validate(["phi", "phi_bias", "phi_step"])?;
        Ok(())
    }
}

/// Decimated measurements of a [`Simulation`]: `t[i] = sim.t[i every]` and the signals
/// measured there.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Measurement {
    /// Time [s] of each measurement.
    pub t: Vec<f64>,
    /// Measured displacement [m].
    pub x: Vec<f64>,
    /// Measured velocity [m/s].
    pub v: Vec<f64>,
    /// Measured restoring force [N].
    pub phi: Vec<f64>,
}

/// The three sensors with their noise streams: [`Self::sample`] measures one sample, with
/// no allocation; [`Self::apply`] and [`Self::measure`] whole records. Each sample takes
/// the next normal of each noisy channel's stream, so any mix of calls measures the
/// samples exactly as one call over all of them would.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorNoise {
    settings: SensorNoiseSettings,
    streams: [Gaussian; 3],
}

impl SensorNoise {
    /// Sensors at the start of their streams.
    ///
    /// Errors: `Parameter` naming the first sigma, bias or step out of range.
    pub fn new(settings: &SensorNoiseSettings) -> Result<Self> {
        settings.validate()?;
        Ok(Self {
            settings: *settings,
            streams: Self::streams(settings.seed),
        })
    }

    /// The streams of `x`, `v` and `Phi` for `seed`, in that order from one SplitMix64.
    fn streams(seed: u64) -> [Gaussian; 3] {
        Self::generators(seed).map(Gaussian::new)
    }

    /// The generators of the `x`, `v` and `Phi` noise streams for `seed`.
    pub(crate) fn generators(seed: u64) -> [Xoshiro256PlusPlus; 3] {
        let mut seeder = SplitMix64::new(seed);
        let mut next = || Xoshiro256PlusPlus::from_splitmix(&mut seeder);
        [next(), next(), next()]
    }

    /// The settings these sensors were built with.
    pub fn settings(&self) -> &SensorNoiseSettings {
        &self.settings
    }

    /// Back to the start of the streams: the next samples are measured as after
    /// [`Self::new`].
    pub fn reset(&mut self) {
        self.streams = Self::streams(self.settings.seed);
    }

    /// One sample `(x, v, Phi)` as the sensors measure it.
    #[inline]
    pub fn sample(&mut self, x: f64, v: f64, phi: f64) -> (f64, f64, f64) {
        let s = &self.settings;
        let [nx, nv, nphi] = &mut self.streams;
        (
            s.x.measure(x, nx),
            s.v.measure(v, nv),
            s.phi.measure(phi, nphi),
        )
    }

    /// The records `x`, `v`, `phi` measured sample by sample, as [`Self::sample`] would.
    ///
    /// Errors: `Input` naming `v` or `phi` if its length differs from that of `x`.
    pub fn apply(
        &mut self,
        x: &[f64],
        v: &[f64],
        phi: &[f64],
    ) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        check_lengths("x", x.len(), [("v", v.len()), ("phi", phi.len())])?;
        let mut out = (
            Vec::with_capacity(x.len()),
            Vec::with_capacity(x.len()),
            Vec::with_capacity(x.len()),
        );
        for ((&a, &b), &c) in x.iter().zip(v).zip(phi) {
            let (mx, mv, mphi) = self.sample(a, b, c);
            out.0.push(mx);
            out.1.push(mv);
            out.2.push(mphi);
        }
        Ok(out)
    }

    /// The simulation as sensors sampling every `every`-th step measure it: samples
    /// `0, every, 2 every, ...` of `sim`, each with the next noise of the streams (the
    /// record is decimated, then measured: `measure(sim, 5)` equals `apply` on
    /// `sim.x[::5]`, ...), so that `every = 5` turns a 1 kHz simulation into 200 Hz
    /// measurements. No anti-alias filter: a sensor takes the instantaneous value.
    ///
    /// Errors: `Parameter` naming `every` if it is 0.
    pub fn measure(&mut self, sim: &Simulation, every: usize) -> Result<Measurement> {
        self.measure_signals(&sim.t, &sim.x, &sim.v, &sim.phi, every)
    }

    /// [`Self::measure`] on the signals of a simulation given one by one.
    ///
    /// Errors: `Parameter` naming `every` if it is 0; `Input` naming `x`, `v` or `phi` if
    /// its length differs from that of `t`.
    pub fn measure_signals(
        &mut self,
        t: &[f64],
        x: &[f64],
        v: &[f64],
        phi: &[f64],
        every: usize,
    ) -> Result<Measurement> {
        if every == 0 {
            return Err(Error::Parameter {
                name: "every",
                value: 0.0,
                bound: "an integer >= 1".into(),
            });
        }
        check_lengths(
            "t",
            t.len(),
            [("x", x.len()), ("v", v.len()), ("phi", phi.len())],
        )?;
        let n = t.len().div_ceil(every);
        let mut out = Measurement {
            t: Vec::with_capacity(n),
            x: Vec::with_capacity(n),
            v: Vec::with_capacity(n),
            phi: Vec::with_capacity(n),
        };
        for k in (0..t.len()).step_by(every) {
            let (mx, mv, mphi) = self.sample(x[k], v[k], phi[k]);
            out.t.push(t[k]);
            out.x.push(mx);
            out.v.push(mv);
            out.phi.push(mphi);
        }
        Ok(out)
    }
}

/// `Err(Input)` naming the first of `others` whose length is not that of `reference`.
fn check_lengths<const N: usize>(
    reference: &str,
    len: usize,
    others: [(&'static str, usize); N],
) -> Result<()> {
    match others.into_iter().find(|&(_, other)| other != len) {
        None => Ok(()),
        Some((name, other)) => Err(Error::Input {
            name,
            problem: format!("has length {other}, must match {reference} ({len})"),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantise_rounds_to_the_nearest_multiple_ties_to_even() {
        let quantise = quantise::<f64>;
        assert_eq!(quantise(0.26, 0.5), 0.5);
        assert_eq!(quantise(0.24, 0.5), 0.0);
        assert_eq!(quantise(0.25, 0.5), 0.0); // tie: 0.5 -> 0 (even)
        assert_eq!(quantise(0.75, 0.5), 1.0); // tie: 1.5 -> 2 (even)
        assert_eq!(quantise(-0.75, 0.5), -1.0);
        assert_eq!(quantise(1e300, 1e-300), 1e300); // beyond 2^52 steps: unchanged
        assert!(quantise(f64::NAN, 0.1).is_nan());
        assert_eq!(quantise(f64::INFINITY, 0.1), f64::INFINITY);
    }

    #[test]
    fn every_bound_is_named() {
        type Spoil = fn(&mut SensorNoiseSettings);
        let cases: &[(&str, Spoil)] = &[
            ("`x` = -1", |s| s.x.sigma = -1.0),
            ("`v` = NaN", |s| s.v.sigma = f64::NAN),
            ("`phi` = inf", |s| s.phi.sigma = f64::INFINITY),
            ("`x_bias` = inf", |s| s.x.bias = f64::INFINITY),
            ("`v_bias` = NaN", |s| s.v.bias = f64::NAN),
            ("`phi_bias` = -inf", |s| s.phi.bias = f64::NEG_INFINITY),
            ("`x_step` = -0.001", |s| s.x.step = -1e-3),
            ("`v_step` = NaN", |s| s.v.step = f64::NAN),
            ("`phi_step` = inf", |s| s.phi.step = f64::INFINITY),
        ];
        for (fragment, spoil) in cases {
            let mut s = SensorNoiseSettings::white(1e-4, 1e-3, 1e3, 0);
            spoil(&mut s);
            let msg = SensorNoise::new(&s).unwrap_err().to_string();
            assert!(msg.contains(fragment), "{msg} should contain {fragment}");
        }
    }
}
