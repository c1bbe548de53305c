//! Reachability as part of map validation: [`validate_reachable`] and
//! [`load_validated_map`], what the CLI and the trainer call to load a map.

use rlpath_map::{load_map, Error as MapError, ErrorKind as MapErrorKind, Map};
use std::path::Path;

use crate::exact::exact_shortest_path;
use crate::plan::Plan;

/// The exact shortest path of `map`, or the map error saying that its goal is unreachable.
///
/// # Errors
/// [`rlpath_map::ErrorKind::Unreachable`] for field `goal`, naming the map's source file
/// when it has one.
pub fn validate_reachable(map: &Map) -> Result<Plan, MapError> {
    // The exact planner's only failure is NoPath.
    exact_shortest_path(map).map_err(|_| {
        MapError::new(MapErrorKind::Unreachable)
            .with_field("goal")
            .or_file(map.source())
    })
}

/// Reads, parses and validates a map file ([`rlpath_map::load_map`]), then checks that its
/// goal is reachable; returns the map with its exact shortest path.
///
/// # Errors
/// Every error of [`rlpath_map::load_map`], and [`validate_reachable`]'s.
pub fn load_validated_map(path: impl AsRef<Path>) -> Result<(Map, Plan), MapError> {
    let map = load_map(path)?;
    let plan = validate_reachable(&map)?;
    Ok((map, plan))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{map10, WALL};

    #[test]
    fn bundled_maps_load_with_their_plan() {
        for name in ["map1", "map2"] {
            let path = format!("{}/../../maps/{name}.toml", env!("CARGO_MANIFEST_DIR"));
            let (map, plan) = load_validated_map(&path).unwrap();
            assert_eq!(map.name(), name);
            assert!(plan.is_valid_on(&map));
        }
    }

    #[test]
    fn unreachable_goal_is_a_map_error_on_field_goal() {
        let map = map10(&[WALL], [1.0, 1.0], [9.0, 9.0]).with_source("walled.toml");
        let e = validate_reachable(&map).unwrap_err();
        assert!(matches!(e.kind(), MapErrorKind::Unreachable));
        assert_eq!(e.field(), Some("goal"));
        assert_eq!(e.file(), Some(Path::new("walled.toml")));
        assert!(
            e.to_string().starts_with("walled.toml, field `goal`: "),
            "{e}"
        );
    }

    #[test]
    fn unreachable_map_file_fails_to_load() {
        let dir = std::env::temp_dir().join(format!("rlpath-planners-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("walled.toml");
        let text = "width = 10\nheight = 10\nstart = [1, 1]\ngoal = [9, 9]\n\
                    [[obstacles]]\nmin = [4, 0]\nmax = [5, 10]\n";
        std::fs::write(&path, text).unwrap();
        let e = load_validated_map(&path).unwrap_err();
        std::fs::remove_dir_all(&dir).ok();
        assert!(matches!(e.kind(), MapErrorKind::Unreachable));
        assert_eq!(e.field(), Some("goal"));
        assert_eq!(e.file(), Some(path.as_path()));
    }

    #[test]
    fn missing_file_is_the_loaders_error() {
        let e = load_validated_map("/nonexistent/map.toml").unwrap_err();
        assert!(matches!(e.kind(), MapErrorKind::Io(_)));
    }
}
