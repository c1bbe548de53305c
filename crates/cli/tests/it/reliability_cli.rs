//! Nothing lost, nothing crashes: `rlpath train --resume` after Ctrl-C and after SIGKILL at
//! random moments ends with the files of an uninterrupted run; every file of a killed run
//! is absent or complete; one writer per directory; unwritable outputs are reported before
//! training; divergence keeps the last good checkpoint; broken checkpoints are errors that
//! say what is wrong.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::common::{binary, open_map, rlpath, wait_for, TINY};

/// Waits for `child` (a minute at most) and returns its exit code and stderr.
fn finish(mut child: Child) -> (Option<i32>, String) {
    let t0 = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                let _ = std::io::Read::read_to_string(&mut e, &mut err);
            }
            return (status.code(), err);
        }
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("the process did not finish");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The only directory inside `out` (a train run's directory).
fn only_run(out: &Path) -> Option<PathBuf> {
    std::fs::read_dir(out)
        .ok()?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .find(|p| p.is_dir())
}

/// `train` of her-sac on the open map, `episodes` long, checkpoints every 5 episodes.
fn train_cmd(out: &Path, episodes: usize, extra: &[&str]) -> Command {
    let mut c = Command::new(binary());
    c.args(["train", "--algo", "her-sac", "--quiet"])
        .args(["--episodes", &episodes.to_string()])
        .arg("--map")
        .arg(open_map())
        .arg("--out")
        .arg(out)
        .args(TINY)
        .args(["--set", "train.checkpoint_every=5"])
        .args(extra)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

fn resume_cmd(dir: &Path) -> Command {
    let mut c = Command::new(binary());
    c.args(["train", "--quiet", "--resume"])
        .arg(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).expect("readable")).expect("JSON")
}

/// Same records and summary (all but the wall-time fields, `wall_seconds` and
/// `updates_per_second`, which measure the machine rather than the run).
fn assert_same_run(a: &Path, b: &Path) {
    for f in [
        "episodes.csv",
        "evals.csv",
        "checkpoint.json",
        "config.toml",
    ] {
        assert!(
            std::fs::read(a.join(f)).expect("a") == std::fs::read(b.join(f)).expect("b"),
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
    let strip = |mut v: Value| {
        let o = v.as_object_mut().expect("object");
        o.remove("wall_seconds");
        o.remove("updates_per_second");
        o.remove("seconds_to_solve");
        v
    };
    let (sa, sb) = (json(&a.join("summary.json")), json(&b.join("summary.json")));
    assert_eq!(sa["complete"], true);
    assert_eq!(strip(sa), strip(sb));
}

/// Every file of a run directory is absent or complete and parseable; the only others
/// allowed are the lock and the temporary files of atomic writes (never read, removed on
/// resume). Returns the episode of the state, if there is one.
fn check_files(dir: &Path) -> Option<usize> {
    let mut state = None;
    for entry in std::fs::read_dir(dir).expect("run dir") {
        let p = entry.expect("entry").path();
        let name = p
            .file_name()
            .and_then(|n| n.to_str())
            .expect("name")
            .to_string();
        let text = || std::fs::read_to_string(&p).expect("readable");
        match name.as_str() {
            "config.toml" => {
                rlpath_train::RunConfig::from_toml(&text(), Some(&p)).expect("config.toml");
            }
            "map.toml" => {
                rlpath_map::parse_map(&text(), Some(&p)).expect("map.toml");
            }
            "episodes.csv" | "evals.csv" => {
                let mut r = csv::Reader::from_path(&p).expect("csv");
                for row in r.records() {
                    let row = row.expect("a whole row");
                    assert!(row.len() >= 6, "{name}: short row");
                }
            }
            "metrics.jsonl" => {
                for line in text().lines() {
                    serde_json::from_str::<Value>(line).expect("a JSON line");
                }
            }
            "summary.json" => {
                serde_json::from_str::<rlpath_train::Summary>(&text()).expect("summary");
            }
            "checkpoint.json" => {
                serde_json::from_str::<rlpath_train::RunIdentity>(&text()).expect("sidecar");
            }
            "checkpoint.safetensors" => {
                rlpath_train::files::safetensors::load_tensors_verified(&p)
                    .expect("checkpoint with a valid checksum");
            }
            "state.bin" => {
                let st = rlpath_train::TrainState::load(&p).expect("training state");
                state = Some(st.episode());
            }
            "path.png" | "curves.png" => {
                let b = std::fs::read(&p).expect("png");
                assert!(b.starts_with(b"\x89PNG") && b.ends_with(&[0xae, 0x42, 0x60, 0x82]));
            }
            rlpath_train::LOCK_FILE => {}
            other if rlpath_core::is_atomic_temp(other) => {}
            other => panic!("unexpected file {other} in {}", dir.display()),
        }
    }
    state
}

/// A small deterministic generator of kill delays.
struct Lcg(u64);

impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

const KILL_EPISODES: usize = 200;

#[test]
fn sigkill_at_random_moments_leaves_complete_files_and_resume_finishes_the_run_exactly() {
    let root = tempfile::tempdir().expect("tempdir");
    // The run done in one go, timed to scale the kill moments.
    let whole_out = root.path().join("whole");
    let t0 = Instant::now();
    let (code, err) = finish(
        train_cmd(&whole_out, KILL_EPISODES, &[])
            .spawn()
            .expect("spawns"),
    );
    let whole_secs = t0.elapsed().as_secs_f64();
    assert_eq!(code, Some(0), "{err}");
    let whole = only_run(&whole_out).expect("run dir");

    let out = root.path().join("killed");
    let mut rng = Lcg(0x5eed_2026);
    let mut dir: Option<PathBuf> = None;
    let (mut kills, mut resumes, mut states) = (0, 0, Vec::new());
    const KILLS: usize = 6;
    for round in 0..KILLS {
        let child = match &dir {
            None => train_cmd(&out, KILL_EPISODES, &[]).spawn().expect("spawns"),
            Some(d) => {
                resumes += 1;
                resume_cmd(d).spawn().expect("spawns")
            }
        };
        let mut child = child;
        if dir.is_none() {
            wait_for("the run directory", || {
                only_run(&out).is_some_and(|d| d.join("map.toml").is_file())
            });
            dir = only_run(&out);
        }
        // Anywhere in the first 70% of a whole run's time.
        let delay = rng.unit() * 0.7 * whole_secs;
        std::thread::sleep(Duration::from_secs_f64(delay));
        let finished = child.try_wait().expect("wait").is_some();
        if !finished {
            child.kill().expect("SIGKILL");
            kills += 1;
        }
        let _ = child.wait();
        let d = dir.as_ref().expect("dir");
        states.push(check_files(d));
        if finished {
            eprintln!("round {round}: the run had finished before its kill");
            break;
        }
    }
    // The last resume, not killed, finishes the run.
    let d = dir.expect("dir");
    let (code, err) = finish(resume_cmd(&d).spawn().expect("spawns"));
    resumes += 1;
    assert_eq!(code, Some(0), "{err}");
    check_files(&d);
    assert_same_run(&whole, &d);
    eprintln!(
        "kill test: {kills} SIGKILLs, {resumes} resumes, states after each kill {states:?}; \
         resumed run identical to the uninterrupted one"
    );
    assert!(
        kills >= 3,
        "only {kills} kills landed before the run finished"
    );
}

#[test]
fn sigint_then_resume_ends_as_the_uninterrupted_run() {
    let root = tempfile::tempdir().expect("tempdir");
    let whole_out = root.path().join("whole");
    let (code, err) = finish(train_cmd(&whole_out, 120, &[]).spawn().expect("spawns"));
    assert_eq!(code, Some(0), "{err}");
    let whole = only_run(&whole_out).expect("run dir");

    let out = root.path().join("parts");
    let child = train_cmd(&out, 120, &[]).spawn().expect("spawns");
    wait_for("the first checkpoint", || {
        only_run(&out).is_some_and(|d| d.join("state.bin").is_file())
    });
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(status.success());
    let (code, _) = finish(child);
    let dir = only_run(&out).expect("run dir");
    if code == Some(130) {
        assert_eq!(json(&dir.join("summary.json"))["complete"], false);
    } else {
        // The run was quicker than the signal.
        assert_eq!(code, Some(0));
    }
    let (code, err) = finish(resume_cmd(&dir).spawn().expect("spawns"));
    assert_eq!(code, Some(0), "{err}");
    assert_same_run(&whole, &dir);
    // Resuming a complete run changes nothing.
    let before = std::fs::read(dir.join("summary.json")).expect("summary");
    let out = rlpath()
        .args(["train", "--resume"])
        .arg(&dir)
        .output()
        .expect("runs");
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("complete already"));
    assert_eq!(
        std::fs::read(dir.join("summary.json")).expect("summary"),
        before
    );
}

#[test]
fn a_second_process_on_the_same_directory_refuses_with_the_first_ones_pid() {
    let root = tempfile::tempdir().expect("tempdir");
    // train: a second --resume of a run still training.
    let out = root.path().join("train");
    let first = train_cmd(&out, 1_000_000, &[]).spawn().expect("spawns");
    wait_for("the run directory", || {
        only_run(&out).is_some_and(|d| d.join("map.toml").is_file())
    });
    let dir = only_run(&out).expect("run dir");
    let second = rlpath()
        .args(["train", "--resume"])
        .arg(&dir)
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(1), "{err}");
    assert!(
        err.contains("in use by another rlpath process")
            && err.contains(&format!("pid {}", first.id())),
        "{err}"
    );
    let mut first = first;
    first.kill().expect("kill");
    let _ = first.wait();
    // The lock died with its holder: now the resume may go (and is stopped at once).
    let (code, err) = finish(
        resume_cmd(&dir)
            .args(["--set", "x=1"])
            .spawn()
            .expect("spawns"),
    );
    assert_eq!(code, Some(2), "--resume takes no --set: {err}");

    // compare: a second comparison, and a report, on the same results directory.
    let res = root.path().join("res");
    let compare = |c: &mut Command| {
        c.args([
            "compare", "--algos", "her-sac", "--seeds", "1", "--jobs", "1",
        ])
        .args(["--episodes", "1000000"])
        .arg("--maps")
        .arg(open_map())
        .arg("--out")
        .arg(&res)
        .args(TINY);
    };
    let mut c = Command::new(binary());
    compare(&mut c);
    let first = c
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawns");
    let run = res.join("runs/open10__her-sac__0");
    wait_for("the comparison's run", || run.join("map.toml").is_file());
    let manifest = std::fs::read(res.join("compare.json")).expect("manifest");
    let mut c = Command::new(binary());
    compare(&mut c);
    let second = c.output().expect("runs");
    let err = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(1), "{err}");
    assert!(err.contains("in use by another rlpath process"), "{err}");
    assert!(err.contains(&format!("pid {}", first.id())), "{err}");
    assert_eq!(
        std::fs::read(res.join("compare.json")).expect("manifest"),
        manifest,
        "the second comparison wrote nothing"
    );
    let report = rlpath().arg("report").arg(&res).output().expect("runs");
    assert_eq!(report.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&report.stderr).contains("in use by another"));
    let resume = rlpath()
        .args(["train", "--resume"])
        .arg(&run)
        .output()
        .expect("runs");
    assert_eq!(resume.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&resume.stderr).contains("in use by another"));
    let status = Command::new("kill")
        .args(["-TERM", &first.id().to_string()])
        .status()
        .expect("kill");
    assert!(status.success());
    let (code, _) = finish(first);
    assert_eq!(code, Some(143));
}

