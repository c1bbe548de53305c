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
//!
//! [[movers]]                          # optional: moving obstacles (crate::mover)
//! size = [1.0, 1.0]                   # width and height of the rectangle
//! path = [[5.0, 10.0], [15.0, 10.0]]  # waypoints of its centre, at least two
//! speed = 0.5                         # units per step along the path
//! mode = "bounce"                     # optional: "bounce" (back and forth, the default) or "loop"
//! phase = 0.0                         # optional: distance along the path at step 0
//! ```

use rlpath_core::line_of;
use serde::Deserialize;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

use crate::error::{Error, ErrorKind};
use crate::map::{
    Field, Map, MapSpec, ObstacleSpec, DEFAULT_GOAL_TOLERANCE, DEFAULT_ROBOT_RADIUS, DEFAULT_SIZE,
};
use crate::mover::{MoverField, MoverMode, MoverSpec};

/// Points are read as lists and checked for their length here, with the field named: serde
/// would read `[1, 2, 3]` as the point `[1, 2]` (toml drops the rest silently).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObstacle {
    min: Spanned<Vec<f64>>,
    max: Spanned<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMover {
    size: Spanned<Vec<f64>>,
    path: Spanned<Vec<Spanned<Vec<f64>>>>,
    speed: Spanned<f64>,
    mode: Option<Spanned<String>>,
    phase: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    name: Option<String>,
    width: Option<Spanned<f64>>,
    height: Option<Spanned<f64>>,
    robot_radius: Option<Spanned<f64>>,
    start: Spanned<Vec<f64>>,
    goal: Spanned<Vec<f64>>,
    goal_tolerance: Option<Spanned<f64>>,
    #[serde(default)]
    obstacles: Vec<Spanned<RawObstacle>>,
    #[serde(default)]
    movers: Vec<Spanned<RawMover>>,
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
            Field::Mover(i, f) => self.mover_span(i, f),
        }
    }

    fn mover_span(&self, i: usize, field: MoverField) -> Option<Range<usize>> {
        let table = self.movers.get(i)?;
        let m = table.get_ref();
        match field {
            MoverField::Size => Some(m.size.span()),
            MoverField::Path => Some(m.path.span()),
            MoverField::Waypoint(j) => m.path.get_ref().get(j).map(Spanned::span),
            MoverField::Speed => Some(m.speed.span()),
            MoverField::Mode => m.mode.as_ref().map(Spanned::span),
            MoverField::Phase => m.phase.as_ref().map(Spanned::span),
            MoverField::Whole => None,
        }
        .or_else(|| Some(table.span()))
    }

    fn to_spec(&self, default_name: &str) -> Result<MapSpec, (Field, ErrorKind)> {
        let or = |s: &Option<Spanned<f64>>, d: f64| s.as_ref().map_or(d, |v| *v.get_ref());
        let point = |field: Field, v: &Spanned<Vec<f64>>| match v.get_ref().as_slice() {
            &[x, y] => Ok([x, y]),
            other => Err((field, ErrorKind::PointLength { found: other.len() })),
        };
        let mut obstacles = Vec::with_capacity(self.obstacles.len());
        for (i, o) in self.obstacles.iter().enumerate() {
            let o = o.get_ref();
            obstacles.push(ObstacleSpec {
                min: point(Field::ObstacleMin(i), &o.min)?,
                max: point(Field::ObstacleMax(i), &o.max)?,
            });
        }
        let mut movers = Vec::with_capacity(self.movers.len());
        for (i, m) in self.movers.iter().enumerate() {
            let m = m.get_ref();
            let path = m
                .path
                .get_ref()
                .iter()
                .enumerate()
                .map(|(j, w)| point(Field::Mover(i, MoverField::Waypoint(j)), w))
                .collect::<Result<_, _>>()?;
            let mode = match m.mode.as_ref().map(|v| v.get_ref().as_str()) {
                None | Some("bounce") => MoverMode::Bounce,
                Some("loop") => MoverMode::Loop,
                Some(other) => {
                    return Err((
                        Field::Mover(i, MoverField::Mode),
                        ErrorKind::Parse(format!(
                            "expected \"bounce\" or \"loop\", found \"{other}\""
                        )),
                    ))
                }
            };
            movers.push(MoverSpec {
                size: point(Field::Mover(i, MoverField::Size), &m.size)?,
                path,
                speed: *m.speed.get_ref(),
                mode,
                phase: m.phase.as_ref().map_or(0.0, |v| *v.get_ref()),
            });
        }
        Ok(MapSpec {
            name: self
                .name
                .clone()
                .unwrap_or_else(|| default_name.to_string()),
            width: or(&self.width, DEFAULT_SIZE),
            height: or(&self.height, DEFAULT_SIZE),
            robot_radius: or(&self.robot_radius, DEFAULT_ROBOT_RADIUS),
            goal_tolerance: or(&self.goal_tolerance, DEFAULT_GOAL_TOLERANCE),
            start: point(Field::Start, &self.start)?,
            goal: point(Field::Goal, &self.goal)?,
            obstacles,
            movers,
        })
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
    let at = |(field, kind): (Field, ErrorKind)| {
        let mut err = Error::new(kind).with_field(field.path());
        if let Some(span) = raw.span(field) {
            err = err.with_line(line_of(src, span.start));
        }
        locate(err)
    };
    let spec = raw.to_spec(&default_name).map_err(at)?;
    spec.check().map_err(at)?;
    let map = Map::new(spec).map_err(locate)?;
    Ok(match origin {
        Some(p) => map.with_source(p),
        None => map,
    })
}

