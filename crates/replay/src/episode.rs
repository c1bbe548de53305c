//! [`Episode`]: one finished episode as the trainer records it, and [`StoredEpisode`], the
//! validated form a [`HerBuffer`](crate::HerBuffer) keeps (achieved goals as `[f64; 2]`,
//! never `f32`, so a recomputed reward matches the environment's bit for bit).

use rlpath_map::Point;
use serde::{Deserialize, Serialize};

use crate::error::{check_finite_f32, check_len, Error, ErrorKind};

/// One finished episode of `T` steps, as the trainer records it.
///
/// Index `t` of `observations` and `achieved` is the state *before* step `t`; index `t`
/// of `actions` and `collided` is step `t` itself. So step `t` goes from
/// `(o_t, ag_t)` to `(o_{t+1}, ag_{t+1})`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Episode {
    /// The goal the episode was run towards.
    pub desired_goal: Point,
    /// `(T + 1) * observation_dim`: goal-free observations `o_0..o_T`
    /// (as [`GoalEnv::write_observation`](rlpath_env::GoalEnv::write_observation) writes them).
    pub observations: Vec<f32>,
    /// `T + 1`: achieved goals `ag_0..ag_T` (the robot's positions).
    pub achieved: Vec<Point>,
    /// `T * act_dim`: actions `a_0..a_{T-1}`.
    pub actions: Vec<f32>,
    /// `T`: whether step `t` was a blocked move.
    pub collided: Vec<bool>,
    /// Empty, or `T + 1`: the shaping potentials `phi_0..phi_T` of the states (potential-
    /// based reward shaping: step `t`'s reward gains `gamma * phi_{t+1} - phi_t`, whatever
    /// goal it is relabelled with; see [`HerBuffer`](crate::HerBuffer)).
    pub potentials: Vec<f64>,
    /// Its last step ended it by a mover striking the robot: terminal, with
    /// `r_collision`, whatever goal it is relabelled with.
    pub struck: bool,
}

impl Episode {
    /// An episode that starts with observation `o_0` at achieved goal `ag_0`; add steps
    /// with [`Episode::push_step`].
    pub fn new(desired_goal: Point, observation: &[f32], achieved: Point) -> Self {
        Self {
            desired_goal,
            observations: observation.to_vec(),
            achieved: vec![achieved],
            actions: Vec::new(),
            collided: Vec::new(),
            potentials: Vec::new(),
            struck: false,
        }
    }

    /// Records one step: the action taken, then the observation and achieved goal after it.
    pub fn push_step(
        &mut self,
        action: &[f32],
        observation: &[f32],
        achieved: Point,
        collided: bool,
    ) {
        self.actions.extend_from_slice(action);
        self.observations.extend_from_slice(observation);
        self.achieved.push(achieved);
        self.collided.push(collided);
    }

    /// Number of steps `T` recorded so far.
    pub fn num_steps(&self) -> usize {
        self.collided.len()
    }
}

/// A validated episode inside a buffer. Fields are private so that the lengths always
/// agree; read them through the accessors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoredEpisode {
    id: u64,
    #[serde(deserialize_with = "rlpath_core::exact::array")]
    desired_goal: [f64; 2],
    observations: Vec<f32>,
    #[serde(deserialize_with = "rlpath_core::exact::vec_of_arrays")]
    achieved: Vec<[f64; 2]>,
    actions: Vec<f32>,
    collided: Vec<bool>,
    /// Absent from files written without shaping, so those stay as they were.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    potentials: Vec<f64>,
    /// Absent from files of episodes without a strike.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    struck: bool,
}

impl StoredEpisode {
    /// Validates `ep` for the given dimensions and takes over its vectors.
    pub(crate) fn from_episode(
        ep: Episode,
        id: u64,
        observation_dim: usize,
        act_dim: usize,
    ) -> Result<Self, Error> {
        let stored = Self {
            id,
            desired_goal: ep.desired_goal.to_array(),
            observations: ep.observations,
            // Point and [f64; 2] have the same layout, so this collect reuses the allocation.
            achieved: ep.achieved.into_iter().map(Point::to_array).collect(),
            actions: ep.actions,
            collided: ep.collided,
            potentials: ep.potentials,
            struck: ep.struck,
        };
        stored.validate(observation_dim, act_dim)?;
        Ok(stored)
    }

