//! [`RunConfig`]: everything a run needs besides the map, as one TOML document.
//!
//! Sources, each overriding the one before: the defaults in code, a config file
//! (`--config`), then `--set section.key=value` pairs ([`RunConfig::resolve`]; the override
//! engine is [`overrides`]). The algorithm comes from `--algo`, else from `--set algo=...`,
//! else from the file; a resolved configuration always has one. It is validated once
//! ([`validate`]), every section by its own `validate` with one field error, and saved in
//! full with every run (`config.toml`), enough to rerun it exactly.
//!
//! - [`error`]: [`ConfigError`], naming the key and where it was given (file and line, or
//!   the `--set`).

pub mod error;
pub mod overrides;
mod resolve;
mod shaping_field;
pub mod validate;

use serde::{Deserialize, Serialize};

use rlpath_agents::{SacConfig, Td3Config};
use rlpath_core::fnv1a64_hex;
use rlpath_env::{EnvConfig, ObservationConfig, StartGoalDistribution};
use rlpath_replay::HerConfig;
use rlpath_worlds::{CurriculumConfig, MapsConfig, Shaping};

use crate::algo::Algo;

pub use error::ConfigError;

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
    /// Evaluations always start from the map's start. See [`StartGoalDistribution`].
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
    /// Fraction of training episodes that start on the exact shortest path from the map's
    /// start to its goal: at a point drawn uniformly by length along it, moved by up to
    /// 0.25 to a free position (0 is the paper's protocol). Drawn before the other starts,
    /// which share the rest in their own proportions. The policy then gathers experience
    /// along the whole shortest way, narrow passages included, which a uniform start
    /// rarely lands in. Runs on one map only; not with `curriculum` (both choose starts
    /// the same way: this is a curriculum along the path that starts out covering it all,
    /// [`CurriculumConfig::whole_path`]).
    pub path_start_fraction: f64,
    /// Colour of the exploration noise: its power spectrum falls as `1/f^noise_beta`.
    /// 0 is white noise, independent at every step (the paper's and every SAC's); 1 is pink
    /// noise (Eberhard et al., ICLR 2023), 2 red: correlated from step to step, so
    /// exploring episodes travel further. SAC's policy samples and TD3/DDPG's Gaussian
    /// noise both take it; evaluations are greedy and unaffected.
    pub noise_beta: f64,
    /// Potential-based reward shaping of the replayed rewards with the exact geodesic
    /// distance to the goal ([`Shaping`]; `None`, written `"none"`, as in the paper: no
    /// shaping). It keeps every goal's optimal policy; the episodes' returns in
    /// `episodes.csv` stay the task's. rlpath's default: geodesic, weight 1.
    #[serde(with = "shaping_field")]
    pub shaping: Option<Shaping>,
    /// A reverse curriculum of training starts by shortest-path distance to the goal
    /// ([`CurriculumConfig`]; absent, as in the paper: none). Runs on one map only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub curriculum: Option<CurriculumConfig>,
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
            path_start_fraction: 0.0,
            noise_beta: 0.0,
            shaping: Some(Shaping::default()),
            curriculum: None,
        }
    }
}

impl TrainConfig {
    /// The curriculum of training starts the run draws from: `curriculum`, or the one
    /// `path_start_fraction` stands for.
    pub fn start_curriculum(&self) -> Option<CurriculumConfig> {
        self.curriculum.clone().or_else(|| {
            (self.path_start_fraction > 0.0)
                .then(|| CurriculumConfig::whole_path(self.path_start_fraction))
        })
    }

    /// Where training episodes start and what goal they head for.
    pub fn starts(&self) -> StartGoalDistribution {
        StartGoalDistribution {
            random_start_fraction: self.random_start_fraction,
            goal_start_fraction: self.goal_start_fraction,
            goal_start_radius: self.goal_start_radius,
            random_goal_fraction: self.random_goal_fraction,
        }
    }
}

/// rlpath's defaults for what a configuration file leaves out (configs/default.toml lists
/// them, with why each differs from the paper's protocol in configs/paper/).
mod defaults {
    use super::*;

    /// What a file without `algo` is read with until `--algo` or `--set algo` names one.
    pub fn unnamed_algo() -> Algo {
        Algo::HerSac
    }

    /// 500 episodes (paper: 1000).
    pub fn episodes() -> usize {
        500
    }

    pub fn seed() -> u64 {
        0
    }

