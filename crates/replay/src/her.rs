//! [`HerBuffer`]: hindsight experience replay over whole episodes, relabelling at sample
//! time (Andrychowicz et al. 2017, "Hindsight Experience Replay", arXiv:1707.01495;
//! sampling as Stable-Baselines3's `HerReplayBuffer`).
//!
//! One sample:
//! 1. a transition `(e, t)` uniform over *all stored transitions* (so long episodes are
//!    drawn in proportion to their length);
//! 2. with probability `1 - 1/(k+1)` the goal `g` is replaced by an achieved goal chosen
//!    by the [`GoalStrategy`], else `g` is the episode's desired goal;
//! 3. `obs = [o_t, scaled(g)]`, `next_obs = [o_{t+1}, scaled(g)]`, `action = a_t`,
//!    `reward = reward(ag_{t+1}, g, collided_t)` and `terminated = reached(ag_{t+1}, g)`,
//!    both from the environment's pure [`RewardFn`], never a copy of its logic; an episode
//!    stored with shaping potentials adds `gamma * phi_{t+1} - phi_t` to the reward, for
//!    any goal (the potential is of the state alone, so the shaping is potential-based
//!    for every relabelled goal too and keeps each goal's optimal policy).
//!
//! Achieved goals are stored as `f64`, so with the real goal the recomputed reward is the
//! one the environment gave, bit for bit.
//!
//! A batch is drawn in chunks of 32 rows: first every random choice of the chunk's rows,
//! one row after another (the same draws in the same order as sampling row by row, so the
//! same batch), then the rows' reads, with their cache lines asked for ahead. The episodes
//! lie scattered in memory; so the reads' cache misses overlap instead of waiting on each
//! other (2.7 x faster in `cargo bench -p rlpath-bench --bench her_sample`).

use rand::Rng;
use rlpath_env::{Dihedral, ObservationBuilder, RewardFn};
use rlpath_map::Point;

use crate::episode::{Episode, StoredEpisode};
use crate::error::{Error, ErrorKind};
use crate::her_config::Symmetry;
pub use crate::her_config::{Capacity, GoalStrategy, HerConfig};
use crate::priority::{Priorities, PriorityState};
use crate::store::EpisodeStore;
use rlpath_core::Batch;

/// Where the goal of one sampled transition came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GoalSource {
    /// The episode's own desired goal (not relabelled).
    Desired,
    /// Achieved goal `ag_index` of the episode with id `episode_id` (relabelled).
    Achieved { episode_id: u64, index: usize },
}

/// What one row of a sampled batch is made of (for tests, logging and debugging).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HerSample {
    /// Id of the episode the transition comes from (see [`StoredEpisode::id`]).
    pub episode_id: u64,
    /// Step `t` of that episode (`0..T`).
    pub step: usize,
    /// The goal written into `obs` and `next_obs`.
    pub goal: Point,
    /// Where `goal` came from.
    pub goal_source: GoalSource,
    /// `reward(ag_{t+1}, goal, collided_t)` in full precision (the batch holds it as `f32`).
    pub reward: f64,
    /// `reached(ag_{t+1}, goal)`.
    pub terminated: bool,
}

/// Rows of a batch whose random choices are made before their data is read (see
/// `HerBuffer::sample_into`).
const CHUNK: usize = 32;

/// The random choices of one sampled row.
#[derive(Clone, Copy, Debug, Default)]
struct Pick {
    /// Stored episode index and step of the transition.
    e: usize,
    t: usize,
    /// The relabelled goal's stored episode and achieved-goal index; `None` for the
    /// episode's desired goal.
    goal: Option<(usize, usize)>,
    /// The symmetry's image (`Dihedral::from_index`; 0 without the symmetry).
    image: u8,
}

/// Hindsight experience replay buffer of whole episodes.
#[derive(Clone, Debug)]
pub struct HerBuffer {
    config: HerConfig,
    store: EpisodeStore,
    reward: RewardFn,
    goals: ObservationBuilder,
    /// The agent's discount, for n-step returns.
    gamma: f64,
    /// Prioritised replay's priorities, when configured.
    priorities: Option<Priorities>,
}

