//! Potential-based shaping in the HER buffer: a sampled row's reward is the task's reward
//! for its goal plus `gamma * phi_{t+1} - phi_t` per step, whatever goal it was relabelled
//! with, and over an n-step row the shaping telescopes to `gamma^m * phi_{t+m} - phi_t`.

use crate::common::{episode, nstep_buffer as buffer, point, ACT_DIM, GAMMA};
use proptest::collection::vec;
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_replay::{Batch, GoalSource, HerSample};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    #[test]
    fn shaped_rows_add_the_potential_difference_for_every_goal(
        eps in vec((1usize..20).prop_flat_map(|t| (
            point(),
            vec(point(), t + 1),
            vec(any::<bool>(), t),
            vec(-30.0f64..0.0, t + 1),
        )), 1..5),
        n in 1u32..4,
        seed in any::<u64>(),
    ) {
        let mut shaped = buffer(n, 4);
        let mut plain = buffer(n, 4);
        for (id, (desired, achieved, collided, phi)) in eps.iter().enumerate() {
            let ep = episode(id as u64, *desired, achieved, collided, 2);
            plain.push_episode(ep.clone()).unwrap();
            let mut ep = ep;
            ep.potentials = phi.clone();
            shaped.push_episode(ep).unwrap();
        }
        let (mut bs, mut bp) = (Batch::new(64, 4, ACT_DIM), Batch::new(64, 4, ACT_DIM));
        let (mut is, mut ip): (Vec<HerSample>, Vec<HerSample>) = (Vec::new(), Vec::new());
        shaped.sample_with_info(&mut ChaCha8Rng::seed_from_u64(seed), &mut bs, &mut is).unwrap();
        plain.sample_with_info(&mut ChaCha8Rng::seed_from_u64(seed), &mut bp, &mut ip).unwrap();
        let mut relabelled = 0;
        for (i, (s, p)) in is.iter().zip(&ip).enumerate() {
            // The same rows are drawn: shaping changes rewards only.
            prop_assert_eq!((s.episode_id, s.step, s.goal, s.terminated), (p.episode_id, p.step, p.goal, p.terminated));
            prop_assert_eq!(bs.horizon[i], bp.horizon[i]);
            relabelled += usize::from(matches!(s.goal_source, GoalSource::Achieved { .. }));
            let (_, _, _, phi) = &eps[s.episode_id as usize];
            let (t, m) = (s.step, bs.horizon[i] as usize);
            let gamma = if n == 1 { 1.0 } else { GAMMA };
            let mut want = 0.0;
            let mut disc = 1.0;
            for j in 0..m {
                want += disc * (GAMMA * phi[t + j + 1] - phi[t + j]);
                disc *= gamma;
            }
            prop_assert!((s.reward - p.reward - want).abs() < 1e-9, "{} vs {} + {}", s.reward, p.reward, want);
            if n == 1 {
                // One step: exactly gamma * phi' - phi on top of the task's reward.
                prop_assert!((s.reward - p.reward - (GAMMA * phi[t + 1] - phi[t])).abs() < 1e-12);
            }
        }
        prop_assert!(relabelled > 0 || is.len() < 16);
    }
}
