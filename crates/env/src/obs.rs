//! Observations: the agent's input, scaled to [-1, 1] by the world's size.
//!
//! The input is split as a goal-conditioned environment needs it: a goal-free
//! *observation* of the robot's state, then the scaled *desired goal*. With the default
//! [`ObservationConfig::Position`] the input is exactly PATHWORLD.md's `(x, y, gx, gy)`.
//! [`ObservationConfig::RangeSensors`] appends range readings (for maps the agent has
//! never seen) between the position and the goal.

use serde::{Deserialize, Serialize};

use rlpath_map::{Map, Point};

use rlpath_core::FieldError;

use crate::error::Error;

/// Scales a coordinate in `[0, size]` to `[-1, 1]`.
#[inline]
pub fn scale(v: f64, size: f64) -> f32 {
    (2.0 * v / size - 1.0) as f32
}

/// The inverse of [`scale`].
#[inline]
pub fn unscale(s: f32, size: f64) -> f64 {
    (f64::from(s) + 1.0) * 0.5 * size
}

/// Which observation the agent gets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObservationConfig {
    /// `(x, y)` scaled; with the goal, the agent's input is `(x, y, gx, gy)`.
    #[default]
    Position,
    /// `(x, y)` scaled, then `rays` range readings evenly spaced over the full circle
    /// (the first along +x), each the free distance to the nearest grown obstacle or
    /// border, capped at `max_range` and scaled to [-1, 1]; then, with `frequencies`
    /// above 0, the Fourier features of [`ObservationConfig::Fourier`].
    RangeSensors {
        rays: u32,
        max_range: f64,
        /// Fourier octaves of the position and goal after the readings (0: none).
        #[serde(default)]
        frequencies: u32,
        /// Whether the actor sees the Fourier features too (it always sees the readings).
        #[serde(default)]
        actor_features: bool,
    },
    /// `(x, y)` scaled, then Fourier features of the scaled position:
    /// `sin(pi 2^k x), cos(pi 2^k x), sin(pi 2^k y), cos(pi 2^k y)` for `k < frequencies`
    /// (Tancik et al. 2020: a low-dimensional input so encoded lets a small network learn
    /// the sharp edges obstacles put in the value function).
    Fourier {
        frequencies: u32,
        /// Whether the actor (policy network) sees the features too; by default only the
        /// critics do, and the actor gets the bare position, readings and goal, which
        /// keeps the policy smooth.
        #[serde(default)]
        actor_features: bool,
    },
}

impl ObservationConfig {
    /// Checks the fields.
    pub fn validate(&self) -> Result<(), FieldError> {
        if let ObservationConfig::RangeSensors {
            rays, max_range, ..
        } = self
        {
            if *rays == 0 || *rays > 360 {
                return Err(FieldError::new(
                    "observation.rays",
                    format!("must be between 1 and 360, found {rays}"),
                ));
            }
            if !(max_range.is_finite() && *max_range > 0.0) {
                return Err(FieldError::new(
                    "observation.max_range",
                    format!("must be a positive finite number, found {max_range}"),
                ));
            }
        }
        // Fourier features are the point of the `fourier` kind; range sensors may go without.
        let min = match self {
            ObservationConfig::Position => return Ok(()),
            ObservationConfig::RangeSensors { .. } => 0,
            ObservationConfig::Fourier { .. } => 1,
        };
        let f = self.frequencies();
        if !(min..=16).contains(&f) {
            return Err(FieldError::new(
                "observation.frequencies",
                format!("must be between {min} and 16, found {f}"),
            ));
        }
        Ok(())
    }

    /// Length of the goal-free observation.
    pub fn dim(&self) -> usize {
        2 + self.rays() + 4 * self.frequencies()
    }

    /// Fourier octaves of the position and of the goal (0 without features).
    pub fn frequencies(&self) -> usize {
        match self {
            ObservationConfig::Position => 0,
            ObservationConfig::RangeSensors { frequencies, .. }
            | ObservationConfig::Fourier { frequencies, .. } => *frequencies as usize,
        }
    }

    /// Range readings in the observation (0 without sensors).
    pub fn rays(&self) -> usize {
        match self {
            ObservationConfig::RangeSensors { rays, .. } => *rays as usize,
            _ => 0,
        }
    }

    /// Length of the goal as the agent sees it (`(gx, gy)`, plus its Fourier features).
    pub fn goal_dim(&self) -> usize {
        2 + 4 * self.frequencies()
    }

