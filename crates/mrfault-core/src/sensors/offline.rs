//! A whole record of channels through a front end: the streaming front end sample by
//! sample (its last `lookahead` samples from windows cut at the record's end), except
//! the accelerometer set, whose offline form integrates with a baseline correction over
//! the whole record ([`baseline_corrected`]).

use crate::error::{Error, Result};
use crate::sensors::accelerometers::baseline_corrected;
use crate::sensors::front_end::{Channels, FrontEnd};
use crate::sensors::sets::SensorFrontEnd;

/// The recorded channels, each `None` or of the record's length (`a_floors` row-major,
/// `len x floors`).
#[derive(Debug, Clone, Copy, Default)]
pub struct ChannelColumns<'a> {
    /// Displacement [m].
    pub x: Option<&'a [f64]>,
    /// Velocity [m/s].
    pub v: Option<&'a [f64]>,
    /// Restoring force [N].
    pub phi: Option<&'a [f64]>,
    /// Base slab acceleration [m/s^2].
    pub a_base: Option<&'a [f64]>,
    /// Ground acceleration [m/s^2].
    pub a_ground: Option<&'a [f64]>,
    /// Floor accelerations [m/s^2], row `i` the floors at sample `i`.
    pub a_floors: Option<&'a [f64]>,
}

impl ChannelColumns<'_> {
    /// The channels of sample `i` (`floors` floors).
    #[inline]
    pub fn at(&self, i: usize, floors: usize) -> Channels {
        let get = |c: Option<&[f64]>| c.map_or(f64::NAN, |c| c[i]);
        let mut ch = Channels {
            x: get(self.x),
            v: get(self.v),
            phi: get(self.phi),
            a_base: get(self.a_base),
            a_ground: get(self.a_ground),
            ..Channels::default()
        };
        if let Some(f) = self.a_floors {
            ch.a_floors[..floors].copy_from_slice(&f[i * floors..(i + 1) * floors]);
        }
        ch
    }

    /// `Err(Input)` naming the first column whose length is not `n` (`n floors`).
    pub fn check(&self, n: usize, floors: usize) -> Result<()> {
        let columns = [
            ("x", self.x, n),
            ("v", self.v, n),
            ("phi", self.phi, n),
            ("a_base", self.a_base, n),
            ("a_ground", self.a_ground, n),
            ("a_floors", self.a_floors, n * floors),
        ];
        for (name, column, len) in columns {
            if let Some(c) = column {
                if c.len() != len {
                    return Err(Error::Input {
                        name,
                        problem: format!(
                            "has {} values, must have {len} ({n} samples{})",
                            c.len(),
                            if name == "a_floors" {
                                format!(" x {floors} floors")
                            } else {
                                String::new()
                            }
                        ),
                    });
                }
            }
        }
        Ok(())
    }
}

/// `(x, v, Phi)` of `n` samples from `columns` through `front` (reset first), at step
/// `dt`. `offline` chooses the accelerometer set's whole-record integration.
///
/// Errors: `Input` naming a column of the wrong length.
pub fn observer_inputs(
    front: &mut SensorFrontEnd,
    columns: &ChannelColumns<'_>,
    n: usize,
    dt: f64,
    offline: bool,
) -> Result<[Vec<f64>; 3]> {
    let floors = front.floors();
    columns.check(n, floors)?;
    front.reset();
    let mut out = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    if let (true, SensorFrontEnd::Accelerometers(acc)) = (offline, &*front) {
        let (base, ground) = (
            columns.a_base.unwrap_or(&[]),
            columns.a_ground.unwrap_or(&[]),
        );
        let a_rel: Vec<f64> = base.iter().zip(ground).map(|(b, g)| b - g).collect();
        if a_rel.len() != n {
            return Err(Error::Input {
                name: "a_base",
                problem: "the accelerometer set needs a_base and a_ground".into(),
            });
        }
        let [x, v, phi] = &mut out;
        baseline_corrected(dt, &a_rel, x, v);
        let shear = *acc.shear();
        for i in 0..n {
            let ch = columns.at(i, floors);
            phi[i] = shear.restoring_force(&ch, v[i]);
            if !phi[i].is_finite() {
                (x[i], v[i], phi[i]) = (f64::NAN, f64::NAN, f64::NAN);
            }
        }
        return Ok(out);
    }
    let mut k = 0;
    let store = |k: &mut usize, s: crate::Sample, out: &mut [Vec<f64>; 3]| {
        if *k < n {
            out[0][*k] = s.x;
            out[1][*k] = s.v;
            out[2][*k] = s.phi;
        }
        *k += 1;
    };
    for i in 0..n {
        if let Some(s) = front.push(&columns.at(i, floors)) {
            store(&mut k, s, &mut out);
        }
    }
    while let Some(s) = front.drain() {
        store(&mut k, s, &mut out);
    }
    debug_assert_eq!(k, n);
    front.reset();
    Ok(out)
}
