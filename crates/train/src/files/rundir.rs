//! [`RunDir`]: writes a run directory as the run goes (a [`Callback`]), holding its lock;
//! [`RunDir::resume`] reopens one to go on with it.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use rlpath_core::write_atomic;
use rlpath_map::Map;

use super::checkpoint::{save_as, save_checkpoint, Which};
use super::records_io::write_records;
use super::saved::{obs_dim_of, read_run_config, read_run_map};
use super::state_file::STATE_FILE;
use super::{finished, io, remove_if_exists, remove_temp_files, timestamp};
use super::{CONFIG_FILE, MAP_FILE, OUTPUTS, SUMMARY_FILE};
use crate::callback::{Callback, Snapshot};
use crate::config::RunConfig;
use crate::error::TrainError;
use crate::identity::{Expected, RunFile};
use crate::lock::DirLock;
use crate::records::{EpisodeRecord, EvalRecord, History, Summary, UpdateInfo};
use crate::state::TrainState;

/// A run directory read back for `rlpath train --resume` ([`RunDir::resume`]).
pub struct Resume {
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
    episodes: Vec<EpisodeRecord>,
    updates: Vec<UpdateInfo>,
    evals: Vec<EvalRecord>,
    last_checkpoint: Option<usize>,
    /// The episode of the best policy last written to `best.safetensors`.
    best_written: Option<usize>,
    /// The first write error; the run is stopped when one happens.
    error: Option<TrainError>,
    _lock: DirLock,
}

impl RunDir {
    /// Creates `{out}/{map}__{algo}__{seed}__{timestamp}` (with a numeric suffix if it
    /// exists), locks it and writes `config.toml` and `map.toml` into it, so an unwritable
    /// output is reported before training starts.
    pub fn create(out: &Path, config: &RunConfig, map: &Map) -> Result<Self, TrainError> {
        Self::create_named(out, map.name(), config, map)
    }

