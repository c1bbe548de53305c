//! Training end to end on tiny budgets: determinism, a smoke test per algorithm, and a
//! learning test (every HER algorithm reaches the goal on an obstacle-free map).

use std::sync::Arc;

use rlpath_map::{Map, MapSpec, ObstacleSpec};
use rlpath_planners::validate_reachable;
use rlpath_train::{Algo, Callback, EpisodeRecord, Recorder, RunConfig, RunDir, SavedRun, Trainer};

pub(crate) fn open_map(size: f64, goal: [f64; 2], obstacles: Vec<ObstacleSpec>) -> Arc<Map> {
    Arc::new(
        Map::new(MapSpec {
            name: "open".into(),
            width: size,
            height: size,
            robot_radius: 0.25,
            start: [1.0, 1.0],
            goal,
            goal_tolerance: 0.5,
            obstacles,
            movers: Vec::new(),
        })
        .expect("valid test map"),
    )
}

/// A 10 x 10 world with a wall from the bottom to 9 between the start (1, 1) and the goal
/// (9, 1): its door at the top is 0.5 free for the robot's centre.
fn door_map() -> Arc<Map> {
    open_map(
        10.0,
        [9.0, 1.0],
        vec![ObstacleSpec {
            min: [4.0, 0.0],
            max: [5.0, 9.0],
        }],
    )
}

/// A small, fast configuration: small networks, early and frequent updates.
pub(crate) fn tiny(episodes: usize, seed: u64) -> RunConfig {
    let sets = [
        format!("episodes={episodes}"),
        format!("seed={seed}"),
        "train.minimal_episodes=2".into(),
        "train.n_train=4".into(),
        "train.batch_size=32".into(),
        "train.eval_every=5".into(),
        "env.max_steps=30".into(),
        "sac.hidden=[32, 32]".into(),
        "td3.hidden=[32, 32]".into(),
        "ddpg.hidden=[32, 32]".into(),
    ];
    RunConfig::resolve(Some(Algo::HerSac), None, &sets).expect("valid config")
}

/// `config` with another algorithm.
fn with_algo(algo: Algo, config: RunConfig) -> RunConfig {
    RunConfig { algo, ..config }
}

pub(crate) fn train(algo: Algo, config: RunConfig, map: Arc<Map>) -> Recorder {
    let optimal = validate_reachable(&map).expect("reachable").length;
    let trainer = Trainer::new(with_algo(algo, config), map, optimal).expect("trainer");
    let mut rec = Recorder::default();
    {
        let mut cbs: [&mut dyn Callback; 1] = [&mut rec];
        trainer.run(&mut cbs).expect("training runs");
    }
    rec
}

/// The episodes of 100 training episodes of `map` with no update at all (updates would
/// begin at episode 1000), every one from the map's start unless `sets` say otherwise.
fn episodes_before_learning(map: &Arc<Map>, seed: u64, sets: &[&str]) -> Vec<EpisodeRecord> {
    let mut all = vec![
        "train.minimal_episodes=1000".to_string(),
        "train.random_start_fraction=0".to_string(),
        "train.goal_start_fraction=0".to_string(),
    ];
    all.extend(sets.iter().map(|s| s.to_string()));
    let config = tiny(100, seed).with_sets(&all).expect("sets");
    train(Algo::HerSac, config, map.clone()).episodes
}

fn reached(episodes: &[EpisodeRecord]) -> usize {
    episodes.iter().filter(|e| e.reached).count()
}

#[test]
fn same_seed_same_episodes_different_seed_different_episodes() {
    let map = open_map(10.0, [8.0, 8.0], vec![]);
    let a = train(Algo::HerSac, tiny(12, 7), map.clone());
    let b = train(Algo::HerSac, tiny(12, 7), map.clone());
    let c = train(Algo::HerSac, tiny(12, 8), map);
    assert_eq!(a.episodes, b.episodes);
    assert_eq!(a.evals, b.evals);
    assert_ne!(a.episodes, c.episodes);
}

