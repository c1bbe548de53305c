//! The baselines among moving obstacles ([`ReactiveKind`]) on a benchmark episode, stepped
//! in the same [`PathWorld`] as the policy: the same swept test against the movers in
//! continuous time, the same step limit, success only with no blocked move and no strike.

use std::time::Instant;

use rlpath_env::{Env, EnvConfig, MaxSteps, PathWorld};
use rlpath_map::Point;
use rlpath_planners::{Reactive, ReactiveKind};
use rlpath_train::metrics::spl_term;

use super::{base, stepped_length_to_region, BenchEpisode, EpisodeResult};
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
            r.path_to_region = stepped_length_to_region(
                r.path_length,
                &trajectory,
                ep.goal,
                ep.map.goal_tolerance(),
                s.reached(),
            );
            r.steps = world.steps();
            r.spl = spl_term(r.success, r.optimal_to_region, r.path_to_region);
            r.seconds_per_decision = seconds / f64::from(world.steps().max(1));
            return Ok((r, trajectory));
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use rlpath_map::parse_map;
    use rlpath_planners::exact_shortest_path;

    use super::*;

    #[test]
    fn the_exact_path_followed_step_by_step_scores_an_spl_of_one() {
        // A static map: the follower of the exact path walks it in steps of 1 and ends
        // inside the goal region. Cut where its last step enters the region, its path is
        // the optimum to the region, as the exact planner's polyline is, so both score 1;
        // counted to where the last step ends, it would score less.
        let map = parse_map(
            "width = 20.0\nheight = 20.0\nrobot_radius = 0.25\ngoal_tolerance = 0.5\n\
             start = [2.0, 2.0]\ngoal = [17.3, 16.1]\n\
             [[obstacles]]\nmin = [6.0, 4.0]\nmax = [9.0, 10.0]\n\
             [[obstacles]]\nmin = [11.0, 10.0]\nmax = [15.0, 12.0]\n",
            None,
        )
        .expect("map");
        let optimal = exact_shortest_path(&map).expect("a path").length;
        let ep = BenchEpisode {
            group: "g".into(),
            start: map.start(),
            goal: map.goal(),
            map: Arc::new(map),
            optimal_length: optimal,
            published_length: None,
        };
        let (r, trajectory) =
            run_reactive(&ep, 0, ReactiveKind::FollowExact, &default_env()).expect("runs");
        assert!(r.success, "{r:?}");
        assert!(
            (r.path_to_region - r.optimal_to_region).abs() < 1e-9,
            "{r:?}"
        );
        assert!((r.spl - 1.0).abs() < 1e-9, "{r:?}");
        assert!(r.path_length > r.path_to_region + 1e-6, "{r:?}");
        assert!((r.optimal_to_region - (optimal - 0.5)).abs() < 1e-12);
        assert!(trajectory.len() >= 2);
    }
}
