//! MovingAI `.map` files on the command line: `rlpath check-map` and `rlpath plan` read
//! them as maps (start and goal by the documented rule), and a bad one is an error naming
//! its file, line and column.

use std::path::PathBuf;

use rlpath_map::movingai::load_grid_map;
use rlpath_planners::OctileSearch;
use serde_json::Value;

use crate::common::{predicate, rlpath, root};

/// A shared benchmark map; the test fails when the benchmarks are missing.
fn shared_map(name: &str) -> PathBuf {
    let path = root().join("../shared/benchmarks/movingai").join(name);
    assert!(
        path.is_file(),
        "the MovingAI benchmarks are missing: {} does not exist (see \
         shared/benchmarks/movingai/SOURCES.md)",
        path.display()
    );
    path
}

fn json_of(out: &[u8]) -> Value {
    serde_json::from_slice(out).expect("stdout is one JSON object")
}

#[test]
fn check_map_accepts_a_movingai_map() {
    let path = shared_map("den312d.map");
    rlpath()
        .arg("check-map")
        .arg(&path)
        .assert()
        .success()
        .stdout(predicate::str::contains("den312d"))
        .stdout(predicate::str::contains("valid"))
        .stdout(predicate::str::contains("65 x 81, robot radius 0.25"))
        .stdout(predicate::str::contains("obstacles     141"));
    let out = rlpath()
        .args(["check-map", "--json"])
        .arg(&path)
        .output()
        .expect("runs");
    assert!(out.status.success());
    let v = json_of(&out.stdout);
    assert_eq!(v["valid"], true);
    assert_eq!(
        (v["width"].as_f64(), v["height"].as_f64()),
        (Some(65.0), Some(81.0))
    );
    // The exact optimum is never longer than the grid's between the same cell centres.
    let grid = load_grid_map(&path).expect("the map reads");
    let (start, goal) = grid.default_start_goal().expect("a start and goal");
    let centre = |c| {
        let p = grid.centre(c);
        Value::from(vec![p.x, p.y])
    };
    assert_eq!((&v["start"], &v["goal"]), (&centre(start), &centre(goal)));
    let on_grid = OctileSearch::new(&grid)
        .shortest(start, goal)
        .expect("a grid path");
    let exact = v["optimal_length"].as_f64().expect("a number");
    let straight = v["straight_line_length"].as_f64().expect("a number");
    assert!(
        straight <= exact && exact <= on_grid.length + 1e-9,
        "{exact} {on_grid:?}"
    );
}

#[test]
fn plan_runs_on_a_movingai_map() {
    let path = shared_map("maze-32-32-4.map");
    let out = rlpath()
        .args([
            "plan",
            "--json",
            "--planner",
            "astar",
            "--resolution",
            "0.25",
            "--map",
        ])
        .arg(&path)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json_of(&out.stdout);
    assert_eq!(v["map"]["name"], "maze-32-32-4");
    let (length, optimal) = (v["length"].as_f64(), v["optimal_length"].as_f64());
    let (length, optimal) = (length.expect("a length"), optimal.expect("an optimum"));
    assert!(optimal <= length + 1e-9, "{length} < {optimal}");
    rlpath()
        .arg("plan")
        .arg("--map")
        .arg(&path)
        .assert()
        .success()
        .stdout(predicate::str::contains("planner     exact"));
}

#[test]
fn a_bad_movingai_map_is_an_error_naming_file_line_and_column() {
    let dir = tempfile::tempdir().expect("a scratch directory");
    let path = dir.path().join("bad.map");
    let text = "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n";
    std::fs::write(&path, text).expect("writes");
    let at = format!(
        "{}, line 6, column 2: unknown map character 'x'",
        path.display()
    );
    rlpath()
        .arg("check-map")
        .arg(&path)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(at.as_str()));
    rlpath()
        .args(["plan", "--map"])
        .arg(&path)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(at.as_str()));
}
