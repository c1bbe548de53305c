//! The restore step: a fresh session for a new run, or one restored from a [`TrainState`]
//! after checking that the state is this run's, whole and consistent.

use std::time::Instant;

use rlpath_agents::tensors::network_shapes;
use rlpath_core::{Batch, TensorMap};
use rlpath_env::{optimal_steps, Env, GoalEnv, PathWorld};
use rlpath_replay::HerBuffer;
use rlpath_worlds::{Curriculum, GoalDistance};

use super::collect::Acting;
use super::learn::Learner;
use super::{Session, Trainer};
use crate::error::TrainError;
use crate::files::STATE_FILE;
use crate::identity::{check_finite, check_tensor_names, Expected, RunFile};
use crate::learner::{build_agent, discount};
use crate::records::History;
use crate::state::{BestPolicy, TrainState};
use crate::streams::Streams;

fn bad(message: String) -> TrainError {
    TrainError::State {
        path: STATE_FILE.into(),
        message,
    }
}

impl<'t> Session<'t> {
    /// A session of `trainer`'s run: from its first episode, or from `state`.
    pub(super) fn restore(
        trainer: &'t Trainer,
        state: Option<TrainState<'_>>,
    ) -> Result<Self, TrainError> {
        let cfg = &trainer.config;
        let t0 = Instant::now();
        let env = PathWorld::with_observation(
            trainer.map.clone(),
            cfg.env.clone(),
            cfg.observation.clone(),
        )?;
        let mut env = env;
        let limit = cfg
            .env
            .max_steps
            .limit(trainer.optimal_path_length, env.max_action());
        env.set_step_limit(limit);
        let eval_env = env.clone();
        let (obs_dim, observation_dim, act_dim) =
            (env.obs_dim(), env.observation_dim(), env.action_dim());
        let mut rng = Streams::new(cfg.seed);
        // `gamma = "auto"` follows the run's one map (its optimal number of steps, as the
        // step limit counts them); over many maps it is its floor.
        let map_steps = trainer
            .worlds
            .is_none()
            .then(|| optimal_steps(trainer.optimal_path_length, env.max_action()));
        let mut agent = build_agent(cfg, obs_dim, map_steps, &mut rng.init);
        agent.set_threads(trainer.threads);
        let buffer = HerBuffer::new(
            cfg.replay_for_algo(),
            discount(cfg, map_steps),
            observation_dim,
            act_dim,
            env.reward_fn(),
            env.observation_builder().clone(),
        )?;
        let curriculum = cfg.train.start_curriculum();
        let field = (trainer.worlds.is_none()
            && (cfg.train.shaping.is_some() || curriculum.is_some()))
        .then(|| GoalDistance::new(&trainer.map, trainer.map.goal()));
        let mut session = Session {
            config: cfg,
            config_hash: cfg.hash(),
            map: &trainer.map,
            optimal: trainer.optimal_path_length,
            worlds: trainer.worlds.clone(),
            starts: cfg.train.starts(),
            curriculum: curriculum.map(|c| {
                let path = field
                    .as_ref()
                    .and_then(|f| f.path_from(trainer.map.start()));
                Curriculum::new(c).with_path(path.as_deref().unwrap_or_default())
            }),
            field,
            buffer,
            batch: Batch::new(cfg.train.batch_size, obs_dim, act_dim),
            acting: Acting::new(
                obs_dim,
                observation_dim,
                act_dim,
                cfg.train.noise_beta,
                cfg.env.max_steps.initial(),
            ),
            env,
            eval_env,
            obs_dim,
            act_dim,
            agent,
            rng,
            history: History::default(),
            env_steps: 0,
            learner: Learner::default(),
            wall_before: 0.0,
            t0,
            first: 1,
            best: None,
        };
        if let Some(st) = state {
            session.resume_from(st)?;
        }
        Ok(session)
    }

