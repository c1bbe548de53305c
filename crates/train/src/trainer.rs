//! The one off-policy loop every algorithm runs: collect an episode, store it, update,
//! evaluate; records go to [`Callback`]s.
//!
//! Random streams: every run derives five ChaCha8 streams from its seed (network
//! initialisation, acting, updates, replay sampling, random starts), so the same seed and
//! configuration give the same episodes, bit for bit.
//!
//! Resuming: at every checkpoint the callbacks get the whole [`TrainState`] (agent,
//! replay buffer, streams, counters, records); [`Trainer::resume`] goes on from one, and
//! the run ends exactly as if it had never stopped.

use std::borrow::Cow;
use std::sync::Arc;
use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use rlpath_agents::noise::ColoredNoise;
use rlpath_agents::{Agent, AgentRng, LoadedTensors};
use rlpath_env::{Env, GoalEnv, PathWorld};
use rlpath_map::Map;
use rlpath_replay::{Batch, Episode, HerBuffer, HerConfig};

use crate::algo::Algo;
use crate::callback::{Callback, Checkpoint, RunStart, UpdateInfo};
use crate::config::{RunConfig, Schedule, Warmup};
use crate::error::TrainError;
use crate::eval::{greedy_rollout, Rollout};
use crate::metrics::{convergence, solved_at, FINAL_EPISODES};
use crate::records::{EpisodeRecord, EvalRecord, History, Summary};
use crate::state::{StreamStates, TrainState};

/// The random streams of a run.
pub struct Streams {
    pub init: ChaCha8Rng,
    pub act: AgentRng,
    pub update: AgentRng,
    pub replay: ChaCha8Rng,
    /// Random starts.
    pub explore: ChaCha8Rng,
}

impl Streams {
    pub fn new(seed: u64) -> Self {
        let stream = |k: u64| {
            let mut r = ChaCha8Rng::seed_from_u64(seed);
            r.set_stream(k);
            r
        };
        Self {
            init: stream(0),
            act: stream(1),
            update: stream(2),
            replay: stream(3),
            explore: stream(4),
        }
    }
}

/// Runs updates and keeps their statistics.
#[derive(Default)]
struct UpdateAcc {
    seconds: f64,
    episode_updates: usize,
    episode_loss: f64,
    alpha: Option<f64>,
}

impl UpdateAcc {
    fn start_episode(&mut self) {
        self.episode_updates = 0;
        self.episode_loss = 0.0;
    }

    /// `n` updates, each on a freshly sampled batch, during `episode`.
    fn run(
        &mut self,
        agent: &mut dyn Agent,
        buffer: &HerBuffer,
        batch: &mut Batch,
        rng: &mut Streams,
        n: usize,
        episode: usize,
    ) -> Result<(), TrainError> {
        let t = Instant::now();
        for _ in 0..n {
            buffer.sample(&mut rng.replay, batch)?;
            let s = agent
                .update(batch, &mut rng.update)
                .map_err(|error| TrainError::Diverged { episode, error })?;
            self.episode_loss += s.critic_loss;
            self.alpha = s.alpha.or(self.alpha);
        }
        self.episode_updates += n;
        self.seconds += t.elapsed().as_secs_f64();
        Ok(())
    }

    fn info(&self, updates: u64) -> UpdateInfo {
        UpdateInfo {
            updates,
            updates_per_second: if self.seconds > 0.0 {
                updates as f64 / self.seconds
            } else {
                0.0
            },
            critic_loss: if self.episode_updates > 0 {
                self.episode_loss / self.episode_updates as f64
            } else {
                f64::NAN
            },
            alpha: self.alpha,
            elapsed_seconds: 0.0,
        }
    }
}

/// No grown obstacle reaches strictly inside the goal's tolerance circle.
fn goal_circle_is_free(map: &Map) -> bool {
    let g = map.goal();
    map.grown_obstacles().iter().all(|r| {
        let dx = (r.min.x - g.x).max(0.0).max(g.x - r.max.x);
        let dy = (r.min.y - g.y).max(0.0).max(g.y - r.max.y);
        dx * dx + dy * dy >= map.goal_tolerance() * map.goal_tolerance()
    })
}

