//! Property tests of the PathWorld step (PATHWORLD.md, "One step").

use std::sync::Arc;

use proptest::prelude::*;
use rlpath_env::{
    ActionClip, Env, EnvConfig, ErrorKind, GoalEnv, PathWorld, RewardFn, VecPathWorld, VecStep,
};
use rlpath_map::{parse_map, Map, MapSpec, ObstacleSpec, Point};

fn map1() -> Arc<Map> {
    let src = include_str!("../../../../maps/map1.toml");
    Arc::new(parse_map(src, None).expect("bundled map1 is valid"))
}

fn action() -> impl Strategy<Value = [f64; 2]> {
    // Wider than [-1, 1] so clipping is exercised too.
    [-1.5f64..1.5, -1.5f64..1.5]
}

/// A map with one vertical wall of the given thickness at x = 5 across the whole height.
fn walled(thickness: f64) -> Arc<Map> {
    Arc::new(
        Map::new(MapSpec {
            name: "wall".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.0,
            start: [1.0, 5.0],
            goal: [9.0, 5.0],
            goal_tolerance: 0.5,
            obstacles: vec![ObstacleSpec {
                min: [5.0, 0.0],
                max: [5.0 + thickness, 10.0],
            }],
            movers: Vec::new(),
        })
        .expect("valid wall map"),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn accepted_moves_stay_free_and_blocked_moves_stay_put(
        actions in prop::collection::vec(action(), 1..100)
    ) {
        let map = map1();
        let mut env = PathWorld::new(map.clone(), EnvConfig::paper()).unwrap();
        let mut sum = 0.0;
        for a in actions {
            let before = env.position();
            let s = env.step(&a).unwrap();
            prop_assert!(!(s.terminated && s.truncated));
            if s.collided {
                prop_assert_eq!(env.position(), before);
                prop_assert_eq!(s.moved, 0.0);
            } else {
                prop_assert!(map.point_free(env.position()));
                prop_assert!(map.segment_free(before, env.position()));
                let clipped = Point::new(a[0].clamp(-1.0, 1.0), a[1].clamp(-1.0, 1.0));
                prop_assert_eq!(env.position(), before + clipped);
                prop_assert!((s.moved - clipped.norm()).abs() < 1e-12);
            }
            sum += s.moved;
            prop_assert!((env.path_length() - sum).abs() < 1e-9);
            if s.done() { break; }
        }
    }

    #[test]
    fn a_wall_thinner_than_a_step_is_never_crossed(
        thickness in 0.001f64..0.9,
        x0 in 4.1f64..4.999,
        y0 in 1.0f64..9.0,
        ax in 0.0f64..1.0,
        ay in -1.0f64..1.0,
    ) {
        let map = walled(thickness);
        let p = Point::new(x0, y0);
        let q = p + Point::new(ax, ay);
        let mut env = PathWorld::new(map.clone(), EnvConfig::paper()).unwrap();
        env.reset_to(p, map.goal()).unwrap();
        let s = env.step(&[ax, ay]).unwrap();
        if q.x > 5.0 {
            prop_assert!(s.collided, "crossed the wall from {:?} to {:?}", p, q);
            prop_assert_eq!(env.position(), p);
        } else {
            prop_assert!(!s.collided);
        }
    }

    #[test]
    fn batched_reward_equals_single(
        pts in prop::collection::vec(([0.0f64..20.0, 0.0f64..20.0], [0.0f64..20.0, 0.0f64..20.0], any::<bool>()), 0..64)
    ) {
        let f = RewardFn { r_goal: 10.0, r_collision: -10.0, r_step: -1.0, tolerance: 0.5 };
        let achieved: Vec<Point> = pts.iter().map(|p| Point::from(p.0)).collect();
        let desired: Vec<Point> = pts.iter().map(|p| Point::from(p.1)).collect();
        let collided: Vec<bool> = pts.iter().map(|p| p.2).collect();
        let mut out = vec![0.0; pts.len()];
        f.reward_batch(&achieved, &desired, &collided, &mut out);
        for i in 0..pts.len() {
            prop_assert_eq!(out[i], f.reward(achieved[i], desired[i], collided[i]));
        }
    }

    #[test]
    fn vectorised_equals_single_step_for_step(
        actions in prop::collection::vec(prop::collection::vec(action(), 13), 1..150),
        disk in any::<bool>(),
    ) {
        let map = map1();
        // One full block of the collision kernel's lanes and a remainder.
        let n = 13;
        let cfg = EnvConfig {
            action_clip: if disk { ActionClip::Disk } else { ActionClip::Box },
            ..EnvConfig::paper()
        };
        let mut singles: Vec<PathWorld> =
            (0..n).map(|_| PathWorld::new(map.clone(), cfg.clone()).unwrap()).collect();
        let mut venv = VecPathWorld::new(map.clone(), cfg.clone(), n).unwrap();
        let mut out = VecStep::new(n);
        for step in actions {
            let flat: Vec<f64> = step.iter().flat_map(|a| a.iter().copied()).collect();
            venv.step(&flat, &mut out).unwrap();
            for i in 0..n {
                let s = singles[i].step(&step[i]).unwrap();
                prop_assert_eq!(out.reward[i], s.reward);
                prop_assert_eq!(out.terminated[i], s.terminated);
                prop_assert_eq!(out.truncated[i], s.truncated);
                prop_assert_eq!(out.collided[i], s.collided);
                prop_assert_eq!(Point::new(out.achieved_x[i], out.achieved_y[i]), s.achieved);
                if s.done() {
                    prop_assert_eq!(out.episode_steps[i], singles[i].steps());
                    prop_assert_eq!(out.episode_path_length[i], singles[i].path_length());
                    singles[i].reset();
                }
                prop_assert_eq!(venv.position(i), singles[i].position());
            }
        }
    }
}

proptest! {
    #[test]
    fn disk_clipped_moves_are_never_longer_than_max_action(
        actions in prop::collection::vec(action(), 1..60)
    ) {
        let cfg = EnvConfig { action_clip: ActionClip::Disk, ..EnvConfig::paper() };
        let mut env = PathWorld::new(map1(), cfg).unwrap();
        for a in actions {
            let s = env.step(&a).unwrap();
            prop_assert!(s.moved <= 1.0 + 1e-12);
            if s.done() { break; }
        }
    }
}

#[test]
fn observation_is_scaled_position_and_goal() {
    let env = PathWorld::new(map1(), EnvConfig::paper()).unwrap();
    let mut obs = [0.0f32; 4];
    env.write_obs(&mut obs);
    assert_eq!(obs, [-0.9, -0.9, 0.1, 0.7]);
    assert_eq!(env.obs_dim(), 4);
    assert_eq!(env.observation_dim() + env.goal_dim(), env.obs_dim());
}

#[test]
fn reaching_the_goal_terminates_with_the_goal_reward() {
    let map = map1();
    let mut env = PathWorld::new(map.clone(), EnvConfig::paper()).unwrap();
    // Start next to the goal.
    env.reset_to(Point::new(11.0, 16.0), map.goal()).unwrap();
    let s = env.step(&[0.0, 0.6]).unwrap();
    assert!(s.terminated && !s.truncated);
    assert_eq!(s.reward, 10.0);
    assert_eq!(
        env.step(&[0.0, 0.1]).unwrap_err().kind(),
        &ErrorKind::EpisodeOver
    );
}

#[test]
fn time_out_truncates_and_is_not_terminated() {
    let cfg = EnvConfig {
        max_steps: rlpath_env::MaxSteps::Fixed(3),
        ..EnvConfig::paper()
    };
    let mut env = PathWorld::new(map1(), cfg).unwrap();
    let a = [0.1, 0.0];
    assert!(!env.step(&a).unwrap().done());
    assert!(!env.step(&a).unwrap().done());
    let s = env.step(&a).unwrap();
    assert!(s.truncated && !s.terminated);
    assert_eq!(s.reward, -1.0);
}

#[test]
fn collision_costs_the_collision_reward() {
    let mut env = PathWorld::new(map1(), EnvConfig::paper()).unwrap();
    // (1, 1) moving left leaves the shrunk world (x < 0.25).
    let s = env.step(&[-1.0, 0.0]).unwrap();
    assert!(s.collided);
    assert_eq!(s.reward, -10.0);
    assert_eq!(env.collisions(), 1);
    assert_eq!(env.position(), Point::new(1.0, 1.0));
}

#[test]
fn non_finite_actions_are_errors_not_clips() {
    let mut env = PathWorld::new(map1(), EnvConfig::paper()).unwrap();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let e = env.step(&[0.5, bad]).unwrap_err();
        assert!(matches!(
            e.kind(),
            ErrorKind::NonFiniteAction { component: 1, .. }
        ));
    }
    assert_eq!(env.steps(), 0, "a rejected action does not count as a step");
    let mut venv = VecPathWorld::new(map1(), EnvConfig::paper(), 2).unwrap();
    let mut out = VecStep::new(2);
    let e = venv.step(&[0.1, 0.1, f64::NAN, 0.0], &mut out).unwrap_err();
    assert!(matches!(
        e.kind(),
        ErrorKind::NonFiniteAction {
            instance: 1,
            component: 0,
            ..
        }
    ));
    assert_eq!(
        venv.position(0),
        Point::new(1.0, 1.0),
        "no instance moves on an error"
    );
}