impl HerBuffer {
    /// An empty buffer for episodes of `observation_dim` goal-free observations and
    /// `act_dim` actions. `discount` is the agent's `gamma`, which n-step returns sum with
    /// (unused with `n_step = 1`); `reward` is the environment's reward function and
    /// `goals` scales goals as the agent sees them ([`ObservationBuilder::write_goal`]);
    /// sampled inputs have `observation_dim + goals.goal_dim()` components.
    pub fn new(
        config: HerConfig,
        discount: f64,
        observation_dim: usize,
        act_dim: usize,
        reward: RewardFn,
        goals: ObservationBuilder,
    ) -> Result<Self, Error> {
        config.validate()?;
        let store = EpisodeStore::new(config.capacity, observation_dim, act_dim)?;
        Self::from_store(config, discount, store, reward, goals)
    }

    /// A buffer around a restored store (see [`HerBuffer::store`]: the store serializes,
    /// the discount, reward function and goal scaling come from the run again).
    /// `config.capacity` must equal the store's.
    pub fn from_store(
        config: HerConfig,
        discount: f64,
        store: EpisodeStore,
        reward: RewardFn,
        goals: ObservationBuilder,
    ) -> Result<Self, Error> {
        config.validate()?;
        if !(discount.is_finite() && (0.0..=1.0).contains(&discount)) {
            return Err(Error::config(
                "gamma",
                format!("the discount must be in [0, 1], found {discount}"),
            ));
        }
        if config.capacity != store.capacity() {
            return Err(Error::config(
                "capacity",
                format!(
                    "{:?} differs from the restored buffer's {:?}",
                    config.capacity,
                    store.capacity()
                ),
            ));
        }
        if config.symmetry == Symmetry::Dihedral {
            goals
                .check_dihedral()
                .map_err(|why| Error::config("symmetry", format!("\"dihedral\" {why}")))?;
            if store.act_dim() != 2 {
                return Err(Error::config(
                    "symmetry",
                    format!(
                        "\"dihedral\" needs planar actions, found {}",
                        store.act_dim()
                    ),
                ));
            }
        }
        let priorities = config.priority.clone().map(|p| {
            let mut pr = Priorities::new(p);
            pr.push(store.num_transitions());
            pr
        });
        Ok(Self {
            config,
            store,
            reward,
            goals,
            gamma: discount,
            priorities,
        })
    }

    /// The discount n-step returns sum with.
    pub fn discount(&self) -> f64 {
        self.gamma
    }

    /// Stores a finished episode, evicting the oldest whole episodes when over capacity.
    ///
    /// Errors (and changes nothing) on inconsistent lengths, `T == 0`, non-finite values,
    /// or an episode longer than a transition capacity.
    pub fn push_episode(&mut self, ep: Episode) -> Result<(), Error> {
        let steps = ep.actions.len() / self.store.act_dim().max(1);
        self.store.push(ep)?;
        if let Some(p) = self.priorities.as_mut() {
            p.push(steps);
            p.keep_last(self.store.num_transitions());
        }
        Ok(())
    }

    /// Whether draws follow priorities ([`crate::priority`]).
    pub fn is_prioritised(&self) -> bool {
        self.priorities.is_some()
    }

    /// New priorities from the TD errors of the rows of the last sampled batch
    /// (`batch.index`); nothing without prioritised replay.
    pub fn update_priorities(&mut self, index: &[usize], td_errors: &[f32]) {
        if let Some(p) = self.priorities.as_mut() {
            p.update(index, td_errors);
        }
    }

    /// The priorities to save with a run's state (none without prioritised replay).
    pub fn priority_state(&self) -> Option<PriorityState> {
        self.priorities.as_ref().map(Priorities::state)
    }

    /// Puts back saved priorities (a resumed run).
    ///
    /// # Errors
    /// Priorities saved without prioritised replay configured, or the other way round,
    /// or that do not fit the stored transitions.
    pub fn restore_priorities(&mut self, state: Option<PriorityState>) -> Result<(), Error> {
        match (self.config.priority.clone(), state) {
            (None, None) => Ok(()),
            (Some(config), Some(st)) => {
                if st.values.len() != self.store.num_transitions() {
                    return Err(Error::state(format!(
                        "{} priorities for {} stored transitions",
                        st.values.len(),
                        self.store.num_transitions()
                    )));
                }
                self.priorities = Some(Priorities::restore(config, st).map_err(Error::state)?);
                Ok(())
            }
            (Some(_), None) => Err(Error::state(
                "the run uses prioritised replay but its state has no priorities",
            )),
            (None, Some(_)) => Err(Error::state(
                "the state has priorities but the run does not use prioritised replay",
            )),
        }
    }

    /// Episodes stored.
    pub fn num_episodes(&self) -> usize {
        self.store.num_episodes()
    }

    /// Transitions stored (the sum of the stored episodes' `T`).
    pub fn num_transitions(&self) -> usize {
        self.store.num_transitions()
    }

