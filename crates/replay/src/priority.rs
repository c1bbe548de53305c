//! Prioritised replay (Schaul et al. 2016, "Prioritized Experience Replay"), proportional
//! form, over the transitions of a [`HerBuffer`](crate::HerBuffer).
//!
//! Each stored transition has a priority `p = (|delta| + epsilon)^alpha`, `delta` the TD
//! error of its last sampled (and possibly relabelled) instance; a new transition gets the
//! largest priority seen so far, so it is replayed at least once soon. A transition is
//! drawn with probability `p / sum p` (a sum tree: `O(log N)` per draw and update) and
//! its row weighs `w = (N P)^-beta / max_batch w` in the critics' loss, which undoes the
//! bias of the non-uniform draws as `beta` goes to 1 (here `beta` is fixed). Relabelled
//! goals share their transition's priority, as in PER with HER implementations.
//!
//! ```toml
//! [replay]
//! priority = { alpha = 0.6, beta = 0.4, epsilon = 1e-6 }
//! ```

use std::collections::VecDeque;

use rand::Rng;
use serde::{Deserialize, Serialize};

use rlpath_core::FieldError;

/// The `replay.priority` settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PriorityConfig {
    /// How much the TD error counts: 0 is uniform replay, 1 fully proportional.
    pub alpha: f64,
    /// The importance-sampling exponent: 0 no correction, 1 full correction.
    pub beta: f64,
    /// Added to `|delta|`, so no transition's probability is 0.
    pub epsilon: f64,
}

impl Default for PriorityConfig {
    /// Schaul et al.'s proportional variant: alpha 0.6, beta 0.4.
    fn default() -> Self {
        Self {
            alpha: 0.6,
            beta: 0.4,
            epsilon: 1e-6,
        }
    }
}

impl PriorityConfig {
    /// Checks every field; the first bad one is named.
    pub fn validate(&self) -> Result<(), FieldError> {
        for (name, v, lo, hi) in [
            ("priority.alpha", self.alpha, 0.0, 1.0),
            ("priority.beta", self.beta, 0.0, 1.0),
        ] {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(FieldError::new(
                    name,
                    format!("must be in [{lo}, {hi}], found {v}"),
                ));
            }
        }
        if !(self.epsilon.is_finite() && self.epsilon > 0.0) {
            return Err(FieldError::new(
                "priority.epsilon",
                format!("must be a positive number, found {}", self.epsilon),
            ));
        }
        Ok(())
    }
}

/// The saved form of a buffer's priorities (in a run's `state.bin`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PriorityState {
    /// One per stored transition, oldest first.
    pub values: Vec<f32>,
    /// The largest priority given so far.
    pub max: f32,
    /// Where the oldest transition's leaf is.
    pub head: usize,
    /// Leaves of the sum tree.
    pub leaves: usize,
}

/// A binary tree of partial sums over `capacity` leaves (a power of two).
#[derive(Clone, Debug)]
struct SumTree {
    /// `nodes[1]` is the root; leaf `i` is `nodes[capacity + i]`.
    nodes: Vec<f64>,
    capacity: usize,
}

impl SumTree {
    fn new(min_leaves: usize) -> Self {
        let capacity = min_leaves.max(1).next_power_of_two();
        Self {
            nodes: vec![0.0; 2 * capacity],
            capacity,
        }
    }

    fn total(&self) -> f64 {
        self.nodes[1]
    }

    fn set(&mut self, leaf: usize, value: f64) {
        let mut i = self.capacity + leaf;
        self.nodes[i] = value;
        while i > 1 {
            i /= 2;
            self.nodes[i] = self.nodes[2 * i] + self.nodes[2 * i + 1];
        }
    }

    /// The leaf where the running sum passes `mass` (in `[0, total)`), skipping leaves of
    /// weight 0.
    fn find(&self, mut mass: f64) -> usize {
        let mut i = 1;
        while i < self.capacity {
            let left = self.nodes[2 * i];
            if mass < left || self.nodes[2 * i + 1] <= 0.0 {
                i *= 2;
            } else {
                mass -= left;
                i = 2 * i + 1;
            }
        }
        i - self.capacity
    }
}

/// The priorities of a buffer's transitions, oldest first, with their sum tree.
#[derive(Clone, Debug)]
pub(crate) struct Priorities {
    config: PriorityConfig,
    /// One per stored transition, in the store's order (its window, oldest first).
    values: VecDeque<f32>,
    /// The window's first transition's place in the ring of the tree's leaves.
    head: usize,
    tree: SumTree,
    /// The largest priority given so far (new transitions get it).
    max: f32,
}

impl Priorities {
    pub fn new(config: PriorityConfig) -> Self {
        Self {
            config,
            values: VecDeque::new(),
            head: 0,
            tree: SumTree::new(1024),
            max: 1.0,
        }
    }

