//! Reading a family spec: [`FamilySpec::from_toml`] (a file's text: a `[maps]` table, or
//! a bare table of its keys) and [`FamilySpec::resolve`] (a file, a family given on its
//! own, then `--set maps.KEY=VALUE` overrides). Every error names the key and where it
//! was given (the file and line, or the `--set`).

use rlpath_core::line_of;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::WorldsError;
use crate::spec::{Family, FamilySpec};

/// `(section, key)` of each `key = value` line (comments dropped), by line number.
fn assignments(src: &str) -> impl Iterator<Item = (usize, String, String)> + '_ {
    let mut section = String::new();
    src.lines().enumerate().filter_map(move |(i, line)| {
        let line = line.split('#').next().unwrap_or("").trim();
        if let Some(header) = line.strip_prefix('[') {
            section = header.trim_end_matches(']').trim().to_string();
            return None;
        }
        let (lhs, _) = line.split_once('=')?;
        let lhs: String = lhs
            .chars()
            .filter(|c| !c.is_whitespace() && *c != '"')
            .collect();
        Some((i + 1, section.clone(), lhs))
    })
}

/// The full key (`maps.width`) of a key written under `section`.
fn full_key(section: &str, lhs: &str) -> String {
    match section {
        "" if lhs.starts_with("maps.") => lhs.to_string(),
        "" | "maps" => format!("maps.{lhs}"),
        s => format!("{s}.{lhs}"),
    }
}

/// The line where the family parameter `name` (`width`) is given: under `[maps]`, as a
/// dotted `maps.width`, or at the top of a bare table.
fn key_line(src: &str, name: &str) -> Option<usize> {
    let key = format!("maps.{name}");
    assignments(src)
        .find(|(_, section, lhs)| full_key(section, lhs) == key)
        .map(|(line, _, _)| line)
}

/// The full key given on `line`.
fn key_at(src: &str, line: usize) -> Option<String> {
    assignments(src)
        .find(|(l, _, _)| *l == line)
        .map(|(_, section, lhs)| full_key(&section, &lhs))
}

/// What a TOML error says, with its line and key.
fn parse_error(e: &toml::de::Error, src: &str) -> (Option<usize>, Option<String>, String) {
    let msg = e.message().trim().replace('\n', "; ");
    let named = |prefix: &str| {
        msg.strip_prefix(prefix)
            .and_then(|rest| rest.split_once('`'))
            .map(|(name, _)| format!("maps.{name}"))
    };
    let missing = named("missing field `");
    let line = match missing {
        // A missing key has no place in the file: its span is the whole table.
        Some(_) => None,
        None => e.span().map(|s| line_of(src, s.start)),
    };
    let key = missing
        .clone()
        .or_else(|| named("unknown field `"))
        .or_else(|| line.and_then(|l| key_at(src, l)));
    let msg = if missing.as_deref() == Some("maps.family") {
        format!(
            "{msg}: name the family (`family = \"rooms\"`, or --family): one of sparse, \
             clutter, rooms, maze, doors"
        )
    } else {
        msg
    };
    (line, key, msg)
}

/// The family spec of `src`: its `[maps]` table when it has one (the rest of the file
/// belongs to others, e.g. a run configuration), else the whole text.
fn read(src: &str) -> Result<FamilySpec, toml::de::Error> {
    #[derive(Deserialize)]
    struct Outer {
        maps: FamilySpec,
    }
    let table: toml::Table = toml::from_str(src)?;
    if table.contains_key("maps") {
        toml::from_str::<Outer>(src).map(|o| o.maps)
    } else {
        toml::from_str(src)
    }
}

