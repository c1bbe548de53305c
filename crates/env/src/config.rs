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
            ActionClip::Box => (clamp(x, max_action), clamp(y, max_action)),
            ActionClip::Disk => {
                let n = (x * x + y * y).sqrt();
                let s = if n > max_action { max_action / n } else { 1.0 };
                (x * s, y * s)
            }
        }
    }
}

/// `v.clamp(-m, m)` for `m > 0`, as two compare-and-selects (no panic path, so loops of
/// it vectorise); the same value as `clamp` for every `v`, NaN included.
#[inline(always)]
fn clamp(v: f64, m: f64) -> f64 {
    let v = if v < -m { -m } else { v };
    if v > m {
        m
    } else {
        v
    }
}

/// The step limit of an episode: a number, or `"auto"`, which follows the map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MaxSteps {
    /// This many steps on every map (PATHWORLD.md: 100).
    Fixed(u32),
    /// [`MaxSteps::AUTO_FACTOR`] times the optimal number of steps (the exact shortest
    /// path over `max_action`, rounded up), and never fewer than [`MaxSteps::AUTO_MIN`]:
    /// a 40-unit maze does not fit in the 100 steps of a 20 x 20 map.
    Auto,
}

/// The fewest steps of at most `max_action` that cover a path `optimal_length` long (rounded
/// up): what every `"auto"` setting that follows the map counts (the step limit, the
/// discount).
pub fn optimal_steps(optimal_length: f64, max_action: f64) -> f64 {
    (optimal_length / max_action).ceil()
}

impl MaxSteps {
    /// How many optimal paths' worth of steps `auto` allows.
    pub const AUTO_FACTOR: f64 = 3.0;
    /// The fewest steps `auto` allows (the paper's limit).
    pub const AUTO_MIN: u32 = 100;

    /// The step limit on a map whose exact shortest path is `optimal_length` long.
    pub fn limit(self, optimal_length: f64, max_action: f64) -> u32 {
        match self {
            MaxSteps::Fixed(n) => n,
            MaxSteps::Auto => {
                let steps = optimal_steps(optimal_length, max_action);
                let auto = if steps.is_finite() {
                    (Self::AUTO_FACTOR * steps).min(1e6) as u32
                } else {
                    0
                };
                auto.max(Self::AUTO_MIN)
            }
        }
    }

    /// The limit before the map is known: the fixed number, or `auto`'s minimum.
    pub fn initial(self) -> u32 {
        match self {
            MaxSteps::Fixed(n) => n,
            MaxSteps::Auto => Self::AUTO_MIN,
        }
    }
}

impl Serialize for MaxSteps {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            MaxSteps::Fixed(n) => s.serialize_u32(*n),
            MaxSteps::Auto => s.serialize_str("auto"),
        }
    }
}

impl<'de> Deserialize<'de> for MaxSteps {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = MaxSteps;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number of steps or \"auto\"")
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<MaxSteps, E> {
                u32::try_from(v)
                    .map(MaxSteps::Fixed)
                    .map_err(|_| E::custom(format!("{v} steps is out of range")))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<MaxSteps, E> {
                u32::try_from(v)
                    .map(MaxSteps::Fixed)
                    .map_err(|_| E::custom(format!("{v} steps is out of range")))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<MaxSteps, E> {
                if v == "auto" {
                    Ok(MaxSteps::Auto)
                } else {
                    Err(E::custom(format!(
                        "expected a number of steps or \"auto\", found \"{v}\""
                    )))
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// Settings of one PathWorld episode. [`EnvConfig::paper`] is PATHWORLD.md's world exactly;
/// the defaults are rlpath's (`configs/default.toml`): the same but for episodes that
/// follow the map (`max_steps = "auto"`) and a blocked move that costs a step's reward
/// (`r_collision = -1`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvConfig {
    /// Steps after which an episode that has not reached the goal is truncated: a number,
    /// or `"auto"` ([`MaxSteps::Auto`]).
    pub max_steps: MaxSteps,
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
    /// rlpath's defaults: [`EnvConfig::paper`] with `max_steps = "auto"` (3 x the optimal
    /// number of steps, at least the paper's 100: on map1 and map2 the paper's 100),
    /// `r_collision = -1` (a blocked move stays put and costs what any step costs; in this
    /// deterministic world a blocked move never helps, so the optimal policies are the
    /// same, but an exploring policy loses less by probing a narrow door) and
    /// `action_clip = "disk"` (a step at most `max_action` long, so that the fewest steps
    /// are the shortest path). Measured on `bench/hard/`, BENCHMARKS.md "Candidate G" and
    /// "Candidate I".
    fn default() -> Self {
        Self {
            max_steps: MaxSteps::Auto,
            r_collision: -1.0,
            action_clip: ActionClip::Disk,
            ..Self::paper()
        }
    }
}

impl EnvConfig {
    /// PATHWORLD.md's world: 100 steps, rewards +10 at the goal, -10 for a blocked move, -1
    /// for any other step, each action component clipped to [-1, 1].
    pub fn paper() -> Self {
        Self {
            max_steps: MaxSteps::Fixed(100),
            r_goal: 10.0,
            r_collision: -10.0,
            r_step: -1.0,
            max_action: 1.0,
            action_clip: ActionClip::Box,
        }
    }

    /// Checks every field; the first bad one is named in the error.
    pub fn validate(&self) -> Result<(), FieldError> {
        if self.max_steps == MaxSteps::Fixed(0) {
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
    fn the_paper_matches_the_spec_and_the_defaults_differ_in_two_fields() {
        let c = EnvConfig::paper();
        c.validate().unwrap();
        assert_eq!(
            (c.max_steps, c.r_goal, c.r_collision, c.r_step),
            (MaxSteps::Fixed(100), 10.0, -10.0, -1.0)
        );
        let d = EnvConfig::default();
        d.validate().unwrap();
        assert_eq!(
            EnvConfig {
                max_steps: MaxSteps::Fixed(100),
                r_collision: -10.0,
                action_clip: ActionClip::Box,
                ..d
            },
            c
        );
        assert_eq!(
            (d.max_steps, d.r_collision, d.action_clip),
            (MaxSteps::Auto, -1.0, ActionClip::Disk)
        );
    }

    #[test]
    fn max_steps_is_a_number_or_auto() {
        #[derive(Deserialize, Serialize)]
        struct T {
            max_steps: MaxSteps,
        }
        let t: T = toml::from_str("max_steps = \"auto\"").unwrap();
        assert_eq!(t.max_steps, MaxSteps::Auto);
        assert_eq!(toml::to_string(&t).unwrap().trim(), "max_steps = \"auto\"");
        let t: T = toml::from_str("max_steps = 40").unwrap();
        assert_eq!(t.max_steps, MaxSteps::Fixed(40));
        assert_eq!(toml::to_string(&t).unwrap().trim(), "max_steps = 40");
        for bad in ["max_steps = \"many\"", "max_steps = -3", "max_steps = 1.5"] {
            assert!(toml::from_str::<T>(bad).is_err(), "{bad}");
        }
        // 3 x the optimal steps, at least 100.
        assert_eq!(MaxSteps::Auto.limit(20.7, 1.0), 100);
        assert_eq!(MaxSteps::Auto.limit(80.2, 1.0), 243);
        assert_eq!(MaxSteps::Auto.limit(80.0, 0.5), 480);
        assert_eq!(MaxSteps::Fixed(7).limit(80.0, 1.0), 7);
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
