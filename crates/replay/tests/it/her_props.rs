//! Property tests of the HER buffer's invariants over random episodes: where relabelled
//! goals come from, rewards through the pure function, eviction, bad inputs.

use crate::common::{code, decode, episode, her, line_episode, scaled, ACT_DIM, REWARD};
use proptest::collection::vec;
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_map::Point;
use rlpath_replay::{Batch, Capacity, Episode, GoalSource, GoalStrategy, HerBuffer, HerSample};

/// What the test remembers of an episode it pushed.
#[derive(Clone, Debug)]
struct Raw {
    desired: Point,
    achieved: Vec<Point>,
    collided: Vec<bool>,
}

impl Raw {
    fn steps(&self) -> usize {
        self.collided.len()
    }
}

/// Points on a coarse grid (so that many achieved goals lie within the tolerance of one
/// another) or anywhere in the world.
fn point() -> impl Strategy<Value = Point> {
    prop_oneof![
        (0u8..12, 0u8..12)
            .prop_map(|(x, y)| Point::new(1.0 + f64::from(x) * 0.3, 1.0 + f64::from(y) * 0.3)),
        (0.0..20.0f64, 0.0..20.0f64).prop_map(|(x, y)| Point::new(x, y)),
    ]
}

fn raw_episode() -> impl Strategy<Value = Raw> {
    (1usize..50).prop_flat_map(|steps| {
        (point(), vec(point(), steps + 1), vec(any::<bool>(), steps)).prop_map(
            |(desired, achieved, collided)| Raw {
                desired,
                achieved,
                collided,
            },
        )
    })
}

fn strategy() -> impl Strategy<Value = GoalStrategy> {
    prop_oneof![
        Just(GoalStrategy::Future),
        Just(GoalStrategy::Final),
        Just(GoalStrategy::Episode),
        Just(GoalStrategy::Random),
    ]
}

fn fill(buf: &mut HerBuffer, raws: &[Raw], observation_dim: usize) {
    for (id, r) in raws.iter().enumerate() {
        buf.push_episode(episode(
            id as u64,
            r.desired,
            &r.achieved,
            &r.collided,
            observation_dim,
        ))
        .expect("valid episode");
    }
}

/// What a sampled row is checked against.
struct Expect<'a> {
    /// `raws[id]` is the episode with id `id`.
    raws: &'a [Raw],
    /// Ids of the episodes still in the buffer.
    stored: &'a [u64],
    strategy: GoalStrategy,
    k: u32,
    observation_dim: usize,
}

