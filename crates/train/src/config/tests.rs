use std::path::Path;

use super::*;

fn configs() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs")
}

/// `--algo her-sac` with `file` and `sets`, resolved.
fn her_sac(file: Option<&Path>, sets: &[&str]) -> Result<RunConfig, ConfigError> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    RunConfig::resolve(Some(Algo::HerSac), file, &sets)
}

/// The algorithm a bundled per-algorithm file is for (`her-sac.toml`).
fn algo_of(path: &Path) -> Algo {
    let stem = path.file_stem().map(|n| n.to_string_lossy().into_owned());
    stem.as_deref().unwrap_or_default().parse().unwrap()
}

#[test]
fn bundled_default_config_is_the_code_default() {
    for algo in Algo::ALL {
        let c = RunConfig::resolve(Some(algo), Some(&configs().join("default.toml")), &[]).unwrap();
        assert_eq!(c, RunConfig::new(algo));
    }
}

#[test]
fn a_configuration_names_its_algorithm_or_is_refused() {
    let e = RunConfig::resolve(None, None, &[]).unwrap_err();
    assert!(e.to_string().contains("no algorithm: give --algo"), "{e}");
    let e = RunConfig::resolve(None, Some(&configs().join("default.toml")), &[]).unwrap_err();
    assert!(e.to_string().contains("no algorithm"), "{e}");
    // From --set, from the file, and --algo over both.
    let c = RunConfig::resolve(None, None, &["algo=td3".into()]).unwrap();
    assert_eq!(c.algo, Algo::Td3);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("c.toml");
    std::fs::write(&path, "algo = \"sac-v1\"\nepisodes = 3\n").unwrap();
    assert_eq!(
        RunConfig::resolve(None, Some(&path), &[]).unwrap().algo,
        Algo::SacV1
    );
    let c = RunConfig::resolve(Some(Algo::Ddpg), Some(&path), &["algo=td3".into()]).unwrap();
    assert_eq!((c.algo, c.episodes), (Algo::Ddpg, 3));
    // A run's config.toml must name it.
    let e = RunConfig::from_toml("episodes = 3\n", Some(Path::new("config.toml"))).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("algo"));
    assert!(e.to_string().starts_with("config.toml, key `algo`"), "{e}");
    let c = RunConfig::from_toml(&RunConfig::new(Algo::HerTd3).to_toml(), None).unwrap();
    assert_eq!(c, RunConfig::new(Algo::HerTd3));
}

#[test]
fn bundled_paper_configs_are_valid_and_follow_the_protocol() {
    let dir = configs().join("paper");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let c = RunConfig::resolve(Some(algo_of(&path)), Some(&path), &[]).unwrap();
        assert_eq!(c.episodes, 1000, "{}", path.display());
        assert_eq!(c.train.minimal_episodes, 200);
        assert_eq!(c.train.n_train, 20);
        assert_eq!(c.train.batch_size, 256);
        assert_eq!(c.sac.hidden, vec![128, 128]);
        let stem = path.file_stem().map(|n| n.to_string_lossy().into_owned());
        let tau = match stem.as_deref().map(|n| n.trim_start_matches("her-")) {
            Some(n) if n.starts_with("sac") => c.sac.tau,
            Some("td3") => c.td3.tau,
            _ => c.ddpg.tau,
        };
        assert_eq!(tau, 0.005, "{}", path.display());
        assert_eq!(c.ddpg.exploration_noise, 0.1);
        if stem.as_deref().is_some_and(|n| n.contains("sac")) {
            assert_eq!(c.sac.target_entropy, Some(-2.0), "-|A|: {}", path.display());
            // The paper's SAC acts greedily with its actor, not an average of it.
            assert_eq!(c.sac.policy_average, 1.0, "{}", path.display());
        }
        // The paper's task, not rlpath's defaults: its observation, its starts and
        // goals, its relabelling.
        assert_eq!(c.observation, ObservationConfig::Position);
        assert_eq!(c.train.random_start_fraction, 0.0);
        assert_eq!(c.train.random_goal_fraction, 0.0);
        assert_eq!(c.train.goal_start_fraction, 0.0);
        assert_eq!(c.train.noise_beta, 0.0, "white noise: {}", path.display());
        let her = path
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("her-"));
        assert_eq!(c.replay.k, if her { 4 } else { 0 }, "{}", path.display());
        assert_eq!(c.replay.n_step, 1);
        n += 1;
    }
    assert_eq!(n, 8);
}