#[test]
fn every_algorithm_runs_a_tiny_budget() {
    let map = open_map(
        10.0,
        [8.0, 8.0],
        vec![ObstacleSpec {
            min: [4.0, 3.0],
            max: [5.0, 7.0],
        }],
    );
    for algo in Algo::ALL {
        let rec = train(algo, tiny(6, 1), map.clone());
        assert_eq!(rec.episodes.len(), 6, "{algo}");
        let s = rec.summary.expect("summary");
        assert!(s.complete, "{algo}");
        assert_eq!(s.algo, algo.name());
        assert!(s.updates > 0, "{algo} made no updates");
        let region = s.optimal_to_goal_region.expect("the goal circle is free");
        assert!((region - (s.optimal_path_length - 0.5)).abs() < 1e-12);
        assert!(s.env_steps >= 6, "{algo}");
        assert_eq!(rec.evals.len(), 2, "{algo}");
    }
}

/// Four fixed seeds of `algo`; a deterministic-policy learner (TD3, DDPG) can still end a
/// short run pushing against the border, so three of four must succeed. One test per
/// algorithm, so that the test threads share the work.
fn learns_to_reach_the_goal_on_an_open_map(algo: Algo) {
    let map = open_map(10.0, [7.0, 6.0], vec![]);
    let mut successes = 0;
    let mut report = Vec::new();
    for seed in 0..4 {
        // The paper's observation and blocked-move cost: this tests the algorithms, not
        // the encoding. (With rlpath's -1 for a blocked move and these 30-step episodes,
        // TD3 and DDPG end more of these short runs pushing against the border: her-td3
        // 1 of 4 here against 4 of 4; on map1 and map2, seeds 0-1, with all of rlpath's
        // defaults they solve as many runs as with the defaults before or more, her-td3 2
        // of 4 against 1 and her-ddpg 2 of 4 against 2: BENCHMARKS.md "The defaults
        // become G".)
        let config = tiny(100, seed)
            .with_set("observation.kind=position")
            .and_then(|c| c.with_set("env.r_collision=-10"))
            .and_then(|c| c.with_set("train.n_train=20"))
            .and_then(|c| c.with_set("train.batch_size=64"))
            .and_then(|c| c.with_set("sac.hidden=[64, 64]"))
            .and_then(|c| c.with_set("td3.hidden=[64, 64]"))
            .and_then(|c| c.with_set("ddpg.hidden=[64, 64]"))
            .expect("sets");
        let s = train(algo, config, map.clone()).summary.expect("summary");
        if s.final_success {
            successes += 1;
            assert_eq!(
                s.diagnosis, None,
                "{algo} seed {seed}: a solved run has none"
            );
            assert!(
                s.final_path_length < 1.3 * s.optimal_path_length,
                "{algo} seed {seed}: path {} vs optimum {}",
                s.final_path_length,
                s.optimal_path_length
            );
        }
        report.push((seed, s.solved_at, s.final_success));
    }
    assert!(
        successes >= 3,
        "{algo} reached the goal on {successes}/4 seeds: {report:?}"
    );
}

#[test]
fn her_sac_learns_to_reach_the_goal_on_an_open_map() {
    learns_to_reach_the_goal_on_an_open_map(Algo::HerSac);
}

#[test]
fn her_sac_v1_learns_to_reach_the_goal_on_an_open_map() {
    learns_to_reach_the_goal_on_an_open_map(Algo::HerSacV1);
}

#[test]
fn her_td3_learns_to_reach_the_goal_on_an_open_map() {
    learns_to_reach_the_goal_on_an_open_map(Algo::HerTd3);
}

#[test]
fn her_ddpg_learns_to_reach_the_goal_on_an_open_map() {
    learns_to_reach_the_goal_on_an_open_map(Algo::HerDdpg);
}

