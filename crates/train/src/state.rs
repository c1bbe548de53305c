//! [`TrainState`]: everything the training loop needs to go on from an episode boundary as
//! if it had never stopped (`rlpath train --resume`), handed to the callbacks at every
//! checkpoint; a run directory saves it as `state.bin` ([`crate::files::state_file`]).
//!
//! It holds the run's identity (algorithm, configuration hash, input and action sizes,
//! network shapes, episode, updates), the agent's tensors (networks, target networks, Adam
//! moments and step counts, the temperature, the update counter), the replay buffer's
//! episodes, the five random streams (seed, stream and word position of each),
//! environment steps, the per-step update credit, the update time, the last temperature
//! seen, the wall time so far and every record reported (episodes, update statistics,
//! evaluations), so that a resumed run writes the same `episodes.csv`, `evals.csv` and
//! `summary.json` as one done in one go. Nothing in it is trusted: the trainer checks it
//! against the run's configuration and map before using it ([`crate::Trainer::resume`]).

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

use rlpath_core::Tensor;
use rlpath_replay::{EpisodeStore, PriorityState};
use rlpath_worlds::CurriculumState;

use crate::identity::RunIdentity;
use crate::records::History;
use crate::streams::StreamStates;

/// The training loop's state after `identity.episode` episodes. The large parts borrow
/// from the live trainer when saving (`Cow::Borrowed`) and are owned when loaded.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainState<'a> {
    /// Whose state this is: also the header of `state.bin`, checked before anything else.
    #[serde(skip)]
    pub identity: RunIdentity,
    pub env_steps: u64,
    /// Fractional updates owed (`per_step` schedule), in `[0, 1)`.
    pub utd_credit: f64,
    /// Seconds spent in updates (for `updates_per_second`).
    pub update_seconds: f64,
    /// The last SAC temperature reported.
    pub alpha: Option<f64>,
    /// Wall time of the run so far.
    pub wall_seconds: f64,
    pub rng: StreamStates,
    /// Every tensor of the agent ([`rlpath_agents::Agent::tensors`]).
    pub agent: Cow<'a, [Tensor]>,
    /// Every record reported so far.
    pub history: Cow<'a, History>,
    /// The replay buffer's episodes and counters.
    pub replay: Cow<'a, EpisodeStore>,
    /// Prioritised replay's priorities (absent without it, so that other runs' states
    /// are unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub priorities: Option<PriorityState>,
    /// The reverse curriculum's radius and window (absent without one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curriculum: Option<CurriculumState>,
    /// The best evaluated policy so far (absent before an evaluation succeeded, and in
    /// states saved before it was kept).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub best: Option<Cow<'a, BestPolicy>>,
}

/// The best greedy policy a run's evaluations have seen: the agent's tensors right after
/// the evaluation with the highest SPL (on one map the shortest successful greedy path
/// from the map's start; over many maps the highest mean SPL of the evaluation episodes),
/// the first of equals. A run directory saves it as `best.safetensors`; `rlpath eval RUN
/// --best` evaluates it, and its greedy episode is that evaluation's, bit for bit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BestPolicy {
    /// Training episodes done at that evaluation.
    pub episode: usize,
    /// Gradient updates done then.
    pub updates: u64,
    /// The evaluation's SPL (above 0: at least one success).
    pub spl: f64,
    /// The evaluation's (mean) path length.
    pub path_length: f64,
    /// Every tensor of the agent then ([`rlpath_agents::Agent::tensors`]).
    pub tensors: Vec<Tensor>,
}

impl TrainState<'_> {
    /// Training episodes done.
    pub fn episode(&self) -> usize {
        self.identity.episode
    }
}
