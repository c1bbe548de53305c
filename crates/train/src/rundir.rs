//! Run directories: `{out}/{map}__{algo}__{seed}__{timestamp}/` with
//!
//! - `config.toml`: the full resolved configuration; `map.toml`: the map trained on;
//! - `episodes.csv` (episode, return, steps, reached, collisions, path_length);
//! - `evals.csv` (episode, success, reached, path_length, collisions, steps, return);
//! - `metrics.jsonl`: the same records, one JSON object a line, keys namespaced
//!   (`train/...`, `eval/...`);
//! - `summary.json` (see [`Summary`]);
//! - `checkpoint.safetensors` and its sidecar `checkpoint.json`.
//!
//! Every file is written atomically (temp file, then rename): after a crash each one is
//! either absent or complete. Record files are rewritten whole at each evaluation.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};
use serde_json::json;

use rlpath_agents::nn::{load_tensors, save_tensors};
use rlpath_agents::{Agent, LoadedTensors};
use rlpath_map::{parse_map, write_atomic, Map};

use crate::algo::Algo;
use crate::callback::{Callback, UpdateInfo};
use crate::config::RunConfig;
use crate::error::TrainError;
use crate::records::{EpisodeRecord, EvalRecord, Summary};

/// Version of the checkpoint layout.
pub const CHECKPOINT_FORMAT: u32 = 1;

/// The sidecar of a checkpoint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckpointInfo {
    pub format_version: u32,
    pub algo: String,
    pub config_hash: String,
    /// Training episodes done when it was saved.
    pub episode: usize,
    pub updates: u64,
    pub obs_dim: usize,
    pub act_dim: usize,
}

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

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> TrainError + '_ {
    move |source| TrainError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes a run directory as the run goes (a [`Callback`]).
pub struct RunDir {
    dir: PathBuf,
    algo: Algo,
    config_hash: String,
    obs_dim: usize,
    episodes: Vec<EpisodeRecord>,
    updates: Vec<UpdateInfo>,
    evals: Vec<EvalRecord>,
    /// The first write error; the run is stopped when one happens.
    error: Option<TrainError>,
}

impl RunDir {
    /// Creates `{out}/{map}__{algo}__{seed}__{timestamp}` (with a numeric suffix if it
    /// exists) and writes `config.toml` and `map.toml` into it, so an unwritable output is
    /// reported before training starts.
    pub fn create(
        out: &Path,
        algo: Algo,
        config: &RunConfig,
        map: &Map,
        obs_dim: usize,
    ) -> Result<Self, TrainError> {
        std::fs::create_dir_all(out).map_err(io(out))?;
        let base = format!(
            "{}__{}__{}__{}",
            map.name(),
            algo.name(),
            config.seed,
            timestamp()
        );
        let mut dir = out.join(&base);
        let mut k = 1;
        loop {
            match std::fs::create_dir(&dir) {
                Ok(()) => break,
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && k < 1000 => {
                    dir = out.join(format!("{base}-{k}"));
                    k += 1;
                }
                Err(e) => return Err(io(&dir)(e)),
            }
        }
        Self::open(dir, algo, config, map, obs_dim)
    }

    /// Uses an existing (empty or to-be-overwritten) directory.
    pub fn open(
        dir: PathBuf,
        algo: Algo,
        config: &RunConfig,
        map: &Map,
        obs_dim: usize,
    ) -> Result<Self, TrainError> {
        let w = |name: &str, text: String| -> Result<(), TrainError> {
            let p = dir.join(name);
            write_atomic(&p, text.as_bytes()).map_err(io(&p))
        };
        let full = RunConfig {
            algo: Some(algo),
            ..config.clone()
        };
        w(
            "config.toml",
            format!(
                "# rlpath {} run configuration, complete: `rlpath train --config` reruns it.\n{}",
                env!("CARGO_PKG_VERSION"),
                full.to_toml()
            ),
        )?;
        w("map.toml", map.spec().to_toml())?;
        Ok(Self {
            dir,
            algo,
            config_hash: full.hash(),
            obs_dim,
            episodes: Vec::new(),
            updates: Vec::new(),
            evals: Vec::new(),
            error: None,
        })
    }

    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// The episode records received so far.
    pub fn episodes(&self) -> &[EpisodeRecord] {
        &self.episodes
    }

    /// The evaluation records received so far.
    pub fn evals(&self) -> &[EvalRecord] {
        &self.evals
    }

    /// The first write error, if any (the run stopped because of it).
    pub fn take_error(&mut self) -> Option<TrainError> {
        self.error.take()
    }

    fn csv<T: Serialize>(&self, name: &str, rows: &[T]) -> Result<(), TrainError> {
        let p = self.dir.join(name);
        let mut w = csv::Writer::from_writer(Vec::new());
        for r in rows {
            w.serialize(r).map_err(|e| TrainError::Io {
                path: p.clone(),
                source: std::io::Error::other(e.to_string()),
            })?;
        }
        let bytes = w.into_inner().map_err(|e| TrainError::Io {
            path: p.clone(),
            source: std::io::Error::other(e.to_string()),
        })?;
        write_atomic(&p, &bytes).map_err(io(&p))
    }