    /// Checks lengths (`T >= 1`) and finiteness.
    pub(crate) fn validate(&self, observation_dim: usize, act_dim: usize) -> Result<(), Error> {
        let n_act = self.actions.len();
        if !n_act.is_multiple_of(act_dim) {
            let expected = n_act - n_act % act_dim;
            return Err(Error::length("episode.actions", expected, n_act));
        }
        let steps = n_act / act_dim;
        if steps == 0 {
            return Err(Error::new(ErrorKind::EmptyEpisode));
        }
        check_len("episode.collided", steps, self.collided.len())?;
        check_len("episode.achieved", steps + 1, self.achieved.len())?;
        let n_obs = (steps + 1).checked_mul(observation_dim).ok_or_else(|| {
            Error::length("episode.observations", usize::MAX, self.observations.len())
        })?;
        check_len("episode.observations", n_obs, self.observations.len())?;
        check_finite_f32("episode.observations", &self.observations)?;
        check_finite_f32("episode.actions", &self.actions)?;
        check_finite_f64("episode.desired_goal", &self.desired_goal)?;
        check_finite_f64("episode.achieved", self.achieved.as_flattened())?;
        if !self.potentials.is_empty() {
            check_len("episode.potentials", steps + 1, self.potentials.len())?;
            check_finite_f64("episode.potentials", &self.potentials)?;
        }
        Ok(())
    }

    /// The episode's id: the number of episodes pushed into the buffer before it.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// Number of steps `T`.
    pub fn num_steps(&self) -> usize {
        self.collided.len()
    }

    /// The goal the episode was run towards.
    pub fn desired_goal(&self) -> Point {
        Point::from(self.desired_goal)
    }

    /// Goal-free observation `o_t`, `t` in `0..=T`.
    ///
    /// # Panics
    /// If `t > T`.
    #[inline]
    pub fn observation(&self, t: usize, observation_dim: usize) -> &[f32] {
        &self.observations[t * observation_dim..(t + 1) * observation_dim]
    }

    /// Achieved goal `ag_t`, `t` in `0..=T`.
    ///
    /// # Panics
    /// If `t > T`.
    #[inline]
    pub fn achieved(&self, t: usize) -> Point {
        Point::from(self.achieved[t])
    }

    /// Action `a_t`, `t` in `0..T`.
    ///
    /// # Panics
    /// If `t >= T`.
    #[inline]
    pub fn action(&self, t: usize, act_dim: usize) -> &[f32] {
        &self.actions[t * act_dim..(t + 1) * act_dim]
    }

    /// The shaping term of step `t` (`0..T`): `gamma * phi_{t+1} - phi_t`, or 0 for an
    /// episode without potentials.
    ///
    /// # Panics
    /// If `t >= T`.
    #[inline]
    pub fn shaping(&self, t: usize, gamma: f64) -> f64 {
        if self.potentials.is_empty() {
            0.0
        } else {
            gamma * self.potentials[t + 1] - self.potentials[t]
        }
    }

    /// Whether the episode carries shaping potentials.
    pub fn has_potentials(&self) -> bool {
        !self.potentials.is_empty()
    }

    /// Whether step `t` (`0..T`) was blocked.
    ///
    /// # Panics
    /// If `t >= T`.
    #[inline]
    pub fn collided(&self, t: usize) -> bool {
        self.collided[t]
    }

    /// Asks the processor for the cache lines of this episode's own fields (its vectors'
    /// places and lengths), ahead of reading them.
    #[inline]
    pub(crate) fn prefetch_header(&self) {
        let p = (self as *const Self).cast::<u8>();
        prefetch(p);
        prefetch(p.wrapping_add(std::mem::size_of::<Self>() - 1));
    }

    /// Asks for what step `t` (`0..T`) reads: `o_t`, `ag_t`, `a_t`, `collided_t` and,
    /// with shaping, `phi_t`.
    #[inline]
    pub(crate) fn prefetch_step(&self, t: usize, observation_dim: usize, act_dim: usize) {
        self.prefetch_observation(t, observation_dim);
        self.prefetch_achieved(t);
        prefetch(self.actions.as_ptr().wrapping_add(t * act_dim));
        prefetch(self.collided.as_ptr().wrapping_add(t));
        if !self.potentials.is_empty() {
            prefetch(self.potentials.as_ptr().wrapping_add(t));
        }
    }

    /// Asks for `o_t`, every cache line of it.
    #[inline]
    pub(crate) fn prefetch_observation(&self, t: usize, observation_dim: usize) {
        let o = self.observations.as_ptr().wrapping_add(t * observation_dim);
        prefetch_span(o, observation_dim);
    }

    /// Asks for `ag_t`.
    #[inline]
    pub(crate) fn prefetch_achieved(&self, t: usize) {
        prefetch(self.achieved.as_ptr().wrapping_add(t));
    }

    /// Step `t` ended the episode by a mover striking the robot.
    pub fn struck(&self, t: usize) -> bool {
        self.struck && t + 1 == self.collided.len()
    }
}

