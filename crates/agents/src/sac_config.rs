//! SAC's hyperparameters ([`SacConfig`], with their checks) and its two forms
//! ([`SacForm`]); the agent is in `sac.rs`.

use serde::{Deserialize, Serialize};

use crate::discount::Discount;
use rlpath_core::FieldError;

/// Which SAC.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SacForm {
    /// With a state-value network, as in the 2018 paper and the HER-SAC paper.
    Paper,
    /// Twin target Q networks, no value network (SB3, CleanRL).
    Modern,
}

/// SAC hyperparameters. Defaults are rlpath's: the HER-SAC paper's protocol (PATHWORLD.md,
/// "The paper's protocol") but for `tau` (0.01; the paper's 0.005), `target_entropy` (-1;
/// the paper's and the usual `-|A|`, -2) and `policy_average` (0.005; the paper's actor
/// itself, 1), as `configs/paper/` restores.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SacConfig {
    /// The input columns the actor sees (`None`: all of them). Not a configuration key:
    /// set from the observation's layout when the agent is built.
    #[serde(skip)]
    pub actor_inputs: Option<Vec<usize>>,
    /// Hidden layer sizes of every network.
    pub hidden: Vec<usize>,
    /// Adam learning rate of the policy.
    pub actor_lr: f64,
    /// Adam learning rate of the Q (and V) networks.
    pub critic_lr: f64,
    /// Adam learning rate of `log alpha` (when learned).
    pub alpha_lr: f64,
    /// Discount factor: a number, or `"auto"` ([`Discount`]), which the trainer resolves
    /// on its map before building the agent (an agent built without one uses `auto`'s
    /// floor).
    pub gamma: Discount,
    /// Polyak coefficient of the target networks.
    pub tau: f64,
    /// Initial (or fixed) entropy temperature.
    pub alpha: f64,
    /// Learn the temperature towards `target_entropy`.
    pub learn_alpha: bool,
    /// Target entropy; `None` means `-|A|`.
    pub target_entropy: Option<f64>,
    /// Lowers the target entropy over the last part of the run ([`EntropyAnneal`]);
    /// `None` (the default, and absent from `config.toml`): the target stays where it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub entropy_anneal: Option<EntropyAnneal>,
    /// Lower clamp of the policy's log standard deviation.
    pub log_std_min: f64,
    /// Upper clamp of the policy's log standard deviation.
    pub log_std_max: f64,
    /// Polyak coefficient of an averaged copy of the actor, moved towards it after every
    /// update, whose greedy action the evaluations, the final episode and `navigate` take
    /// (Polyak-Ruppert averaging of the policy). 1: no average, the actor itself acts
    /// greedily (and the run's configuration hash leaves the key out, so that the hashes
    /// of configurations from before the key stay theirs). Exploring actions always come
    /// from the actor being trained.
    pub policy_average: f64,
}

/// `sac.entropy_anneal = { to = T, after = F }`: the target entropy stays at
/// `target_entropy` for the first fraction `F` of the run's episodes, then moves linearly
/// towards `T`, which it reaches as the run ends (the target is set before each episode,
/// from the fraction of the episodes begun). A lower target narrows the policy: the temperature follows it
/// down, the sampled actions spread less, and the greedy path no longer keeps the margin
/// from the walls that a wide policy needs (BENCHMARKS.md, "Annealing the target
/// entropy").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EntropyAnneal {
    /// The target entropy at the run's end.
    pub to: f64,
    /// The fraction of the run's episodes, in `[0, 1)`, before the target starts to move.
    pub after: f64,
}

impl EntropyAnneal {
    /// The target entropy at `progress` (the fraction of the run's episodes begun, in
    /// `[0, 1]`), starting from `from`.
    pub fn target(&self, from: f64, progress: f64) -> f64 {
        // Before `after` the step is 0 and `from + 0` is `from`, bit for bit.
        let f = ((progress - self.after) / (1.0 - self.after)).clamp(0.0, 1.0);
        from + (self.to - from) * f
    }
}

