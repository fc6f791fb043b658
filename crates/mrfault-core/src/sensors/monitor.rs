//! A [`Monitor`] behind a sensor front end: channels in, decisions out, one sample at a
//! time and no allocation. The decision on a sample comes `lag + lookahead` samples
//! after it.

use crate::decision::monitor::{Monitor, MonitorStep};
use crate::error::Result;
use crate::sensors::front_end::{Channels, FrontEnd};
use crate::sensors::sets::SensorFrontEnd;

/// Front end + monitor.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorMonitor<F = SensorFrontEnd> {
    /// The front end.
    pub front: F,
    /// The monitor it feeds.
    pub monitor: Monitor,
}

impl<F: FrontEnd> SensorMonitor<F> {
    /// `monitor` fed by `front`.
    pub fn new(front: F, monitor: Monitor) -> Self {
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