/// Reads, parses and validates a map file (all rules but reachability): a MovingAI grid
/// for a path ending in `.map` (any case; see [`crate::movingai`], which also says how its
/// start and goal are chosen), a TOML map file for any other.
pub fn load_map(path: impl AsRef<Path>) -> Result<Map, Error> {
    let path = path.as_ref();
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("map"))
    {
        return crate::movingai::load_movingai_map(path);
    }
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

    /// Issue 13: a third number was silently dropped, a missing one is named too.
    #[test]
    fn regression_13_points_of_another_length_are_errors_naming_file_line_and_field() {
        let cases = [
            ("start = [1, 1, 5]", "start", 1, 3),
            ("goal = [9.0]", "goal", 2, 1),
            ("min = [4, 0, 0]", "obstacles[0].min", 6, 3),
            ("max = []", "obstacles[0].max", 7, 0),
        ];
        for (line, field, at, found) in cases {
            let key = line.split(' ').next().unwrap_or_default();
            let good_line = GOOD
                .lines()
                .find(|l| l.starts_with(&format!("{key} =")))
                .unwrap_or_default();
            let src = GOOD.replace(good_line, line);
            let e = parse_map(&src, Some(Path::new("three.toml"))).unwrap_err();
            assert_eq!(e.field(), Some(field), "{line}: {e}");
            assert_eq!(e.line(), Some(at), "{line}: {e}");
            assert!(
                matches!(e.kind(), ErrorKind::PointLength { found: f } if *f == found),
                "{line}: {e}"
            );
            assert!(
                e.to_string().starts_with(&format!(
                    "three.toml, line {at}, field `{field}`: expected exactly 2 numbers"
                )),
                "{e}"
            );
        }
    }

    const MOVING: &str = "start = [1, 1]\ngoal = [9.0, 9.0]\nwidth = 10\nheight = 10\n\
                          [[movers]]\nsize = [1, 1]\npath = [[2, 5], [8, 5]]\nspeed = 0.5\n\
                          mode = \"loop\"\nphase = 1.5\n";

    #[test]
    fn movers_read_with_their_defaults_and_round_trip() {
        let m = parse_map(MOVING, None).unwrap();
        let spec = &m.spec().movers[0];
        assert_eq!(spec.mode, MoverMode::Loop);
        assert_eq!(spec.phase, 1.5);
        assert_eq!(m.movers().len(), 1);
        let again = parse_map(&m.spec().to_toml(), None).unwrap();
        assert_eq!(m.spec(), again.spec());
        let plain = MOVING.replace("mode = \"loop\"\nphase = 1.5\n", "");
        let m = parse_map(&plain, None).unwrap();
        assert_eq!(m.spec().movers[0].mode, MoverMode::Bounce);
        assert_eq!(m.spec().movers[0].phase, 0.0);
        // A map without movers writes none.
        assert!(!parse_map(GOOD, None)
            .unwrap()
            .spec()
            .to_toml()
            .contains("movers"));
    }

    #[test]
    fn bad_movers_are_errors_naming_file_line_and_field() {
        let cases = [
            (
                "path = [[2, 5], [8, 5]]",
                "path = [[2, 5]]",
                "movers[0].path",
                7,
                "at least two waypoints",
            ),
            (
                "path = [[2, 5], [8, 5]]",
                "path = [[2, 5], [8, 5, 0]]",
                "movers[0].path[1]",
                7,
                "exactly 2 numbers",
            ),
            (
                "size = [1, 1]",
                "size = [1, 0]",
                "movers[0].size",
                6,
                "a positive width and height",
            ),
            (
                "size = [1, 1]",
                "size = [1]",
                "movers[0].size",
                6,
                "exactly 2 numbers",
            ),
            (
                "speed = 0.5",
                "speed = -0.5",
                "movers[0].speed",
                8,
                "a speed of 0 or more",
            ),
            (
                "speed = 0.5",
                "speed = nan",
                "movers[0].speed",
                8,
                "a finite number",
            ),
            (
                "speed = 0.5",
                "speed = inf",
                "movers[0].speed",
                8,
                "a finite number",
            ),
            (
                "phase = 1.5",
                "phase = -1",
                "movers[0].phase",
                10,
                "a distance of 0 or more",
            ),
            (
                "mode = \"loop\"",
                "mode = \"zigzag\"",
                "movers[0].mode",
                9,
                "\"bounce\" or \"loop\"",
            ),
            (
                "path = [[2, 5], [8, 5]]",
                "path = [[-0.5, 1], [8, 1]]",
                "movers[0]",
                5,
                "covers the start at step 0",
            ),
            (
                "path = [[2, 5], [8, 5]]",
                "path = [[9, 9], [9.2, 9]]",
                "movers[0]",
                5,
                "covers the goal at every step",
            ),
            (
                "speed = 0.5",
                "speed = 50000",
                "movers[0].speed",
                8,
                "more than 1000 times a step",
            ),
        ];
        for (good, bad, field, line, what) in cases {
            assert!(MOVING.contains(good), "{good}");
            let src = MOVING.replace(good, bad);
            let e = parse_map(&src, Some(Path::new("movers.toml"))).unwrap_err();
            let msg = e.to_string();
            assert_eq!(e.field(), Some(field), "{bad}: {msg}");
            assert_eq!(e.line(), Some(line), "{bad}: {msg}");
            assert!(msg.starts_with("movers.toml, line"), "{bad}: {msg}");
            assert!(msg.contains(what), "{bad}: {msg}");
        }
        // A field no mover has.
        let src = MOVING.replace("speed = 0.5", "speed = 0.5\ncolour = \"red\"");
        let e = parse_map(&src, Some(Path::new("movers.toml"))).unwrap_err();
        assert!(e.to_string().contains("colour"), "{e}");
        // A speed of zero stands still and is fine where it covers neither start nor goal.
        assert!(parse_map(&MOVING.replace("speed = 0.5", "speed = 0"), None).is_ok());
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