/// configs/paper-plus/ is configs/paper/ with exactly two additions: the range readings
/// and the exploring starts. Everything else, every protocol hyperparameter among it,
/// must stay equal, file by file.
#[test]
fn bundled_paper_plus_configs_are_the_paper_configs_with_two_additions() {
    let root = configs();
    let mut n = 0;
    for entry in std::fs::read_dir(root.join("paper")).unwrap() {
        let paper_path = entry.unwrap().path();
        let plus_path = root
            .join("paper-plus")
            .join(paper_path.file_name().unwrap());
        let algo = algo_of(&paper_path);
        let paper = RunConfig::resolve(Some(algo), Some(&paper_path), &[]).unwrap();
        let plus = RunConfig::resolve(Some(algo), Some(&plus_path), &[]).unwrap();
        assert_eq!(
            plus.observation,
            ObservationConfig::RangeSensors {
                rays: 8,
                max_range: 3.0,
                frequencies: 0,
                actor_features: false,
            },
            "{}",
            plus_path.display()
        );
        assert_eq!(plus.train.random_start_fraction, 0.7);
        assert_eq!(plus.train.goal_start_fraction, 0.1);
        assert_eq!(plus.train.goal_start_radius, 3.0);
        let mut back = plus.clone();
        back.observation = paper.observation.clone();
        back.train.random_start_fraction = paper.train.random_start_fraction;
        back.train.goal_start_fraction = paper.train.goal_start_fraction;
        back.train.goal_start_radius = paper.train.goal_start_radius;
        assert_eq!(back, paper, "{}", plus_path.display());
        n += 1;
    }
    assert_eq!(n, 8);
    assert_eq!(
        std::fs::read_dir(root.join("paper-plus")).unwrap().count(),
        8
    );
}

/// A value that fails validation is named once, by its full key, with where it was
/// given: the file and line, or the `--set` that gave it.
#[test]
fn validation_errors_name_the_full_key_and_where_it_was_given() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(
        &path,
        "episodes = 10\n[observation]\nkind = \"range_sensors\"\nrays = 8\n\
         max_range = 3.0\nfrequencies = 40   # too many\n[replay]\n\
         capacity = { episodes = 10 }\n",
    )
    .unwrap();
    let e = RunConfig::resolve(Some(Algo::HerSac), Some(&path), &[]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("observation.frequencies"));
    assert_eq!(e.file.as_deref(), Some(path.as_path()));
    assert_eq!(e.line, Some(6));
    assert_eq!(e.set, None);
    let text = e.to_string();
    assert!(
        text.contains("line 6, key `observation.frequencies`: must be"),
        "{text}"
    );
    assert_eq!(text.matches("observation").count(), 1, "{text}");

    // The file's bad value overridden by a bad --set: the --set is named, not the file.
    let sets = [
        "observation.frequencies=2".to_string(),
        "sac.tau=2".to_string(),
    ];
    let e = RunConfig::resolve(Some(Algo::HerSac), Some(&path), &sets).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("sac.tau"));
    assert_eq!(e.set.as_deref(), Some("sac.tau=2"));
    assert_eq!(e.file, None);
    assert!(e
        .to_string()
        .starts_with("--set `sac.tau=2`, key `sac.tau`: must be"));

    // Keys of every section are named in full: an inline table's line is found.
    std::fs::write(&path, "[replay]\ncapacity = { episodes = 0 }\n").unwrap();
    let e = RunConfig::resolve(Some(Algo::HerSac), Some(&path), &[]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("replay.capacity.episodes"));
    assert_eq!(e.line, Some(2));
    let e =
        RunConfig::resolve(Some(Algo::HerSac), None, &["env.max_steps=0".to_string()]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("env.max_steps"));
    assert_eq!(e.set.as_deref(), Some("env.max_steps=0"));
}

