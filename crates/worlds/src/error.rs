//! [`WorldsError`]: a family spec that cannot be read or used, or a map that could not be
//! generated, each message complete on its own (file, line, `--set`, key).

use std::path::PathBuf;

use rlpath_core::FieldError;

/// What went wrong while reading a family spec or generating a map.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WorldsError {
    /// A file or directory that could not be read (or a directory without maps).
    #[error("{}: {message}", .path.display())]
    Io { path: PathBuf, message: String },
    /// TOML syntax or schema: an unknown or missing key, a value of the wrong type, an
    /// array of another length.
    #[error("{}{message}", location(.set, .file, .line, .key))]
    Parse {
        /// The `--set` override the problem came from.
        set: Option<String>,
        file: Option<PathBuf>,
        line: Option<usize>,
        /// The full key (`maps.door_width`), when known.
        key: Option<String>,
        message: String,
    },
    /// A parameter that cannot be used (out of its range, impossible with the others),
    /// named by its full key.
    #[error("{0}")]
    Invalid(FieldError),
    /// [`WorldsError::Invalid`] with where the parameter was given: a `--set`, or a file
    /// and its line.
    #[error("{}{error}", location(.set, .file, .line, &None))]
    InvalidAt {
        set: Option<String>,
        file: Option<PathBuf>,
        line: Option<usize>,
        error: FieldError,
    },
    /// Maps that cannot be used together (different goal tolerances).
    #[error("{0}")]
    Mixed(String),
    /// A map file that cannot be used (its own error names the file, line and field).
    #[error(transparent)]
    Map(Box<rlpath_map::Error>),
    /// A family or split name that is none of the known ones.
    #[error("unknown {what} `{found}`: expected one of {expected}")]
    UnknownName {
        what: &'static str,
        found: String,
        expected: &'static str,
    },
    /// A map index beyond the last one with its own random streams.
    #[error("map index {index} is too large: at most {max}")]
    IndexTooLarge { index: u64, max: u64 },
    /// Every layout tried failed (placement, or no start/goal pair): the parameters are
    /// (nearly) impossible. `field` names the most likely culprit.
    #[error(
        "{name}: no valid map in {layouts} layouts ({detail}); the likely cause is `{field}`: \
         {hint}"
    )]
    Exhausted {
        name: String,
        field: &'static str,
        layouts: usize,
        detail: String,
        hint: String,
    },
    /// [`crate::draw_pair`] found no free, reachable pair far enough apart.
    #[error(
        "{map}: no free, reachable start/goal pair at least `min_distance` = {min_distance} \
         apart in {tries} tries ({detail})"
    )]
    NoPair {
        map: String,
        min_distance: f64,
        tries: usize,
        detail: String,
    },
    /// A generated map failed the map crate's validation: a bug in this crate.
    #[error("generated map {name} is invalid (a bug in rlpath-worlds): {source}")]
    Bug {
        name: String,
        #[source]
        source: Box<rlpath_map::Error>,
    },
}

impl From<rlpath_map::Error> for WorldsError {
    fn from(e: rlpath_map::Error) -> Self {
        WorldsError::Map(Box::new(e))
    }
}

/// `--set `s`, file, line N, key `k`: ` with the parts known (empty when none is).
fn location(
    set: &Option<String>,
    file: &Option<PathBuf>,
    line: &Option<usize>,
    key: &Option<String>,
) -> String {
    let mut parts = Vec::new();
    if let Some(s) = set {
        parts.push(format!("--set `{s}`"));
    }
    if let Some(f) = file {
        parts.push(f.display().to_string());
    }
    if let Some(l) = line {
        parts.push(format!("line {l}"));
    }
    if let Some(k) = key {
        parts.push(format!("key `{k}`"));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!("{}: ", parts.join(", "))
    }
}

impl WorldsError {
    /// A validation error, where it was given not (yet) known.
    pub fn invalid(error: FieldError) -> Self {
        WorldsError::Invalid(error)
    }

    /// The full key of the parameter the error is about (`maps.door_width`), when it is
    /// about one.
    pub fn field(&self) -> Option<&str> {
        match self {
            WorldsError::Parse { key, .. } => key.as_deref(),
            WorldsError::Invalid(error) | WorldsError::InvalidAt { error, .. } => {
                Some(error.field.as_ref())
            }
            WorldsError::Map(e) => e.field(),
            WorldsError::Exhausted { field, .. } => Some(field),
            WorldsError::NoPair { .. } => Some("min_distance"),
            _ => None,
        }
    }

    /// The line in the spec file, when known.
    pub fn line(&self) -> Option<usize> {
        match self {
            WorldsError::Parse { line, .. } | WorldsError::InvalidAt { line, .. } => *line,
            WorldsError::Map(e) => e.line(),
            _ => None,
        }
    }

    /// The spec is unusable as written (a usage error), rather than a generation failing.
    pub fn is_spec_error(&self) -> bool {
        matches!(
            self,
            WorldsError::Io { .. }
                | WorldsError::Parse { .. }
                | WorldsError::Invalid(_)
                | WorldsError::InvalidAt { .. }
                | WorldsError::UnknownName { .. }
                | WorldsError::IndexTooLarge { .. }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_where_and_what() {
        let e = WorldsError::InvalidAt {
            set: None,
            file: Some("fam.toml".into()),
            line: Some(4),
            error: FieldError::new("maps.door_width", "must be wider than the robot"),
        };
        assert_eq!(
            e.to_string(),
            "fam.toml, line 4: `maps.door_width` must be wider than the robot"
        );
        assert_eq!(e.field(), Some("maps.door_width"));
        let e = WorldsError::Parse {
            set: Some("maps.foo=1".into()),
            file: None,
            line: None,
            key: Some("maps.foo".into()),
            message: "unknown field".into(),
        };
        assert_eq!(
            e.to_string(),
            "--set `maps.foo=1`, key `maps.foo`: unknown field"
        );
        assert!(e.is_spec_error());
    }
}