#[test]
fn wrong_action_length_is_an_error() {
    let mut env = PathWorld::new(map1(), EnvConfig::paper()).unwrap();
    assert!(matches!(
        env.step(&[0.5]).unwrap_err().kind(),
        ErrorKind::ActionShape {
            expected: 2,
            found: 1
        }
    ));
}

#[test]
fn reset_to_rejects_positions_inside_obstacles() {
    let mut env = PathWorld::new(map1(), EnvConfig::paper()).unwrap();
    let e = env
        .reset_to(Point::new(2.0, 10.0), Point::new(11.0, 17.0))
        .unwrap_err();
    assert!(e.to_string().contains("start"));
}

#[test]
fn range_sensors_see_the_border() {
    use rlpath_env::ObservationConfig;
    let cfg = ObservationConfig::RangeSensors {
        rays: 4,
        max_range: 5.0,
        frequencies: 0,
        actor_features: false,
    };
    let env = PathWorld::with_observation(map1(), EnvConfig::paper(), cfg).unwrap();
    assert_eq!(env.obs_dim(), 8);
    let mut obs = [0.0f32; 8];
    env.write_obs(&mut obs);
    // From (1, 1): +x free for 5 (capped) -> 1.0; -x hits the border after 0.75.
    assert_eq!(obs[2], 1.0);
    assert!((obs[4] - (2.0 * 0.75 / 5.0 - 1.0) as f32).abs() < 1e-6);
    assert_eq!(&obs[6..], &[0.1, 0.7]);
}

