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

#[cfg(test)]
mod tests {
    use serde::{Deserialize, Serialize};

    use crate::sensors::accelerometers::AccelerometerFrontEnd;
    use crate::sensors::base_shear::BaseShear;
    use crate::sensors::building::BuildingFrontEnd;
    use crate::sensors::front_end::{Channels, FrontEnd};

    /// The building front end's fields as checkpoint format 7 first stored them, flat.
    #[derive(Serialize, Deserialize)]
    struct FlatBuilding {
        dt: f64,
        shear: BaseShear,
        g1: f64,
        g2: f64,
        state: [f64; 2],
        a_prev: f64,
        started: bool,
    }

    /// The accelerometer front end's, likewise.
    #[derive(Serialize, Deserialize)]
    struct FlatAccelerometers {
        dt: f64,
        shear: BaseShear,
        leak: f64,
        state: [f64; 2],
        a_prev: f64,
        started: bool,
    }

    /// `value` encoded as the checkpoint encodes it (bincode), decoded as `Flat` and
    /// encoded again: the bytes and the decoded flat value.
    fn through<Flat: Serialize + for<'a> Deserialize<'a>>(
        value: &impl Serialize,
    ) -> (Vec<u8>, Vec<u8>, Flat) {
        let bytes = bincode::serialize(value).unwrap();
        let flat: Flat = bincode::deserialize(&bytes).unwrap();
        let again = bincode::serialize(&flat).unwrap();
        (bytes, again, flat)
    }

    #[test]
    fn the_shared_state_keeps_the_checkpoint_bytes() {
        // After a few samples (no field at its default), each front end's bytes decode as
        // the flat layout and encode back to the same bytes, with the held a_rel where
        // the flat layout had it.
        let shear = BaseShear::new(1.56e5, 2.0e4, None).unwrap();
        let mut building = BuildingFrontEnd::new(1e-3, shear);
        let mut accelerometers = AccelerometerFrontEnd::new(1e-3, shear);
        for k in 0..5 {
            let c = Channels {
                x: 1e-3 * f64::from(k),
                a_base: 0.3 * f64::from(k),
                a_ground: 0.1,
                ..Channels::default()
            };
            building.push(&c);
            accelerometers.push(&c);
        }
        let last_a_rel = 0.3 * 4.0 - 0.1;
        let (bytes, again, flat) = through::<FlatBuilding>(&building);
        assert_eq!(bytes, again);
        assert!(flat.started && flat.a_prev == last_a_rel && flat.state[1] != 0.0);
        assert!(flat.g1 > 0.0 && flat.dt == 1e-3 && flat.shear == shear);
        let (bytes, again, flat) = through::<FlatAccelerometers>(&accelerometers);
        assert_eq!(bytes, again);
        assert!(flat.started && flat.a_prev == last_a_rel && flat.state[1] != 0.0);
        assert!(flat.leak < 1.0 && flat.dt == 1e-3 && flat.shear == shear);
    }
}
