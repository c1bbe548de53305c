//! The training crate's error.

use std::fmt;
use std::path::PathBuf;

use rlpath_agents::AgentError;

use crate::config::ConfigError;

/// Why a run could not start or had to stop.
#[derive(Debug)]
#[non_exhaustive]
pub enum TrainError {
    /// The configuration is unusable (a usage error).
    Config(ConfigError),
    /// The map is unusable.
    Map(rlpath_map::Error),
    /// The environment rejected an action or a setting.
    Env(rlpath_env::Error),
    /// The replay buffer rejected an episode or could not sample.
    Replay(rlpath_replay::Error),
    /// Training diverged.
    Agent(AgentError),
    /// A run-directory file could not be written or read.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A checkpoint could not be saved or loaded.
    Checkpoint { path: PathBuf, message: String },
}

impl fmt::Display for TrainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrainError::Config(e) => write!(f, "{e}"),
            TrainError::Map(e) => write!(f, "{e}"),
            TrainError::Env(e) => write!(f, "environment: {e}"),
            TrainError::Replay(e) => write!(f, "replay: {e}"),
            TrainError::Agent(e) => write!(f, "{e}"),
            TrainError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            TrainError::Checkpoint { path, message } => write!(f, "{}: {message}", path.display()),
        }
    }
}

impl std::error::Error for TrainError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            TrainError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl From<ConfigError> for TrainError {
    fn from(e: ConfigError) -> Self {
        TrainError::Config(e)
    }
}

impl From<rlpath_env::Error> for TrainError {
    fn from(e: rlpath_env::Error) -> Self {
        TrainError::Env(e)
    }
}

impl From<rlpath_replay::Error> for TrainError {
    fn from(e: rlpath_replay::Error) -> Self {
        TrainError::Replay(e)
    }
}

impl From<AgentError> for TrainError {
    fn from(e: AgentError) -> Self {
        TrainError::Agent(e)
    }
}

impl From<rlpath_map::Error> for TrainError {
    fn from(e: rlpath_map::Error) -> Self {
        TrainError::Map(e)
    }
}
