//! An episode that a mover ended: its last step is terminal with `r_collision` for every
//! goal it is relabelled with (a strike is a failure whatever the goal), the others as
//! always.

use std::sync::Arc;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_env::{Env, EnvConfig, GoalEnv, PathWorld};
use rlpath_map::parse_map;
use rlpath_replay::{Batch, Capacity, Episode, GoalSource, GoalStrategy, HerBuffer, HerConfig};

#[test]
fn a_strike_is_terminal_with_the_collision_reward_for_every_goal() {
    let src = "start = [1, 5]\ngoal = [9, 5]\nwidth = 10\nheight = 10\n\
               [[movers]]\nsize = [1, 1]\npath = [[5, 1], [5, 9]]\nspeed = 1\n";
    let map = Arc::new(parse_map(src, None).expect("valid map"));
    let mut env = PathWorld::new(map, EnvConfig::paper()).expect("env");
    let od = env.observation_dim();
    let mut o = vec![0.0f32; od];
    env.write_observation(&mut o);
    let mut ep = Episode::new(env.desired_goal(), &o, env.achieved_goal());
    loop {
        let s = env.step(&[1.0, 0.0]).expect("step");
        env.write_observation(&mut o);
        ep.push_step(&[1.0, 0.0], &o, s.achieved, s.collided);
        if s.done() {
            assert!(s.struck, "the mover meets the robot on its fourth step");
            ep.struck = true;
            break;
        }
    }
    let steps = ep.num_steps();
    assert_eq!(steps, 4);
    let mut buf = HerBuffer::new(
        HerConfig {
            strategy: GoalStrategy::Future,
            k: 4,
            capacity: Capacity::Episodes(10),
            n_step: 1,
            priority: None,
            ..HerConfig::default()
        },
        0.98,
        od,
        env.action_dim(),
        env.reward_fn(),
        crate::common::goals(),
    )
    .expect("buffer");
    buf.push_episode(ep).expect("valid episode");
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut batch = Batch::new(64, env.obs_dim(), env.action_dim());
    let mut info = Vec::new();
    let (mut last, mut relabelled) = (0, 0);
    for _ in 0..10 {
        buf.sample_with_info(&mut rng, &mut batch, &mut info)
            .expect("sample");
        for (i, s) in info.iter().enumerate() {
            if s.step + 1 == steps {
                last += 1;
                relabelled += usize::from(s.goal_source != GoalSource::Desired);
                assert!(s.terminated && batch.terminated[i] == 1.0, "{s:?}");
                assert_eq!(s.reward, -10.0, "{s:?}");
            } else if s.goal_source == GoalSource::Desired {
                assert!(!s.terminated && s.reward == -1.0, "{s:?}");
            }
        }
    }
    assert!(
        last > 0 && relabelled > 0,
        "{last} last-step samples, {relabelled} relabelled"
    );
}
