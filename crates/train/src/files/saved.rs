//! [`SavedRun`]: a run directory read back (its configuration, map and checkpoint), and the
//! readers of `config.toml` and `map.toml` that resuming shares.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rlpath_agents::tensors::network_shapes;
use rlpath_agents::Agent;
use rlpath_core::TensorMap;
use rlpath_env::{Env, PathWorld};
use rlpath_map::{parse_map, Map};

use super::checkpoint::{load_from, Which, BEST_FILE};
use super::{read_text, CONFIG_FILE, MAP_FILE};
use crate::algo::Algo;
use crate::config::RunConfig;
use crate::error::TrainError;
use crate::identity::{check_tensor_names, Expected, RunFile, RunIdentity};
use crate::learner::build_agent;
use crate::streams::Streams;

/// A run directory's configuration (`config.toml`, which must name the algorithm),
/// validated.
pub(crate) fn read_run_config(dir: &Path) -> Result<RunConfig, TrainError> {
    let cfg_path = dir.join(CONFIG_FILE);
    let config = RunConfig::from_toml(&read_text(&cfg_path)?, Some(&cfg_path))?;
    config.validate().map_err(|mut e| {
        e.file = Some(cfg_path.clone());
        e
    })?;
    Ok(config)
}

/// A run directory's `map.toml`.
pub(crate) fn read_run_map(dir: &Path) -> Result<Map, TrainError> {
    let p = dir.join(MAP_FILE);
    Ok(parse_map(&read_text(&p)?, Some(&p))?.with_source(p))
}

/// The input length of the agent a run of `config` on `map` trains.
pub(crate) fn obs_dim_of(config: &RunConfig, map: &Map) -> Result<usize, TrainError> {
    Ok(PathWorld::with_observation(
        Arc::new(map.clone()),
        config.env.clone(),
        config.observation.clone(),
    )?
    .obs_dim())
}

/// A run directory read back: its configuration, algorithm, map and checkpoint.
pub struct SavedRun {
    pub dir: PathBuf,
    pub algo: Algo,
    pub config: RunConfig,
    pub map: Map,
    /// Whose checkpoint it is, and when in the run it was saved.
    pub identity: RunIdentity,
    pub tensors: TensorMap,
    /// Which of the run's checkpoints this is.
    pub which: Which,
}

impl SavedRun {
    /// Reads `dir`; `map` replaces the run's own `map.toml` when given.
    ///
    /// # Errors
    /// Each names the file and what is wrong: an unreadable or invalid `config.toml` or
    /// `map.toml`; a truncated or corrupted (checksum) checkpoint, or one with NaN or
    /// infinite values; a checkpoint of an unknown format, of another algorithm, or for
    /// another input or action length ([`RunIdentity::check`]; the configuration hash is
    /// not checked, so that an edited `config.toml` still evaluates).
    pub fn load(dir: &Path, map: Option<Map>) -> Result<Self, TrainError> {
        Self::load_which(dir, map, Which::Last)
    }

    /// As [`SavedRun::load`], with the checkpoint `which` names: `Which::Best` is the run's
    /// best evaluated policy (`best.safetensors`).
    ///
    /// # Errors
    /// Those of [`SavedRun::load`], and for `Which::Best` a run without the file (its
    /// evaluations never succeeded, or it was trained before rlpath kept the best policy).
    pub fn load_which(dir: &Path, map: Option<Map>, which: Which) -> Result<Self, TrainError> {
        let mut config = read_run_config(dir)?;
        let map = match map {
            Some(m) => m,
            None => read_run_map(dir)?,
        };
        let best = dir.join(BEST_FILE);
        if which == Which::Best && !best.is_file() {
            return Err(TrainError::Checkpoint {
                path: best,
                message: "no best policy here: none of the run's evaluations succeeded, or \
                          it was trained before rlpath kept one"
                    .into(),
            });
        }
        let (identity, tensors) = load_from(dir, which)?;
        identity.settle(&mut config);
        let obs_dim = obs_dim_of(&config, &map)?;
        let expected = Expected {
            algo: config.algo,
            config_hash: None,
            obs_dim,
            act_dim: 2,
            networks: None,
            episodes: None,
        };
        identity
            .check(RunFile::Checkpoint, &expected)
            .map_err(|message| TrainError::Checkpoint {
                path: dir.join(which.files().0),
                message,
            })?;
        Ok(Self {
            dir: dir.to_path_buf(),
            algo: config.algo,
            config,
            map,
            identity,
            tensors,
            which,
        })
    }

    /// The trained agent, its networks restored from the checkpoint.
    ///
    /// # Errors
    /// A network whose layers differ from those the configuration builds ("wrong shape",
    /// naming the network and both shapes); a tensor missing, misshapen, or one the agent
    /// does not have.
    pub fn agent(&self) -> Result<Box<dyn Agent>, TrainError> {
        let path = self.dir.join(self.which.files().0);
        let mut streams = Streams::new(self.config.seed);
        // The discount does not act: `"auto"` need not be resolved on the run's map.
        let mut agent = build_agent(&self.config, self.identity.obs_dim, None, &mut streams.init);
        let built_tensors = agent.tensors();
        let built = network_shapes(&built_tensors);
        let expected = Expected {
            algo: self.config.algo,
            config_hash: None,
            obs_dim: self.identity.obs_dim,
            act_dim: self.identity.act_dim,
            networks: Some(&built),
            episodes: None,
        };
        self.identity
            .check(RunFile::Checkpoint, &expected)
            .and_then(|()| check_tensor_names(RunFile::Checkpoint, &self.tensors, &built_tensors))
            .map_err(|message| TrainError::Checkpoint {
                path: path.clone(),
                message,
            })?;
        agent
            .load_tensors(&self.tensors)
            .map_err(|e| TrainError::Checkpoint {
                path,
                message: format!("wrong shape: {e}"),
            })?;
        Ok(agent)
    }
}
