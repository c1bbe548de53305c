//! The record files of a run directory: `episodes.csv`, `evals.csv` and `metrics.jsonl`
//! written whole from the records so far, and CSV records read back.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::json;

use rlpath_core::write_atomic;

use super::{io, EPISODES_FILE, EVALS_FILE, METRICS_FILE};
use crate::error::TrainError;
use crate::records::{EpisodeRecord, EvalRecord, UpdateInfo};

fn invalid_data(path: &Path, e: impl std::fmt::Display) -> TrainError {
    TrainError::io(
        path,
        std::io::Error::new(std::io::ErrorKind::InvalidData, e.to_string()),
    )
}

/// Writes `rows` to `dir/name` as CSV with a header, atomically.
fn write_csv<T: Serialize>(dir: &Path, name: &str, rows: &[T]) -> Result<(), TrainError> {
    let p = dir.join(name);
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| invalid_data(&p, e))?;
    }
    let bytes = w.into_inner().map_err(|e| invalid_data(&p, e))?;
    write_atomic(&p, &bytes).map_err(io(&p))
}

/// Rewrites the three record files of `dir` from every record so far: one `updates` entry
/// per episode, the evaluations in episode order.
pub fn write_records(
    dir: &Path,
    episodes: &[EpisodeRecord],
    updates: &[UpdateInfo],
    evals: &[EvalRecord],
) -> Result<(), TrainError> {
    write_csv(dir, EPISODES_FILE, episodes)?;
    write_csv(dir, EVALS_FILE, evals)?;
    let mut lines = String::new();
    let mut evals = evals.iter().peekable();
    for (e, u) in episodes.iter().zip(updates) {
        let finite = |v: f64| v.is_finite().then_some(v);
        lines += &json!({
            "episode": e.episode,
            "train/return": e.ret,
            "train/steps": e.steps,
            "train/reached": e.reached,
            "train/collisions": e.collisions,
            "train/path_length": e.path_length,
            "train/updates": u.updates,
            "train/critic_loss": finite(u.critic_loss),
            "train/alpha": u.alpha,
            "train/updates_per_second": u.updates_per_second,
            "train/elapsed_seconds": u.elapsed_seconds,
        })
        .to_string();
        lines.push('\n');
        while let Some(v) = evals.next_if(|v| v.episode == e.episode) {
            lines += &json!({
                "episode": v.episode,
                "eval/success": v.success,
                "eval/reached": v.reached,
                "eval/path_length": v.path_length,
                "eval/collisions": v.collisions,
                "eval/steps": v.steps,
                "eval/return": v.ret,
                "eval/episodes": v.episodes,
                "eval/success_rate": v.success_rate,
                "eval/spl": v.spl,
            })
            .to_string();
            lines.push('\n');
        }
    }
    let p = dir.join(METRICS_FILE);
    write_atomic(&p, lines.as_bytes()).map_err(io(&p))
}

/// Reads a CSV file of records; a row that does not fit (a column too many or too few, an
/// unknown column, a bad value) is an error naming the file and the row.
pub fn read_csv<T: DeserializeOwned>(path: &Path) -> Result<Vec<T>, TrainError> {
    let text = std::fs::read(path).map_err(io(path))?;
    let mut r = csv::Reader::from_reader(text.as_slice());
    r.deserialize()
        .map(|row| row.map_err(|e| invalid_data(path, e)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_read_back_from_csv_and_misfits_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("evals.csv");
        std::fs::write(
            &p,
            "episode,success,reached,path_length,collisions,steps,return\n3,true,true,8.5,0,9,2.0\n",
        )
        .unwrap();
        let v: Vec<EvalRecord> = read_csv(&p).unwrap();
        assert_eq!(v.len(), 1);
        assert!(v[0].success && v[0].episode == 3 && v[0].ret == 2.0);
        // A file written before the columns `episodes`, `success_rate`, `spl`.
        assert_eq!((v[0].episodes, v[0].success_rate, v[0].spl), (1, 0.0, 0.0));
        for bad in [
            "episode,success\nx,y\n",
            // A column the records do not have is not silently ignored.
            "episode,success,reached,path_length,collisions,steps,return,extra\n\
             3,true,true,8.5,0,9,2.0,1\n",
            // Nor is a value past the last column.
            "episode,success,reached,path_length,collisions,steps,return\n\
             3,true,true,8.5,0,9,2.0,7\n",
        ] {
            std::fs::write(&p, bad).unwrap();
            let e = read_csv::<EvalRecord>(&p).unwrap_err().to_string();
            assert!(e.contains("evals.csv"), "{e}");
        }
    }

    #[test]
    fn written_records_read_back_the_same() {
        let dir = tempfile::tempdir().unwrap();
        let episodes = vec![EpisodeRecord {
            episode: 1,
            ret: -3.5,
            steps: 4,
            reached: true,
            collisions: 1,
            path_length: 0.1 + 0.2,
        }];
        let evals = vec![EvalRecord {
            episode: 1,
            success: false,
            reached: true,
            path_length: 1.0 / 3.0,
            collisions: 1,
            steps: 4,
            ret: -3.5,
            episodes: 1,
            success_rate: 0.0,
            spl: 0.0,
        }];
        write_records(dir.path(), &episodes, &[UpdateInfo::default()], &evals).unwrap();
        let back: Vec<EpisodeRecord> = read_csv(&dir.path().join(EPISODES_FILE)).unwrap();
        assert_eq!(back, episodes);
        let back: Vec<EvalRecord> = read_csv(&dir.path().join(EVALS_FILE)).unwrap();
        assert_eq!(back, evals);
        let lines = std::fs::read_to_string(dir.path().join(METRICS_FILE)).unwrap();
        assert_eq!(lines.lines().count(), 2);
        assert!(lines.contains("\"eval/success\":false"), "{lines}");
    }
}
