//! The `rlpath` binary run as a user runs it: bundled maps, bad maps, bad arguments.

use std::path::{Path, PathBuf};

use crate::common::{predicate, Command};
use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn map(name: &str) -> PathBuf {
    root().join("maps").join(format!("{name}.toml"))
}

fn rlpath() -> Command {
    Command::rlpath()
}

fn json_of(out: &[u8]) -> Value {
    serde_json::from_slice(out).expect("stdout is one JSON object")
}

#[test]
fn check_map_accepts_bundled_maps_and_prints_the_optimum() {
    for (name, optimum) in [("map1", "20.688"), ("map2", "21.502")] {
        rlpath()
            .args(["check-map"])
            .arg(map(name))
            .assert()
            .success()
            .stdout(predicate::str::contains("valid"))
            .stdout(predicate::str::contains(optimum));
    }
}

#[test]
fn held_out_benchmark_maps_are_valid_and_reachable() {
    // bench/heldout.py trains on these; each must be a map check-map accepts.
    let mut n = 0;
    for entry in std::fs::read_dir(root().join("bench/maps")).expect("bench/maps") {
        let path = entry.expect("entry").path();
        let out = rlpath()
            .args(["check-map", "--json"])
            .arg(&path)
            .output()
            .expect("runs");
        assert!(out.status.success(), "{}", path.display());
        let v = json_of(&out.stdout);
        assert_eq!(v["valid"], true, "{}", path.display());
        assert!(v["optimal_length"].as_f64().is_some_and(|l| l > 14.0));
        n += 1;
    }
    assert_eq!(n, 24, "unseen1-24");
}

#[test]
fn check_map_json_has_the_summary() {
    let out = rlpath()
        .args(["check-map", "--json"])
        .arg(map("map1"))
        .output()
        .expect("runs");
    assert!(out.status.success());
    let v = json_of(&out.stdout);
    assert_eq!(v["valid"], true);
    assert_eq!(v["name"], "map1");
    assert_eq!(v["obstacles"].as_array().map(Vec::len), Some(7));
    let opt = v["optimal_length"].as_f64().expect("number");
    assert!((opt - 20.688).abs() < 1e-3, "{opt}");
}

#[test]
fn check_map_rejects_every_bad_map_with_exit_1_naming_the_file() {
    let dir = root().join("tests/maps/bad");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("bad maps") {
        let path = entry.expect("entry").path();
        let file_name = path
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned();
        rlpath()
            .arg("check-map")
            .arg(&path)
            .assert()
            .code(1)
            .stderr(predicate::str::contains(file_name.as_str()))
            .stderr(predicate::str::contains("panicked").not());
        let out = rlpath()
            .args(["check-map", "--json"])
            .arg(&path)
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(1));
        let v = json_of(&out.stdout);
        assert_eq!(v["valid"], false, "{file_name}");
        assert!(v["error"].as_str().is_some_and(|e| e.contains(&file_name)));
        n += 1;
    }
    assert!(n >= 20);
}

