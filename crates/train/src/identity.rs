//! [`RunIdentity`]: whose a run file is. The same header heads both files a checkpoint
//! writes, `checkpoint.safetensors` (its `rlpath` metadata entry) and `state.bin`, and one
//! routine, [`RunIdentity::check`], checks it against what the reading run expects before
//! anything else of the file is used.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use rlpath_agents::tensors::network_shapes;
use rlpath_core::{first_non_finite, Tensor, TensorMap};

use crate::algo::Algo;
use crate::config::RunConfig;

/// The version of the identity (and of the checkpoint layout) this rlpath writes: 2 adds
/// the network shapes to format 1; 3 comes with `sac.policy_average`, which the runs of
/// formats 1 and 2 did not have ([`RunIdentity::settle`]).
pub const IDENTITY_FORMAT: u32 = 3;

/// The identity formats this rlpath reads (format 1, without network shapes, still loads).
pub const READABLE_FORMATS: [u32; 3] = [1, 2, 3];

/// Which run file an identity heads, for messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunFile {
    /// `checkpoint.safetensors`.
    Checkpoint,
    /// `state.bin`.
    State,
}

impl RunFile {
    fn what(self) -> &'static str {
        match self {
            RunFile::Checkpoint => "checkpoint",
            RunFile::State => "state",
        }
    }
}

/// Who wrote a run file, and when in the run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunIdentity {
    pub format_version: u32,
    /// The algorithm as the command line spells it.
    pub algo: String,
    /// [`RunConfig::hash`] of the configuration it was trained with.
    pub config_hash: String,
    /// Training episodes done when it was saved.
    pub episode: usize,
    /// Gradient updates done when it was saved.
    pub updates: u64,
    /// Input and action lengths of the agent.
    pub obs_dim: usize,
    pub act_dim: usize,
    /// Layer sizes of every network (`[in, hidden..., out]`), by name (format 2).
    #[serde(default)]
    pub networks: BTreeMap<String, Vec<usize>>,
}

/// What a run expects of the files it reads; `None` leaves a field unchecked.
#[derive(Clone, Debug)]
pub struct Expected<'a> {
    pub algo: Algo,
    /// The run's configuration hash (`rlpath eval` takes an edited `config.toml`, and
    /// leaves it out).
    pub config_hash: Option<&'a str>,
    pub obs_dim: usize,
    pub act_dim: usize,
    /// The layer sizes the run's configuration builds.
    pub networks: Option<&'a BTreeMap<String, Vec<usize>>>,
    /// The run's episodes: a file from after them cannot be this run's.
    pub episodes: Option<usize>,
}

impl<'a> Expected<'a> {
    /// Everything of a run of `config` whose agent takes `obs_dim` inputs and builds
    /// `networks`.
    pub fn run(
        config: &RunConfig,
        config_hash: &'a str,
        obs_dim: usize,
        act_dim: usize,
        networks: &'a BTreeMap<String, Vec<usize>>,
    ) -> Self {
        Self {
            algo: config.algo,
            config_hash: Some(config_hash),
            obs_dim,
            act_dim,
            networks: Some(networks),
            episodes: Some(config.episodes),
        }
    }
}

impl RunIdentity {
    /// The identity of a run of `config` whose agent takes `obs_dim` inputs and `act_dim`
    /// actions and holds `tensors`, after `episode` episodes and `updates` updates.
    pub fn of(
        config: &RunConfig,
        obs_dim: usize,
        act_dim: usize,
        tensors: &[Tensor],
        episode: usize,
        updates: u64,
    ) -> Self {
        Self {
            format_version: IDENTITY_FORMAT,
            algo: config.algo.name().to_string(),
            config_hash: config.hash(),
            episode,
            updates,
            obs_dim,
            act_dim,
            networks: network_shapes(tensors),
        }
    }

    /// Gives a run written before format 3 its own settings where a key added since reads
    /// otherwise: such a run had no averaged actor (`sac.policy_average`), and its
    /// `config.toml` has no key for it, which would read as today's default. With it set
    /// back to 1 the run loads, evaluates and resumes as it trained, under its own hash.
    pub fn settle(&self, config: &mut RunConfig) {
        if self.format_version < 3 {
            config.sac.policy_average = 1.0;
        }
    }