    fn write_records(&self) -> Result<(), TrainError> {
        self.csv("episodes.csv", &self.episodes)?;
        self.csv("evals.csv", &self.evals)?;
        let mut lines = String::new();
        let mut evals = self.evals.iter().peekable();
        for (e, u) in self.episodes.iter().zip(&self.updates) {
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
                })
                .to_string();
                lines.push('\n');
            }
        }
        let p = self.dir.join("metrics.jsonl");
        write_atomic(&p, lines.as_bytes()).map_err(io(&p))
    }

    fn save_checkpoint(&self, agent: &dyn Agent, episode: usize) -> Result<(), TrainError> {
        let p = self.dir.join("checkpoint.safetensors");
        let info = CheckpointInfo {
            format_version: CHECKPOINT_FORMAT,
            algo: self.algo.name().to_string(),
            config_hash: self.config_hash.clone(),
            episode,
            updates: agent.updates(),
            obs_dim: self.obs_dim,
            act_dim: agent.act_dim(),
        };
        let mut meta = std::collections::BTreeMap::new();
        meta.insert(
            "rlpath".to_string(),
            serde_json::to_string(&info).unwrap_or_default(),
        );
        save_tensors(&p, &agent.tensors(), &meta).map_err(|e| TrainError::Checkpoint {
            path: p.clone(),
            message: e.to_string(),
        })?;
        let side = self.dir.join("checkpoint.json");
        let text = serde_json::to_string_pretty(&info).unwrap_or_default();
        write_atomic(&side, text.as_bytes()).map_err(io(&side))
    }

    fn keep(&mut self, r: Result<(), TrainError>) {
        if let (Err(e), None) = (r, &self.error) {
            self.error = Some(e);
        }
    }
}

impl Callback for RunDir {
    fn on_episode(&mut self, record: &EpisodeRecord, updates: &UpdateInfo) -> ControlFlow<()> {
        self.episodes.push(record.clone());
        self.updates.push(*updates);
        if self.error.is_some() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }

    fn on_eval(&mut self, record: &EvalRecord) {
        self.evals.push(record.clone());
        let r = self.write_records();
        self.keep(r);
    }

    fn on_checkpoint(&mut self, agent: &dyn Agent, episode: usize) {
        let r = self.save_checkpoint(agent, episode);
        self.keep(r);
    }

    fn on_end(&mut self, summary: &Summary) {
        let r = self.write_records();
        self.keep(r);
        let p = self.dir.join("summary.json");
        let mut s = summary.clone();
        if let Some(e) = &self.error {
            s.complete = false;
            s.error = Some(e.to_string());
        }
        let text = serde_json::to_string_pretty(&s).unwrap_or_default();
        let r = write_atomic(&p, text.as_bytes()).map_err(io(&p));
        self.keep(r);
    }
}

/// A run directory read back: its configuration, algorithm, map and checkpoint.
pub struct SavedRun {
    pub dir: PathBuf,
    pub algo: Algo,
    pub config: RunConfig,
    pub map: Map,
    pub checkpoint: CheckpointInfo,
    pub tensors: LoadedTensors,
}

impl SavedRun {
    /// Reads `dir`; `map` replaces the run's own `map.toml` when given.
    pub fn load(dir: &Path, map: Option<Map>) -> Result<Self, TrainError> {
        let read = |name: &str| -> Result<String, TrainError> {
            let p = dir.join(name);
            std::fs::read_to_string(&p).map_err(io(&p))
        };
        let cfg_path = dir.join("config.toml");
        let config = RunConfig::from_toml(&read("config.toml")?, Some(&cfg_path))?;
        let Some(algo) = config.algo else {
            return Err(TrainError::Checkpoint {
                path: cfg_path,
                message: "no `algo` in the run's configuration".into(),
            });
        };
        let map = match map {
            Some(m) => m,
            None => {
                let p = dir.join("map.toml");
                parse_map(&read("map.toml")?, Some(&p))?.with_source(p)
            }
        };
        let side = dir.join("checkpoint.json");
        let checkpoint: CheckpointInfo =
            serde_json::from_str(&read("checkpoint.json")?).map_err(|e| {
                TrainError::Checkpoint {
                    path: side.clone(),
                    message: format!("not a checkpoint sidecar: {e}"),
                }
            })?;
        if checkpoint.format_version != CHECKPOINT_FORMAT {
            return Err(TrainError::Checkpoint {
                path: side,
                message: format!(
                    "checkpoint format {} is not the supported {CHECKPOINT_FORMAT}",
                    checkpoint.format_version
                ),
            });
        }
        if checkpoint.algo != algo.name() {
            return Err(TrainError::Checkpoint {
                path: side,
                message: format!(
                    "checkpoint is for `{}`, the run for `{}`",
                    checkpoint.algo,
                    algo.name()
                ),
            });
        }
        let ck = dir.join("checkpoint.safetensors");
        let (tensors, _meta) = load_tensors(&ck).map_err(|e| TrainError::Checkpoint {
            path: ck.clone(),
            message: e.to_string(),
        })?;
        Ok(Self {
            dir: dir.to_path_buf(),
            algo,
            config,
            map,
            checkpoint,
            tensors,
        })
    }

    /// The trained agent, its networks restored from the checkpoint.
    pub fn agent(&self) -> Result<Box<dyn Agent>, TrainError> {
        let mut streams = crate::trainer::Streams::new(self.config.seed);
        let mut agent = self
            .algo
            .build(&self.config, self.checkpoint.obs_dim, &mut streams.init);
        agent
            .load_tensors(&self.tensors)
            .map_err(|e| TrainError::Checkpoint {
                path: self.dir.join("checkpoint.safetensors"),
                message: e.to_string(),
            })?;
        Ok(agent)
    }
}
