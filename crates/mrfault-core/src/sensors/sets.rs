//! One front end of any set, chosen at run time (what the bindings and the checkpoint
//! hold): a match over the set's own type, each arm monomorphised and inlined.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::model::params::IsolatorParams;
use crate::sample::Sample;
use crate::sensors::accelerometers::AccelerometerFrontEnd;
use crate::sensors::base_shear::BaseShear;
use crate::sensors::building::BuildingFrontEnd;
use crate::sensors::front_end::{Channels, FrontEnd, SensorSet, MAX_FLOORS};
use crate::sensors::lab::{default_lookahead, LabFrontEnd};
use crate::sensors::paper::PaperFrontEnd;

/// A sensor set's own defaults for the decision stage ([`SensorSet::decision_defaults`]):
/// `None` keeps the stage's own.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DecisionDefaults {
    /// The alarm threshold on |dA| (both kinds).
    pub threshold: Option<f64>,
    /// The velocity below which samples carry no weight [m/s].
    pub min_velocity: Option<f64>,
}

/// The sets' decision defaults live here, with the sets' front ends (whose constants they
/// read), not in `front_end.rs`, which those front ends import.
impl SensorSet {
    /// The set's own decision defaults (`offline`: a whole record, else streaming), for
    /// the noise its derived `v` and `x` carry: the lab set's `min_velocity` for the lab
    /// and redundant sets (the redundant set's `v` is the lab set's slope of `x`,
    /// [`crate::sensors::redundant`], so it carries the same noise; with the paper's
    /// 0.01 m/s it raised 1 isolator false alarm in 1.19 healthy hours at 200 Hz,
    /// `benches/eval_redundancy.py --healthy-only --seeds 16`, and 0 with 0.03), the
    /// accelerometers-only set's threshold and `min_velocity`; `None` keeps the decision
    /// stage's own. The one place the rule lives: `mf.detect` and `mf.Monitor` read it.
    pub fn decision_defaults(self, offline: bool) -> DecisionDefaults {
        use crate::sensors::accelerometers::{
            ACCELEROMETER_MIN_VELOCITY, ACCELEROMETER_STREAMING_MIN_VELOCITY,
            ACCELEROMETER_THRESHOLD,
        };
        use crate::sensors::lab::LAB_MIN_VELOCITY;
        match self {
            Self::Paper | Self::Building => DecisionDefaults::default(),
            Self::Lab | Self::Redundant => DecisionDefaults {
                threshold: None,
                min_velocity: Some(LAB_MIN_VELOCITY),
            },
            Self::Accelerometers => DecisionDefaults {
                threshold: Some(ACCELEROMETER_THRESHOLD),
                min_velocity: Some(if offline {
                    ACCELEROMETER_MIN_VELOCITY
                } else {
                    ACCELEROMETER_STREAMING_MIN_VELOCITY
                }),
            },
        }
    }
}

/// A front end of any set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SensorFrontEnd {
    /// `x, v, Phi`.
    Paper(PaperFrontEnd),
    /// `x, Phi`.
    Lab(LabFrontEnd),
    /// `x, a_base, a_ground` (+ floors).
    Building(BuildingFrontEnd),
    /// `a_base, a_ground` (+ floors).
    Accelerometers(AccelerometerFrontEnd),
}