#[test]
fn an_unwritable_output_is_reported_before_training() {
    let root = tempfile::tempdir().expect("tempdir");
    // Tests run as root, which writes through permissions: a path under a regular file
    // cannot be made by anyone.
    let file = root.path().join("a_file");
    std::fs::write(&file, "not a directory").expect("file");
    let bad = file.join("sub");
    let t0 = Instant::now();
    let (code, err) = finish(train_cmd(&bad, 1_000_000, &[]).spawn().expect("spawns"));
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("cannot create a run directory under") && err.contains("a_file/sub"),
        "{err}"
    );
    let out = rlpath()
        .args(["compare", "--algos", "her-sac", "--seeds", "1"])
        .args(["--episodes", "1000000", "--planners", "exact"])
        .arg("--maps")
        .arg(open_map())
        .arg("--out")
        .arg(&bad)
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("a_file/sub"), "{err}");
    // A million episodes would take hours: neither trained.
    assert!(t0.elapsed() < Duration::from_secs(30));
}

#[test]
fn divergence_stops_with_the_network_and_update_and_keeps_the_last_good_checkpoint() {
    let root = tempfile::tempdir().expect("tempdir");
    let out = root.path().join("out");
    let (code, err) = finish(
        train_cmd(
            &out,
            50,
            &[
                "--set",
                "train.checkpoint_every=2",
                "--set",
                "train.minimal_episodes=3",
                "--set",
                "sac.critic_lr=1e30",
                "--set",
                "sac.actor_lr=1e30",
            ],
        )
        .spawn()
        .expect("spawns"),
    );
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("training diverged; the last good checkpoint, after episode 2, is kept")
            && err.contains("non-finite")
            && err.contains("in network `")
            && err.contains("at update"),
        "{err}"
    );
    let dir = only_run(&out).expect("run dir");
    assert_eq!(json(&dir.join("checkpoint.json"))["episode"], 2);
    let eval = rlpath().arg("eval").arg(&dir).output().expect("eval runs");
    assert!(
        matches!(eval.status.code(), Some(0 | 1)),
        "the kept checkpoint loads: {}",
        String::from_utf8_lossy(&eval.stderr)
    );
    assert!(!String::from_utf8_lossy(&eval.stderr).contains("checkpoint"));
}

