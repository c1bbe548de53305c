//! Fuzz targets of the configuration parser (`--config` files, `--set` values): arbitrary
//! bytes, arbitrary `--set` strings, and structurally valid overrides of real keys with
//! values of every type and extreme; a configuration that validates is then trained for
//! two tiny episodes with every algorithm in turn. Never a panic; every error names the
//! file and line, or the key.
//!
//! `scripts/fuzz.sh` runs these for longer (see `tests/fuzz/harness.rs`).

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use proptest::prelude::*;
use rlpath_map::{Map, MapSpec};
use rlpath_train::{Algo, RunConfig, TrainError, Trainer};

use crate::harness::fuzz;

const FILE: &str = "fuzz_config.toml";

/// Every key of a configuration, and some that are not.
const KEYS: &[&str] = &[
    "algo",
    "episodes",
    "seed",
    "env.max_steps",
    "env.r_goal",
    "env.r_collision",
    "env.r_step",
    "env.max_action",
    "env.action_clip",
    "observation.kind",
    "observation.rays",
    "observation.max_range",
    "observation.frequencies",
    "train.schedule",
    "train.minimal_episodes",
    "train.n_train",
    "train.utd_ratio",
    "train.batch_size",
    "train.eval_every",
    "train.checkpoint_every",
    "train.warmup",
    "train.random_start_fraction",
    "train.random_goal_fraction",
    "train.noise_beta",
    "train.goal_start_fraction",
    "train.goal_start_radius",
    "replay.strategy",
    "replay.k",
    "replay.capacity",
    "replay.capacity.episodes",
    "replay.capacity.transitions",
    "replay.n_step",
    "sac.hidden",
    "sac.actor_lr",
    "sac.critic_lr",
    "sac.alpha_lr",
    "sac.gamma",
    "sac.tau",
    "sac.alpha",
    "sac.learn_alpha",
    "sac.target_entropy",
    "sac.log_std_min",
    "sac.log_std_max",
    "sac.policy_average",
    "td3.hidden",
    "td3.n_critics",
    "td3.policy_delay",
    "td3.target_noise",
    "td3.target_noise_clip",
    "td3.exploration_noise",
    "ddpg.gamma",
    "ddpg.tau",
    "ddpg.n_critics",
    "ddpg.policy_delay",
    "train",
    "train.batch_size.x",
    "nonsense",
    "sac.hidden.0",
    ".",
    "a..b",
];

/// A TOML value of any type, extremes included.
fn value() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        (-3i64..300).prop_map(|v| v.to_string()),
        Just("9223372036854775807".to_string()),
        Just("-9223372036854775808".to_string()),
        Just("18446744073709551616".to_string()),
        (-2.0f64..2.0).prop_map(|v| format!("{v:?}")),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("1e300".to_string()),
        Just("-0.0".to_string()),
        Just("true".to_string()),
        prop::sample::select(vec![
            "\"per_step\"",
            "\"per_episode\"",
            "\"uniform\"",
            "\"policy\"",
            "\"future\"",
            "\"final\"",
            "\"episode\"",
            "\"random\"",
            "\"disk\"",
            "\"box\"",
            "\"range_sensors\"",
            "\"fourier\"",
            "\"position\"",
            "\"her-sac\"",
            "\"td3\"",
            "\"\"",
        ])
        .prop_map(String::from),
        "[a-z_ ]{0,8}".prop_map(|s| s.to_string()),
    ];
    leaf.prop_recursive(2, 8, 4, |inner| {
        prop_oneof![
            proptest::collection::vec(inner.clone(), 0..4)
                .prop_map(|v| format!("[{}]", v.join(", "))),
            (
                prop::sample::select(vec!["episodes", "transitions", "x"]),
                inner
            )
                .prop_map(|(k, v)| format!("{{ {k} = {v} }}")),
        ]
    })
}

/// A value of the right type for `key` (its edges included), as a user would write it.
fn typed(key: &'static str) -> BoxedStrategy<String> {
    let int = |hi: i64| {
        prop_oneof![
            (0i64..=hi).prop_map(|v| v.to_string()),
            Just("0".to_string())
        ]
    };
    let float = || {
        prop_oneof![
            4 => (-1.0f64..1.5).prop_map(|v| format!("{v:?}")),
            1 => Just("0.0".to_string()),
            1 => Just("1.0".to_string()),
            1 => Just("1e30".to_string()),
        ]
    };
    let words = |w: &'static [&'static str]| {
        prop::sample::select(w.to_vec())
            .prop_map(|v| format!("\"{v}\""))
            .boxed()
    };
    match key {
        "algo" => words(&["her-sac", "td3", "sac-v1", "ddpg", "her-td3"]),
        "env.action_clip" => words(&["box", "disk"]),
        "observation.kind" => words(&["position", "range_sensors", "fourier"]),
        "train.schedule" => words(&["per_step", "per_episode"]),
        "train.warmup" => words(&["policy", "uniform"]),
        "replay.strategy" => words(&["future", "final", "episode", "random"]),
        "replay.capacity" => prop_oneof![
            int(300).prop_map(|v| format!("{{ episodes = {v} }}")),
            int(300).prop_map(|v| format!("{{ transitions = {v} }}")),
        ]
        .boxed(),
        "sac.hidden" | "td3.hidden" => proptest::collection::vec(1usize..9, 0..4)
            .prop_map(|v| format!("{v:?}"))
            .boxed(),
        "sac.learn_alpha" => {
            prop_oneof![Just("true".to_string()), Just("false".to_string())].boxed()
        }
        k if k.starts_with("env.r_")
            || k.ends_with("_lr")
            || k.ends_with("gamma")
            || k.ends_with("tau")
            || k.ends_with("fraction")
            || k.ends_with("noise")
            || k.ends_with("noise_clip")
            || k.ends_with("noise_beta")
            || k.ends_with("radius")
            || k.ends_with("alpha")
            || k.ends_with("entropy")
            || k.ends_with("log_std_min")
            || k.ends_with("log_std_max")
            || k.ends_with("average")
            || k.ends_with("max_range")
            || k.ends_with("max_action")
            || k.ends_with("utd_ratio") =>
        {
            float().boxed()
        }
        _ => int(40).boxed(),
    }
}

