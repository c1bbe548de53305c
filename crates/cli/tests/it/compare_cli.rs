//! `rlpath compare` on a tiny budget: files, table numbers, planners, the report, and
//! resuming; `rlpath report` rebuilding them from the run directories.

use std::path::{Path, PathBuf};

use crate::common::{predicate, Command};
use serde_json::Value;

use crate::common::{open_map, rlpath, root, TINY};

fn compare(out: &Path) -> (String, Value) {
    let v: Value = rlpath()
        .args([
            "compare",
            "--algos",
            "her-sac,her-td3",
            "--seeds",
            "2",
            "--episodes",
            "6",
            "--planners",
            "exact,apf",
            "--json",
        ])
        .arg("--maps")
        .arg(open_map())
        .arg("--out")
        .arg(out)
        .args(TINY)
        .json();
    (
        std::fs::read_to_string(out.join("table.md")).expect("table.md"),
        v,
    )
}

#[test]
fn compare_writes_runs_and_a_table_that_matches_them_and_resumes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("res");
    let (md, v) = compare(&out);
    assert!(out.join("table.csv").is_file());
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 4, "two algorithms and two planners");
    for algo in ["her-sac", "her-td3"] {
        for seed in 0..2 {
            let run = out.join("runs").join(format!("open10__{algo}__{seed}"));
            assert!(run.join("summary.json").is_file(), "{}", run.display());
        }
        // The table's wall-seconds mean equals the mean recomputed from the run directories.
        let walls: Vec<f64> = (0..2)
            .map(|seed| {
                let s: Value = serde_json::from_str(
                    &std::fs::read_to_string(
                        out.join("runs")
                            .join(format!("open10__{algo}__{seed}/summary.json")),
                    )
                    .expect("summary"),
                )
                .expect("json");
                s["wall_seconds"].as_f64().expect("wall")
            })
            .collect();
        let row = rows.iter().find(|r| r["algo"] == algo).expect("row");
        let mean = (walls[0] + walls[1]) / 2.0;
        let cell = row["wall_seconds"].as_str().expect("cell");
        assert!(
            cell.starts_with(&format!("{mean:.1} ±")),
            "{cell} vs {mean}"
        );
        assert_eq!(row["seeds"], 2);
    }
    assert!(md.contains("| her-sac | open10 | 2 | 6 |"), "{md}");
    check_report_files(&out, &md);

    // Rerunning trains nothing and gives the same table.
    let (md2, _) = compare(&out);
    assert_eq!(md, md2);
    // A run interrupted half-way (no summary) is trained again from the start, and the
    // table (wall times aside) is the same as before.
    let victim = out.join("runs/open10__her-td3__1");
    let before = std::fs::read_to_string(victim.join("episodes.csv")).expect("csv");
    std::fs::remove_file(victim.join("summary.json")).expect("rm");
    // `rlpath report` skips it, naming it, and reports the rest.
    let rep = rlpath().arg("report").arg(&out).output().expect("runs");
    assert!(rep.status.success());
    let stderr = String::from_utf8_lossy(&rep.stderr);
    assert!(
        stderr.contains("warning: skipped") && stderr.contains("open10__her-td3__1"),
        "{stderr}"
    );
    let partial = std::fs::read_to_string(out.join("table.md")).expect("table.md");
    assert!(
        partial.contains("| her-td3 | open10 | 1 | 6 |"),
        "{partial}"
    );
    let (_, v3) = compare(&out);
    let after = std::fs::read_to_string(victim.join("episodes.csv")).expect("csv");
    assert_eq!(before, after, "a retrained run reproduces its episodes");
    for (a, b) in v["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .zip(v3["rows"].as_array().expect("rows"))
    {
        for key in [
            "convergence_start",
            "eventual_convergence",
            "median_solved_at",
            "path_length",
            "final_success",
        ] {
            assert_eq!(a[key], b[key], "{key}");
        }
    }
}

/// `rlpath compare` of her-sac on `map`, seed 0 only, `episodes` each, with `planners`.
fn her_sac_one_seed(map: &Path, episodes: &str, planners: &str, out: &Path) -> Command {
    let mut cmd = rlpath();
    cmd.args(["compare", "--algos", "her-sac", "--seeds", "1"])
        .args(["--episodes", episodes, "--planners", planners])
        .arg("--maps")
        .arg(map)
        .arg("--out")
        .arg(out)
        .args(TINY);
    cmd
}

