//! Map files: TOML in, [`Map`] out, with every error naming the file, field and line.
//!
//! ```toml
//! name = "map1"
//! width = 20.0          # optional, default 20
//! height = 20.0         # optional, default 20
//! robot_radius = 0.25   # optional, default 0.25
//! goal_tolerance = 0.5  # optional, default 0.5
//! start = [1.0, 1.0]
//! goal = [11.0, 17.0]
//!
//! [[obstacles]]
//! min = [0.0, 9.0]
//! max = [4.0, 11.0]
//! ```

use serde::Deserialize;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

use crate::error::{Error, ErrorKind};
use crate::map::{
    Field, Map, MapSpec, ObstacleSpec, DEFAULT_GOAL_TOLERANCE, DEFAULT_ROBOT_RADIUS, DEFAULT_SIZE,
};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObstacle {
    min: Spanned<[f64; 2]>,
    max: Spanned<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    name: Option<String>,
    width: Option<Spanned<f64>>,
    height: Option<Spanned<f64>>,
    robot_radius: Option<Spanned<f64>>,
    start: Spanned<[f64; 2]>,
    goal: Spanned<[f64; 2]>,
    goal_tolerance: Option<Spanned<f64>>,
    #[serde(default)]
    obstacles: Vec<Spanned<RawObstacle>>,
}

fn line_of(src: &str, offset: usize) -> usize {
    src.as_bytes()[..offset.min(src.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

impl RawMap {
    fn span(&self, field: Field) -> Option<Range<usize>> {
        let sp = |s: &Option<Spanned<f64>>| s.as_ref().map(Spanned::span);
        match field {
            Field::Width => sp(&self.width),
            Field::Height => sp(&self.height),
            Field::RobotRadius => sp(&self.robot_radius),
            Field::GoalTolerance => sp(&self.goal_tolerance),
            Field::Start => Some(self.start.span()),
            Field::Goal => Some(self.goal.span()),
            Field::ObstacleMin(i) => self.obstacles.get(i).map(|o| o.get_ref().min.span()),
            Field::ObstacleMax(i) => self.obstacles.get(i).map(|o| o.get_ref().max.span()),
            Field::Obstacle(i) => self.obstacles.get(i).map(Spanned::span),
        }
    }

    fn to_spec(&self, default_name: &str) -> MapSpec {
        let or = |s: &Option<Spanned<f64>>, d: f64| s.as_ref().map_or(d, |v| *v.get_ref());
        MapSpec {
            name: self
                .name
                .clone()
                .unwrap_or_else(|| default_name.to_string()),
            width: or(&self.width, DEFAULT_SIZE),
            height: or(&self.height, DEFAULT_SIZE),
            robot_radius: or(&self.robot_radius, DEFAULT_ROBOT_RADIUS),
            goal_tolerance: or(&self.goal_tolerance, DEFAULT_GOAL_TOLERANCE),
            start: *self.start.get_ref(),
            goal: *self.goal.get_ref(),
            obstacles: self
                .obstacles
                .iter()
                .map(|o| ObstacleSpec {
                    min: *o.get_ref().min.get_ref(),
                    max: *o.get_ref().max.get_ref(),
                })
                .collect(),
        }
    }
}

/// Parses and validates a map from TOML text. `origin` names the source in errors and
/// gives the default name (its file stem) when the file has no `name`.
pub fn parse_map(src: &str, origin: Option<&Path>) -> Result<Map, Error> {
    let locate = |e: Error| e.or_file(origin);
    let raw: RawMap = toml::from_str(src).map_err(|e| {
        let msg = e.message();
        let mut err = Error::new(ErrorKind::Parse(msg.trim().replace('\n', "; ")));
        let missing = msg.strip_prefix("missing field `");
        if let Some(name) = missing.or_else(|| msg.strip_prefix("unknown field `")) {
            if let Some((name, _)) = name.split_once('`') {
                err = err.with_field(name);
            }
        }
        // A missing field has no place in the file: its span is the whole table.
        if let (Some(span), None) = (e.span(), missing) {
            err = err.with_line(line_of(src, span.start));
        }
        locate(err)
    })?;
    let default_name = origin
        .and_then(|p| p.file_stem())
        .map_or("map".into(), |s| s.to_string_lossy().into_owned());
    let spec = raw.to_spec(&default_name);
    spec.check().map_err(|(field, kind)| {
        let mut err = Error::new(kind).with_field(field.path());
        if let Some(span) = raw.span(field) {
            err = err.with_line(line_of(src, span.start));
        }
        locate(err)
    })?;
    let map = Map::new(spec).map_err(locate)?;
    Ok(match origin {
        Some(p) => map.with_source(p),
        None => map,
    })
}

/// Reads, parses and validates a map file (all rules but reachability).
pub fn load_map(path: impl AsRef<Path>) -> Result<Map, Error> {
    let path = path.as_ref();
    let src =
        std::fs::read_to_string(path).map_err(|e| Error::new(ErrorKind::Io(e)).with_file(path))?;
    parse_map(&src, Some(path))
}

impl MapSpec {
    /// The spec as a map file.
    pub fn to_toml(&self) -> String {
        // Serialising plain numbers, strings and arrays cannot fail.
        toml::to_string(self).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "start = [1, 1]\ngoal = [9.0, 9.0]\nwidth = 10\nheight = 10\n\
                        [[obstacles]]\nmin = [4, 0]\nmax = [5, 6]\n";

    #[test]
    fn defaults_fill_missing_fields() {
        let m = parse_map("start = [1, 1]\ngoal = [9, 9]\n", None).unwrap();
        assert_eq!(m.width(), 20.0);
        assert_eq!(m.robot_radius(), 0.25);
        assert_eq!(m.goal_tolerance(), 0.5);
        assert_eq!(m.name(), "map");
    }

    #[test]
    fn roundtrip_through_toml() {
        let m = parse_map(GOOD, None).unwrap();
        let again = parse_map(&m.spec().to_toml(), None).unwrap();
        assert_eq!(m.spec(), again.spec());
    }

    #[test]
    fn validation_error_has_line_and_field() {
        let src = GOOD.replace("max = [5, 6]", "max = [3, 6]");
        let e = parse_map(&src, Some(Path::new("bad.toml"))).unwrap_err();
        assert_eq!(e.field(), Some("obstacles[0]"));
        assert_eq!(e.line(), Some(5));
        assert!(e
            .to_string()
            .starts_with("bad.toml, line 5, field `obstacles[0]`"));
    }
}
