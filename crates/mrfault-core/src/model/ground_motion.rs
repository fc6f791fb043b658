//! A ground-acceleration record sampled at a uniform step.

use crate::error::{check_finite, check_param, Error, Result};

/// A uniformly sampled ground acceleration `a_g` [m/s^2], `accel[k]` at `t = k dt`.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundMotion {
    accel: Vec<f64>,
    dt: f64,
    /// `1 / dt`, so that interpolation multiplies instead of dividing.
    inv_dt: f64,
    name: String,
}

/// How far past the last sample [in samples] a time still counts as the last sample: a few
/// ulps of `duration / dt` for records of up to 10^7 samples.
const END_SLACK: f64 = 1e-6;

impl GroundMotion {
    /// A record from its samples [m/s^2] and step [s]; non-empty, finite, `dt > 0`.
    pub fn new(accel: Vec<f64>, dt: f64, name: impl Into<String>) -> Result<Self> {
        if accel.is_empty() {
            return Err(Error::Input {
                name: "accel",
                problem: "is empty, must hold at least one sample".into(),
            });
        }
        check_finite("accel", &accel)?;
        check_param("dt", dt, |v| v > 0.0, "> 0")?;
        Ok(Self {
            accel,
            dt,
            inv_dt: 1.0 / dt,
            name: name.into(),
        })
    }

    /// The samples [m/s^2].
    pub fn accel(&self) -> &[f64] {
        &self.accel
    }

    /// The sampling step [s].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// A label for plots and tables.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Time of the last sample, `(len - 1) dt` [s].
    pub fn duration(&self) -> f64 {
        (self.accel.len() - 1) as f64 * self.dt
    }

    /// `a_g(t)` interpolated linearly between samples; zero before the record starts and
    /// after it ends (the ground is at rest outside the record).
    #[inline]
    pub fn accel_at(&self, t: f64) -> f64 {
        let position = t * self.inv_dt;
        if !(position >= 0.0) {
            return 0.0;
        }
        let k = position as usize; // floor, as position >= 0
        let last = self.accel.len() - 1;
        if k >= last {
            // `t = duration` may land a rounding error past the last sample: it is still the
            // last sample, not the silence after the record.
            return if position <= last as f64 + END_SLACK {
                self.accel[last]
            } else {
                0.0
            };
        }
        let frac = position - k as f64;
        self.accel[k] + frac * (self.accel[k + 1] - self.accel[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_linearly_and_is_zero_outside() {
        let gm = GroundMotion::new(vec![0.0, 2.0, -2.0], 0.5, "tri").unwrap();
        assert_eq!(gm.accel_at(0.25), 1.0);
        assert_eq!(gm.accel_at(0.75), 0.0);
        assert_eq!(gm.accel_at(1.0), -2.0);
        assert_eq!(gm.accel_at(1.01), 0.0);
        assert_eq!(gm.accel_at(-0.1), 0.0);
        assert_eq!(gm.duration(), 1.0);
        // The end of a record that dt does not divide exactly is still its last sample.
        let gm = GroundMotion::new(vec![1.0; 5372], 0.01, "El Centro's length").unwrap();
        assert_eq!(gm.accel_at(gm.duration()), 1.0);
        assert_eq!(gm.accel_at(53_710.0 * 1e-3), 1.0);
    }

    #[test]
    fn rejects_bad_records() {
        assert!(GroundMotion::new(vec![], 0.01, "")
            .unwrap_err()
            .to_string()
            .contains("`accel`"));
        assert!(GroundMotion::new(vec![0.0, f64::NAN], 0.01, "")
            .unwrap_err()
            .to_string()
            .contains("element 1"));
        assert!(GroundMotion::new(vec![0.0], 0.0, "")
            .unwrap_err()
            .to_string()
            .contains("`dt`"));
    }
}
