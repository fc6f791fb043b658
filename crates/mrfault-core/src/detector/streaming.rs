//! The streaming detector for data-acquisition loops: one sample in, the residual of the
//! sample `lag` steps back out, with no allocation after construction.

use crate::detector::healthy::BoucWenHealthyModel;
use crate::detector::input_window::InputWindow;
use crate::detector::observer::LyapunovObserver;
use crate::detector::pipeline::{Pipeline, SampleSignals};
use crate::detector::spline::CubicSplineDifferentiator;
pub use crate::detector::spline::{DEFAULT_LAG, MAX_LAG, MIN_LAG};
use crate::error::{Error, Result};
use crate::model::params::{check_dt, DetectorGains, IsolatorParams};
use crate::sample::Sample;
use crate::stages::{Differentiator, DisturbanceObserver, HealthyModel};

/// What the detector says about one sample, `lag` samples after it arrived.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectorOutput {
    /// Index of the sample described (0 for the first sample received).
    pub index: u64,
    /// Its time [s] from the first sample, `index dt`.
    pub time: f64,
    /// Residual `r = K (w_hat' - w_h')` [1/s], eq (16).
    pub residual: f64,
    /// Whether the differentiator's window `[i - lag, i + lag]` was free of dropouts.
    pub valid: bool,
    /// Slope of `w_hat` from the differentiator [1/s].
    pub w_hat_dot: f64,
    /// The observer's and healthy model's signals at the sample.
    pub signals: SampleSignals,
    /// The sample as the pipeline took it in (after dropout repair).
    pub input: Sample,
}

/// Streaming fault detector: observer + healthy model + differentiator residual,
/// `r = K (w_hat' - w_h')` (eq 16), generic over its stages; the defaults are the paper's.
///
/// `step` returns `None` for the first `lag` samples and then, at every sample `k`, the
/// residual of sample `i = k - lag`. The derivative at `i` needs `w_hat` up to `i + lag`;
/// for `i >= lag` it is the differentiator's streaming form, for the first `lag` samples its
/// start-of-record form, exactly as the offline [`crate::offline::detect`] treats the start of a
/// record. The two agree once aligned (to `O(rho^lag)` for the spline).
///
/// Since the residual of sample `i` waits for sample `i + lag` anyway, the observer and
/// the healthy model run `lag` samples behind the input at no extra latency; the samples in
/// between wait in a small ring ([`crate::detector::input_window`]), where dropouts are repaired.
/// Residuals whose window contains a repaired sample are flagged
/// ([`Detector::last_output_valid`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Detector<O = LyapunovObserver, H = BoucWenHealthyModel, Df = CubicSplineDifferentiator> {
    params: IsolatorParams,
    gains: DetectorGains,
    pipeline: Pipeline<O, H>,
    differentiator: Df,
    window: InputWindow,
    /// Boxed: it is rare, and inline it would cost 40 bytes of every detector.
    diverged: Option<Box<Error>>,
}

impl Detector {
    /// The paper's detector for samples `dt` [s] apart and a lag in `MIN_LAG..=MAX_LAG`.
    pub fn new(
        params: &IsolatorParams,
        gains: &DetectorGains,
        dt: f64,
        lag: usize,
    ) -> Result<Self> {
        params.validate()?;
        gains.validate()?;
        check_dt(dt)?;
        let differentiator = CubicSplineDifferentiator::new(dt, lag)?;
        Detector::with_stages(
            params,
            gains,
            dt,
            LyapunovObserver::new(params, gains),
            BoucWenHealthyModel::new(params),
            differentiator,
        )
    }
}

impl<O: DisturbanceObserver, H: HealthyModel, Df: Differentiator> Detector<O, H, Df> {
    /// A detector of the given stages for the structure `params` (its `c` sets the
    /// observer's first force, its `D` the decision's regressors) and residual weight
    /// `gains.k_residual`. The stages must have been built for the same `dt`.
    pub fn with_stages(
        params: &IsolatorParams,
        gains: &DetectorGains,
        dt: f64,
        observer: O,
        healthy: H,
        differentiator: Df,
    ) -> Result<Self> {
        params.validate()?;
        gains.validate()?;
        check_dt(dt)?;
        Pipeline::<O, H>::substeps_for(observer.fastest_rate(), dt)?;
        let lag = differentiator.lag();
        if !(1..=MAX_LAG).contains(&lag) {
            return Err(Error::Parameter {
                name: "lag",
                value: lag as f64,
                bound: format!("an integer in [1, {MAX_LAG}] (the differentiator's lag)"),
            });
        }
        Ok(Self {
            params: *params,
            gains: *gains,
            pipeline: Pipeline::new(observer, healthy, dt),
            differentiator,
            window: InputWindow::new(),
            diverged: None,
        })
    }

