//! Resuming, numerical guards and resource limits of the trainer and its run directory:
//! a run stopped (or killed after a checkpoint) and resumed ends with the same files as
//! one done in one go; a state that is not the run's is refused, saying why; divergence
//! stops training and keeps the last good checkpoint; the replay capacity holds.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rlpath_map::{Map, MapSpec};
use rlpath_planners::validate_reachable;
use rlpath_train::{
    Algo, Callback, EpisodeRecord, RunConfig, RunDir, SavedRun, Snapshot, TrainError, TrainState,
    Trainer, UpdateInfo, STATE_FILE,
};
use serde_json::Value;

pub(crate) fn open_map() -> Arc<Map> {
    Arc::new(
        Map::new(MapSpec {
            name: "open".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.0, 1.0],
            goal: [8.0, 8.0],
            goal_tolerance: 0.5,
            obstacles: vec![],
            movers: Vec::new(),
        })
        .expect("valid test map"),
    )
}

fn config(episodes: usize, extra: &[&str]) -> RunConfig {
    let mut sets: Vec<String> = [
        "train.minimal_episodes=2",
        "train.n_train=3",
        "train.batch_size=16",
        "train.eval_every=4",
        "train.checkpoint_every=5",
        "env.max_steps=20",
        "sac.hidden=[16, 16]",
        "td3.hidden=[16, 16]",
        "ddpg.hidden=[16, 16]",
    ]
    .map(String::from)
    .to_vec();
    sets.push(format!("episodes={episodes}"));
    sets.extend(extra.iter().map(|s| s.to_string()));
    RunConfig::resolve(Some(Algo::HerSac), None, &sets).expect("valid config")
}

/// Stops the run after episode `at`.
pub(crate) struct StopAt(pub usize);

impl Callback for StopAt {
    fn on_episode(&mut self, r: &EpisodeRecord, _: &UpdateInfo) -> ControlFlow<()> {
        if r.episode >= self.0 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

/// Copies `state.bin` aside when the checkpoint of episode `at` has been written (it runs
/// after the run directory among the callbacks).
struct KeepState {
    at: usize,
    dir: PathBuf,
}

impl Callback for KeepState {
    fn on_checkpoint(&mut self, ck: &Snapshot<'_>) {
        if ck.episode == self.at {
            std::fs::copy(self.dir.join(STATE_FILE), self.dir.join("kept.bin")).expect("copy");
        }
    }
}

fn trainer(algo: Algo, config: RunConfig, map: Arc<Map>) -> Trainer {
    let optimal = validate_reachable(&map).expect("reachable").length;
    Trainer::new(RunConfig { algo, ..config }, map, optimal).expect("trainer")
}

/// A whole run in `dir`.
fn run_in(dir: &Path, algo: Algo, config: &RunConfig, extra: &mut [&mut dyn Callback]) {
    let map = open_map();
    let config = RunConfig {
        algo,
        ..config.clone()
    };
    let mut rd = RunDir::open(dir.to_path_buf(), &config, &map).expect("run dir");
    let t = trainer(algo, config, map);
    let mut cbs: Vec<&mut dyn Callback> = vec![&mut rd];
    for c in extra.iter_mut() {
        cbs.push(&mut **c);
    }
    t.run(&mut cbs).expect("trains");
    assert!(rd.take_error().is_none());
}

/// `rlpath train --resume` in-process.
pub(crate) fn resume_in(dir: &Path) {
    let (mut rd, resume) = RunDir::resume(dir).expect("resumable");
    assert!(resume.finished.is_none());
    let t = trainer(resume.config.algo, resume.config, Arc::new(resume.map));
    let mut cbs: [&mut dyn Callback; 1] = [&mut rd];
    match resume.state {
        Some(st) => t.resume(st, &mut cbs),
        None => t.run(&mut cbs),
    }
    .expect("resumes");
    assert!(rd.take_error().is_none());
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).expect("readable")).expect("JSON")
}

