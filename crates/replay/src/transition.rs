//! [`ReplayBuffer`]: a uniform ring buffer of single transitions, the plain experience
//! replay of Stable-Baselines3 and CleanRL.
//!
//! Where it is used: the hindsight-sampling benchmark (`benches/her_sample.rs`) measures
//! [`crate::HerBuffer`] against it on the same transitions, and its tests pin uniform
//! sampling. The trainer does not use it: every algorithm replays whole episodes from a
//! [`crate::HerBuffer`], with `k = 0` (real goals only, the same uniform transition
//! sampling) for those without hindsight relabelling, so that resuming, n-step returns and
//! the replay capacity in episodes work alike for all of them.
//!
//! Storage is struct-of-arrays: one flat `Vec<f32>` per field, grown on demand up to
//! `capacity` rows and then overwritten oldest first. `sample` draws `batch.size` rows
//! uniformly with replacement into a preallocated [`Batch`].

use rand::Rng;
use serde::{Deserialize, Serialize};

use rlpath_core::Batch;

use crate::error::{check_finite_f32, check_len, Error, ErrorKind};

/// One transition as the trainer records it (borrowed, so pushing copies once into the
/// buffer's storage).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition<'a> {
    /// Agent input before the step, `[obs_dim]`.
    pub obs: &'a [f32],
    /// Action taken, `[act_dim]`.
    pub action: &'a [f32],
    /// Reward the environment gave.
    pub reward: f32,
    /// Agent input after the step, `[obs_dim]`.
    pub next_obs: &'a [f32],
    /// The step reached the goal: the target is not bootstrapped.
    pub terminated: bool,
    /// The step hit the time limit: the episode ended but the target is bootstrapped.
    /// Never true together with `terminated`.
    pub truncated: bool,
    /// The move was blocked.
    pub collided: bool,
}

/// A ring buffer of `capacity` transitions, sampled uniformly with replacement.
///
/// Serializes its full state (for resuming a run); deserializing checks every invariant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ReplayState")]
pub struct ReplayBuffer {
    capacity: usize,
    obs_dim: usize,
    act_dim: usize,
    /// Physical row the next push writes (only meaningful once the ring is full).
    next: usize,
    obs: Vec<f32>,
    action: Vec<f32>,
    reward: Vec<f32>,
    next_obs: Vec<f32>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
    collided: Vec<bool>,
}

/// The serialized form of a [`ReplayBuffer`], checked on the way in.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ReplayState {
    capacity: usize,
    obs_dim: usize,
    act_dim: usize,
    next: usize,
    obs: Vec<f32>,
    action: Vec<f32>,
    reward: Vec<f32>,
    next_obs: Vec<f32>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
    collided: Vec<bool>,
}

impl TryFrom<ReplayState> for ReplayBuffer {
    type Error = Error;

    fn try_from(s: ReplayState) -> Result<Self, Error> {
        let mut b = ReplayBuffer::new(s.capacity, s.obs_dim, s.act_dim)?;
        let len = s.reward.len();
        if len > s.capacity {
            return Err(Error::state(format!(
                "{len} transitions in a buffer of capacity {}",
                s.capacity
            )));
        }
        let rows = |what, n: usize, dim: usize| {
            if n == len * dim {
                Ok(())
            } else {
                Err(Error::state(format!(
                    "`{what}` holds {n} values, expected {len} rows of {dim}"
                )))
            }
        };
        rows("obs", s.obs.len(), s.obs_dim)?;
        rows("next_obs", s.next_obs.len(), s.obs_dim)?;
        rows("action", s.action.len(), s.act_dim)?;
        rows("terminated", s.terminated.len(), 1)?;
        rows("truncated", s.truncated.len(), 1)?;
        rows("collided", s.collided.len(), 1)?;
        if (len < s.capacity && s.next != 0) || (len == s.capacity && s.next >= s.capacity) {
            return Err(Error::state(format!(
                "write position {} is impossible with {len} of {} rows filled",
                s.next, s.capacity
            )));
        }
        for (what, v) in [
            ("obs", &s.obs),
            ("next_obs", &s.next_obs),
            ("action", &s.action),
            ("reward", &s.reward),
        ] {
            check_finite_f32(what, v).map_err(|e| Error::state(e.to_string()))?;
        }
        if let Some(i) = (0..len).find(|&i| s.terminated[i] && s.truncated[i]) {
            return Err(Error::state(format!(
                "row {i} is both terminated and truncated"
            )));
        }
        b.next = s.next;
        b.obs = s.obs;
        b.action = s.action;
        b.reward = s.reward;
        b.next_obs = s.next_obs;
        b.terminated = s.terminated;
        b.truncated = s.truncated;
        b.collided = s.collided;
        Ok(b)
    }
}