fn summary(out: &Path, run: &str) -> Value {
    let p = out.join("runs").join(run).join("summary.json");
    serde_json::from_str(&std::fs::read_to_string(&p).expect("summary")).expect("json")
}

/// Every file compare writes besides the runs, their contents checked against the run
/// directories and planner records, and `rlpath report` rebuilding an identical table.
fn check_report_files(out: &Path, md: &str) {
    let figures = ["reward", "steps", "success", "paths_open10"];
    for f in figures {
        let png = std::fs::read(out.join(format!("{f}.png"))).expect("png");
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{f}.png");
        let svg = std::fs::read_to_string(out.join(format!("{f}.svg"))).expect("svg");
        assert!(svg.contains("<svg"), "{f}.svg");
    }
    let reward = std::fs::read_to_string(out.join("reward.svg")).expect("svg");
    assert!(reward.contains("(a) HER-SAC, open10") && reward.contains("(b) HER-TD3, open10"));
    let paths = std::fs::read_to_string(out.join("paths_open10.svg")).expect("svg");
    assert!(paths.contains("seed 0") && paths.contains("exact shortest"));
    // The planners' paths beside the learned ones; the exact planner's is the reference.
    assert!(paths.contains("apf, length"), "the apf planner's path");
    assert_eq!(
        paths.matches("exact").count(),
        1,
        "the exact path drawn once"
    );

    // The manifest: the command line and the resolved experiment.
    let m: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("compare.json")).expect("compare.json"),
    )
    .expect("json");
    assert_eq!(m["algos"], serde_json::json!(["her-sac", "her-td3"]));
    assert_eq!(m["maps"][0]["name"], "open10");
    assert_eq!(m["seeds"], 2);
    assert_eq!(m["planners"], serde_json::json!(["exact", "apf"]));
    assert!(m["argv"]
        .as_array()
        .expect("argv")
        .iter()
        .any(|a| a == "--planners"));
    assert!(m["machine"]["cores"].as_u64().expect("cores") >= 1);
    assert!(m["sets"]
        .as_array()
        .expect("sets")
        .iter()
        .any(|s| s == "episodes=6"));

    // Planner rows from the planner records.
    let csv_rows = read_table_csv(out);
    for planner in ["exact", "apf"] {
        let rec: Value = serde_json::from_str(
            &std::fs::read_to_string(out.join(format!("planners/open10__{planner}__0.json")))
                .expect("planner record"),
        )
        .expect("json");
        assert_eq!(rec["success"], true, "{planner} on the open map");
        let row = csv_rows
            .iter()
            .find(|r| r["algo"] == planner && r["kind"] == "planner")
            .expect("planner row");
        assert_eq!(row["final_success"], "1");
        let len = rec["length"].as_f64().expect("length");
        // One deterministic run: its values alone.
        assert_eq!(row["seeds"], "1");
        assert_eq!(row["path_length"], format!("{len:.3}"), "{row:?}");
        let ms = rec["planning_ms"].as_f64().expect("ms");
        assert_eq!(row["planning_ms"], format!("{ms:.3}"), "{row:?}");
    }
    // Algorithm rows from the summaries.
    for algo in ["her-sac", "her-td3"] {
        let s: Vec<Value> = (0..2)
            .map(|seed| summary(out, &format!("open10__{algo}__{seed}")))
            .collect();
        let row = csv_rows
            .iter()
            .find(|r| r["algo"] == algo && r["kind"] == "learned")
            .expect("row");
        let ok = s.iter().filter(|s| s["final_success"] == true).count();
        assert_eq!(row["final_success"], ok.to_string());
        let solved = s.iter().filter(|s| !s["solved_at"].is_null()).count();
        assert_eq!(row["solved"], solved.to_string());
        let lengths: Vec<f64> = s
            .iter()
            .filter(|s| s["final_success"] == true)
            .map(|s| s["final_path_length"].as_f64().expect("len"))
            .collect();
        if lengths.len() == 2 {
            let mean = (lengths[0] + lengths[1]) / 2.0;
            assert!(row["path_length"].starts_with(&format!("{mean:.3} ±")));
        } else if lengths.is_empty() {
            assert_eq!(row["path_length"], "0/2 defined");
        }
        assert_eq!(row["episodes"], "6");
    }

    // The page: self-contained, every figure embedded, the command and configurations.
    let html = std::fs::read_to_string(out.join("report.html")).expect("report.html");
    assert!(!html.contains("http://") && !html.contains("https://"));
    assert!(!html.contains("<script"));
    assert_eq!(
        html.matches("src=\"data:image/png;base64,").count(),
        figures.len(),
        "one embedded PNG per figure"
    );
    for title in [
        "Reward per episode",
        "Steps per episode",
        "Greedy evaluation success over training",
        "Final greedy paths on open10",
    ] {
        assert!(html.contains(&format!("alt=\"{title}\"")), "{title}");
    }
    assert!(
        html.contains("compare --algos her-sac,her-td3"),
        "the command line"
    );
    assert!(
        html.contains("<details><summary>her-sac"),
        "her-sac's configuration"
    );
    assert!(html.contains("apf (planner)") && html.contains("<table>"));
    // Each algorithm's final greedy episode, step by step, embedded and beside the page.
    for algo in ["her-sac", "her-td3"] {
        let anim = out.join(format!("animations/open10-{algo}.svg"));
        let svg = std::fs::read_to_string(&anim).expect("animation");
        assert!(svg.contains("<animate"), "{}", anim.display());
        assert!(
            html.contains(&format!("alt=\"{algo} on open10\"")),
            "{algo}'s episode"
        );
    }
    assert!(html.contains("Episodes, step by step") && html.contains("href=\"#episodes\""));
    assert_eq!(html.matches("src=\"data:image/svg+xml;base64,").count(), 2);

    // `rlpath report` rebuilds the same table from the directories alone.
    std::fs::remove_file(out.join("table.md")).expect("rm");
    std::fs::remove_file(out.join("report.html")).expect("rm");
    let rep = rlpath()
        .arg("report")
        .arg(out)
        .arg("--json")
        .output()
        .expect("runs");
    assert!(
        rep.status.success(),
        "{}",
        String::from_utf8_lossy(&rep.stderr)
    );
    let v: Value = serde_json::from_slice(&rep.stdout).expect("JSON");
    assert_eq!(v["runs"], 4);
    assert_eq!(
        std::fs::read_to_string(out.join("table.md")).expect("table.md"),
        md,
        "report rebuilds an identical table"
    );
    assert!(out.join("report.html").is_file());
}

