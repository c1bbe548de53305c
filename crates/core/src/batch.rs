//! [`Batch`]: a minibatch of transitions with named fields, row-major, preallocated once
//! and overwritten by every `sample` call (no allocation per sample). Replay buffers fill
//! it; agents learn from it (so an agent needs no replay buffer, environment or map).

/// A batch whose shape is not what it should be, or whose size overflows.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BatchError {
    /// A dimension, or a vector's length, is not what the buffer writes.
    #[error("batch field `{field}` is {found}, expected {expected}")]
    Shape {
        field: &'static str,
        expected: usize,
        found: usize,
    },
    /// `size` rows of `width` values do not fit in `usize`.
    #[error("batch of {size} rows overflows usize (`{field}`)")]
    Overflow { field: &'static str, size: usize },
}

/// A minibatch of `size` transitions, each field a flat row-major `Vec<f32>`.
///
/// Buffers fill it in place: build it once with [`Batch::new`] and pass the same batch to
/// every `sample` call. Row `i` of `obs` is `obs[i * obs_dim..(i + 1) * obs_dim]` (see
/// [`Batch::obs_row`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Batch {
    /// Number of transitions (rows).
    pub size: usize,
    /// Length of one agent input (for HER: goal-free observation + 2 for the goal).
    pub obs_dim: usize,
    /// Number of action components.
    pub act_dim: usize,
    /// Agent inputs before the step, `[size * obs_dim]`.
    pub obs: Vec<f32>,
    /// Actions taken, `[size * act_dim]`.
    pub action: Vec<f32>,
    /// Rewards, `[size]`.
    pub reward: Vec<f32>,
    /// Agent inputs after the step, `[size * obs_dim]`.
    pub next_obs: Vec<f32>,
    /// `1.0` if the transition ended the episode at the goal (the target is not
    /// bootstrapped), else `0.0`. A time-out (truncation) is `0.0`: it *is* bootstrapped.
    pub terminated: Vec<f32>,
    /// Environment steps between `obs` and `next_obs` (1 for one-step transitions; up to
    /// `n` for n-step returns): the target bootstraps with `gamma^horizon`.
    pub horizon: Vec<f32>,
    /// Importance-sampling weights of prioritised replay, `[size]`, each in (0, 1]; empty
    /// for uniform replay (every row weighs 1).
    pub weight: Vec<f32>,
    /// Where each row came from in a prioritised buffer (its transition's place, to give
    /// its new priority back); empty for uniform replay.
    pub index: Vec<usize>,
}

impl Batch {
    /// A zeroed batch of `size` rows.
    ///
    /// # Panics
    /// If `size * obs_dim` or `size * act_dim` overflows `usize` (use [`Batch::try_new`]
    /// to get an error instead).
    pub fn new(size: usize, obs_dim: usize, act_dim: usize) -> Self {
        match Self::try_new(size, obs_dim, act_dim) {
            Ok(b) => b,
            Err(e) => panic!("Batch::new: {e}"),
        }
    }

    /// A zeroed batch of `size` rows, or an error if the sizes overflow `usize`.
    pub fn try_new(size: usize, obs_dim: usize, act_dim: usize) -> Result<Self, BatchError> {
        let (n_obs, n_act) = sizes(size, obs_dim, act_dim)?;
        Ok(Self {
            size,
            obs_dim,
            act_dim,
            obs: vec![0.0; n_obs],
            action: vec![0.0; n_act],
            reward: vec![0.0; size],
            next_obs: vec![0.0; n_obs],
            terminated: vec![0.0; size],
            horizon: vec![1.0; size],
            weight: Vec::new(),
            index: Vec::new(),
        })
    }

    /// Changes the number of rows, keeping the dimensions (allocates only when growing
    /// beyond any size the batch had before).
    pub fn resize(&mut self, size: usize) -> Result<(), BatchError> {
        let (n_obs, n_act) = sizes(size, self.obs_dim, self.act_dim)?;
        self.size = size;
        self.obs.resize(n_obs, 0.0);
        self.action.resize(n_act, 0.0);
        self.reward.resize(size, 0.0);
        self.next_obs.resize(n_obs, 0.0);
        self.terminated.resize(size, 0.0);
        self.horizon.resize(size, 1.0);
        if !self.weight.is_empty() {
            self.weight.resize(size, 1.0);
            self.index.resize(size, 0);
        }
        Ok(())
    }

    /// Row `i` of `obs`.
    ///
    /// # Panics
    /// If `i >= size`.
    pub fn obs_row(&self, i: usize) -> &[f32] {
        &self.obs[i * self.obs_dim..(i + 1) * self.obs_dim]
    }

    /// Row `i` of `next_obs`.
    ///
    /// # Panics
    /// If `i >= size`.
    pub fn next_obs_row(&self, i: usize) -> &[f32] {
        &self.next_obs[i * self.obs_dim..(i + 1) * self.obs_dim]
    }

    /// Row `i` of `action`.
    ///
    /// # Panics
    /// If `i >= size`.
    pub fn action_row(&self, i: usize) -> &[f32] {
        &self.action[i * self.act_dim..(i + 1) * self.act_dim]
    }

    /// Checks that the batch has the dimensions a buffer writes and that every vector
    /// matches `size`, so that filling it cannot go out of bounds.
    pub fn check_shape(&self, obs_dim: usize, act_dim: usize) -> Result<(), BatchError> {
        let shape = |field, expected, found| {
            if expected == found {
                Ok(())
            } else {
                Err(BatchError::Shape {
                    field,
                    expected,
                    found,
                })
            }
        };
        shape("obs_dim", obs_dim, self.obs_dim)?;
        shape("act_dim", act_dim, self.act_dim)?;
        let (n_obs, n_act) = sizes(self.size, obs_dim, act_dim)?;
        shape("obs.len()", n_obs, self.obs.len())?;
        shape("next_obs.len()", n_obs, self.next_obs.len())?;
        shape("action.len()", n_act, self.action.len())?;
        shape("reward.len()", self.size, self.reward.len())?;
        shape("terminated.len()", self.size, self.terminated.len())?;
        shape("horizon.len()", self.size, self.horizon.len())
    }
}

fn sizes(size: usize, obs_dim: usize, act_dim: usize) -> Result<(usize, usize), BatchError> {
    let overflow = |field| BatchError::Overflow { field, size };
    Ok((
        size.checked_mul(obs_dim)
            .ok_or_else(|| overflow("batch.obs_dim"))?,
        size.checked_mul(act_dim)
            .ok_or_else(|| overflow("batch.act_dim"))?,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_sizes_every_field() {
        let b = Batch::new(3, 4, 2);
        assert_eq!((b.obs.len(), b.next_obs.len(), b.action.len()), (12, 12, 6));
        assert_eq!((b.reward.len(), b.terminated.len()), (3, 3));
        b.check_shape(4, 2).unwrap();
        assert!(b.check_shape(5, 2).is_err());
        assert!(b.check_shape(4, 1).is_err());
    }

    #[test]
    fn overflow_is_an_error() {
        assert!(Batch::try_new(usize::MAX, 2, 2).is_err());
    }

    #[test]
    fn a_size_that_disagrees_with_the_vectors_is_caught() {
        let mut b = Batch::new(3, 4, 2);
        b.size = 4;
        assert!(matches!(
            b.check_shape(4, 2).unwrap_err(),
            BatchError::Shape {
                field: "obs.len()",
                ..
            }
        ));
        b.resize(4).unwrap();
        b.check_shape(4, 2).unwrap();
        assert_eq!(b.obs_row(3).len(), 4);
    }
}