#[test]
fn run_directory_round_trips_through_eval() {
    let map = open_map(10.0, [8.0, 8.0], vec![]);
    let dir = tempfile::tempdir().expect("tempdir");
    let config = with_algo(Algo::HerTd3, tiny(10, 3));
    let mut rundir = RunDir::create(dir.path(), &config, &map).expect("run dir");
    let optimal = validate_reachable(&map).expect("reachable").length;
    let trainer = Trainer::new(config, map, optimal).expect("trainer");
    let outcome = {
        let mut cbs: [&mut dyn Callback; 1] = [&mut rundir];
        trainer.run(&mut cbs).expect("runs")
    };
    assert!(rundir.take_error().is_none());
    let run = rundir.path();
    for f in [
        "config.toml",
        "map.toml",
        "episodes.csv",
        "evals.csv",
        "metrics.jsonl",
        "summary.json",
        "checkpoint.safetensors",
        "checkpoint.json",
    ] {
        assert!(run.join(f).is_file(), "{f} missing");
    }
    let csv = std::fs::read_to_string(run.join("episodes.csv")).expect("csv");
    assert!(csv.starts_with("episode,return,steps,reached,collisions,path_length\n"));
    assert_eq!(csv.lines().count(), 11);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).expect("json"))
            .expect("valid");
    for key in [
        "algo",
        "map",
        "seed",
        "episodes",
        "env_steps",
        "updates",
        "wall_seconds",
        "updates_per_second",
        "solved_at",
        "convergence_start",
        "eventual_convergence",
        "final_success",
        "final_path_length",
        "optimal_path_length",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    // The saved agent acts exactly like the trained one.
    let saved = SavedRun::load(run, None).expect("loads");
    assert_eq!(saved.algo, Algo::HerTd3);
    let mut agent = saved.agent().expect("agent");
    let mut env = rlpath_env::PathWorld::with_observation(
        Arc::new(saved.map.clone()),
        saved.config.env.clone(),
        saved.config.observation.clone(),
    )
    .expect("env");
    let mut rng = rlpath_train::Streams::new(0).act;
    let r = rlpath_train::greedy_rollout(agent.as_mut(), &mut env, &mut rng).expect("rollout");
    assert_eq!(r, outcome.final_rollout);
}

#[test]
fn per_step_schedule_makes_utd_ratio_updates_per_step_once_learning() {
    let map = open_map(10.0, [8.0, 8.0], vec![]);
    let config = tiny(8, 4)
        .with_set("train.schedule=\"per_step\"")
        .and_then(|c| c.with_set("train.utd_ratio=0.5"))
        .and_then(|c| c.with_set("train.minimal_episodes=3"))
        .expect("sets");
    let rec = train(Algo::HerSac, config, map);
    let s = rec.summary.expect("summary");
    // Episodes 4.. start with 3 stored: their steps earn half an update each.
    let learning_steps: u64 = rec
        .episodes
        .iter()
        .filter(|e| e.episode > 3)
        .map(|e| u64::from(e.steps))
        .sum();
    assert!(learning_steps > 0);
    assert_eq!(
        s.updates,
        learning_steps / 2,
        "fractions carry over between steps"
    );
}

#[test]
fn exploring_starts_change_training_but_not_the_evaluation_start() {
    let map = open_map(10.0, [8.0, 8.0], vec![]);
    let plain = tiny(6, 2)
        .with_sets(&[
            "train.random_start_fraction=0".into(),
            "train.goal_start_fraction=0".into(),
        ])
        .expect("sets");
    let plain = train(Algo::HerSac, plain, map.clone());
    let config = tiny(6, 2)
        .with_sets(&[
            "train.random_start_fraction=0.9".into(),
            "train.goal_start_fraction=0.1".into(),
        ])
        .expect("sets");
    let optimal = validate_reachable(&map).expect("reachable").length;
    let trainer = Trainer::new(config, map.clone(), optimal).expect("trainer");
    let mut rec = Recorder::default();
    let outcome = {
        let mut cbs: [&mut dyn Callback; 1] = [&mut rec];
        trainer.run(&mut cbs).expect("runs")
    };
    assert_ne!(
        plain.episodes, rec.episodes,
        "random starts changed nothing"
    );
    assert_eq!(outcome.final_rollout.waypoints[0], map.start());
}

#[test]
fn optimum_to_the_goal_region_is_given_only_when_the_goal_circle_is_free() {
    let near = open_map(
        10.0,
        [8.0, 8.0],
        vec![ObstacleSpec {
            min: [8.5, 7.0],
            max: [9.0, 9.0],
        }],
    );
    let s = train(Algo::HerSac, tiny(2, 0), near)
        .summary
        .expect("summary");
    assert_eq!(s.optimal_to_goal_region, None);
    let open = open_map(10.0, [8.0, 8.0], vec![]);
    let s = train(Algo::HerSac, tiny(2, 0), open)
        .summary
        .expect("summary");
    assert_eq!(s.optimal_to_goal_region, Some(s.optimal_path_length - 0.5));
}

