//! Run directories: `{out}/{map}__{algo}__{seed}__{timestamp}/` with
//!
//! - `config.toml`: the full resolved configuration; `map.toml`: the map trained on;
//! - `episodes.csv` (episode, return, steps, reached, collisions, path_length);
//! - `evals.csv` (episode, success, reached, path_length, collisions, steps, return);
//! - `metrics.jsonl`: the same records, one JSON object a line, keys namespaced
//!   (`train/...`, `eval/...`);
//! - `summary.json` (see [`Summary`]);
//! - `checkpoint.safetensors` and its sidecar `checkpoint.json` ([`CheckpointInfo`]: format
//!   version, algorithm, configuration hash, episode, network shapes; the safetensors file
//!   also carries it in its metadata, under its checksum);
//! - `state.bin`: the whole training state at the last checkpoint ([`TrainState`]), what
//!   `rlpath train --resume` goes on from;
//! - `rlpath.lock`: the lock ([`DirLock`]) of the process writing the directory.
//!
//! Every file is written atomically (temp file, then rename): after a crash each one is
//! either absent or complete. Record files are rewritten whole at each evaluation and
//! checkpoint; on resume they are rewritten from the state's records, so rows of
//! episodes after the last checkpoint are dropped (and made again).

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};
use serde_json::json;

use rlpath_agents::checkpoint::network_shapes;
use rlpath_agents::nn::{load_tensors_verified, save_tensors};
use rlpath_agents::{Agent, LoadedTensors, Tensors};
use rlpath_env::{Env, PathWorld};
use rlpath_map::{is_atomic_temp, parse_map, write_atomic, Map};

use crate::algo::Algo;
use crate::callback::{Callback, Checkpoint, UpdateInfo};
use crate::config::RunConfig;
use crate::error::TrainError;
use crate::lock::DirLock;
use crate::records::{EpisodeRecord, EvalRecord, History, Summary};
use crate::state::{TrainState, STATE_FILE};

/// Version of the checkpoint layout: 2 adds the network shapes (format 1, without
/// them, still loads).
pub const CHECKPOINT_FORMAT: u32 = 2;

/// The checkpoint formats [`SavedRun::load`] reads.
const READABLE_FORMATS: [u32; 2] = [1, 2];

/// What a run directory holds, besides `config.toml`, `map.toml` and the lock: cleared when
/// a run starts afresh in an existing directory.
const OUTPUTS: [&str; 9] = [
    "episodes.csv",
    "evals.csv",
    "metrics.jsonl",
    "summary.json",
    "checkpoint.safetensors",
    "checkpoint.json",
    STATE_FILE,
    "path.png",
    "curves.png",
];

/// A checkpoint's description: the sidecar `checkpoint.json`, and the `rlpath` metadata
/// entry of `checkpoint.safetensors` (covered by its checksum, and the one trusted).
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
    /// Layer sizes of every network (`[in, hidden..., out]`), by name (format 2).
    #[serde(default)]
    pub networks: BTreeMap<String, Vec<usize>>,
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

/// Removes the temporary files that a process killed mid-write left in `dir`.
fn remove_temp_files(dir: &Path) -> Result<(), TrainError> {
    for entry in std::fs::read_dir(dir).map_err(io(dir))? {
        let entry = entry.map_err(io(dir))?;
        if entry.file_name().to_str().is_some_and(is_atomic_temp) {
            let p = entry.path();
            std::fs::remove_file(&p).map_err(io(&p))?;
        }
    }
    Ok(())
}

fn remove_if_exists(p: &Path) -> Result<(), TrainError> {
    match std::fs::remove_file(p) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(io(p)(e)),
    }
}

fn read_text(p: &Path) -> Result<String, TrainError> {
    std::fs::read_to_string(p).map_err(io(p))
}

/// A run directory's configuration (`config.toml`, which must name the algorithm),
/// validated.
fn read_run_config(dir: &Path) -> Result<(Algo, RunConfig), TrainError> {
    let cfg_path = dir.join("config.toml");
    let config = RunConfig::from_toml(&read_text(&cfg_path)?, Some(&cfg_path))?;
    config.validate().map_err(|mut e| {
        e.file = Some(cfg_path.clone());
        e
    })?;
    let Some(algo) = config.algo else {
        return Err(TrainError::Checkpoint {
            path: cfg_path,
            message: "no `algo` in the run's configuration".into(),
        });
    };
    Ok((algo, config))
}

/// A run directory's `map.toml`.
fn read_run_map(dir: &Path) -> Result<Map, TrainError> {
    let p = dir.join("map.toml");
    Ok(parse_map(&read_text(&p)?, Some(&p))?.with_source(p))
}

