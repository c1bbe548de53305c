//! Greedy evaluation (PATHWORLD.md, "What is measured"): the deterministic policy from the
//! start, at most `max_steps` steps; it succeeds when it reaches the goal with zero
//! collisions.

use std::sync::Arc;

use rlpath_agents::{Agent, AgentRng};
use rlpath_env::{Env, PathWorld};
use rlpath_map::Point;

use crate::error::TrainError;
use crate::files::SavedRun;
use crate::streams::Streams;

/// One greedy episode.
#[derive(Clone, Debug, PartialEq)]
pub struct Rollout {
    pub reached: bool,
    pub collisions: u32,
    pub steps: u32,
    #[doc(alias = "return")]
    pub ret: f64,
    pub path_length: f64,
    /// Every position after an accepted move, from the start.
    pub waypoints: Vec<Point>,
    /// The position at every time, from the start: one per step, blocked ones included
    /// (what an animation shows, in step with the movers).
    pub trajectory: Vec<Point>,
}

impl Rollout {
    /// No episode (an evaluation over no maps).
    pub fn empty() -> Self {
        Self {
            reached: false,
            collisions: 0,
            steps: 0,
            ret: 0.0,
            path_length: 0.0,
            waypoints: Vec::new(),
            trajectory: Vec::new(),
        }
    }

    /// Reached the goal with zero collisions.
    pub fn success(&self) -> bool {
        self.reached && self.collisions == 0
    }
}

/// Runs the agent's deterministic policy for one episode from the env's start.
pub fn greedy_rollout(
    agent: &mut dyn Agent,
    env: &mut PathWorld,
    rng: &mut AgentRng,
) -> Result<Rollout, TrainError> {
    env.reset();
    let mut obs = vec![0.0f32; env.obs_dim()];
    let mut a = vec![0.0f32; env.action_dim()];
    let mut action = vec![0.0f64; env.action_dim()];
    let m = env.max_action();
    let mut waypoints = vec![env.position()];
    let mut trajectory = vec![env.position()];
    let mut ret = 0.0;
    loop {
        env.write_obs(&mut obs);
        agent.act(&obs, false, rng, &mut a);
        for (o, &v) in action.iter_mut().zip(&a) {
            *o = f64::from(v) * m;
        }
        let s = env.step(&action)?;
        ret += s.reward;
        if !s.collided {
            waypoints.push(s.achieved);
        }
        trajectory.push(s.achieved);
        if s.done() {
            return Ok(Rollout {
                reached: s.reached(),
                collisions: env.collisions(),
                steps: env.steps(),
                ret,
                path_length: env.path_length(),
                waypoints,
                trajectory,
            });
        }
    }
}

/// The greedy episode of a saved run's checkpoint on its map (`saved.map`), with the run's
/// environment and observation settings, its seed's action stream and the step limit of
/// its evaluations (with `env.max_steps = "auto"`, from `optimal_length`, the exact
/// shortest path's length on the map): what `rlpath eval` shows.
pub fn saved_run_rollout(saved: &SavedRun, optimal_length: f64) -> Result<Rollout, TrainError> {
    let mut env = PathWorld::with_observation(
        Arc::new(saved.map.clone()),
        saved.config.env.clone(),
        saved.config.observation.clone(),
    )?;
    // As in training: not the 100 steps the environment starts with under "auto", which
    // would cut a long map's episode short.
    let limit = saved
        .config
        .env
        .max_steps
        .limit(optimal_length, env.max_action());
    env.set_step_limit(limit);
    let mut agent = saved.agent()?;
    let mut rng = Streams::new(saved.config.seed).act;
    greedy_rollout(agent.as_mut(), &mut env, &mut rng)
}
