//! The error type of the `nn` module.

/// An error from building networks or restoring them and their optimiser state from
/// tensors.
///
/// What went wrong is in [`NnError::kind`]; the `Display` form names the tensor and the
/// problem, ready to show to a user.
#[derive(Debug, thiserror::Error)]
#[error(transparent)]
pub struct NnError {
    kind: NnErrorKind,
}

/// The kinds of [`NnError`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum NnErrorKind {
    /// A tensor has another shape than the network expects (or its data length does not
    /// match its shape).
    #[error("tensor '{name}': expected shape {expected:?}, found {found:?}")]
    Shape {
        /// The tensor's name.
        name: String,
        /// The shape expected.
        expected: Vec<usize>,
        /// The shape found.
        found: Vec<usize>,
    },
    /// A tensor the network needs is not in the checkpoint.
    #[error("tensor '{name}' is missing")]
    MissingTensor {
        /// The tensor's name.
        name: String,
    },
    /// A tensor holds a value it cannot have (a step count that is negative, fractional
    /// or absurdly large).
    #[error("tensor '{name}': {reason}")]
    InvalidValue {
        /// The tensor's name.
        name: String,
        /// What is wrong with its value.
        reason: String,
    },
    /// A network specification is unusable (fewer than two sizes, a zero size).
    #[error("invalid network spec: {reason}")]
    InvalidSpec {
        /// What is wrong with it.
        reason: String,
    },
    /// A flat parameter or optimizer-state vector has the wrong length.
    #[error("{what}: expected {expected} values, found {found}")]
    Length {
        /// Which vector.
        what: String,
        /// The length expected.
        expected: usize,
        /// The length found.
        found: usize,
    },
}

impl NnError {
    /// What went wrong.
    pub fn kind(&self) -> &NnErrorKind {
        &self.kind
    }

    /// The kind, by value.
    pub fn into_kind(self) -> NnErrorKind {
        self.kind
    }

    /// An [`NnErrorKind::Shape`] error.
    pub fn shape(name: impl Into<String>, expected: Vec<usize>, found: Vec<usize>) -> Self {
        NnErrorKind::Shape {
            name: name.into(),
            expected,
            found,
        }
        .into()
    }

    /// An [`NnErrorKind::InvalidValue`] error.
    pub fn invalid_value(name: impl Into<String>, reason: impl Into<String>) -> Self {
        NnErrorKind::InvalidValue {
            name: name.into(),
            reason: reason.into(),
        }
        .into()
    }

    /// An [`NnErrorKind::MissingTensor`] error.
    pub fn missing(name: impl Into<String>) -> Self {
        NnErrorKind::MissingTensor { name: name.into() }.into()
    }

    /// An [`NnErrorKind::Length`] error.
    pub fn length(what: impl Into<String>, expected: usize, found: usize) -> Self {
        NnErrorKind::Length {
            what: what.into(),
            expected,
            found,
        }
        .into()
    }
}

impl From<NnErrorKind> for NnError {
    fn from(kind: NnErrorKind) -> Self {
        NnError { kind }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_the_tensor_and_the_shapes() {
        let e = NnError::shape("critic.0.weight", vec![128, 6], vec![128, 5]);
        assert!(e.to_string().contains("critic.0.weight"));
        assert!(matches!(e.kind(), NnErrorKind::Shape { .. }));
    }
}