/// The input length of the agent a run of `config` on `map` trains.
fn obs_dim_of(config: &RunConfig, map: &Map) -> Result<usize, TrainError> {
    Ok(PathWorld::with_observation(
        Arc::new(map.clone()),
        config.env.clone(),
        config.observation.clone(),
    )?
    .obs_dim())
}

/// A run directory read back for `rlpath train --resume` ([`RunDir::resume`]).
pub struct Resume {
    pub algo: Algo,
    /// The run's `config.toml`.
    pub config: RunConfig,
    /// The run's `map.toml`.
    pub map: Map,
    /// The state of its last checkpoint (`None`: it never reached one, and starts again).
    pub state: Option<TrainState<'static>>,
    /// Its summary, when the run is already complete (nothing to resume).
    pub finished: Option<Summary>,
}

/// Writes a run directory as the run goes (a [`Callback`]), holding its lock.
pub struct RunDir {
    dir: PathBuf,
    algo: Algo,
    config_hash: String,
    obs_dim: usize,
    episodes: Vec<EpisodeRecord>,
    updates: Vec<UpdateInfo>,
    evals: Vec<EvalRecord>,
    last_checkpoint: Option<usize>,
    /// The first write error; the run is stopped when one happens.
    error: Option<TrainError>,
    _lock: DirLock,
}

impl RunDir {
    /// Creates `{out}/{map}__{algo}__{seed}__{timestamp}` (with a numeric suffix if it
    /// exists), locks it and writes `config.toml` and `map.toml` into it, so an unwritable
    /// output is reported before training starts.
    pub fn create(
        out: &Path,
        algo: Algo,
        config: &RunConfig,
        map: &Map,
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
        Self::open(dir, algo, config, map)
    }

    /// Uses an existing (or new) directory for a run from its start: locks it, clears
    /// what an earlier run left there and writes `config.toml` and `map.toml`.
    pub fn open(
        dir: PathBuf,
        algo: Algo,
        config: &RunConfig,
        map: &Map,
    ) -> Result<Self, TrainError> {
        let obs_dim = obs_dim_of(config, map)?;
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let lock = DirLock::acquire(&dir)?;
        Self::start_fresh(dir, lock, algo, config, map, obs_dim)
    }

    fn start_fresh(
        dir: PathBuf,
        lock: DirLock,
        algo: Algo,
        config: &RunConfig,
        map: &Map,
        obs_dim: usize,
    ) -> Result<Self, TrainError> {
        remove_temp_files(&dir)?;
        for name in OUTPUTS {
            remove_if_exists(&dir.join(name))?;
        }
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
        Ok(Self::with_lock(dir, lock, algo, full.hash(), obs_dim))
    }

    fn with_lock(
        dir: PathBuf,
        lock: DirLock,
        algo: Algo,
        config_hash: String,
        obs_dim: usize,
    ) -> Self {
        Self {
            dir,
            algo,
            config_hash,
            obs_dim,
            episodes: Vec::new(),
            updates: Vec::new(),
            evals: Vec::new(),
            last_checkpoint: None,
            error: None,
            _lock: lock,
        }
    }

    /// Keeps what an interrupted run left for resuming (temporary files and an incomplete
    /// summary go; the record files are rewritten from the state when training resumes).
    fn keep_for_resume(
        dir: PathBuf,
        lock: DirLock,
        algo: Algo,
        config_hash: String,
        obs_dim: usize,
        episode: usize,
    ) -> Result<Self, TrainError> {
        remove_temp_files(&dir)?;
        remove_if_exists(&dir.join("summary.json"))?;
        let mut rd = Self::with_lock(dir, lock, algo, config_hash, obs_dim);
        rd.last_checkpoint = Some(episode);
        Ok(rd)
    }

    /// A run of `algo` with `config` on `map` in `dir` (a comparison's run): when `dir`
    /// holds the state of an interrupted run of the same algorithm and configuration, it
    /// is returned to resume from; otherwise the run starts afresh ([`RunDir::open`]).
    ///
    /// # Errors
    /// Besides those of [`RunDir::open`], a state file that is there but unreadable or
    /// corrupted (it is not silently thrown away).
    pub fn open_or_resume(
        dir: PathBuf,
        algo: Algo,
        config: &RunConfig,
        map: &Map,
    ) -> Result<(Self, Option<TrainState<'static>>), TrainError> {
        let obs_dim = obs_dim_of(config, map)?;
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let lock = DirLock::acquire(&dir)?;
        let full = RunConfig {
            algo: Some(algo),
            ..config.clone()
        };
        let hash = full.hash();
        let state = TrainState::load_if_exists(&dir.join(STATE_FILE))?;
        match state {
            Some(st) if st.config_hash == hash && st.algo == algo.name() => {
                let ep = st.episode;
                let rd = Self::keep_for_resume(dir, lock, algo, hash, obs_dim, ep)?;
                Ok((rd, Some(st)))
            }
            _ => Ok((
                Self::start_fresh(dir, lock, algo, config, map, obs_dim)?,
                None,
            )),
        }
    }

