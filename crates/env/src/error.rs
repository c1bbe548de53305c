//! The environment crate's error type.

use rlpath_core::FieldError;

/// An error from configuring or stepping an environment.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(transparent)]
pub struct Error {
    kind: ErrorKind,
}

/// What went wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// An action component is NaN or infinite (never silently clipped).
    #[error(
        "non-finite action component {component} = {value} (environment {instance}); actions \
         must be finite numbers"
    )]
    NonFiniteAction {
        /// Index of the environment instance (0 for a single environment).
        instance: usize,
        /// Index of the action component.
        component: usize,
        value: f64,
    },
    /// The action has the wrong number of components.
    #[error("action has {found} components, expected {expected}")]
    ActionShape { expected: usize, found: usize },
    /// `step` was called on an episode that has already terminated or been truncated.
    #[error("step called after the episode ended (terminated or truncated): call reset first")]
    EpisodeOver,
    /// A setting is invalid (a configuration field or a constructor argument).
    #[error("invalid environment setting `{}`: {}", .0.field, .0.reason)]
    InvalidConfig(FieldError),
    /// A start or goal passed to `reset_to` is not a free position of the map.
    #[error(
        "{what} ({x}, {y}) is not a free position of the map (outside the shrunk world or \
         inside a grown obstacle)"
    )]
    InvalidPosition { what: &'static str, x: f64, y: f64 },
    /// A map with movers given to the vectorised world, which simulates static maps only.
    #[error(
        "map `{map}` has {count} movers: the vectorised world simulates static maps only \
         (use PathWorld, which moves them)"
    )]
    MoversUnsupported { map: String, count: usize },
}

impl Error {
    pub fn new(kind: ErrorKind) -> Self {
        Self { kind }
    }

    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    pub(crate) fn config(field: &'static str, reason: impl Into<String>) -> Self {
        Self::new(ErrorKind::InvalidConfig(FieldError::new(field, reason)))
    }
}

impl From<FieldError> for Error {
    fn from(e: FieldError) -> Self {
        Self::new(ErrorKind::InvalidConfig(e))
    }
}