    /// RK4 steps the observer and healthy model take per sampling interval (1 for the
    /// paper's gains at 1 kHz; see [`crate::detector::pipeline`]).
    pub fn substeps(&self) -> u32 {
        self.pipeline.substeps()
    }

    /// The differentiator.
    pub fn differentiator(&self) -> &Df {
        &self.differentiator
    }

    /// Samples between an input and its residual.
    pub fn lag(&self) -> usize {
        self.differentiator.lag()
    }

    /// The sampling step [s].
    pub fn dt(&self) -> f64 {
        self.pipeline.dt()
    }

    /// The parameters it was built with.
    pub fn params(&self) -> &IsolatorParams {
        &self.params
    }

    /// The gains it was built with.
    pub fn gains(&self) -> &DetectorGains {
        &self.gains
    }

    /// Samples taken in since construction or the last [`Detector::reset`].
    pub fn samples_seen(&self) -> u64 {
        self.window.received()
    }

    /// Samples that arrived with a non-finite value (dropouts).
    pub fn dropped_samples(&self) -> u64 {
        self.window.dropped()
    }

    /// Whether the last residual returned came from a differentiator window free of
    /// dropouts. `false` before the first residual.
    pub fn last_output_valid(&self) -> bool {
        // Derived rather than stored: the window knows its dropouts.
        self.last_index()
            .is_some_and(|i| self.window.window_is_clean(i, self.lag()))
    }

    /// Index of the sample of the last residual, if any.
    #[inline]
    fn last_index(&self) -> Option<usize> {
        let consumed = self.window.received().saturating_sub(self.lag() as u64);
        let failed = u64::from(self.diverged_at().is_some());
        consumed.checked_sub(1 + failed).map(|i| i as usize)
    }

    /// The observer's and healthy model's signals at the sample of the last residual; all
    /// zero before it. Recomputed from the state rather than stored (64 bytes less per
    /// detector), bit-identical to what the step computed.
    pub fn last_signals(&self) -> SampleSignals {
        self.last_index().map_or_else(SampleSignals::default, |i| {
            let y = self.window.sample(i);
            self.pipeline.signals_at(&y, self.pipeline.w_hat_of(&y))
        })
    }

    /// The sample of the last residual as the pipeline took it in (after dropout repair).
    pub fn last_input(&self) -> Sample {
        self.last_index()
            .map_or_else(Sample::default, |i| self.window.sample(i))
    }

    /// The time [s] (from the first sample) at which the detector diverged, if it has.
    pub fn diverged_at(&self) -> Option<f64> {
        match self.diverged.as_deref() {
            Some(Error::Diverged { time, .. }) => Some(*time),
            _ => None,
        }
    }

    /// Back to the freshly constructed state.
    pub fn reset(&mut self) {
        self.pipeline.reset();
        self.window.reset();
        self.diverged = None;
    }

    /// Takes in one passive sample `(x [m], v [m/s], Phi [N])`; returns the residual of
    /// the sample `lag` steps back, or `None` while fewer than `lag + 1` samples have been
    /// seen. A sample with a non-finite value is a dropout ([`crate::detector::input_window`]).
    ///
    /// Errors: `Diverged` when the detector's states leave their bounds (every later call
    /// repeats that error until [`Detector::reset`]).
    #[inline]
    pub fn step(&mut self, x: f64, v: f64, phi: f64) -> Result<Option<f64>> {
        Ok(self
            .advance(Sample::passive(x, v, phi))?
            .map(|o| o.residual))
    }

