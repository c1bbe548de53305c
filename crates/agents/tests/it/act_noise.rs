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
