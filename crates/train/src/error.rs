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
    /// Training diverged: a loss, Q-value or parameter became NaN or infinite during
    /// `episode` (the last checkpoint, from before it, is kept).
    Diverged { episode: usize, error: AgentError },
    /// A training state cannot be used to resume: unreadable, corrupted, or not this
    /// run's (the message says which).
    State { path: PathBuf, message: String },
    /// Another process holds the directory's lock.
    Locked { dir: PathBuf, holder: Option<u32> },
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
            TrainError::Diverged { episode, error } => {
                write!(f, "training stopped in episode {episode}: {error}")
            }
            TrainError::State { path, message } => write!(f, "{}: {message}", path.display()),
            TrainError::Locked { dir, holder } => write!(
                f,
                "{} is in use by another rlpath process{}: it cannot be written by two at once \
                 (wait for that one to finish, or stop it)",
                dir.display(),
                holder.map_or_else(String::new, |p| format!(" (pid {p})"))
            ),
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

impl From<crate::state::StateError> for TrainError {
    fn from(e: crate::state::StateError) -> Self {
        TrainError::State {
            path: e.path,
            message: e.message,
        }
    }
}

impl From<rlpath_map::Error> for TrainError {
    fn from(e: rlpath_map::Error) -> Self {
        TrainError::Map(e)
    }
}
