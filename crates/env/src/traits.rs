//! [`Env`] and [`GoalEnv`]: the interfaces the replay buffers and trainers program against.

use rlpath_map::Point;

use crate::error::Error;
use crate::reward::RewardFn;

/// What one step returns. The agent's next input is read with [`Env::write_obs`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub reward: f64,
    /// The goal was reached, or a mover struck the robot (`struck`): the episode ends and
    /// is *not* bootstrapped.
    pub terminated: bool,
    /// `max_steps` were taken without reaching the goal: the episode ends but the value
    /// of the last state is bootstrapped. Never true together with `terminated`.
    pub truncated: bool,
    /// The move was blocked (left the shrunk world or entered a grown obstacle).
    pub collided: bool,
    /// A mover met the robot during the step (`crate::world`'s rule for movers): the
    /// episode ends as a failure, with `r_collision`.
    pub struck: bool,
    /// The position after the step (the achieved goal).
    pub achieved: Point,
    /// Distance moved in this step (0 for a blocked move).
    pub moved: f64,
}

impl Step {
    /// The episode is over, either way.
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }

    /// The episode ended at the goal (terminated, and not by a mover).
    pub fn reached(&self) -> bool {
        self.terminated && !self.struck
    }
}

/// A reinforcement-learning environment with continuous actions and `f32` inputs.
pub trait Env {
    /// Length of the agent's input vector.
    fn obs_dim(&self) -> usize;
    /// Number of action components.
    fn action_dim(&self) -> usize;
    /// Largest absolute value of an action component (actions are clipped to it).
    fn max_action(&self) -> f64;
    /// Starts a new episode.
    fn reset(&mut self);
    /// Applies one action. A non-finite action, a wrong length, or a step after the
    /// episode ended is an error, and leaves the state unchanged.
    fn step(&mut self, action: &[f64]) -> Result<Step, Error>;
    /// Writes the agent's input for the current state into `out[..obs_dim()]`.
    fn write_obs(&self, out: &mut [f32]);
}

/// A goal-conditioned environment in the sense of hindsight experience replay: the
/// agent's input is a goal-free observation followed by the scaled desired goal, and the
/// reward is a pure function of (achieved goal, desired goal, collided).
pub trait GoalEnv: Env {
    /// Length of the goal-free observation; `obs_dim() = observation_dim() + goal_dim()`.
    fn observation_dim(&self) -> usize;
    /// Length of the goal as the agent sees it in the input.
    fn goal_dim(&self) -> usize;
    /// The goal the robot currently achieves: its position.
    fn achieved_goal(&self) -> Point;
    /// The goal of this episode.
    fn desired_goal(&self) -> Point;
    /// The pure reward function (also decides `terminated` through [`RewardFn::reached`]).
    fn reward_fn(&self) -> RewardFn;
    /// `reward(achieved, desired, collided)`.
    fn compute_reward(&self, achieved: Point, desired: Point, collided: bool) -> f64 {
        self.reward_fn().reward(achieved, desired, collided)
    }
    /// Writes the goal-free observation of the current state into `out[..observation_dim()]`.
    fn write_observation(&self, out: &mut [f32]);
    /// Writes `goal` as the agent sees it from position `at` into `out[..goal_dim()]`
    /// (the position observations ignore `at`; the `ego` one sees the goal relative to it).
    fn write_goal(&self, at: Point, goal: Point, out: &mut [f32]);
}
