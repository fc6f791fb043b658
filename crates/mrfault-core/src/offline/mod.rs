//! Whole records at once: the plant simulated, the detector run over recorded arrays, both
//! fused in one pass, and many scenarios in parallel.
//!
//! Each offline call runs the same stages, in the same order, as their streaming
//! counterparts, so that a record detected offline equals the same record streamed.

pub mod batch;
pub mod detect;
pub mod simulate;
pub mod simulate_building;
pub mod simulate_controlled;
pub mod simulate_detect;
