//! Training over a map distribution, `rlpath navigate` and `rlpath benchmark`, as a user
//! runs them, on tiny budgets.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common::{predicate, rlpath, root, TINY};

/// A config training over generated sparse maps with the transferable observation.
fn maps_config(dir: &Path) -> PathBuf {
    let p = dir.join("over-maps.toml");
    std::fs::write(
        &p,
        "algo = \"her-sac\"\nepisodes = 6\n[env]\nmax_steps = \"auto\"\n\
         [observation]\nkind = \"ego\"\nrays = 8\n[maps]\nfamily = \"sparse\"\nwidth = 12.0\n\
         height = 10.0\neval_episodes = 3\n",
    )
    .expect("config written");
    p
}

/// Trains over the maps of `maps_config` into `out`; returns summary.json with run_dir.
fn train_over_maps(out: &Path) -> Value {
    let cfg = maps_config(out);
    rlpath()
        .args(["train", "--json", "--config"])
        .arg(&cfg)
        .arg("--out")
        .arg(out)
        .args(
            TINY.chunks(2)
                .filter(|pair| !pair[1].starts_with("env.max_steps"))
                .flatten(),
        )
        .json()
}

#[test]
fn a_run_over_a_family_is_named_by_it_and_evaluates_on_its_validation_maps() {
    let dir = tempfile::tempdir().expect("tempdir");
    let s = train_over_maps(dir.path());
    assert_eq!(s["map"], "sparse");
    assert_eq!(s["episodes"], 6);
    let rate = s["final_success_rate"].as_f64().expect("a success rate");
    assert!((0.0..=1.0).contains(&rate));
    assert!(s["final_spl"].as_f64().is_some());
    let run = PathBuf::from(s["run_dir"].as_str().expect("run_dir"));
    assert!(run
        .file_name()
        .and_then(|n| n.to_str())
        .is_some_and(|n| n.starts_with("sparse__her-sac__0__")));
    let evals = std::fs::read_to_string(run.join("evals.csv")).expect("evals.csv");
    let header = evals.lines().next().unwrap_or_default();
    assert!(header.ends_with("episodes,success_rate,spl"), "{header}");
    assert!(
        evals.lines().nth(1).is_some_and(|l| l.contains(",3,")),
        "{evals}"
    );
    let config = std::fs::read_to_string(run.join("config.toml")).expect("config.toml");
    assert!(config.contains("[maps]") && config.contains("family = \"sparse\""));
    // The run resumes like any other (it is complete: nothing to do).
    rlpath()
        .args(["train", "--resume"])
        .arg(&run)
        .assert()
        .success()
        .stdout(predicate::str::contains("complete already"));
}

