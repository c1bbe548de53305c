//! The learner a run trains: its agent, built from the run's configuration, and the discount
//! its replay buffer sums n-step returns with.

use rand::Rng;

use rlpath_agents::{Agent, Sac, SacConfig, SacForm, Td3, Td3Config};

use crate::algo::Algo;
use crate::config::RunConfig;

/// The agent of `config.algo` for inputs of `obs_dim`, 2-D actions, batches up to
/// `train.batch_size`, initialised from `rng`.
pub fn build_agent(config: &RunConfig, obs_dim: usize, rng: &mut impl Rng) -> Box<dyn Agent> {
    let b = config.train.batch_size;
    let algo = config.algo;
    let actor_inputs = config.observation.actor_columns();
    let sac = || SacConfig {
        actor_inputs: actor_inputs.clone(),
        ..config.sac.clone()
    };
    let td3 = |c: &Td3Config| Td3Config {
        actor_inputs: actor_inputs.clone(),
        ..c.clone()
    };
    match algo {
        Algo::Sac | Algo::HerSac => Box::new(Sac::new(SacForm::Modern, sac(), obs_dim, 2, b, rng)),
        Algo::SacV1 | Algo::HerSacV1 => {
            Box::new(Sac::new(SacForm::Paper, sac(), obs_dim, 2, b, rng))
        }
        Algo::Td3 | Algo::HerTd3 => {
            Box::new(Td3::new(algo.name(), td3(&config.td3), obs_dim, 2, b, rng))
        }
        Algo::Ddpg | Algo::HerDdpg => {
            Box::new(Td3::new(algo.name(), td3(&config.ddpg), obs_dim, 2, b, rng))
        }
    }
}

/// The discount of the run's learner (`sac.gamma`, `td3.gamma` or `ddpg.gamma`).
pub fn discount(config: &RunConfig) -> f64 {
    match config.algo {
        Algo::Sac | Algo::HerSac | Algo::SacV1 | Algo::HerSacV1 => config.sac.gamma,
        Algo::Td3 | Algo::HerTd3 => config.td3.gamma,
        Algo::Ddpg | Algo::HerDdpg => config.ddpg.gamma,
    }
}
