//! The trainer hands its records to [`Callback`]s (ripgrep's `Sink` pattern): progress
//! bars, file writers and tests consume them; the trainer knows none of them.

use std::ops::ControlFlow;

use rlpath_agents::Agent;
use rlpath_core::Tensor;

use crate::error::TrainError;
use crate::records::{EpisodeRecord, EvalRecord, History, Summary, UpdateInfo};
use crate::state::TrainState;

/// Facts about a run, given once at its start.
#[derive(Clone, Debug)]
pub struct RunStart<'a> {
    pub algo: &'a str,
    pub map: &'a str,
    pub seed: u64,
    pub episodes: usize,
    pub optimal_path_length: f64,
}

/// What the trainer hands to [`Callback::on_checkpoint`]: the agent, its tensors and the
/// whole training state, consistent with each other, after `episode` episodes (a run
/// directory saves them as `checkpoint.safetensors` and `state.bin`).
pub struct Snapshot<'a> {
    pub agent: &'a dyn Agent,
    /// Training episodes done.
    pub episode: usize,
    /// `agent.tensors()` (also in `state.agent`).
    pub tensors: &'a [Tensor],
    /// What `rlpath train --resume` goes on from (with the best evaluated policy so far,
    /// `state.best`).
    pub state: &'a TrainState<'a>,
}

/// Receives what the trainer produces. Every method has a default that does nothing.
pub trait Callback {
    fn on_start(&mut self, _start: &RunStart<'_>) {}
    /// Right after `on_start` when the run resumes from a saved state: every record it had
    /// reported up to that state (later ones, from after the last checkpoint, are gone and
    /// will be reported again).
    fn on_resume(&mut self, _history: &History) {}
    /// After each training episode; `Break` stops the run cleanly (the summary is then
    /// marked incomplete).
    fn on_episode(&mut self, _record: &EpisodeRecord, _updates: &UpdateInfo) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    /// After each evaluation.
    fn on_eval(&mut self, _record: &EvalRecord) {}
    /// Every `train.checkpoint_every` episodes and after the last episode (finished or
    /// stopped): a moment to save the agent and the training state.
    fn on_checkpoint(&mut self, _snapshot: &Snapshot<'_>) {}
    /// When training fails (it diverged, or the environment or buffer refused), before the
    /// error is returned; no checkpoint is made after it.
    fn on_failure(&mut self, _error: &TrainError) {}
    /// At the end, finished or not.
    fn on_end(&mut self, _summary: &Summary) {}
}

/// Keeps every record in memory (tests, and writers that rewrite whole files).
#[derive(Clone, Debug, Default)]
pub struct Recorder {
    pub episodes: Vec<EpisodeRecord>,
    pub evals: Vec<EvalRecord>,
    pub summary: Option<Summary>,
}

impl Callback for Recorder {
    fn on_resume(&mut self, history: &History) {
        self.episodes = history.episodes.clone();
        self.evals = history.evals.clone();
    }

    fn on_episode(&mut self, record: &EpisodeRecord, _updates: &UpdateInfo) -> ControlFlow<()> {
        self.episodes.push(record.clone());
        ControlFlow::Continue(())
    }

    fn on_eval(&mut self, record: &EvalRecord) {
        self.evals.push(record.clone());
    }

    fn on_end(&mut self, summary: &Summary) {
        self.summary = Some(summary.clone());
    }
}

/// Stops the run at the next episode boundary once its test returns true (an interrupt, a
/// deadline): `on_episode` returns `Break`, so the trainer ends cleanly, checkpoints, and
/// marks the summary incomplete.
pub struct StopWhen<F: Fn() -> bool>(pub F);

impl<F: Fn() -> bool> Callback for StopWhen<F> {
    fn on_episode(&mut self, _record: &EpisodeRecord, _updates: &UpdateInfo) -> ControlFlow<()> {
        if (self.0)() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}
