//! The error type shared by every physics module.
//!
//! Each variant maps one-to-one onto a status code of the C ABI (`ffi::SccStatus`), so the
//! physics modules never need to know about FFI: they return [`Error`] and the thin `ffi`
//! layer turns it into a status plus a thread-local message.

use std::fmt;

/// Why a computation was refused or failed.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A NULL pointer, NaN, negative or otherwise non-physical input.
    InvalidArgument(String),
    /// A valid number outside the range where the model is valid (e.g. w/cm outside Table 4.2).
    OutOfRange(String),
    /// An iterative method did not reach its tolerance, or a simulation became unstable.
    NotConverged(String),
    /// A long computation stopped by its caller: a cancel flag or a wall-time or step budget.
    Cancelled(String),
}

impl Error {
    /// The human-readable message, without the kind.
    pub fn message(&self) -> &str {
        match self {
            Error::InvalidArgument(m)
            | Error::OutOfRange(m)
            | Error::NotConverged(m)
            | Error::Cancelled(m) => m,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match self {
            Error::InvalidArgument(_) => "invalid argument",
            Error::OutOfRange(_) => "out of range",
            Error::NotConverged(_) => "not converged",
            Error::Cancelled(_) => "cancelled",
        };
        write!(f, "{kind}: {}", self.message())
    }
}

impl std::error::Error for Error {}

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Input validation helpers. Each names the offending quantity in its message so a user of
/// the CLI, the C ABI or the FMU learns which argument to fix.
pub mod check {
    use super::{Error, Result};

    /// `value` must be a finite number.
    pub fn finite(name: &str, value: f64) -> Result<f64> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(Error::InvalidArgument(format!("{name} must be a finite number, got {value}")))
        }
    }

    /// `value` must be finite and `>= 0`.
    pub fn non_negative(name: &str, value: f64) -> Result<f64> {
        finite(name, value)?;
        if value >= 0.0 {
            Ok(value)
        } else {
            Err(Error::InvalidArgument(format!("{name} must not be negative, got {value}")))
        }
    }

    /// `value` must be finite and `> 0`.
    pub fn positive(name: &str, value: f64) -> Result<f64> {
        finite(name, value)?;
        if value > 0.0 {
            Ok(value)
        } else {
            Err(Error::InvalidArgument(format!("{name} must be positive, got {value}")))
        }
    }

    /// `value` must lie in the model's range of validity `[lo, hi]` (finite inputs only).
    pub fn in_range(name: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
        finite(name, value)?;
        if (lo..=hi).contains(&value) {
            Ok(value)
        } else {
            Err(Error::OutOfRange(format!(
                "{name} = {value} is outside the model's range [{lo}, {hi}]"
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_name_the_argument_and_pick_the_right_kind() {
        assert!(
            matches!(check::finite("w/cm", f64::NAN), Err(Error::InvalidArgument(m)) if m.contains("w/cm"))
        );
        assert!(matches!(check::non_negative("water", -1.0), Err(Error::InvalidArgument(_))));
        assert!(matches!(check::positive("depth", 0.0), Err(Error::InvalidArgument(_))));
        assert!(matches!(check::in_range("w/cm", 0.9, 0.35, 0.63), Err(Error::OutOfRange(_))));
        assert_eq!(check::in_range("w/cm", 0.4, 0.35, 0.63), Ok(0.4));
    }
}
