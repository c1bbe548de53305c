//! The learner a run trains: its agent, built from the run's configuration, and the discount
//! it learns with (which its replay buffer also sums n-step returns and shaping with).

use rand::Rng;

use rlpath_agents::{Agent, Discount, Sac, SacConfig, SacForm, Td3, Td3Config};

use crate::algo::Algo;
use crate::config::RunConfig;

/// The agent of `config.algo` for inputs of `obs_dim`, 2-D actions, batches up to
/// `train.batch_size`, initialised from `rng`, its discount resolved on a map whose optimal
/// path takes `optimal_steps` steps ([`discount`]).
pub fn build_agent(
    config: &RunConfig,
    obs_dim: usize,
    optimal_steps: Option<f64>,
    rng: &mut impl Rng,
) -> Box<dyn Agent> {
    let b = config.train.batch_size;
    let algo = config.algo;
    let actor_inputs = config.observation.actor_columns();
    let gamma = Discount::Fixed(discount(config, optimal_steps));
    let sac = || SacConfig {
        actor_inputs: actor_inputs.clone(),
        gamma,
        ..config.sac.clone()
    };
    let td3 = |c: &Td3Config| Td3Config {
        actor_inputs: actor_inputs.clone(),
        gamma,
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

/// The configuration section of the run's learner (`sac`, `td3` or `ddpg`) and the discount
/// it is configured with there (its `gamma`), before it is resolved on a map.
pub fn configured_discount(config: &RunConfig) -> (&'static str, Discount) {
    match config.algo {
        Algo::Sac | Algo::HerSac | Algo::SacV1 | Algo::HerSacV1 => ("sac", config.sac.gamma),
        Algo::Td3 | Algo::HerTd3 => ("td3", config.td3.gamma),
        Algo::Ddpg | Algo::HerDdpg => ("ddpg", config.ddpg.gamma),
    }
}

/// The discount of the run's learner on a map whose optimal path takes `optimal_steps`
/// steps; `None` (training over many maps, or an agent loaded only to act) resolves
/// `"auto"` to its floor.
pub fn discount(config: &RunConfig, optimal_steps: Option<f64>) -> f64 {
    configured_discount(config).1.value(optimal_steps)
}
