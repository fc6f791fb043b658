//! From the residual to decisions: fault sizes, a [`crate::Verdict`] per sample, alarm
//! events, and the objects a data-acquisition loop holds.
//!
//! The least-squares estimator on the regressors `K v / D` and `K v' / D`, the default
//! sequential test built on it, the low-pass filters it smooths with, the window-limited
//! GLR on the integrated equation ([`glr`], [`integral_regression`], [`window_sums`]),
//! the alarm tracker and the bounded log of closed events,
//! the voltage test of a semi-active damper, and the [`crate::Monitor`] and
//! [`crate::ControlledMonitor`] that put a detector and these stages together.

pub mod alarm;
pub mod controlled_monitor;
pub mod estimator;
pub mod event_log;
pub mod glr;
pub mod integral_regression;
pub mod lowpass;
pub mod monitor;
pub mod sequential;
pub mod verdict;
pub mod voltage_test;
pub mod window_sums;
