//! The best evaluated policy: kept at the evaluation with the highest SPL (the shortest
//! successful greedy path on one map, the first of equals), saved as `best.safetensors`,
//! reported in the summary, and evaluated again (`rlpath eval --best`) with exactly that
//! evaluation's path.

use std::path::Path;
use std::sync::Arc;

use rlpath_map::{Map, MapSpec, ObstacleSpec};
use rlpath_planners::validate_reachable;
use rlpath_train::files::Which;
use rlpath_train::{saved_run_rollout, Algo, Callback, RunConfig, RunDir, SavedRun, Trainer};

use crate::resume::{resume_in, StopAt};

/// A 10 x 10 map with one small block near the straight line.
fn map() -> Arc<Map> {
    Arc::new(
        Map::new(MapSpec {
            name: "block".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.5, 1.5],
            goal: [8.5, 8.5],
            goal_tolerance: 0.5,
            obstacles: vec![ObstacleSpec {
                min: [5.5, 3.5],
                max: [6.5, 4.5],
            }],
            movers: Vec::new(),
        })
        .expect("valid test map"),
    )
}

/// rlpath's defaults, small: evaluations every 2 episodes.
fn config(episodes: usize) -> RunConfig {
    RunConfig::resolve(
        Some(Algo::HerSac),
        None,
        &[
            format!("episodes={episodes}"),
            "train.eval_every=2".into(),
            "train.checkpoint_every=10".into(),
            "train.n_train=30".into(),
            "sac.hidden=[64, 64]".into(),
        ],
    )
    .expect("valid config")
}

fn train_in(dir: &Path, config: &RunConfig) -> f64 {
    train_with(dir, config, None)
}

/// [`train_in`], stopped after episode `stop` when given.
fn train_with(dir: &Path, config: &RunConfig, stop: Option<usize>) -> f64 {
    let map = map();
    let optimal = validate_reachable(&map).expect("reachable").length;
    let mut rd = RunDir::open(dir.to_path_buf(), config, &map).expect("run dir");
    let t = Trainer::new(config.clone(), map, optimal).expect("trainer");
    let mut stopper = StopAt(stop.unwrap_or(usize::MAX));
    let mut cbs: [&mut dyn Callback; 2] = [&mut rd, &mut stopper];
    t.run(&mut cbs).expect("trains");
    assert!(rd.take_error().is_none());
    optimal
}

#[test]
fn a_resumed_run_keeps_the_best_policy_of_its_state() {
    let root = tempfile::tempdir().expect("tempdir");
    let (whole, parts) = (root.path().join("whole"), root.path().join("parts"));
    train_in(&whole, &config(60));
    // Stopped after episode 45: its state (of episode 40) holds a best policy.
    train_with(&parts, &config(60), Some(45));
    let side = std::fs::read_to_string(parts.join("best.json")).expect("a best policy by 40");
    assert!(side.contains("\"episode\""), "{side}");
    resume_in(&parts);
    for f in ["best.json", "best.safetensors"] {
        let (a, b) = (std::fs::read(whole.join(f)), std::fs::read(parts.join(f)));
        assert!(a.expect("whole") == b.expect("parts"), "{f} differs");
    }
    let best = |d: &Path| {
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).expect("s"))
                .expect("JSON");
        (s["best_episode"].clone(), s["best_path_length"].clone())
    };
    assert_eq!(best(&whole), best(&parts));
    assert!(best(&whole).0.is_u64());
}

#[test]
fn the_best_evaluation_is_kept_saved_and_evaluated_again_bit_for_bit() {
    let root = tempfile::tempdir().expect("tempdir");
    let dir = root.path().join("run");
    let optimal = train_in(&dir, &config(60));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("summary"))
            .expect("JSON");
    // The evaluations as recorded: (episode, success, path, spl).
    let evals: Vec<(usize, bool, f64, f64)> = std::fs::read_to_string(dir.join("evals.csv"))
        .expect("evals")
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].parse().expect("episode"),
                f[1] == "true",
                f[3].parse().expect("path"),
                f[9].parse().expect("spl"),
            )
        })
        .collect();
    let successes: Vec<_> = evals.iter().filter(|e| e.1).collect();
    assert!(
        successes.len() >= 2,
        "the test needs successful evaluations: {evals:?}"
    );
    // The first of the highest SPL, which on one map is the shortest successful path.
    let best = successes
        .iter()
        .fold(None::<&&(usize, bool, f64, f64)>, |b, e| match b {
            Some(b) if b.3 >= e.3 => Some(b),
            _ => Some(e),
        })
        .expect("a best");
    let shortest = successes.iter().map(|e| e.2).fold(f64::INFINITY, f64::min);
    assert_eq!(best.2, shortest);
    assert_eq!(summary["best_episode"], best.0 as u64, "{summary}");
    assert_eq!(summary["best_path_length"].as_f64(), Some(best.2));
    assert_eq!(summary["best_spl"].as_f64(), Some(best.3));
    let ratio = summary["best_path_length_over_optimal"]
        .as_f64()
        .expect("ratio");
    assert!((ratio - best.2 / optimal).abs() < 1e-12);
    // Its checkpoint says when it was made, and evaluates to exactly that path.
    let side: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("best.json")).expect("best.json"))
            .expect("JSON");
    assert_eq!(side["episode"], best.0 as u64);
    let saved = SavedRun::load_which(&dir, None, Which::Best).expect("best policy loads");
    assert_eq!(saved.identity.episode, best.0);
    let r = saved_run_rollout(&saved, optimal).expect("rollout");
    assert!(r.success());
    assert_eq!(r.path_length.to_bits(), best.2.to_bits());
    // The last checkpoint gives the final evaluation's path, not the best one's.
    let last = SavedRun::load(&dir, None).expect("checkpoint loads");
    let f = saved_run_rollout(&last, optimal).expect("rollout");
    let final_eval = evals.last().expect("evaluations");
    // (On this seed the best came before the end, so the two files differ.)
    assert!(final_eval.2 > best.2, "best {best:?}, final {final_eval:?}");
    assert_eq!(f.path_length.to_bits(), final_eval.2.to_bits());
    // Without the file: an error that says why.
    std::fs::remove_file(dir.join("best.safetensors")).expect("remove");
    let e = SavedRun::load_which(&dir, None, Which::Best)
        .err()
        .expect("no best policy")
        .to_string();
    assert!(
        e.contains("best.safetensors") && e.contains("no best policy"),
        "{e}"
    );
}

#[test]
fn a_run_whose_evaluations_never_succeed_has_no_best_policy() {
    let root = tempfile::tempdir().expect("tempdir");
    let dir = root.path().join("run");
    // Two episodes: no update has been made by the evaluation, which fails.
    train_in(&dir, &config(2));
    let summary = std::fs::read_to_string(dir.join("summary.json")).expect("summary");
    assert!(!summary.contains("best_episode"), "{summary}");
    assert!(!dir.join("best.safetensors").exists());
}
