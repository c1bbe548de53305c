//! The learn step: gradient updates on freshly sampled batches, and their statistics.

use std::time::Instant;

use rlpath_agents::Agent;
use rlpath_core::Batch;
use rlpath_replay::HerBuffer;

use crate::error::TrainError;
use crate::records::UpdateInfo;
use crate::streams::Streams;

/// Runs updates and keeps their statistics and the per-step update credit.
#[derive(Default)]
pub(super) struct Learner {
    /// Seconds spent in updates, across resumes.
    pub seconds: f64,
    episode_updates: usize,
    episode_loss: f64,
    /// The last SAC temperature seen.
    pub alpha: Option<f64>,
    /// Fractional updates owed (`per_step` schedule), in `[0, 1)`.
    pub utd_credit: f64,
}

impl Learner {
    /// Forgets the last episode's loss statistics.
    pub fn start_episode(&mut self) {
        self.episode_updates = 0;
        self.episode_loss = 0.0;
    }

    /// The whole updates owed after one more environment step at `utd_ratio` updates per
    /// step (fractions accumulate).
    pub fn owed_per_step(&mut self, utd_ratio: f64) -> usize {
        self.utd_credit += utd_ratio;
        let n = self.utd_credit.floor() as usize;
        self.utd_credit -= n as f64;
        n
    }

    /// `n` updates, each on a freshly sampled batch, during `episode`.
    pub fn learn(
        &mut self,
        agent: &mut dyn Agent,
        buffer: &mut HerBuffer,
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
            if buffer.is_prioritised() {
                buffer.update_priorities(&batch.index, agent.td_errors());
            }
            self.episode_loss += s.critic_loss;
            self.alpha = s.alpha.or(self.alpha);
        }
        self.episode_updates += n;
        self.seconds += t.elapsed().as_secs_f64();
        Ok(())
    }

    /// The statistics after `updates` updates in all (`elapsed_seconds` left at 0 for the
    /// caller).
    pub fn info(&self, updates: u64) -> UpdateInfo {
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