    /// Reopens the run directory `dir` to resume it (`rlpath train --resume`): locks it,
    /// reads its `config.toml`, `map.toml`, `summary.json` and `state.bin`, and checks
    /// that the state belongs to this configuration. A run that never reached a checkpoint
    /// starts again from its first episode; a complete run is returned as it is
    /// ([`Resume::finished`]), untouched.
    ///
    /// # Errors
    /// Naming the file: a missing or broken `config.toml` or `map.toml` (not a run
    /// directory), a corrupted state, a state of another configuration, or the lock.
    pub fn resume(dir: &Path) -> Result<(Self, Resume), TrainError> {
        if !dir.is_dir() {
            return Err(TrainError::Io {
                path: dir.to_path_buf(),
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "not a run directory (no such directory)",
                ),
            });
        }
        let lock = DirLock::acquire(dir)?;
        let (algo, config) = read_run_config(dir)?;
        let map = read_run_map(dir)?;
        let obs_dim = obs_dim_of(&config, &map)?;
        let hash = config.hash();
        let finished = crate::compare::finished(dir);
        let state_path = dir.join(STATE_FILE);
        let state = if finished.is_some() {
            None
        } else {
            TrainState::load_if_exists(&state_path)?
        };
        if let Some(st) = &state {
            if st.algo != algo.name() || st.config_hash != hash {
                return Err(TrainError::State {
                    path: state_path,
                    message: format!(
                        "the state is of a `{}` run with configuration hash {}, but config.toml \
                         is `{}` with hash {hash}: config.toml was changed since",
                        st.algo,
                        st.config_hash,
                        algo.name()
                    ),
                });
            }
        }
        let rd = match (&finished, &state) {
            (Some(_), _) => Self::with_lock(dir.to_path_buf(), lock, algo, hash, obs_dim),
            (None, Some(st)) => {
                Self::keep_for_resume(dir.to_path_buf(), lock, algo, hash, obs_dim, st.episode)?
            }
            (None, None) => {
                Self::start_fresh(dir.to_path_buf(), lock, algo, &config, &map, obs_dim)?
            }
        };
        Ok((
            rd,
            Resume {
                algo,
                config,
                map,
                state,
                finished,
            },
        ))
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

    /// The episode of the last checkpoint saved (or resumed from), if any.
    pub fn last_checkpoint(&self) -> Option<usize> {
        self.last_checkpoint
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
                })
                .to_string();
                lines.push('\n');
            }
        }
        let p = self.dir.join("metrics.jsonl");
        write_atomic(&p, lines.as_bytes()).map_err(io(&p))
    }

    fn save_checkpoint(
        &self,
        tensors: &Tensors,
        updates: u64,
        act_dim: usize,
        episode: usize,
    ) -> Result<(), TrainError> {
        let p = self.dir.join("checkpoint.safetensors");
        if let Some((name, _, _)) = tensors
            .iter()
            .find(|(_, _, v)| v.iter().any(|x| !x.is_finite()))
        {
            return Err(TrainError::Checkpoint {
                path: p,
                message: format!(
                    "tensor `{name}` is not finite: the checkpoint is not saved, the last good \
                     one is kept"
                ),
            });
        }
        let info = CheckpointInfo {
            format_version: CHECKPOINT_FORMAT,
            algo: self.algo.name().to_string(),
            config_hash: self.config_hash.clone(),
            episode,
            updates,
            obs_dim: self.obs_dim,
            act_dim,
            networks: network_shapes(tensors.iter().map(|(n, s, _)| (n.as_str(), s.as_slice()))),
        };
        let mut meta = BTreeMap::new();
        meta.insert(
            "rlpath".to_string(),
            serde_json::to_string(&info).unwrap_or_default(),
        );
        save_tensors(&p, tensors, &meta).map_err(|e| TrainError::Checkpoint {
            path: p.clone(),
            message: e.to_string(),
        })?;
        let side = self.dir.join("checkpoint.json");
        let text = serde_json::to_string_pretty(&info).unwrap_or_default();
        write_atomic(&side, text.as_bytes()).map_err(io(&side))
    }

    fn checkpoint(&mut self, ck: &Checkpoint<'_>) -> Result<(), TrainError> {
        self.write_records()?;
        self.save_checkpoint(
            ck.tensors,
            ck.agent.updates(),
            ck.agent.act_dim(),
            ck.episode,
        )?;
        ck.state.save(&self.dir.join(STATE_FILE))?;
        self.last_checkpoint = Some(ck.episode);
        Ok(())
    }

    fn keep(&mut self, r: Result<(), TrainError>) {
        if let (Err(e), None) = (r, &self.error) {
            self.error = Some(e);
        }
    }
}

