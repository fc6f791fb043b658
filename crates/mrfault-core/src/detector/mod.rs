//! The paper's detector, eqs (9)-(16): measured samples in, the residual out.
//!
//! The seismic-force observer (9)-(11), the healthy model (13)-(15), the two integrated
//! together ([`pipeline`]), the cubic-spline differentiator of `w_hat` (16), the ring of
//! samples between arrival and use ([`input_window`]) and the streaming [`crate::Detector`]
//! that holds them ([`streaming`]). Decisions on the residual are [`crate::decision`]'s.

pub mod healthy;
pub mod input_window;
pub mod observer;
pub mod pipeline;
pub mod spline;
pub mod streaming;
