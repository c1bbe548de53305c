//! [`RunConfig`]: everything a run needs besides the map, as one TOML document.
//!
//! Sources, each overriding the one before: the defaults in code, a config file
//! (`--config`), then `--set section.key=value` pairs. The resolved configuration is saved
//! in full with every run (`config.toml`), enough to rerun it exactly.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use rlpath_agents::{SacConfig, Td3Config};
use rlpath_env::{EnvConfig, ObservationConfig};
use rlpath_replay::HerConfig;

use crate::algo::Algo;

/// When gradient updates happen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Schedule {
    /// After each episode, `n_train` updates once `minimal_episodes` episodes are stored
    /// (the paper's, from "Hands-on RL").
    PerEpisode,
    /// After each environment step, `utd_ratio` updates on average once
    /// `minimal_episodes` episodes are stored (Stable-Baselines3's `train_freq = 1`).
    PerStep,
}

/// How actions are chosen before updates begin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Warmup {
    /// The (untrained) policy explores, as in the paper.
    Policy,
    /// Uniformly random actions (Stable-Baselines3's `learning_starts`).
    Uniform,
}

/// The training loop's settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainConfig {
    /// When updates happen.
    pub schedule: Schedule,
    /// Updates begin once this many episodes are stored.
    pub minimal_episodes: usize,
    /// Updates after each episode (`per_episode`).
    pub n_train: usize,
    /// Updates per environment step (`per_step`); fractions accumulate.
    pub utd_ratio: f64,
    /// Minibatch size.
    pub batch_size: usize,
    /// A greedy evaluation every this many episodes.
    pub eval_every: usize,
    /// Save a checkpoint every this many episodes (and always at the end).
    pub checkpoint_every: usize,
    /// Actions before updates begin.
    pub warmup: Warmup,
    /// Fraction of training episodes that start from a uniformly random free position
    /// instead of the map's start ("exploring starts"; 0 is the paper's protocol).
    /// Evaluations always start from the map's start.
    pub random_start_fraction: f64,
    /// Fraction of training episodes whose goal is a uniformly random free position
    /// instead of the map's goal (0 is the paper's protocol). Evaluations always use the
    /// map's goal.
    pub random_goal_fraction: f64,
    /// Fraction of training episodes that start near the goal: a uniformly random free
    /// position within `goal_start_radius` of it and in its line of sight (0 is the
    /// paper's protocol). On any map the goal is then reached early, which a policy that
    /// has never reached it cannot learn from hindsight goals alone; the uniform starts
    /// (`random_start_fraction`) spread what is learned there back over the map. The two
    /// fractions together are at most 1; the rest start from the map's start.
    pub goal_start_fraction: f64,
    /// How far from the goal (world units) the `goal_start_fraction` episodes start.
    pub goal_start_radius: f64,
    /// Colour of the exploration noise: its power spectrum falls as `1/f^noise_beta`.
    /// 0 is white noise, independent at every step (the paper's and every SAC's); 1 is pink
    /// noise (Eberhard et al., ICLR 2023), 2 red: correlated from step to step, so
    /// exploring episodes travel further. SAC's policy samples and TD3/DDPG's Gaussian
    /// noise both take it; evaluations are greedy and unaffected.
    pub noise_beta: f64,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            schedule: Schedule::PerEpisode,
            // rlpath's defaults: updates from episode 20 (paper: 200), 50 per episode
            // (paper: 20), 70 % of the episodes from random starts and 10 % from near the
            // goal (paper: none). See configs/default.toml and configs/paper/.
            minimal_episodes: 20,
            n_train: 50,
            utd_ratio: 1.0,
            batch_size: 256,
            eval_every: 10,
            checkpoint_every: 100,
            warmup: Warmup::Policy,
            random_start_fraction: 0.7,
            random_goal_fraction: 0.0,
            goal_start_fraction: 0.1,
            goal_start_radius: 3.0,
            noise_beta: 0.0,
        }
    }
}

