//! A [`Monitor`] behind a sensor front end: channels in, decisions out, one sample at a
//! time and no allocation. The decision on a sample comes `lag + lookahead` samples
//! after it.

use crate::decision::glr::GlrTest;
use crate::decision::monitor::{Monitor, MonitorStep};
use crate::decision::sequential::SequentialTest;
use crate::detector::healthy::BoucWenHealthyModel;
use crate::detector::observer::LyapunovObserver;
use crate::detector::spline::CubicSplineDifferentiator;
use crate::error::Result;
use crate::sensors::front_end::{Channels, FrontEnd};
use crate::sensors::offline::ChannelColumns;
use crate::sensors::sets::SensorFrontEnd;
use crate::stages::DecisionStage;

/// A block of `n` samples' channels through a streaming `front` (not reset: it goes on
/// from the samples it holds), as `n` calls of [`FrontEnd::push`]: the observer's samples
/// it makes are written to the start of `x, v, phi` (each at least `n` long), and their
/// number returned (fewer than `n` while its look-ahead fills). Nothing is allocated, so
/// a monitor's `update_many` costs one set of buffers per block, none per sample.
///
/// Errors: `Input` naming a column whose length is not `n` (`n x floors` for `a_floors`),
/// before any sample is taken in.
pub fn push_block(
    front: &mut SensorFrontEnd,
    columns: &ChannelColumns<'_>,
    n: usize,
    [x, v, phi]: [&mut [f64]; 3],
) -> Result<usize> {
    let floors = front.floors();
    columns.check(n, floors)?;
    let mut made = 0;
    for i in 0..n {
        if let Some(s) = front.push(&columns.at(i, floors)) {
            (x[made], v[made], phi[made]) = (s.x, s.v, s.phi);
            made += 1;
        }
    }
    Ok(made)
}

/// The paper's detector with the decision stage `Dc`: what a sensor-set monitor feeds
/// (the sequential test by default, or the GLR).
pub type PaperMonitor<Dc = SequentialTest> =
    Monitor<LyapunovObserver, BoucWenHealthyModel, CubicSplineDifferentiator, Dc>;

/// Front end + monitor, generic over the monitor's decision stage (checkpoint kind 4
/// with the sequential test, 7 with the GLR).
#[derive(Debug, Clone, PartialEq)]
pub struct SensorMonitor<F = SensorFrontEnd, Dc = SequentialTest> {
    /// The front end.
    pub front: F,
    /// The monitor it feeds.
    pub monitor: PaperMonitor<Dc>,
}

impl<F: FrontEnd, Dc: DecisionStage> SensorMonitor<F, Dc> {
    /// `monitor` fed by `front`.
    pub fn new(front: F, monitor: PaperMonitor<Dc>) -> Self {
        Self { front, monitor }
    }

    /// Samples between an input and its decision.
    pub fn lag(&self) -> usize {
        self.monitor.lag() + self.front.lookahead()
    }

    /// Takes in one sample's channels; returns what is decided about the sample
    /// `lag()` back, or `None` while warming up. Errors as [`Monitor::update`].
    #[inline(always)]
    pub fn update(&mut self, channels: &Channels) -> Result<Option<MonitorStep>> {
        match self.front.push(channels) {
            Some(sample) => self.monitor.update(sample),
            None => Ok(None),
        }
    }

    /// Back to the freshly constructed state.
    pub fn reset(&mut self) {
        self.front.reset();
        self.monitor.reset();
    }
}

impl<F: FrontEnd> SensorMonitor<F, GlrTest> {
    /// Starts a new record (the next earthquake): the front end as freshly built, the
    /// monitor's [`Monitor::start_record`] (the GLR's learned baseline kept).
    pub fn start_record(&mut self) {
        self.front.reset();
        self.monitor.start_record();
    }
}
