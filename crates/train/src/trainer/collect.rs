//! The collect step: one training episode of experience, from a start and towards a goal
//! drawn from the run's start/goal distribution (over many maps: on a map, from a start
//! and towards a goal drawn from its map distribution), stored whole in the replay buffer. With
//! the `per_step` schedule the updates it owes run between its steps.

use rand::Rng;

use rlpath_agents::noise::ColoredNoise;
use rlpath_env::{Env, GoalEnv};
use rlpath_replay::Episode;

use super::Session;
use crate::config::{Schedule, Warmup};
use crate::error::TrainError;
use crate::records::EpisodeRecord;

/// The buffers one episode of acting reuses, allocated once per run.
pub(super) struct Acting {
    /// The agent's input.
    obs: Vec<f32>,
    /// The goal-free observation the buffer stores.
    observation: Vec<f32>,
    /// The agent's action in `[-1, 1]`.
    a: Vec<f32>,
    /// The action in world units.
    action: Vec<f64>,
    /// Coloured exploration noise, one sequence per episode; white noise (beta 0) is
    /// drawn by the agent itself.
    colored: Option<ColoredNoise>,
    eps: Vec<f32>,
}

impl Acting {
    pub fn new(
        obs_dim: usize,
        observation_dim: usize,
        act_dim: usize,
        noise_beta: f64,
        max_steps: u32,
    ) -> Self {
        Self {
            obs: vec![0.0; obs_dim],
            observation: vec![0.0; observation_dim],
            a: vec![0.0; act_dim],
            action: vec![0.0; act_dim],
            colored: (noise_beta > 0.0)
                .then(|| ColoredNoise::new(noise_beta, act_dim, max_steps as usize)),
            eps: vec![0.0; act_dim],
        }
    }
}

impl Session<'_> {
    /// Collects training episode `episode` into the replay buffer and returns its record.
    pub(super) fn collect_episode(&mut self, episode: usize) -> Result<EpisodeRecord, TrainError> {
        let cfg = self.config;
        let mut curriculum_episode = false;
        if let Some(worlds) = self.worlds.as_mut() {
            let ep = worlds.draw(&mut self.rng.explore)?;
            let limit = cfg
                .env
                .max_steps
                .limit(ep.optimal_length, self.env.max_action());
            self.env.set_map(ep.map, ep.start, ep.goal)?;
            self.env.set_step_limit(limit);
        } else {
            let rng = &mut self.rng.explore;
            let from_curriculum = match (&self.curriculum, &self.field) {
                (Some(c), Some(field)) if c.pick(rng) => c.draw(self.map, field, rng),
                _ => None,
            };
            curriculum_episode = from_curriculum.is_some();
            let (start, goal) = match from_curriculum {
                Some(start) => (start, self.map.goal()),
                None => self.starts.sample(self.map, rng),
            };
            self.env.reset_to(start, goal)?;
        }
        let act = &mut self.acting;
        self.env.write_observation(&mut act.observation);
        let mut ep = Episode::new(
            self.env.desired_goal(),
            &act.observation,
            self.env.achieved_goal(),
        );
        let learning = self.buffer.num_episodes() >= cfg.train.minimal_episodes.max(1);
        let mut ret = 0.0;
        self.learner.start_episode();
        if let Some(noise) = act.colored.as_mut() {
            noise.reset(&mut self.rng.act);
        }
        let max_action = self.env.max_action();
        let od = act.observation.len();
        let goal = self.env.desired_goal();
        let reached = loop {
            // The agent's input: the observation already written for this state (at the
            // reset or after the last step; its readings are not cast again), then the goal.
            act.obs[..od].copy_from_slice(&act.observation);
            self.env
                .write_goal(self.env.achieved_goal(), goal, &mut act.obs[od..]);
            if !learning && cfg.train.warmup == Warmup::Uniform {
                for v in act.a.iter_mut() {
                    *v = self.rng.act.random_range(-1.0f32..=1.0);
                }
            } else if let Some(noise) = act.colored.as_mut() {
                noise.next(&mut self.rng.act, &mut act.eps);
                self.agent.act_with_noise(&act.obs, &act.eps, &mut act.a);
            } else {
                self.agent
                    .act(&act.obs, true, &mut self.rng.act, &mut act.a);
            }
            for (o, &v) in act.action.iter_mut().zip(&act.a) {
                *o = f64::from(v) * max_action;
            }
            let s = self.env.step(&act.action)?;
            self.env_steps += 1;
            ret += s.reward;
            self.env.write_observation(&mut act.observation);
            ep.push_step(&act.a, &act.observation, s.achieved, s.collided);
            if cfg.train.schedule == Schedule::PerStep && learning {
                let n = self.learner.owed_per_step(cfg.train.utd_ratio);
                self.learner.learn(
                    self.agent.as_mut(),
                    &mut self.buffer,
                    &mut self.batch,
                    &mut self.rng,
                    n,
                    episode,
                )?;
            }
            if s.done() {
                ep.struck = s.struck;
                break s.reached();
            }
        };
        let record = EpisodeRecord {
            episode,
            ret,
            steps: self.env.steps(),
            reached,
            collisions: self.env.collisions(),
            path_length: self.env.path_length(),
        };
        if let Some(shaping) = &cfg.train.shaping {
            ep.potentials = match &self.field {
                // One map, towards its goal: the field built once for the run.
                Some(field) if field.goal() == ep.desired_goal => {
                    shaping.potentials_in(field, &ep.achieved, max_action)
                }
                _ => shaping.potentials(self.env.map(), ep.desired_goal, &ep.achieved, max_action),
            };
        }
        if curriculum_episode {
            if let (Some(c), Some(field)) = (self.curriculum.as_mut(), &self.field) {
                c.record(reached, field.bound());
            }
        }
        self.buffer.push_episode(ep)?;
        Ok(record)
    }
}
