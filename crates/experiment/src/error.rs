//! [`ExperimentError`]: why an experiment could not be planned, run or read back.

use std::path::PathBuf;

use rlpath_train::{ConfigError, TrainError};

/// Why an experiment could not be planned, run or read back.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// The experiment as asked for cannot be run (a usage error): no algorithm, map or
    /// seed; two maps of one name; an algorithm without a configuration in the
    /// configuration directory; a grid resolution that is not a positive number.
    #[error("{0}")]
    Usage(String),
    /// A run's configuration is unusable (a usage error too).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A map is unusable (unreadable, invalid, or its goal unreachable).
    #[error(transparent)]
    Map(#[from] rlpath_map::Error),
    /// A run could not be set up or read back.
    #[error(transparent)]
    Train(#[from] TrainError),
    /// A new run's directory could not be made under `out`.
    #[error("cannot create a run directory under {}: {source}", out.display())]
    RunDir {
        out: PathBuf,
        source: Box<TrainError>,
    },
    /// A results file could not be written or read.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A results file is not what it should be (a manifest, a planner record).
    #[error("{}: {message}", path.display())]
    Parse { path: PathBuf, message: String },
}

impl ExperimentError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        ExperimentError::Io {
            path: path.into(),
            source,
        }
    }

    /// A usage error: the command line asked for something that cannot be run.
    pub fn is_usage(&self) -> bool {
        matches!(
            self,
            ExperimentError::Usage(_)
                | ExperimentError::Config(_)
                | ExperimentError::Train(TrainError::Config(_))
        )
    }
}
