//! `rlpath train` and `rlpath eval` as a user runs them, on tiny budgets.

use std::path::{Path, PathBuf};

use crate::common::{predicate, Command};
use serde_json::Value;

use crate::common::{open_map, rlpath, root, TINY};

/// Trains her-sac on the open map into `out` and returns summary.json (with run_dir).
fn train(out: &Path, seed: u64) -> Value {
    train_threads(out, seed, 1)
}

/// [`train`] with `--threads`.
fn train_threads(out: &Path, seed: u64, threads: u32) -> Value {
    rlpath()
        .args([
            "train",
            "--algo",
            "her-sac",
            "--episodes",
            "8",
            "--json",
            "--seed",
        ])
        .arg(seed.to_string())
        .arg("--map")
        .arg(open_map())
        .arg("--out")
        .arg(out)
        .args(TINY)
        .args(["--threads", &threads.to_string()])
        .json()
}

#[test]
fn train_writes_a_complete_run_directory_and_eval_reads_it() {
    let out = tempfile::tempdir().expect("tempdir");
    let s = train(out.path(), 1);
    assert_eq!(s["algo"], "her-sac");
    assert_eq!(s["map"], "open10");
    assert_eq!(s["episodes"], 8);
    assert_eq!(s["complete"], true);
    let dir = PathBuf::from(s["run_dir"].as_str().expect("run_dir"));
    let name = dir
        .file_name()
        .expect("name")
        .to_string_lossy()
        .into_owned();
    assert!(name.starts_with("open10__her-sac__1__"), "{name}");
    for f in [
        "config.toml",
        "episodes.csv",
        "evals.csv",
        "summary.json",
        "checkpoint.safetensors",
        "checkpoint.json",
        "path.png",
        "metrics.jsonl",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let out = rlpath()
        .arg("eval")
        .arg(&dir)
        .arg("--json")
        .output()
        .expect("eval runs");
    let v: Value = serde_json::from_slice(&out.stdout).expect("eval JSON");
    let success = v["success"].as_bool().expect("success");
    assert_eq!(out.status.code(), Some(if success { 0 } else { 1 }));
    assert_eq!(
        v["success"], s["final_success"],
        "eval agrees with the end of training"
    );
    assert_eq!(v["path_length"], s["final_path_length"]);
    // The smoothed path of a success, as the summary has it, never longer; none otherwise.
    assert_eq!(v["shortcut_length"], s["final_shortcut_length"]);
    if success {
        let cut = v["shortcut_length"]
            .as_f64()
            .expect("a shortcut on success");
        assert!(cut <= v["path_length"].as_f64().expect("path") + 1e-12);
        assert!(v["shortcut_waypoints"]
            .as_array()
            .is_some_and(|w| w.len() >= 2));
    } else {
        assert!(v["shortcut_length"].is_null());
    }
    // On another map, with a plot of the path.
    let plot = dir.join("other.png");
    let out = rlpath()
        .arg("eval")
        .arg(&dir)
        .arg("--map")
        .arg(root().join("maps/map1.toml"))
        .arg("--plot")
        .arg(&plot)
        .arg("--json")
        .output()
        .expect("eval runs");
    let v: Value = serde_json::from_slice(&out.stdout).expect("eval JSON");
    assert_eq!(v["map"], "map1");
    assert!((v["optimal_length"].as_f64().expect("optimum") - 20.688).abs() < 1e-3);
    let png = std::fs::read(&plot).expect("plot written");
    assert_eq!(&png[1..4], b"PNG");
    // The saved configuration reruns the same run.
    let again = rlpath()
        .args(["train", "--algo", "her-sac", "--json", "--config"])
        .arg(dir.join("config.toml"))
        .arg("--map")
        .arg(open_map())
        .arg("--out")
        .arg(dir.parent().expect("parent"))
        .output()
        .expect("reruns");
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    let s2: Value = serde_json::from_slice(&again.stdout).expect("summary");
    let dir2 = PathBuf::from(s2["run_dir"].as_str().expect("run_dir"));
    assert_ne!(dir, dir2);
    let csv = |d: &Path| std::fs::read_to_string(d.join("episodes.csv")).expect("csv");
    assert_eq!(csv(&dir), csv(&dir2), "rerun from config.toml differs");
}

#[test]
fn same_seed_gives_identical_episodes_csv() {
    let a = tempfile::tempdir().expect("tempdir");
    let b = tempfile::tempdir().expect("tempdir");
    let read = |s: &Value| {
        let dir = PathBuf::from(s["run_dir"].as_str().expect("run_dir"));
        (
            std::fs::read_to_string(dir.join("episodes.csv")).expect("episodes"),
            std::fs::read_to_string(dir.join("evals.csv")).expect("evals"),
        )
    };
    let (ea, va) = read(&train(a.path(), 5));
    let (eb, vb) = read(&train(b.path(), 5));
    assert_eq!(ea, eb);
    assert_eq!(va, vb);
    assert_eq!(ea.lines().count(), 9);
    // Two threads per update: the same run, to the checkpoint's bytes.
    let c = tempfile::tempdir().expect("tempdir");
    let two = train_threads(c.path(), 5, 2);
    assert_eq!(read(&two), (ea, va));
    let weights = |s: &Value| {
        let dir = PathBuf::from(s["run_dir"].as_str().expect("run_dir"));
        std::fs::read(dir.join("checkpoint.safetensors")).expect("checkpoint")
    };
    assert_eq!(weights(&two), weights(&train(a.path(), 5)));
    rlpath()
        .args(["train", "--threads", "0", "--algo", "sac", "--map"])
        .arg(open_map())
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--threads"));
}

#[test]
fn configuration_mistakes_are_usage_errors() {
    let out = tempfile::tempdir().expect("tempdir");
    let base = |cmd: &mut Command| {
        cmd.arg("--map")
            .arg(open_map())
            .arg("--out")
            .arg(out.path());
    };
    let mut c = rlpath();
    c.args(["train", "--algo", "her-ppo"]);
    base(&mut c);
    c.assert()
        .code(2)
        .stderr(predicate::str::contains("unknown algorithm"));

    let mut c = rlpath();
    c.args(["train", "--algo", "sac", "--set", "train.batch_sise=3"]);
    base(&mut c);
    c.assert()
        .code(2)
        .stderr(predicate::str::contains("train.batch_sise"))
        .stderr(predicate::str::contains("unknown config key"));

    let mut c = rlpath();
    c.args(["train", "--algo", "sac", "--set", "sac.gamma=2.5"]);
    base(&mut c);
    c.assert().code(2).stderr(predicate::str::contains("gamma"));

    let bad = out.path().join("bad.toml");
    std::fs::write(&bad, "episodes = 10\n[train]\nbatch_size = \"big\"\n").expect("write");
    let mut c = rlpath();
    c.args(["train", "--algo", "sac", "--config"]).arg(&bad);
    base(&mut c);
    c.assert()
        .code(2)
        .stderr(predicate::str::contains("bad.toml"))
        .stderr(predicate::str::contains("line 3"));
    // Nothing was trained.
    assert_eq!(std::fs::read_dir(out.path()).expect("dir").count(), 1);
}

#[test]
fn an_unwritable_output_is_reported_before_training() {
    let out = tempfile::tempdir().expect("tempdir");
    let file = out.path().join("not-a-dir");
    std::fs::write(&file, "x").expect("write");
    rlpath()
        .args(["train", "--algo", "sac", "--episodes", "100000", "--map"])
        .arg(open_map())
        .arg("--out")
        .arg(&file)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("not-a-dir"));
}

