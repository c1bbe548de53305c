//! n-step returns from the HER buffer: every sampled row is the discounted sum of the
//! pure rewards for its goal, cut where that goal is first reached or the episode ends,
//! and bootstraps from the observation `horizon` steps later.

use crate::common::{
    code, decode, episode, goals, nstep_buffer as buffer, point, ACT_DIM, GAMMA, REWARD,
};
use proptest::collection::vec;
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_map::Point;
use rlpath_replay::{Batch, HerBuffer, HerConfig, HerSample};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    #[test]
    fn n_step_rows_sum_pure_rewards_up_to_the_goal(
        eps in vec((1usize..30).prop_flat_map(|t| (point(), vec(point(), t + 1), vec(any::<bool>(), t))), 1..6),
        n in 1u32..6,
        k in 0u32..5,
        seed in any::<u64>(),
    ) {
        let mut b = buffer(n, k);
        for (id, (desired, achieved, collided)) in eps.iter().enumerate() {
            b.push_episode(episode(id as u64, *desired, achieved, collided, 2)).unwrap();
        }
        let mut batch = Batch::new(64, b.obs_dim(), ACT_DIM);
        let mut info: Vec<HerSample> = Vec::new();
        b.sample_with_info(&mut ChaCha8Rng::seed_from_u64(seed), &mut batch, &mut info).unwrap();
        for (i, s) in info.iter().enumerate() {
            let (_, achieved, collided) = &eps[s.episode_id as usize];
            let t = s.step;
            let (mut want, mut disc, mut m, mut reached) = (0.0, 1.0, 0usize, false);
            while m < n as usize && t + m < collided.len() {
                let ag = achieved[t + m + 1];
                want += disc * REWARD.reward(ag, s.goal, collided[t + m]);
                m += 1;
                if REWARD.reached(ag, s.goal) { reached = true; break; }
                disc *= GAMMA;
            }
            prop_assert_eq!(s.reward.to_bits(), f64::to_bits(want));
            prop_assert_eq!(s.terminated, reached);
            prop_assert_eq!(batch.horizon[i], m as f32);
            prop_assert!(m >= 1 && m <= n as usize);
            let next = batch.next_obs_row(i);
            prop_assert_eq!(decode(next[0]), (s.episode_id, t + m));
            prop_assert_eq!(batch.obs_row(i)[0], code(s.episode_id, t));
        }
    }
}

#[test]
fn one_step_rows_have_horizon_one_and_need_no_discount() {
    let mut b = HerBuffer::new(HerConfig::default(), 0.98, 2, ACT_DIM, REWARD, goals()).unwrap();
    let achieved: Vec<Point> = (0..=5).map(|t| Point::new(1.0 + t as f64, 1.0)).collect();
    b.push_episode(episode(0, Point::new(9.0, 9.0), &achieved, &[false; 5], 2))
        .unwrap();
    let mut batch = Batch::new(32, b.obs_dim(), ACT_DIM);
    b.sample(&mut ChaCha8Rng::seed_from_u64(1), &mut batch)
        .unwrap();
    assert!(batch.horizon.iter().all(|&h| h == 1.0));
}

#[test]
fn a_discount_outside_0_1_and_n_step_0_are_errors_naming_them() {
    for discount in [-0.1, 1.5, f64::NAN] {
        let e = HerBuffer::new(
            HerConfig {
                n_step: 3,
                ..HerConfig::default()
            },
            discount,
            2,
            ACT_DIM,
            REWARD,
            goals(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("gamma"), "{e}");
    }
    let bad = HerConfig {
        n_step: 0,
        ..HerConfig::default()
    };
    assert!(bad.validate().unwrap_err().to_string().contains("n_step"));
}