    /// Takes over everything of `st` after checking it: the agent's tensors, the replay
    /// buffer, the random streams, the records and counters.
    fn resume_from(&mut self, st: TrainState<'_>) -> Result<(), TrainError> {
        let built = self.agent.tensors();
        self.check_state(&st, &network_shapes(&built))?;
        let given = st.agent.len();
        let tensors: TensorMap = st.agent.into_owned().into_iter().collect();
        if tensors.len() != given {
            return Err(bad(format!(
                "the state holds {given} tensors but only {} names: a name is given twice",
                tensors.len()
            )));
        }
        check_tensor_names(RunFile::State, &tensors, &built).map_err(bad)?;
        self.agent
            .load_tensors(&tensors)
            .map_err(|e| bad(format!("the state's agent does not fit this run: {e}")))?;
        let updates = self.agent.updates();
        let reported = st.history.updates.last().map_or(0, |u| u.updates);
        if updates != reported || updates != st.identity.updates {
            return Err(bad(format!(
                "the state's agent has made {updates} updates, its records say {reported} and \
                 its identity {}",
                st.identity.updates
            )));
        }
        let store = st.replay.into_owned();
        if store.episodes_pushed() != st.identity.episode as u64 {
            return Err(bad(format!(
                "the state's replay buffer has received {} episodes, the state is after \
                 episode {}",
                store.episodes_pushed(),
                st.identity.episode
            )));
        }
        let dims = (self.buffer.observation_dim(), self.act_dim);
        if (store.observation_dim(), store.act_dim()) != dims {
            return Err(bad(format!(
                "the state's replay buffer holds observations of {} and actions of {}, this \
                 run's are {} and {}",
                store.observation_dim(),
                store.act_dim(),
                dims.0,
                dims.1
            )));
        }
        self.buffer = HerBuffer::from_store(
            self.buffer.config().clone(),
            self.buffer.discount(),
            store,
            self.env.reward_fn(),
            self.env.observation_builder().clone(),
        )
        .map_err(|e| {
            bad(format!(
                "the state's replay buffer does not fit this run: {e}"
            ))
        })?;
        self.buffer
            .restore_priorities(st.priorities)
            .map_err(|e| bad(format!("the state's replay priorities: {e}")))?;
        self.curriculum = match (self.curriculum.take(), st.curriculum) {
            (None, None) => None,
            (Some(c), Some(s)) => Some(c.restored(s).map_err(|e| {
                bad(format!(
                    "the state's curriculum: `{}` is {}",
                    e.field, e.reason
                ))
            })?),
            (Some(_), None) => {
                return Err(bad("the state has no curriculum, this run has one".into()))
            }
            (None, Some(_)) => {
                return Err(bad("the state has a curriculum, this run has none".into()))
            }
        };
        self.best = match st.best {
            Some(b) => Some(self.checked_best(b.into_owned(), &built, st.identity.episode)?),
            None => None,
        };
        self.rng = st.rng.streams();
        self.history = st.history.into_owned();
        self.env_steps = st.env_steps;
        self.learner.seconds = st.update_seconds;
        self.learner.alpha = st.alpha;
        self.learner.utd_credit = st.utd_credit;
        self.wall_before = st.wall_seconds;
        self.first = st.identity.episode + 1;
        Ok(())
    }

    /// The state's best policy, checked: its tensors are the agent's (names and finite
    /// values), from an evaluation at or before the state's `episode`.
    fn checked_best(
        &self,
        best: BestPolicy,
        built: &[rlpath_core::Tensor],
        episode: usize,
    ) -> Result<BestPolicy, TrainError> {
        check_finite(RunFile::State, &best.tensors).map_err(bad)?;
        let tensors: TensorMap = best.tensors.iter().cloned().collect();
        check_tensor_names(RunFile::State, &tensors, built)
            .map_err(|m| bad(format!("its best policy: {m}")))?;
        if best.episode > episode || !(best.spl > 0.0 && best.spl <= 1.0) {
            return Err(bad(format!(
                "its best policy is of episode {} with SPL {}, the state is after episode \
                 {episode}",
                best.episode, best.spl
            )));
        }
        Ok(best)
    }

    /// Checks that `state` belongs to this run, whose agent builds `networks`, before
    /// anything of it is used: its identity, then its contents.
    fn check_state(
        &self,
        state: &TrainState<'_>,
        networks: &std::collections::BTreeMap<String, Vec<usize>>,
    ) -> Result<(), TrainError> {
        let expected = Expected::run(
            self.config,
            &self.config_hash,
            self.obs_dim,
            self.act_dim,
            networks,
        );
        state
            .identity
            .check(RunFile::State, &expected)
            .map_err(bad)?;
        check_finite(RunFile::State, &state.agent).map_err(bad)?;
        state
            .history
            .validate(state.identity.episode)
            .map_err(|e| bad(format!("inconsistent records: {e}")))?;
        let steps: u64 = state
            .history
            .episodes
            .iter()
            .map(|e| u64::from(e.steps))
            .sum();
        if state.env_steps != steps {
            return Err(bad(format!(
                "the state counts {} environment steps, its episode records {steps}",
                state.env_steps
            )));
        }
        let counts = [state.utd_credit, state.update_seconds, state.wall_seconds];
        if !counts.iter().all(|v| v.is_finite() && *v >= 0.0) || state.utd_credit >= 1.0 {
            return Err(bad(format!(
                "impossible counters (update credit {}, update seconds {}, wall seconds {})",
                state.utd_credit, state.update_seconds, state.wall_seconds
            )));
        }
        Ok(())
    }
}