#[test]
fn each_vector_instance_truncates_at_its_own_step_limit() {
    // `auto` starts every instance at its minimum (100); the limits set per instance then
    // truncate each at its own count, as the single world's `set_step_limit` does.
    let config = EnvConfig {
        max_steps: rlpath_env::MaxSteps::Auto,
        ..EnvConfig::paper()
    };
    let mut venv = VecPathWorld::new(map1(), config, 3).unwrap();
    assert_eq!(venv.step_limit(2), 100);
    venv.set_step_limit(0, 3);
    venv.set_step_limit(1, 5);
    venv.set_step_limit(2, 0); // at least one step
    assert_eq!(
        (venv.step_limit(0), venv.step_limit(1), venv.step_limit(2)),
        (3, 5, 1)
    );
    let mut out = VecStep::new(3);
    let mut ended = [Vec::new(), Vec::new(), Vec::new()];
    for t in 1..=10u32 {
        // Standing still: no instance reaches its goal.
        venv.step(&[0.0; 6], &mut out).unwrap();
        for (i, e) in ended.iter_mut().enumerate() {
            if out.truncated[i] {
                assert_eq!(out.episode_steps[i], *[3, 5, 1].get(i).unwrap());
                e.push(t);
            }
        }
    }
    assert_eq!(ended[0], [3, 6, 9]);
    assert_eq!(ended[1], [5, 10]);
    assert_eq!(ended[2], (1..=10).collect::<Vec<_>>());
}
