//! The baselines among moving obstacles ([`ReactiveKind`]) on a benchmark episode, stepped
//! in the same [`PathWorld`] as the policy: the same swept test against the movers in
//! continuous time, the same step limit, success only with no blocked move and no strike.

use std::time::Instant;

use rlpath_env::{Env, EnvConfig, MaxSteps, PathWorld};
use rlpath_map::Point;
use rlpath_planners::{Reactive, ReactiveKind};
use rlpath_train::metrics::spl_term;

use super::{base, BenchEpisode, EpisodeResult};
use crate::error::ExperimentError;

/// The environment of the baselines when no policy gives one: the paper's world with
/// episodes that follow the map (`max_steps = "auto"`, as the navigator's).
pub fn default_env() -> EnvConfig {
    EnvConfig {
        max_steps: MaxSteps::Auto,
        ..EnvConfig::paper()
    }
}

/// One episode of baseline `kind`: its result and every position from the start.
///
/// # Errors
/// A start or goal that is not free on the episode's map.
pub fn run_reactive(
    ep: &BenchEpisode,
    index: usize,
    kind: ReactiveKind,
    env: &EnvConfig,
) -> Result<(EpisodeResult, Vec<Point>), ExperimentError> {
    let train_err = rlpath_train::TrainError::from;
    let mut world = PathWorld::new(ep.map.clone(), env.clone()).map_err(train_err)?;
    world.reset_to(ep.start, ep.goal).map_err(train_err)?;
    let m = world.max_action();
    world.set_step_limit(env.max_steps.limit(ep.optimal_length, m));
    let mut r = base(ep, index, kind.name());
    let mut controller = match Reactive::new(kind, &ep.map, ep.start, ep.goal, m) {
        Ok(c) => c,
        Err(_) => {
            // No static path to follow: the episode times out where it starts.
            r.timed_out = true;
            return Ok((r, vec![ep.start]));
        }
    };
    let mut trajectory = vec![ep.start];
    let mut seconds = 0.0;
    loop {
        let t0 = Instant::now();
        let a = controller.decide(&ep.map, world.position(), f64::from(world.steps()));
        seconds += t0.elapsed().as_secs_f64();
        let s = world.step(&[a.x, a.y]).map_err(train_err)?;
        trajectory.push(s.achieved);
        if s.done() {
            r.success = s.reached() && world.collisions() == 0;
            r.collided = world.collisions() > 0;
            r.struck = s.struck;
            r.timed_out = !s.reached() && !s.struck;
            r.path_length = world.path_length();
            r.steps = world.steps();
            r.spl = spl_term(r.success, r.optimal_to_region, r.path_length);
            r.seconds_per_decision = seconds / f64::from(world.steps().max(1));
            return Ok((r, trajectory));
        }
    }
}
