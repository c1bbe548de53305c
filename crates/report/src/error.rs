//! [`ReportError`]: why no report could be made.

use std::path::PathBuf;

use rlpath_experiment::ExperimentError;
use rlpath_train::TrainError;

use crate::render::RenderError;

/// Why no report could be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The directory holds no complete run.
    #[error(
        "{}: no runs to report: no complete run directory in {}{}",
        dir.display(),
        dir.join("runs").display(),
        if incomplete.is_empty() { String::new() } else { format!(" ({} incomplete: {})", incomplete.len(), incomplete.join(", ")) }
    )]
    NoRuns {
        dir: PathBuf,
        incomplete: Vec<String>,
    },
    /// A run directory could not be read back.
    #[error(transparent)]
    Train(#[from] TrainError),
    /// A figure could not be drawn or written.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The results directory (its manifest, planner records, table) could not be read or
    /// written.
    #[error(transparent)]
    Experiment(Box<ExperimentError>),
    /// The page could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

impl From<ExperimentError> for ReportError {
    fn from(e: ExperimentError) -> Self {
        ReportError::Experiment(Box::new(e))
    }
}
