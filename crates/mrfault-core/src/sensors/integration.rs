//! What the two sets that integrate the relative acceleration (`building`,
//! `accelerometers`) share: the integrated `[x_hat, v_hat]`, the relative acceleration
//! `a_rel = a_base - a_ground` held over a dropout, and the check of a decoded state.

use serde::{Deserialize, Serialize};

use crate::sensors::base_shear::BaseShear;
use crate::sensors::front_end::{all_finite, Channels};

/// The integrator's state. Serialised as its three fields in order, where the two front
/// ends held them before (the checkpoint's bytes are unchanged).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub(crate) struct Integration {
    /// `[x_hat, v_hat]`.
    pub(crate) state: [f64; 2],
    /// The last finite `a_rel`.
    pub(crate) a_prev: f64,
    /// Whether the first good sample has come.
    pub(crate) started: bool,
}

impl Integration {
    /// This sample's `a_rel`, the last finite one held where it is not finite, and
    /// whether every acceleration the set reads (`a_rel` and the first `floors` floors)
    /// is finite (else the sample is a dropout).
    #[inline(always)]
    pub(crate) fn relative_acceleration(&self, c: &Channels, floors: usize) -> (f64, bool) {
        let a_rel = c.a_base - c.a_ground;
        let finite = a_rel.is_finite() && all_finite(&c.a_floors[..floors]);
        let held = if a_rel.is_finite() {
            a_rel
        } else {
            self.a_prev
        };
        (held, finite)
    }

    /// Whether a front end at step `own_dt` with `shear` and this state, decoded from a
    /// checkpoint, fits a monitor at `dt` and is a state it can reach.
    pub(crate) fn is_consistent(&self, own_dt: f64, shear: &BaseShear, dt: f64) -> bool {
        own_dt == dt
            && shear.is_consistent()
            && self.state.iter().all(|v| v.is_finite())
            && self.a_prev.is_finite()
    }
}
