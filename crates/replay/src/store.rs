//! [`EpisodeStore`]: a ring of whole episodes with uniform sampling over their
//! transitions.
//!
//! Every transition ever pushed has a global offset (a `u64` that only grows); the store
//! keeps the offset of each stored episode's first transition in a ring of its own. A
//! uniform transition is a uniform offset in `[first, end)`, and its episode is found by
//! binary search over the starts: `O(log E)` per sample, no allocation. Evicting the
//! oldest episode pops the front of both rings; no offset is ever rewritten.

use std::collections::VecDeque;

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::episode::{Episode, StoredEpisode};
use crate::error::{Error, ErrorKind};
use crate::her_config::Capacity;

/// Whole episodes, oldest first, bounded by a [`Capacity`].
///
/// Serializes its episodes and counters (for resuming a run); deserializing checks every
/// episode and the capacity, and rebuilds the offsets. Achieved goals are `f64`: use a
/// format that round-trips them exactly (with `serde_json`, enable its `float_roundtrip`
/// feature: its default parser can be off by one ulp, e.g. `1.14` reads back as
/// `1.1400000000000001`, and a relabelled reward at the tolerance boundary could change).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "StoreState")]
pub struct EpisodeStore {
    capacity: Capacity,
    observation_dim: usize,
    act_dim: usize,
    /// Id the next pushed episode gets.
    next_id: u64,
    episodes: VecDeque<StoredEpisode>,
    /// Global offset of each stored episode's first transition (parallel to `episodes`).
    #[serde(skip)]
    starts: VecDeque<u64>,
    /// Global offset one past the newest stored transition.
    #[serde(skip)]
    end: u64,
}

/// The serialized form of an [`EpisodeStore`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StoreState {
    capacity: Capacity,
    observation_dim: usize,
    act_dim: usize,
    next_id: u64,
    episodes: Vec<StoredEpisode>,
}

impl TryFrom<StoreState> for EpisodeStore {
    type Error = Error;

    fn try_from(s: StoreState) -> Result<Self, Error> {
        let bad = |e: Error| Error::state(e.to_string());
        let mut store = EpisodeStore::new(s.capacity, s.observation_dim, s.act_dim).map_err(bad)?;
        let mut last_id = None;
        for ep in s.episodes {
            ep.validate(s.observation_dim, s.act_dim).map_err(bad)?;
            if ep.id() >= s.next_id || last_id.is_some_and(|l| ep.id() <= l) {
                return Err(Error::state(format!(
                    "episode id {} out of order (ids must increase and stay below next_id {})",
                    ep.id(),
                    s.next_id
                )));
            }
            last_id = Some(ep.id());
            store.append(ep);
        }
        let over = match s.capacity {
            Capacity::Episodes(n) => store.num_episodes() > n,
            Capacity::Transitions(n) => store.num_transitions() > n,
        };
        if over {
            return Err(Error::state(format!(
                "{} episodes / {} transitions exceed the capacity {:?}",
                store.num_episodes(),
                store.num_transitions(),
                s.capacity
            )));
        }
        store.next_id = s.next_id;
        Ok(store)
    }
}

impl EpisodeStore {
    /// An empty store for episodes of `observation_dim` goal-free observations and
    /// `act_dim` actions.
    pub fn new(capacity: Capacity, observation_dim: usize, act_dim: usize) -> Result<Self, Error> {
        capacity.validate()?;
        if act_dim == 0 {
            return Err(Error::config("act_dim", "must be at least 1"));
        }
        Ok(Self {
            capacity,
            observation_dim,
            act_dim,
            next_id: 0,
            episodes: VecDeque::new(),
            starts: VecDeque::new(),
            end: 0,
        })
    }