fn read_table_csv(out: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut r = csv::Reader::from_path(out.join("table.csv")).expect("table.csv");
    r.deserialize().map(|row| row.expect("row")).collect()
}

#[test]
fn apf_caught_in_a_cup_is_a_failure_in_the_table() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("cup");
    let cup: PathBuf = root().join("tests/maps/cup10.toml");
    her_sac_one_seed(&cup, "3", "apf,exact", &out)
        .assert()
        .success();
    let md = std::fs::read_to_string(out.join("table.md")).expect("table.md");
    let apf = md
        .lines()
        .find(|l| l.starts_with("| apf (planner) | cup10 |"))
        .expect("an apf row");
    assert!(apf.contains("| 0/1 |"), "{apf}");
    assert!(
        apf.contains("1/1 failed: APF stuck in a local minimum"),
        "{apf}"
    );
    let exact = md
        .lines()
        .find(|l| l.starts_with("| exact (planner) | cup10 |"))
        .expect("an exact row");
    assert!(
        exact.contains("| 1/1 | 9.735 | 9.735 | 1.0000 |"),
        "{exact}"
    );
    let rec: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("planners/cup10__apf__0.json")).expect("record"),
    )
    .expect("json");
    assert_eq!(rec["success"], false);
    assert_eq!(rec["failure_kind"], "stuck");
}

#[test]
fn a_planner_record_with_a_waypoint_off_the_map_is_left_out_of_the_paths_figure() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("res");
    her_sac_one_seed(&open_map(), "2", "astar", &out)
        .assert()
        .success();
    let figure = out.join("paths_open10.svg");
    let svg = std::fs::read_to_string(&figure).expect("svg");
    assert!(svg.contains("astar, length"), "the astar path is drawn");

    // A damaged record (still valid JSON): the report is written without that path.
    let record = out.join("planners/open10__astar__0.json");
    let mut rec: Value =
        serde_json::from_str(&std::fs::read_to_string(&record).expect("record")).expect("json");
    rec["waypoints"] = serde_json::json!([[1.0, 1.0], [100.0, 100.0]]);
    std::fs::write(&record, rec.to_string()).expect("write");
    rlpath()
        .arg("report")
        .arg(&out)
        .assert()
        .success()
        .stderr(predicate::str::contains(
            "no astar path on open10 in the paths figure",
        ));
    let svg = std::fs::read_to_string(&figure).expect("svg");
    assert!(
        !svg.contains("astar, length"),
        "the damaged path is left out"
    );
    assert!(svg.contains("exact shortest"));
}