/// The value of a `--set`: TOML syntax, else a bare string.
fn set_value(raw: &str) -> toml::Value {
    toml::from_str::<toml::Table>(&format!("v = {raw}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()))
}

impl FamilySpec {
    /// Parses a family spec from TOML text (a `[maps]` table, or a bare table of its
    /// keys), fills in the family's defaults ([`FamilySpec::resolved`]) and validates it.
    /// `origin` names the file in errors.
    ///
    /// # Errors
    /// [`WorldsError::Parse`] (syntax, unknown or missing key, wrong type, an array of
    /// another length) and [`WorldsError::Invalid`], naming the file, line and key.
    pub fn from_toml(text: &str, origin: Option<&Path>) -> Result<Self, WorldsError> {
        let file = origin.map(Path::to_path_buf);
        let spec = read(text).map_err(|e| {
            let (line, key, message) = parse_error(&e, text);
            WorldsError::Parse {
                set: None,
                file: file.clone(),
                line,
                key,
                message,
            }
        })?;
        let spec = spec.resolved();
        spec.validate().map_err(|error| WorldsError::InvalidAt {
            set: None,
            file: file.clone(),
            line: error
                .field
                .strip_prefix("maps.")
                .and_then(|name| key_line(text, name)),
            error,
        })?;
        Ok(spec)
    }

    /// Reads a family spec file ([`FamilySpec::from_toml`], the file named in errors).
    ///
    /// # Errors
    /// [`WorldsError::Io`] and the errors of [`FamilySpec::from_toml`].
    pub fn from_file(path: &Path) -> Result<Self, WorldsError> {
        let src = std::fs::read_to_string(path).map_err(|source| WorldsError::Io {
            path: path.to_path_buf(),
            message: format!("cannot read the family spec: {source}"),
        })?;
        Self::from_toml(&src, Some(path))
    }

    /// A family spec from a file (optional), then `family` (the command line's
    /// `--family`, overriding the file's), then `sets` (`maps.KEY=VALUE`, the value in
    /// TOML syntax or a bare string, in order); with the family's defaults for the rest,
    /// validated. An error names the `--set` its key came from, else the file and line.
    ///
    /// # Errors
    /// [`WorldsError::Io`], [`WorldsError::Parse`], [`WorldsError::Invalid`].
    pub fn resolve(
        family: Option<Family>,
        file: Option<&Path>,
        sets: &[String],
    ) -> Result<Self, WorldsError> {
        let parse =
            |set: Option<String>, file: Option<PathBuf>, message: String| WorldsError::Parse {
                set,
                file,
                line: None,
                key: None,
                message,
            };
        let (mut table, src) = match file {
            None => (toml::Table::new(), None),
            Some(path) => {
                let src = std::fs::read_to_string(path).map_err(|source| WorldsError::Io {
                    path: path.to_path_buf(),
                    message: format!("cannot read the family spec: {source}"),
                })?;
                // Syntax and schema errors with the file's own lines.
                Self::from_toml_unchecked(&src, path)?;
                let mut t: toml::Table = toml::from_str(&src)
                    .map_err(|e| parse(None, Some(path.to_path_buf()), e.message().into()))?;
                let maps = match t.remove("maps") {
                    Some(toml::Value::Table(m)) => m,
                    _ => t,
                };
                (maps, Some(src))
            }
        };
        if let Some(f) = family {
            table.insert("family".into(), toml::Value::String(f.name().into()));
        }
        let mut set_of: BTreeMap<String, String> = BTreeMap::new();
        for set in sets {
            let name = set
                .split_once('=')
                .and_then(|(k, v)| Some((k.trim().strip_prefix("maps.")?, v.trim())))
                .filter(|(k, _)| {
                    let k = k.strip_prefix("movers.").unwrap_or(k);
                    !k.is_empty() && !k.contains('.')
                });
            let Some((name, raw)) = name else {
                return Err(parse(
                    Some(set.clone()),
                    None,
                    "expected `maps.KEY=VALUE` or `maps.movers.KEY=VALUE`, e.g. `maps.width=30` \
                     or `maps.door_width=[1, 2]`"
                        .into(),
                ));
            };
            match name.strip_prefix("movers.") {
                // A mover range goes into the `[maps.movers]` table.
                Some(field) => {
                    let movers = table
                        .entry("movers")
                        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                    match movers {
                        toml::Value::Table(t) => {
                            t.insert(field.to_string(), set_value(raw));
                        }
                        _ => {
                            return Err(parse(
                                Some(set.clone()),
                                None,
                                "`maps.movers` is not a table in the spec file".into(),
                            ))
                        }
                    }
                }
                None => {
                    table.insert(name.to_string(), set_value(raw));
                }
            }
            set_of.insert(name.to_string(), set.clone());
        }
        // Where a key was given: its last --set, else the file (and its line there).
        let origin = |key: Option<&str>| -> (Option<String>, Option<PathBuf>, Option<usize>) {
            let name = key.and_then(|k| k.strip_prefix("maps."));
            if let Some(set) = name.and_then(|n| set_of.get(n)) {
                return (Some(set.clone()), None, None);
            }
            if name == Some("family") && family.is_some() {
                return (None, None, None);
            }
            let line = match (name, &src) {
                (Some(n), Some(s)) => key_line(s, n),
                _ => None,
            };
            (None, file.map(Path::to_path_buf), line)
        };
        // Read back through text, so that every schema error has a line and so a key.
        let text = toml::to_string(&table).unwrap_or_default();
        let spec: FamilySpec = toml::from_str(&text).map_err(|e| {
            let (_, key, message) = parse_error(&e, &text);
            let (set, file, line) = origin(key.as_deref());
            WorldsError::Parse {
                set,
                file,
                line,
                key,
                message,
            }
        })?;
        let spec = spec.resolved();
        spec.validate().map_err(|error| {
            let (set, file, line) = origin(Some(error.field.as_ref()));
            WorldsError::InvalidAt {
                set,
                file,
                line,
                error,
            }
        })?;
        Ok(spec)
    }

    /// The file's syntax and schema checked (not its validity: `--family` or `--set` may
    /// complete it), with the file's lines in errors.
    fn from_toml_unchecked(src: &str, path: &Path) -> Result<(), WorldsError> {
        match read(src) {
            Ok(_) => Ok(()),
            Err(e) => {
                let (line, key, message) = parse_error(&e, src);
                // A file without its family is completed by --family.
                if key.as_deref() == Some("maps.family") && line.is_none() {
                    return Ok(());
                }
                Err(WorldsError::Parse {
                    set: None,
                    file: Some(path.to_path_buf()),
                    line,
                    key,
                    message,
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_lines_are_found_under_maps_dotted_and_bare() {
        let src = "seed = 1\n[maps]\nwidth = 3 # x\n[train]\nwidth = 9\n";
        assert_eq!(key_line(src, "width"), Some(3));
        assert_eq!(key_line("maps.width = 2\n", "width"), Some(1));
        assert_eq!(key_line("family = \"maze\"\nwidth = 2\n", "width"), Some(2));
        assert_eq!(key_line(src, "height"), None);
        assert_eq!(key_at(src, 5).as_deref(), Some("train.width"));
    }
}
