//! A benchmark's files: `episodes.csv` (one row per method and episode), `table.csv`,
//! `table.md` and `table.json` (one row per method and group), each written atomically.

use std::path::Path;

use rlpath_core::write_atomic;

use super::{EpisodeResult, MethodSummary};
use crate::error::ExperimentError;

/// Per-episode results.
pub const EPISODES_FILE: &str = "episodes.csv";
/// The table, as CSV, markdown and JSON.
pub const TABLE_CSV: &str = "table.csv";
pub const TABLE_MD: &str = "table.md";
pub const TABLE_JSON: &str = "table.json";

fn csv_of<T: serde::Serialize>(rows: &[T], path: &Path) -> Result<Vec<u8>, ExperimentError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| ExperimentError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    }
    w.into_inner().map_err(|e| ExperimentError::Parse {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), ExperimentError> {
    write_atomic(path, bytes).map_err(|e| ExperimentError::io(path, e))
}

/// The table in markdown: one row per method and group.
pub fn table_markdown(summaries: &[MethodSummary]) -> String {
    let mut s = String::from(
        "| method | group | episodes | success | collisions | of them movers' | time-outs | SPL | path / optimal | ms per decision |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for m in summaries {
        s.push_str(&format!(
            "| {} | {} | {} | {:.1} % | {:.1} % | {:.1} % | {:.1} % | {:.3} | {} | {:.4} |\n",
            m.method,
            m.group,
            m.episodes,
            100.0 * m.success_rate,
            100.0 * m.collision_rate,
            100.0 * m.strike_rate,
            100.0 * m.timeout_rate,
            m.spl,
            m.mean_path_ratio
                .map_or_else(|| "-".into(), |r| format!("{r:.3}")),
            1e3 * m.seconds_per_decision
        ));
    }
    s
}

/// Writes the four files into `out` (created if needed).
pub fn write_benchmark(
    out: &Path,
    results: &[EpisodeResult],
    summaries: &[MethodSummary],
) -> Result<(), ExperimentError> {
    std::fs::create_dir_all(out).map_err(|e| ExperimentError::io(out, e))?;
    let p = out.join(EPISODES_FILE);
    write(&p, &csv_of(results, &p)?)?;
    let p = out.join(TABLE_CSV);
    write(&p, &csv_of(summaries, &p)?)?;
    write(&out.join(TABLE_MD), table_markdown(summaries).as_bytes())?;
    let json = serde_json::to_string_pretty(summaries).unwrap_or_default();
    write(&out.join(TABLE_JSON), json.as_bytes())?;
    Ok(())
}