/// The files of two run directories are the same: records and checkpoint byte for byte,
/// the summary on every field but the wall-time ones (`wall_seconds`,
/// `updates_per_second`, which measure this machine, not the run).
fn assert_same_run(a: &Path, b: &Path) {
    for f in [
        "episodes.csv",
        "evals.csv",
        "checkpoint.json",
        "checkpoint.safetensors",
        "config.toml",
    ] {
        assert!(
            std::fs::read(a.join(f)).expect("a") == std::fs::read(b.join(f)).expect("b"),
            "{f} differs"
        );
    }
    // The best policy, when the runs have one: in both or neither, byte for byte.
    for f in ["best.json", "best.safetensors"] {
        let (x, y) = (std::fs::read(a.join(f)).ok(), std::fs::read(b.join(f)).ok());
        assert!(x == y, "{f} differs, or is in one run only");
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
    // metrics.jsonl too, but for the measured `train/updates_per_second` and
    // `train/elapsed_seconds`.
    let lines = |p: &Path| -> Vec<Value> {
        std::fs::read_to_string(p.join("metrics.jsonl"))
            .expect("metrics")
            .lines()
            .map(|l| {
                let mut v: Value = serde_json::from_str(l).expect("line");
                let o = v.as_object_mut().expect("object");
                o.remove("train/updates_per_second");
                o.remove("train/elapsed_seconds");
                v
            })
            .collect()
    };
    assert_eq!(lines(a), lines(b));
}

#[test]
fn stopped_and_resumed_runs_end_as_uninterrupted_ones_for_every_learner() {
    let root = tempfile::tempdir().expect("tempdir");
    for (i, (algo, extra)) in [
        (Algo::HerSac, &[][..]),
        (
            Algo::HerSacV1,
            &["train.noise_beta=1.0", "train.goal_start_fraction=0.3"][..],
        ),
        (Algo::Td3, &["train.noise_beta=2.0"][..]),
        // Prioritised replay: the priorities and their tree are in the state.
        (
            Algo::HerSac,
            &["replay.priority={ alpha = 0.6, beta = 0.4 }"][..],
        ),
        (
            Algo::Td3,
            &["replay.priority={ alpha = 1.0, beta = 1.0, epsilon = 0.01 }"][..],
        ),
        // Shaping and a curriculum that moves: the potentials in the stored episodes,
        // the curriculum's radius and window in the state.
        (
            Algo::HerSac,
            &[
                "train.shaping={ potential = \"geodesic\" }",
                "train.curriculum={ fraction = 0.6, window = 2, success = 0.5, start_radius = 1.0 }",
            ][..],
        ),
        // The target entropy lowered from episode 5 on: told again after the resume.
        (
            Algo::HerSac,
            &["sac.entropy_anneal={ to = -4.0, after = 0.3 }"][..],
        ),
        (
            Algo::HerDdpg,
            &[
                "train.schedule=\"per_step\"",
                "train.utd_ratio=0.3",
                "train.random_start_fraction=0.5",
                "train.random_goal_fraction=0.3",
            ][..],
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let cfg = config(13, extra);
        let tag = format!("{i}-{algo}");
        let whole = root.path().join(format!("{tag}-whole"));
        run_in(&whole, algo, &cfg, &mut []);
        // Stopped after episode 8 (between checkpoints 5 and 10), then resumed.
        let parts = root.path().join(format!("{tag}-parts"));
        run_in(&parts, algo, &cfg, &mut [&mut StopAt(8)]);
        assert_eq!(json(&parts.join("summary.json"))["complete"], false);
        assert_eq!(json(&parts.join("checkpoint.json"))["episode"], 8);
        resume_in(&parts);
        assert_same_run(&whole, &parts);
    }
}

/// A run over generated maps (a pool of them and fresh ones, `max_steps = "auto"`, the ego
/// observation), stopped and resumed, ends as the uninterrupted one: the distribution's
/// draws, its cached pool and its evaluation episodes are rebuilt from the configuration.
#[test]
fn a_run_over_many_maps_resumes_as_if_never_stopped() {
    let root = tempfile::tempdir().expect("tempdir");
    for pool in [0, 3] {
        let cfg = config(
            11,
            &[
                "env.max_steps=\"auto\"",
                "observation={kind = \"ego\", rays = 8}",
                &format!(
                    "maps={{family = \"sparse\", width = 12.0, height = 10.0, \
                     eval_episodes = 2, pool = {pool}}}"
                ),
                // Shaping over many maps: each episode's own goal's field.
                if pool == 3 {
                    "train.shaping={ potential = \"geodesic\", weight = 0.5 }"
                } else {
                    "train.noise_beta=0.0"
                },
            ],
        );
        let t = Trainer::over_maps(cfg.clone()).expect("trainer over maps");
        let map = t.map().clone();
        let in_dir = |dir: &Path, extra: &mut [&mut dyn Callback]| {
            let mut rd = RunDir::open(dir.to_path_buf(), &cfg, &map).expect("run dir");
            let t = Trainer::over_maps(cfg.clone()).expect("trainer over maps");
            let mut cbs: Vec<&mut dyn Callback> = vec![&mut rd];
            for c in extra.iter_mut() {
                cbs.push(&mut **c);
            }
            t.run(&mut cbs).expect("trains");
            assert!(rd.take_error().is_none());
        };
        let whole = root.path().join(format!("whole-{pool}"));
        in_dir(&whole, &mut []);
        let parts = root.path().join(format!("parts-{pool}"));
        in_dir(&parts, &mut [&mut StopAt(7)]);
        let (mut rd, resume) = RunDir::resume(&parts).expect("resumable");
        let t = Trainer::over_maps(resume.config).expect("trainer over maps");
        let mut cbs: [&mut dyn Callback; 1] = [&mut rd];
        t.resume(resume.state.expect("a state"), &mut cbs)
            .expect("resumes");
        assert!(rd.take_error().is_none());
        assert_same_run(&whole, &parts);
        let summary = json(&whole.join("summary.json"));
        assert_eq!(summary["map"], "sparse");
        assert!(summary["final_success_rate"].is_number());
    }
}

#[test]
fn resuming_from_an_earlier_checkpoint_drops_the_later_records() {
    // As after a SIGKILL: records reach episode 12, the state is that of episode 10.
    let root = tempfile::tempdir().expect("tempdir");
    let cfg = config(14, &[]);
    let whole = root.path().join("whole");
    run_in(&whole, Algo::HerSac, &cfg, &mut []);
    let parts = root.path().join("parts");
    let mut keep = KeepState {
        at: 10,
        dir: parts.clone(),
    };
    run_in(
        &parts,
        Algo::HerSac,
        &cfg,
        &mut [&mut keep, &mut StopAt(12)],
    );
    std::fs::rename(parts.join("kept.bin"), parts.join(STATE_FILE)).expect("restore");
    let rows = std::fs::read_to_string(parts.join("episodes.csv")).expect("csv");
    assert_eq!(rows.lines().count(), 13, "12 episodes before the resume");
    let (rd, resume) = RunDir::resume(&parts).expect("resumable");
    assert_eq!(resume.state.as_ref().map(|s| s.episode()), Some(10));
    drop((rd, resume));
    resume_in(&parts);
    assert_same_run(&whole, &parts);
}

#[test]
fn a_run_that_never_reached_a_checkpoint_starts_over_and_a_complete_one_is_left_alone() {
    let root = tempfile::tempdir().expect("tempdir");
    let cfg = config(6, &["train.checkpoint_every=100"]);
    let whole = root.path().join("whole");
    run_in(&whole, Algo::HerSac, &cfg, &mut []);
    let parts = root.path().join("parts");
    run_in(&parts, Algo::HerSac, &cfg, &mut [&mut StopAt(3)]);
    // As if killed before its first checkpoint: no state, stale records.
    std::fs::remove_file(parts.join(STATE_FILE)).expect("rm");
    std::fs::remove_file(parts.join("summary.json")).expect("rm");
    resume_in(&parts);
    assert_same_run(&whole, &parts);
    let (_rd, resume) = RunDir::resume(&whole).expect("complete run");
    assert_eq!(resume.finished.map(|s| s.episodes), Some(6));
}

#[test]
fn a_state_that_is_not_the_runs_is_refused_saying_why() {
    let root = tempfile::tempdir().expect("tempdir");
    let cfg = config(6, &[]);
    let dir = root.path().join("run");
    run_in(&dir, Algo::HerSac, &cfg, &mut [&mut StopAt(5)]);
    let state = || TrainState::load(&dir.join(STATE_FILE)).expect("state");
    let map = open_map();
    let resume_err = |algo: Algo, cfg: RunConfig, st: TrainState<'static>| -> String {
        let t = trainer(algo, cfg, map.clone());
        match t.resume(st, &mut []) {
            Err(e @ TrainError::State { .. }) => e.to_string(),
            Err(e) => panic!("not a state error: {e}"),
            Ok(_) => panic!("resumed from a foreign state"),
        }
    };
    let e = resume_err(Algo::HerTd3, cfg.clone(), state());
    assert!(e.contains("`her-sac` run, this run is `her-td3`"), "{e}");
    let e = resume_err(Algo::HerSac, config(6, &["sac.actor_lr=0.002"]), state());
    assert!(e.contains("another configuration"), "{e}");
    let mut st = state();
    st.identity.episode = 4;
    let e = resume_err(Algo::HerSac, cfg.clone(), st);
    assert!(e.contains("inconsistent records"), "{e}");
    let mut st = state();
    st.agent.to_mut().retain(|t| t.name != "actor.0.weight");
    let e = resume_err(Algo::HerSac, cfg.clone(), st);
    assert!(e.contains("actor.0.weight"), "{e}");
    let mut st = state();
    st.utd_credit = f64::NAN;
    let e = resume_err(Algo::HerSac, cfg.clone(), st);
    assert!(e.contains("impossible counters"), "{e}");

    // On disk: config.toml edited since the state was saved.
    let text = std::fs::read_to_string(dir.join("config.toml")).expect("config");
    std::fs::write(
        dir.join("config.toml"),
        text.replace("episodes = 6", "episodes = 7"),
    )
    .expect("edit");
    let e = RunDir::resume(&dir).err().expect("refused").to_string();
    assert!(e.contains("config.toml was changed"), "{e}");
    // Not a run directory at all.
    let e = RunDir::resume(root.path())
        .err()
        .expect("refused")
        .to_string();
    assert!(e.contains("config.toml"), "{e}");
}

/// Found by `fuzz_state_structurally_valid_but_wrong_contents_then_resume`: a state whose
/// step count was u64::MAX overflowed at the next environment step.
#[test]
fn regression_state_with_env_steps_at_u64_max_is_refused() {
    let root = tempfile::tempdir().expect("tempdir");
    let cfg = config(6, &[]);
    let dir = root.path().join("run");
    run_in(&dir, Algo::HerSac, &cfg, &mut [&mut StopAt(5)]);
    let mut st = TrainState::load(&dir.join(STATE_FILE)).expect("state");
    st.env_steps = u64::MAX;
    let e = trainer(Algo::HerSac, cfg, open_map())
        .resume(st, &mut [])
        .err()
        .expect("refused")
        .to_string();
    assert!(e.contains("environment steps"), "{e}");
}

#[test]
fn truncated_bit_flipped_and_foreign_state_files_are_errors_that_say_which() {
    let root = tempfile::tempdir().expect("tempdir");
    let dir = root.path().join("run");
    run_in(&dir, Algo::HerSac, &config(5, &[]), &mut []);
    let p = dir.join(STATE_FILE);
    let bytes = std::fs::read(&p).expect("state");
    TrainState::from_bytes(&bytes).expect("intact");
    let err = |b: &[u8]| TrainState::from_bytes(b).expect_err("an error");
    for cut in [0, 10, 40, bytes.len() / 2, bytes.len() - 1] {
        let e = err(&bytes[..cut]);
        assert!(e.contains("truncated"), "cut at {cut}: {e}");
    }
    for at in [20, bytes.len() / 2, bytes.len() - 30] {
        let mut b = bytes.clone();
        b[at] ^= 0x10;
        let e = err(&b);
        assert!(e.contains("checksum mismatch"), "flip at {at}: {e}");
    }
    let e = err(b"not a state file at all, but long enough to be one");
    assert!(e.contains("not a training state"), "{e}");
    let e = TrainState::load(&dir.join("nope.bin")).expect_err("missing");
    assert!(e.to_string().contains("nope.bin"), "{e}");
}

#[test]
fn divergence_stops_training_naming_the_network_and_keeps_the_last_good_checkpoint() {
    let root = tempfile::tempdir().expect("tempdir");
    let dir = root.path().join("run");
    // Checkpoint after episode 2, before updates begin (episode 3); an absurd learning
    // rate then blows the critics up.
    let cfg = config(
        10,
        &[
            "train.checkpoint_every=2",
            "train.minimal_episodes=3",
            "sac.critic_lr=1e30",
            "sac.actor_lr=1e30",
        ],
    );
    let map = open_map();
    let mut rd = RunDir::open(dir.clone(), &cfg, &map).expect("run dir");
    let t = trainer(Algo::HerSac, cfg, map);
    let e = {
        let mut cbs: [&mut dyn Callback; 1] = [&mut rd];
        t.run(&mut cbs).err().expect("diverges")
    };
    let TrainError::Diverged { episode, error } = &e else {
        panic!("not a divergence: {e}");
    };
    let text = e.to_string();
    assert!(*episode >= 3, "{text}");
    assert!(
        text.contains("non-finite") && text.contains("network `") && text.contains("at update"),
        "{text}"
    );
    let rlpath_agents::AgentError::NonFinite { update, .. } = error;
    assert!(*update >= 1);
    // The checkpoint on disk is the last good one, finite, and loads.
    let good = rd.last_checkpoint().expect("a checkpoint");
    assert!(good < *episode);
    assert_eq!(json(&dir.join("checkpoint.json"))["episode"], good);
    let saved = SavedRun::load(&dir, None).expect("loads");
    assert!(saved.tensors.iter().all(|t| t.is_finite()));
    saved.agent().expect("agent");
    assert_eq!(
        TrainState::load(&dir.join(STATE_FILE))
            .expect("state")
            .episode(),
        good
    );
}

#[test]
fn replay_capacity_is_enforced_during_training() {
    let root = tempfile::tempdir().expect("tempdir");
    let dir = root.path().join("run");
    let cfg = config(12, &["replay.capacity={transitions=50}"]);
    run_in(&dir, Algo::HerSac, &cfg, &mut []);
    let st = TrainState::load(&dir.join(STATE_FILE)).expect("state");
    let steps: u64 = st.history.episodes.iter().map(|e| u64::from(e.steps)).sum();
    assert!(
        steps > 100,
        "more was collected ({steps}) than the buffer holds"
    );
    assert!(
        st.replay.num_transitions() <= 50,
        "{}",
        st.replay.num_transitions()
    );
    assert!(st.replay.num_transitions() > 0);
}