#[test]
fn learning_options_run_reproducibly_and_keep_the_evaluation_task() {
    let map = open_map(10.0, [8.0, 8.0], vec![]);
    let config = tiny(6, 2)
        .with_sets(&[
            "observation.kind=fourier".into(),
            "observation.frequencies=2".into(),
            "replay.n_step=3".into(),
            "train.random_goal_fraction=1.0".into(),
        ])
        .expect("sets");
    let run = |config: RunConfig| {
        let optimal = validate_reachable(&map).expect("reachable").length;
        let trainer = Trainer::new(config, map.clone(), optimal).expect("trainer");
        let mut rec = Recorder::default();
        let outcome = {
            let mut cbs: [&mut dyn Callback; 1] = [&mut rec];
            trainer.run(&mut cbs).expect("runs")
        };
        (rec, outcome)
    };
    let (a, out) = run(config.clone());
    let (b, _) = run(config);
    assert_eq!(a.episodes, b.episodes, "same seed, same episodes");
    assert!(out.summary.updates > 0);
    // Evaluations go from the map's start to the map's goal whatever the training goals.
    assert_eq!(out.final_rollout.waypoints[0], map.start());
    let bad = tiny(2, 0).with_set("train.random_goal_fraction=1.5");
    let e = bad
        .and_then(|c| c.validate().map(|_| c))
        .expect_err("out of range");
    assert!(e.to_string().contains("train.random_goal_fraction"), "{e}");
}

#[test]
fn coloured_exploration_noise_travels_further_reproducibly() {
    // Before any update the SAC policy is the untrained one; what differs is only the
    // noise. Red noise (beta 2) keeps each draw standard normal but correlates the steps,
    // so the untrained robot drifts further and finds a far goal more often.
    let map = open_map(10.0, [8.0, 8.0], vec![]);
    let collect = |beta: f64, seed: u64| {
        let config = tiny(300, seed)
            .with_sets(&[
                "train.minimal_episodes=1000".into(),
                "env.max_steps=40".into(),
                "train.random_start_fraction=0".into(),
                "train.goal_start_fraction=0".into(),
                format!("train.noise_beta={beta}"),
            ])
            .expect("sets");
        train(Algo::HerSac, config, map.clone()).episodes
    };
    let reached = |beta: f64| {
        (0..4)
            .map(|seed| collect(beta, seed).iter().filter(|e| e.reached).count())
            .sum::<usize>()
    };
    assert_eq!(collect(2.0, 1), collect(2.0, 1), "same seed, same episodes");
    let (white, red) = (reached(0.0), reached(2.0));
    assert!(
        red >= 2 * white.max(1),
        "red noise reached the goal in {red} of 1200 episodes, white in {white}"
    );
    for bad in ["-0.5", "5", "nan"] {
        let e = tiny(2, 0)
            .with_set(&format!("train.noise_beta={bad}"))
            .and_then(|c| c.validate().map(|_| c))
            .expect_err("out of range");
        assert!(e.to_string().contains("train.noise_beta"), "{bad}: {e}");
    }
}

#[test]
fn goal_starts_reach_the_goal_before_any_learning_and_are_validated() {
    // With no update yet, the untrained policy from the map's start almost never reaches
    // a far goal; started near it, it often does.
    let map = open_map(10.0, [8.0, 8.0], vec![]);
    let from_start = reached(&episodes_before_learning(&map, 5, &[]));
    let near = reached(&episodes_before_learning(
        &map,
        5,
        &["train.goal_start_fraction=1", "train.goal_start_radius=1.5"],
    ));
    assert!(
        near >= 30 && near >= 5 * from_start.max(1),
        "near-goal starts reached the goal in {near} of 100 episodes, the map's start in {from_start}"
    );
    for (sets, field) in [
        (
            vec![
                "train.goal_start_fraction=0.5",
                "train.random_start_fraction=0.7",
            ],
            "train.goal_start_fraction",
        ),
        (
            vec!["train.goal_start_fraction=-0.1"],
            "train.goal_start_fraction",
        ),
        (vec!["train.goal_start_radius=0"], "train.goal_start_radius"),
        (
            vec!["train.goal_start_radius=inf"],
            "train.goal_start_radius",
        ),
    ] {
        let sets: Vec<String> = sets.into_iter().map(String::from).collect();
        let e = tiny(2, 0)
            .with_sets(&sets)
            .and_then(|c| c.validate().map(|_| c))
            .expect_err("invalid");
        assert!(e.to_string().contains(field), "{sets:?}: {e}");
    }
}

