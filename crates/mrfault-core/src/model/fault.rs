//! Fault injection, eqs (7)-(8): a time profile `dA(t)` entering the Bouc-Wen rate as a
//! stiffness fault `dA v / D` or a damping fault `dA v' / D`.

use crate::error::{check_finite, check_param, Error, Result};

/// Which term the fault adds to `w'`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FaultKind {
    /// `Delta = dA v / D`, eq (7): `A -> A + dA`, e.g. MR-fluid leakage.
    Stiffness,
    /// `Delta = dA v' / D`, eq (8): adds a viscous term `(1 - alpha0) kappa dA v` to `Phi`.
    Damping,
    /// The MR damper's coil or current driver fails: the driver's input is 0 V whatever
    /// is commanded (the profile's size is 0). Acts only on a plant with a damper.
    Coil,
    /// The driver's input is stuck at a level [V] (the profile's size), whatever is
    /// commanded. Acts only on a plant with a damper.
    StuckVoltage,
}

/// The fault size `dA(t)` over time.
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    /// `dA = delta_a` on `[start, end)`, zero elsewhere (`end` may be `+inf`).
    Step {
        /// Size of the step [-].
        delta_a: f64,
        /// Onset [s].
        start: f64,
        /// End [s], exclusive.
        end: f64,
    },
    /// Linear interpolation through `(t[i], delta_a[i])`, held constant beyond both ends
    /// (as `numpy.interp`).
    PiecewiseLinear {
        /// Knot times [s], strictly increasing.
        t: Vec<f64>,
        /// Fault size at the knots [-].
        delta_a: Vec<f64>,
    },
}

impl Profile {
    /// `dA(t)` (NaN for a NaN time on a piecewise-linear profile; a step is zero there).
    ///
    /// Inlined into the plant's step loop: a step profile is two comparisons there; the
    /// piecewise-linear search stays out of line ([`Profile::interpolate`]).
    #[inline(always)]
    pub fn at(&self, time: f64) -> f64 {
        match self {
            Profile::Step {
                delta_a,
                start,
                end,
            } => {
                if time >= *start && time < *end {
                    *delta_a
                } else {
                    0.0
                }
            }
            Profile::PiecewiseLinear { t, delta_a } => Self::interpolate(t, delta_a, time),
        }
    }

    /// `numpy.interp(time, t, delta_a)` over knots that are non-empty and increasing.
    #[inline(never)]
    fn interpolate(t: &[f64], delta_a: &[f64], time: f64) -> f64 {
        if time.is_nan() {
            return f64::NAN; // no knot to interpolate from; callers pass finite times
        }
        let last = t.len() - 1;
        if time <= t[0] {
            return delta_a[0];
        }
        if time >= t[last] {
            return delta_a[last];
        }
        // First knot strictly after `time`; 1 <= i <= last here.
        let i = t.partition_point(|&tk| tk <= time);
        let frac = (time - t[i - 1]) / (t[i] - t[i - 1]);
        delta_a[i - 1] + frac * (delta_a[i] - delta_a[i - 1])
    }

    /// `dA` just before `time`, the limit from the left: the value an RK4 step that ends
    /// at `time` must see at its end stage. It differs from [`Profile::at`] only at a
    /// step's `start` (zero here) and `end` (`delta_a` here); a piecewise-linear profile is
    /// continuous, and both agree.
    #[inline(always)]
    pub fn before(&self, time: f64) -> f64 {
        match self {
            Profile::Step {
                delta_a,
                start,
                end,
            } => {
                if time > *start && time <= *end {
                    *delta_a
                } else {
                    0.0
                }
            }
            Profile::PiecewiseLinear { .. } => self.at(time),
        }
    }

    /// Largest `|dA|` the profile reaches.
    pub fn max_abs(&self) -> f64 {
        self.max().abs().max(self.min().abs())
    }

    /// Largest `dA` the profile reaches.
    pub fn max(&self) -> f64 {
        match self {
            Profile::Step { delta_a, .. } => delta_a.max(0.0),
            Profile::PiecewiseLinear { delta_a, .. } => {
                delta_a.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            }
        }
    }

    /// Smallest `dA` the profile reaches.
    pub fn min(&self) -> f64 {
        match self {
            Profile::Step { delta_a, .. } => delta_a.min(0.0),
            Profile::PiecewiseLinear { delta_a, .. } => {
                delta_a.iter().copied().fold(f64::INFINITY, f64::min)
            }
        }
    }
}

/// A fault of one kind with its time profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Fault {
    /// Which term of `w'` it perturbs.
    pub kind: FaultKind,
    /// `dA(t)`.
    pub profile: Profile,
}

impl Fault {
    /// A step fault `dA = delta_a` on `[start, end)`.
    pub fn step(kind: FaultKind, delta_a: f64, start: f64, end: f64) -> Result<Self> {
        check_param("delta_a", delta_a, |_| true, "a real number")?;
        check_param("start", start, |_| true, "a time [s]")?;
        if !(end > start) {
            return Err(Error::Parameter {
                name: "end",
                value: end,
                bound: format!("> start = {start}"),
            });
        }
        Ok(Self {
            kind,
            profile: Profile::Step {
                delta_a,
                start,
                end,
            },
        })
    }

