//! The evaluate step: the greedy policy from the map's start towards its goal, or, in a
//! run over many maps, on each of the distribution's fixed evaluation episodes.

use rlpath_env::{Env, MaxSteps};

use super::Session;
use crate::error::TrainError;
use crate::eval::{greedy_rollout, Rollout};
use crate::metrics::{optimal_to_region, spl_term};
use crate::records::EvalRecord;

/// The greedy episodes of one evaluation, folded into one record.
pub(super) struct Evaluation {
    pub record: EvalRecord,
    /// The one-map evaluation's episode (the summary's final rollout); on many maps the
    /// first episode's.
    pub first: Rollout,
    /// Mean path length over optimal on the successes (`None` without one).
    pub path_over_optimal: Option<f64>,
    /// Mean path length and exact optimum (to the goal) over the episodes.
    pub mean_optimal: f64,
}

impl Session<'_> {
    /// The evaluate step after `episode` training episodes.
    pub(super) fn evaluate(&mut self, episode: usize) -> Result<Evaluation, TrainError> {
        let Some(worlds) = self.worlds.as_ref() else {
            let r = greedy_rollout(self.agent.as_mut(), &mut self.eval_env, &mut self.rng.act)?;
            let l = optimal_to_region(self.map, self.optimal);
            let spl = spl_term(r.success(), l, r.path_length);
            return Ok(Evaluation {
                record: EvalRecord {
                    episode,
                    success: r.success(),
                    reached: r.reached,
                    path_length: r.path_length,
                    collisions: r.collisions,
                    steps: r.steps,
                    ret: r.ret,
                    episodes: 1,
                    success_rate: if r.success() { 1.0 } else { 0.0 },
                    spl,
                },
                path_over_optimal: r.success().then(|| r.path_length / self.optimal),
                mean_optimal: self.optimal,
                first: r,
            });
        };
        let set = worlds.eval_set().to_vec();
        let max_steps: MaxSteps = self.config.env.max_steps;
        let (mut successes, mut reached, mut collisions) = (0u32, 0u32, 0u32);
        let (mut path, mut steps, mut ret, mut spl, mut optimal) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let mut ratios = Vec::new();
        let mut first = None;
        for ep in &set {
            self.eval_env.set_map(ep.map.clone(), ep.start, ep.goal)?;
            let limit = max_steps.limit(ep.optimal_length, self.eval_env.max_action());
            self.eval_env.set_step_limit(limit);
            let r = greedy_rollout(self.agent.as_mut(), &mut self.eval_env, &mut self.rng.act)?;
            successes += u32::from(r.success());
            reached += u32::from(r.reached);
            collisions += r.collisions;
            path += r.path_length;
            steps += f64::from(r.steps);
            ret += r.ret;
            optimal += ep.optimal_length;
            let l = optimal_to_region(&ep.map, ep.optimal_length);
            spl += spl_term(r.success(), l, r.path_length);
            if r.success() {
                ratios.push(r.path_length / ep.optimal_length);
            }
            first.get_or_insert(r);
        }
        let n = set.len().max(1) as f64;
        let count = set.len() as u32;
        Ok(Evaluation {
            record: EvalRecord {
                episode,
                success: successes == count,
                reached: reached == count,
                path_length: path / n,
                collisions,
                steps: (steps / n).round() as u32,
                ret: ret / n,
                episodes: count,
                success_rate: f64::from(successes) / n,
                spl: spl / n,
            },
            path_over_optimal: (!ratios.is_empty())
                .then(|| ratios.iter().sum::<f64>() / ratios.len() as f64),
            mean_optimal: optimal / n,
            first: first.unwrap_or_else(Rollout::empty),
        })
    }
}
