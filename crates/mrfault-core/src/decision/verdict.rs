//! What a decision stage concludes about the isolator at one sample.

use serde::{Deserialize, Serialize};

/// The verdict at one sample. The integer codes are those the Python `mf.Verdict` uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[repr(i8)]
pub enum Verdict {
    /// Too little motion (or too few samples) to tell.
    #[default]
    Undetermined = -1,
    /// No fault: every estimated size below the threshold.
    Healthy = 0,
    /// A stiffness fault, eq (7) (e.g. MR-fluid leakage).
    Stiffness = 1,
    /// A damping fault, eq (8).
    Damping = 2,
    /// The MR damper's coil or current driver: its effective voltage is 0 whatever is
    /// commanded.
    Coil = 3,
    /// The MR damper's voltage stuck at a level other than the commanded one.
    StuckVoltage = 4,
    /// The isolator changed, its kind not yet named: a decision stage that detects a
    /// change before the data separate stiffness from damping
    /// ([`crate::decision::glr::GlrTest`]) raises this first.
    Fault = 5,
    /// A sensor's gain changed, not the isolator: named by the redundant set's sensor
    /// test (a load cell and accelerometers both measuring the force,
    /// [`crate::sensors::force_paths`]); the alarm says which channel.
    Sensor = 6,
}

impl Verdict {
    /// Whether the verdict names a fault of the isolator or its damper (not
    /// [`Verdict::Sensor`]: a sensor's fault is no isolator event).
    #[inline]
    pub fn is_fault(self) -> bool {
        matches!(
            self,
            Verdict::Stiffness
                | Verdict::Damping
                | Verdict::Coil
                | Verdict::StuckVoltage
                | Verdict::Fault
        )
    }

    /// Whether the verdict raises an alarm: a fault of the isolator or of a sensor.
    #[inline]
    pub fn is_alarm(self) -> bool {
        self.is_fault() || self == Verdict::Sensor
    }

    /// The integer code (`-1` to `6`).
    #[inline]
    pub fn code(self) -> i8 {
        self as i8
    }

    /// The verdict of an integer code, if it is one.
    pub fn from_code(code: i8) -> Option<Self> {
        match code {
            -1 => Some(Verdict::Undetermined),
            0 => Some(Verdict::Healthy),
            1 => Some(Verdict::Stiffness),
            2 => Some(Verdict::Damping),
            3 => Some(Verdict::Coil),
            4 => Some(Verdict::StuckVoltage),
            5 => Some(Verdict::Fault),
            6 => Some(Verdict::Sensor),
            _ => None,
        }
    }

    /// Lower-case name (`"stiffness"`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Undetermined => "undetermined",
            Verdict::Healthy => "healthy",
            Verdict::Stiffness => "stiffness",
            Verdict::Damping => "damping",
            Verdict::Coil => "coil",
            Verdict::StuckVoltage => "stuck_voltage",
            Verdict::Fault => "fault",
            Verdict::Sensor => "sensor",
        }
    }
}
