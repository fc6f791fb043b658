//! The sensor front end: what a structure's sensors give (any of `x`, `v`, `Phi`, the
//! base and ground accelerations, floor accelerations) turned into the observer's
//! [`Sample`] `(x, v, Phi)`. One trait, one implementation per sensor set (`paper`, `lab`,
//! `building`, `accelerometers`), the same code streaming ([`super::monitor`]) and
//! offline ([`super::offline`]); fixed-size state, so no allocation per sample.
//!
//! **Causality.** A front end may look [`FrontEnd::lookahead`] samples ahead (at most the
//! detector's lag, [`crate::MAX_LAG`]): [`FrontEnd::push`] of sample `j` returns sample
//! `j - lookahead`. A monitor behind it decides a sample `lag + lookahead` samples after
//! it came in.
//!
//! **Dropouts.** A non-finite value in a channel the set uses makes that sample a dropout
//! (its `x`, `v` and `Phi` NaN), which the detector repairs as it repairs any dropout.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::sample::Sample;

/// Most floors a building front end takes (accelerometers above the base slab): the
/// superstructure's storeys.
pub const MAX_FLOORS: usize = crate::model::superstructure::MAX_STOREYS;

/// Most samples a front end looks ahead: the detector's own bound on its lag.
pub const MAX_LOOKAHEAD: usize = crate::detector::spline::MAX_LAG;

/// Relative tolerance on `sum(masses) = params.m`: masses typed from a drawing or a file
/// with six significant digits sum to the total within 1e-6 of it; a larger difference
/// is a different building, which the caller must say with `params.m`.
pub const MASS_SUM_TOLERANCE: f64 = 1e-6;

/// The channels of one sample; a channel a set does not use is ignored (NaN by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Channels {
    /// Isolator displacement (LVDT across the isolation plane) [m].
    pub x: f64,
    /// Isolator velocity [m/s].
    pub v: f64,
    /// Isolator restoring force (load cell) [N].
    pub phi: f64,
    /// Absolute acceleration of the base slab (the isolated mass) [m/s^2].
    pub a_base: f64,
    /// Absolute acceleration of the ground (free field or below the isolators) [m/s^2].
    pub a_ground: f64,
    /// Absolute accelerations of the floors above the base slab, storey 1 first [m/s^2].
    pub a_floors: [f64; MAX_FLOORS],
}

impl Default for Channels {
    fn default() -> Self {
        Self {
            x: f64::NAN,
            v: f64::NAN,
            phi: f64::NAN,
            a_base: f64::NAN,
            a_ground: f64::NAN,
            a_floors: [f64::NAN; MAX_FLOORS],
        }
    }
}

/// The dropout sample: every value NaN, `u = 0`.
pub const DROPOUT: Sample = Sample {
    x: f64::NAN,
    v: f64::NAN,
    phi: f64::NAN,
    u: 0.0,
};

/// Channels to the observer's sample, one sample at a time.
pub trait FrontEnd: Clone + std::fmt::Debug {
    /// Samples it looks ahead: `push` of sample `j` returns sample `j - lookahead()`.
    fn lookahead(&self) -> usize;
    /// Takes in one sample's channels; returns the sample `lookahead()` back, or `None`
    /// while the first `lookahead()` samples come in.
    fn push(&mut self, channels: &Channels) -> Option<Sample>;
    /// At a record's end: the samples still held, one per call, oldest first (offline
    /// only; their windows are cut at the record's end). `None` when none is left.
    fn drain(&mut self) -> Option<Sample>;
    /// Back to the freshly constructed state.
    fn reset(&mut self);
}

/// The sensor sets, by the channels they take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SensorSet {
    /// `x, v, Phi`: the paper's set, passed through unchanged.
    Paper,
    /// `x, Phi` (LVDT and load cell): `v` derived from `x` over a centred window.
    Lab,
    /// `x, a_base, a_ground` (and floors with masses): `Phi` from the accelerations and
    /// masses, `v` from `x` fused with the relative acceleration.
    Building,
    /// `a_base, a_ground` (and floors): `x` and `v` integrated from the relative
    /// acceleration with drift-controlling high-pass filters.
    Accelerometers,
    /// `x, phi, a_base, a_ground` (and floors with masses): a load cell and accelerometers
    /// both measure the force, so a sensor's gain change can be told from the isolator's
    /// ([`crate::sensors::redundant`]).
    Redundant,
}

/// A channel a sample can carry, by its name in the Python API.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// `x`: isolator displacement.
    X,
    /// `v`: isolator velocity.
    V,
    /// `phi`: isolator restoring force.
    Phi,
    /// `a_base`: absolute acceleration of the base slab.
    ABase,
    /// `a_ground`: absolute acceleration of the ground.
    AGround,
    /// `a_floors`: absolute accelerations of the floors above the slab.
    AFloors,
}

