//! The summarise step: the greedy policy's final episode and the run's [`Summary`].

use rlpath_map::{polyline_length, Point};

use super::{Session, Trainer};
use crate::diagnosis::{Diagnosis, GreedyEpisode};
use crate::error::TrainError;
use crate::eval::Rollout;
use crate::metrics::{another_way, convergence, smoothed_path, solved_at, FINAL_EPISODES};
use crate::records::Summary;

impl Session<'_> {
    /// The summary of the run after `episodes_done` episodes (`complete` when it did them
    /// all), with the greedy policy's final episode.
    pub(super) fn summarise(
        &mut self,
        trainer: &Trainer,
        episodes_done: usize,
        complete: bool,
    ) -> Result<(Summary, Rollout, Option<Vec<Point>>), TrainError> {
        let last = self.evaluate(episodes_done)?;
        let final_rollout = last.first;
        let many = self.worlds.is_some();
        let shortcut = if many {
            None
        } else {
            smoothed_path(self.map, last.record.success, &final_rollout.waypoints)
        };
        let history = &self.history;
        let returns = history.returns();
        let conv = convergence(&returns);
        let tail = &returns[returns.len().saturating_sub(FINAL_EPISODES)..];
        let solved_at = solved_at(&history.eval_successes());
        let optimal = last.mean_optimal;
        let updates = self.agent.updates();
        let summary = Summary {
            algo: self.config.algo.name().to_string(),
            map: trainer.map_name(),
            seed: self.config.seed,
            episodes: episodes_done,
            complete,
            env_steps: self.env_steps,
            updates,
            wall_seconds: self.elapsed(),
            updates_per_second: self.learner.info(updates).updates_per_second,
            solved_at,
            seconds_to_solve: solved_at.and_then(|e| {
                history
                    .updates
                    .get(e.wrapping_sub(1))
                    .map(|u| u.elapsed_seconds)
            }),
            convergence_start: conv.convergence_start,
            eventual_convergence: conv.eventual_convergence,
            final_success: last.record.success,
            final_path_length: last.record.path_length,
            optimal_path_length: optimal,
            path_length_over_optimal: last.path_over_optimal,
            optimal_to_goal_region: (!many && self.map.goal_region_is_free())
                .then(|| (optimal - self.map.goal_tolerance()).max(0.0)),
            final_return_mean: if tail.is_empty() {
                f64::NAN
            } else {
                tail.iter().sum::<f64>() / tail.len() as f64
            },
            final_success_rate: many.then_some(last.record.success_rate),
            final_spl: Some(last.record.spl),
            final_shortcut_length: shortcut.as_deref().map(polyline_length),
            another_way: shortcut
                .as_deref()
                .and_then(|cut| another_way(self.map, polyline_length(cut), optimal)),
            discount: Some(self.buffer.discount()),
            step_limit: (!many).then(|| self.eval_env.step_limit()),
            diagnosis: (!many && !last.record.success).then(|| {
                let greedy = GreedyEpisode {
                    waypoints: &final_rollout.waypoints,
                    reached: final_rollout.reached,
                    steps: final_rollout.steps,
                    collisions: final_rollout.collisions,
                };
                let training: Vec<bool> = history.episodes.iter().map(|e| e.reached).collect();
                Diagnosis::new(
                    self.config,
                    self.map,
                    &greedy,
                    &training,
                    self.eval_env.step_limit(),
                )
            }),
            best_episode: self.best.as_ref().map(|b| b.episode),
            best_path_length: self.best.as_ref().map(|b| b.path_length),
            best_path_length_over_optimal: self
                .best
                .as_ref()
                .filter(|_| !many)
                .map(|b| b.path_length / optimal),
            best_spl: self.best.as_ref().map(|b| b.spl),
            config_hash: self.config_hash.clone(),
            rlpath_version: env!("CARGO_PKG_VERSION").to_string(),
            error: None,
        };
        Ok((summary, final_rollout, shortcut))
    }
}
