//! The environment crate's error type.

use std::fmt;

/// An error from configuring or stepping an environment.
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    kind: ErrorKind,
}

/// What went wrong.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// An action component is NaN or infinite (never silently clipped).
    NonFiniteAction {
        /// Index of the environment instance (0 for a single environment).
        instance: usize,
        /// Index of the action component.
        component: usize,
        value: f64,
    },
    /// The action has the wrong number of components.
    ActionShape { expected: usize, found: usize },
    /// `step` was called on an episode that has already terminated or been truncated.
    EpisodeOver,
    /// A configuration field is invalid.
    InvalidConfig { field: &'static str, reason: String },
    /// A start or goal passed to `reset_to` is not a free position of the map.
    InvalidPosition { what: &'static str, x: f64, y: f64 },
}

impl Error {
    pub fn new(kind: ErrorKind) -> Self {
        Self { kind }
    }

    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    pub(crate) fn config(field: &'static str, reason: impl Into<String>) -> Self {
        Self::new(ErrorKind::InvalidConfig {
            field,
            reason: reason.into(),
        })
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            ErrorKind::NonFiniteAction {
                instance,
                component,
                value,
            } => write!(
                f,
                "non-finite action component {component} = {value} (environment {instance}); \
                 actions must be finite numbers"
            ),
            ErrorKind::ActionShape { expected, found } => {
                write!(f, "action has {found} components, expected {expected}")
            }
            ErrorKind::EpisodeOver => write!(
                f,
                "step called after the episode ended (terminated or truncated): call reset first"
            ),
            ErrorKind::InvalidConfig { field, reason } => {
                write!(f, "invalid environment setting `{field}`: {reason}")
            }
            ErrorKind::InvalidPosition { what, x, y } => write!(
                f,
                "{what} ({x}, {y}) is not a free position of the map (outside the shrunk \
                 world or inside a grown obstacle)"
            ),
        }
    }
}

impl std::error::Error for Error {}