#[test]
fn defaults_round_trip_through_toml() {
    let c = RunConfig::new(Algo::HerSac);
    let back = RunConfig::from_toml(&c.to_toml(), None).unwrap();
    assert_eq!(c, back);
    c.validate().unwrap();
}

#[test]
fn set_overrides_nested_keys_and_parses_values() {
    let c = RunConfig::new(Algo::HerSac)
        .with_set("train.batch_size=64")
        .unwrap()
        .with_set("replay.strategy=final")
        .unwrap()
        .with_set("sac.hidden=[64, 64]")
        .unwrap()
        .with_set("sac.target_entropy=-1.5")
        .unwrap();
    assert_eq!(c.train.batch_size, 64);
    assert_eq!(c.replay.strategy, rlpath_replay::GoalStrategy::Final);
    assert_eq!(c.sac.hidden, vec![64, 64]);
    assert_eq!(c.sac.target_entropy, Some(-1.5));
}

#[test]
fn grouped_keys_can_be_set_one_by_one() {
    let sets: Vec<String> = [
        "observation.kind=range_sensors",
        "observation.rays=8",
        "observation.max_range=5.0",
    ]
    .map(String::from)
    .to_vec();
    let c = RunConfig::new(Algo::HerSac).with_sets(&sets).unwrap();
    assert_eq!(
        c.observation,
        ObservationConfig::RangeSensors {
            rays: 8,
            max_range: 5.0,
            frequencies: 0,
            actor_features: false,
        }
    );
    let fourier = RunConfig {
        observation: ObservationConfig::Fourier {
            frequencies: 4,
            actor_features: false,
        },
        ..RunConfig::new(Algo::HerSac)
    };
    // From another kind, the readings' fields must come with the new kind.
    let e = fourier.clone().with_sets(&sets[..2]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("observation.kind"), "{e}");
    // Back to the bare position from the range-sensor default: its fields go too.
    let c = RunConfig::new(Algo::HerSac)
        .with_set("observation.kind=position")
        .unwrap();
    assert_eq!(c.observation, ObservationConfig::Position);
    // The same kind again keeps its fields.
    let c = RunConfig::new(Algo::HerSac)
        .with_sets(&[
            "observation.frequencies=2".into(),
            "observation.kind=range_sensors".into(),
        ])
        .unwrap();
    assert_eq!(
        c.observation,
        ObservationConfig::RangeSensors {
            rays: 8,
            max_range: 3.0,
            frequencies: 2,
            actor_features: false,
        }
    );
    let c = fourier
        .with_sets(&[
            "observation.frequencies=5".into(),
            "observation.kind=fourier".into(),
        ])
        .unwrap();
    assert_eq!(
        c.observation,
        ObservationConfig::Fourier {
            frequencies: 5,
            actor_features: false
        }
    );
}

#[test]
fn unknown_keys_and_bad_values_are_named() {
    let e = RunConfig::new(Algo::HerSac)
        .with_set("train.batch_sise=64")
        .unwrap_err();
    assert_eq!(e.key.as_deref(), Some("train.batch_sise"));
    assert!(e.message.contains("unknown config key"), "{e}");
    let e = RunConfig::new(Algo::HerSac)
        .with_set("train.batch_size=lots")
        .unwrap_err();
    assert!(e.message.contains("bad value `lots`"), "{e}");
    let e = RunConfig::new(Algo::HerSac)
        .with_set("nonsense")
        .unwrap_err();
    assert!(e.message.contains("key=value"));
}

