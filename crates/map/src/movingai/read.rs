//! Reading MovingAI `.map` files: [`parse_grid_map`], [`load_grid_map`], and the line
//! helpers the scenario reader shares.

use std::path::Path;

use super::grid::{terrain, GridMap};
use crate::error::{Error, ErrorKind};

/// Reads a MovingAI `.map` grid (see the [module docs](super) for the format). `origin`
/// names the source in errors and gives the grid's name (its file stem; `grid` without).
///
/// # Errors
/// The first problem, naming the file, line and column: a missing or wrong header line,
/// a bad height or width, an unknown terrain character, a row of another length than the
/// width, another number of rows than the height.
pub fn parse_grid_map(src: &str, origin: Option<&Path>) -> Result<GridMap, Error> {
    let at = |kind: ErrorKind, line: usize, column: usize| {
        Error::new(kind)
            .with_line(line)
            .with_column(column)
            .or_file(origin)
    };
    let mut lines = file_lines(src);
    let mut header = |expected: &'static str| {
        let (n, line) = lines.next().unwrap_or((src_line_count(src) + 1, ""));
        (n, line, expected)
    };
    let (n, line, expected) = header("the line `type octile`");
    if line.split_whitespace().collect::<Vec<_>>() != ["type", "octile"] {
        return Err(at(header_found(expected, line), n, 1));
    }
    let mut size = [None, None];
    for _ in 0..2 {
        let (n, line, expected) = header("the line `height H` or `width W`");
        let slot = match line.split_whitespace().next() {
            Some("height") if size[0].is_none() => 0,
            Some("width") if size[1].is_none() => 1,
            _ => return Err(at(header_found(expected, line), n, 1)),
        };
        let words: Vec<(usize, &str)> = words_with_columns(line);
        let (column, value) = words
            .get(1)
            .copied()
            .unwrap_or((line.chars().count() + 1, ""));
        match value.parse::<usize>() {
            Ok(v) if v > 0 && words.len() == 2 => size[slot] = Some(v),
            _ => {
                let kind = ErrorKind::BadNumber {
                    found: line.trim().to_string(),
                    expected: "a positive whole number after `height` or `width`",
                };
                return Err(at(kind, n, column));
            }
        }
    }
    let (n, line, expected) = header("the line `map`");
    if line.trim() != "map" {
        return Err(at(header_found(expected, line), n, 1));
    }
    let [Some(height), Some(width)] = size else {
        return Err(at(
            header_found("the lines `height H` and `width W`", ""),
            n,
            1,
        ));
    };
    let overflow = ErrorKind::BadNumber {
        found: format!("height {height}, width {width}"),
        expected: "a grid whose number of cells fits in memory",
    };
    let cells_len = height
        .checked_mul(width)
        .ok_or_else(|| at(overflow, n, 1))?;
    let mut cells = Vec::with_capacity(cells_len.min(src.len()));
    let mut rows = 0;
    let mut last = n;
    for (n, line) in lines.by_ref().take(height) {
        last = n;
        let mut found = 0;
        for c in line.chars() {
            found += 1;
            if found > width {
                break;
            }
            if terrain(c).is_none() {
                return Err(at(ErrorKind::UnknownCell { found: c }, n, found));
            }
            // Every terrain character is ASCII.
            cells.push(c as u8);
        }
        let found = line.chars().count();
        if found != width {
            let kind = ErrorKind::RowLength {
                expected: width,
                found,
            };
            return Err(at(kind, n, found.min(width) + 1));
        }
        rows += 1;
    }
    if rows < height {
        let kind = ErrorKind::RowCount {
            expected: height,
            found: rows,
        };
        return Err(at(kind, last + 1, 1));
    }
    let extra: Vec<usize> = lines
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(n, _)| n)
        .collect();
    if let Some(&first) = extra.first() {
        let kind = ErrorKind::RowCount {
            expected: height,
            found: height + extra.len(),
        };
        return Err(at(kind, first, 1));
    }
    let name = origin
        .and_then(|p| p.file_stem())
        .map_or("grid".into(), |s| s.to_string_lossy().into_owned());
    Ok(GridMap::from_parts(name, width, height, cells))
}

/// Reads a MovingAI `.map` file ([`parse_grid_map`]); bytes that are not UTF-8 become
/// U+FFFD, an unknown character with its line and column.
///
/// # Errors
/// [`ErrorKind::Io`] when the file cannot be read, and every error of [`parse_grid_map`].
pub fn load_grid_map(path: impl AsRef<Path>) -> Result<GridMap, Error> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|e| Error::new(ErrorKind::Io(e)).with_file(path))?;
    parse_grid_map(&String::from_utf8_lossy(&bytes), Some(path))
}

/// The 1-based numbered lines of a file: split at `\n`, one trailing `\r` dropped (CRLF),
/// no empty last line after a final newline.
pub(super) fn file_lines(src: &str) -> impl Iterator<Item = (usize, &str)> {
    let body = src.strip_suffix('\n').unwrap_or(src);
    let empty = src.is_empty();
    body.split('\n')
        .filter(move |_| !empty)
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .enumerate()
        .map(|(i, l)| (i + 1, l))
}

/// The whitespace-separated words of a line, each with its 1-based column (in characters).
pub(super) fn words_with_columns(line: &str) -> Vec<(usize, &str)> {
    let mut words = Vec::new();
    let mut start: Option<(usize, usize)> = None;
    let mut column = 0;
    for (byte, c) in line.char_indices() {
        column += 1;
        match (c.is_whitespace(), start) {
            (false, None) => start = Some((byte, column)),
            (true, Some((b, col))) => {
                words.push((col, &line[b..byte]));
                start = None;
            }
            _ => {}
        }
    }
    if let Some((b, col)) = start {
        words.push((col, &line[b..]));
    }
    words
}

/// How many lines [`file_lines`] gives.
pub(super) fn src_line_count(src: &str) -> usize {
    file_lines(src).count()
}

/// A header error: the line expected and what was found instead.
pub(super) fn header_found(expected: &'static str, line: &str) -> ErrorKind {
    let found = if line.trim().is_empty() {
        "an empty line or the end of the file".to_string()
    } else {
        format!("{:?}", line.trim())
    };
    ErrorKind::Header { expected, found }
}
