//! The planners' error: a [`struct Error`](Error) wrapping a non-exhaustive [`ErrorKind`]
//! (the ripgrep layout), so new failure modes can be added without breaking callers.

/// An error from a planner: no path exists (as far as the planner can tell), a local
/// planner got stuck, or the planner was configured with values it cannot work with.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{kind}")]
pub struct Error {
    kind: ErrorKind,
}

/// What went wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The planner found no collision-free path from the start to the goal.
    ///
    /// For the exact planner this proves the goal unreachable; for an approximate planner
    /// (grid A*) it only means the planner's discretisation has no path.
    #[error("{planner}: no collision-free path from the start to the goal")]
    NoPath {
        /// The planner's [`name`](crate::Planner::name).
        planner: &'static str,
    },
    /// A configuration value the planner cannot use.
    #[error("invalid planner configuration, field `{field}`: {reason}")]
    InvalidConfig {
        /// The configuration field, as named in the planner's struct.
        field: &'static str,
        /// Why the value was rejected, including the value.
        reason: String,
    },
    /// A local planner stopped short of the goal: the artificial potential field
    /// ([`Apf`](crate::Apf)) settled in a local minimum of its potential (or ran out of
    /// iterations) at (`x`, `y`) after `steps` steps.
    #[error("APF stuck in a local minimum at ({x:.3}, {y:.3}) after {steps} steps")]
    Stuck {
        /// Where the robot stopped, x.
        x: f64,
        /// Where the robot stopped, y.
        y: f64,
        /// How many steps it had taken.
        steps: usize,
    },
}

impl Error {
    /// An error of this kind.
    pub fn new(kind: ErrorKind) -> Self {
        Self { kind }
    }

    /// Shorthand for [`ErrorKind::NoPath`].
    pub fn no_path(planner: &'static str) -> Self {
        Self::new(ErrorKind::NoPath { planner })
    }

    /// Shorthand for [`ErrorKind::InvalidConfig`].
    pub fn invalid_config(field: &'static str, reason: impl Into<String>) -> Self {
        Self::new(ErrorKind::InvalidConfig {
            field,
            reason: reason.into(),
        })
    }

    /// Shorthand for [`ErrorKind::Stuck`].
    pub fn stuck(x: f64, y: f64, steps: usize) -> Self {
        Self::new(ErrorKind::Stuck { x, y, steps })
    }

    /// What went wrong.
    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    /// The error says that no path was found.
    pub fn is_no_path(&self) -> bool {
        matches!(self.kind, ErrorKind::NoPath { .. })
    }

    /// The error says that a local planner got stuck short of the goal.
    pub fn is_stuck(&self) -> bool {
        matches!(self.kind, ErrorKind::Stuck { .. })
    }
}

impl From<ErrorKind> for Error {
    fn from(kind: ErrorKind) -> Self {
        Self::new(kind)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_planner_and_the_field() {
        assert_eq!(
            Error::no_path("exact").to_string(),
            "exact: no collision-free path from the start to the goal"
        );
        let e = Error::invalid_config("resolution", "must be positive, found 0");
        assert_eq!(
            e.to_string(),
            "invalid planner configuration, field `resolution`: must be positive, found 0"
        );
        assert!(!e.is_no_path());
        let e = Error::stuck(4.5, 5.0, 120);
        assert_eq!(
            e.to_string(),
            "APF stuck in a local minimum at (4.500, 5.000) after 120 steps"
        );
        assert!(e.is_stuck() && !e.is_no_path());
    }
}
