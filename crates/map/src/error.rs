//! The map crate's error: what went wrong, and where (file, field, line).

use std::path::{Path, PathBuf};

/// An error from loading, validating or querying a map.
///
/// Carries where the problem is as precisely as known: the file, the field
/// (`obstacles[2].min`, `goal`, `start x`, ...), the 1-based line in the file and, for the
/// line-oriented MovingAI files, the 1-based column (in characters); its message is
/// `file, line N, column C, field `f`: what` with the parts known.
#[derive(Debug, thiserror::Error)]
#[error("{}{kind}", location(.file, .line, .column, .field))]
pub struct Error {
    #[source]
    kind: ErrorKind,
    file: Option<PathBuf>,
    field: Option<String>,
    // u32 keeps the error small (clippy's `result_large_err`); no file has more lines.
    line: Option<u32>,
    column: Option<u32>,
}

/// `file, line N, column C, field `f`: ` with the parts known (empty when none is).
fn location(
    file: &Option<PathBuf>,
    line: &Option<u32>,
    column: &Option<u32>,
    field: &Option<String>,
) -> String {
    let mut parts = Vec::new();
    if let Some(file) = file {
        parts.push(file.display().to_string());
    }
    if let Some(line) = line {
        parts.push(format!("line {line}"));
    }
    if let Some(column) = column {
        parts.push(format!("column {column}"));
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
    /// A MovingAI scenario file could not be read.
    #[error("cannot read the scenario file: {0}")]
    ScenarioIo(#[source] std::io::Error),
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
    /// A mover with fewer than two waypoints.
    #[error("a mover's path needs at least two waypoints, found {found}")]
    MoverWaypoints { found: usize },
    /// A mover so fast that it runs round its course more than
    /// [`crate::mover::MAX_TURNS_PER_STEP`] times a step.
    #[error(
        "a speed of {speed} units per step runs round the mover's course of {period} units \
         more than 1000 times a step"
    )]
    MoverTooFast { speed: f64, period: f64 },
    /// A mover whose rectangle, grown by the robot's clearance, covers the start at step 0.
    #[error("the mover covers the start at step 0 (its rectangle grown by the robot's clearance)")]
    MoverCoversStart,
    /// A mover that covers the goal at every instant.
    #[error(
        "the mover covers the goal at every step (its rectangle grown by the robot's clearance, \
         over its whole course): the goal can never be reached"
    )]
    MoverCoversGoal,
    /// No collision-free path joins start and goal.
    #[error("no collision-free path joins the start and the goal: the goal is unreachable")]
    Unreachable,
    /// A MovingAI `.map` or `.scen` header line that is not what the format says.
    #[error("expected {expected}, found {found}")]
    Header {
        expected: &'static str,
        found: String,
    },
    /// A MovingAI `.map` grid row with another number of characters than `width`.
    #[error("expected a row of {expected} characters (the map's width), found {found}")]
    RowLength { expected: usize, found: usize },
    /// A MovingAI `.map` with another number of grid rows than `height`.
    #[error("expected {expected} grid rows (the map's height), found {found}")]
    RowCount { expected: usize, found: usize },
    /// A character of a MovingAI grid that is neither passable nor blocked.
    #[error(
        "unknown map character {found:?} (passable: `.`, `G`, `S`; blocked: `@`, `O`, `T`, `W`)"
    )]
    UnknownCell { found: char },
    /// A MovingAI grid with no two connected passable cells, so no start and goal.
    #[error(
        "the grid has no two connected passable cells, so there is no start and goal to choose"
    )]
    NoStartGoal,
    /// A MovingAI `.scen` row with another number of tab-separated fields than 9.
    #[error(
        "expected 9 tab-separated fields (bucket, map, width, height, start x, start y, goal \
         x, goal y, optimal length), found {found}"
    )]
    FieldCount { found: usize },
    /// A field that is not the number it must be.
    #[error("expected {expected}, found {found:?}")]
    BadNumber {
        found: String,
        expected: &'static str,
    },
    /// A grid cell outside the map.
    #[error("cell ({x}, {y}) is outside the {width} x {height} grid")]
    CellOutOfBounds {
        x: usize,
        y: usize,
        width: usize,
        height: usize,
    },
    /// A start or goal on a blocked cell.
    #[error("cell ({x}, {y}) is blocked ({found:?}), a start or goal must be passable")]
    CellBlocked { x: usize, y: usize, found: char },
    /// A scenario row whose map size is not its map's.
    #[error(
        "the row says the map is {row_width} x {row_height}, but {map} is {map_width} x \
         {map_height}"
    )]
    MapSize {
        row_width: usize,
        row_height: usize,
        map: Box<str>,
        map_width: usize,
        map_height: usize,
    },
    /// A MovingAI `.scen` file with no rows after its header, so it names no map.
    #[error("the scenario file has no rows after its header, so it names no map")]
    NoScenarios,
    /// A scenario row naming another map than the rest of its file, or than the map given.
    #[error("the row names the map {found:?}, but {expected}")]
    OtherMap { found: String, expected: String },
}

impl Error {
    pub fn new(kind: ErrorKind) -> Self {
        Self {
            kind,
            file: None,
            field: None,
            line: None,
            column: None,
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
        self.line = Some(u32::try_from(line).unwrap_or(u32::MAX));
        self
    }

    /// The 1-based column (in characters) on [`Error::line`].
    pub fn with_column(mut self, column: usize) -> Self {
        self.column = Some(u32::try_from(column).unwrap_or(u32::MAX));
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
        self.line.map(|l| l as usize)
    }

    pub fn column(&self) -> Option<usize> {
        self.column.map(|c| c as usize)
    }
}