#[test]
fn truncated_bit_flipped_wrong_algorithm_and_wrong_shape_checkpoints_say_which() {
    let root = tempfile::tempdir().expect("tempdir");
    let out = root.path().join("out");
    let (code, err) = finish(train_cmd(&out, 6, &[]).spawn().expect("spawns"));
    assert_eq!(code, Some(0), "{err}");
    let good = only_run(&out).expect("run dir");
    let copy = |name: &str| {
        let d = root.path().join(name);
        std::fs::create_dir(&d).expect("dir");
        for e in std::fs::read_dir(&good).expect("ls") {
            let p = e.expect("entry").path();
            std::fs::copy(&p, d.join(p.file_name().expect("name"))).expect("copy");
        }
        d
    };
    let eval_err = |d: &Path| {
        let o = rlpath().arg("eval").arg(d).output().expect("eval runs");
        assert_eq!(o.status.code(), Some(1));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let ck = "checkpoint.safetensors";
    let bytes = std::fs::read(good.join(ck)).expect("checkpoint");

    let d = copy("truncated");
    std::fs::write(d.join(ck), &bytes[..bytes.len() - 100]).expect("write");
    let e = eval_err(&d);
    assert!(e.contains(ck) && e.contains("truncated"), "{e}");

    let d = copy("flipped");
    let mut b = bytes.clone();
    let at = b.len() - 50;
    b[at] ^= 0x04;
    std::fs::write(d.join(ck), &b).expect("write");
    let e = eval_err(&d);
    assert!(e.contains(ck) && e.contains("checksum mismatch"), "{e}");

    let edit = |d: &Path, from: &str, to: &str| {
        let p = d.join("config.toml");
        let text = std::fs::read_to_string(&p).expect("config");
        assert!(text.contains(from), "{text}");
        std::fs::write(&p, text.replace(from, to)).expect("write");
    };
    let d = copy("algo");
    edit(&d, "algo = \"her-sac\"", "algo = \"her-td3\"");
    let e = eval_err(&d);
    assert!(
        e.contains(
            "wrong algorithm: the checkpoint is of a `her-sac` run, this run is `her-td3` \
             (config.toml)"
        ),
        "{e}"
    );

    let d = copy("shape");
    edit(&d, "hidden = [16, 16]", "hidden = [8, 8]");
    let e = eval_err(&d);
    assert!(
        e.contains("wrong shape: network `actor` has layers [12, 16, 16, 4] in the checkpoint")
            && e.contains("builds [12, 8, 8, 4]"),
        "{e}"
    );
}
