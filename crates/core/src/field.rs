//! [`FieldError`]: the one error every configuration section's `validate` returns.

/// A setting that cannot be used: the field, named as in its configuration section
/// (`max_steps`, `tau`, `capacity.episodes`), and why. The run configuration names it in
/// full (`env.max_steps`) with where it was given.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("`{field}` {reason}")]
pub struct FieldError {
    pub field: std::borrow::Cow<'static, str>,
    pub reason: String,
}

impl FieldError {
    pub fn new(
        field: impl Into<std::borrow::Cow<'static, str>>,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            reason: reason.into(),
        }
    }
}