/// A wall between the map's start and its goal, open at the top.
fn wall_map() -> Arc<Map> {
    open_map(
        10.0,
        [8.0, 1.5],
        vec![ObstacleSpec {
            min: [4.0, 0.0],
            max: [5.0, 7.0],
        }],
    )
}

#[test]
fn curriculum_starts_reach_the_goal_round_a_wall_before_any_learning() {
    // A wall between the map's start and its goal: from the start, an untrained policy
    // does not get round it in 30 steps; curriculum episodes start on the last stretch of
    // the shortest path and often reach the goal. Shaping changes no episode (only the
    // replayed rewards).
    let map = wall_map();
    let from_start = reached(&episodes_before_learning(&map, 3, &[]));
    for along in ["path", "ball"] {
        let curriculum = format!(
            "train.curriculum={{ fraction = 1.0, start_radius = 1.5, window = 1000, along = \"{along}\" }}"
        );
        let eps = episodes_before_learning(&map, 3, &[&curriculum]);
        let near = reached(&eps);
        assert!(
            near >= 30 && near >= 5 * from_start.max(1),
            "{along}: curriculum starts reached the goal in {near} of 100 episodes, the map's start in {from_start}"
        );
        let shaped = episodes_before_learning(
            &map,
            3,
            &[&curriculum, "train.shaping={ potential = \"geodesic\" }"],
        );
        assert_eq!(shaped, eps, "{along}: shaping changed the episodes");
    }
}

#[test]
fn path_starts_are_a_curriculum_that_covers_the_whole_path_from_the_first_episode() {
    // The wall map above: starts drawn along all of the shortest path, the near end
    // included, reach the goal far more often than the map's start does; the episodes are
    // exactly those of a curriculum along the path whose radius already spans it.
    let map = wall_map();
    let from_start = reached(&episodes_before_learning(&map, 3, &[]));
    let eps = episodes_before_learning(&map, 3, &["train.path_start_fraction=1.0"]);
    let along = reached(&eps);
    assert!(
        along >= 10 && along >= 3 * from_start.max(1),
        "path starts reached the goal in {along} of 100 episodes, the map's start in {from_start}"
    );
    // Spread over the path: the episodes that start far out take longer than those near
    // the goal.
    let steps: Vec<u32> = eps.iter().filter(|e| e.reached).map(|e| e.steps).collect();
    let (lo, hi) = (steps.iter().min(), steps.iter().max());
    assert!(
        matches!((lo, hi), (Some(lo), Some(hi)) if hi >= &(lo + 5)),
        "{steps:?}"
    );
    let whole = episodes_before_learning(
        &map,
        3,
        &["train.curriculum={ fraction = 1.0, along = \"path\", start_radius = 1e9 }"],
    );
    assert_eq!(whole, eps);
}

/// rlpath's defaults learn a detour round two walls that alternate from the borders (the
/// straight line crosses both; the shortest path is twice as long), within 150 episodes
/// (they solve it at episode 140 and 110 on seeds 0 and 1; BENCHMARKS.md, "The defaults
/// become G").
#[test]
fn the_defaults_learn_a_detour_round_alternating_walls() {
    let map = Arc::new(
        Map::new(MapSpec {
            name: "small-detour".into(),
            width: 12.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.5, 1.5],
            goal: [10.5, 1.5],
            goal_tolerance: 0.5,
            obstacles: vec![
                ObstacleSpec {
                    min: [3.5, 0.0],
                    max: [4.0, 8.0],
                },
                ObstacleSpec {
                    min: [7.5, 2.0],
                    max: [8.0, 10.0],
                },
            ],
            movers: Vec::new(),
        })
        .expect("valid test map"),
    );
    let s = solved_by_the_defaults(map, 150, 1.25);
    // The smoothed path ends where the greedy one does, inside the goal's circle: no
    // shorter than the exact optimum to that region (the region is free here).
    let cut = s.final_shortcut_length.expect("a shortcut path on success");
    let region = s
        .optimal_to_goal_region
        .expect("the optimum to the goal region");
    assert!(region < s.optimal_path_length);
    assert!(
        cut <= s.final_path_length + 1e-9 && cut >= region - 1e-6,
        "{cut} against the path {} and the region's optimum {region}",
        s.final_path_length
    );
}