/// The first of up to 10000 positions drawn by `draw` that is free, outside the goal's
/// tolerance and passes `also` (`None` when none does: almost no such space).
fn draw_start(
    map: &Map,
    rng: &mut ChaCha8Rng,
    mut draw: impl FnMut(&mut ChaCha8Rng) -> rlpath_map::Point,
    also: impl Fn(rlpath_map::Point) -> bool,
) -> Option<rlpath_map::Point> {
    (0..10_000)
        .map(|_| draw(rng))
        .find(|&p| map.point_free(p) && p.dist(map.goal()) > map.goal_tolerance() && also(p))
}

/// A uniformly random free position of `map` outside the goal's tolerance.
fn random_free_start(map: &Map, rng: &mut ChaCha8Rng) -> Option<rlpath_map::Point> {
    let b = map.bounds();
    let draw = |rng: &mut ChaCha8Rng| {
        rlpath_map::Point::new(
            rng.random_range(b.min.x..=b.max.x),
            rng.random_range(b.min.y..=b.max.y),
        )
    };
    draw_start(map, rng, draw, |_| true)
}

/// A uniformly random free position within `radius` of the goal, outside its tolerance
/// and in its line of sight.
fn near_goal_start(map: &Map, radius: f64, rng: &mut ChaCha8Rng) -> Option<rlpath_map::Point> {
    let g = map.goal();
    let draw = |rng: &mut ChaCha8Rng| {
        // Uniform in the disk: the distance goes as the square root of a uniform draw.
        let (u, theta): (f64, f64) = (rng.random(), rng.random_range(0.0..std::f64::consts::TAU));
        let d = radius * u.sqrt();
        rlpath_map::Point::new(g.x + d * theta.cos(), g.y + d * theta.sin())
    };
    draw_start(map, rng, draw, |p| map.segment_free(p, g))
}

/// What a finished (or stopped) run leaves.
pub struct Outcome {
    pub summary: Summary,
    pub agent: Box<dyn Agent>,
    /// The greedy policy after the last episode.
    pub final_rollout: Rollout,
}

/// Everything one run needs.
pub struct Trainer {
    algo: Algo,
    config: RunConfig,
    map: Arc<Map>,
    optimal_path_length: f64,
}

impl Trainer {
    /// A run of `algo` on `map` (whose exact shortest path is `optimal_path_length`).
    pub fn new(
        algo: Algo,
        config: RunConfig,
        map: Arc<Map>,
        optimal_path_length: f64,
    ) -> Result<Self, TrainError> {
        config.validate()?;
        let config = RunConfig {
            algo: Some(algo),
            ..config
        };
        Ok(Self {
            algo,
            config,
            map,
            optimal_path_length,
        })
    }

    pub fn config(&self) -> &RunConfig {
        &self.config
    }

