//! The map crate's error: what went wrong, and where (file, field, line).

use std::path::{Path, PathBuf};

/// An error from loading, validating or querying a map.
///
/// Carries where the problem is as precisely as known: the file, the field
/// (`obstacles[2].min`, `goal`, ...) and the 1-based line in the file; its message is
/// `file, line N, field `f`: what` with the parts known.
#[derive(Debug, thiserror::Error)]
#[error("{}{kind}", location(.file, .line, .field))]
pub struct Error {
    #[source]
    kind: ErrorKind,
    file: Option<PathBuf>,
    field: Option<String>,
    line: Option<usize>,
}

/// `file, line N, field `f`: ` with the parts known (empty when none is).
fn location(file: &Option<PathBuf>, line: &Option<usize>, field: &Option<String>) -> String {
    let mut parts = Vec::new();
    if let Some(file) = file {
        parts.push(file.display().to_string());
    }
    if let Some(line) = line {
        parts.push(format!("line {line}"));
    }
    if let Some(field) = field {
        parts.push(format!("field `{field}`"));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!("{}: ", parts.join(", "))
    }
}

/// What went wrong.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file could not be read.
    #[error("cannot read the map file: {0}")]
    Io(#[source] std::io::Error),
    /// TOML syntax or schema error (unknown field, wrong type, missing field).
    #[error("{0}")]
    Parse(String),
    /// A point or corner that is not exactly two numbers `[x, y]`.
    #[error("expected exactly 2 numbers `[x, y]`, found {found} (nothing is dropped or guessed)")]
    PointLength { found: usize },
    /// A number is NaN or infinite.
    #[error("expected a finite number, found {value}")]
    NonFinite { value: f64 },
    /// A number that must be non-negative (or positive) is not.
    #[error("expected {expected}, found {value}")]
    OutOfRange { value: f64, expected: &'static str },
    /// An obstacle whose min corner is not strictly below its max corner.
    #[error("obstacle min {min:?} must be strictly below max {max:?} in both x and y")]
    EmptyObstacle { min: [f64; 2], max: [f64; 2] },
    /// An obstacle that does not overlap the world at all.
    #[error("obstacle from {min:?} to {max:?} lies wholly outside the world")]
    ObstacleOutsideWorld { min: [f64; 2], max: [f64; 2] },
    /// A point outside the world shrunk by the robot's clearance.
    #[error(
        "{point:?} is outside the world shrunk by the robot's clearance, x in [{}, {}], y in \
         [{}, {}]",
        bounds[0], bounds[2], bounds[1], bounds[3]
    )]
    OutsideWorld { point: [f64; 2], bounds: [f64; 4] },
    /// A point strictly inside the grown obstacle with this index.
    #[error("{point:?} is inside obstacle {obstacle} grown by the robot's clearance")]
    InsideObstacle { point: [f64; 2], obstacle: usize },
    /// The start is already within `goal_tolerance` of the goal.
    #[error(
        "the start is already within goal_tolerance {tolerance} of the goal (distance \
         {distance:.3}): there is nothing to learn"
    )]
    StartAtGoal { distance: f64, tolerance: f64 },
    /// No collision-free path joins start and goal.
    #[error("no collision-free path joins the start and the goal: the goal is unreachable")]
    Unreachable,
}

impl Error {
    pub fn new(kind: ErrorKind) -> Self {
        Self {
            kind,
            file: None,
            field: None,
            line: None,
        }
    }

    pub fn with_file(mut self, file: impl Into<PathBuf>) -> Self {
        self.file = Some(file.into());
        self
    }

    /// Sets the file if none is set yet.
    pub fn or_file(mut self, file: Option<&Path>) -> Self {
        if self.file.is_none() {
            self.file = file.map(Path::to_path_buf);
        }
        self
    }

    pub fn with_field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }

    pub fn with_line(mut self, line: usize) -> Self {
        self.line = Some(line);
        self
    }

    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    pub fn file(&self) -> Option<&Path> {
        self.file.as_deref()
    }

    pub fn field(&self) -> Option<&str> {
        self.field.as_deref()
    }

    pub fn line(&self) -> Option<usize> {
        self.line
    }
}
