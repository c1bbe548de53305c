//! [`EnvConfig`]: the step and reward settings of PathWorld (the map carries the geometry).

use serde::{Deserialize, Serialize};

use crate::error::Error;

/// Settings of one PathWorld episode. Defaults are those of PATHWORLD.md.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvConfig {
    /// Steps after which an episode that has not reached the goal is truncated.
    pub max_steps: u32,
    /// Reward for a step that ends within the goal tolerance.
    pub r_goal: f64,
    /// Reward for a blocked move (that does not end at the goal).
    pub r_collision: f64,
    /// Reward for any other step.
    pub r_step: f64,
    /// Each action component is clipped to `[-max_action, max_action]` (world units).
    pub max_action: f64,
}

impl Default for EnvConfig {
    fn default() -> Self {
        Self {
            max_steps: 100,
            r_goal: 10.0,
            r_collision: -10.0,
            r_step: -1.0,
            max_action: 1.0,
        }
    }
}

impl EnvConfig {
    /// Checks every field; the first bad one is named in the error.
    pub fn validate(&self) -> Result<(), Error> {
        if self.max_steps == 0 {
            return Err(Error::config("max_steps", "must be at least 1"));
        }
        for (field, v) in [
            ("r_goal", self.r_goal),
            ("r_collision", self.r_collision),
            ("r_step", self.r_step),
        ] {
            if !v.is_finite() {
                return Err(Error::config(field, format!("must be finite, found {v}")));
            }
        }
        if !(self.max_action.is_finite() && self.max_action > 0.0) {
            return Err(Error::config(
                "max_action",
                format!(
                    "must be a positive finite number, found {}",
                    self.max_action
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_match_the_spec() {
        let c = EnvConfig::default();
        c.validate().unwrap();
        assert_eq!(
            (c.max_steps, c.r_goal, c.r_collision, c.r_step),
            (100, 10.0, -10.0, -1.0)
        );
    }

    #[test]
    fn bad_fields_are_named() {
        let c = EnvConfig {
            r_step: f64::NAN,
            ..EnvConfig::default()
        };
        assert!(c.validate().unwrap_err().to_string().contains("r_step"));
        let c = EnvConfig {
            max_action: 0.0,
            ..EnvConfig::default()
        };
        assert!(c.validate().unwrap_err().to_string().contains("max_action"));
    }
}
