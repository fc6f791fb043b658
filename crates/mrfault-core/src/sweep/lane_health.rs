//! Whether each lane of the sweep kernel stayed finite and within its bounds over a pass.

use crate::lane::{F64x8, Real, LANES};

/// Two running values per lane, so that the checks are vector arithmetic, not a branch
/// per lane and signal. `x - x` is 0 for a finite `x` and NaN otherwise, and a NaN stays
/// NaN under `+`; `|x| - bound` is positive exactly when `|x| > bound` (IEEE subtraction
/// of two distinct finite numbers is never 0). A pass runs to its end whatever it finds,
/// so checking once at the end flags the same lanes as checking every sample.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct LaneHealth {
    /// Sum of `x - x` over every checked signal: 0 while all were finite.
    nan_probe: F64x8,
    /// Largest `|x| - bound` seen, from 0: positive once a signal left its bound.
    excess: F64x8,
}

impl LaneHealth {
    /// Notes whether every signal of `signals` is finite in each lane.
    #[inline(always)]
    #[allow(clippy::eq_op)] // `x - x` is the probe: 0, or NaN for a NaN or an infinity
    pub(crate) fn require_finite<const N: usize>(&mut self, signals: &[F64x8; N]) {
        for &x in signals {
            self.nan_probe = self.nan_probe + (x - x);
        }
    }

    /// Notes whether `|x| <= bound` in each lane (for a signal also given to
    /// [`Self::require_finite`], which catches a NaN that `max` would pass over).
    #[inline(always)]
    pub(crate) fn require_bounded(&mut self, x: F64x8, bound: F64x8) {
        self.excess = self.excess.max(x.abs() - bound);
    }

    /// The lanes that failed a check.
    pub(crate) fn flagged(&self) -> [bool; LANES] {
        std::array::from_fn(|l| self.nan_probe[l] != 0.0 || self.excess[l] > 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_health_flags_exactly_the_failing_lanes() {
        // Lane 1 a NaN, lane 2 an infinity, lane 3 just past its bound, lane 4 exactly
        // on it; the scalar checks `is_finite` and `|x| <= bound` flag lanes 1-3.
        let bound = F64x8::splat(1.0);
        let mut x = F64x8::splat(0.5);
        x[1] = f64::NAN;
        x[2] = f64::NEG_INFINITY;
        x[3] = -(1.0 + f64::EPSILON);
        x[4] = 1.0;
        let mut health = LaneHealth::default();
        health.require_finite(&[F64x8::splat(0.0), x]);
        health.require_bounded(x, bound);
        // Later finite samples do not clear a flag.
        health.require_finite(&[F64x8::splat(0.25)]);
        health.require_bounded(F64x8::splat(0.25), bound);
        let want: [bool; LANES] =
            std::array::from_fn(|l| !(x[l].is_finite() && x[l].abs() <= bound[l]));
        assert_eq!(health.flagged(), want);
        assert_eq!(&want[..5], &[false, true, true, true, false]);
    }
}
