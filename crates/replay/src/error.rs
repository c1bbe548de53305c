//! The replay crate's error type: every bad input (a wrong length, a non-finite value, a
//! bad setting, sampling an empty buffer, a corrupt saved state) is an [`Error`], never a
//! panic.

use rlpath_core::{BatchError, FieldError};

/// An error from building, filling, sampling or restoring a replay buffer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(transparent)]
pub struct Error {
    kind: ErrorKind,
}

/// What went wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A configuration field (or constructor argument) is invalid; the field is named as
    /// in the configuration file (`k`, `capacity.episodes`, ...).
    #[error("invalid replay setting `{}`: {}", .0.field, .0.reason)]
    InvalidConfig(FieldError),
    /// A slice handed to the buffer has the wrong length.
    #[error("`{what}` has length {found}, expected {expected}")]
    Length {
        /// Which input (`transition.obs`, `episode.achieved`, ...).
        what: &'static str,
        expected: usize,
        found: usize,
    },
    /// An input holds NaN or an infinity.
    #[error("`{what}[{index}]` is not finite ({value}); replay buffers store finite numbers only")]
    NonFinite {
        what: &'static str,
        index: usize,
        value: f64,
    },
    /// An episode without a single transition (`T == 0`).
    #[error("an episode must have at least one transition (T >= 1), found T = 0")]
    EmptyEpisode,
    /// An episode has more transitions than a transition-capacity buffer can ever hold.
    #[error(
        "episode of {steps} transitions does not fit a buffer of capacity {capacity} transitions"
    )]
    EpisodeTooLong { steps: usize, capacity: usize },
    /// A transition claims to be both terminated (goal) and truncated (time-out).
    #[error("a transition cannot be both terminated and truncated")]
    TerminatedAndTruncated,
    /// `sample` was called on a buffer that holds no transition.
    #[error("cannot sample from an empty replay buffer")]
    EmptyBuffer,
    /// The batch's shape does not match the buffer (or its vectors do not match its
    /// `size` / `obs_dim` / `act_dim`).
    #[error("batch field `{field}` is {found}, expected {expected}")]
    BatchShape {
        field: &'static str,
        expected: usize,
        found: usize,
    },
    /// A deserialized buffer state breaks one of the buffer's invariants.
    #[error("invalid saved replay state: {0}")]
    InvalidState(String),
}

impl Error {
    /// An error of the given kind.
    pub fn new(kind: ErrorKind) -> Self {
        Self { kind }
    }

    /// What went wrong.
    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    pub(crate) fn config(field: &'static str, reason: impl Into<String>) -> Self {
        Self::new(ErrorKind::InvalidConfig(FieldError::new(field, reason)))
    }

    pub(crate) fn length(what: &'static str, expected: usize, found: usize) -> Self {
        Self::new(ErrorKind::Length {
            what,
            expected,
            found,
        })
    }

    pub(crate) fn state(reason: impl Into<String>) -> Self {
        Self::new(ErrorKind::InvalidState(reason.into()))
    }
}

impl From<ErrorKind> for Error {
    fn from(kind: ErrorKind) -> Self {
        Self::new(kind)
    }
}

impl From<FieldError> for Error {
    fn from(e: FieldError) -> Self {
        Self::new(ErrorKind::InvalidConfig(e))
    }
}

impl From<BatchError> for Error {
    fn from(e: BatchError) -> Self {
        match e {
            BatchError::Shape {
                field,
                expected,
                found,
            } => Self::new(ErrorKind::BatchShape {
                field,
                expected,
                found,
            }),
            BatchError::Overflow { field, size } => {
                Self::config(field, format!("batch of {size} rows overflows usize"))
            }
        }
    }
}

/// Checks that `len == expected`.
pub(crate) fn check_len(what: &'static str, expected: usize, len: usize) -> Result<(), Error> {
    if len == expected {
        Ok(())
    } else {
        Err(Error::length(what, expected, len))
    }
}

/// Checks that every value of `values` is finite.
pub(crate) fn check_finite_f32(what: &'static str, values: &[f32]) -> Result<(), Error> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::new(ErrorKind::NonFinite {
            what,
            index,
            value: f64::from(values[index]),
        })),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_input() {
        let e = Error::length("transition.obs", 4, 3);
        assert_eq!(e.to_string(), "`transition.obs` has length 3, expected 4");
        let e = check_finite_f32("episode.actions", &[0.0, f32::NAN]).unwrap_err();
        assert!(e.to_string().contains("episode.actions[1]"), "{e}");
        assert!(matches!(e.kind(), ErrorKind::NonFinite { index: 1, .. }));
    }
}