    /// 8 range readings of 3 units beside the position (paper: `(x, y, gx, gy)` alone).
    pub fn observation() -> ObservationConfig {
        ObservationConfig::RangeSensors {
            rays: 8,
            max_range: 3.0,
            frequencies: 0,
            actor_features: false,
        }
    }

    /// HER with k = 1 (paper: 4).
    pub fn replay() -> HerConfig {
        HerConfig {
            k: 1,
            ..HerConfig::default()
        }
    }

    /// DDPG is the TD3 preset of one critic, no delay, no smoothing.
    pub fn ddpg() -> Td3Config {
        Td3Config::ddpg()
    }
}

/// A whole run's configuration. Every section has defaults; a file need only name what it
/// changes (and, unless `--algo` gives it, the algorithm).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    /// The algorithm. A file may leave it out when `--algo` (or `--set algo=...`) gives
    /// it: [`RunConfig::resolve`] refuses a configuration that none of them names (the
    /// placeholder it is read with is never used).
    #[serde(default = "defaults::unnamed_algo")]
    pub algo: Algo,
    /// Training episodes.
    #[serde(default = "defaults::episodes")]
    pub episodes: usize,
    /// Master seed: every random stream of the run derives from it.
    #[serde(default = "defaults::seed")]
    pub seed: u64,
    /// Step, reward and time-limit settings.
    #[serde(default)]
    pub env: EnvConfig,
    /// What the agent observes.
    #[serde(default = "defaults::observation")]
    pub observation: ObservationConfig,
    /// The training loop.
    #[serde(default)]
    pub train: TrainConfig,
    /// Replay: capacity, and the hindsight strategy and `k` (HER algorithms only; the
    /// others replay real goals, `k = 0`).
    #[serde(default = "defaults::replay")]
    pub replay: HerConfig,
    /// SAC (`sac`, `sac-v1`, `her-sac`, `her-sac-v1`).
    #[serde(default)]
    pub sac: SacConfig,
    /// TD3 (`td3`, `her-td3`).
    #[serde(default)]
    pub td3: Td3Config,
    /// DDPG (`ddpg`, `her-ddpg`): TD3 with one critic, policy delay 1, no smoothing.
    #[serde(default = "defaults::ddpg")]
    pub ddpg: Td3Config,
    /// Training over many maps (generated families, or map files) instead of one: see
    /// [`MapsConfig`]. Absent: the run's one map.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub maps: Option<MapsConfig>,
}

/// The line `config.toml` holds for `sac.policy_average = 1` (no average), which
/// [`RunConfig::hash`] leaves out, as configurations from before the key had none.
pub(crate) const NO_POLICY_AVERAGE: &str = "\npolicy_average = 1.0\n";
/// `train.path_start_fraction` off, as every configuration before the key: left out of the
/// hash.
pub(crate) const NO_PATH_STARTS: &str = "\npath_start_fraction = 0.0\n";

impl RunConfig {
    /// rlpath's defaults for `algo`.
    pub fn new(algo: Algo) -> Self {
        Self {
            algo,
            episodes: defaults::episodes(),
            seed: defaults::seed(),
            env: EnvConfig::default(),
            observation: defaults::observation(),
            train: TrainConfig::default(),
            replay: defaults::replay(),
            sac: SacConfig::default(),
            td3: Td3Config::default(),
            ddpg: defaults::ddpg(),
            maps: None,
        }
    }

    /// The configuration as TOML (what `config.toml` holds).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// A short stable hash of the resolved configuration (FNV-1a over its TOML): what run
    /// files are checked against.
    ///
    /// The TOML hashed leaves out `shaping = "none"`, which runs written before shaping
    /// became the default did not write (the key was absent for off), so that their
    /// hashes stay what their run files hold.
    pub fn hash(&self) -> String {
        let text = self.to_toml();
        let off = format!("\nshaping = \"{}\"\n", shaping_field::OFF);
        // Keys whose "off" is what configurations from before them did: left out, so that
        // those hashes stay theirs.
        let text = text
            .replacen(&off, "\n", 1)
            .replacen(NO_POLICY_AVERAGE, "\n", 1)
            .replacen(NO_PATH_STARTS, "\n", 1);
        fnv1a64_hex(text.as_bytes())
    }

    /// The replay settings the run uses: the configured ones, with `k = 0` (real goals
    /// only) for an algorithm without hindsight relabelling.
    pub fn replay_for_algo(&self) -> HerConfig {
        HerConfig {
            k: if self.algo.her() { self.replay.k } else { 0 },
            ..self.replay.clone()
        }
    }
}

#[cfg(test)]
mod tests;
