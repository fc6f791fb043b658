//! The fused evaluation kernel behind `mf.evaluate`: many scenarios of one record stepped
//! eight at a time in SIMD lanes ([`crate::lane::F64x8`]), each reduced on the fly to its
//! evaluation metrics.
//!
//! [`kernel`] dispatches at run time (baseline, AVX2, AVX-512F) and falls back to the
//! scalar path for a lane that diverges; every lane equals the scalar path bit for bit.

pub(crate) mod dispatch;
pub(crate) mod glr_lanes;
pub mod kernel;
pub(crate) mod lane_health;
pub(crate) mod lane_noise;
pub mod scenario_metrics;