impl Callback for RunDir {
    fn on_resume(&mut self, history: &History) {
        self.episodes = history.episodes.clone();
        self.updates = history.updates.clone();
        self.evals = history.evals.clone();
        // Drop at once the rows of episodes after the state.
        let r = self.write_records();
        self.keep(r);
    }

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

    fn on_checkpoint(&mut self, ck: &Checkpoint<'_>) {
        let r = self.checkpoint(ck);
        self.keep(r);
    }

    fn on_failure(&mut self, _error: &TrainError) {
        let r = self.write_records();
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
    ///
    /// # Errors
    /// Each names the file and what is wrong: an unreadable or invalid `config.toml` or
    /// `map.toml`; a truncated or corrupted (checksum) checkpoint; a checkpoint of an
    /// unknown format, of another algorithm, or for another input or action length.
    pub fn load(dir: &Path, map: Option<Map>) -> Result<Self, TrainError> {
        let (algo, config) = read_run_config(dir)?;
        let map = match map {
            Some(m) => m,
            None => read_run_map(dir)?,
        };
        let ck = dir.join("checkpoint.safetensors");
        let bad = |message: String| TrainError::Checkpoint {
            path: ck.clone(),
            message,
        };
        let (tensors, meta) = load_tensors_verified(&ck).map_err(|e| {
            // The error names the file already; `bad` names it once more.
            let text = e.to_string();
            let prefix = format!("{}: ", ck.display());
            bad(text.strip_prefix(&prefix).unwrap_or(&text).to_string())
        })?;
        if let Some(name) = tensors
            .iter()
            .find_map(|(n, (_, v))| v.iter().any(|x| !x.is_finite()).then_some(n))
        {
            return Err(bad(format!(
                "tensor `{name}` holds NaN or infinite values: not a usable checkpoint"
            )));
        }
        // The metadata is under the checksum; the sidecar only for files without it.
        let checkpoint: CheckpointInfo = match meta.get("rlpath") {
            Some(text) => serde_json::from_str(text)
                .map_err(|e| bad(format!("its `rlpath` metadata is not a description: {e}")))?,
            None => {
                let side = dir.join("checkpoint.json");
                serde_json::from_str(&read_text(&side)?).map_err(|e| TrainError::Checkpoint {
                    path: side.clone(),
                    message: format!("not a checkpoint sidecar: {e}"),
                })?
            }
        };
        if !READABLE_FORMATS.contains(&checkpoint.format_version) {
            return Err(bad(format!(
                "checkpoint format {} is not supported (this rlpath reads formats 1 and \
                 {CHECKPOINT_FORMAT})",
                checkpoint.format_version
            )));
        }
        if checkpoint.algo != algo.name() {
            return Err(bad(format!(
                "wrong algorithm: the checkpoint is of `{}`, the run (config.toml) of `{}`",
                checkpoint.algo,
                algo.name()
            )));
        }
        let obs_dim = obs_dim_of(&config, &map)?;
        if checkpoint.obs_dim != obs_dim || checkpoint.act_dim != 2 {
            return Err(bad(format!(
                "wrong shape: the checkpoint's agent takes {} inputs and gives {} actions, the \
                 run's configuration and map make {obs_dim} and 2",
                checkpoint.obs_dim, checkpoint.act_dim
            )));
        }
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
    ///
    /// # Errors
    /// A network whose layers differ from those the configuration builds ("wrong shape",
    /// naming the network and both shapes), or a missing or misshapen tensor.
    pub fn agent(&self) -> Result<Box<dyn Agent>, TrainError> {
        let path = self.dir.join("checkpoint.safetensors");
        let mut streams = crate::trainer::Streams::new(self.config.seed);
        let mut agent = self
            .algo
            .build(&self.config, self.checkpoint.obs_dim, &mut streams.init);
        if !self.checkpoint.networks.is_empty() {
            let tensors = agent.tensors();
            let built = network_shapes(tensors.iter().map(|(n, s, _)| (n.as_str(), s.as_slice())));
            for (name, want) in &built {
                match self.checkpoint.networks.get(name) {
                    Some(have) if have == want => {}
                    have => {
                        return Err(TrainError::Checkpoint {
                            path,
                            message: format!(
                                "wrong shape: network `{name}` has layers {} in the checkpoint, \
                                 the run's configuration builds {want:?}",
                                have.map_or_else(|| "none".to_string(), |h| format!("{h:?}"))
                            ),
                        })
                    }
                }
            }
        }
        agent
            .load_tensors(&self.tensors)
            .map_err(|e| TrainError::Checkpoint {
                path,
                message: format!("wrong shape: {e}"),
            })?;
        Ok(agent)
    }
}
