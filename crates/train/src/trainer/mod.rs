//! The one off-policy loop every algorithm runs, in named steps, shaped as
//! Stable-Baselines3's off-policy loop is (`collect_rollouts` apart from `train`):
//!
//! 1. **restore** ([`restore`]): a fresh session, or one restored from a [`TrainState`];
//! 2. **collect** ([`collect`]): one training episode into the replay buffer (with the
//!    updates the `per_step` schedule owes between its steps);
//! 3. **learn** ([`learn`]): the `per_episode` schedule's updates;
//! 4. **evaluate**: the greedy policy from the map's start, every `eval_every` episodes;
//! 5. **checkpoint**: a [`Snapshot`] for the callbacks, every `checkpoint_every` episodes
//!    and at the end;
//! 6. **summarise** ([`summarise`]): the final greedy episode and the [`Summary`].
//!
//! Records go to [`Callback`]s; the trainer knows none of them.
//!
//! Random streams: every run derives five ChaCha8 streams from its seed
//! ([`crate::Streams`]), so the same seed and configuration give the same episodes, bit
//! for bit. Resuming: at every checkpoint the callbacks get the whole [`TrainState`];
//! [`Trainer::resume`] goes on from one, and the run ends exactly as if it had never
//! stopped.

mod collect;
mod evaluate;
mod learn;
mod restore;
mod summarise;

use std::borrow::Cow;
use std::sync::Arc;
use std::time::Instant;

use rlpath_agents::Agent;
use rlpath_core::Batch;
use rlpath_env::{PathWorld, StartGoalDistribution};
use rlpath_map::Map;
use rlpath_replay::HerBuffer;
use rlpath_worlds::{Curriculum, GoalDistance, MapDistribution, MapsConfig};

use crate::callback::{Callback, RunStart, Snapshot};
use crate::config::{RunConfig, Schedule};
use crate::error::TrainError;
use crate::eval::Rollout;
use crate::identity::RunIdentity;
use crate::records::{EvalRecord, History, Summary, UpdateInfo};
use crate::state::{BestPolicy, TrainState};
use crate::streams::{StreamStates, Streams};

use collect::Acting;
use learn::Learner;

/// What a finished (or stopped) run leaves.
pub struct Outcome {
    pub summary: Summary,
    pub agent: Box<dyn Agent>,
    /// The greedy policy after the last episode.
    pub final_rollout: Rollout,
    /// Its path after shortcut smoothing ([`rlpath_map::shortcut_path`]), where the
    /// summary has `final_shortcut_length`: a success on one static map.
    pub final_shortcut: Option<Vec<rlpath_map::Point>>,
}

/// Everything one run needs: its configuration (with its algorithm) and its map, or the
/// distribution of maps its `[maps]` section describes.
pub struct Trainer {
    config: RunConfig,
    /// The map (of a run over many maps: its first evaluation map, which the
    /// environments are built on).
    map: Arc<Map>,
    /// The exact shortest path's length on `map` (over many maps: the mean over the
    /// evaluation episodes).
    optimal_path_length: f64,
    worlds: Option<MapDistribution>,
    /// Threads an update may use ([`Trainer::with_threads`]).
    threads: usize,
}

/// A run in progress: what the steps change from one episode to the next.
struct Session<'t> {
    config: &'t RunConfig,
    config_hash: String,
    map: &'t Map,
    /// The exact shortest path's length on `map`.
    optimal: f64,
    /// A run over many maps: where its episodes come from (drawn with `rng.explore`).
    worlds: Option<MapDistribution>,
    starts: StartGoalDistribution,
    /// One map with shaping or a curriculum: the exact distance to its goal everywhere.
    field: Option<GoalDistance<'t>>,
    curriculum: Option<Curriculum>,
    env: PathWorld,
    eval_env: PathWorld,
    obs_dim: usize,
    act_dim: usize,
    agent: Box<dyn Agent>,
    buffer: HerBuffer,
    batch: Batch,
    rng: Streams,
    history: History,
    env_steps: u64,
    learner: Learner,
    acting: Acting,
    /// Wall time before this process took the run over (a resumed run's earlier part).
    wall_before: f64,
    t0: Instant,
    /// The first episode this process trains.
    first: usize,
    /// The best evaluated policy so far.
    best: Option<BestPolicy>,
}