    /// This file was written by a run of `algo` under the configuration hash `hash`.
    pub fn is_of(&self, algo: Algo, hash: &str) -> bool {
        self.algo == algo.name() && self.config_hash == hash
    }

    /// Checks that the `file` this identity heads belongs to the run `expected` describes:
    /// a known format, the same algorithm, configuration, input and action sizes and
    /// network shapes, and no later than the run's last episode. The message says what
    /// differs.
    pub fn check(&self, file: RunFile, expected: &Expected<'_>) -> Result<(), String> {
        let what = file.what();
        if !READABLE_FORMATS.contains(&self.format_version) {
            return Err(format!(
                "{what} format {} is not supported (this rlpath reads formats {})",
                self.format_version,
                formats_text()
            ));
        }
        if self.algo != expected.algo.name() {
            return Err(format!(
                "wrong algorithm: the {what} is of a `{}` run, this run is `{}` \
                 (config.toml)",
                self.algo,
                expected.algo.name()
            ));
        }
        if let Some(hash) = expected.config_hash {
            if self.config_hash != hash {
                return Err(format!(
                    "the {what} was saved under another configuration (hash {}, this run's \
                     {hash}): config.toml was changed since",
                    self.config_hash
                ));
            }
        }
        if (self.obs_dim, self.act_dim) != (expected.obs_dim, expected.act_dim) {
            return Err(format!(
                "wrong shape: the {what}'s agent takes {} inputs and gives {} actions, this \
                 run's configuration and map make {} and {}",
                self.obs_dim, self.act_dim, expected.obs_dim, expected.act_dim
            ));
        }
        // Format 1 has no shapes: its tensors are checked as they load.
        if let (Some(want), false) = (expected.networks, self.networks.is_empty()) {
            for (name, want) in want {
                match self.networks.get(name) {
                    Some(have) if have == want => {}
                    have => {
                        return Err(format!(
                            "wrong shape: network `{name}` has layers {} in the {what}, the \
                             run's configuration builds {want:?}",
                            have.map_or_else(|| "none".to_string(), |h| format!("{h:?}"))
                        ))
                    }
                }
            }
        }
        if let Some(episodes) = expected.episodes {
            if self.episode > episodes {
                return Err(format!(
                    "the {what} is after episode {}, beyond the run's {episodes} episodes",
                    self.episode
                ));
            }
        }
        Ok(())
    }
}

/// "1, 2 and 3".
fn formats_text() -> String {
    let names: Vec<String> = READABLE_FORMATS.iter().map(u32::to_string).collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => names.concat(),
    }
}

/// Checks that every tensor of a `file` read back is finite.
pub fn check_finite(file: RunFile, tensors: &[Tensor]) -> Result<(), String> {
    match first_non_finite(tensors) {
        None => Ok(()),
        Some(name) => Err(format!(
            "the {}'s tensor `{name}` holds NaN or infinite values: not usable",
            file.what()
        )),
    }
}