#[test]
fn check_map_on_a_missing_file_says_it_cannot_read_it() {
    rlpath()
        .args(["check-map", "no/such/map.toml"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("no/such/map.toml"))
        .stderr(predicate::str::contains("cannot read"));
}

#[test]
fn plan_exact_json_has_length_waypoints_planner_seconds() {
    let out = rlpath()
        .args(["plan", "--json", "--planner", "exact", "--map"])
        .arg(map("map2"))
        .output()
        .expect("runs");
    assert!(out.status.success());
    let v = json_of(&out.stdout);
    assert_eq!(v["planner"], "exact");
    assert!((v["length"].as_f64().expect("length") - 21.502).abs() < 1e-3);
    assert!(v["seconds"].as_f64().expect("seconds") >= 0.0);
    let wp = v["waypoints"].as_array().expect("waypoints");
    assert_eq!(wp.first(), Some(&serde_json::json!([1.0, 1.0])));
    assert_eq!(wp.last(), Some(&serde_json::json!([18.0, 10.0])));
}

#[test]
fn plan_astar_is_never_shorter_than_exact() {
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
        .arg(map("map1"))
        .output()
        .expect("runs");
    assert!(out.status.success());
    let v = json_of(&out.stdout);
    assert_eq!(v["planner"], "grid-astar");
    let len = v["length"].as_f64().expect("length");
    let opt = v["optimal_length"].as_f64().expect("optimal");
    assert!(len >= opt - 1e-9 && len < opt * 1.15, "{len} vs {opt}");
}

#[test]
fn sampling_planners_are_seeded_and_never_beat_the_optimum_and_apf_reports_getting_stuck() {
    for planner in ["rrt-star", "prm"] {
        let run = |seed: &str| {
            let out = rlpath()
                .args([
                    "plan",
                    "--json",
                    "--planner",
                    planner,
                    "--seed",
                    seed,
                    "--map",
                ])
                .arg(map("map2"))
                .output()
                .expect("runs");
            assert!(out.status.success(), "{planner}");
            json_of(&out.stdout)
        };
        let (a, b) = (run("3"), run("3"));
        assert_eq!(
            a["waypoints"], b["waypoints"],
            "{planner} is not deterministic"
        );
        let len = a["length"].as_f64().expect("length");
        assert!(
            (21.5018 - 1e-3..1.5 * 21.5018).contains(&len),
            "{planner}: {len}"
        );
    }
    rlpath()
        .args(["plan", "--planner", "apf", "--map"])
        .arg(map("map2"))
        .assert()
        .code(1)
        .stderr(predicate::str::contains("stuck in a local minimum"));
}

#[test]
fn plan_human_output_lists_waypoints() {
    rlpath()
        .args(["plan", "--map"])
        .arg(map("map1"))
        .assert()
        .success()
        .stdout(predicate::str::contains("length      20.688"))
        .stdout(predicate::str::contains("(6.75, 3.25)"));
}

#[test]
fn plan_with_a_bad_resolution_is_an_error_not_a_panic() {
    for bad in ["0", "-1", "nan", "1e-9"] {
        rlpath()
            .args(["plan", "--planner", "astar", "--resolution", bad, "--map"])
            .arg(map("map1"))
            .assert()
            .code(1)
            .stderr(predicate::str::contains("resolution"))
            .stderr(predicate::str::contains("panicked").not());
    }
}

#[test]
fn plan_plot_and_render_write_images() {
    let dir = tempfile::tempdir().expect("tempdir");
    let png = dir.path().join("plan.png");
    rlpath()
        .args(["plan", "--map"])
        .arg(map("map1"))
        .arg("--plot")
        .arg(&png)
        .assert()
        .success();
    let bytes = std::fs::read(&png).expect("png written");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");

    let svg = dir.path().join("map2.svg");
    rlpath()
        .args(["render", "--path", "exact", "--map"])
        .arg(map("map2"))
        .arg("--out")
        .arg(&svg)
        .assert()
        .success();
    let text = std::fs::read_to_string(&svg).expect("svg written");
    assert!(text.contains("<svg") && text.contains("map2"));

    let out = rlpath()
        .args(["render", "--json", "--path", "exact", "--map"])
        .arg(map("map1"))
        .arg("--out")
        .arg(dir.path().join("j.png"))
        .output()
        .expect("runs");
    assert!(out.status.success());
    let v = json_of(&out.stdout);
    assert_eq!(v["map"]["name"], "map1");
    assert!((v["path"]["length"].as_f64().expect("length") - 20.688).abs() < 1e-3);
}

#[test]
fn render_to_an_unknown_format_or_missing_dir_fails_cleanly() {
    let dir = tempfile::tempdir().expect("tempdir");
    rlpath()
        .args(["render", "--map"])
        .arg(map("map1"))
        .arg("--out")
        .arg(dir.path().join("map.jpg"))
        .assert()
        .code(1)
        .stderr(predicate::str::contains("map.jpg"));
    rlpath()
        .args(["render", "--map"])
        .arg(map("map1"))
        .arg("--out")
        .arg(dir.path().join("missing/dir/map.png"))
        .assert()
        .code(1)
        .stderr(predicate::str::contains("panicked").not());
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 0);
}

#[test]
fn usage_errors_exit_with_2() {
    rlpath().arg("no-such-command").assert().code(2);
    rlpath().arg("plan").assert().code(2);
    rlpath()
        .args(["plan", "--planner", "dijkstra", "--map"])
        .arg(map("map1"))
        .assert()
        .code(2);
}

#[test]
fn every_subcommand_has_help() {
    for sub in [
        "check-map",
        "plan",
        "render",
        "train",
        "eval",
        "compare",
        "report",
    ] {
        rlpath()
            .args([sub, "--help"])
            .assert()
            .success()
            .stdout(predicate::str::contains("Usage: rlpath"));
    }
}

#[test]
fn output_into_a_closed_pipe_ends_quietly_without_a_panic() {
    // `rlpath plan ... | head -1`: the reader goes away before the writer is done.
    let mut child = std::process::Command::new(crate::common::binary())
        .args(["plan", "--planner", "rrt-star", "--map"])
        .arg(map("map2"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawns");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("waits");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.is_empty(), "no error either: {stderr}");
}

#[test]
fn a_missing_map_is_named_once_with_its_cause_once() {
    let dir = tempfile::tempdir().expect("tempdir");
    let missing = dir.path().join("no_such_map.toml");
    let out = rlpath()
        .args(["train", "--algo", "her-sac", "--map"])
        .arg(&missing)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no_such_map.toml"), "{err}");
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
}
