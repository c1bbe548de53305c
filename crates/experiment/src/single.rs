//! One training run as `rlpath train` makes it (and `rlpath.train` from Python): a new run
//! directory from a resolved configuration and a map (or the configuration's `[maps]`
//! section), or an interrupted run resumed from its directory.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rlpath_map::Map;
use rlpath_planners::{load_validated_map, validate_reachable, Plan};
use rlpath_train::{
    Algo, Callback, Outcome, RunConfig, RunDir, Summary, TrainError, TrainState, Trainer,
};

use crate::error::ExperimentError;

/// A run directory with the trainer and (resumed) state that fill it.
pub struct SingleRun {
    pub rundir: RunDir,
    pub trainer: Trainer,
    /// The state to go on from (a resumed run with a checkpoint), else `None`.
    pub state: Option<TrainState<'static>>,
    /// The run's map (a run over many maps: its first evaluation map).
    pub map: Arc<Map>,
    /// The exact shortest path on `map`.
    pub optimal: Plan,
    pub algo: Algo,
}

/// What [`SingleRun::resume`] found.
pub enum Resumed {
    /// The run had finished: its summary, nothing to do.
    Complete(Box<Summary>),
    /// The run, ready to go on (`state` is `None` when it never reached a checkpoint and
    /// starts again from its first episode).
    Ready(Box<SingleRun>),
}

impl SingleRun {
    /// A new run of `config` on the map file `map` (TOML or MovingAI `.map`), or over the
    /// maps of the configuration's `[maps]` section (then `map` must be `None`), in a new
    /// directory under `out`.
    ///
    /// # Errors
    /// A usage error for a missing or superfluous map; the map's own errors (file, line,
    /// field; an unreachable goal); a directory that cannot be made under `out`.
    pub fn new(config: RunConfig, map: Option<&Path>, out: &Path) -> Result<Self, ExperimentError> {
        let algo = config.algo;
        let dir_error = |source: TrainError| ExperimentError::RunDir {
            out: out.to_path_buf(),
            source: Box::new(source),
        };
        if config.maps.is_some() {
            if map.is_some() {
                return Err(ExperimentError::Usage(
                    "a map is not for a configuration with a [maps] section, which trains \
                     over many maps (leave out the map, or the section)"
                        .into(),
                ));
            }
            let trainer = Trainer::over_maps(config)?;
            let map = trainer.map().clone();
            let optimal = validate_reachable(&map)?;
            let rundir = RunDir::create_named(out, &trainer.map_name(), trainer.config(), &map)
                .map_err(dir_error)?;
            return Ok(Self {
                rundir,
                trainer,
                state: None,
                map,
                optimal,
                algo,
            });
        }
        let Some(map_path) = map else {
            return Err(ExperimentError::Usage(
                "a map is required (unless the configuration's [maps] section trains over \
                 many maps)"
                    .into(),
            ));
        };
        let (map, optimal) = load_validated_map(map_path)?;
        let map = Arc::new(map);
        // Before any training: an unwritable `out` fails here.
        let rundir = RunDir::create(out, &config, &map).map_err(dir_error)?;
        let trainer = Trainer::new(config, map.clone(), optimal.length)?;
        Ok(Self {
            rundir,
            trainer,
            state: None,
            map,
            optimal,
            algo,
        })
    }

    /// The interrupted run in `dir`, from its last checkpoint, with its own configuration
    /// and map; a complete run is reported as such.
    ///
    /// # Errors
    /// `dir` is not a run directory, or its files are damaged (the file named).
    pub fn resume(dir: &Path) -> Result<Resumed, ExperimentError> {
        let (rundir, resume) = RunDir::resume(dir)?;
        if let Some(s) = resume.finished {
            return Ok(Resumed::Complete(Box::new(s)));
        }
        let optimal = validate_reachable(&resume.map)?;
        let map = Arc::new(resume.map);
        let algo = resume.config.algo;
        let trainer = if resume.config.maps.is_some() {
            Trainer::over_maps(resume.config)?
        } else {
            Trainer::new(resume.config, map.clone(), optimal.length)?
        };
        Ok(Resumed::Ready(Box::new(Self {
            rundir,
            trainer,
            state: resume.state,
            map,
            optimal,
            algo,
        })))
    }

    /// The run directory's path.
    pub fn dir(&self) -> PathBuf {
        self.rundir.path().to_path_buf()
    }

    /// Trains the run (from its state when resumed) with `threads` threads per update,
    /// handing every record to its run directory first, then to `others` in order.
    pub fn train(self, threads: usize, others: &mut [&mut dyn Callback]) -> Trained {
        let SingleRun {
            mut rundir,
            trainer,
            state,
            map,
            optimal,
            algo,
        } = self;
        let trainer = trainer.with_threads(threads);
        let over_maps = trainer.maps().is_some();
        let outcome = {
            let mut callbacks: Vec<&mut dyn Callback> = Vec::with_capacity(1 + others.len());
            callbacks.push(&mut rundir);
            for c in others.iter_mut() {
                callbacks.push(&mut **c);
            }
            match state {
                Some(st) => trainer.resume(st, &mut callbacks),
                None => trainer.run(&mut callbacks),
            }
        };
        Trained {
            rundir,
            map,
            optimal,
            algo,
            over_maps,
            outcome,
        }
    }
}

/// A run after [`SingleRun::train`]: its directory (whose `take_error` says whether every
/// file was written), map, exact path and the trainer's result.
pub struct Trained {
    pub rundir: RunDir,
    pub map: Arc<Map>,
    pub optimal: Plan,
    pub algo: Algo,
    /// The run trained over many maps (its evaluations are rates).
    pub over_maps: bool,
    pub outcome: Result<Outcome, TrainError>,
}
