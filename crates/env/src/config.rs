//! [`EnvConfig`]: the step and reward settings of PathWorld (the map carries the geometry).

use serde::{Deserialize, Serialize};

use rlpath_core::FieldError;

/// How an action is limited before it moves the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ActionClip {
    /// Each component clipped to `[-max_action, max_action]` (PATHWORLD.md): a diagonal
    /// step can be `sqrt(2) max_action` long.
    #[default]
    Box,
    /// Scaled onto the disk of radius `max_action` when longer (an option beyond the
    /// spec): every step is at most `max_action` long, so the per-step reward pays for
    /// path length and the shortest path in steps is the Euclidean one.
    Disk,
}

impl ActionClip {
    /// The limited action.
    #[inline(always)]
    pub fn apply(self, x: f64, y: f64, max_action: f64) -> (f64, f64) {
        match self {
            ActionClip::Box => (
                x.clamp(-max_action, max_action),
                y.clamp(-max_action, max_action),
            ),
            ActionClip::Disk => {
                let n = (x * x + y * y).sqrt();
                let s = if n > max_action { max_action / n } else { 1.0 };
                (x * s, y * s)
            }
        }
    }
}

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
    /// `box` (the spec) or `disk`.
    pub action_clip: ActionClip,
}

impl Default for EnvConfig {
    fn default() -> Self {
        Self {
            max_steps: 100,
            r_goal: 10.0,
            r_collision: -10.0,
            r_step: -1.0,
            max_action: 1.0,
            action_clip: ActionClip::Box,
        }
    }
}

impl EnvConfig {
    /// Checks every field; the first bad one is named in the error.
    pub fn validate(&self) -> Result<(), FieldError> {
        if self.max_steps == 0 {
            return Err(FieldError::new("max_steps", "must be at least 1"));
        }
        for (field, v) in [
            ("r_goal", self.r_goal),
            ("r_collision", self.r_collision),
            ("r_step", self.r_step),
        ] {
            if !v.is_finite() {
                return Err(FieldError::new(field, format!("must be finite, found {v}")));
            }
        }
        if !(self.max_action.is_finite() && self.max_action > 0.0) {
            return Err(FieldError::new(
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
    fn disk_clip_bounds_the_step_length_and_keeps_short_steps() {
        let (x, y) = ActionClip::Disk.apply(1.0, 1.0, 1.0);
        assert!(((x * x + y * y).sqrt() - 1.0).abs() < 1e-15);
        assert!((x - y).abs() < 1e-15, "direction kept");
        assert_eq!(ActionClip::Disk.apply(0.3, -0.4, 1.0), (0.3, -0.4));
        assert_eq!(ActionClip::Box.apply(1.5, -0.4, 1.0), (1.0, -0.4));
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
