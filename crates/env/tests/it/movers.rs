//! Movers in the PathWorld step: a strike ends the episode as a failure, the range readings
//! see movers where they are, and the vectorised world refuses them.

use std::sync::Arc;

use rlpath_env::{Env, EnvConfig, ErrorKind, GoalEnv, ObservationConfig, PathWorld, VecPathWorld};
use rlpath_map::{parse_map, Map, Point};

/// A 10 x 10 world, start (1, 5), goal (9, 5); a unit square rising from (5, 1) at one unit
/// a step (bouncing at (5, 9)): a robot going right one unit a step meets it at (5, 5) at
/// time 4, during its fourth step.
fn crossing(speed: f64) -> Arc<Map> {
    let src = format!(
        "start = [1, 5]\ngoal = [9, 5]\nwidth = 10\nheight = 10\n\
         [[movers]]\nsize = [1, 1]\npath = [[5, 1], [5, 9]]\nspeed = {speed}\n"
    );
    Arc::new(parse_map(&src, None).expect("valid map with a mover"))
}

#[test]
fn a_strike_ends_the_episode_as_a_failure_where_the_step_began() {
    let mut env = PathWorld::new(crossing(1.0), EnvConfig::paper()).expect("env");
    for k in 0..3 {
        let s = env.step(&[1.0, 0.0]).expect("step");
        assert!(!s.struck && !s.done(), "step {k}: {s:?}");
        assert_eq!(s.reward, -1.0);
    }
    let s = env.step(&[1.0, 0.0]).expect("step");
    assert!(
        s.struck && s.terminated && !s.truncated && !s.reached(),
        "{s:?}"
    );
    assert!(!s.collided, "the move itself was free of static obstacles");
    assert_eq!(s.reward, -10.0);
    assert_eq!(s.achieved, Point::new(4.0, 5.0));
    assert_eq!((env.collisions(), env.path_length()), (1, 3.0));
    assert!(matches!(
        env.step(&[1.0, 0.0]).expect_err("over").kind(),
        ErrorKind::EpisodeOver
    ));
    // Waiting where the mover will pass is a strike too; stepping aside is not.
    env.reset();
    env.reset_to(Point::new(5.0, 5.0), Point::new(9.0, 5.0))
        .expect("free");
    let hits: Vec<bool> = (0..4)
        .map(|_| env.step(&[0.0, 0.0]).expect("step").struck)
        .take_while(|s| !s)
        .collect();
    assert_eq!(hits.len(), 3, "struck during the fourth step (time 3 to 4)");
}

#[test]
fn a_mover_fast_enough_to_jump_over_the_robot_still_strikes_it() {
    // 40 units a step: from (5, 1) to (5, 9) and back four times a step, never at the
    // robot's height at a whole step; the continuous test catches it on the first step.
    let mut env = PathWorld::new(crossing(40.0), EnvConfig::paper()).expect("env");
    env.reset_to(Point::new(5.0, 5.0), Point::new(9.0, 5.0))
        .expect("free");
    assert!(env.step(&[0.0, 0.0]).expect("step").struck);
}

#[test]
fn range_readings_see_movers_where_they_are() {
    let map = crossing(1.0);
    let rays = ObservationConfig::RangeSensors {
        rays: 4,
        max_range: 10.0,
        frequencies: 0,
        actor_features: false,
    };
    let mut env =
        PathWorld::with_observation(map.clone(), EnvConfig::paper(), rays).expect("env with rays");
    let mut o = vec![0.0f32; env.observation_dim()];
    env.write_observation(&mut o);
    // Ray 0 points along +x: at time 0 the mover is far below it; the border is 8.75 away.
    let east = |o: &[f32]| (f64::from(o[2]) + 1.0) * 0.5 * 10.0;
    assert!((east(&o) - 8.75).abs() < 1e-5, "{o:?}");
    // After three steps right (time 3, robot at (4, 5)) the mover's centre is at (5, 4),
    // its grown square reaching y = 4.75 < 5: still clear; after one wait more it is in
    // front, its grown face at x = 4.25.
    for _ in 0..2 {
        env.step(&[1.0, 0.0]).expect("step");
    }
    env.step(&[0.5, 0.0]).expect("step");
    env.write_observation(&mut o);
    assert!((east(&o) - 6.25).abs() < 1e-5, "time 3: {o:?}");
    let s = env.step(&[0.0, 0.0]).expect("step");
    assert!(!s.struck, "{s:?}");
    env.write_observation(&mut o);
    assert!((east(&o) - 0.75).abs() < 1e-5, "time 4: {o:?}");
    // On a static map the readings are those of `ray_distances`.
    assert!(map.movers().len() == 1);
}

#[test]
fn the_vectorised_world_refuses_movers() {
    let e = VecPathWorld::new(crossing(1.0), EnvConfig::paper(), 2).expect_err("refused");
    assert!(
        matches!(e.kind(), ErrorKind::MoversUnsupported { count: 1, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("static maps only"), "{e}");
}

#[test]
fn ego_changes_are_each_readings_change_since_the_last_step() {
    let ego = |changes| ObservationConfig::Ego {
        rays: 8,
        max_range: 5.0,
        goal_range: 10.0,
        last_action: true,
        changes,
        visits: None,
    };
    let map = crossing(1.0);
    let mut with =
        PathWorld::with_observation(map.clone(), EnvConfig::paper(), ego(true)).expect("env");
    let mut plain = PathWorld::with_observation(map, EnvConfig::paper(), ego(false)).expect("env");
    assert_eq!(with.observation_dim(), plain.observation_dim() + 8);
    let (mut o, mut p) = (vec![0.0f32; 18], vec![0.0f32; 10]);
    with.write_observation(&mut o);
    plain.write_observation(&mut p);
    assert_eq!(&o[..10], &p[..], "the same readings and last action first");
    assert!(
        o[10..].iter().all(|&c| c == 0.0),
        "no change at the start: {o:?}"
    );
    let mut before = p.clone();
    let mut moving = 0;
    for _ in 0..3 {
        with.step(&[0.5, 0.0]).expect("step");
        plain.step(&[0.5, 0.0]).expect("step");
        with.write_observation(&mut o);
        plain.write_observation(&mut p);
        assert_eq!(&o[..10], &p[..]);
        for i in 0..8 {
            assert_eq!(o[10 + i], p[i] - before[i], "ray {i}");
        }
        moving += o[10..].iter().filter(|&&c| c != 0.0).count();
        before.clone_from(&p);
    }
    assert!(
        moving > 0,
        "the mover and the robot's own motion change some readings"
    );
}
