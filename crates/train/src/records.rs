//! What a run reports: one [`EpisodeRecord`] per training episode (with the
//! [`UpdateInfo`] of its updates), one [`EvalRecord`] per greedy evaluation, and the
//! [`Summary`] at the end (`summary.json`). Read back, each refuses a field it does not
//! know rather than ignore it.

use serde::{Deserialize, Serialize};

use crate::diagnosis::Diagnosis;

/// Statistics of the updates since the last episode, for progress displays and logs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UpdateInfo {
    /// Updates done so far in the run.
    pub updates: u64,
    /// Updates per second of wall time so far.
    pub updates_per_second: f64,
    /// Mean critic loss of this episode's updates (NaN when there were none).
    pub critic_loss: f64,
    /// The SAC temperature, when there is one.
    pub alpha: Option<f64>,
    /// Wall seconds of the run so far, after this episode's updates (across resumes).
    #[serde(default)]
    pub elapsed_seconds: f64,
}

/// One training episode (a row of `episodes.csv`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpisodeRecord {
    /// 1-based episode number.
    pub episode: usize,
    /// Sum of rewards.
    #[serde(rename = "return")]
    pub ret: f64,
    pub steps: u32,
    /// The goal was reached.
    pub reached: bool,
    /// Blocked moves.
    pub collisions: u32,
    /// Sum of accepted move lengths.
    pub path_length: f64,
}

/// One greedy evaluation (a row of `evals.csv`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvalRecord {
    /// The training episode after which it ran.
    pub episode: usize,
    /// Reached the goal with zero collisions.
    pub success: bool,
    pub reached: bool,
    pub path_length: f64,
    pub collisions: u32,
    pub steps: u32,
    #[serde(rename = "return")]
    pub ret: f64,
    /// Greedy episodes in this evaluation: 1 on one map; a run over many maps evaluates
    /// on a fixed set of them, and the fields above are then: `success` and `reached` for
    /// all of them, `path_length`, `steps` and `return` their means, `collisions` the sum.
    #[serde(default = "one")]
    pub episodes: u32,
    /// The share of the episodes that succeeded.
    #[serde(default)]
    pub success_rate: f64,
    /// Success weighted by path length (Anderson et al. 2018), the mean over the episodes
    /// of `S_i L_i / max(L_i, P_i)` with `L_i` the exact shortest path to the goal region
    /// (to the goal when obstacles enter its circle) and `P_i` the path taken.
    #[serde(default)]
    pub spl: f64,
}

fn one() -> u32 {
    1
}