    /// The input columns an actor sees, when not all of them: Fourier features are the
    /// critics' privilege unless `actor_features`, so the actor gets the bare position,
    /// the range readings if any, and the bare goal.
    pub fn actor_columns(&self) -> Option<Vec<usize>> {
        let actor_features = match self {
            ObservationConfig::Position => return None,
            ObservationConfig::RangeSensors { actor_features, .. }
            | ObservationConfig::Fourier { actor_features, .. } => *actor_features,
        };
        if actor_features || self.frequencies() == 0 {
            return None;
        }
        let od = self.dim();
        let mut cols: Vec<usize> = (0..2 + self.rays()).collect();
        cols.extend([od, od + 1]);
        Some(cols)
    }

    /// Length of the agent's whole input: observation, then goal.
    pub fn input_dim(&self) -> usize {
        self.dim() + self.goal_dim()
    }
}

/// Builds observations for one map; holds the precomputed ray directions.
#[derive(Clone, Debug)]
pub struct ObservationBuilder {
    config: ObservationConfig,
    width: f64,
    height: f64,
    rays: Vec<Point>,
    max_range: f64,
    frequencies: usize,
}

impl ObservationBuilder {
    pub fn new(config: ObservationConfig, map: &Map) -> Result<Self, Error> {
        config.validate()?;
        let (rays, max_range) = match &config {
            ObservationConfig::Position | ObservationConfig::Fourier { .. } => (Vec::new(), 1.0),
            ObservationConfig::RangeSensors {
                rays, max_range, ..
            } => {
                let n = *rays as usize;
                let dirs = (0..n)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / n as f64;
                        Point::new(a.cos(), a.sin())
                    })
                    .collect();
                (dirs, *max_range)
            }
        };
        let frequencies = config.frequencies();
        Ok(Self {
            config,
            frequencies,
            width: map.width(),
            height: map.height(),
            rays,
            max_range,
        })
    }

    pub fn config(&self) -> &ObservationConfig {
        &self.config
    }

    /// Length of the goal-free observation.
    pub fn dim(&self) -> usize {
        self.config.dim()
    }

    /// Writes the goal-free observation at `pos` into `out[..self.dim()]`.
    pub fn write_observation(&self, map: &Map, pos: Point, out: &mut [f32]) {
        out[0] = scale(pos.x, self.width);
        out[1] = scale(pos.y, self.height);
        for (o, dir) in out[2..self.dim()].iter_mut().zip(&self.rays) {
            let d = map.ray_distance(pos, *dir, self.max_range);
            *o = scale(d, self.max_range);
        }
        let (x, y) = (out[0], out[1]);
        self.write_features(x, y, &mut out[2 + self.rays.len()..self.dim()]);
    }

    /// Length of the scaled goal as the agent sees it: `(gx, gy)`, then its Fourier
    /// features when the configuration has any (`frequencies` above 0).
    pub fn goal_dim(&self) -> usize {
        self.config.goal_dim()
    }

    /// Fourier features of the scaled point `(x, y)` into `out[..4 * frequencies]`.
    fn write_features(&self, x: f32, y: f32, out: &mut [f32]) {
        let (x, y) = (f64::from(x), f64::from(y));
        for (k, f) in out.chunks_exact_mut(4).take(self.frequencies).enumerate() {
            let w = std::f64::consts::PI * (1u64 << k) as f64;
            let (sx, cx) = (w * x).sin_cos();
            let (sy, cy) = (w * y).sin_cos();
            f.copy_from_slice(&[sx as f32, cx as f32, sy as f32, cy as f32]);
        }
    }

    /// Writes the scaled goal (and its features) into `out[..self.goal_dim()]`.
    pub fn write_goal(&self, goal: Point, out: &mut [f32]) {
        out[0] = scale(goal.x, self.width);
        out[1] = scale(goal.y, self.height);
        let (x, y) = (out[0], out[1]);
        self.write_features(x, y, &mut out[2..self.goal_dim()]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_roundtrip_and_range() {
        assert_eq!(scale(0.0, 20.0), -1.0);
        assert_eq!(scale(20.0, 20.0), 1.0);
        assert_eq!(scale(10.0, 20.0), 0.0);
        assert!((unscale(scale(3.7, 20.0), 20.0) - 3.7).abs() < 1e-5);
    }

    #[test]
    fn bad_range_config_is_named() {
        let c = ObservationConfig::RangeSensors {
            rays: 0,
            max_range: 5.0,
            frequencies: 0,
            actor_features: false,
        };
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("observation.rays"));
    }

    /// An obstacle-free map 20 wide and `height` high, start (1, 1), goal (15, 5).
    fn empty_map(height: f64) -> Map {
        rlpath_map::parse_map(
            &format!(
                "width = 20.0\nheight = {height:?}\nrobot_radius = 0.25\ngoal_tolerance = 0.5\n\
                 start = [1.0, 1.0]\ngoal = [15.0, 5.0]\n"
            ),
            None,
        )
        .unwrap()
    }

    #[test]
    fn range_sensors_with_fourier_features() {
        let map = empty_map(20.0);
        let cfg = |frequencies, actor_features| ObservationConfig::RangeSensors {
            rays: 4,
            max_range: 3.0,
            frequencies,
            actor_features,
        };
        // Position, 4 readings, 2 octaves of 4 features; the goal and its 8 features.
        let c = cfg(2, false);
        assert_eq!((c.dim(), c.goal_dim(), c.input_dim()), (14, 10, 24));
        // The actor: position, readings, bare goal; never the features.
        assert_eq!(c.actor_columns(), Some(vec![0, 1, 2, 3, 4, 5, 14, 15]));
        assert_eq!(cfg(2, true).actor_columns(), None);
        assert_eq!(cfg(0, false).actor_columns(), None, "nothing to hide");
        assert_eq!(cfg(0, false).input_dim(), 8);

        let b = ObservationBuilder::new(c.clone(), &map).unwrap();
        let mut o = vec![0.0f32; 14];
        b.write_observation(&map, Point::new(1.0, 10.0), &mut o);
        // +x: free for 3 (capped) -> 1; -x: the border 0.75 away.
        assert_eq!(o[2], 1.0);
        assert!((o[4] - (2.0 * 0.75 / 3.0 - 1.0) as f32).abs() < 1e-6);
        let f = ObservationBuilder::new(
            ObservationConfig::Fourier {
                frequencies: 2,
                actor_features: false,
            },
            &map,
        )
        .unwrap();
        let mut fo = vec![0.0f32; 10];
        f.write_observation(&map, Point::new(1.0, 10.0), &mut fo);
        assert_eq!(&o[..2], &fo[..2]);
        assert_eq!(&o[6..], &fo[2..], "the same features, after the readings");
        let (mut g, mut fg) = (vec![0.0f32; 10], vec![0.0f32; 10]);
        b.write_goal(Point::new(15.0, 5.0), &mut g);
        f.write_goal(Point::new(15.0, 5.0), &mut fg);
        assert_eq!(g, fg);

        let too_many = cfg(17, false).validate().unwrap_err().to_string();
        assert!(too_many.contains("observation.frequencies"), "{too_many}");
        assert!(cfg(0, false).validate().is_ok() && cfg(16, true).validate().is_ok());
    }

    #[test]
    fn fourier_features_encode_position_and_goal() {
        let map = empty_map(10.0);
        let b = ObservationBuilder::new(
            ObservationConfig::Fourier {
                frequencies: 3,
                actor_features: false,
            },
            &map,
        )
        .unwrap();
        assert_eq!(b.dim(), 14);
        assert_eq!(b.goal_dim(), 14);
        assert_eq!(
            ObservationConfig::Fourier {
                frequencies: 3,
                actor_features: false
            }
            .dim(),
            14
        );
        assert_eq!(
            ObservationConfig::Fourier {
                frequencies: 3,
                actor_features: false
            }
            .input_dim(),
            28
        );
        assert_eq!(ObservationConfig::Position.input_dim(), 4);
        let f3 = ObservationConfig::Fourier {
            frequencies: 3,
            actor_features: false,
        };
        assert_eq!(f3.actor_columns(), Some(vec![0, 1, 14, 15]));
        let all = ObservationConfig::Fourier {
            frequencies: 3,
            actor_features: true,
        };
        assert_eq!(all.actor_columns(), None);
        assert_eq!(ObservationConfig::Position.actor_columns(), None);
        let mut o = vec![0.0f32; 14];
        b.write_observation(&map, Point::new(15.0, 2.5), &mut o);
        let (x, y) = (0.5f64, -0.5f64);
        assert_eq!(&o[..2], &[x as f32, y as f32]);
        for k in 0..3 {
            let w = std::f64::consts::PI * f64::from(1u32 << k);
            let want = [(w * x).sin(), (w * x).cos(), (w * y).sin(), (w * y).cos()];
            for (j, v) in want.iter().enumerate() {
                assert!(
                    (f64::from(o[2 + 4 * k + j]) - v).abs() < 1e-6,
                    "k {k} j {j}"
                );
            }
        }
        let mut g = vec![0.0f32; 14];
        b.write_goal(Point::new(15.0, 2.5), &mut g);
        assert_eq!(g, o, "a goal is encoded as a position is");
        let bad = ObservationConfig::Fourier {
            frequencies: 0,
            actor_features: false,
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("observation.frequencies"));
    }
}
