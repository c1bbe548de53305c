//! With the real goal (k = 0), the HER buffer reproduces exactly the rewards and
//! terminations a real PathWorld episode on map1 gave, including a step that ends a hair
//! outside the goal tolerance, where a position rounded to f32 would count as reached.

use std::collections::HashMap;
use std::sync::Arc;

use crate::common::map1;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rlpath_env::{Env, EnvConfig, GoalEnv, PathWorld, Step};
use rlpath_map::Point;
use rlpath_replay::{Batch, Capacity, Episode, GoalSource, GoalStrategy, HerBuffer, HerConfig};

/// Runs one episode with `actions` (stopping early if it ends) and records it as the
/// trainer would, with the env's own step results.
fn record(env: &mut PathWorld, actions: &[[f64; 2]]) -> (Episode, Vec<Step>) {
    let od = env.observation_dim();
    let mut o = vec![0.0f32; od];
    env.write_observation(&mut o);
    let mut ep = Episode::new(env.desired_goal(), &o, env.achieved_goal());
    let mut steps = Vec::new();
    for a in actions {
        let s = env.step(a).expect("finite action");
        env.write_observation(&mut o);
        ep.push_step(
            &[a[0] as f32, a[1] as f32],
            &o,
            env.achieved_goal(),
            s.collided,
        );
        steps.push(s);
        if s.done() {
            break;
        }
    }
    (ep, steps)
}

#[test]
fn real_goal_rewards_and_terminations_match_the_env_bit_for_bit() {
    let map = Arc::new(map1());
    let mut env = PathWorld::new(map.clone(), EnvConfig::paper()).expect("env");
    let goal = map.goal();
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut episodes = Vec::new();

    // Random episodes from the start (the first action leaves the shrunk world).
    for _ in 0..4 {
        env.reset();
        let mut actions = vec![[-1.0, -1.0]];
        actions
            .extend((0..120).map(|_| [rng.random_range(-1.0..=1.0), rng.random_range(-1.0..=1.0)]));
        episodes.push(record(&mut env, &actions));
    }

    // A scripted episode next to the goal (11, 17): up to y = 16.5 - 2^-48, which is a
    // hair farther than the tolerance 0.5 in f64 but exactly 16.5 (reached) in f32; then
    // into the grown obstacle (13, 16)-(16, 19) (blocked); then onto the goal.
    let eps = 2f64.powi(-48);
    env.reset_to(Point::new(11.0, 14.0), goal)
        .expect("free start");
    let scripted = [
        [0.0, 1.0],
        [0.0, 1.0],
        [0.0, 0.5 - eps],
        [1.0, 0.0],
        [1.0, 0.0],
        [-1.0, 0.5],
    ];
    let (ep, steps) = record(&mut env, &scripted);
    let hair = ep.achieved[3];
    assert_eq!(hair, Point::new(11.0, 16.5 - eps));
    assert_eq!(steps[2].reward, -1.0, "a hair outside the tolerance");
    let env_reward = env.reward_fn();
    assert!(
        env_reward.reached(
            Point::new(f64::from(hair.x as f32), f64::from(hair.y as f32)),
            goal
        ),
        "the test needs a point that f32 storage would misjudge"
    );
    assert!(steps[4].collided && steps[4].reward == -10.0);
    assert!(steps[5].terminated && steps[5].reward == 10.0);
    episodes.push((ep, steps));

    // Expected per (episode id, step): what the env said.
    let mut expected: HashMap<(u64, usize), Step> = HashMap::new();
    let mut buf = HerBuffer::new(
        HerConfig {
            strategy: GoalStrategy::Future,
            k: 0,
            capacity: Capacity::Episodes(100),
            n_step: 1,
            priority: None,
            ..HerConfig::default()
        },
        0.98,
        env.observation_dim(),
        env.action_dim(),
        env_reward,
        crate::common::goals(),
    )
    .expect("buffer");
    for (id, (ep, steps)) in episodes.into_iter().enumerate() {
        for (t, s) in steps.into_iter().enumerate() {
            expected.insert((id as u64, t), s);
        }
        buf.push_episode(ep).expect("valid episode");
    }

    let mut batch = Batch::new(256, env.obs_dim(), env.action_dim());
    let mut info = Vec::new();
    let mut seen = HashMap::new();
    for _ in 0..40 {
        buf.sample_with_info(&mut rng, &mut batch, &mut info)
            .expect("sample");
        for (i, s) in info.iter().enumerate() {
            let step = expected[&(s.episode_id, s.step)];
            assert_eq!(s.goal_source, GoalSource::Desired);
            assert_eq!(s.goal, goal);
            assert_eq!(
                s.reward.to_bits(),
                step.reward.to_bits(),
                "episode {} step {}",
                s.episode_id,
                s.step
            );
            assert_eq!(batch.reward[i], step.reward as f32);
            assert_eq!(s.terminated, step.terminated);
            assert_eq!(batch.terminated[i], if step.terminated { 1.0 } else { 0.0 });
            // The agent's input is exactly what the env would have given.
            let row = batch.obs_row(i);
            let mut goal_scaled = [0.0f32; 2];
            env.write_goal(env.achieved_goal(), goal, &mut goal_scaled);
            assert_eq!(&row[2..], &goal_scaled);
            *seen.entry((s.episode_id, s.step)).or_insert(0) += 1;
        }
    }
    assert_eq!(seen.len(), expected.len(), "every transition was checked");
}
