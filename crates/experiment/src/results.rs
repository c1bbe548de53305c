//! A comparison's results directory read back from its files alone: every run under
//! `{out}/runs/*/` (summary, episodes and evaluations) and every planner record under
//! `{out}/planners/*.json`, so tables, figures and reports are rebuilt without training.
//!
//! A run whose `summary.json` is missing, unreadable or not `complete`, or whose record
//! files cannot be read, is listed in [`Results::incomplete`] with the reason instead.

use std::path::{Path, PathBuf};

use rlpath_train::files::records_io::read_csv;
use rlpath_train::files::{EPISODES_FILE, EVALS_FILE, SUMMARY_FILE};
use rlpath_train::{EpisodeRecord, EvalRecord, Summary};

use crate::error::ExperimentError;
use crate::planner_runs::PlannerRecord;

/// One finished run read back.
#[derive(Clone, Debug)]
pub struct LoadedRun {
    pub dir: PathBuf,
    pub summary: Summary,
    pub episodes: Vec<EpisodeRecord>,
    pub evals: Vec<EvalRecord>,
}

/// Everything under a results directory.
#[derive(Clone, Debug, Default)]
pub struct Results {
    /// Complete runs, in directory-name order.
    pub runs: Vec<LoadedRun>,
    /// Run directories left out, with why.
    pub incomplete: Vec<(PathBuf, String)>,
    /// Planner records, in file-name order.
    pub planners: Vec<PlannerRecord>,
    /// Planner files that could not be read, with why.
    pub bad_planner_files: Vec<(PathBuf, String)>,
}

/// The entries of `dir` sorted by name; an absent directory has none.
fn sorted_entries(dir: &Path) -> Result<Vec<PathBuf>, ExperimentError> {
    let rd = match std::fs::read_dir(dir) {
        Ok(rd) => rd,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(ExperimentError::io(dir, e)),
    };
    let mut v = Vec::new();
    for entry in rd {
        v.push(entry.map_err(|e| ExperimentError::io(dir, e))?.path());
    }
    v.sort();
    Ok(v)
}

/// Reads one run directory: `Err(reason)` when it is not a complete run.
pub fn load_run(dir: &Path) -> Result<LoadedRun, String> {
    let p = dir.join(SUMMARY_FILE);
    let text = std::fs::read_to_string(&p).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => "no summary.json (never finished)".to_string(),
        _ => format!("{}: {e}", p.display()),
    })?;
    let summary: Summary =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))?;
    if !summary.complete {
        return Err(format!(
            "incomplete: stopped after {} episodes{}",
            summary.episodes,
            summary
                .error
                .as_deref()
                .map_or(String::new(), |e| format!(" ({e})"))
        ));
    }
    let episodes = read_csv(&dir.join(EPISODES_FILE)).map_err(|e| e.to_string())?;
    let evals = read_csv(&dir.join(EVALS_FILE)).map_err(|e| e.to_string())?;
    Ok(LoadedRun {
        dir: dir.to_path_buf(),
        summary,
        episodes,
        evals,
    })
}

/// Reads the results directory `out`.
///
/// # Errors
/// Only when a directory exists but cannot be listed; unusable runs and planner files
/// are reported in the result.
pub fn load_results(out: &Path) -> Result<Results, ExperimentError> {
    let mut res = Results::default();
    for dir in sorted_entries(&out.join("runs"))? {
        if !dir.is_dir() {
            continue;
        }
        match load_run(&dir) {
            Ok(run) => res.runs.push(run),
            Err(why) => res.incomplete.push((dir, why)),
        }
    }
    for file in sorted_entries(&out.join("planners"))? {
        if file.extension().and_then(|e| e.to_str()) != Some("json") {
            continue;
        }
        match PlannerRecord::load(&file) {
            Ok(r) => res.planners.push(r),
            Err(e) => res.bad_planner_files.push((file, e.to_string())),
        }
    }
    Ok(res)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_absent_directory_has_no_results_and_a_half_run_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let r = load_results(&dir.path().join("nothing")).unwrap();
        assert!(r.runs.is_empty() && r.incomplete.is_empty() && r.planners.is_empty());
        let half = dir.path().join("runs/m__sac__0");
        std::fs::create_dir_all(&half).unwrap();
        std::fs::write(dir.path().join("runs/stray.txt"), "x").unwrap();
        let r = load_results(dir.path()).unwrap();
        assert_eq!(r.incomplete.len(), 1);
        assert_eq!(r.incomplete[0].0, half);
        assert!(r.incomplete[0].1.contains("summary.json"));
    }
}
