//! Typed errors: every invalid input names the field that is wrong.

use core::fmt;

/// An invalid parameter, naming the field (as in the JSON query) and why.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct ParamError {
    /// The field's path in the query, e.g. `"medium.phase.g"`.
    pub field: &'static str,
    /// What is wrong with it.
    pub reason: &'static str,
    /// The offending value, where there is one number to show.
    pub value: Option<f64>,
}

impl ParamError {
    /// An error without a value to show.
    pub const fn new(field: &'static str, reason: &'static str) -> Self {
        ParamError {
            field,
            reason,
            value: None,
        }
    }
    /// An error showing the offending value.
    pub const fn with_value(field: &'static str, reason: &'static str, value: f64) -> Self {
        ParamError {
            field,
            reason,
            value: Some(value),
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.value {
            Some(v) => write!(f, "{}: {} (got {})", self.field, self.reason, v),
            None => write!(f, "{}: {}", self.field, self.reason),
        }
    }
}

/// Why an evaluation produced no number. Non-exhaustive: match it with a
/// wildcard arm, new reasons may be added.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum EvalError {
    /// An input is invalid.
    Param(ParamError),
    /// The light lies on the segment: the integral diverges.
    LightOnSegment,
    /// The method cannot evaluate this configuration (e.g. `closed_form`
    /// for an anisotropic case).
    Unsupported {
        /// The method's name ([`crate::Method::name`]).
        method: &'static str,
        /// Why, and what to use instead.
        reason: &'static str,
    },
    /// The method's series diverged to a non-finite value.
    Diverged {
        /// The method's name ([`crate::Method::name`]).
        method: &'static str,
    },
}

impl From<ParamError> for EvalError {
    fn from(e: ParamError) -> Self {
        EvalError::Param(e)
    }
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::Param(p) => p.fmt(f),
            EvalError::LightOnSegment => write!(
                f,
                "light.position: the light lies on the ray segment, where the air-light integral diverges"
            ),
            EvalError::Unsupported { method, reason } => write!(f, "method {method}: {reason}"),
            EvalError::Diverged { method } => {
                write!(
                    f,
                    "method {method}: the series diverged (non-finite result); use adaptive or auto"
                )
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ParamError {}
#[cfg(feature = "std")]
impl std::error::Error for EvalError {}

/// `Ok(x)` when `x` is finite, else an error naming `field`.
pub(crate) fn finite(field: &'static str, x: f64) -> Result<f64, ParamError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ParamError::with_value(field, "must be a finite number", x))
    }
}