#[test]
fn file_errors_have_file_and_line() {
    let e = RunConfig::from_toml(
        "episodes = 10\n[train]\nbatchsize = 3\n",
        Some(Path::new("c.toml")),
    )
    .unwrap_err();
    assert_eq!(e.line, Some(3));
    assert!(e.to_string().starts_with("c.toml, line 3"), "{e}");
}

#[test]
fn validation_names_the_key() {
    let c = RunConfig::new(Algo::HerSac)
        .with_set("train.batch_size=0")
        .unwrap();
    assert_eq!(
        c.validate().unwrap_err().key.as_deref(),
        Some("train.batch_size")
    );
    let c = RunConfig::new(Algo::HerSac)
        .with_set("sac.actor_lr=nan")
        .unwrap();
    let e = c.validate().unwrap_err();
    assert!(e.to_string().contains("actor_lr"), "{e}");
}

#[test]
fn shaping_and_curriculum_are_checked_and_named_in_full() {
    let set = |s: &[&str]| her_sac(None, s);
    let c = set(&[
        "train.shaping={ potential = \"geodesic\" }",
        "train.curriculum={ along = \"path\", jitter = 0.1 }",
    ])
    .unwrap();
    assert_eq!(c.train.shaping.as_ref().map(|s| s.weight), Some(1.0));
    let cur = c.train.curriculum.as_ref().unwrap();
    assert_eq!((cur.fraction, cur.jitter), (0.2, 0.1));
    // Written out and read back the same; no curriculum, nothing is written (older runs'
    // files and hashes unchanged).
    assert_eq!(RunConfig::from_toml(&c.to_toml(), None).unwrap(), c);
    let plain = RunConfig::new(Algo::HerSac).to_toml();
    assert!(!plain.contains("curriculum"), "{plain}");
    for (bad, key) in [
        (
            "train.shaping={ potential = \"geodesic\", weight = -1 }",
            "train.shaping.weight",
        ),
        // A value of the wrong kind is named by its table, the message says which.
        ("train.shaping={ potential = \"euclid\" }", "train.shaping"),
        (
            "train.curriculum={ growth = 0.5 }",
            "train.curriculum.growth",
        ),
        ("train.curriculum={ window = 0 }", "train.curriculum.window"),
        ("train.curriculum={ along = \"cone\" }", "train.curriculum"),
    ] {
        let e = set(&[bad]).unwrap_err();
        assert_eq!(e.key.as_deref(), Some(key), "{bad}: {e}");
        let word = bad
            .split('"')
            .nth(1)
            .unwrap_or(key.rsplit('.').next().unwrap());
        assert!(e.to_string().contains(word), "{bad}: {e}");
    }
    let e = set(&["train.curriculum={}", "maps={ family = \"sparse\" }"]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("train.curriculum"), "{e}");
    assert!(e.to_string().contains("one map"), "{e}");
}

#[test]
fn path_starts_are_checked_and_kept_out_of_the_hash_when_off() {
    let set = |s: &[&str]| her_sac(None, s);
    let c = set(&["train.path_start_fraction=0.2"]).unwrap();
    let cur = c.train.start_curriculum().unwrap();
    assert_eq!((cur.fraction, cur.along), (0.2, rlpath_worlds::Along::Path));
    assert!(cur.start_radius >= 1e9);
    assert_eq!(RunConfig::from_toml(&c.to_toml(), None).unwrap(), c);
    assert_ne!(c.hash(), set(&[]).unwrap().hash());
    // Off (the default here), the written key leaves the hash as it was before the key.
    let off = set(&[]).unwrap();
    assert_eq!(off.train.start_curriculum(), None);
    let text = off.to_toml();
    assert!(text.contains(crate::config::NO_PATH_STARTS), "{text}");
    for (sets, key, word) in [
        (
            &["train.path_start_fraction=1.5"][..],
            "train.path_start_fraction",
            "[0, 1]",
        ),
        (
            &["train.path_start_fraction=-0.1"][..],
            "train.path_start_fraction",
            "[0, 1]",
        ),
        (
            &["train.path_start_fraction=0.2", "train.curriculum={}"][..],
            "train.path_start_fraction",
            "curriculum",
        ),
        (
            &[
                "train.path_start_fraction=0.2",
                "maps={ family = \"sparse\" }",
            ][..],
            "train.path_start_fraction",
            "one map",
        ),
    ] {
        let e = set(sets).unwrap_err();
        assert_eq!(e.key.as_deref(), Some(key), "{sets:?}: {e}");
        assert!(e.to_string().contains(word), "{sets:?}: {e}");
    }
}