/// A whole run's configuration. Every section has defaults; a file need only name what
/// it changes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunConfig {
    /// The algorithm (`--algo` overrides it; a run's saved `config.toml` always has it).
    pub algo: Option<Algo>,
    /// Training episodes.
    pub episodes: usize,
    /// Master seed: every random stream of the run derives from it.
    pub seed: u64,
    /// Step, reward and time-limit settings.
    pub env: EnvConfig,
    /// What the agent observes.
    pub observation: ObservationConfig,
    /// The training loop.
    pub train: TrainConfig,
    /// Replay: capacity, and the hindsight strategy and `k` (HER algorithms only; the
    /// others replay real goals, `k = 0`).
    pub replay: HerConfig,
    /// SAC (`sac`, `sac-v1`, `her-sac`, `her-sac-v1`).
    pub sac: SacConfig,
    /// TD3 (`td3`, `her-td3`).
    pub td3: Td3Config,
    /// DDPG (`ddpg`, `her-ddpg`): TD3 with one critic, policy delay 1, no smoothing.
    pub ddpg: Td3Config,
}

impl Default for RunConfig {
    fn default() -> Self {
        Self {
            algo: None,
            // rlpath's defaults (configs/default.toml says why each differs from the
            // paper's protocol in configs/paper/): 500 episodes (paper: 1000), 8 range
            // readings beside the position (paper: (x, y, gx, gy) alone), HER with
            // k = 1 (paper: 4).
            episodes: 500,
            seed: 0,
            env: EnvConfig::default(),
            observation: ObservationConfig::RangeSensors {
                rays: 8,
                max_range: 3.0,
                frequencies: 0,
                actor_features: false,
            },
            train: TrainConfig::default(),
            replay: HerConfig {
                k: 1,
                ..HerConfig::default()
            },
            sac: SacConfig::default(),
            td3: Td3Config::default(),
            ddpg: Td3Config::ddpg(),
        }
    }
}

/// A configuration that cannot be used: a usage error (exit status 2 on the command line).
#[derive(Debug)]
pub struct ConfigError {
    /// The file, when the problem is in one.
    pub file: Option<PathBuf>,
    /// The line in the file, when known.
    pub line: Option<usize>,
    /// The key (`train.batch_size`), when known.
    pub key: Option<String>,
    /// The `--set key=value` override the problem came from, when it came from one.
    pub set: Option<String>,
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        if let Some(set) = &self.set {
            parts.push(format!("--set `{set}`"));
        }
        if let Some(p) = &self.file {
            parts.push(p.display().to_string());
        }
        if let Some(l) = self.line {
            parts.push(format!("line {l}"));
        }
        if let Some(k) = &self.key {
            parts.push(format!("key `{k}`"));
        }
        if parts.is_empty() {
            write!(f, "invalid configuration: {}", self.message)
        } else {
            write!(f, "{}: {}", parts.join(", "), self.message)
        }
    }
}

impl std::error::Error for ConfigError {}

/// Sets the dotted `key` in a TOML document, making sections as needed.
fn insert(doc: &mut toml::Value, key: &str, value: toml::Value) -> Result<(), ConfigError> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(invalid(key, "empty key part"));
    }
    let mut node = doc;
    for (i, part) in parts.iter().enumerate() {
        let Some(table) = node.as_table_mut() else {
            return Err(invalid(
                key,
                format!("`{}` is not a section", parts[..i].join(".")),
            ));
        };
        if i + 1 == parts.len() {
            // A new `kind` of a tagged section (`observation.kind`) starts the section
            // afresh: the old kind's fields (`frequencies`, `rays`) do not belong to it.
            if *part == "kind" && table.get("kind").is_some_and(|k| *k != value) {
                table.clear();
            }
            table.insert((*part).to_string(), value);
            return Ok(());
        }
        node = table
            .entry((*part).to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    }
    Ok(())
}

/// The line (from 1) of a TOML text where `key` (`train.batch_size`) is given: as
/// `batch_size = ...` under `[train]`, as a dotted `train.batch_size = ...`, or inside an
/// inline table (`capacity = { episodes = 0 }` for `replay.capacity.episodes`).
fn key_line(src: &str, key: &str) -> Option<usize> {
    let mut section = String::new();
    for (i, line) in src.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if let Some(header) = line.strip_prefix('[') {
            section = header.trim_end_matches(']').trim().to_string();
            continue;
        }
        let Some((lhs, _)) = line.split_once('=') else {
            continue;
        };
        let lhs: String = lhs
            .chars()
            .filter(|c| !c.is_whitespace() && *c != '"')
            .collect();
        let full = if section.is_empty() {
            lhs
        } else {
            format!("{section}.{lhs}")
        };
        if full == key || key.starts_with(&format!("{full}.")) {
            return Some(i + 1);
        }
    }
    None
}