/// The end-of-run summary (`summary.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    pub algo: String,
    pub map: String,
    pub seed: u64,
    /// Training episodes done.
    pub episodes: usize,
    /// The run finished all its episodes (false for a stopped or failed run).
    pub complete: bool,
    pub env_steps: u64,
    pub updates: u64,
    pub wall_seconds: f64,
    pub updates_per_second: f64,
    /// First evaluation episode from which every later evaluation succeeded.
    pub solved_at: Option<usize>,
    /// Wall seconds from the start of the run to the end of episode `solved_at`.
    #[serde(default)]
    pub seconds_to_solve: Option<f64>,
    /// The paper's "episode where convergence starts".
    pub convergence_start: Option<usize>,
    /// The paper's "episode of eventual convergence".
    pub eventual_convergence: Option<usize>,
    /// The greedy policy at the end of training reaches the goal without collision.
    pub final_success: bool,
    /// Its path length (whether or not it succeeded).
    pub final_path_length: f64,
    /// The exact shortest path's length on the map.
    pub optimal_path_length: f64,
    /// `final_path_length / optimal_path_length` when `final_success`.
    pub path_length_over_optimal: Option<f64>,
    /// The shortest collision-free path to the goal *region* (within `goal_tolerance`,
    /// where an episode ends), when no grown obstacle enters that circle: then it is exactly
    /// `optimal_path_length - goal_tolerance` (the exact path's last stretch runs straight
    /// into the goal, and a shorter path to the circle would extend, inside the free
    /// circle, to a path to the goal shorter than the optimum). `None` otherwise.
    pub optimal_to_goal_region: Option<f64>,
    /// Mean return of the last 100 episodes.
    pub final_return_mean: f64,
    /// A run over many maps: the final evaluation's share of successes on its fixed
    /// episodes (then `final_success` means all of them, and the path lengths are means
    /// over the successes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_success_rate: Option<f64>,
    /// The final evaluation's SPL (on one map, of its one greedy episode).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_spl: Option<f64>,
    /// One map, `final_success`: the final path's length after shortcut smoothing
    /// ([`rlpath_map::shortcut_path`]: straight cuts and splices wherever the exact
    /// collision test allows, which pull the path taut round the obstacles it passes), a
    /// post-processing of the greedy path, not what the policy did. None on a
    /// map with movers (the cuts are tested against the static map only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_shortcut_length: Option<f64>,
    /// One map: the smoothed final path is more than
    /// [`crate::metrics::ANOTHER_WAY`] times the exact optimum, so it went round some
    /// obstacle on another side than the shortest path (with the shortest path's
    /// narrowest gap, the likely reason).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub another_way: Option<crate::metrics::AnotherWay>,
    /// The discount the learner used: its `gamma`, with `"auto"` resolved on the run's map
    /// (absent from summaries written before the option existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub discount: Option<f64>,
    /// One map: the step limit of its episodes, with `env.max_steps = "auto"` resolved.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_limit: Option<u32>,
    /// One map, the final greedy episode failed: why, and what to try.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diagnosis: Option<Diagnosis>,
    /// The evaluation of the best policy (`best.safetensors`, [`crate::BestPolicy`]): the
    /// highest SPL, on one map the shortest successful greedy path (absent when no
    /// evaluation succeeded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub best_episode: Option<usize>,
    /// Its (mean) path length.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub best_path_length: Option<f64>,
    /// One map: its path length over the exact optimum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub best_path_length_over_optimal: Option<f64>,
    /// Its SPL.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub best_spl: Option<f64>,
    pub config_hash: String,
    pub rlpath_version: String,
    /// Why the run stopped early, if it did.
    pub error: Option<String>,
}

/// Every record a run has reported so far, in order: one [`EpisodeRecord`] and one
/// [`UpdateInfo`] per episode, one [`EvalRecord`] per evaluation. Kept in the training
/// state, so that a resumed run's record files are those of an uninterrupted run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct History {
    pub episodes: Vec<EpisodeRecord>,
    pub updates: Vec<UpdateInfo>,
    pub evals: Vec<EvalRecord>,
}

impl History {
    /// Returns of every episode, in order.
    pub fn returns(&self) -> Vec<f64> {
        self.episodes.iter().map(|e| e.ret).collect()
    }

    /// `(episode, success)` of every evaluation.
    pub fn eval_successes(&self) -> Vec<(usize, bool)> {
        self.evals.iter().map(|e| (e.episode, e.success)).collect()
    }

    /// Checks that the records are those of episodes `1..=episodes`: one episode record and
    /// one update record each, numbered in order, evaluations in order and within them.
    pub fn validate(&self, episodes: usize) -> Result<(), String> {
        if self.episodes.len() != episodes || self.updates.len() != episodes {
            return Err(format!(
                "{} episode and {} update records for {episodes} episodes",
                self.episodes.len(),
                self.updates.len()
            ));
        }
        if let Some((i, e)) = self
            .episodes
            .iter()
            .enumerate()
            .find(|(i, e)| e.episode != i + 1)
        {
            return Err(format!(
                "episode record {} is numbered {}",
                i + 1,
                e.episode
            ));
        }
        let mut last = 0;
        for v in &self.evals {
            if v.episode < last || v.episode > episodes || v.episode == 0 {
                return Err(format!(
                    "evaluation after episode {} out of order or beyond episode {episodes}",
                    v.episode
                ));
            }
            last = v.episode;
        }
        Ok(())
    }
}
