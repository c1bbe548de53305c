//! Shared output helpers: JSON forms of maps and points, human-readable numbers.

use rlpath_map::{Map, Point};
use serde_json::{json, Value};

/// A point as a JSON pair `[x, y]`.
pub fn point_json(p: Point) -> Value {
    json!([p.x, p.y])
}

/// Waypoints as a JSON array of pairs.
pub fn waypoints_json(points: &[Point]) -> Value {
    Value::Array(points.iter().copied().map(point_json).collect())
}

/// A short `(x, y)` form for tables, trailing zeros trimmed.
pub fn fmt_point(p: Point) -> String {
    format!("({}, {})", fmt_num(p.x), fmt_num(p.y))
}

/// A number with at most 3 decimals, trailing zeros trimmed.
pub fn fmt_num(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// The map's fields as a JSON object.
pub fn map_json(map: &Map) -> Value {
    json!({
        "name": map.name(),
        "file": map.source().map(|p| p.display().to_string()),
        "width": map.width(),
        "height": map.height(),
        "robot_radius": map.robot_radius(),
        "goal_tolerance": map.goal_tolerance(),
        "start": point_json(map.start()),
        "goal": point_json(map.goal()),
        "obstacles": map
            .obstacles()
            .iter()
            .map(|o| json!([o.min.x, o.min.y, o.max.x, o.max.y]))
            .collect::<Vec<_>>(),
        "straight_line_length": map.straight_line_length(),
    })
}

/// Prints a JSON value as one line on stdout.
pub fn print_json(v: &Value) {
    println!("{v}");
}