/// An error of a section's own validation, by the full key of its `field` when it names one
/// (`observation.rays`, `sac.tau`), else by the section with the whole message.
fn section_error(
    section: &str,
    field: Option<(&str, String)>,
    whole: &dyn fmt::Display,
) -> ConfigError {
    match field {
        Some((field, reason)) => invalid(&qualify(section, field), reason),
        None => invalid(section, whole.to_string()),
    }
}

/// `section.field`, unless `field` already starts with the section.
fn qualify(section: &str, field: &str) -> String {
    match field.strip_prefix(section) {
        Some(rest) if rest.starts_with('.') => field.to_string(),
        _ => format!("{section}.{field}"),
    }
}

fn invalid(key: &str, message: impl Into<String>) -> ConfigError {
    ConfigError {
        file: None,
        line: None,
        key: Some(key.to_string()),
        set: None,
        message: message.into(),
    }
}

impl RunConfig {
    /// Parses a config file's text (`origin` names it in errors).
    pub fn from_toml(src: &str, origin: Option<&Path>) -> Result<Self, ConfigError> {
        toml::from_str(src).map_err(|e| ConfigError {
            file: origin.map(Path::to_path_buf),
            line: e.span().map(|s| {
                src.as_bytes()[..s.start.min(src.len())]
                    .iter()
                    .filter(|&&b| b == b'\n')
                    .count()
                    + 1
            }),
            key: None,
            set: None,
            message: e.message().trim().replace('\n', "; "),
        })
    }

    /// The configuration as TOML (what `config.toml` holds).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Defaults, overridden by `file`, overridden by `sets` (`key=value`, the value in TOML
    /// syntax, or a bare string), then validated.
    ///
    /// A value that fails validation is traced to where it was given: the last `--set` of
    /// its key (or of its section), else the file, with the key's line when it is there.
    pub fn resolve(file: Option<&Path>, sets: &[String]) -> Result<Self, ConfigError> {
        let (mut config, src) = match file {
            None => (RunConfig::default(), None),
            Some(path) => {
                let src = std::fs::read_to_string(path).map_err(|e| ConfigError {
                    file: Some(path.to_path_buf()),
                    line: None,
                    key: None,
                    set: None,
                    message: format!("cannot read the config file: {e}"),
                })?;
                (RunConfig::from_toml(&src, Some(path))?, Some(src))
            }
        };
        config = config.with_sets(sets)?;
        config.validate().map_err(|mut e| {
            let Some(key) = e.key.clone() else { return e };
            let related = |other: &str| {
                other == key
                    || key.starts_with(&format!("{other}."))
                    || other.starts_with(&format!("{key}."))
            };
            let from_set = sets
                .iter()
                .rev()
                .find(|set| set.split_once('=').is_some_and(|(k, _)| related(k.trim())));
            if let Some(set) = from_set {
                e.set = Some(set.clone());
            } else if let (Some(path), Some(src)) = (file, &src) {
                e.file = Some(path.to_path_buf());
                e.line = key_line(src, &key);
            }
            e
        })?;
        Ok(config)
    }

    /// Applies one `key=value` override.
    pub fn with_set(&self, set: &str) -> Result<Self, ConfigError> {
        self.with_sets(&[set.to_string()])
    }

