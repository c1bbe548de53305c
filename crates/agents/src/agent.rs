//! The [`Agent`] interface the trainer drives, and what an update reports.

use rand_chacha::ChaCha8Rng;
use rlpath_core::{Batch, Tensor, TensorMap};

use crate::nn::NnError;

/// The random number generator agents draw from (explicitly seeded by the trainer).
pub type AgentRng = ChaCha8Rng;

/// Losses and statistics of one gradient update (for logs and numerical guards).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UpdateStats {
    /// Critic loss (sum over the critics).
    pub critic_loss: f64,
    /// Actor loss, when the actor was updated in this step.
    pub actor_loss: Option<f64>,
    /// State-value loss (SAC in the paper's form).
    pub value_loss: Option<f64>,
    /// The entropy temperature used (SAC).
    pub alpha: Option<f64>,
    /// Mean Q of the batch's actions.
    pub q_mean: f64,
}

/// A training failure that stops the run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AgentError {
    /// A loss, a Q-value or a network's parameter became NaN or infinite (`what` is
    /// `loss`, `q_value` or `parameter`; `update` the update that produced it, from 1).
    #[error(
        "non-finite {what} in network `{network}` at update {update}: training diverged (try a \
         smaller learning rate)"
    )]
    NonFinite {
        network: &'static str,
        what: &'static str,
        update: u64,
    },
}

/// An off-policy agent with actions in `[-1, 1]^act_dim` (the trainer scales them to the
/// environment's range).
pub trait Agent: Send {
    /// The algorithm's name as the command line spells it.
    fn name(&self) -> &'static str;
    /// Input length.
    fn obs_dim(&self) -> usize;
    /// Action length.
    fn act_dim(&self) -> usize;
    /// The action for one input: exploring (stochastic policy or exploration noise) or
    /// greedy (the deterministic policy of evaluations).
    fn act(&mut self, obs: &[f32], explore: bool, rng: &mut AgentRng, out: &mut [f32]);
    /// The exploring action for one input with the exploration's standard-normal draws
    /// given (`noise`, one per action dimension) instead of drawn: the policy's sample
    /// for SAC, the mean plus `exploration_noise` times `noise` for TD3 and DDPG. With
    /// white noise drawn in order this is exactly `act(obs, true, ..)`; the trainer passes
    /// temporally correlated (coloured) noise here ([`crate::noise::ColoredNoise`]).
    fn act_with_noise(&mut self, obs: &[f32], noise: &[f32], out: &mut [f32]);
    /// The greedy actions for `rows` inputs at once (`obs` row after row, `out` `rows *
    /// act_dim`), in batched products: each row's action is `act(.., false, ..)`'s for it
    /// up to the last bits of the product.
    fn act_greedy_rows(&mut self, obs: &[f32], rows: usize, out: &mut [f32]);
    /// One gradient update on `batch`.
    fn update(&mut self, batch: &Batch, rng: &mut AgentRng) -> Result<UpdateStats, AgentError>;
    /// Lets an update use up to `threads` threads (1 by default: the caller's only). The
    /// critics' passes run side by side (`crate::critics`), and so do independent passes
    /// of the other networks and the two products of each layer's backward pass; each
    /// piece does the arithmetic it does alone, so every result is the same bit for bit
    /// whatever the count; only the time changes.
    fn set_threads(&mut self, threads: usize);
    /// How far the run is: the fraction of its episodes begun, in `[0, 1]`, told before
    /// each episode, for what a configuration schedules over the run (SAC's
    /// `entropy_anneal`). Nothing by default.
    fn set_progress(&mut self, _progress: f64) {}
    /// `|Q - y|` of the first critic per row of the last update's batch, when it was
    /// weighted (prioritised replay: `Batch::weight`); empty otherwise.
    fn td_errors(&self) -> &[f32];
    /// Gradient updates done so far.
    fn updates(&self) -> u64;
    /// Every parameter and optimiser state, named (the actor's first, as `actor.*`; see
    /// [`crate::tensors`] for the names).
    fn tensors(&self) -> Vec<Tensor>;
    /// Restores what [`Agent::tensors`] saved; a missing or misshapen tensor is an error.
    fn load_tensors(&mut self, tensors: &TensorMap) -> Result<(), NnError>;
}

/// Returns an error naming `network` when one of its parameters is NaN or infinite.
pub(crate) fn finite_params(
    params: &[f32],
    network: &'static str,
    update: u64,
) -> Result<(), AgentError> {
    // All exponent bits set: NaN or infinite. An integer OR-reduction, so it vectorises.
    const EXP: u32 = 0x7f80_0000;
    let bad = params
        .iter()
        .fold(0u32, |acc, x| acc | u32::from(x.to_bits() & EXP == EXP));
    if bad == 0 {
        Ok(())
    } else {
        Err(AgentError::NonFinite {
            network,
            what: "parameter",
            update,
        })
    }
}

/// Returns an error when `v` is not finite.
pub(crate) fn finite(
    v: f64,
    network: &'static str,
    what: &'static str,
    update: u64,
) -> Result<f64, AgentError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(AgentError::NonFinite {
            network,
            what,
            update,
        })
    }
}