/// Checks that a `file` read back holds a tensor for every tensor of the agent that takes
/// them (`built`) and none else: a tensor the agent does not have is not silently ignored.
/// (Shapes are the agent's to check as it loads them.)
pub fn check_tensor_names(file: RunFile, have: &TensorMap, built: &[Tensor]) -> Result<(), String> {
    let want: std::collections::BTreeSet<&str> = built.iter().map(|t| t.name.as_str()).collect();
    if let Some(extra) = have.iter().find(|t| !want.contains(t.name.as_str())) {
        return Err(format!(
            "the {} holds tensor `{}`, which this run's agent does not have",
            file.what(),
            extra.name
        ));
    }
    if let Some(missing) = built.iter().find(|t| !have.contains(&t.name)) {
        return Err(format!(
            "the {} lacks tensor `{}` of this run's agent",
            file.what(),
            missing.name
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn id() -> RunIdentity {
        RunIdentity {
            format_version: 3,
            algo: "her-sac".into(),
            config_hash: "00ff".into(),
            episode: 10,
            updates: 100,
            obs_dim: 12,
            act_dim: 2,
            networks: BTreeMap::from([("actor".to_string(), vec![12, 16, 4])]),
        }
    }

    #[test]
    fn a_run_from_before_format_3_keeps_its_greedy_actor() {
        let mut config = RunConfig::new(Algo::HerSac)
            .with_set("sac.policy_average=0.005")
            .expect("a key");
        id().settle(&mut config);
        assert_eq!(config.sac.policy_average, 0.005, "format 3 keeps it");
        for old in [1, 2] {
            let mut c = config.clone();
            RunIdentity {
                format_version: old,
                ..id()
            }
            .settle(&mut c);
            assert_eq!(c.sac.policy_average, 1.0, "format {old}");
            // Its hash is that of a configuration without the key.
            let legacy = c
                .to_toml()
                .replacen(crate::config::NO_POLICY_AVERAGE, "\n", 1)
                .replacen(crate::config::NO_PATH_STARTS, "\n", 1);
            assert_eq!(c.hash(), rlpath_core::fnv1a64_hex(legacy.as_bytes()));
        }
    }

    #[test]
    fn each_difference_is_named() {
        let nets = BTreeMap::from([("actor".to_string(), vec![12, 16, 4])]);
        let ok = Expected {
            algo: Algo::HerSac,
            config_hash: Some("00ff"),
            obs_dim: 12,
            act_dim: 2,
            networks: Some(&nets),
            episodes: Some(10),
        };
        id().check(RunFile::State, &ok).expect("its own run");
        let other_nets = BTreeMap::from([("actor".to_string(), vec![12, 8, 4])]);
        let cases: Vec<(RunIdentity, Expected<'_>, &str)> = vec![
            (
                RunIdentity {
                    format_version: 9,
                    ..id()
                },
                ok.clone(),
                "state format 9 is not supported (this rlpath reads formats 1, 2 and 3)",
            ),
            (
                id(),
                Expected {
                    algo: Algo::HerTd3,
                    ..ok.clone()
                },
                "the state is of a `her-sac` run, this run is `her-td3`",
            ),
            (
                id(),
                Expected {
                    config_hash: Some("0100"),
                    ..ok.clone()
                },
                "another configuration (hash 00ff, this run's 0100): config.toml was changed",
            ),
            (
                id(),
                Expected {
                    obs_dim: 4,
                    ..ok.clone()
                },
                "takes 12 inputs and gives 2 actions, this run's configuration and map make 4 and 2",
            ),
            (
                id(),
                Expected {
                    networks: Some(&other_nets),
                    ..ok.clone()
                },
                "network `actor` has layers [12, 16, 4] in the state, the run's configuration \
                 builds [12, 8, 4]",
            ),
            (
                id(),
                Expected {
                    episodes: Some(9),
                    ..ok.clone()
                },
                "after episode 10, beyond the run's 9 episodes",
            ),
        ];
        for (identity, expected, message) in cases {
            let e = identity.check(RunFile::State, &expected).unwrap_err();
            assert!(e.contains(message), "{e}");
        }
        // What is not expected is not checked; format 1 has no shapes to check.
        let lax = Expected {
            config_hash: None,
            networks: None,
            episodes: None,
            ..ok.clone()
        };
        RunIdentity {
            config_hash: "other".into(),
            episode: 99,
            ..id()
        }
        .check(RunFile::Checkpoint, &lax)
        .expect("unchecked fields");
        RunIdentity {
            format_version: 1,
            networks: BTreeMap::new(),
            ..id()
        }
        .check(RunFile::Checkpoint, &ok)
        .expect("format 1");
    }

    #[test]
    fn a_tensor_the_agent_lacks_or_misses_is_named() {
        let built = [Tensor::scalar("a", 1.0), Tensor::scalar("b", 1.0)];
        let same: TensorMap = built.iter().cloned().collect();
        check_tensor_names(RunFile::State, &same, &built).expect("the same names");
        let mut extra = same.clone();
        extra.insert(Tensor::scalar("z", 0.0));
        let e = check_tensor_names(RunFile::Checkpoint, &extra, &built).unwrap_err();
        assert!(e.contains("holds tensor `z`"), "{e}");
        let short: TensorMap = built[..1].iter().cloned().collect();
        let e = check_tensor_names(RunFile::State, &short, &built).unwrap_err();
        assert!(e.contains("lacks tensor `b`"), "{e}");
    }

    #[test]
    fn non_finite_tensors_are_named() {
        let t = [Tensor::scalar("a", 1.0), Tensor::scalar("b", f32::NAN)];
        let e = check_finite(RunFile::Checkpoint, &t).unwrap_err();
        assert!(e.contains("the checkpoint's tensor `b` holds NaN"), "{e}");
        check_finite(RunFile::State, &t[..1]).expect("finite");
    }
}