#[test]
fn a_map_with_a_maps_section_and_bad_family_parameters_are_usage_errors() {
    let dir = tempfile::tempdir().expect("tempdir");
    let cfg = maps_config(dir.path());
    rlpath()
        .args(["train", "--config"])
        .arg(&cfg)
        .arg("--map")
        .arg(root().join("maps/map1.toml"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains("[maps]"));
    rlpath()
        .args(["train", "--config"])
        .arg(&cfg)
        .args(["--set", "maps.door_width=[0.1, 0.2]"])
        .arg("--out")
        .arg(dir.path())
        .assert()
        .code(2)
        .stderr(predicate::str::contains("door_width"));
    rlpath()
        .args(["train", "--algo", "her-sac", "--out"])
        .arg(dir.path())
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--map is required"));
}

#[test]
fn navigate_and_benchmark_run_a_policy_beside_the_planners() {
    let dir = tempfile::tempdir().expect("tempdir");
    let s = train_over_maps(dir.path());
    let run = PathBuf::from(s["run_dir"].as_str().expect("run_dir"));
    let plot = dir.path().join("nav.png");
    let v: Value = rlpath()
        .args(["navigate", "--json", "--policy"])
        .arg(&run)
        .arg("--map")
        .arg(root().join("maps/map2.toml"))
        .args(["--start", "1,1", "--goal", "18,3", "--plot"])
        .arg(&plot)
        .arg("--animate")
        .arg(dir.path().join("nav.svg"))
        .json();
    for key in [
        "success",
        "path_length",
        "optimal_length",
        "steps",
        "collisions",
        "decisions_per_second",
    ] {
        assert!(!v[key].is_null(), "{key} in {v}");
    }
    assert!(v["steps"].as_u64().is_some_and(|n| n >= 1));
    assert!(plot.is_file());
    assert!(v["sensed_blocked_cells"].is_null(), "no sensed map: {v}");
    // The animation: the robot's x animated through a position per step (and the hold).
    let svg = std::fs::read_to_string(dir.path().join("nav.svg")).expect("animation written");
    assert_eq!(v["animation"].as_str(), dir.path().join("nav.svg").to_str());
    let cx = svg
        .split("attributeName=\"cx\"")
        .nth(1)
        .expect("the robot moves");
    let values = cx
        .split("values=\"")
        .nth(1)
        .and_then(|r| r.split('"').next());
    let frames = values.expect("values").split(';').count() as u64;
    assert_eq!(frames, v["steps"].as_u64().expect("steps") + 2);
    // Subgoals on a MovingAI map (its default start and goal).
    rlpath()
        .args(["navigate", "--subgoals", "astar", "--policy"])
        .arg(&run)
        .arg("--map")
        .arg(root().join("../shared/benchmarks/movingai/maze-32-32-4.map"))
        .assert()
        .success()
        .stdout(predicate::str::contains("subgoals astar"));
    // A start inside an obstacle is an error naming it.
    rlpath()
        .args(["navigate", "--policy"])
        .arg(&run)
        .arg("--map")
        .arg(root().join("maps/map1.toml"))
        .args(["--start", "2,10"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("start"));

    let bench = dir.path().join("bench");
    let table: Value = rlpath()
        .args([
            "benchmark",
            "--json",
            "--suite",
            "doors",
            "--count",
            "3",
            "--subgoals",
            "none,astar",
        ])
        .args(["--planners", "exact,apf", "--policy"])
        .arg(&run)
        .arg("--out")
        .arg(&bench)
        .json();
    let rows = table.as_array().expect("rows");
    let methods: Vec<&str> = rows.iter().filter_map(|r| r["method"].as_str()).collect();
    assert_eq!(methods, ["navigator", "navigator+astar", "exact", "apf"]);
    for r in rows {
        for key in [
            "episodes",
            "success_rate",
            "collision_rate",
            "timeout_rate",
            "spl",
            "mean_path_ratio",
        ] {
            assert!(r.get(key).is_some(), "{key} in {r}");
        }
        assert_eq!(r["episodes"], 3);
    }
    let exact = &rows[2];
    assert_eq!(exact["success_rate"], 1.0);
    assert!(
        (exact["spl"].as_f64().unwrap_or(0.0) - 1.0).abs() < 1e-9,
        "{exact}"
    );
    for f in ["episodes.csv", "table.csv", "table.md", "table.json"] {
        assert!(bench.join(f).is_file(), "{f}");
    }
    for f in [
        "success_by_group",
        "spl_by_group",
        "success_by_length",
        "example_paths",
    ] {
        assert!(bench.join(format!("{f}.png")).is_file(), "{f}.png");
    }
    assert_eq!(
        std::fs::read_to_string(bench.join("episodes.csv"))
            .expect("episodes.csv")
            .lines()
            .count(),
        1 + 4 * 3
    );
}

#[test]
fn benchmark_reads_scenario_files_and_names_a_bad_suite() {
    let scen = root().join("../shared/benchmarks/movingai/room-32-32-4-random-1.scen");
    let rows: Value = rlpath()
        .args([
            "benchmark",
            "--json",
            "--policy",
            "none",
            "--planners",
            "exact,astar",
        ])
        .arg("--suite")
        .arg(&scen)
        .args(["--limit", "4", "--seed", "1"])
        .json();
    let rows = rows.as_array().expect("rows");
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["group"], "room-32-32-4");
    assert_eq!(rows[0]["episodes"], 4);
    assert_eq!(rows[0]["success_rate"], 1.0);
    rlpath()
        .args(["benchmark", "--policy", "none", "--suite", "castle"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("castle"));
    rlpath()
        .args([
            "benchmark",
            "--policy",
            "none",
            "--planners",
            "dijkstra",
            "--suite",
            "rooms",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("dijkstra"));
    // No episodes asked for: an error, not an empty table.
    for (flag, value) in [("--count", "0"), ("--limit", "0"), ("--count", "-3")] {
        rlpath()
            .args(["benchmark", "--policy", "none", "--suite", "rooms"])
            .arg(format!("{flag}={value}"))
            .assert()
            .code(2)
            .stderr(predicate::str::contains(flag))
            .stderr(predicate::str::contains("at least 1"));
    }
}

#[test]
fn the_shield_keeps_the_bundled_navigator_off_the_obstacles() {
    // Exact subgoals on 40 clutter maps of the test split: without the shield some of the
    // bundled navigator's own moves (not averaged over the symmetries, which on these
    // maps block none) are blocked (each a failed episode); with it none is, and at least
    // as many episodes succeed.
    let table: Value = rlpath()
        .args(["benchmark", "--json", "--suite", "clutter", "--count", "40"])
        .arg("--no-symmetry")
        .args([
            "--subgoals",
            "exact",
            "--shield",
            "also",
            "--planners",
            "none",
        ])
        .json();
    let row = |method: &str| {
        table
            .as_array()
            .and_then(|rows| {
                rows.iter()
                    .find(|r| r["method"] == method && r["group"] == "clutter")
            })
            .cloned()
            .unwrap_or_else(|| panic!("no {method} row in {table}"))
    };
    let (bare, shielded) = (row("navigator+exact"), row("navigator+exact+shield"));
    let rate = |r: &Value, k: &str| r[k].as_f64().expect("a rate");
    assert!(rate(&bare, "collision_rate") > 0.0, "{bare}");
    assert_eq!(rate(&shielded, "collision_rate"), 0.0, "{shielded}");
    assert!(rate(&shielded, "success_rate") >= rate(&bare, "success_rate"));
    assert!(rate(&shielded, "success_rate") >= 0.9, "{shielded}");

    // `navigate --shield` says how many moves it changed.
    let map = root().join("maps/map2.toml");
    let v: Value = rlpath()
        .args([
            "navigate",
            "--json",
            "--subgoals",
            "exact",
            "--shield",
            "--map",
        ])
        .arg(&map)
        .json();
    assert_eq!(v["shield"], true);
    assert_eq!(v["symmetric"], true);
    assert_eq!(v["subgoals"], "exact");
    assert_eq!(v["collisions"], 0, "{v}");
    assert!(v["shielded_moves"].as_u64().is_some(), "{v}");
    // A bad --subgoals or --lookahead is named.
    rlpath()
        .args([
            "benchmark",
            "--suite",
            "sparse",
            "--subgoals",
            "none,dijkstra",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--subgoals"));
    rlpath()
        .args(["navigate", "--lookahead", "0", "--map"])
        .arg(&map)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--lookahead"));
}

#[test]
fn the_baselines_among_movers_run_at_each_speed_and_draw_the_measures_by_speed() {
    // 12 sparse maps at two mover speeds: the blind follower of the exact path is struck
    // far more often than the replanner that sees the movers; the table has a group per
    // speed, and --out draws metrics_by_speed.
    let out = tempfile::tempdir().expect("tempdir");
    let table: Value = rlpath()
        .args([
            "benchmark",
            "--json",
            "--policy",
            "none",
            "--suite",
            "sparse",
        ])
        .args(["--count", "12", "--mover-speeds", "0.25,1.0"])
        .args([
            "--planners",
            "exact-follow,astar-replan,orca,apf-live",
            "--out",
        ])
        .arg(out.path())
        .json();
    let rows = table.as_array().expect("rows");
    let row = |method: &str, group: &str| {
        rows.iter()
            .find(|r| r["method"] == method && r["group"] == group)
            .unwrap_or_else(|| panic!("no {method} / {group} row in {table}"))
    };
    let rate = |r: &Value, k: &str| r[k].as_f64().expect("a rate");
    for group in ["sparse speed 0.25", "sparse speed 1"] {
        let blind = row("exact-follow", group);
        let replan = row("astar-replan", group);
        assert!(rate(blind, "strike_rate") >= 0.3, "{blind}");
        assert!(
            rate(replan, "strike_rate") < rate(blind, "strike_rate"),
            "{replan}"
        );
        assert!(
            rate(replan, "success_rate") > rate(blind, "success_rate"),
            "{replan}"
        );
        row("orca", group);
        row("apf-live", group);
    }
    assert!(out.path().join("metrics_by_speed.png").exists());
    assert!(out.path().join("metrics_by_speed.svg").exists());
    // The page embeds the figures and the example episodes step by step (animated SVGs).
    let page = std::fs::read_to_string(out.path().join("report.html")).expect("report.html");
    assert!(
        page.contains("data:image/png;base64,"),
        "no figure in the page"
    );
    assert!(
        page.contains("data:image/svg+xml;base64,"),
        "no animation in the page"
    );
    let anim = out.path().join("animations/example-0-astar-replan.svg");
    let svg = std::fs::read_to_string(&anim).expect("an animation");
    assert!(svg.contains("<animate"), "{}", anim.display());
    let csv = std::fs::read_to_string(out.path().join("episodes.csv")).expect("episodes.csv");
    assert!(
        csv.lines().next().is_some_and(|h| h.contains("struck")),
        "{csv}"
    );
    // By count: every count at every speed, a group each, and the figure by count.
    let out2 = tempfile::tempdir().expect("tempdir");
    let by_count: Value = rlpath()
        .args([
            "benchmark",
            "--json",
            "--policy",
            "none",
            "--suite",
            "sparse",
        ])
        .args([
            "--count",
            "4",
            "--mover-counts",
            "1,3",
            "--mover-speeds",
            "0.5",
        ])
        .args(["--planners", "exact-follow", "--out"])
        .arg(out2.path())
        .json();
    for group in ["sparse movers 1 speed 0.5", "sparse movers 3 speed 0.5"] {
        assert!(
            by_count
                .as_array()
                .is_some_and(|rows| rows.iter().any(|r| r["group"] == group)),
            "no {group} in {by_count}"
        );
    }
    assert!(out2.path().join("metrics_by_count.png").exists());
    // The bundled navigator among movers with carrots on the replanned snapshot path.
    let nav: Value = rlpath()
        .args(["benchmark", "--json", "--suite", "sparse", "--count", "4"])
        .args([
            "--mover-speeds",
            "0.5",
            "--subgoals",
            "replan",
            "--shield",
            "only",
        ])
        .args(["--planners", "none"])
        .json();
    assert!(
        nav.as_array().is_some_and(|rows| rows
            .iter()
            .any(|r| r["method"] == "navigator+replan+shield" && r["episodes"] == 4)),
        "{nav}"
    );
    assert!(!out2.path().join("metrics_by_speed.png").exists());
    // The settings apply to generated maps only; a bad baseline is named with the list.
    rlpath()
        .args(["benchmark", "--policy", "none", "--suite"])
        .arg(root().join("maps"))
        .args(["--mover-speeds", "0.5"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("not a family suite"));
    rlpath()
        .args([
            "benchmark",
            "--policy",
            "none",
            "--suite",
            "sparse",
            "--planners",
            "dwa",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("orca"));
    rlpath()
        .args(["benchmark", "--suite", "sparse", "--mover-speeds=0.5,nan"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--mover-speeds"));
}

#[test]
fn on_mazes_never_seen_the_sensed_plan_finds_the_way_the_policy_alone_does_not() {
    // 30 maze maps of the test split, the bundled navigator with the shield: alone it
    // wanders in the corridors (34 % of 200 maps); with carrots on a plan through what its
    // own scans have shown (the map not given to it), it reaches the goal on most (91 %).
    let table: Value = rlpath()
        .args(["benchmark", "--json", "--suite", "maze", "--count", "30"])
        .args([
            "--subgoals",
            "none,sensed",
            "--shield",
            "only",
            "--planners",
            "none",
        ])
        .json();
    let success = |method: &str| {
        table
            .as_array()
            .and_then(|rows| {
                rows.iter()
                    .find(|r| r["method"] == method && r["group"] == "maze")
            })
            .and_then(|r| r["success_rate"].as_f64())
            .unwrap_or_else(|| panic!("no {method} row in {table}"))
    };
    let (alone, sensed) = (
        success("navigator+shield"),
        success("navigator+sensed+shield"),
    );
    assert!(sensed >= 0.8, "sensed {sensed}");
    assert!(sensed >= alone + 0.3, "sensed {sensed}, alone {alone}");
    // `navigate --subgoals sensed` names its mode, in its output and on its plot.
    let dir = tempfile::tempdir().expect("tempdir");
    let plot = dir.path().join("nav.svg");
    let v: Value = rlpath()
        .args([
            "navigate",
            "--json",
            "--subgoals",
            "sensed",
            "--shield",
            "--map",
        ])
        .arg(root().join("maps/map1.toml"))
        .arg("--plot")
        .arg(&plot)
        .json();
    assert_eq!(v["subgoals"], "sensed");
    assert_eq!(v["success"], true, "{v}");
    let svg = std::fs::read_to_string(&plot).expect("plot written");
    assert!(
        svg.contains("navigator+sensed+shield"),
        "the legend names the mode"
    );
    // The robot's own map is drawn under the path, with its legend line.
    assert!(v["sensed_blocked_cells"].as_u64().unwrap_or(0) > 50, "{v}");
    assert!(
        svg.contains("seen blocked (own scans)"),
        "the sensed cells' legend"
    );
}
