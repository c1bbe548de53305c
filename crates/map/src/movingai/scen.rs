//! MovingAI `.scen` scenario files: [`ScenarioFile`], read with every error naming the
//! file, line, column and field, and checked against their map.

use std::path::{Path, PathBuf};

use super::cell::Cell;
use super::grid::GridMap;
use super::read::{file_lines, header_found, load_grid_map, src_line_count};
use crate::error::{Error, ErrorKind};

/// One scenario row: a start and goal cell on a map and the published optimal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The 1-based line of the row in its file.
    pub line: usize,
    /// The row's bucket (its optimal length's band).
    pub bucket: u64,
    /// The map as the row names it.
    pub map: String,
    /// The map's width and height as the row gives them.
    pub width: usize,
    pub height: usize,
    pub start: Cell,
    pub goal: Cell,
    /// The length of an 8-connected shortest path without corner cutting (straight steps
    /// 1, diagonal steps sqrt(2)).
    pub optimal_length: f64,
    /// The 1-based column at which each field starts, for errors found later.
    columns: [usize; 9],
}

/// A scenario file: its rows, all on one map.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioFile {
    /// The file it was read from, if any.
    pub source: Option<PathBuf>,
    pub scenarios: Vec<Scenario>,
}

/// The fields of a row, in order: names used in errors.
const FIELDS: [&str; 9] = [
    "bucket",
    "map",
    "map width",
    "map height",
    "start x",
    "start y",
    "goal x",
    "goal y",
    "optimal length",
];

/// The file name a row's map name ends in (`maps/den312d.map` and `den312d.map` name the
/// same map).
fn base_name(name: &str) -> &str {
    name.rsplit(['/', '\\']).next().unwrap_or(name)
}

impl ScenarioFile {
    /// Reads a scenario file's text: the header `version 1` (or `version 1.0`), then rows
    /// of 9 tab-separated fields (empty lines are skipped). Checks what a row alone can
    /// say: numbers, start and goal inside the row's own width and height, a finite
    /// non-negative optimal length, and every row naming the same map (by file name).
    /// `origin` names the source in errors.
    ///
    /// # Errors
    /// The first problem, naming the file, line, column and field.
    pub fn parse(src: &str, origin: Option<&Path>) -> Result<Self, Error> {
        let mut lines = file_lines(src);
        let (n, header) = lines.next().unwrap_or((src_line_count(src) + 1, ""));
        let words: Vec<&str> = header.split_whitespace().collect();
        if !(words == ["version", "1"] || words == ["version", "1.0"]) {
            let kind = header_found("the line `version 1` (or `version 1.0`)", header);
            return Err(Error::new(kind).with_line(n).with_column(1).or_file(origin));
        }
        let mut scenarios: Vec<Scenario> = Vec::new();
        for (n, line) in lines {
            if line.trim().is_empty() {
                continue;
            }
            let row = parse_row(n, line).map_err(|e| e.with_line(n).or_file(origin))?;
            if let Some(first) = scenarios.first() {
                if base_name(&row.map) != base_name(&first.map) {
                    let kind = ErrorKind::OtherMap {
                        found: row.map.clone(),
                        expected: format!(
                            "the file's first row (line {}) names {:?}",
                            first.line, first.map
                        ),
                    };
                    return Err(at_field(kind, line, 1).with_line(n).or_file(origin));
                }
            }
            scenarios.push(row);
        }
        Ok(Self {
            source: origin.map(Path::to_path_buf),
            scenarios,
        })
    }

