//! [`HerConfig`]: the settings of hindsight experience replay ([`GoalStrategy`], `k`,
//! [`Capacity`]), as they appear in a run configuration.
//!
//! ```toml
//! strategy = "future"          # future | final | episode | random
//! k = 4                        # relabel probability 1 - 1/(k+1) = 0.8
//! capacity = { episodes = 10000 }   # or { transitions = 1000000 }
//! ```

use serde::{Deserialize, Serialize};

use rlpath_core::FieldError;

/// Where a relabelled goal comes from (Andrychowicz et al. 2017, "Hindsight Experience
/// Replay", section 4.5; names as in Stable-Baselines3). For a sampled transition
/// `(o_t, a_t, o_{t+1})` of an episode with achieved goals `ag_0..ag_T`:
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum GoalStrategy {
    /// `ag_{t'}` with `t'` uniform in `[t+1, T]`: the goal achieved after this step, now
    /// or later in the same episode (the paper's and our default).
    #[default]
    Future,
    /// `ag_T`: the goal achieved at the end of the episode.
    Final,
    /// `ag_{t'}` with `t'` uniform in `[1, T]`: any goal achieved in the same episode.
    Episode,
    /// `ag_{t'+1}` of a transition drawn uniformly from the whole buffer.
    Random,
}

/// How much a [`HerBuffer`](crate::HerBuffer) holds before it evicts its oldest episodes
/// (always whole episodes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Capacity {
    /// At most this many transitions (Stable-Baselines3's `buffer_size`).
    Transitions(usize),
    /// At most this many episodes (the "Hands-on RL" buffer; the paper's 10000).
    Episodes(usize),
}

impl Capacity {
    /// Checks that the capacity is at least 1 (the error names
    /// `capacity.transitions` or `capacity.episodes`).
    pub fn validate(&self) -> Result<(), FieldError> {
        match self {
            Capacity::Transitions(0) => Err(FieldError::new(
                "capacity.transitions",
                "must be at least 1",
            )),
            Capacity::Episodes(0) => {
                Err(FieldError::new("capacity.episodes", "must be at least 1"))
            }
            _ => Ok(()),
        }
    }
}

impl Default for Capacity {
    /// The paper's 10000 episodes.
    fn default() -> Self {
        Capacity::Episodes(10_000)
    }
}

/// Hindsight experience replay settings. Defaults are the paper's (PATHWORLD.md, "The
/// paper's protocol"): `future`, `k = 4` (relabel probability 0.8), 10000 episodes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HerConfig {
    /// Where relabelled goals come from.
    pub strategy: GoalStrategy,
    /// Relabelled goals per real goal: a sampled transition gets a substituted goal with
    /// probability `1 - 1/(k+1)` (`k = 0`: never, plain experience replay).
    pub k: u32,
    /// When the oldest episodes are evicted.
    pub capacity: Capacity,
    /// Steps of the sampled return: 1 is the one-step transition of the paper and of
    /// HER; `n > 1` sums up to `n` discounted rewards (recomputed for the sampled goal,
    /// stopping where that goal is reached or the episode ends) and bootstraps from the
    /// observation `n` steps later (n-step HER, as in Yang et al. 2021, "MHER").
    pub n_step: u32,
    /// Prioritised replay ([`crate::priority`]); none (uniform draws) by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub priority: Option<crate::PriorityConfig>,
    /// Which images of a sampled transition the learner may get (`none`: the transition
    /// as it was). Absent from configurations without it, so their hashes stay as they
    /// were.
    #[serde(skip_serializing_if = "Symmetry::is_none")]
    pub symmetry: Symmetry,
}

/// The images of a transition that replay may hand out instead of the transition itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Symmetry {
    /// The transition as it was collected.
    #[default]
    None,
    /// Each sampled transition turned by one of the square's eight symmetries, drawn
    /// uniformly (quarter turns, with or without a mirror: `rlpath_env::Dihedral`), its
    /// observations and action alike; a transition of the turned world, which the
    /// step rule and the rewards respect. Needs the `ego` observation with a ray count
    /// that is a multiple of 4.
    Dihedral,
}

impl Symmetry {
    fn is_none(&self) -> bool {
        *self == Symmetry::None
    }
}

impl Default for HerConfig {
    fn default() -> Self {
        Self {
            strategy: GoalStrategy::Future,
            k: 4,
            capacity: Capacity::default(),
            n_step: 1,
            priority: None,
            symmetry: Symmetry::None,
        }
    }
}

impl HerConfig {
    /// Checks every field; the first bad one is named in the error.
    pub fn validate(&self) -> Result<(), FieldError> {
        if !(1..=100).contains(&self.n_step) {
            return Err(FieldError::new(
                "n_step",
                format!("must be in 1..=100, found {}", self.n_step),
            ));
        }
        if let Some(p) = &self.priority {
            p.validate()?;
        }
        self.capacity.validate()
    }

    /// The probability that a sampled transition gets a relabelled goal, `1 - 1/(k+1)`.
    /// Sampling draws it exactly, as "an integer in `0..=k` is not 0".
    pub fn relabel_probability(&self) -> f64 {
        1.0 - 1.0 / (f64::from(self.k) + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_papers() {
        let c = HerConfig::default();
        c.validate().unwrap();
        assert_eq!(c.strategy, GoalStrategy::Future);
        assert_eq!(c.k, 4);
        assert_eq!(c.capacity, Capacity::Episodes(10_000));
        assert!((c.relabel_probability() - 0.8).abs() < 1e-12);
    }

    #[test]
    fn zero_capacity_is_named() {
        for (capacity, field) in [
            (Capacity::Episodes(0), "capacity.episodes"),
            (Capacity::Transitions(0), "capacity.transitions"),
        ] {
            let c = HerConfig {
                capacity,
                ..HerConfig::default()
            };
            let e = c.validate().unwrap_err();
            assert!(e.to_string().contains(field), "{e}");
        }
    }

    #[test]
    fn serde_names_are_snake_case() {
        let c = HerConfig {
            strategy: GoalStrategy::Episode,
            k: 2,
            capacity: Capacity::Transitions(500),
            n_step: 1,
            priority: None,
            symmetry: Symmetry::None,
        };
        let json = serde_json::to_string(&c).unwrap();
        assert_eq!(
            json,
            r#"{"strategy":"episode","k":2,"capacity":{"transitions":500},"n_step":1}"#
        );
        assert_eq!(serde_json::from_str::<HerConfig>(&json).unwrap(), c);
        let partial: HerConfig = serde_json::from_str(r#"{"k":0}"#).unwrap();
        assert_eq!(partial.strategy, GoalStrategy::Future);
        assert!(serde_json::from_str::<HerConfig>(r#"{"kk":0}"#).is_err());
        let d: HerConfig = serde_json::from_str(r#"{"symmetry":"dihedral"}"#).unwrap();
        assert_eq!(d.symmetry, Symmetry::Dihedral);
        assert!(serde_json::to_string(&d)
            .unwrap()
            .contains(r#""symmetry":"dihedral""#));
    }
}