    /// Rebuilt from a [`PriorityState`] (a resumed run): the same leaves in the same
    /// places, so the same draws.
    pub fn restore(config: PriorityConfig, state: PriorityState) -> Result<Self, String> {
        let PriorityState {
            values,
            max,
            head,
            leaves,
        } = state;
        if !leaves.is_power_of_two() || values.len() > leaves || head >= leaves {
            return Err(format!(
                "priorities: {} values, head {head}, {leaves} leaves do not fit together",
                values.len()
            ));
        }
        if !(max.is_finite() && max > 0.0) || values.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err("priorities: a value is negative or not finite".into());
        }
        let mut p = Self::new(config);
        p.max = max;
        p.tree = SumTree::new(leaves);
        p.head = head;
        p.values = values.into();
        for i in 0..p.values.len() {
            let leaf = p.leaf(i);
            p.tree.set(leaf, f64::from(p.values[i]));
        }
        Ok(p)
    }

    /// What a resumed run needs to draw as this one would.
    pub fn state(&self) -> PriorityState {
        PriorityState {
            values: self.values.iter().copied().collect(),
            max: self.max,
            head: self.head,
            leaves: self.tree.capacity,
        }
    }

    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.values.len()
    }

    fn leaf(&self, index: usize) -> usize {
        (self.head + index) % self.tree.capacity
    }

    /// A tree large enough for the window, every leaf set again from `values`.
    fn rebuild(&mut self) {
        self.tree = SumTree::new(self.values.len().max(1024));
        self.head = 0;
        for (i, &v) in self.values.iter().enumerate() {
            self.tree.set(i, f64::from(v));
        }
    }

    /// `steps` new transitions at the end, at the largest priority so far.
    pub fn push(&mut self, steps: usize) {
        if self.values.len() + steps > self.tree.capacity {
            self.values.extend(std::iter::repeat_n(self.max, steps));
            self.rebuild();
            return;
        }
        for _ in 0..steps {
            let leaf = self.leaf(self.values.len());
            self.values.push_back(self.max);
            self.tree.set(leaf, f64::from(self.max));
        }
    }

    /// Drops the oldest transitions until `len` are left (the store evicted the rest).
    pub fn keep_last(&mut self, len: usize) {
        while self.values.len() > len {
            self.values.pop_front();
            self.tree.set(self.head, 0.0);
            self.head = (self.head + 1) % self.tree.capacity;
        }
    }

    /// A transition (its index in the window) drawn with probability `p / sum p`, and
    /// its unnormalised importance weight `(N P)^-beta`.
    pub fn draw<R: Rng + ?Sized>(&self, rng: &mut R) -> Option<(usize, f64)> {
        let n = self.values.len();
        let total = self.tree.total();
        if n == 0 || total <= 0.0 {
            return None;
        }
        let leaf = self.tree.find(rng.random_range(0.0..total));
        let index = (leaf + self.tree.capacity - self.head) % self.tree.capacity;
        let index = index.min(n - 1);
        let p = f64::from(self.values[index]) / total;
        Some((index, (n as f64 * p).powf(-self.config.beta)))
    }

    /// New priorities `(|delta| + epsilon)^alpha` for the transitions at `index`.
    pub fn update(&mut self, index: &[usize], td: &[f32]) {
        let (a, e) = (self.config.alpha, self.config.epsilon);
        for (&i, &d) in index.iter().zip(td) {
            if i >= self.values.len() || !d.is_finite() {
                continue;
            }
            let p = ((f64::from(d.abs()) + e).powf(a)) as f32;
            self.values[i] = p;
            self.max = self.max.max(p);
            let leaf = self.leaf(i);
            self.tree.set(leaf, f64::from(p));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn draws_follow_the_priorities_through_pushes_and_evictions() {
        let mut p = Priorities::new(PriorityConfig {
            alpha: 1.0,
            ..PriorityConfig::default()
        });
        // More than the first tree holds, so it is rebuilt; then the oldest are evicted,
        // so the ring wraps.
        p.push(1500);
        p.keep_last(1000);
        p.push(300);
        p.keep_last(1200);
        assert_eq!(p.len(), 1200);
        // Priorities 1 everywhere but index 7 (4 - eps) and index 900 (0.0 + eps).
        p.update(&[7, 900], &[4.0 - 1e-6, 0.0]);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut counts = vec![0usize; 1200];
        let draws = 200_000;
        for _ in 0..draws {
            let (i, _) = p.draw(&mut rng).expect("a draw");
            counts[i] += 1;
        }
        let total = 1198.0 + 4.0 + 1e-6;
        let expect = |w: f64| w / total * draws as f64;
        assert!(
            (counts[7] as f64 - expect(4.0)).abs() < 0.25 * expect(4.0),
            "{}",
            counts[7]
        );
        assert!(counts[900] <= 2, "{}", counts[900]);
        let rest: usize = counts.iter().sum::<usize>() - counts[7] - counts[900];
        assert!((rest as f64 - expect(1198.0)).abs() < 0.02 * expect(1198.0));
        // The weight of the favoured one is the smallest.
        let w = |i: usize| (1200.0 * f64::from(p.values[i]) / p.tree.total()).powf(-0.4);
        assert!(w(7) < w(0));
        // Saved and restored, the same draws.
        let q = Priorities::restore(p.config.clone(), p.state()).expect("restores");
        let (mut r1, mut r2) = (ChaCha8Rng::seed_from_u64(5), ChaCha8Rng::seed_from_u64(5));
        for _ in 0..1000 {
            assert_eq!(p.draw(&mut r1).map(|d| d.0), q.draw(&mut r2).map(|d| d.0));
        }
    }

    #[test]
    fn bad_settings_are_named() {
        for (c, field) in [
            (
                PriorityConfig {
                    alpha: 1.5,
                    ..Default::default()
                },
                "priority.alpha",
            ),
            (
                PriorityConfig {
                    beta: -0.1,
                    ..Default::default()
                },
                "priority.beta",
            ),
            (
                PriorityConfig {
                    epsilon: 0.0,
                    ..Default::default()
                },
                "priority.epsilon",
            ),
        ] {
            assert_eq!(c.validate().unwrap_err().field, field);
        }
    }
}
