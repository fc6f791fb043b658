//! The paper's sensor set `x, v, Phi`: passed through unchanged, bit for bit.

use crate::sample::Sample;
use crate::sensors::front_end::{Channels, FrontEnd};
use serde::{Deserialize, Serialize};

/// The identity front end.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PaperFrontEnd;

impl FrontEnd for PaperFrontEnd {
    fn lookahead(&self) -> usize {
        0
    }

    #[inline(always)]
    fn push(&mut self, c: &Channels) -> Option<Sample> {
        Some(Sample::passive(c.x, c.v, c.phi))
    }

    fn drain(&mut self) -> Option<Sample> {
        None
    }

    fn reset(&mut self) {}
}