/// Checks row `i` of `batch` (described by `info`) against the episodes the test pushed.
fn check_row(x: &Expect, batch: &Batch, i: usize, info: &HerSample) -> Result<(), TestCaseError> {
    let (raws, stored, k) = (x.raws, x.stored, x.k);
    let od = x.observation_dim;
    let obs = batch.obs_row(i);
    let next_obs = batch.next_obs_row(i);
    // The row itself says which transition it is.
    let (id, t) = decode(obs[0]);
    prop_assert!(stored.contains(&id), "row from evicted episode {}", id);
    let ep = &raws[id as usize];
    prop_assert!(t < ep.steps());
    prop_assert_eq!((info.episode_id, info.step), (id, t));
    prop_assert_eq!(next_obs[0], code(id, t + 1));
    prop_assert!(obs[1..od]
        .iter()
        .chain(&next_obs[1..od])
        .all(|&v| v == 0.25));
    prop_assert_eq!(batch.action_row(i), &[code(id, t), -code(id, t)][..]);

    // obs and next_obs carry the same scaled goal.
    let g = info.goal;
    prop_assert_eq!(&obs[od..], &scaled(g)[..]);
    prop_assert_eq!(&next_obs[od..], &scaled(g)[..]);

    // Where the goal comes from.
    match info.goal_source {
        GoalSource::Desired => prop_assert_eq!(g, ep.desired),
        GoalSource::Achieved { episode_id, index } => {
            prop_assert!(k > 0, "relabelled with k = 0");
            let src = &raws[episode_id as usize];
            prop_assert_eq!(g, src.achieved[index]);
            let steps = ep.steps();
            match x.strategy {
                GoalStrategy::Future => {
                    prop_assert_eq!(episode_id, id);
                    prop_assert!((t + 1..=steps).contains(&index));
                    prop_assert!(ep.achieved[t + 1..].contains(&g));
                }
                GoalStrategy::Final => {
                    prop_assert_eq!(episode_id, id);
                    prop_assert_eq!(index, steps);
                    prop_assert_eq!(g, ep.achieved[steps]);
                }
                GoalStrategy::Episode => {
                    prop_assert_eq!(episode_id, id);
                    prop_assert!((1..=steps).contains(&index));
                    prop_assert!(ep.achieved[1..].contains(&g));
                }
                GoalStrategy::Random => {
                    prop_assert!(stored.contains(&episode_id));
                    prop_assert!((1..=src.steps()).contains(&index));
                    prop_assert!(stored
                        .iter()
                        .any(|&s| raws[s as usize].achieved[1..].contains(&g)));
                }
            }
        }
    }

    // Reward and termination through the pure function, on (ag_{t+1}, g, collided_t).
    let ag = ep.achieved[t + 1];
    let reward = REWARD.reward(ag, g, ep.collided[t]);
    let reached = REWARD.reached(ag, g);
    prop_assert_eq!(info.reward.to_bits(), reward.to_bits());
    prop_assert_eq!(batch.reward[i], reward as f32);
    prop_assert_eq!(info.terminated, reached);
    prop_assert_eq!(batch.terminated[i], if reached { 1.0 } else { 0.0 });
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn relabelled_goals_and_rewards_follow_the_strategy(
        raws in vec(raw_episode(), 1..12),
        strategy in strategy(),
        k in 0u32..6,
        observation_dim in 1usize..4,
        seed in any::<u64>(),
    ) {
        let mut buf = her(strategy, k, Capacity::Episodes(1000), observation_dim);
        fill(&mut buf, &raws, observation_dim);
        let total: usize = raws.iter().map(Raw::steps).sum();
        prop_assert_eq!(buf.num_episodes(), raws.len());
        prop_assert_eq!(buf.num_transitions(), total);
        let stored: Vec<u64> = (0..raws.len() as u64).collect();
        let expect = Expect { raws: &raws, stored: &stored, strategy, k, observation_dim };

        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut batch = Batch::new(96, observation_dim + 2, ACT_DIM);
        let mut info = Vec::new();
        for _ in 0..3 {
            buf.sample_with_info(&mut rng, &mut batch, &mut info).expect("sample");
            prop_assert_eq!(info.len(), batch.size);
            for (i, s) in info.iter().enumerate() {
                check_row(&expect, &batch, i, s)?;
            }
            if k == 0 {
                prop_assert!(info.iter().all(|s| s.goal_source == GoalSource::Desired));
            }
        }
    }

    #[test]
    fn eviction_drops_the_oldest_whole_episodes_and_never_exceeds_capacity(
        lengths in vec(1usize..40, 1..30),
        by_episodes in any::<bool>(),
        n_episodes in 1usize..10,
        n_transitions in 40usize..200,
        strategy in strategy(),
        seed in any::<u64>(),
    ) {
        let capacity = if by_episodes {
            Capacity::Episodes(n_episodes)
        } else {
            Capacity::Transitions(n_transitions)
        };
        let mut buf = her(strategy, 4, capacity, 2);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut batch = Batch::new(64, 4, ACT_DIM);
        let mut info = Vec::new();
        for (pushed, &steps) in lengths.iter().enumerate() {
            buf.push_episode(line_episode(pushed as u64, steps, 2)).expect("push");
            // The model: the longest suffix of the pushed episodes that fits.
            let mut expected = Vec::new();
            let mut sum = 0;
            for id in (0..=pushed).rev() {
                let fits = match capacity {
                    Capacity::Episodes(n) => expected.len() < n,
                    Capacity::Transitions(n) => sum + lengths[id] <= n,
                };
                if !fits {
                    break;
                }
                sum += lengths[id];
                expected.push(id as u64);
            }
            expected.reverse();
            let ids: Vec<u64> = (0..buf.num_episodes())
                .map(|i| buf.episode(i).expect("stored").id())
                .collect();
            prop_assert_eq!(&ids, &expected);
            prop_assert_eq!(buf.num_transitions(), sum);
            match capacity {
                Capacity::Episodes(n) => prop_assert!(buf.num_episodes() <= n),
                Capacity::Transitions(n) => prop_assert!(buf.num_transitions() <= n),
            }
            // Sampling never returns (or relabels from) an evicted episode.
            buf.sample_with_info(&mut rng, &mut batch, &mut info).expect("sample");
            for (i, s) in info.iter().enumerate() {
                let (id, _) = decode(batch.obs_row(i)[0]);
                prop_assert!(expected.contains(&id));
                if let GoalSource::Achieved { episode_id, .. } = s.goal_source {
                    prop_assert!(expected.contains(&episode_id));
                }
            }
        }
    }

    #[test]
    fn arbitrary_episodes_are_accepted_exactly_when_consistent(
        observation_dim in 1usize..4,
        n_obs in 0usize..16,
        n_achieved in 0usize..6,
        n_actions in 0usize..12,
        n_collided in 0usize..6,
        poison in 0usize..6,
        poison_at in any::<prop::sample::Index>(),
    ) {
        let mut ep = Episode {
            desired_goal: Point::new(3.0, 4.0),
            observations: vec![0.1; n_obs],
            achieved: vec![Point::new(1.0, 1.0); n_achieved],
            actions: vec![0.5; n_actions],
            collided: vec![false; n_collided],
            potentials: Vec::new(),
            struck: false,
        };
        // poison: 0 = none, 1..=4 = a non-finite value in one field, 5 = NaN goal.
        let poisoned = match poison {
            1 if n_obs > 0 => { ep.observations[poison_at.index(n_obs)] = f32::NAN; true }
            2 if n_achieved > 0 => { ep.achieved[poison_at.index(n_achieved)].x = f64::INFINITY; true }
            3 if n_actions > 0 => { ep.actions[poison_at.index(n_actions)] = f32::NEG_INFINITY; true }
            4 if n_achieved > 0 => { ep.achieved[poison_at.index(n_achieved)].y = f64::NAN; true }
            5 => { ep.desired_goal.y = f64::NAN; true }
            _ => false,
        };
        let steps = n_collided;
        let consistent = steps >= 1
            && n_actions == steps * ACT_DIM
            && n_achieved == steps + 1
            && n_obs == (steps + 1) * observation_dim;
        let mut buf = her(GoalStrategy::Future, 4, Capacity::Episodes(10), observation_dim);
        let result = buf.push_episode(ep);
        prop_assert_eq!(result.is_ok(), consistent && !poisoned, "{:?}", result);
        let stored = usize::from(result.is_ok());
        prop_assert_eq!(buf.num_episodes(), stored);
        prop_assert_eq!(buf.num_transitions(), stored * steps);
    }

    #[test]
    fn sampling_is_deterministic_for_a_seed(
        raws in vec(raw_episode(), 1..6),
        strategy in strategy(),
        k in 0u32..6,
        seed in any::<u64>(),
    ) {
        let make = || {
            let mut buf = her(strategy, k, Capacity::Transitions(10_000), 2);
            fill(&mut buf, &raws, 2);
            buf
        };
        let (a, b) = (make(), make());
        let mut ba = Batch::new(50, 4, ACT_DIM);
        let mut bb = Batch::new(50, 4, ACT_DIM);
        let mut info = Vec::new();
        let mut ra = ChaCha8Rng::seed_from_u64(seed);
        let mut rb = ChaCha8Rng::seed_from_u64(seed);
        for _ in 0..3 {
            a.sample_with_info(&mut ra, &mut ba, &mut info).expect("sample");
            // `sample` and `sample_with_info` make the same draws.
            b.sample(&mut rb, &mut bb).expect("sample");
            prop_assert_eq!(&ba, &bb);
        }
    }
}