    /// [`RunDir::create`] with `name` in place of the map's (a run over many maps is named
    /// by its distribution; `map.toml` then holds its first evaluation map).
    pub fn create_named(
        out: &Path,
        name: &str,
        config: &RunConfig,
        map: &Map,
    ) -> Result<Self, TrainError> {
        std::fs::create_dir_all(out).map_err(io(out))?;
        let base = format!(
            "{}__{}__{}__{}",
            name,
            config.algo.name(),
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
        Self::open(dir, config, map)
    }

    /// Uses an existing (or new) directory for a run from its start: locks it, clears
    /// what an earlier run left there and writes `config.toml` and `map.toml`.
    pub fn open(dir: PathBuf, config: &RunConfig, map: &Map) -> Result<Self, TrainError> {
        obs_dim_of(config, map)?;
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let lock = DirLock::acquire(&dir)?;
        Self::start_fresh(dir, lock, config, map)
    }

    fn start_fresh(
        dir: PathBuf,
        lock: DirLock,
        config: &RunConfig,
        map: &Map,
    ) -> Result<Self, TrainError> {
        remove_temp_files(&dir)?;
        for name in OUTPUTS {
            remove_if_exists(&dir.join(name))?;
        }
        let w = |name: &str, text: String| -> Result<(), TrainError> {
            let p = dir.join(name);
            write_atomic(&p, text.as_bytes()).map_err(io(&p))
        };
        w(
            CONFIG_FILE,
            format!(
                "# rlpath {} run configuration, complete: `rlpath train --config` reruns it.\n{}",
                env!("CARGO_PKG_VERSION"),
                config.to_toml()
            ),
        )?;
        w(MAP_FILE, map.spec().to_toml())?;
        Ok(Self::with_lock(dir, lock))
    }

    fn with_lock(dir: PathBuf, lock: DirLock) -> Self {
        Self {
            dir,
            episodes: Vec::new(),
            updates: Vec::new(),
            evals: Vec::new(),
            last_checkpoint: None,
            best_written: None,
            error: None,
            _lock: lock,
        }
    }

    /// Keeps what an interrupted run left for resuming (temporary files and an incomplete
    /// summary go; the record files are rewritten from the state when training resumes).
    fn keep_for_resume(dir: PathBuf, lock: DirLock, episode: usize) -> Result<Self, TrainError> {
        remove_temp_files(&dir)?;
        remove_if_exists(&dir.join(SUMMARY_FILE))?;
        let mut rd = Self::with_lock(dir, lock);
        rd.last_checkpoint = Some(episode);
        Ok(rd)
    }

    /// A run of `config` on `map` in `dir` (a comparison's run): when `dir` holds the state
    /// of an interrupted run of the same algorithm and configuration, it is returned to
    /// resume from; otherwise the run starts afresh ([`RunDir::open`]).
    ///
    /// # Errors
    /// Besides those of [`RunDir::open`], a state file that is there but unreadable or
    /// corrupted (it is not silently thrown away).
    pub fn open_or_resume(
        dir: PathBuf,
        config: &RunConfig,
        map: &Map,
    ) -> Result<(Self, Option<TrainState<'static>>), TrainError> {
        obs_dim_of(config, map)?;
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let lock = DirLock::acquire(&dir)?;
        let state = TrainState::load_if_exists(&dir.join(STATE_FILE))?;
        match state {
            Some(st) if st.identity.is_of(config.algo, &config.hash()) => {
                let rd = Self::keep_for_resume(dir, lock, st.episode())?;
                Ok((rd, Some(st)))
            }
            _ => Ok((Self::start_fresh(dir, lock, config, map)?, None)),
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
            return Err(TrainError::io(
                dir,
                std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "not a run directory (no such directory)",
                ),
            ));
        }
        let lock = DirLock::acquire(dir)?;
        let mut config = read_run_config(dir)?;
        let map = read_run_map(dir)?;
        let obs_dim = obs_dim_of(&config, &map)?;
        let finished = finished(dir);
        let state_path = dir.join(STATE_FILE);
        let state = if finished.is_some() {
            None
        } else {
            TrainState::load_if_exists(&state_path)?
        };
        if let Some(st) = &state {
            st.identity.settle(&mut config);
            let hash = config.hash();
            let expected = Expected {
                algo: config.algo,
                config_hash: Some(&hash),
                obs_dim,
                act_dim: 2,
                networks: None,
                episodes: Some(config.episodes),
            };
            st.identity
                .check(RunFile::State, &expected)
                .map_err(|message| TrainError::State {
                    path: state_path.clone(),
                    message,
                })?;
        }
        let rd = match (&finished, &state) {
            (Some(_), _) => Self::with_lock(dir.to_path_buf(), lock),
            (None, Some(st)) => Self::keep_for_resume(dir.to_path_buf(), lock, st.episode())?,
            (None, None) => Self::start_fresh(dir.to_path_buf(), lock, &config, &map)?,
        };
        Ok((
            rd,
            Resume {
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

    fn write_records(&self) -> Result<(), TrainError> {
        write_records(&self.dir, &self.episodes, &self.updates, &self.evals)
    }

    fn checkpoint(&mut self, snapshot: &Snapshot<'_>) -> Result<(), TrainError> {
        self.write_records()?;
        save_checkpoint(&self.dir, &snapshot.state.identity, snapshot.tensors)?;
        if let Some(best) = snapshot.state.best.as_deref() {
            if self.best_written != Some(best.episode) {
                let mut identity = snapshot.state.identity.clone();
                identity.episode = best.episode;
                identity.updates = best.updates;
                save_as(&self.dir, Which::Best, &identity, &best.tensors)?;
                self.best_written = Some(best.episode);
            }
        }
        snapshot.state.save(&self.dir.join(STATE_FILE))?;
        self.last_checkpoint = Some(snapshot.episode);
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

    fn on_checkpoint(&mut self, snapshot: &Snapshot<'_>) {
        let r = self.checkpoint(snapshot);
        self.keep(r);
    }

    fn on_failure(&mut self, _error: &TrainError) {
        let r = self.write_records();
        self.keep(r);
    }

    fn on_end(&mut self, summary: &Summary) {
        let r = self.write_records();
        self.keep(r);
        let p = self.dir.join(SUMMARY_FILE);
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
