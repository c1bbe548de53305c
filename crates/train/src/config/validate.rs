//! Validation of a whole configuration: every section checks its own fields and returns one
//! [`FieldError`]; the run configuration names the field by its full key.

use rlpath_core::FieldError;

use super::error::ConfigError;
use super::{RunConfig, TrainConfig};

impl TrainConfig {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), FieldError> {
        if !(1..=65_536).contains(&self.batch_size) {
            return Err(FieldError::new(
                "batch_size",
                format!("must be in 1..=65536, found {}", self.batch_size),
            ));
        }
        if self.eval_every == 0 {
            return Err(FieldError::new("eval_every", "must be at least 1"));
        }
        if self.checkpoint_every == 0 {
            return Err(FieldError::new("checkpoint_every", "must be at least 1"));
        }
        if self.n_train > 100_000 {
            return Err(FieldError::new(
                "n_train",
                format!("must be at most 100000, found {}", self.n_train),
            ));
        }
        if !(self.utd_ratio.is_finite() && self.utd_ratio > 0.0 && self.utd_ratio <= 1000.0) {
            return Err(FieldError::new(
                "utd_ratio",
                format!("must be in (0, 1000], found {}", self.utd_ratio),
            ));
        }
        self.starts().validate()?;
        if !(self.noise_beta.is_finite() && (0.0..=4.0).contains(&self.noise_beta)) {
            return Err(FieldError::new(
                "noise_beta",
                format!(
                    "must be in [0, 4] (0 white, 1 pink, 2 red), found {}",
                    self.noise_beta
                ),
            ));
        }
        if let Some(shaping) = &self.shaping {
            shaping
                .validate()
                .map_err(|e| FieldError::new(format!("shaping.{}", e.field), e.reason))?;
        }
        if let Some(curriculum) = &self.curriculum {
            curriculum
                .validate()
                .map_err(|e| FieldError::new(format!("curriculum.{}", e.field), e.reason))?;
        }
        if !(0.0..=1.0).contains(&self.path_start_fraction) {
            return Err(FieldError::new(
                "path_start_fraction",
                format!("must be in [0, 1], found {}", self.path_start_fraction),
            ));
        }
        if self.path_start_fraction > 0.0 && self.curriculum.is_some() {
            return Err(FieldError::new(
                "path_start_fraction",
                "and curriculum both choose where training episodes start: set one of them \
                 (path_start_fraction = 0 turns it off)",
            ));
        }
        Ok(())
    }
}

impl RunConfig {
    /// Checks every field; the error names the first bad key in full (`train.batch_size`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.episodes == 0 {
            return Err(ConfigError::invalid("episodes", "must be at least 1"));
        }
        let sections = [
            ("train", self.train.validate()),
            ("env", self.env.validate()),
            ("observation", self.observation.validate()),
            ("replay", self.replay.validate()),
            ("sac", self.sac.validate()),
            ("td3", self.td3.validate()),
            ("ddpg", self.ddpg.validate()),
        ];
        for (section, result) in sections {
            result.map_err(|e| ConfigError::field(section, e))?;
        }
        if self.replay.symmetry == rlpath_replay::Symmetry::Dihedral {
            self.observation.check_dihedral().map_err(|why| {
                ConfigError::invalid("replay.symmetry", format!("\"dihedral\" {why}"))
            })?;
        }
        if let Some(maps) = &self.maps {
            maps.validate().map_err(|e| ConfigError::field("maps", e))?;
            if self.train.curriculum.is_some() {
                return Err(ConfigError::invalid(
                    "train.curriculum",
                    "is for a run on one map (its starts move out from that map's goal); \
                     a run over [maps] draws its own starts",
                ));
            }
            if self.train.path_start_fraction > 0.0 {
                return Err(ConfigError::invalid(
                    "train.path_start_fraction",
                    "is for a run on one map (its starts lie on that map's shortest path); \
                     a run over [maps] draws its own starts (set it to 0)",
                ));
            }
        }
        Ok(())
    }
}