    pub fn algo(&self) -> Algo {
        self.algo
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

    /// Checks that `state` belongs to this run before anything of it is used.
    fn check_state(
        &self,
        state: &TrainState<'_>,
        obs_dim: usize,
        act_dim: usize,
    ) -> Result<(), TrainError> {
        let cfg = &self.config;
        let bad = |message: String| TrainError::State {
            path: crate::state::STATE_FILE.into(),
            message,
        };
        if state.algo != self.algo.name() {
            return Err(bad(format!(
                "the state is of a `{}` run, this run is `{}`",
                state.algo,
                self.algo.name()
            )));
        }
        if state.config_hash != cfg.hash() {
            return Err(bad(format!(
                "the state was saved under another configuration (hash {}, this one {}): \
                 config.toml changed since",
                state.config_hash,
                cfg.hash()
            )));
        }
        if (state.obs_dim, state.act_dim) != (obs_dim, act_dim) {
            return Err(bad(format!(
                "the state's agent has {} inputs and {} actions, this run's {obs_dim} and \
                 {act_dim}",
                state.obs_dim, state.act_dim
            )));
        }
        if state.episode > cfg.episodes {
            return Err(bad(format!(
                "the state is after episode {}, beyond the run's {} episodes",
                state.episode, cfg.episodes
            )));
        }
        if let Some((name, _, _)) = state
            .agent
            .iter()
            .find(|(_, _, v)| v.iter().any(|x| !x.is_finite()))
        {
            return Err(bad(format!(
                "the state's tensor `{name}` holds NaN or infinite values"
            )));
        }
        state
            .history
            .validate(state.episode)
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

    fn run_from(
        &self,
        state: Option<TrainState<'_>>,
        callbacks: &mut [&mut dyn Callback],
    ) -> Result<Outcome, TrainError> {
        let cfg = &self.config;
        let config_hash = cfg.hash();
        let t0 = Instant::now();
        let mut env = PathWorld::with_observation(
            self.map.clone(),
            cfg.env.clone(),
            cfg.observation.clone(),
        )?;
        let mut eval_env = env.clone();
        let obs_dim = env.obs_dim();
        let observation_dim = env.observation_dim();
        let act_dim = env.action_dim();
        let max_action = env.max_action();
        let mut rng = Streams::new(cfg.seed);
        let mut agent = self.algo.build(cfg, obs_dim, &mut rng.init);
        let her = HerConfig {
            k: if self.algo.her() { cfg.replay.k } else { 0 },
            ..cfg.replay.clone()
        };

        let mut history = History::default();
        let mut env_steps = 0u64;
        let mut acc = UpdateAcc::default();
        let mut utd_credit = 0.0f64;
        let mut wall_before = 0.0f64;
        let mut first = 1;
        let resumed = state.is_some();
        let mut buffer = match state {
            None => HerBuffer::new(
                her,
                observation_dim,
                act_dim,
                env.reward_fn(),
                env.observation_builder().clone(),
            )?,
            Some(st) => {
                self.check_state(&st, obs_dim, act_dim)?;
                let tensors: LoadedTensors = st
                    .agent
                    .into_owned()
                    .into_iter()
                    .map(|(n, shape, v)| (n, (shape, v)))
                    .collect();
                agent
                    .load_tensors(&tensors)
                    .map_err(|e| TrainError::State {
                        path: crate::state::STATE_FILE.into(),
                        message: format!("the state's agent does not fit this run: {e}"),
                    })?;
                let reported = st.history.updates.last().map_or(0, |u| u.updates);
                if agent.updates() != reported {
                    return Err(TrainError::State {
                        path: crate::state::STATE_FILE.into(),
                        message: format!(
                            "the state's agent has made {} updates, its records say {reported}",
                            agent.updates()
                        ),
                    });
                }
                let store = st.replay.into_owned();
                if store.episodes_pushed() != st.episode as u64 {
                    return Err(TrainError::State {
                        path: crate::state::STATE_FILE.into(),
                        message: format!(
                            "the state's replay buffer has received {} episodes, the state is \
                             after episode {}",
                            store.episodes_pushed(),
                            st.episode
                        ),
                    });
                }
                if (store.observation_dim(), store.act_dim()) != (observation_dim, act_dim) {
                    return Err(TrainError::State {
                        path: crate::state::STATE_FILE.into(),
                        message: format!(
                            "the state's replay buffer holds observations of {} and actions \
                             of {}, this run's are {observation_dim} and {act_dim}",
                            store.observation_dim(),
                            store.act_dim()
                        ),
                    });
                }
                rng = st.rng.streams();
                history = st.history.into_owned();
                env_steps = st.env_steps;
                acc.seconds = st.update_seconds;
                acc.alpha = st.alpha;
                utd_credit = st.utd_credit;
                wall_before = st.wall_seconds;
                first = st.episode + 1;
                HerBuffer::from_store(
                    her,
                    store,
                    env.reward_fn(),
                    env.observation_builder().clone(),
                )
                .map_err(|e| TrainError::State {
                    path: crate::state::STATE_FILE.into(),
                    message: format!("the state's replay buffer does not fit this run: {e}"),
                })?
            }
        };
        buffer.set_discount(self.algo.gamma(cfg))?;
        let mut batch = Batch::new(cfg.train.batch_size, obs_dim, act_dim);

        let start = RunStart {
            algo: self.algo.name(),
            map: self.map.name(),
            seed: cfg.seed,
            episodes: cfg.episodes,
            optimal_path_length: self.optimal_path_length,
        };
        for c in callbacks.iter_mut() {
            c.on_start(&start);
            if resumed {
                c.on_resume(&history);
            }
        }

        let mut obs = vec![0.0f32; obs_dim];
        let mut observation = vec![0.0f32; observation_dim];
        let mut a = vec![0.0f32; act_dim];
        let mut action = vec![0.0f64; act_dim];
        // Coloured exploration noise, one sequence per episode; white noise (beta 0) is
        // drawn by the agent itself, as it always was.
        let mut colored = (cfg.train.noise_beta > 0.0)
            .then(|| ColoredNoise::new(cfg.train.noise_beta, act_dim, cfg.env.max_steps as usize));
        let mut eps = vec![0.0f32; act_dim];
        let mut complete = true;
        let mut episodes_done = first - 1;

        let (start_pos, goal_pos) = (self.map.start(), self.map.goal());
        for episode in first..=cfg.episodes {
            let r = (|| -> Result<bool, TrainError> {
                let (near, uniform) = (
                    cfg.train.goal_start_fraction,
                    cfg.train.random_start_fraction,
                );
                let start = if near > 0.0 || uniform > 0.0 {
                    let u = rng.explore.random::<f64>();
                    if u < near {
                        near_goal_start(&self.map, cfg.train.goal_start_radius, &mut rng.explore)
                    } else if u < near + uniform {
                        random_free_start(&self.map, &mut rng.explore)
                    } else {
                        None
                    }
                    .unwrap_or(start_pos)
                } else {
                    start_pos
                };
                let goal = if cfg.train.random_goal_fraction > 0.0
                    && rng.explore.random::<f64>() < cfg.train.random_goal_fraction
                {
                    random_free_start(&self.map, &mut rng.explore).unwrap_or(goal_pos)
                } else {
                    goal_pos
                };
                env.reset_to(start, goal)?;
                env.write_observation(&mut observation);
                let mut ep = Episode::new(env.desired_goal(), &observation, env.achieved_goal());
                let learning = buffer.num_episodes() >= cfg.train.minimal_episodes.max(1);
                let mut ret = 0.0;
                acc.start_episode();
                if let Some(noise) = colored.as_mut() {
                    noise.reset(&mut rng.act);
                }
                let reached = loop {
                    env.write_obs(&mut obs);
                    if !learning && cfg.train.warmup == Warmup::Uniform {
                        for v in a.iter_mut() {
                            *v = rng.act.random_range(-1.0f32..=1.0);
                        }
                    } else if let Some(noise) = colored.as_mut() {
                        noise.next(&mut rng.act, &mut eps);
                        agent.act_with_noise(&obs, &eps, &mut a);
                    } else {
                        agent.act(&obs, true, &mut rng.act, &mut a);
                    }
                    for (o, &v) in action.iter_mut().zip(&a) {
                        *o = f64::from(v) * max_action;
                    }
                    let s = env.step(&action)?;
                    env_steps += 1;
                    ret += s.reward;
                    env.write_observation(&mut observation);
                    ep.push_step(&a, &observation, s.achieved, s.collided);
                    if cfg.train.schedule == Schedule::PerStep && learning {
                        utd_credit += cfg.train.utd_ratio;
                        let n = utd_credit.floor() as usize;
                        utd_credit -= n as f64;
                        acc.run(agent.as_mut(), &buffer, &mut batch, &mut rng, n, episode)?;
                    }
                    if s.done() {
                        break s.terminated;
                    }
                };
                let record = EpisodeRecord {
                    episode,
                    ret,
                    steps: env.steps(),
                    reached,
                    collisions: env.collisions(),
                    path_length: env.path_length(),
                };
                buffer.push_episode(ep)?;
                if cfg.train.schedule == Schedule::PerEpisode
                    && buffer.num_episodes() >= cfg.train.minimal_episodes
                {
                    acc.run(
                        agent.as_mut(),
                        &buffer,
                        &mut batch,
                        &mut rng,
                        cfg.train.n_train,
                        episode,
                    )?;
                }
                let info = UpdateInfo {
                    elapsed_seconds: wall_before + t0.elapsed().as_secs_f64(),
                    ..acc.info(agent.updates())
                };
                let mut stop = false;
                for c in callbacks.iter_mut() {
                    stop |= c.on_episode(&record, &info).is_break();
                }
                history.episodes.push(record);
                history.updates.push(info);
                if episode % cfg.train.eval_every == 0 || episode == cfg.episodes {
                    let r = greedy_rollout(agent.as_mut(), &mut eval_env, &mut rng.act)?;
                    let rec = EvalRecord {
                        episode,
                        success: r.success(),
                        reached: r.reached,
                        path_length: r.path_length,
                        collisions: r.collisions,
                        steps: r.steps,
                        ret: r.ret,
                    };
                    for c in callbacks.iter_mut() {
                        c.on_eval(&rec);
                    }
                    history.evals.push(rec);
                }
                Ok(stop)
            })();
            let stop = match r {
                Ok(stop) => stop,
                Err(e) => {
                    for c in callbacks.iter_mut() {
                        c.on_failure(&e);
                    }
                    return Err(e);
                }
            };
            episodes_done = episode;
            if episode % cfg.train.checkpoint_every == 0 || episode == cfg.episodes || stop {
                let tensors = agent.tensors();
                let state = TrainState {
                    algo: self.algo.name().to_string(),
                    config_hash: config_hash.clone(),
                    obs_dim,
                    act_dim,
                    episode,
                    env_steps,
                    utd_credit,
                    update_seconds: acc.seconds,
                    alpha: acc.alpha,
                    wall_seconds: wall_before + t0.elapsed().as_secs_f64(),
                    rng: StreamStates::of(&rng),
                    agent: Cow::Borrowed(&tensors),
                    history: Cow::Borrowed(&history),
                    replay: Cow::Borrowed(buffer.store()),
                };
                let ck = Checkpoint {
                    agent: agent.as_ref(),
                    episode,
                    tensors: &tensors,
                    state: &state,
                };
                for c in callbacks.iter_mut() {
                    c.on_checkpoint(&ck);
                }
            }
            if stop {
                complete = episode == cfg.episodes;
                break;
            }
        }

        let final_rollout = greedy_rollout(agent.as_mut(), &mut eval_env, &mut rng.act)?;
        let returns = history.returns();
        let conv = convergence(&returns);
        let wall_seconds = wall_before + t0.elapsed().as_secs_f64();
        let tail = &returns[returns.len().saturating_sub(FINAL_EPISODES)..];
        let solved_at = solved_at(&history.eval_successes());
        let summary = Summary {
            algo: self.algo.name().to_string(),
            map: self.map.name().to_string(),
            seed: cfg.seed,
            episodes: episodes_done,
            complete,
            env_steps,
            updates: agent.updates(),
            wall_seconds,
            updates_per_second: acc.info(agent.updates()).updates_per_second,
            solved_at,
            seconds_to_solve: solved_at.and_then(|e| {
                history
                    .updates
                    .get(e.wrapping_sub(1))
                    .map(|u| u.elapsed_seconds)
            }),
            convergence_start: conv.convergence_start,
            eventual_convergence: conv.eventual_convergence,
            final_success: final_rollout.success(),
            final_path_length: final_rollout.path_length,
            optimal_path_length: self.optimal_path_length,
            path_length_over_optimal: final_rollout
                .success()
                .then(|| final_rollout.path_length / self.optimal_path_length),
            optimal_to_goal_region: goal_circle_is_free(&self.map)
                .then(|| (self.optimal_path_length - self.map.goal_tolerance()).max(0.0)),
            final_return_mean: if tail.is_empty() {
                f64::NAN
            } else {
                tail.iter().sum::<f64>() / tail.len() as f64
            },
            config_hash,
            rlpath_version: env!("CARGO_PKG_VERSION").to_string(),
            error: None,
        };
        for c in callbacks.iter_mut() {
            c.on_end(&summary);
        }
        Ok(Outcome {
            summary,
            agent,
            final_rollout,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rlpath_map::{MapSpec, ObstacleSpec, Point};

    fn map(obstacles: Vec<ObstacleSpec>) -> Map {
        Map::new(MapSpec {
            name: "t".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.0, 1.0],
            goal: [5.0, 5.0],
            goal_tolerance: 0.5,
            obstacles,
        })
        .expect("valid map")
    }

    #[test]
    fn near_goal_starts_are_free_close_in_sight_and_spread_over_the_disk() {
        // A wall just left of the goal: the disk's left part is out of sight.
        let m = map(vec![ObstacleSpec {
            min: [3.5, 2.0],
            max: [4.0, 8.0],
        }]);
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let starts: Vec<Point> = (0..2000)
            .map(|_| near_goal_start(&m, 3.0, &mut rng).expect("a start exists"))
            .collect();
        for p in &starts {
            let d = p.dist(m.goal());
            assert!(d <= 3.0 + 1e-9 && d > 0.5, "{p:?} at {d}");
            assert!(m.point_free(*p) && m.segment_free(*p, m.goal()), "{p:?}");
            assert!(p.x > 3.5, "{p:?} is behind the wall");
        }
        // Uniform over the area: about half the starts lie beyond 3 / sqrt(2) from the goal.
        let far = starts
            .iter()
            .filter(|p| p.dist(m.goal()) > 3.0 / 2f64.sqrt())
            .count();
        assert!(
            (800..1200).contains(&far),
            "{far} of 2000 in the outer half"
        );
        // Nowhere to start inside the goal's own tolerance.
        assert_eq!(near_goal_start(&m, 0.4, &mut rng), None);
    }
}
