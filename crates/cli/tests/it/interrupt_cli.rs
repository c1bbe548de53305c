//! Ctrl-C and SIGTERM: `rlpath train` and `rlpath compare` stop at an episode boundary,
//! leave readable, atomic files and an incomplete summary, exit with 130 / 143, and a
//! rerun of the comparison resumes.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::common::{binary, open_map, rlpath, wait_for, TINY};

fn send(child: &Child, signal: &str) {
    let status = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .expect("kill runs");
    assert!(status.success(), "kill -{signal}");
}

/// Waits for `child` to exit (a minute at most) and returns its exit code.
fn exit_code(child: &mut Child) -> Option<i32> {
    let t0 = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            return status.code();
        }
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("the process did not stop after the signal");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

fn json_file(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).expect("readable")).expect("JSON")
}

fn csv_rows(p: &Path) -> usize {
    let mut r = csv::Reader::from_path(p).expect("readable CSV");
    let mut n = 0;
    for row in r.records() {
        row.expect("a well-formed row");
        n += 1;
    }
    n
}

#[test]
fn train_stops_cleanly_on_sigint_with_exit_130_and_an_incomplete_summary() {
    let out = tempfile::tempdir().expect("tempdir");
    let mut child = Command::new(binary())
        .args([
            "train",
            "--algo",
            "her-sac",
            "--episodes",
            "100000",
            "--quiet",
        ])
        .arg("--map")
        .arg(open_map())
        .arg("--out")
        .arg(out.path())
        .args(TINY)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawns");
    // Training has begun once the first evaluation is on disk.
    let mut run = None;
    wait_for("the first evals.csv", || {
        run = std::fs::read_dir(out.path())
            .ok()
            .and_then(|mut d| d.next())
            .and_then(|e| e.ok())
            .map(|e| e.path());
        run.as_ref().is_some_and(|r| r.join("evals.csv").is_file())
    });
    send(&child, "INT");
    assert_eq!(exit_code(&mut child), Some(130));
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().expect("stderr"), &mut stderr)
        .expect("stderr");
    assert!(stderr.contains("interrupted by SIGINT"), "{stderr}");

    let run = run.expect("run directory");
    let s = json_file(&run.join("summary.json"));
    assert_eq!(s["complete"], false);
    let episodes = s["episodes"].as_u64().expect("episodes") as usize;
    assert!((1..100_000).contains(&episodes), "{episodes}");
    assert_eq!(csv_rows(&run.join("episodes.csv")), episodes);
    assert!(csv_rows(&run.join("evals.csv")) >= 1);
    let ck = json_file(&run.join("checkpoint.json"));
    assert_eq!(ck["episode"].as_u64(), Some(episodes as u64));
    for line in std::fs::read_to_string(run.join("metrics.jsonl"))
        .expect("metrics")
        .lines()
    {
        serde_json::from_str::<Value>(line).expect("a JSON line");
    }
    // The stopped run's checkpoint loads.
    let eval = rlpath().arg("eval").arg(&run).output().expect("eval runs");
    assert!(
        matches!(eval.status.code(), Some(0 | 1)),
        "eval reads the checkpoint"
    );
}

#[test]
fn compare_stops_on_sigterm_with_exit_143_keeps_finished_runs_and_resumes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("res");
    // Two runs of a second or two each, one at a time.
    let args = |c: &mut Command| {
        c.args([
            "compare", "--algos", "her-sac", "--seeds", "2", "--jobs", "1",
        ])
        .args(["--episodes", "1500", "--planners", "exact"])
        .arg("--maps")
        .arg(open_map())
        .arg("--out")
        .arg(&out)
        .args(TINY)
        .args(["--set", "train.eval_every=500"]);
    };
    let mut cmd = Command::new(binary());
    args(&mut cmd);
    let mut child = cmd
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawns");
    let first = out.join("runs/open10__her-sac__0");
    let second = out.join("runs/open10__her-sac__1");
    wait_for("the first run's summary", || {
        first.join("summary.json").is_file()
    });
    send(&child, "TERM");
    assert_eq!(exit_code(&mut child), Some(143));
    let done = json_file(&first.join("summary.json"));
    assert_eq!(done["complete"], true, "a finished run stays intact");
    let kept = std::fs::read(first.join("episodes.csv")).expect("episodes");
    if second.join("summary.json").is_file() {
        assert_eq!(json_file(&second.join("summary.json"))["complete"], false);
    }
    assert!(
        !out.join("table.md").exists(),
        "no report from an interrupted comparison"
    );

    // The same command again: the finished run is kept, the stopped one trained anew.
    let mut cmd = Command::new(binary());
    args(&mut cmd);
    let status = cmd
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("runs");
    assert!(status.success());
    assert_eq!(
        std::fs::read(first.join("episodes.csv")).expect("episodes"),
        kept
    );
    assert_eq!(json_file(&second.join("summary.json"))["complete"], true);
    let md = std::fs::read_to_string(out.join("table.md")).expect("table.md");
    assert!(md.contains("| her-sac | open10 | 2 | 1500 |"), "{md}");
}