#[test]
fn shaping_is_on_by_default_and_none_turns_it_off_in_files_and_sets() {
    let resolve = |file: Option<&Path>, sets: &[&str]| her_sac(file, sets).unwrap();
    let on = Some(rlpath_worlds::Shaping::default());
    assert_eq!(RunConfig::new(Algo::HerSac).train.shaping, on);
    assert_eq!(resolve(None, &[]).train.shaping, on);
    let off = resolve(None, &["train.shaping=none"]);
    assert_eq!(off.train.shaping, None);
    // Off is written out, so that the file given back as --config reruns it exactly ...
    let text = off.to_toml();
    assert!(text.contains("shaping = \"none\""), "{text}");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("config.toml");
    std::fs::write(&file, &text).unwrap();
    assert_eq!(resolve(Some(&file), &[]), off);
    assert_eq!(RunConfig::from_toml(&text, None).unwrap(), off);
    // ... a user's file that leaves it out gets the default, as for any key ...
    std::fs::write(&file, "[train]\nn_train = 10\n").unwrap();
    assert_eq!(resolve(Some(&file), &[]).train.shaping, on);
    // ... while a run's config.toml without it was written when absent meant none.
    let legacy = text.replace("shaping = \"none\"\n", "");
    assert_ne!(legacy, text);
    assert_eq!(RunConfig::from_toml(&legacy, None).unwrap(), off);
    // The hash leaves the word out, as runs written before shaping was the default did. A
    // pin of `rlpath train --config configs/paper/her-sac.toml --episodes 220 --seed 1`:
    // 91b9ba71f97261a7 from 08eff34 until `td3.gamma` and `ddpg.gamma` (sections this run
    // does not use, which the paper's SAC files leave to the defaults) became "auto"; its
    // episodes stayed the same byte for byte (BENCHMARKS.md, "Candidate I").
    let paper = resolve(
        Some(&configs().join("paper/her-sac.toml")),
        &["episodes=220", "seed=1"],
    );
    assert_eq!(paper.train.shaping, None);
    let text = paper.to_toml();
    assert!(text.contains("\nshaping = \"none\"\n"), "{text}");
    let bare = text
        .replacen("\nshaping = \"none\"\n", "\n", 1)
        .replacen(crate::config::NO_POLICY_AVERAGE, "\n", 1)
        .replacen(crate::config::NO_PATH_STARTS, "\n", 1);
    assert_eq!(paper.hash(), rlpath_core::fnv1a64_hex(bare.as_bytes()));
    // (`sac.policy_average = 1.0` and `train.path_start_fraction = 0.0`, written since,
    // are left out the same way.)
    assert_eq!(paper.hash(), "2ca1c5d40a9f80db");
    // Anything else is named.
    let e =
        RunConfig::resolve(Some(Algo::HerSac), None, &["train.shaping=off".into()]).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("train.shaping"), "{e}");
    assert!(e.to_string().contains("\"none\""), "{e}");
}

