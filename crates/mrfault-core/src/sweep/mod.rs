//! The fused evaluation kernel behind `mf.evaluate`: many scenarios of one record stepped
//! eight at a time in SIMD lanes, each reduced on the fly to its evaluation metrics.
//!
//! [`kernel`] dispatches at run time (baseline, AVX2, AVX-512F) and falls back to the
//! scalar path for a lane that diverges; every lane equals the scalar path bit for bit.

pub(crate) mod decision_lanes;
pub mod kernel;
pub mod lanes;
pub(crate) mod normal_blocks;
pub mod scenario_metrics;