impl Channel {
    /// Every channel, in the order of the Python API's keywords (and of [`Channels`]).
    pub const ALL: [Self; 6] = [
        Self::X,
        Self::V,
        Self::Phi,
        Self::ABase,
        Self::AGround,
        Self::AFloors,
    ];

    /// Its name as the Python API spells it.
    pub fn name(self) -> &'static str {
        match self {
            Self::X => "x",
            Self::V => "v",
            Self::Phi => "phi",
            Self::ABase => "a_base",
            Self::AGround => "a_ground",
            Self::AFloors => "a_floors",
        }
    }

    /// Whether a set that takes it can do without it (the floors: a building may have
    /// accelerometers on its base slab only).
    pub fn optional(self) -> bool {
        self == Self::AFloors
    }
}

impl SensorSet {
    /// Every set, in the order the docs list them.
    pub const ALL: [Self; 5] = [
        Self::Paper,
        Self::Lab,
        Self::Building,
        Self::Accelerometers,
        Self::Redundant,
    ];

    /// Whether it takes `channel`: the one table of which channels each set reads (a
    /// set needs every channel it takes but the [`Channel::optional`] ones).
    pub fn takes(self, channel: Channel) -> bool {
        use Channel::{ABase, AFloors, AGround, Phi, V, X};
        match self {
            Self::Paper => matches!(channel, X | V | Phi),
            Self::Lab => matches!(channel, X | Phi),
            Self::Building => matches!(channel, X | ABase | AGround | AFloors),
            Self::Accelerometers => matches!(channel, ABase | AGround | AFloors),
            Self::Redundant => matches!(channel, X | Phi | ABase | AGround | AFloors),
        }
    }

    /// Whether exactly these channels (`given[i]` for [`Channel::ALL`]`[i]`) are one of
    /// its combinations.
    fn accepts(self, given: [bool; 6]) -> bool {
        Channel::ALL.iter().zip(given).all(|(&c, g)| {
            if c.optional() {
                !g || self.takes(c)
            } else {
                g == self.takes(c)
            }
        })
    }

    /// Its channels as the docs write them: `(x, a_base, a_ground[, a_floors])`.
    fn channel_list(self) -> String {
        let mut list = String::from("(");
        for c in Channel::ALL.into_iter().filter(|&c| self.takes(c)) {
            let sep = if list.len() > 1 { ", " } else { "" };
            if c.optional() {
                list += &format!("[{sep}{}]", c.name());
            } else {
                list += &format!("{sep}{}", c.name());
            }
        }
        list + ")"
    }

    /// The set a list of channel names makes, the names as in the Python API (`x`, `v`,
    /// `phi`, `a_base`, `a_ground`, `a_floors`); the order does not matter. The second
    /// value says whether the floors are given.
    ///
    /// Errors: `Input` naming `channels` for an unknown name, a repeated one, or a
    /// combination that is no set (saying which channels each set takes).
    pub fn from_channels<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<(Self, bool)> {
        let mut has = [false; 6];
        let all_names = Channel::ALL.map(Channel::name);
        for name in names {
            let Some(i) = all_names.iter().position(|n| *n == name) else {
                return Err(Error::Input {
                    name: "channels",
                    problem: format!("unknown channel {name:?}; the channels are {all_names:?}"),
                });
            };
            if has[i] {
                return Err(Error::Input {
                    name: "channels",
                    problem: format!("channel {name:?} is given twice"),
                });
            }
            has[i] = true;
        }
        let floors = has[Channel::AFloors as usize];
        if let Some(set) = Self::ALL.into_iter().find(|s| s.accepts(has)) {
            return Ok((set, floors));
        }
        let given: Vec<&str> = all_names
            .iter()
            .zip(has)
            .filter_map(|(n, h)| h.then_some(*n))
            .collect();
        let sets: Vec<String> = Self::ALL
            .iter()
            .map(|s| format!("{} [{}]", s.channel_list(), s.name()))
            .collect();
        let (last, rest) = sets.split_last().expect("at least one set");
        Err(Error::Input {
            name: "channels",
            problem: format!(
                "{given:?} is no sensor set; the sets are {} and {last}",
                rest.join(", ")
            ),
        })
    }

    /// The set of a name as [`Self::name`] spells it.
    ///
    /// Errors: `Input` naming `set` for an unknown name.
    pub fn from_name(name: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .ok_or_else(|| Error::Input {
                name: "set",
                problem: format!(
                    "unknown sensor set {name:?}; the sets are {:?}",
                    Self::ALL.map(Self::name)
                ),
            })
    }

    /// Its name as the Python API and the docs spell it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Lab => "lab",
            Self::Building => "building",
            Self::Accelerometers => "accelerometers",
            Self::Redundant => "redundant",
        }
    }
}

/// Whether every value is finite.
#[inline(always)]
pub(crate) fn all_finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}