/// A hint that the cache line holding `p` will be read soon. It reads nothing and cannot
/// fault, whatever `p` is (a place past a vector's end included).
#[inline(always)]
fn prefetch<T>(p: *const T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch is only a hint; it does not access memory in the language's
    // sense and never faults.
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(p.cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

/// [`prefetch`] of every cache line of the `len` values from `p`.
#[inline(always)]
fn prefetch_span<T>(p: *const T, len: usize) {
    const LINE: usize = 64;
    let step = (LINE / std::mem::size_of::<T>().max(1)).max(1);
    let mut i = 0;
    while i < len {
        prefetch(p.wrapping_add(i));
        i += step;
    }
    // The last value's line, when the span starts part-way into a line.
    prefetch(p.wrapping_add(len.saturating_sub(1)));
}

fn check_finite_f64(what: &'static str, values: &[f64]) -> Result<(), Error> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::new(ErrorKind::NonFinite {
            what,
            index,
            value: values[index],
        })),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_steps() -> Episode {
        let mut ep = Episode::new(Point::new(5.0, 5.0), &[0.0, 0.0], Point::new(1.0, 1.0));
        ep.push_step(&[1.0, 0.0], &[0.1, 0.0], Point::new(2.0, 1.0), false);
        ep.push_step(&[-1.0, 0.0], &[0.1, 0.0], Point::new(2.0, 1.0), true);
        ep
    }

    fn kind(ep: Episode) -> ErrorKind {
        StoredEpisode::from_episode(ep, 0, 2, 2)
            .unwrap_err()
            .kind()
            .clone()
    }

    #[test]
    fn recorder_builds_a_valid_episode() {
        let ep = two_steps();
        assert_eq!(ep.num_steps(), 2);
        let s = StoredEpisode::from_episode(ep, 7, 2, 2).unwrap();
        assert_eq!((s.id(), s.num_steps()), (7, 2));
        assert_eq!(s.achieved(1), Point::new(2.0, 1.0));
        assert_eq!(s.observation(1, 2), &[0.1, 0.0]);
        assert_eq!(s.action(1, 2), &[-1.0, 0.0]);
        assert!(s.collided(1));
    }

    #[test]
    fn inconsistent_episodes_are_errors() {
        let empty = Episode::new(Point::new(5.0, 5.0), &[0.0, 0.0], Point::new(1.0, 1.0));
        assert_eq!(kind(empty), ErrorKind::EmptyEpisode);
        let mut ep = two_steps();
        ep.actions.pop();
        assert!(matches!(
            kind(ep),
            ErrorKind::Length {
                what: "episode.actions",
                ..
            }
        ));
        let mut ep = two_steps();
        ep.collided.pop();
        assert!(matches!(
            kind(ep),
            ErrorKind::Length {
                what: "episode.collided",
                ..
            }
        ));
        let mut ep = two_steps();
        ep.achieved.pop();
        assert!(matches!(
            kind(ep),
            ErrorKind::Length {
                what: "episode.achieved",
                ..
            }
        ));
        let mut ep = two_steps();
        ep.observations.push(0.0);
        assert!(matches!(
            kind(ep),
            ErrorKind::Length {
                what: "episode.observations",
                ..
            }
        ));
    }

    #[test]
    fn potentials_are_optional_but_whole_and_finite() {
        let s = StoredEpisode::from_episode(two_steps(), 0, 2, 2).unwrap();
        assert!(!s.has_potentials());
        assert_eq!(s.shaping(0, 0.9), 0.0);
        let mut ep = two_steps();
        ep.potentials = vec![-3.0, -2.0, -2.5];
        let s = StoredEpisode::from_episode(ep, 0, 2, 2).unwrap();
        assert_eq!(s.shaping(0, 0.5), 0.5 * -2.0 + 3.0);
        assert_eq!(s.shaping(1, 0.5), 0.5 * -2.5 + 2.0);
        let mut ep = two_steps();
        ep.potentials = vec![-3.0, -2.0];
        assert!(matches!(
            kind(ep),
            ErrorKind::Length {
                what: "episode.potentials",
                ..
            }
        ));
        let mut ep = two_steps();
        ep.potentials = vec![-3.0, f64::NAN, -1.0];
        assert!(matches!(
            kind(ep),
            ErrorKind::NonFinite {
                what: "episode.potentials",
                ..
            }
        ));
    }

    #[test]
    fn non_finite_values_are_errors() {
        let mut ep = two_steps();
        ep.achieved[2].y = f64::NAN;
        assert!(matches!(
            kind(ep),
            ErrorKind::NonFinite {
                what: "episode.achieved",
                index: 5,
                ..
            }
        ));
        let mut ep = two_steps();
        ep.desired_goal.x = f64::INFINITY;
        assert!(matches!(
            kind(ep),
            ErrorKind::NonFinite {
                what: "episode.desired_goal",
                ..
            }
        ));
        let mut ep = two_steps();
        ep.observations[3] = f32::NEG_INFINITY;
        assert!(matches!(
            kind(ep),
            ErrorKind::NonFinite {
                what: "episode.observations",
                ..
            }
        ));
        let mut ep = two_steps();
        ep.actions[0] = f32::NAN;
        assert!(matches!(
            kind(ep),
            ErrorKind::NonFinite {
                what: "episode.actions",
                ..
            }
        ));
    }
}