impl Default for SacConfig {
    fn default() -> Self {
        Self {
            actor_inputs: None,
            hidden: vec![128, 128],
            actor_lr: 1e-3,
            critic_lr: 1e-3,
            alpha_lr: 1e-3,
            // The paper's is 0.98 (configs/paper/); "auto" is 0.98 on maps whose
            // optimal path takes at most 25 steps, and looks further ahead on longer ones
            // (BENCHMARKS.md, "Candidate I").
            gamma: Discount::Auto,
            // The paper's is 0.005 (configs/paper/); 0.01 let values spread back from the
            // goal faster on held-out maps (BENCHMARKS.md, "Learning").
            tau: 0.01,
            alpha: 1.0,
            learn_alpha: true,
            // The usual -|A| is -2 here (configs/paper/); -1 keeps the policy a little wider
            // for longer: on 58 runs over map1, map2 and 14 held-out maps it solved all
            // (57 with -2), with paths as close (BENCHMARKS.md, "Learning").
            target_entropy: Some(-1.0),
            entropy_anneal: None,
            log_std_min: -20.0,
            log_std_max: 2.0,
            // The paper's SAC acts with its actor (1, configs/paper/). An average over the
            // last ~200 updates steadies the greedy policy: on bench/hard/ clutter solved at
            // a median 150 (280 without), robots 14 of 15 (12) (BENCHMARKS.md, "A Polyak
            // average of the actor").
            policy_average: 0.005,
        }
    }
}

impl SacConfig {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), FieldError> {
        check_common(&self.hidden, self.gamma, self.tau)?;
        for (name, v) in [
            ("actor_lr", self.actor_lr),
            ("critic_lr", self.critic_lr),
            ("alpha_lr", self.alpha_lr),
            ("alpha", self.alpha),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(FieldError::new(
                    name,
                    format!("must be a positive finite number, found {v}"),
                ));
            }
        }
        if let Some(h) = self.target_entropy {
            if !h.is_finite() {
                return Err(FieldError::new(
                    "target_entropy",
                    format!("must be finite, found {h}"),
                ));
            }
        }
        if let Some(a) = self.entropy_anneal {
            if !self.learn_alpha {
                return Err(FieldError::new(
                    "entropy_anneal",
                    "moves the target the temperature is learned towards: it needs \
                     `learn_alpha = true`"
                        .to_string(),
                ));
            }
            if !a.to.is_finite() {
                return Err(FieldError::new(
                    "entropy_anneal.to",
                    format!("must be finite, found {}", a.to),
                ));
            }
            if !(a.after.is_finite() && (0.0..1.0).contains(&a.after)) {
                return Err(FieldError::new(
                    "entropy_anneal.after",
                    format!("must be a fraction of the run in [0, 1), found {}", a.after),
                ));
            }
        }
        let t = self.policy_average;
        if !(t.is_finite() && t > 0.0 && t <= 1.0) {
            return Err(FieldError::new(
                "policy_average",
                format!("must be in (0, 1] (1: no average), found {t}"),
            ));
        }
        if !(self.log_std_min.is_finite()
            && self.log_std_max.is_finite()
            && self.log_std_min < self.log_std_max)
        {
            return Err(FieldError::new(
                "log_std_min",
                format!(
                    "must be below `log_std_max`, both finite; found {} and {}",
                    self.log_std_min, self.log_std_max
                ),
            ));
        }
        Ok(())
    }
}

/// Checks the fields every algorithm has.
pub(crate) fn check_common(hidden: &[usize], gamma: Discount, tau: f64) -> Result<(), FieldError> {
    if hidden.is_empty() || hidden.len() > 16 || hidden.iter().any(|&h| h == 0 || h > 4096) {
        return Err(FieldError::new(
            "hidden",
            format!("must list 1 to 16 layer sizes in 1..=4096, found {hidden:?}"),
        ));
    }
    if let Discount::Fixed(g) = gamma {
        if !(g.is_finite() && (0.0..=1.0).contains(&g)) {
            return Err(FieldError::new(
                "gamma",
                format!("must be in [0, 1] or \"auto\", found {g}"),
            ));
        }
    }
    if !(tau.is_finite() && tau > 0.0 && tau <= 1.0) {
        return Err(FieldError::new(
            "tau",
            format!("must be in (0, 1], found {tau}"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_annealed_target_holds_then_moves_linearly_to_its_end() {
        let a = EntropyAnneal {
            to: -5.0,
            after: 0.5,
        };
        for p in [0.0, 0.25, 0.5] {
            assert_eq!(a.target(-1.0, p).to_bits(), (-1.0f64).to_bits(), "{p}");
        }
        assert!((a.target(-1.0, 0.75) - -3.0).abs() < 1e-12);
        assert_eq!(a.target(-1.0, 1.0), -5.0);
        // From the start of the run.
        let b = EntropyAnneal {
            to: -3.0,
            after: 0.0,
        };
        assert!((b.target(-1.0, 0.5) - -2.0).abs() < 1e-12);
    }
}