    /// Reads a scenario file ([`ScenarioFile::parse`]).
    ///
    /// # Errors
    /// [`ErrorKind::ScenarioIo`] when the file cannot be read, and every error of
    /// [`ScenarioFile::parse`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let bytes = std::fs::read(path)
            .map_err(|e| Error::new(ErrorKind::ScenarioIo(e)).with_file(path))?;
        Self::parse(&String::from_utf8_lossy(&bytes), Some(path))
    }

    /// The map as the rows name it (`None` for a file without rows).
    pub fn map_name(&self) -> Option<&str> {
        self.scenarios.first().map(|s| s.map.as_str())
    }

    /// The path of the map file: the rows' map name taken relative to the scenario file's
    /// directory, or, when no file is there, its file name alone in that directory (a
    /// name with directories, `maps/x.map`, for a map beside the scenario file).
    ///
    /// # Errors
    /// [`ErrorKind::NoScenarios`] for a file without rows.
    pub fn map_path(&self) -> Result<PathBuf, Error> {
        let name = self
            .map_name()
            .ok_or_else(|| Error::new(ErrorKind::NoScenarios).or_file(self.source.as_deref()))?;
        let dir = self
            .source
            .as_deref()
            .and_then(Path::parent)
            .unwrap_or(Path::new(""));
        let full = dir.join(name);
        Ok(if full.is_file() {
            full
        } else {
            dir.join(base_name(name))
        })
    }

    /// Checks every row against `map`: the row's width and height are the map's, its
    /// start and goal passable cells of it.
    ///
    /// # Errors
    /// The first row that does not fit, naming the file, line, column and field.
    pub fn check(&self, map: &GridMap) -> Result<(), Error> {
        let origin = self.source.as_deref();
        for s in &self.scenarios {
            let locate = |e: Error, field: usize| {
                e.with_line(s.line)
                    .with_column(s.columns[field])
                    .with_field(FIELDS[field])
                    .or_file(origin)
            };
            if (s.width, s.height) != (map.width(), map.height()) {
                let kind = ErrorKind::MapSize {
                    row_width: s.width,
                    row_height: s.height,
                    map: map.name().into(),
                    map_width: map.width(),
                    map_height: map.height(),
                };
                return Err(locate(Error::new(kind), 2));
            }
            for (field, cell) in [(4, s.start), (6, s.goal)] {
                map.check_endpoint(cell).map_err(|e| locate(e, field))?;
            }
        }
        Ok(())
    }

    /// Checks that every row names the map file `map_path` (by file name).
    ///
    /// # Errors
    /// [`ErrorKind::OtherMap`] for the first row naming another.
    pub fn check_map_name(&self, map_path: &Path) -> Result<(), Error> {
        let given = map_path.file_name().map(|n| n.to_string_lossy());
        for s in &self.scenarios {
            if given.as_deref() != Some(base_name(&s.map)) {
                let kind = ErrorKind::OtherMap {
                    found: s.map.clone(),
                    expected: format!("the map given is {}", map_path.display()),
                };
                return Err(Error::new(kind)
                    .with_line(s.line)
                    .with_column(s.columns[1])
                    .with_field(FIELDS[1])
                    .or_file(self.source.as_deref()));
            }
        }
        Ok(())
    }
}

/// Reads a scenario file and the map its rows name ([`ScenarioFile::map_path`]), and
/// checks every row against it.
///
/// # Errors
/// Every error of [`ScenarioFile::load`], [`load_grid_map`] and [`ScenarioFile::check`];
/// [`ErrorKind::NoScenarios`] for a file without rows.
pub fn load_scenarios(path: impl AsRef<Path>) -> Result<(ScenarioFile, GridMap), Error> {
    let file = ScenarioFile::load(path)?;
    let map = load_grid_map(file.map_path()?)?;
    file.check(&map)?;
    Ok((file, map))
}

/// Reads a scenario file whose rows must all name the map file `map_path`, reads that map
/// and checks every row against it.
///
/// # Errors
/// Those of [`load_scenarios`], and [`ErrorKind::OtherMap`] for a row naming another map.
pub fn load_scenarios_with_map(
    path: impl AsRef<Path>,
    map_path: impl AsRef<Path>,
) -> Result<(ScenarioFile, GridMap), Error> {
    let map_path = map_path.as_ref();
    let file = ScenarioFile::load(path)?;
    file.check_map_name(map_path)?;
    let map = load_grid_map(map_path)?;
    file.check(&map)?;
    Ok((file, map))
}