impl SensorFrontEnd {
    /// The front end of `set` at step `dt` for a detector of `params` and lag `lag`:
    /// `floors` floor accelerometers, `masses` (`[base slab, storey 1, ...]`, summing to
    /// `params.m`; `None`: the paper's single mass, no floors), `lookahead` of the lab
    /// set (`None`: [`default_lookahead`], at most `lag`).
    ///
    /// Errors: `Input` naming `masses` (see [`BaseShear::new`]) or when `masses` and the
    /// floors disagree or a set that takes no accelerations is given some; `Parameter`
    /// naming `lookahead` beyond `lag`.
    pub fn new(
        set: SensorSet,
        dt: f64,
        params: &IsolatorParams,
        lag: usize,
        floors: usize,
        masses: Option<&[f64]>,
        lookahead: Option<usize>,
    ) -> Result<Self> {
        let accelerations = matches!(
            set,
            SensorSet::Building | SensorSet::Accelerometers | SensorSet::Redundant
        );
        if !accelerations && (floors > 0 || masses.is_some()) {
            return Err(Error::Input {
                name: "masses",
                problem: format!(
                    "the {} set takes no accelerations, so no floors or masses",
                    set.name()
                ),
            });
        }
        if floors > MAX_FLOORS {
            return Err(Error::Input {
                name: "a_floors",
                problem: format!("has {floors} floors, at most {MAX_FLOORS}"),
            });
        }
        if accelerations {
            let given = masses.map_or(0, |m| m.len().saturating_sub(1));
            if masses.is_some() != (floors > 0) || given != floors {
                return Err(Error::Input {
                    name: "masses",
                    problem: format!(
                        "{} for {floors} floor(s): floor accelerations need masses = \
                         [base slab, storey 1, ...], one more than the floors",
                        masses.map_or("none given".to_string(), |m| format!("{} given", m.len()))
                    ),
                });
            }
        }
        if lookahead.is_some() && set != SensorSet::Lab {
            return Err(Error::Input {
                name: "lookahead",
                problem: format!("only the lab set looks ahead, not the {} set", set.name()),
            });
        }
        Ok(match set {
            SensorSet::Redundant => {
                return Err(Error::Input {
                    name: "channels",
                    problem: "the redundant set has its own front end and monitor \
                              (sensors::redundant), with its sensor test"
                        .into(),
                })
            }
            SensorSet::Paper => Self::Paper(PaperFrontEnd),
            SensorSet::Lab => {
                let l = lookahead.unwrap_or_else(|| default_lookahead(dt, lag));
                if l > lag {
                    return Err(Error::Parameter {
                        name: "lookahead",
                        value: l as f64,
                        bound: format!("at most the detector's lag, {lag} samples"),
                    });
                }
                Self::Lab(LabFrontEnd::new(dt, l)?)
            }
            SensorSet::Building => Self::Building(BuildingFrontEnd::new(
                dt,
                BaseShear::new(params.m, params.c, masses)?,
            )),
            SensorSet::Accelerometers => Self::Accelerometers(AccelerometerFrontEnd::new(
                dt,
                BaseShear::new(params.m, params.c, masses)?,
            )),
        })
    }

    /// Its set.
    pub fn set(&self) -> SensorSet {
        match self {
            Self::Paper(_) => SensorSet::Paper,
            Self::Lab(_) => SensorSet::Lab,
            Self::Building(_) => SensorSet::Building,
            Self::Accelerometers(_) => SensorSet::Accelerometers,
        }
    }

    /// `Ok` if a front end decoded from a checkpoint is one its constructor could have
    /// built for a monitor at step `dt`, in a state it could reach; else what is wrong.
    pub fn check_restored(&self, dt: f64) -> std::result::Result<(), String> {
        let ok = match self {
            Self::Paper(_) => true,
            Self::Lab(f) => f.is_consistent(dt),
            Self::Building(f) => f.is_consistent(dt),
            Self::Accelerometers(f) => f.is_consistent(dt),
        };
        if ok {
            Ok(())
        } else {
            Err(format!(
                "holds a {} front end inconsistent with its settings",
                self.set().name()
            ))
        }
    }

    /// Floor accelerometers it reads.
    pub fn floors(&self) -> usize {
        match self {
            Self::Building(b) => b.shear().floors,
            Self::Accelerometers(a) => a.shear().floors,
            _ => 0,
        }
    }
}

impl FrontEnd for SensorFrontEnd {
    fn lookahead(&self) -> usize {
        match self {
            Self::Paper(f) => f.lookahead(),
            Self::Lab(f) => f.lookahead(),
            Self::Building(f) => f.lookahead(),
            Self::Accelerometers(f) => f.lookahead(),
        }
    }

    #[inline(always)]
    fn push(&mut self, c: &Channels) -> Option<Sample> {
        match self {
            Self::Paper(f) => f.push(c),
            Self::Lab(f) => f.push(c),
            Self::Building(f) => f.push(c),
            Self::Accelerometers(f) => f.push(c),
        }
    }

    fn drain(&mut self) -> Option<Sample> {
        match self {
            Self::Paper(f) => f.drain(),
            Self::Lab(f) => f.drain(),
            Self::Building(f) => f.drain(),
            Self::Accelerometers(f) => f.drain(),
        }
    }

    fn reset(&mut self) {
        match self {
            Self::Paper(f) => f.reset(),
            Self::Lab(f) => f.reset(),
            Self::Building(f) => f.reset(),
            Self::Accelerometers(f) => f.reset(),
        }
    }
}
