//! The algorithms `rlpath train --algo` accepts, and how each is built.

use std::fmt;
use std::str::FromStr;

use rand::Rng;
use serde::{Deserialize, Serialize};

use rlpath_agents::{Agent, Sac, SacConfig, SacForm, Td3, Td3Config};

use crate::config::RunConfig;

/// An algorithm: a learner, with or without hindsight experience replay.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Algo {
    #[serde(rename = "ddpg")]
    Ddpg,
    #[serde(rename = "td3")]
    Td3,
    #[serde(rename = "sac")]
    Sac,
    #[serde(rename = "sac-v1")]
    SacV1,
    #[serde(rename = "her-ddpg")]
    HerDdpg,
    #[serde(rename = "her-td3")]
    HerTd3,
    #[serde(rename = "her-sac")]
    HerSac,
    #[serde(rename = "her-sac-v1")]
    HerSacV1,
}

impl Algo {
    /// Every algorithm, in the order the help text lists them.
    pub const ALL: [Algo; 8] = [
        Algo::Ddpg,
        Algo::Td3,
        Algo::Sac,
        Algo::SacV1,
        Algo::HerDdpg,
        Algo::HerTd3,
        Algo::HerSac,
        Algo::HerSacV1,
    ];

    /// The name as the command line spells it.
    pub fn name(self) -> &'static str {
        match self {
            Algo::Ddpg => "ddpg",
            Algo::Td3 => "td3",
            Algo::Sac => "sac",
            Algo::SacV1 => "sac-v1",
            Algo::HerDdpg => "her-ddpg",
            Algo::HerTd3 => "her-td3",
            Algo::HerSac => "her-sac",
            Algo::HerSacV1 => "her-sac-v1",
        }
    }

    /// Uses hindsight experience replay.
    pub fn her(self) -> bool {
        matches!(
            self,
            Algo::HerDdpg | Algo::HerTd3 | Algo::HerSac | Algo::HerSacV1
        )
    }

    /// The discount of this algorithm's agent under `config`.
    pub fn gamma(self, config: &RunConfig) -> f64 {
        match self {
            Algo::Sac | Algo::HerSac | Algo::SacV1 | Algo::HerSacV1 => config.sac.gamma,
            Algo::Td3 | Algo::HerTd3 => config.td3.gamma,
            Algo::Ddpg | Algo::HerDdpg => config.ddpg.gamma,
        }
    }

    /// The agent for inputs of `obs_dim`, 2-D actions, batches up to `max_batch`.
    pub fn build(self, config: &RunConfig, obs_dim: usize, rng: &mut impl Rng) -> Box<dyn Agent> {
        let b = config.train.batch_size;
        let name = self.name();
        let actor_inputs = config.observation.actor_columns();
        let sac = SacConfig {
            actor_inputs: actor_inputs.clone(),
            ..config.sac.clone()
        };
        let td3 = Td3Config {
            actor_inputs: actor_inputs.clone(),
            ..config.td3.clone()
        };
        let ddpg = Td3Config {
            actor_inputs,
            ..config.ddpg.clone()
        };
        match self {
            Algo::Sac | Algo::HerSac => {
                Box::new(Sac::new(SacForm::Modern, sac.clone(), obs_dim, 2, b, rng))
            }
            Algo::SacV1 | Algo::HerSacV1 => {
                Box::new(Sac::new(SacForm::Paper, sac.clone(), obs_dim, 2, b, rng))
            }
            Algo::Td3 | Algo::HerTd3 => Box::new(Td3::new(name, td3, obs_dim, 2, b, rng)),
            Algo::Ddpg | Algo::HerDdpg => Box::new(Td3::new(name, ddpg, obs_dim, 2, b, rng)),
        }
    }
}

impl fmt::Display for Algo {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Algo {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Algo::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = Algo::ALL.iter().map(|a| a.name()).collect();
                format!(
                    "unknown algorithm `{s}`, expected one of: {}",
                    names.join(", ")
                )
            })
    }
}