/// One `key=value` override: mostly a right-typed value (so that combinations validate
/// and train), sometimes anything.
fn set() -> impl Strategy<Value = String> {
    prop::sample::select(KEYS.to_vec()).prop_flat_map(|k| {
        prop_oneof![3 => typed(k), 1 => value().boxed()].prop_map(move |v| format!("{k}={v}"))
    })
}

fn open_map() -> Arc<Map> {
    Arc::new(
        Map::new(MapSpec {
            name: "open".into(),
            width: 6.0,
            height: 6.0,
            robot_radius: 0.25,
            start: [1.0, 1.0],
            goal: [4.5, 4.0],
            goal_tolerance: 0.5,
            obstacles: vec![rlpath_map::ObstacleSpec {
                min: [2.0, 2.0],
                max: [3.0, 3.0],
            }],
            movers: Vec::new(),
        })
        .expect("valid map"),
    )
}

/// Fuzzed configurations that validated and were trained.
static TRAINED: AtomicUsize = AtomicUsize::new(0);

/// Applies `sets` to the defaults; a configuration that validates trains for two tiny
/// episodes (sizes forced small, everything else as fuzzed) with `algo`.
fn check_sets(sets: &[String], algo: Algo) -> Result<(), TestCaseError> {
    let config = match RunConfig::new(Algo::HerSac).with_sets(sets) {
        Err(e) => {
            prop_assert!(e.key.is_some(), "an override error without its key: {e}");
            return Ok(());
        }
        Ok(c) => c,
    };
    if let Err(e) = config.validate() {
        prop_assert!(e.key.is_some(), "a validation error without its key: {e}");
        return Ok(());
    }
    let small = [
        "episodes=2",
        "env.max_steps=6",
        "train.batch_size=4",
        "train.n_train=2",
        "train.minimal_episodes=1",
        "sac.hidden=[4]",
        "td3.hidden=[4]",
        "ddpg.hidden=[4]",
    ]
    .map(String::from);
    let mut config = config.with_sets(&small).expect("small sizes are valid");
    config.train.utd_ratio = config.train.utd_ratio.min(2.0);
    let trainer = Trainer::new(RunConfig { algo, ..config }, open_map(), 5.0).expect("validated");
    TRAINED.fetch_add(1, Ordering::Relaxed);
    match trainer.run(&mut []) {
        Ok(o) => prop_assert_eq!(o.summary.episodes, 2),
        Err(TrainError::Diverged { .. } | TrainError::Env(_) | TrainError::Replay(_)) => {}
        Err(e) => prop_assert!(false, "unexpected error: {e}"),
    }
    Ok(())
}

#[test]
fn fuzz_config_arbitrary_bytes() {
    fuzz(
        "config_arbitrary_bytes",
        2000,
        || proptest::collection::vec(any::<u8>(), 0..400),
        |bytes| {
            let src = String::from_utf8_lossy(&bytes);
            match RunConfig::from_toml(&src, Some(Path::new(FILE))) {
                Err(e) => prop_assert!(e.to_string().starts_with(FILE), "{e}"),
                Ok(c) => {
                    let _ = c.validate();
                }
            }
            Ok(())
        },
    );
}

#[test]
fn fuzz_config_structurally_valid_but_wrong_files() {
    // A file of `[section]` tables with real and unknown keys, values of any type.
    let doc = || {
        proptest::collection::vec(set(), 0..6).prop_map(|sets| {
            let mut out = String::new();
            for s in sets {
                let (k, v) = s.split_once('=').expect("key=value");
                match k.rsplit_once('.') {
                    Some((section, key)) if !section.is_empty() && !key.is_empty() => {
                        out += &format!("[{section}]\n{key} = {v}\n");
                    }
                    _ => out += &format!("{k} = {v}\n"),
                }
            }
            out
        })
    };
    fuzz(
        "config_structurally_valid_but_wrong_files",
        1000,
        doc,
        |src| {
            match RunConfig::from_toml(&src, Some(Path::new(FILE))) {
                Err(e) => {
                    let text = e.to_string();
                    prop_assert!(text.starts_with(FILE), "{text}");
                }
                Ok(c) => {
                    if let Err(e) = c.validate() {
                        prop_assert!(e.key.is_some(), "{e}");
                    }
                }
            }
            Ok(())
        },
    );
}

#[test]
fn fuzz_config_arbitrary_set_strings() {
    fuzz(
        "config_arbitrary_set_strings",
        1000,
        || proptest::collection::vec(".{0,40}", 0..4),
        |sets| {
            if let Err(e) = RunConfig::new(Algo::HerSac).with_sets(&sets) {
                prop_assert!(e.key.is_some(), "{e}");
            }
            Ok(())
        },
    );
}

#[test]
fn fuzz_config_structurally_valid_but_wrong_sets_then_train() {
    fuzz(
        "config_sets_then_train",
        300,
        || {
            (
                proptest::collection::vec(set(), 1..5),
                prop::sample::select(Algo::ALL.to_vec()),
            )
        },
        |(sets, algo)| check_sets(&sets, algo),
    );
    eprintln!(
        "fuzz config_sets_then_train: {} configurations validated and trained",
        TRAINED.load(Ordering::Relaxed)
    );
}
