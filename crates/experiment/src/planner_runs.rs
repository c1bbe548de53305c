//! Classical planners beside the learners: one planning run per planner x map x seed
//! (seeds `0..n` for the sampling planners, seed 0 alone for the deterministic ones), each
//! timed and kept as `{out}/planners/{map}__{planner}__{seed}.json` ([`PlannerRecord`]),
//! written atomically, so a report rebuilds the table without planning again.
//!
//! A failure (APF stuck in a local minimum, no path found, a plan that is not collision
//! free) is a record too, with its reason: the table shows it, it never drops out.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use rlpath_core::{fnv1a64_hex, write_atomic};
use rlpath_map::Map;
use rlpath_planners::{ErrorKind, PlannerKind};

use crate::error::ExperimentError;

/// One planning run (`planners/{map}__{planner}__{seed}.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerRecord {
    /// The planner as `--planners` names it (`exact`, `astar`, `rrt-star`, `prm`, `apf`).
    pub planner: String,
    /// The planner's own name ([`rlpath_planners::Planner::name`], e.g. `grid-astar`).
    pub planner_id: String,
    pub map: String,
    /// Fingerprint of the map's contents (a changed map file is planned again).
    pub map_hash: String,
    pub seed: u64,
    /// The plan depends on the seed (rrt-star, prm).
    pub seeded: bool,
    /// Grid cell size (astar; recorded for every planner).
    pub resolution: f64,
    /// A valid collision-free path from the start to the goal was found.
    pub success: bool,
    /// Its length, when one was found.
    pub length: Option<f64>,
    /// The exact shortest path's length on the map.
    pub optimal_length: f64,
    pub length_over_optimal: Option<f64>,
    /// Wall time of the planning call, in milliseconds.
    pub planning_ms: f64,
    /// Nodes the search expanded (planner-specific), when it finished.
    pub expanded: Option<usize>,
    /// The path, `[x, y]` per point (empty on failure).
    #[serde(deserialize_with = "rlpath_core::exact::vec_of_arrays")]
    pub waypoints: Vec<[f64; 2]>,
    /// Why it failed: `stuck`, `no_path`, `invalid_config` or `invalid_plan`.
    pub failure_kind: Option<String>,
    /// The failure's message.
    pub failure: Option<String>,
    pub rlpath_version: String,
}

/// A map's fingerprint: FNV-1a of its TOML form.
pub fn map_hash(map: &Map) -> String {
    fnv1a64_hex(map.spec().to_toml().as_bytes())
}

/// The seeds `kind` is run with when a comparison has `seeds` seeds.
pub fn planner_seeds(kind: PlannerKind, seeds: u64) -> std::ops::Range<u64> {
    if kind.is_seeded() {
        0..seeds.max(1)
    } else {
        0..1
    }
}

/// Where the record of `kind` on `map` with `seed` lives under `out`.
pub fn planner_record_path(out: &Path, map: &str, kind: PlannerKind, seed: u64) -> PathBuf {
    out.join("planners")
        .join(format!("{map}__{}__{seed}.json", kind.name()))
}

/// Plans once, timing the call, and records the outcome (success or failure).
pub fn run_planner(
    map: &Map,
    optimal_length: f64,
    kind: PlannerKind,
    resolution: f64,
    seed: u64,
) -> PlannerRecord {
    let planner = kind.build(resolution, seed);
    let t0 = Instant::now();
    let result = planner.plan(map);
    let planning_ms = t0.elapsed().as_secs_f64() * 1e3;
    let mut rec = PlannerRecord {
        planner: kind.name().to_string(),
        planner_id: planner.name().to_string(),
        map: map.name().to_string(),
        map_hash: map_hash(map),
        seed,
        seeded: kind.is_seeded(),
        resolution,
        success: false,
        length: None,
        optimal_length,
        length_over_optimal: None,
        planning_ms,
        expanded: None,
        waypoints: Vec::new(),
        failure_kind: None,
        failure: None,
        rlpath_version: env!("CARGO_PKG_VERSION").to_string(),
    };
    match result {
        Ok(plan) if plan.is_valid_on(map) => {
            rec.success = true;
            rec.length = Some(plan.length);
            rec.length_over_optimal = Some(plan.length / optimal_length);
            rec.expanded = Some(plan.expanded);
            rec.waypoints = plan.waypoints.iter().map(|p| [p.x, p.y]).collect();
        }
        Ok(plan) => {
            rec.expanded = Some(plan.expanded);
            rec.failure_kind = Some("invalid_plan".into());
            rec.failure = Some(format!(
                "{}: the plan is not a collision-free path from the start to the goal",
                planner.name()
            ));
        }
        Err(e) => {
            rec.failure_kind = Some(
                match e.kind() {
                    ErrorKind::Stuck { .. } => "stuck",
                    ErrorKind::NoPath { .. } => "no_path",
                    ErrorKind::InvalidConfig { .. } => "invalid_config",
                    _ => "error",
                }
                .into(),
            );
            rec.failure = Some(e.to_string());
        }
    }
    rec
}