/// The 1-based column at which field `field` of a row starts.
fn column_of(line: &str, field: usize) -> usize {
    line.split('\t')
        .take(field)
        .map(|f| f.chars().count() + 1)
        .sum::<usize>()
        + 1
}

/// An error about field `field` of a row, naming its column and field.
fn at_field(kind: ErrorKind, line: &str, field: usize) -> Error {
    let column = column_of(line, field);
    Error::new(kind)
        .with_column(column)
        .with_field(FIELDS[field])
}

/// One row (`n` its line number, for [`Scenario::line`]); errors carry column and field.
fn parse_row(n: usize, line: &str) -> Result<Scenario, Error> {
    let fields: Vec<&str> = line.split('\t').collect();
    if fields.len() != FIELDS.len() {
        let column = if fields.len() < FIELDS.len() {
            line.chars().count() + 1
        } else {
            column_of(line, FIELDS.len())
        };
        return Err(Error::new(ErrorKind::FieldCount {
            found: fields.len(),
        })
        .with_column(column));
    }
    let number = |i: usize, expected: &'static str| -> Result<u64, Error> {
        fields[i].trim().parse::<u64>().map_err(|_| {
            let kind = ErrorKind::BadNumber {
                found: fields[i].to_string(),
                expected,
            };
            at_field(kind, line, i)
        })
    };
    let whole = "a whole number";
    let bucket = number(0, whole)?;
    let map = fields[1].trim().to_string();
    if map.is_empty() {
        let kind = ErrorKind::BadNumber {
            found: fields[1].to_string(),
            expected: "a map file name",
        };
        return Err(at_field(kind, line, 1));
    }
    let size = |i: usize| -> Result<usize, Error> {
        match number(i, "a positive whole number")? {
            0 => Err(at_field(
                ErrorKind::BadNumber {
                    found: fields[i].to_string(),
                    expected: "a positive whole number",
                },
                line,
                i,
            )),
            v => usize::try_from(v).map_err(|_| {
                let kind = ErrorKind::BadNumber {
                    found: fields[i].to_string(),
                    expected: "a size that fits in memory",
                };
                at_field(kind, line, i)
            }),
        }
    };
    let (width, height) = (size(2)?, size(3)?);
    let mut cells = [Cell::new(0, 0); 2];
    for (k, cell) in cells.iter_mut().enumerate() {
        let (ix, iy) = (4 + 2 * k, 5 + 2 * k);
        let (x, y) = (number(ix, whole)?, number(iy, whole)?);
        let out = |i: usize| {
            let kind = ErrorKind::CellOutOfBounds {
                x: usize::try_from(x).unwrap_or(usize::MAX),
                y: usize::try_from(y).unwrap_or(usize::MAX),
                width,
                height,
            };
            at_field(kind, line, i)
        };
        if x >= width as u64 {
            return Err(out(ix));
        }
        if y >= height as u64 {
            return Err(out(iy));
        }
        // Both are below a usize, so they fit.
        *cell = Cell::new(x as usize, y as usize);
    }
    let raw = fields[8].trim();
    let optimal_length: f64 = raw.parse().map_err(|_| {
        let kind = ErrorKind::BadNumber {
            found: fields[8].to_string(),
            expected: "a number",
        };
        at_field(kind, line, 8)
    })?;
    if !optimal_length.is_finite() {
        let kind = ErrorKind::NonFinite {
            value: optimal_length,
        };
        return Err(at_field(kind, line, 8));
    }
    if optimal_length < 0.0 {
        let kind = ErrorKind::OutOfRange {
            value: optimal_length,
            expected: "a non-negative optimal length",
        };
        return Err(at_field(kind, line, 8));
    }
    Ok(Scenario {
        line: n,
        bucket,
        map,
        width,
        height,
        start: cells[0],
        goal: cells[1],
        optimal_length,
        columns: std::array::from_fn(|i| column_of(line, i)),
    })
}