    /// The settings.
    pub fn config(&self) -> &HerConfig {
        &self.config
    }

    /// The reward function relabelled rewards come from.
    pub fn reward_fn(&self) -> &RewardFn {
        &self.reward
    }

    /// Length of a goal-free observation.
    pub fn observation_dim(&self) -> usize {
        self.store.observation_dim()
    }

    /// Length of a sampled agent input: the observation, then the goal as the agent sees
    /// it (`observation_dim + 2` with the plain position; the batch's `obs_dim`).
    pub fn obs_dim(&self) -> usize {
        self.store.observation_dim() + self.goals.goal_dim()
    }

    /// Number of action components.
    pub fn act_dim(&self) -> usize {
        self.store.act_dim()
    }

    /// The stored episodes and counters; serialize this to resume a run, and rebuild with
    /// [`HerBuffer::from_store`].
    pub fn store(&self) -> &EpisodeStore {
        &self.store
    }

    /// The `index`-th stored episode, oldest first.
    pub fn episode(&self, index: usize) -> Option<&StoredEpisode> {
        self.store.episode(index)
    }

    /// Fills `batch` with `batch.size` transitions, relabelled as the module docs say.
    ///
    /// Errors if the buffer is empty or `batch` is not `obs_dim() x act_dim()`.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R, batch: &mut Batch) -> Result<(), Error> {
        self.sample_into(rng, batch, |_| {})
    }

    /// As [`HerBuffer::sample`] (the same draws from `rng`, so the same batch), and also
    /// describes each row in `info` (cleared first; it allocates only while growing).
    pub fn sample_with_info<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
        batch: &mut Batch,
        info: &mut Vec<HerSample>,
    ) -> Result<(), Error> {
        info.clear();
        self.sample_into(rng, batch, |s| info.push(s))
    }

    fn sample_into<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
        batch: &mut Batch,
        mut sink: impl FnMut(HerSample),
    ) -> Result<(), Error> {
        let obs_dim = self.obs_dim();
        batch.check_shape(obs_dim, self.act_dim())?;
        if self.store.num_transitions() == 0 {
            return Err(Error::new(ErrorKind::EmptyBuffer));
        }
        if self.priorities.is_some() {
            batch.weight.resize(batch.size, 1.0);
            batch.index.resize(batch.size, 0);
        } else {
            batch.weight.clear();
            batch.index.clear();
        }
        // In chunks: first every random choice of the chunk's rows, in the order one row
        // after another would make them (so the batch is the same as drawing and reading
        // row by row), then the reads, whose scattered cache misses then overlap instead
        // of waiting on each other (`prefetch`).
        let mut picks = [Pick::default(); CHUNK];
        let mut first = 0;
        while first < batch.size {
            let rows = (batch.size - first).min(CHUNK);
            for (r, pick) in picks[..rows].iter_mut().enumerate() {
                *pick = self.pick(rng, batch, first + r)?;
            }
            for pick in &picks[..rows] {
                self.store.get(pick.e).prefetch_header();
            }
            for pick in &picks[..rows] {
                self.prefetch_row(pick);
            }
            for (r, pick) in picks[..rows].iter().enumerate() {
                sink(self.write_row(pick, first + r, batch));
            }
            first += rows;
        }
        // Importance weights relative to the batch's largest.
        let max = batch.weight.iter().copied().fold(0.0f32, f32::max);
        if max > 0.0 {
            for w in &mut batch.weight {
                *w /= max;
            }
        }
        Ok(())
    }

    /// The random choices of row `i`: its transition (and, with priorities, its place and
    /// weight, written to the batch), its goal and its image under the symmetry.
    #[inline]
    fn pick<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
        batch: &mut Batch,
        i: usize,
    ) -> Result<Pick, Error> {
        let picked = match &self.priorities {
            None => self.store.sample_transition(rng),
            Some(p) => p.draw(rng).and_then(|(index, w)| {
                batch.index[i] = index;
                batch.weight[i] = w as f32;
                self.store.locate(index)
            }),
        };
        let Some((e, t)) = picked else {
            return Err(Error::new(ErrorKind::EmptyBuffer));
        };
        let k = self.config.k;
        let relabel = k > 0 && rng.random_range(0..=k) != 0;
        let goal = if relabel {
            self.relabel(rng, e, t)
        } else {
            None
        };
        let image = if self.config.symmetry == Symmetry::Dihedral {
            rng.random_range(0..8u8)
        } else {
            0
        };
        Ok(Pick { e, t, goal, image })
    }

    /// Asks for the cache lines row `pick` will read (its episode's header is asked for
    /// first, see `sample_into`).
    #[inline]
    fn prefetch_row(&self, pick: &Pick) {
        let (od, ad) = (self.observation_dim(), self.act_dim());
        let ep = self.store.get(pick.e);
        let next = (pick.t + 1).min(ep.num_steps());
        ep.prefetch_step(pick.t, od, ad);
        ep.prefetch_observation(next, od);
        ep.prefetch_achieved(next);
        if let Some((g, index)) = pick.goal {
            self.store.get(g).prefetch_achieved(index);
        }
    }

    /// Writes row `i` of `batch` as `pick` chose it, and describes it.
    fn write_row(&self, pick: &Pick, i: usize, batch: &mut Batch) -> HerSample {
        let (od, ad) = (self.observation_dim(), self.act_dim());
        let obs_dim = od + self.goals.goal_dim();
        let n = self.config.n_step.max(1) as usize;
        let gamma = if n == 1 { 1.0 } else { self.gamma };
        let (e, t) = (pick.e, pick.t);
        let ep = self.store.get(e);
        let (goal, goal_source) = match pick.goal {
            None => (ep.desired_goal(), GoalSource::Desired),
            Some((g, index)) => {
                let source = self.store.get(g);
                (
                    source.achieved(index),
                    GoalSource::Achieved {
                        episode_id: source.id(),
                        index,
                    },
                )
            }
        };
        // Up to n rewards for `goal`, stopping where it is reached or the episode ends;
        // with n = 1 exactly `reward(ag_{t+1}, goal, collided_t)`.
        let steps = ep.num_steps();
        let (mut reward, mut discount, mut m, mut terminated) = (0.0, 1.0, 0, false);
        while m < n && t + m < steps {
            let achieved = ep.achieved(t + m + 1);
            let shaping = ep.shaping(t + m, self.gamma);
            let struck = ep.struck(t + m);
            let r = if struck {
                self.reward.r_collision
            } else {
                self.reward.reward(achieved, goal, ep.collided(t + m))
            };
            reward += discount * (r + shaping);
            m += 1;
            if struck || self.reward.reached(achieved, goal) {
                terminated = true;
                break;
            }
            discount *= gamma;
        }

        let row = i * obs_dim..(i + 1) * obs_dim;
        let obs = &mut batch.obs[row.clone()];
        obs[..od].copy_from_slice(ep.observation(t, od));
        self.goals.write_goal(ep.achieved(t), goal, &mut obs[od..]);
        let next_obs = &mut batch.next_obs[row.clone()];
        next_obs[..od].copy_from_slice(ep.observation(t + m, od));
        self.goals
            .write_goal(ep.achieved(t + m), goal, &mut next_obs[od..]);
        batch.action[i * ad..(i + 1) * ad].copy_from_slice(ep.action(t, ad));
        if self.config.symmetry == Symmetry::Dihedral {
            // One image for the whole transition: both inputs and the action.
            let g = Dihedral::from_index(pick.image);
            self.goals.transform(g, &mut batch.obs[row.clone()]);
            self.goals.transform(g, &mut batch.next_obs[row]);
            let a = &mut batch.action[i * ad..(i + 1) * ad];
            let [x, y] = g.vector([a[0], a[1]]);
            a[0] = x;
            a[1] = y;
        }
        batch.reward[i] = reward as f32;
        batch.terminated[i] = if terminated { 1.0 } else { 0.0 };
        batch.horizon[i] = m as f32;
        HerSample {
            episode_id: ep.id(),
            step: t,
            goal,
            goal_source,
            reward,
            terminated,
        }
    }

    /// A substitute goal for step `t` of stored episode `e`, chosen by the strategy: the
    /// stored episode and the index of the achieved goal.
    #[inline]
    fn relabel<R: Rng + ?Sized>(&self, rng: &mut R, e: usize, t: usize) -> Option<(usize, usize)> {
        let steps = self.store.steps_of(e);
        Some(match self.config.strategy {
            GoalStrategy::Future => (e, rng.random_range(t + 1..=steps)),
            GoalStrategy::Final => (e, steps),
            GoalStrategy::Episode => (e, rng.random_range(1..=steps)),
            GoalStrategy::Random => match self.store.sample_transition(rng) {
                Some((e2, t2)) => (e2, t2 + 1),
                // Unreachable: the store holds at least the transition being relabelled.
                None => (e, steps),
            },
        })
    }
}