#[test]
fn report_of_a_directory_without_runs_fails_naming_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    rlpath()
        .arg("report")
        .arg(dir.path())
        .assert()
        .code(1)
        .stderr(predicate::str::contains(dir.path().display().to_string()))
        .stderr(predicate::str::contains("no runs"));
}

#[test]
fn paper_preset_names_the_papers_algorithms_maps_and_configs() {
    // From the repository's root the preset finds maps/ and configs/paper; with a bad
    // --config-dir override the preset's algorithms are what the error names.
    let dir = tempfile::tempdir().expect("tempdir");
    rlpath()
        .current_dir(root())
        .args(["compare", "--preset", "paper", "--config-dir"])
        .arg(dir.path())
        .arg("--out")
        .arg(dir.path())
        .assert()
        .code(2)
        .stderr(predicate::str::contains("ddpg.toml"));
}

#[test]
fn paper_plus_preset_runs_the_papers_experiment_with_the_paper_plus_configs() {
    // Two episodes of every run (no updates: they start at episode 200), one seed.
    let dir = tempfile::tempdir().expect("tempdir");
    rlpath()
        .current_dir(root())
        .args([
            "compare",
            "--preset",
            "paper-plus",
            "--episodes",
            "2",
            "--seeds",
            "1",
        ])
        .arg("--out")
        .arg(dir.path())
        .assert()
        .success();
    let manifest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("compare.json")).expect("compare.json"),
    )
    .expect("compare.json is JSON");
    assert_eq!(manifest["preset"], "paper-plus");
    assert_eq!(manifest["config_dir"], "configs/paper-plus");
    for algo in ["ddpg", "sac-v1", "her-sac-v1"] {
        for map in ["map1", "map2"] {
            let config = dir
                .path()
                .join(format!("runs/{map}__{algo}__0/config.toml"));
            let text = std::fs::read_to_string(&config).expect("the run's config.toml");
            assert!(
                text.contains("kind = \"range_sensors\""),
                "{}",
                config.display()
            );
            assert!(
                text.contains("random_start_fraction = 0.7"),
                "{}",
                config.display()
            );
            assert!(text.contains("n_train = 20"), "{}", config.display());
        }
    }
}

#[test]
fn compare_without_algorithms_or_with_a_missing_config_is_a_usage_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    rlpath()
        .args(["compare", "--algos", "her-sac", "--seeds", "0", "--maps"])
        .arg(open_map())
        .arg("--out")
        .arg(dir.path())
        .assert()
        .code(2);
    rlpath()
        .args(["compare", "--algos", "her-sac", "--config-dir"])
        .arg(dir.path())
        .arg("--maps")
        .arg(open_map())
        .arg("--out")
        .arg(dir.path())
        .assert()
        .code(2)
        .stderr(predicate::str::contains("her-sac.toml"));
}

#[test]
fn the_report_animates_each_episode_with_the_movers_of_its_map() {
    let dir = tempfile::tempdir().expect("tempdir");
    let map = dir.path().join("crossing.toml");
    std::fs::write(
        &map,
        "name = \"crossing\"\nwidth = 10.0\nheight = 10.0\nstart = [1.0, 5.0]\ngoal = [9.0, 5.0]\n\
         [[movers]]\nsize = [1.0, 1.0]\npath = [[5.0, 1.5], [5.0, 8.5]]\nspeed = 0.5\n",
    )
    .expect("map");
    let out = dir.path().join("res");
    her_sac_one_seed(&map, "3", "exact", &out)
        .assert()
        .success();
    let svg = std::fs::read_to_string(out.join("animations/crossing-her-sac.svg"))
        .expect("the episode's animation");
    // The mover (an orange rectangle) and the robot (a disc) both move, each animated.
    let mover = svg
        .split("<rect")
        .find(|r| r.contains("fill-opacity=\"0.85\""))
        .expect("the mover's rectangle");
    assert!(mover.to_ascii_lowercase().contains("#eb7d19"), "{mover}");
    assert_eq!(
        mover
            .split("</rect>")
            .next()
            .map(|r| r.matches("<animate").count()),
        Some(2)
    );
    assert!(
        svg.contains("<circle") && svg.matches("<animate").count() >= 4,
        "{svg}"
    );
    let html = std::fs::read_to_string(out.join("report.html")).expect("report.html");
    assert!(html.contains("alt=\"her-sac on crossing\""));
    assert!(html.contains("data:image/svg+xml;base64,"));
}