impl PlannerRecord {
    /// Writes the record to `path` atomically (pretty JSON).
    pub fn write(&self, path: &Path) -> Result<(), ExperimentError> {
        let io = |source| ExperimentError::io(path, source);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| io(std::io::Error::other(e.to_string())))?;
        write_atomic(path, text.as_bytes()).map_err(io)
    }

    /// Reads a record written by [`PlannerRecord::write`].
    pub fn load(path: &Path) -> Result<Self, ExperimentError> {
        let text =
            std::fs::read_to_string(path).map_err(|source| ExperimentError::io(path, source))?;
        serde_json::from_str(&text).map_err(|e| ExperimentError::Parse {
            path: path.to_path_buf(),
            message: format!("not a planner record: {e}"),
        })
    }

    /// This record answers the same question as a new run of `kind` on `map` (contents
    /// included) with `seed` and `resolution` would.
    pub fn matches(&self, map: &Map, kind: PlannerKind, resolution: f64, seed: u64) -> bool {
        self.planner == kind.name()
            && self.map == map.name()
            && self.map_hash == map_hash(map)
            && self.seed == seed
            && (!matches!(kind, PlannerKind::Astar) || self.resolution == resolution)
    }
}

/// The record of `kind` on `map` with `seed` under `out`: read back when a matching one
/// exists (`true`), planned and written otherwise (`false`).
pub fn plan_or_resume(
    out: &Path,
    map: &Map,
    optimal_length: f64,
    kind: PlannerKind,
    resolution: f64,
    seed: u64,
) -> Result<(PlannerRecord, bool), ExperimentError> {
    let path = planner_record_path(out, map.name(), kind, seed);
    if let Ok(old) = PlannerRecord::load(&path) {
        if old.matches(map, kind, resolution, seed) {
            return Ok((old, true));
        }
    }
    let rec = run_planner(map, optimal_length, kind, resolution, seed);
    rec.write(&path)?;
    Ok((rec, false))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rlpath_map::{MapSpec, ObstacleSpec};

    /// A 10 x 10 map with a cup opening towards the start: APF's classic trap.
    fn cup() -> Map {
        let o = |a: [f64; 4]| ObstacleSpec {
            min: [a[0], a[1]],
            max: [a[2], a[3]],
        };
        Map::new(MapSpec {
            name: "cup".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.0, 5.0],
            goal: [9.0, 5.0],
            goal_tolerance: 0.5,
            obstacles: vec![
                o([6.0, 3.0, 6.5, 7.0]),
                o([4.0, 3.0, 6.5, 3.5]),
                o([4.0, 6.5, 6.5, 7.0]),
            ],
            movers: Vec::new(),
        })
        .unwrap()
    }

    #[test]
    fn a_stuck_planner_is_a_failure_record_with_its_reason() {
        let map = cup();
        let optimal = rlpath_planners::exact_shortest_path(&map).unwrap().length;
        let r = run_planner(&map, optimal, PlannerKind::Apf, 0.1, 0);
        assert!(!r.success);
        assert_eq!(r.failure_kind.as_deref(), Some("stuck"));
        assert!(r.failure.as_deref().unwrap().contains("local minimum"));
        assert_eq!((r.length, r.length_over_optimal), (None, None));
        let e = run_planner(&map, optimal, PlannerKind::Exact, 0.1, 0);
        assert!(e.success && (e.length_over_optimal.unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(e.waypoints.first(), Some(&[1.0, 5.0]));
    }

    #[test]
    fn records_round_trip_and_are_resumed_only_when_they_match() {
        let dir = tempfile::tempdir().unwrap();
        let map = cup();
        let (a, reused) = plan_or_resume(dir.path(), &map, 10.0, PlannerKind::Prm, 0.1, 2).unwrap();
        assert!(!reused);
        let path = planner_record_path(dir.path(), "cup", PlannerKind::Prm, 2);
        assert!(path.ends_with("planners/cup__prm__2.json"));
        assert_eq!(PlannerRecord::load(&path).unwrap(), a);
        // Floats come back exactly (serde_json's `float_roundtrip`: without it, one time in
        // a few this one read back 1 ulp off).
        let timed = PlannerRecord {
            planning_ms: 24.324835999999998,
            ..a.clone()
        };
        timed.write(&path).unwrap();
        assert_eq!(PlannerRecord::load(&path).unwrap(), timed);
        a.write(&path).unwrap();
        let (b, reused) = plan_or_resume(dir.path(), &map, 10.0, PlannerKind::Prm, 0.1, 2).unwrap();
        assert!(reused);
        assert_eq!(a, b);
        assert!(!a.matches(&map, PlannerKind::Prm, 0.1, 3));
        assert!(!a.matches(&map, PlannerKind::RrtStar, 0.1, 2));
        assert_eq!(planner_seeds(PlannerKind::Prm, 3), 0..3);
        assert_eq!(planner_seeds(PlannerKind::Exact, 3), 0..1);
    }

    /// Issue 13: a waypoint of three numbers (or one) is an error naming the file, not a
    /// point with its third number dropped.
    #[test]
    fn regression_13_a_waypoint_of_another_length_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let map = cup();
        let rec = run_planner(&map, 10.0, PlannerKind::Exact, 0.1, 0);
        let path = dir.path().join("r.json");
        rec.write(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["waypoints"][1].as_array_mut().unwrap().push(7.0.into());
        std::fs::write(&path, v.to_string()).unwrap();
        let e = PlannerRecord::load(&path).unwrap_err().to_string();
        assert!(
            e.contains("r.json") && e.contains("found 3 elements, expected exactly 2"),
            "{e}"
        );
        v["waypoints"][1] = serde_json::json!([1.0]);
        std::fs::write(&path, v.to_string()).unwrap();
        assert!(PlannerRecord::load(&path).is_err());
        // An unknown field is refused too.
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["lenght"] = 3.0.into();
        std::fs::write(&path, v.to_string()).unwrap();
        let e = PlannerRecord::load(&path).unwrap_err().to_string();
        assert!(e.contains("unknown field `lenght`"), "{e}");
    }
}