impl Session<'_> {
    /// Wall seconds of the run so far, across resumes.
    fn elapsed(&self) -> f64 {
        self.wall_before + self.t0.elapsed().as_secs_f64()
    }

    /// The learn step: the `per_episode` schedule's `n_train` updates once enough
    /// episodes are stored (the `per_step` schedule learned while collecting).
    fn learn_after_episode(&mut self, episode: usize) -> Result<UpdateInfo, TrainError> {
        let t = &self.config.train;
        if t.schedule == Schedule::PerEpisode && self.buffer.num_episodes() >= t.minimal_episodes {
            self.learner.learn(
                self.agent.as_mut(),
                &mut self.buffer,
                &mut self.batch,
                &mut self.rng,
                t.n_train,
                episode,
            )?;
        }
        Ok(UpdateInfo {
            elapsed_seconds: self.elapsed(),
            ..self.learner.info(self.agent.updates())
        })
    }

    /// One training episode: collect, learn, report, evaluate when due. `Ok(true)` when a
    /// callback asked to stop.
    fn train_episode(
        &mut self,
        episode: usize,
        callbacks: &mut [&mut dyn Callback],
    ) -> Result<bool, TrainError> {
        let progress = (episode - 1) as f64 / self.config.episodes.max(1) as f64;
        self.agent.set_progress(progress);
        let record = self.collect_episode(episode)?;
        let info = self.learn_after_episode(episode)?;
        let mut stop = false;
        for c in callbacks.iter_mut() {
            stop |= c.on_episode(&record, &info).is_break();
        }
        self.history.episodes.push(record);
        self.history.updates.push(info);
        let t = &self.config.train;
        if episode.is_multiple_of(t.eval_every) || episode == self.config.episodes {
            let rec = self.evaluate(episode)?.record;
            for c in callbacks.iter_mut() {
                c.on_eval(&rec);
            }
            self.note_best(&rec);
            self.history.evals.push(rec);
        }
        Ok(stop)
    }

    /// Keeps the agent as the best policy when the evaluation `rec` (just made of it) beat
    /// every one before: a higher SPL, so on one map a success with a shorter path.
    fn note_best(&mut self, rec: &EvalRecord) {
        let better = rec.spl > 0.0 && self.best.as_ref().is_none_or(|b| rec.spl > b.spl);
        if better {
            self.best = Some(BestPolicy {
                episode: rec.episode,
                updates: self.agent.updates(),
                spl: rec.spl,
                path_length: rec.path_length,
                tensors: self.agent.tensors(),
            });
        }
    }

    /// The checkpoint step: the agent and the whole training state after `episode`
    /// episodes, handed to every callback.
    fn checkpoint(&self, episode: usize, callbacks: &mut [&mut dyn Callback]) {
        let tensors = self.agent.tensors();
        let identity = RunIdentity::of(
            self.config,
            self.obs_dim,
            self.act_dim,
            &tensors,
            episode,
            self.agent.updates(),
        );
        let state = TrainState {
            identity,
            env_steps: self.env_steps,
            utd_credit: self.learner.utd_credit,
            update_seconds: self.learner.seconds,
            alpha: self.learner.alpha,
            wall_seconds: self.elapsed(),
            rng: StreamStates::of(&self.rng),
            agent: Cow::Borrowed(&tensors),
            history: Cow::Borrowed(&self.history),
            replay: Cow::Borrowed(self.buffer.store()),
            priorities: self.buffer.priority_state(),
            curriculum: self.curriculum.as_ref().map(|c| c.state().clone()),
            best: self.best.as_ref().map(Cow::Borrowed),
        };
        let snapshot = Snapshot {
            agent: self.agent.as_ref(),
            episode,
            tensors: &tensors,
            state: &state,
        };
        for c in callbacks.iter_mut() {
            c.on_checkpoint(&snapshot);
        }
    }
}

impl Trainer {
    /// A run of `config` (its algorithm included) on `map`, whose exact shortest path is
    /// `optimal_path_length`.
    ///
    /// # Errors
    /// An invalid configuration, or one with a `[maps]` section (see
    /// [`Trainer::over_maps`]).
    pub fn new(
        config: RunConfig,
        map: Arc<Map>,
        optimal_path_length: f64,
    ) -> Result<Self, TrainError> {
        config.validate()?;
        if config.maps.is_some() {
            return Err(TrainError::Config(crate::ConfigError::invalid(
                "maps",
                "a run over many maps takes no map of its own (give no --map)",
            )));
        }
        Ok(Self {
            config,
            map,
            optimal_path_length,
            worlds: None,
            threads: 1,
        })
    }