    /// Takes in one sample `(x, v, Phi, u)`; returns everything known about the sample
    /// `lag` steps back, or `None` while warming up. Errors as [`Detector::step`].
    #[inline(always)]
    pub fn advance(&mut self, sample: Sample) -> Result<Option<DetectorOutput>> {
        if let Some(e) = &self.diverged {
            return Err(e.as_ref().clone());
        }
        let lag = self.lag();
        let k = self.window.push(sample, self.pipeline.isolator(), lag);
        if k < lag {
            return Ok(None);
        }
        // The pipeline takes in sample i, whose residual is due now.
        let i = k - lag;
        let input = self.window.sample(i);
        let previous = if i == 0 {
            Sample::default()
        } else {
            self.window.sample(i - 1)
        };
        let signals = match self.pipeline.advance(i as u64, &previous, input) {
            Ok(s) => s,
            Err(e) => {
                self.diverged = Some(Box::new(e.clone()));
                return Err(e);
            }
        };
        let w_hat_dot = if i >= lag {
            self.differentiator
                .slope_in_window(self.window.window(i, lag))
        } else {
            self.differentiator
                .slope_near_start(self.window.head(k + 1), i)
        };
        let valid = self.window.window_is_clean(i, lag);
        let r = self.gains.k_residual * (w_hat_dot - signals.w_h_dot); // (16)
        if !r.is_finite() {
            // Finite inputs so large that f64 arithmetic overflows: as good as divergence.
            let e = Error::Diverged {
                time: i as f64 * self.dt(),
                reason: format!(
                    "the residual overflowed ({r}): inputs near sample {i} are too large"
                ),
            };
            self.diverged = Some(Box::new(e.clone()));
            return Err(e);
        }
        Ok(Some(DetectorOutput {
            index: i as u64,
            time: i as f64 * self.dt(),
            residual: r,
            valid,
            w_hat_dot,
            signals,
            input,
        }))
    }

    /// Feeds a block; `out[j]` gets the residual of input `j - lag` (NaN while warming up)
    /// and, if given, `valid[j]` its [`Detector::last_output_valid`] flag (false while
    /// warming up). Stops at the first error, with the outputs filled before the failing
    /// sample.
    pub fn step_many(
        &mut self,
        x: &[f64],
        v: &[f64],
        phi: &[f64],
        out: &mut [f64],
        mut valid: Option<&mut [bool]>,
    ) -> Result<()> {
        let n = x.len();
        let valid_len = valid.as_ref().map_or(n, |m| m.len());
        let lengths = [
            ("v", v.len()),
            ("phi", phi.len()),
            ("out", out.len()),
            ("valid", valid_len),
        ];
        for (name, len) in lengths {
            if len != n {
                return Err(Error::Input {
                    name,
                    problem: format!("has length {len}, must match x ({n})"),
                });
            }
        }
        for j in 0..n {
            let output = self.advance(Sample::passive(x[j], v[j], phi[j]))?;
            out[j] = output.map_or(f64::NAN, |o| o.residual);
            if let Some(m) = valid.as_deref_mut() {
                m[j] = output.is_some_and(|o| o.valid);
            }
        }
        Ok(())
    }

    /// The decision stage's context: this detector's `dt`, `K` and `D`.
    pub fn decision_context(&self) -> crate::stages::DecisionContext {
        crate::stages::DecisionContext {
            dt: self.dt(),
            k_residual: self.gains.k_residual,
            d: self.params.d,
            params: self.params,
        }
    }

    pub(crate) fn parts(&self) -> DetectorParts<'_, O, H> {
        DetectorParts {
            pipeline: &self.pipeline,
            window: &self.window,
            diverged_at: self.diverged_at(),
        }
    }

    pub(crate) fn parts_mut(&mut self) -> DetectorPartsMut<'_, O, H> {
        DetectorPartsMut {
            pipeline: &mut self.pipeline,
            window: &mut self.window,
            diverged: &mut self.diverged,
        }
    }
}

/// Read access to the evolving parts, for checkpoints.
pub(crate) struct DetectorParts<'a, O, H> {
    pub(crate) pipeline: &'a Pipeline<O, H>,
    pub(crate) window: &'a InputWindow,
    pub(crate) diverged_at: Option<f64>,
}

/// Write access to the evolving parts, for checkpoints.
pub(crate) struct DetectorPartsMut<'a, O, H> {
    pub(crate) pipeline: &'a mut Pipeline<O, H>,
    pub(crate) window: &'a mut InputWindow,
    pub(crate) diverged: &'a mut Option<Box<Error>>,
}