#[test]
fn eval_of_a_damaged_run_directory_is_a_clear_error() {
    let out = tempfile::tempdir().expect("tempdir");
    let s = train(out.path(), 2);
    let dir = PathBuf::from(s["run_dir"].as_str().expect("run_dir"));
    let ck = dir.join("checkpoint.safetensors");
    let bytes = std::fs::read(&ck).expect("checkpoint");
    std::fs::write(&ck, &bytes[..bytes.len() / 2]).expect("truncate");
    rlpath()
        .arg("eval")
        .arg(&dir)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("checkpoint.safetensors"))
        .stderr(predicate::str::contains("panicked").not());
    rlpath()
        .args(["eval", "no/such/run"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("no/such/run"));
}

#[test]
fn eval_best_gives_the_best_evaluations_path() {
    let out = tempfile::tempdir().expect("tempdir");
    let s = rlpath()
        .args(["train", "--algo", "her-sac", "--episodes", "40", "--json"])
        .arg("--map")
        .arg(open_map())
        .arg("--out")
        .arg(out.path())
        .args(["--set", "train.eval_every=2", "--set", "train.n_train=30"])
        .args(["--set", "sac.hidden=[64, 64]"])
        .json();
    let dir = PathBuf::from(s["run_dir"].as_str().expect("run_dir"));
    let best = s["best_path_length"].as_f64().expect("a best policy");
    assert!(best <= s["final_path_length"].as_f64().expect("final") + 1e-12);
    let v = rlpath()
        .arg("eval")
        .arg(&dir)
        .args(["--best", "--json"])
        .json();
    assert_eq!(v["checkpoint"], "best");
    assert_eq!(v["episode"], s["best_episode"]);
    assert_eq!(v["success"], true);
    assert_eq!(v["path_length"].as_f64(), Some(best));
    // `navigate` runs the same policy on the run's map from its start: the same episode.
    let n = rlpath()
        .arg("navigate")
        .arg("--map")
        .arg(open_map())
        .arg("--policy")
        .arg(&dir)
        .args(["--best", "--json"])
        .json();
    assert_eq!(n["success"], true);
    assert_eq!(n["path_length"].as_f64(), Some(best));
    // Without the file, it says so.
    std::fs::remove_file(dir.join("best.safetensors")).expect("remove");
    rlpath()
        .arg("eval")
        .arg(&dir)
        .arg("--best")
        .assert()
        .code(1)
        .stderr(predicate::str::contains("best.safetensors: no best policy"));
}
