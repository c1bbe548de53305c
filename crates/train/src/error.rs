//! [`TrainError`]: why a run could not start, had to stop, or a run file could not be used.

use std::path::PathBuf;

use rlpath_agents::AgentError;

use crate::config::ConfigError;

/// Why a run could not start or had to stop. Each variant's message is complete on its own;
/// [`std::error::Error::source`] gives the underlying error where there is one.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrainError {
    /// The configuration is unusable (a usage error).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The map is unusable.
    #[error(transparent)]
    Map(#[from] rlpath_map::Error),
    /// The maps of a run over many maps could not be loaded or generated.
    #[error(transparent)]
    Worlds(Box<rlpath_worlds::WorldsError>),
    /// The environment rejected an action or a setting.
    #[error("environment: {0}")]
    Env(#[from] rlpath_env::Error),
    /// The replay buffer rejected an episode or could not sample.
    #[error("replay: {0}")]
    Replay(#[from] rlpath_replay::Error),
    /// A run-directory file could not be written or read.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A checkpoint (`checkpoint.safetensors`) could not be saved or loaded: the message
    /// says why (unreadable, corrupted, of another run, of other networks).
    #[error("{}: {message}", path.display())]
    Checkpoint { path: PathBuf, message: String },
    /// Training diverged: an update made a loss, Q-value or parameter NaN or infinite
    /// during `episode` (the last checkpoint, from before it, is kept). The only way
    /// training fails by itself.
    #[error("training stopped in episode {episode}: {error}")]
    Diverged {
        episode: usize,
        #[source]
        error: AgentError,
    },
    /// A training state (`state.bin`) cannot be used to resume: unreadable, corrupted, or
    /// not this run's (the message says which).
    #[error("{}: {message}", path.display())]
    State { path: PathBuf, message: String },
    /// Another process holds the directory's lock.
    #[error(
        "{} is in use by another rlpath process{}: it cannot be written by two at once \
         (wait for that one to finish, or stop it)",
        dir.display(),
        holder.map_or_else(String::new, |p| format!(" (pid {p})"))
    )]
    Locked { dir: PathBuf, holder: Option<u32> },
}

impl From<rlpath_worlds::WorldsError> for TrainError {
    fn from(e: rlpath_worlds::WorldsError) -> Self {
        TrainError::Worlds(Box::new(e))
    }
}

impl TrainError {
    /// A `TrainError::Io` for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        TrainError::Io {
            path: path.into(),
            source,
        }
    }
}
