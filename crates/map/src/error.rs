//! The map crate's error: what went wrong, and where (file, field, line).

use std::fmt;
use std::path::{Path, PathBuf};

/// An error from loading, validating or querying a map.
///
/// Carries where the problem is as precisely as known: the file, the field
/// (`obstacles[2].min`, `goal`, ...) and the 1-based line in the file.
#[derive(Debug)]
pub struct Error {
    kind: ErrorKind,
    file: Option<PathBuf>,
    field: Option<String>,
    line: Option<usize>,
}

/// What went wrong.
#[derive(Debug)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file could not be read.
    Io(std::io::Error),
    /// TOML syntax or schema error (unknown field, wrong type, missing field).
    Parse(String),
    /// A number is NaN or infinite.
    NonFinite { value: f64 },
    /// A number that must be non-negative (or positive) is not.
    OutOfRange { value: f64, expected: &'static str },
    /// An obstacle whose min corner is not strictly below its max corner.
    EmptyObstacle { min: [f64; 2], max: [f64; 2] },
    /// An obstacle that does not overlap the world at all.
    ObstacleOutsideWorld { min: [f64; 2], max: [f64; 2] },
    /// A point outside the world shrunk by the robot's clearance.
    OutsideWorld { point: [f64; 2], bounds: [f64; 4] },
    /// A point strictly inside the grown obstacle with this index.
    InsideObstacle { point: [f64; 2], obstacle: usize },
    /// The start is already within `goal_tolerance` of the goal.
    StartAtGoal { distance: f64, tolerance: f64 },
    /// No collision-free path joins start and goal.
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

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut wrote = false;
        if let Some(file) = &self.file {
            write!(f, "{}", file.display())?;
            wrote = true;
        }
        if let Some(line) = self.line {
            write!(f, "{}line {line}", if wrote { ", " } else { "" })?;
            wrote = true;
        }
        if let Some(field) = &self.field {
            write!(f, "{}field `{field}`", if wrote { ", " } else { "" })?;
            wrote = true;
        }
        if wrote {
            write!(f, ": ")?;
        }
        match &self.kind {
            ErrorKind::Io(e) => write!(f, "cannot read the map file: {e}"),
            ErrorKind::Parse(msg) => write!(f, "{msg}"),
            ErrorKind::NonFinite { value } => write!(f, "expected a finite number, found {value}"),
            ErrorKind::OutOfRange { value, expected } => {
                write!(f, "expected {expected}, found {value}")
            }
            ErrorKind::EmptyObstacle { min, max } => write!(
                f,
                "obstacle min {min:?} must be strictly below max {max:?} in both x and y"
            ),
            ErrorKind::ObstacleOutsideWorld { min, max } => write!(
                f,
                "obstacle from {min:?} to {max:?} lies wholly outside the world"
            ),
            ErrorKind::OutsideWorld { point, bounds } => write!(
                f,
                "{point:?} is outside the world shrunk by the robot's clearance, \
                 x in [{}, {}], y in [{}, {}]",
                bounds[0], bounds[2], bounds[1], bounds[3]
            ),
            ErrorKind::InsideObstacle { point, obstacle } => write!(
                f,
                "{point:?} is inside obstacle {obstacle} grown by the robot's clearance"
            ),
            ErrorKind::StartAtGoal {
                distance,
                tolerance,
            } => write!(
                f,
                "the start is already within goal_tolerance {tolerance} of the goal \
                 (distance {distance:.3}): there is nothing to learn"
            ),
            ErrorKind::Unreachable => write!(
                f,
                "no collision-free path joins the start and the goal: the goal is unreachable"
            ),
        }
    }
}

/// No `source()`: the message already ends with the I/O error's text, and a chain printer
/// (`anyhow`'s `{:#}`) would repeat it. The I/O error itself is in [`Error::kind`].
impl std::error::Error for Error {}