    /// A run over the maps of `config`'s `[maps]` section: each training episode on a
    /// map drawn from them, each evaluation on the same fixed episodes.
    ///
    /// # Errors
    /// An invalid configuration or none of `[maps]`; maps that cannot be loaded or
    /// generated; a position observation (which scales by the world's size) on maps of
    /// different sizes.
    pub fn over_maps(config: RunConfig) -> Result<Self, TrainError> {
        config.validate()?;
        let Some(maps) = config.maps.as_ref() else {
            return Err(TrainError::Config(crate::ConfigError::invalid(
                "maps",
                "missing: give a map, or a [maps] section to train over many",
            )));
        };
        let worlds = MapDistribution::new(maps)?;
        if !config.observation.is_transferable() && worlds.one_size().is_none() {
            return Err(TrainError::Config(crate::ConfigError::invalid(
                "observation.kind",
                "these maps differ in size, and this observation scales positions by the \
                 world's size: use kind = \"ego\", which does not",
            )));
        }
        let set = worlds.eval_set();
        let Some(first) = set.first() else {
            return Err(TrainError::Config(crate::ConfigError::invalid(
                "maps.eval_episodes",
                "no evaluation episode",
            )));
        };
        let map = first.map.clone();
        let optimal = set.iter().map(|e| e.optimal_length).sum::<f64>() / set.len() as f64;
        Ok(Self {
            config,
            map,
            optimal_path_length: optimal,
            worlds: Some(worlds),
            threads: 1,
        })
    }

    /// Lets each gradient update use up to `threads` threads (1 by default): the two
    /// critics' passes, the actor's two samples, each layer's two backward products side
    /// by side (`Agent::set_threads`). Every result is the same bit
    /// for bit whatever the count (so it is no part of the configuration); the run takes
    /// less time when the second thread has a core of its own.
    pub fn with_threads(mut self, threads: usize) -> Self {
        self.threads = threads.max(1);
        self
    }

    /// Threads an update may use.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// The `[maps]` section, for a run over many maps.
    pub fn maps(&self) -> Option<&MapsConfig> {
        self.worlds.as_ref().map(MapDistribution::config)
    }

    /// The run's map (over many maps, the first evaluation map).
    pub fn map(&self) -> &Arc<Map> {
        &self.map
    }

    /// A name for the run's maps: the map's, or the distribution's (`rooms`, `sparse+maze`).
    pub fn map_name(&self) -> String {
        self.worlds
            .as_ref()
            .map_or_else(|| self.map.name().to_string(), MapDistribution::name)
    }

    /// The exact shortest path's length (over many maps, the evaluation episodes' mean).
    pub fn optimal_path_length(&self) -> f64 {
        self.optimal_path_length
    }

    pub fn config(&self) -> &RunConfig {
        &self.config
    }

    /// Trains, handing records to `callbacks`; returns the summary and the agent.
    pub fn run(&self, callbacks: &mut [&mut dyn Callback]) -> Result<Outcome, TrainError> {
        self.run_from(None, callbacks)
    }

    /// Goes on from a saved [`TrainState`] (made by this algorithm, configuration and
    /// map) as if the run had never stopped: the episodes after it, the records and the
    /// summary are those of an uninterrupted run, bit for bit, except wall times.
    /// Callbacks get [`Callback::on_resume`] with the records up to the state.
    ///
    /// # Errors
    /// [`TrainError::State`] when the state is not this run's or is inconsistent (the
    /// message says what differs); the errors of [`Trainer::run`].
    pub fn resume(
        &self,
        state: TrainState<'_>,
        callbacks: &mut [&mut dyn Callback],
    ) -> Result<Outcome, TrainError> {
        self.run_from(Some(state), callbacks)
    }

    fn run_from(
        &self,
        state: Option<TrainState<'_>>,
        callbacks: &mut [&mut dyn Callback],
    ) -> Result<Outcome, TrainError> {
        let cfg = &self.config;
        let resumed = state.is_some();
        let mut s = Session::restore(self, state)?;
        let map_name = self.map_name();
        let start = RunStart {
            algo: cfg.algo.name(),
            map: &map_name,
            seed: cfg.seed,
            episodes: cfg.episodes,
            optimal_path_length: self.optimal_path_length,
        };
        for c in callbacks.iter_mut() {
            c.on_start(&start);
            if resumed {
                c.on_resume(&s.history);
            }
        }
        let mut complete = true;
        let mut episodes_done = s.first - 1;
        for episode in s.first..=cfg.episodes {
            let stop = match s.train_episode(episode, callbacks) {
                Ok(stop) => stop,
                Err(e) => {
                    for c in callbacks.iter_mut() {
                        c.on_failure(&e);
                    }
                    return Err(e);
                }
            };
            episodes_done = episode;
            if episode.is_multiple_of(cfg.train.checkpoint_every) || episode == cfg.episodes || stop
            {
                s.checkpoint(episode, callbacks);
            }
            if stop {
                complete = episode == cfg.episodes;
                break;
            }
        }
        let (summary, final_rollout, final_shortcut) =
            s.summarise(self, episodes_done, complete)?;
        for c in callbacks.iter_mut() {
            c.on_end(&summary);
        }
        Ok(Outcome {
            summary,
            agent: s.agent,
            final_rollout,
            final_shortcut,
        })
    }
}
