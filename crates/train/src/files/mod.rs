//! A run directory's files, in one home: `{out}/{map}__{algo}__{seed}__{timestamp}/` with
//!
//! - `config.toml`: the full resolved configuration; `map.toml`: the map trained on;
//! - `episodes.csv` (episode, return, steps, reached, collisions, path_length);
//! - `evals.csv` (episode, success, reached, path_length, collisions, steps, return);
//! - `metrics.jsonl`: the same records, one JSON object a line, keys namespaced
//!   (`train/...`, `eval/...`);
//! - `summary.json` (see [`crate::Summary`]);
//! - `checkpoint.safetensors` ([`checkpoint`]): the agent's tensors, with the run's
//!   [`RunIdentity`](crate::identity::RunIdentity) in its metadata under its checksum, and
//!   the same identity in the sidecar `checkpoint.json`;
//! - `state.bin` ([`state_file`]): the whole training state at the last checkpoint, headed
//!   by the same identity, what `rlpath train --resume` goes on from;
//! - `rlpath.lock`: the lock ([`crate::DirLock`]) of the process writing the directory.
//!
//! [`RunDir`] writes one as the run goes; [`SavedRun`] reads one back. Every file is written
//! atomically (temp file, then rename): after a crash each one is either absent or
//! complete. Record files are rewritten whole at each evaluation and checkpoint; on resume
//! they are rewritten from the state's records, so rows of episodes after the last
//! checkpoint are dropped (and made again).

pub mod checkpoint;
pub mod records_io;
pub mod rundir;
pub mod safetensors;
pub mod saved;
pub mod state_file;

use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

use rlpath_core::is_atomic_temp;

use crate::error::TrainError;
use crate::records::Summary;

pub use checkpoint::{Which, BEST_FILE, BEST_SIDECAR, CHECKPOINT_FILE, CHECKPOINT_SIDECAR};
pub use rundir::{Resume, RunDir};
pub use saved::SavedRun;
pub use state_file::{StateError, STATE_FILE, STATE_FORMAT};

/// The full resolved configuration.
pub const CONFIG_FILE: &str = "config.toml";
/// The map trained on.
pub const MAP_FILE: &str = "map.toml";
/// The end-of-run summary.
pub const SUMMARY_FILE: &str = "summary.json";
/// Per-episode records.
pub const EPISODES_FILE: &str = "episodes.csv";
/// Per-evaluation records.
pub const EVALS_FILE: &str = "evals.csv";
/// Both, one JSON object a line.
pub const METRICS_FILE: &str = "metrics.jsonl";
/// The final greedy path over the map (drawn by the command line).
pub const PATH_FIGURE: &str = "path.png";
/// The learning curves (drawn by the command line).
pub const CURVES_FIGURE: &str = "curves.png";

/// What a run directory holds, besides `config.toml`, `map.toml` and the lock: cleared when
/// a run starts afresh in an existing directory.
pub(crate) const OUTPUTS: [&str; 11] = [
    EPISODES_FILE,
    EVALS_FILE,
    METRICS_FILE,
    SUMMARY_FILE,
    CHECKPOINT_FILE,
    CHECKPOINT_SIDECAR,
    BEST_FILE,
    BEST_SIDECAR,
    STATE_FILE,
    PATH_FIGURE,
    CURVES_FIGURE,
];

/// `YYYYmmdd-HHMMSS` in UTC.
pub fn timestamp() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}{m:02}{d:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// The summary of a finished run in `dir`, if it has one and it is complete.
///
/// A comparison's run directories are read without the lock: a complete summary is
/// written last, atomically, and never changes after.
pub fn finished(dir: &Path) -> Option<Summary> {
    let text = std::fs::read_to_string(dir.join(SUMMARY_FILE)).ok()?;
    let s: Summary = serde_json::from_str(&text).ok()?;
    s.complete.then_some(s)
}

pub(crate) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> TrainError + '_ {
    move |source| TrainError::io(path, source)
}

/// Removes the temporary files that a process killed mid-write left in `dir`.
pub(crate) fn remove_temp_files(dir: &Path) -> Result<(), TrainError> {
    for entry in std::fs::read_dir(dir).map_err(io(dir))? {
        let entry = entry.map_err(io(dir))?;
        if entry.file_name().to_str().is_some_and(is_atomic_temp) {
            let p = entry.path();
            std::fs::remove_file(&p).map_err(io(&p))?;
        }
    }
    Ok(())
}

pub(crate) fn remove_if_exists(p: &Path) -> Result<(), TrainError> {
    match std::fs::remove_file(p) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(io(p)(e)),
    }
}

pub(crate) fn read_text(p: &Path) -> Result<String, TrainError> {
    std::fs::read_to_string(p).map_err(io(p))
}
