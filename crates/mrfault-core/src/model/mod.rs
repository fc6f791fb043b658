//! The simulated building: what the detector watches, eqs (1)-(8).
//!
//! Parameters and their admissible ranges, the Bouc-Wen law, the passive isolator and the
//! semi-active MR damper as [`crate::stages::IsolatorModel`]s, the plant as an RK4 system,
//! faults, ground motion and the damper's control laws. Nothing here knows the detector.

pub mod bouc_wen;
pub mod control;
pub mod fault;
pub mod ground_motion;
pub mod isolator;
pub mod mr_damper;
pub mod params;
pub mod plant;
pub mod superstructure;