    /// Applies `key=value` overrides in order. They are checked together, so that keys
    /// that only make sense as a group (`observation.kind=range_sensors` then
    /// `observation.rays=8`) can be given one by one; an error names the first override
    /// after which the configuration stayed invalid.
    pub fn with_sets(&self, sets: &[String]) -> Result<Self, ConfigError> {
        let mut doc = toml::Value::try_from(self).map_err(|e| invalid("", e.to_string()))?;
        let mut first_bad: Option<(String, String, toml::de::Error)> = None;
        for set in sets {
            let Some((key, raw)) = set.split_once('=') else {
                return Err(invalid(
                    set,
                    "expected `key=value`, e.g. `train.batch_size=128`",
                ));
            };
            let (key, raw) = (key.trim(), raw.trim());
            let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
                .ok()
                .and_then(|mut t| t.remove("v"))
                .unwrap_or_else(|| toml::Value::String(raw.to_string()));
            insert(&mut doc, key, value)?;
            match doc.clone().try_into::<RunConfig>() {
                Ok(_) => first_bad = None,
                Err(e) => {
                    if first_bad.is_none() {
                        first_bad = Some((key.to_string(), raw.to_string(), e));
                    }
                }
            }
        }
        match first_bad {
            None => doc
                .try_into()
                .map_err(|e: toml::de::Error| invalid("", e.message())),
            Some((key, raw, e)) => {
                let msg = e.message().trim().replace('\n', "; ");
                let msg = if msg.starts_with("unknown field") {
                    format!("unknown config key: {msg}")
                } else {
                    format!("bad value `{raw}`: {msg}")
                };
                Err(invalid(&key, msg))
            }
        }
    }

