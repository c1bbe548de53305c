//! `Agent::act_with_noise` is the exploring action with its draws supplied: given the
//! standard-normal draws `act` would make, it returns the same action, for every learner.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rlpath_agents::{Agent, Sac, SacConfig, SacForm, Td3, Td3Config};

fn learners() -> Vec<Box<dyn Agent>> {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let sac = SacConfig {
        hidden: vec![16, 16],
        ..SacConfig::default()
    };
    let td3 = Td3Config {
        hidden: vec![16, 16],
        exploration_noise: 0.3,
        ..Td3Config::default()
    };
    vec![
        Box::new(Sac::new(SacForm::Modern, sac.clone(), 4, 2, 8, &mut rng)),
        Box::new(Sac::new(SacForm::Paper, sac, 4, 2, 8, &mut rng)),
        Box::new(Td3::new("td3", td3, 4, 2, 8, &mut rng)),
    ]
}

#[test]
fn given_the_draws_act_would_make_the_action_is_the_same() {
    for mut agent in learners() {
        let obs = [0.3f32, -0.2, 0.7, 0.1];
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut drawn = [0.0f32; 2];
        agent.act(&obs, true, &mut rng.clone(), &mut drawn);
        let eps: [f32; 2] = [rng.sample(StandardNormal), rng.sample(StandardNormal)];
        let mut given = [0.0f32; 2];
        agent.act_with_noise(&obs, &eps, &mut given);
        assert_eq!(drawn, given, "{}", agent.name());
        // Other draws, another action, still inside the action box.
        agent.act_with_noise(&obs, &[2.5, -2.5], &mut given);
        assert_ne!(drawn, given, "{}", agent.name());
        assert!(given.iter().all(|v| (-1.0..=1.0).contains(v)), "{given:?}");
    }
}

#[test]
fn greedy_actions_for_many_rows_are_each_rows_own() {
    // 11 rows, more than the agents' batch of 8: taken in two batched passes.
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let averaged = SacConfig {
        hidden: vec![16, 16],
        policy_average: 0.5,
        ..SacConfig::default()
    };
    let actor_itself = SacConfig {
        policy_average: 1.0,
        ..averaged.clone()
    };
    let mut agents = learners();
    agents.push(Box::new(Sac::new(
        SacForm::Modern,
        averaged,
        4,
        2,
        8,
        &mut rng,
    )));
    agents.push(Box::new(Sac::new(
        SacForm::Modern,
        actor_itself,
        4,
        2,
        8,
        &mut rng,
    )));
    let rows = 11;
    let obs: Vec<f32> = (0..rows * 4).map(|_| rng.random_range(-1.0..1.0)).collect();
    for mut agent in agents {
        let mut many = vec![0.0f32; rows * 2];
        agent.act_greedy_rows(&obs, rows, &mut many);
        for (r, got) in many.chunks_exact(2).enumerate() {
            let mut one = [0.0f32; 2];
            agent.act(&obs[r * 4..(r + 1) * 4], false, &mut rng, &mut one);
            for k in 0..2 {
                assert!(
                    (got[k] - one[k]).abs() < 1e-5,
                    "{}, row {r}: {got:?} against {one:?}",
                    agent.name()
                );
            }
        }
        // Not all the same action: the rows are read as rows.
        assert!(
            many.chunks_exact(2).any(|m| m != &many[..2]),
            "{}",
            agent.name()
        );
    }
}