/// rlpath's defaults learn a wall with one door at its far end, 0.5 free for the robot's
/// centre (the shortest path 19.3 long against 8 for the straight line), within 120
/// episodes: seeds 0, 1 and 2 solve it at episode 80, 60 and 80 (BENCHMARKS.md, "The
/// defaults become G"; the defaults before the shaping and the cheap blocked move had not
/// on seed 0 by episode 200).
#[test]
fn the_defaults_learn_a_narrow_door_far_off_the_straight_line() {
    let map = door_map();
    solved_by_the_defaults(map, 120, 1.15);
}

/// Trains her-sac with rlpath's defaults for `episodes` on `map` and checks that the run
/// ends solved with a final path under `max_ratio` x the optimum. Two threads per update
/// (the same results bit for bit as one): these are the suite's longest tests.
fn solved_by_the_defaults(map: Arc<Map>, episodes: usize, max_ratio: f64) -> rlpath_train::Summary {
    let config = RunConfig::new(Algo::HerSac)
        .with_sets(&[format!("episodes={episodes}")])
        .expect("sets");
    let optimal = validate_reachable(&map).expect("reachable").length;
    let trainer = Trainer::new(config, map, optimal)
        .expect("trainer")
        .with_threads(2);
    let mut rec = Recorder::default();
    trainer
        .run(&mut [&mut rec as &mut dyn Callback])
        .expect("training runs");
    let s = rec.summary.expect("summary");
    assert!(s.final_success, "not solved in {episodes} episodes: {s:?}");
    assert!(
        s.final_path_length < max_ratio * s.optimal_path_length,
        "path {} against the optimum {}",
        s.final_path_length,
        s.optimal_path_length
    );
    s
}

/// A run that ends unsolved says why and what to try: here a wall with a door of 0.5 free
/// (for the robot's centre) at its top, a shortest path longer than half the step limit,
/// and a budget too small to find it.
#[test]
fn an_unsolved_run_says_why_and_what_to_try() {
    let map = door_map();
    // The paper's task: no shaping, a blocked move costs 10 (rlpath's defaults shape and
    // charge 1, so those two hints would not be given), each action component clipped; and
    // a discount that looks 10 steps ahead on a path of 20.
    let config = tiny(6, 0)
        .with_sets(&[
            "train.shaping=none".to_string(),
            "env.r_collision=-10".to_string(),
            "env.action_clip=box".to_string(),
            "sac.gamma=0.9".to_string(),
        ])
        .expect("sets");
    let s = train(Algo::HerSac, config, map.clone())
        .summary
        .expect("summary");
    assert!(!s.final_success);
    let s_copy = s.clone();
    let d = s.diagnosis.expect("a diagnosis of the failed run");
    assert_eq!(d.training_episodes, 6);
    assert_eq!(d.step_limit, 30);
    let optimal = validate_reachable(&map).expect("reachable").length;
    assert!((d.optimal_steps - optimal).abs() < 1e-9, "max_action 1");
    let p = d.narrowest_passage.expect("the path bends at the door");
    assert!((p.width - 0.5).abs() < 1e-9 && p.at[1] == 9.25, "{p:?}");
    let r = d.remaining.expect("the end is connected to the goal");
    // The end may lie farther from the goal than the start: progress is then 0.
    assert!(r > 0.0 && r.is_finite(), "{r} of {optimal}");
    let progress = d.progress.expect("a progress");
    assert!((progress - (1.0 - r / optimal).clamp(0.0, 1.0)).abs() < 1e-12);
    let hints = d.hints.join("\n");
    assert!(hints.contains("env.max_steps = \"auto\""), "{hints}");
    assert!(hints.contains("passage 0.50 wide"), "{hints}");
    assert!(hints.contains("train.shaping"), "{hints}");
    assert!(hints.contains("env.r_collision = -1 "), "{hints}");
    assert!(hints.contains("sac.gamma = \"auto\""), "{hints}");
    assert_eq!(
        hints.contains("train.curriculum"),
        d.training_reached == 0,
        "{hints}"
    );
    assert!(hints.ends_with("more episodes (episodes = 12)"), "{hints}");
    assert!(d.findings()[0].contains("from the goal along the shortest path"));
    // Summaries written before the field existed still read.
    let mut v = serde_json::to_value(&s_copy).expect("json");
    v.as_object_mut().expect("an object").remove("diagnosis");
    let back: rlpath_train::Summary = serde_json::from_value(v).expect("reads without it");
    assert_eq!(back.diagnosis, None);
}