    /// Checks every field; the error names the first bad key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.episodes == 0 {
            return Err(invalid("episodes", "must be at least 1"));
        }
        let t = &self.train;
        if !(1..=65_536).contains(&t.batch_size) {
            return Err(invalid(
                "train.batch_size",
                format!("must be in 1..=65536, found {}", t.batch_size),
            ));
        }
        if t.eval_every == 0 {
            return Err(invalid("train.eval_every", "must be at least 1"));
        }
        if t.checkpoint_every == 0 {
            return Err(invalid("train.checkpoint_every", "must be at least 1"));
        }
        if t.n_train > 100_000 {
            return Err(invalid(
                "train.n_train",
                format!("must be at most 100000, found {}", t.n_train),
            ));
        }
        if !(t.utd_ratio.is_finite() && t.utd_ratio > 0.0 && t.utd_ratio <= 1000.0) {
            return Err(invalid(
                "train.utd_ratio",
                format!("must be in (0, 1000], found {}", t.utd_ratio),
            ));
        }
        if !(0.0..=1.0).contains(&t.random_start_fraction) {
            return Err(invalid(
                "train.random_start_fraction",
                format!("must be in [0, 1], found {}", t.random_start_fraction),
            ));
        }
        if !(0.0..=1.0).contains(&t.goal_start_fraction) {
            return Err(invalid(
                "train.goal_start_fraction",
                format!("must be in [0, 1], found {}", t.goal_start_fraction),
            ));
        }
        if t.goal_start_fraction + t.random_start_fraction > 1.0 + 1e-12 {
            return Err(invalid(
                "train.goal_start_fraction",
                format!(
                    "{} and train.random_start_fraction = {} add up to more than 1 (they are \
                     shares of the training episodes); lower one of them, e.g. \
                     `--set train.goal_start_fraction={}`",
                    t.goal_start_fraction,
                    t.random_start_fraction,
                    ((1.0 - t.random_start_fraction) * 1e6).round().max(0.0) / 1e6
                ),
            ));
        }
        if !(t.goal_start_radius.is_finite() && t.goal_start_radius > 0.0) {
            return Err(invalid(
                "train.goal_start_radius",
                format!(
                    "must be a positive number of world units, found {}",
                    t.goal_start_radius
                ),
            ));
        }
        if !(t.noise_beta.is_finite() && (0.0..=4.0).contains(&t.noise_beta)) {
            return Err(invalid(
                "train.noise_beta",
                format!(
                    "must be in [0, 4] (0 white, 1 pink, 2 red), found {}",
                    t.noise_beta
                ),
            ));
        }
        if !(0.0..=1.0).contains(&t.random_goal_fraction) {
            return Err(invalid(
                "train.random_goal_fraction",
                format!("must be in [0, 1], found {}", t.random_goal_fraction),
            ));
        }
        // Each section's own validation names its field; the error names the full key.
        let env_field = |e: &rlpath_env::Error| match e.kind() {
            rlpath_env::ErrorKind::InvalidConfig { field, reason } => {
                Some((*field, reason.clone()))
            }
            _ => None,
        };
        self.env
            .validate()
            .map_err(|e| section_error("env", env_field(&e), &e))?;
        self.observation
            .validate()
            .map_err(|e| section_error("observation", env_field(&e), &e))?;
        self.replay.validate().map_err(|e| {
            let field = match e.kind() {
                rlpath_replay::ErrorKind::InvalidConfig { field, reason } => {
                    Some((*field, reason.clone()))
                }
                _ => None,
            };
            section_error("replay", field, &e)
        })?;
        for (name, r) in [
            ("sac", self.sac.validate()),
            ("td3", self.td3.validate()),
            ("ddpg", self.ddpg.validate()),
        ] {
            r.map_err(|e| section_error(name, Some((e.field, e.reason.clone())), &e))?;
        }
        Ok(())
    }

    /// A short stable hash of the resolved configuration (FNV-1a over its TOML).
    pub fn hash(&self) -> String {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in self.to_toml().bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        format!("{h:016x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_default_config_is_the_code_default() {
        let src = include_str!("../../../configs/default.toml");
        let c = RunConfig::from_toml(src, Some(Path::new("configs/default.toml"))).unwrap();
        assert_eq!(c, RunConfig::default());
    }

    #[test]
    fn bundled_paper_configs_are_valid_and_follow_the_protocol() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let c = RunConfig::resolve(Some(&path), &[]).unwrap();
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
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs");
        let mut n = 0;
        for entry in std::fs::read_dir(root.join("paper")).unwrap() {
            let paper_path = entry.unwrap().path();
            let plus_path = root
                .join("paper-plus")
                .join(paper_path.file_name().unwrap());
            let paper = RunConfig::resolve(Some(&paper_path), &[]).unwrap();
            let plus = RunConfig::resolve(Some(&plus_path), &[]).unwrap();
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
        let e = RunConfig::resolve(Some(&path), &[]).unwrap_err();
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
        let e = RunConfig::resolve(Some(&path), &sets).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("sac.tau"));
        assert_eq!(e.set.as_deref(), Some("sac.tau=2"));
        assert_eq!(e.file, None);
        assert!(e
            .to_string()
            .starts_with("--set `sac.tau=2`, key `sac.tau`: must be"));

        // Keys of every section are named in full: an inline table's line is found.
        std::fs::write(&path, "[replay]\ncapacity = { episodes = 0 }\n").unwrap();
        let e = RunConfig::resolve(Some(&path), &[]).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("replay.capacity.episodes"));
        assert_eq!(e.line, Some(2));
        let e = RunConfig::resolve(None, &["env.max_steps=0".to_string()]).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("env.max_steps"));
        assert_eq!(e.set.as_deref(), Some("env.max_steps=0"));
    }

    #[test]
    fn defaults_round_trip_through_toml() {
        let c = RunConfig::default();
        let back = RunConfig::from_toml(&c.to_toml(), None).unwrap();
        assert_eq!(c, back);
        c.validate().unwrap();
    }

    #[test]
    fn set_overrides_nested_keys_and_parses_values() {
        let c = RunConfig::default()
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
        let c = RunConfig::default().with_sets(&sets).unwrap();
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
            ..RunConfig::default()
        };
        // From another kind, the readings' fields must come with the new kind.
        let e = fourier.clone().with_sets(&sets[..2]).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("observation.kind"), "{e}");
        // Back to the bare position from the range-sensor default: its fields go too.
        let c = RunConfig::default()
            .with_set("observation.kind=position")
            .unwrap();
        assert_eq!(c.observation, ObservationConfig::Position);
        // The same kind again keeps its fields.
        let c = RunConfig::default()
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
        let e = RunConfig::default()
            .with_set("train.batch_sise=64")
            .unwrap_err();
        assert_eq!(e.key.as_deref(), Some("train.batch_sise"));
        assert!(e.message.contains("unknown config key"), "{e}");
        let e = RunConfig::default()
            .with_set("train.batch_size=lots")
            .unwrap_err();
        assert!(e.message.contains("bad value `lots`"), "{e}");
        let e = RunConfig::default().with_set("nonsense").unwrap_err();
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
        let c = RunConfig::default().with_set("train.batch_size=0").unwrap();
        assert_eq!(
            c.validate().unwrap_err().key.as_deref(),
            Some("train.batch_size")
        );
        let c = RunConfig::default().with_set("sac.actor_lr=nan").unwrap();
        let e = c.validate().unwrap_err();
        assert!(e.to_string().contains("actor_lr"), "{e}");
    }
}
