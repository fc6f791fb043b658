//! Commissioning calibration: the isolator's parameters fitted to a healthy record
//! (docs/identification.md).

pub mod fit;
pub mod subset;