    /// A piecewise-linear fault profile through `(t[i], delta_a[i])`.
    pub fn piecewise_linear(kind: FaultKind, t: Vec<f64>, delta_a: Vec<f64>) -> Result<Self> {
        if t.is_empty() {
            return Err(Error::Input {
                name: "profile t",
                problem: "is empty, must hold at least one knot".into(),
            });
        }
        if t.len() != delta_a.len() {
            return Err(Error::Input {
                name: "profile delta_a",
                problem: format!(
                    "has length {}, must match profile t ({})",
                    delta_a.len(),
                    t.len()
                ),
            });
        }
        check_finite("profile t", &t)?;
        check_finite("profile delta_a", &delta_a)?;
        if let Some(i) = t.windows(2).position(|w| !(w[1] > w[0])) {
            return Err(Error::Input {
                name: "profile t",
                problem: format!(
                    "must be strictly increasing, but t[{}] = {} <= t[{i}] = {}",
                    i + 1,
                    t[i + 1],
                    t[i]
                ),
            });
        }
        Ok(Self {
            kind,
            profile: Profile::PiecewiseLinear { t, delta_a },
        })
    }

    /// `dA` split into the stiffness and damping parts at `time`: exactly one is non-zero,
    /// so the plant's right-hand side needs no branch on the kind.
    #[inline]
    pub(crate) fn split_at(&self, time: f64) -> (f64, f64) {
        self.split(self.profile.at(time))
    }

    /// [`Fault::split_at`] with the limit from the left, [`Profile::before`].
    #[inline]
    pub(crate) fn split_before(&self, time: f64) -> (f64, f64) {
        self.split(self.profile.before(time))
    }

    #[inline]
    fn split(&self, da: f64) -> (f64, f64) {
        match self.kind {
            FaultKind::Stiffness => (da, 0.0),
            FaultKind::Damping => (0.0, da),
            FaultKind::Coil | FaultKind::StuckVoltage => (0.0, 0.0),
        }
    }

    /// A coil or stuck-voltage fault [`FaultKind::Coil`], [`FaultKind::StuckVoltage`] on
    /// `[start, end)`: the driver's input replaced by `level` [V] (0 for a coil).
    pub fn voltage(kind: FaultKind, level: f64, start: f64, end: f64) -> Result<Self> {
        debug_assert!(matches!(kind, FaultKind::Coil | FaultKind::StuckVoltage));
        check_param("level", level, |v| v >= 0.0, ">= 0 [V]")?;
        Self::step(kind, level, start, end)
    }

    /// Whether it acts on the damper's voltage rather than on the Bouc-Wen rate.
    pub fn is_voltage_fault(&self) -> bool {
        matches!(self.kind, FaultKind::Coil | FaultKind::StuckVoltage)
    }

    /// The driver input that a voltage fault imposes at `time`, if it is one and acts.
    #[inline]
    pub fn voltage_override_at(&self, time: f64) -> Option<f64> {
        if !self.is_voltage_fault() {
            return None;
        }
        match &self.profile {
            Profile::Step {
                delta_a,
                start,
                end,
            } => (time >= *start && time < *end).then_some(*delta_a),
            Profile::PiecewiseLinear { .. } => Some(self.profile.at(time)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_is_half_open() {
        let f = Fault::step(FaultKind::Stiffness, -0.2, 10.0, 20.0).unwrap();
        assert_eq!(f.profile.at(9.999), 0.0);
        assert_eq!(f.profile.at(10.0), -0.2);
        assert_eq!(f.profile.at(19.999), -0.2);
        assert_eq!(f.profile.at(20.0), 0.0);
        // The limit from the left, for a step ending at that time.
        assert_eq!(f.profile.before(10.0), 0.0);
        assert_eq!(f.profile.before(10.001), -0.2);
        assert_eq!(f.profile.before(20.0), -0.2);
        assert_eq!(f.profile.before(20.001), 0.0);
        assert_eq!(f.profile.max_abs(), 0.2);
    }

    #[test]
    fn piecewise_linear_interpolates_and_holds() {
        let f = Fault::piecewise_linear(
            FaultKind::Damping,
            vec![0.0, 1.0, 3.0],
            vec![0.0, 1.0, -1.0],
        )
        .unwrap();
        assert_eq!(f.profile.at(-1.0), 0.0);
        assert_eq!(f.profile.at(0.5), 0.5);
        assert_eq!(f.profile.at(1.0), 1.0);
        assert_eq!(f.profile.at(2.0), 0.0);
        assert_eq!(f.profile.at(5.0), -1.0);
        assert_eq!((f.profile.min(), f.profile.max()), (-1.0, 1.0));
        assert!(f.profile.at(f64::NAN).is_nan());
    }

    #[test]
    fn bad_profiles_are_named() {
        let e = Fault::step(FaultKind::Stiffness, 0.1, 5.0, 5.0).unwrap_err();
        assert!(e.to_string().contains("`end`"));
        let e = Fault::piecewise_linear(FaultKind::Stiffness, vec![0.0, 0.0], vec![0.0, 1.0])
            .unwrap_err();
        assert!(e.to_string().contains("strictly increasing"));
        let e =
            Fault::piecewise_linear(FaultKind::Stiffness, vec![0.0], vec![0.0, 1.0]).unwrap_err();
        assert!(e.to_string().contains("length"));
    }
}