impl ReplayBuffer {
    /// An empty buffer for `capacity` transitions of `obs_dim` inputs and `act_dim`
    /// actions. Storage grows as transitions arrive (it is not allocated up front).
    pub fn new(capacity: usize, obs_dim: usize, act_dim: usize) -> Result<Self, Error> {
        for (field, v) in [
            ("capacity", capacity),
            ("obs_dim", obs_dim),
            ("act_dim", act_dim),
        ] {
            if v == 0 {
                return Err(Error::config(field, "must be at least 1"));
            }
        }
        if capacity.checked_mul(obs_dim.max(act_dim)).is_none() {
            return Err(Error::config(
                "capacity",
                format!(
                    "{capacity} rows of {} values overflow usize",
                    obs_dim.max(act_dim)
                ),
            ));
        }
        Ok(Self {
            capacity,
            obs_dim,
            act_dim,
            next: 0,
            obs: Vec::new(),
            action: Vec::new(),
            reward: Vec::new(),
            next_obs: Vec::new(),
            terminated: Vec::new(),
            truncated: Vec::new(),
            collided: Vec::new(),
        })
    }

    /// Stores `t`, overwriting the oldest transition once the buffer is full.
    ///
    /// Errors (and leaves the buffer unchanged) if a slice has the wrong length, a value
    /// is not finite, or `t` is both terminated and truncated.
    pub fn push(&mut self, t: &Transition) -> Result<(), Error> {
        check_len("transition.obs", self.obs_dim, t.obs.len())?;
        check_len("transition.next_obs", self.obs_dim, t.next_obs.len())?;
        check_len("transition.action", self.act_dim, t.action.len())?;
        check_finite_f32("transition.obs", t.obs)?;
        check_finite_f32("transition.next_obs", t.next_obs)?;
        check_finite_f32("transition.action", t.action)?;
        check_finite_f32("transition.reward", &[t.reward])?;
        if t.terminated && t.truncated {
            return Err(Error::new(ErrorKind::TerminatedAndTruncated));
        }
        if self.len() < self.capacity {
            self.obs.extend_from_slice(t.obs);
            self.next_obs.extend_from_slice(t.next_obs);
            self.action.extend_from_slice(t.action);
            self.reward.push(t.reward);
            self.terminated.push(t.terminated);
            self.truncated.push(t.truncated);
            self.collided.push(t.collided);
        } else {
            let i = self.next;
            let (od, ad) = (self.obs_dim, self.act_dim);
            self.obs[i * od..(i + 1) * od].copy_from_slice(t.obs);
            self.next_obs[i * od..(i + 1) * od].copy_from_slice(t.next_obs);
            self.action[i * ad..(i + 1) * ad].copy_from_slice(t.action);
            self.reward[i] = t.reward;
            self.terminated[i] = t.terminated;
            self.truncated[i] = t.truncated;
            self.collided[i] = t.collided;
            self.next = (i + 1) % self.capacity;
        }
        Ok(())
    }

    /// Number of stored transitions (at most `capacity`).
    pub fn len(&self) -> usize {
        self.reward.len()
    }

    /// No transition stored yet.
    pub fn is_empty(&self) -> bool {
        self.reward.is_empty()
    }

