//! The algorithms `rlpath train --algo` accepts (how each is built: [`crate::learner`]).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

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