#[test]
fn a_discount_is_a_number_or_auto_in_files_and_sets() {
    use rlpath_agents::Discount;
    let sets = |sets: &[&str]| her_sac(None, sets);
    let auto = sets(&["sac.gamma=auto", "td3.gamma=\"auto\""]).unwrap();
    assert_eq!(
        (auto.sac.gamma, auto.td3.gamma),
        (Discount::Auto, Discount::Auto)
    );
    let text = auto.to_toml();
    assert!(text.contains("gamma = \"auto\""), "{text}");
    assert_eq!(RunConfig::from_toml(&text, None).unwrap(), auto);
    assert_eq!(
        sets(&["sac.gamma=0.99"]).unwrap().sac.gamma,
        Discount::Fixed(0.99)
    );
    for bad in ["sac.gamma=long", "sac.gamma=1.5", "ddpg.gamma=-0.1"] {
        let e = sets(&[bad]).unwrap_err();
        let key = bad.split('=').next().unwrap();
        assert_eq!(e.key.as_deref(), Some(key), "{bad}: {e}");
        assert!(e.to_string().contains("auto"), "{bad}: {e}");
    }
}

#[test]
fn the_symmetry_and_visits_are_checked_before_a_run_begins_and_absent_when_off() {
    let nav = configs().join("navigator.toml");
    let c = her_sac(Some(&nav), &[]).unwrap();
    assert_eq!(c.replay.symmetry, rlpath_replay::Symmetry::Dihedral);
    assert_eq!(c.observation.visits().map(|v| v.sectors), Some(8));
    assert_eq!(RunConfig::from_toml(&c.to_toml(), None).unwrap(), c);
    for (sets, word) in [
        (vec!["replay.symmetry=\"dihedral\""], "`ego` observation"),
        (
            vec!["observation.rays=30"],
            "multiple of 4 (observation.rays = 30)",
        ),
        (
            vec!["observation.visits={ sectors = 6 }"],
            "observation.visits.sectors = 6",
        ),
    ] {
        let file = if sets[0].starts_with("replay") {
            None
        } else {
            Some(nav.as_path())
        };
        let e = her_sac(file, &sets).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("replay.symmetry"), "{sets:?}: {e}");
        assert!(e.to_string().contains(word), "{sets:?}: {e}");
    }
    // Off, neither is written: the hashes of runs without them are as they were.
    let plain = RunConfig::new(Algo::HerSac).to_toml();
    assert!(
        !plain.contains("symmetry") && !plain.contains("visits"),
        "{plain}"
    );
}

#[test]
fn the_policy_average_is_checked_and_left_out_of_the_hash_when_off() {
    for bad in ["0.0", "-0.1", "1.5", "nan"] {
        let c = RunConfig::new(Algo::HerSac)
            .with_set(&format!("sac.policy_average={bad}"))
            .unwrap();
        let e = c.validate().unwrap_err();
        assert_eq!(e.key.as_deref(), Some("sac.policy_average"), "{bad}: {e}");
        assert!(e.to_string().contains("(0, 1]"), "{e}");
    }
    let on = RunConfig::new(Algo::HerSac)
        .with_set("sac.policy_average=0.01")
        .unwrap();
    on.validate().unwrap();
    assert!(on.to_toml().contains("policy_average = 0.01"));
    assert_eq!(RunConfig::from_toml(&on.to_toml(), None).unwrap(), on);
    // At 1 (no average) it is written, so that config.toml reads back as it was, but the
    // hash leaves it out: the hashes of runs from before the key stay theirs.
    let off = RunConfig::new(Algo::HerSac)
        .with_set("sac.policy_average=1.0")
        .unwrap();
    assert!(off.to_toml().contains(crate::config::NO_POLICY_AVERAGE));
    assert_eq!(RunConfig::from_toml(&off.to_toml(), None).unwrap(), off);
    let legacy = off
        .to_toml()
        .replacen(crate::config::NO_POLICY_AVERAGE, "\n", 1)
        .replacen(crate::config::NO_PATH_STARTS, "\n", 1);
    assert_eq!(off.hash(), rlpath_core::fnv1a64_hex(legacy.as_bytes()));
    assert_ne!(on.hash(), off.hash());
}
