//! `rlpath compare` on a tiny budget: files, table numbers, and resuming.

use std::path::Path;

use predicates::prelude::*;
use serde_json::Value;

mod common;

use common::{open_map, rlpath, root, TINY};

fn compare(out: &Path) -> (String, Value) {
    let output = rlpath()
        .args([
            "compare",
            "--algos",
            "her-sac,her-td3",
            "--seeds",
            "2",
            "--episodes",
            "6",
            "--json",
        ])
        .arg("--maps")
        .arg(open_map())
        .arg("--out")
        .arg(out)
        .args(TINY)
        .output()
        .expect("runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let v: Value = serde_json::from_slice(&output.stdout).expect("JSON");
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
    assert_eq!(rows.len(), 2);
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

    // Rerunning trains nothing and gives the same table.
    let (md2, _) = compare(&out);
    assert_eq!(md, md2);
    // A run interrupted half-way (no summary) is trained again from the start, and the
    // table (wall times aside) is the same as before.
    let victim = out.join("runs/open10__her-td3__1");
    let before = std::fs::read_to_string(victim.join("episodes.csv")).expect("csv");
    std::fs::remove_file(victim.join("summary.json")).expect("rm");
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