    /// Validates `ep`, then stores it, evicting the oldest episodes (whole) until the
    /// capacity holds. On error nothing changes. Returns the new episode's id.
    pub fn push(&mut self, ep: Episode) -> Result<u64, Error> {
        let next_id = self
            .next_id
            .checked_add(1)
            .ok_or_else(|| Error::state("no episode id is left (next_id is u64::MAX)"))?;
        let stored =
            StoredEpisode::from_episode(ep, self.next_id, self.observation_dim, self.act_dim)?;
        let steps = stored.num_steps();
        match self.capacity {
            Capacity::Transitions(n) => {
                if steps > n {
                    return Err(Error::new(ErrorKind::EpisodeTooLong { steps, capacity: n }));
                }
                while self.num_transitions() + steps > n {
                    self.evict_oldest();
                }
            }
            Capacity::Episodes(n) => {
                while self.num_episodes() >= n {
                    self.evict_oldest();
                }
            }
        }
        let id = stored.id();
        self.next_id = next_id;
        self.append(stored);
        Ok(id)
    }

    fn append(&mut self, ep: StoredEpisode) {
        self.starts.push_back(self.end);
        self.end += ep.num_steps() as u64;
        self.episodes.push_back(ep);
    }

    fn evict_oldest(&mut self) {
        self.episodes.pop_front();
        self.starts.pop_front();
    }

    /// The capacity the store keeps.
    pub fn capacity(&self) -> Capacity {
        self.capacity
    }

    /// Length of a goal-free observation.
    pub fn observation_dim(&self) -> usize {
        self.observation_dim
    }

    /// Number of action components.
    pub fn act_dim(&self) -> usize {
        self.act_dim
    }

    /// Episodes stored.
    pub fn num_episodes(&self) -> usize {
        self.episodes.len()
    }

    /// Transitions stored (the sum of the stored episodes' `T`).
    pub fn num_transitions(&self) -> usize {
        match self.starts.front() {
            Some(&first) => (self.end - first) as usize,
            None => 0,
        }
    }

    /// Episodes ever pushed (the id the next one gets).
    pub fn episodes_pushed(&self) -> u64 {
        self.next_id
    }

    /// The `index`-th stored episode, oldest first.
    pub fn episode(&self, index: usize) -> Option<&StoredEpisode> {
        self.episodes.get(index)
    }

    /// The stored episodes, oldest first.
    pub fn episodes(&self) -> impl ExactSizeIterator<Item = &StoredEpisode> + '_ {
        self.episodes.iter()
    }

    /// A transition drawn uniformly over all stored transitions, as (stored episode
    /// index, step `t` in `0..T`). `None` if the store is empty.
    #[inline]
    pub fn sample_transition<R: Rng + ?Sized>(&self, rng: &mut R) -> Option<(usize, usize)> {
        let first = *self.starts.front()?;
        let offset = first + rng.random_range(0..self.end - first);
        // The last episode whose start is <= offset; starts[0] <= offset, so index >= 1.
        let e = self.starts.partition_point(|&s| s <= offset) - 1;
        Some((e, (offset - self.starts[e]) as usize))
    }

    /// The `index`-th stored transition, oldest first, as (stored episode index, step `t`).
    pub(crate) fn locate(&self, index: usize) -> Option<(usize, usize)> {
        let first = *self.starts.front()?;
        let offset = first + index as u64;
        if offset >= self.end {
            return None;
        }
        let e = self.starts.partition_point(|&s| s <= offset) - 1;
        Some((e, (offset - self.starts[e]) as usize))
    }

    /// Steps of the stored episode at `index` (its `num_steps`, read from the offsets
    /// without touching the episode).
    #[inline]
    pub(crate) fn steps_of(&self, index: usize) -> usize {
        let next = self.starts.get(index + 1).copied().unwrap_or(self.end);
        let steps = (next - self.starts[index]) as usize;
        debug_assert_eq!(steps, self.episodes[index].num_steps());
        steps
    }

    /// The stored episode at `index` (for indices from [`Self::sample_transition`]).
    #[inline]
    pub(crate) fn get(&self, index: usize) -> &StoredEpisode {
        &self.episodes[index]
    }
}
