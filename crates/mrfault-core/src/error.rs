//! The one error type of the crate: every failure names what broke and the bound it broke.

use thiserror::Error;

/// Everything that can go wrong in `mrfault-core`.
///
/// Messages name the argument and the bound it broke, so that a binding can pass them on
/// unchanged.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// A model parameter or a design gain outside its admissible range.
    #[error("parameter `{name}` = {value} is invalid: must be {bound}")]
    Parameter {
        /// The parameter's name as in the public API (`m`, `alpha0`, `k1`, `dt`, ...).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The bound it broke, in words (`> 0`, `in (0, 1)`, ...).
        bound: String,
    },
    /// An input array or sample that cannot be used (non-finite, empty, wrong length, ...).
    #[error("input `{name}` is invalid: {problem}")]
    Input {
        /// The argument's name as in the public API (`accel`, `t`, `x`, ...).
        name: &'static str,
        /// What is wrong with it, with the index or value where that helps.
        problem: String,
    },
    /// A state left its physical bounds during integration (non-finite, or the Bouc-Wen
    /// variable far beyond the bound the model guarantees).
    #[error("simulation diverged at t = {time} s: {reason}")]
    Diverged {
        /// Time [s] of the first sample at which the state was out of bounds.
        time: f64,
        /// Which state left which bound.
        reason: String,
    },
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;

/// `Err(Parameter)` unless `value` is finite and `ok(value)` holds.
pub(crate) fn check_param(
    name: &'static str,
    value: f64,
    ok: impl Fn(f64) -> bool,
    bound: &str,
) -> Result<()> {
    if value.is_finite() && ok(value) {
        Ok(())
    } else {
        Err(Error::Parameter {
            name,
            value,
            bound: format!("finite and {bound}"),
        })
    }
}

/// `Err(Input)` naming the first non-finite element of `values`.
pub(crate) fn check_finite(name: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::Input {
            name,
            problem: format!("element {i} is {}, must be finite", values[i]),
        }),
    }
}