    /// Most transitions the buffer holds.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Length of one agent input.
    pub fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    /// Number of action components.
    pub fn act_dim(&self) -> usize {
        self.act_dim
    }

    /// The `index`-th stored transition, oldest first (`None` past `len()`).
    pub fn get(&self, index: usize) -> Option<Transition<'_>> {
        if index >= self.len() {
            return None;
        }
        Some(self.row(self.physical(index)))
    }

    /// Fills `batch` with `batch.size` transitions drawn uniformly with replacement.
    ///
    /// Errors if the buffer is empty or the batch's shape does not match
    /// (`batch.obs_dim == obs_dim`, `batch.act_dim == act_dim`).
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R, batch: &mut Batch) -> Result<(), Error> {
        batch.check_shape(self.obs_dim, self.act_dim)?;
        if self.is_empty() {
            return Err(Error::new(ErrorKind::EmptyBuffer));
        }
        let (od, ad, len) = (self.obs_dim, self.act_dim, self.len());
        for i in 0..batch.size {
            let j = rng.random_range(0..len);
            batch.obs[i * od..(i + 1) * od].copy_from_slice(&self.obs[j * od..(j + 1) * od]);
            batch.next_obs[i * od..(i + 1) * od]
                .copy_from_slice(&self.next_obs[j * od..(j + 1) * od]);
            batch.action[i * ad..(i + 1) * ad].copy_from_slice(&self.action[j * ad..(j + 1) * ad]);
            batch.reward[i] = self.reward[j];
            batch.terminated[i] = if self.terminated[j] { 1.0 } else { 0.0 };
            batch.horizon[i] = 1.0;
        }
        Ok(())
    }

    /// Physical row of the `index`-th oldest transition.
    fn physical(&self, index: usize) -> usize {
        if self.len() < self.capacity {
            index
        } else {
            (self.next + index) % self.capacity
        }
    }

    fn row(&self, j: usize) -> Transition<'_> {
        let (od, ad) = (self.obs_dim, self.act_dim);
        Transition {
            obs: &self.obs[j * od..(j + 1) * od],
            action: &self.action[j * ad..(j + 1) * ad],
            reward: self.reward[j],
            next_obs: &self.next_obs[j * od..(j + 1) * od],
            terminated: self.terminated[j],
            truncated: self.truncated[j],
            collided: self.collided[j],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t<'a>(obs: &'a [f32], action: &'a [f32]) -> Transition<'a> {
        Transition {
            obs,
            action,
            reward: -1.0,
            next_obs: obs,
            terminated: false,
            truncated: false,
            collided: false,
        }
    }

    #[test]
    fn zero_sizes_are_named_errors() {
        for (args, field) in [
            ((0, 4, 2), "capacity"),
            ((8, 0, 2), "obs_dim"),
            ((8, 4, 0), "act_dim"),
        ] {
            let e = ReplayBuffer::new(args.0, args.1, args.2).unwrap_err();
            assert!(e.to_string().contains(field), "{e}");
        }
        assert!(ReplayBuffer::new(usize::MAX, 4, 2).is_err());
    }

    #[test]
    fn bad_transitions_are_rejected_and_leave_the_buffer_unchanged() {
        let mut b = ReplayBuffer::new(4, 2, 2).unwrap();
        assert!(b.push(&t(&[0.0; 3], &[0.0; 2])).is_err());
        assert!(b.push(&t(&[0.0; 2], &[0.0; 1])).is_err());
        assert!(b.push(&t(&[0.0, f32::NAN], &[0.0; 2])).is_err());
        assert!(b
            .push(&Transition {
                reward: f32::INFINITY,
                ..t(&[0.0; 2], &[0.0; 2])
            })
            .is_err());
        assert!(b
            .push(&Transition {
                terminated: true,
                truncated: true,
                ..t(&[0.0; 2], &[0.0; 2])
            })
            .is_err());
        assert!(b.is_empty());
        b.push(&t(&[0.0; 2], &[0.0; 2])).unwrap();
        assert_eq!(b.len(), 1);
    }
}
