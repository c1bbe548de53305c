//! Observations: the agent's input, scaled to [-1, 1] by the world's size.
//!
//! The input is split as a goal-conditioned environment needs it: a goal-free
//! *observation* of the robot's state, then the scaled *desired goal*. With the default
//! [`ObservationConfig::Position`] the input is exactly PATHWORLD.md's `(x, y, gx, gy)`.
//! [`ObservationConfig::RangeSensors`] appends range readings (for maps the agent has
//! never seen) between the position and the goal.

use serde::{Deserialize, Serialize};

use rlpath_map::{Map, Point};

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
    /// border, capped at `max_range` and scaled to [-1, 1].
    RangeSensors { rays: u32, max_range: f64 },
}

impl ObservationConfig {
    /// Checks the fields.
    pub fn validate(&self) -> Result<(), Error> {
        if let ObservationConfig::RangeSensors { rays, max_range } = self {
            if *rays == 0 || *rays > 360 {
                return Err(Error::config(
                    "observation.rays",
                    format!("must be between 1 and 360, found {rays}"),
                ));
            }
            if !(max_range.is_finite() && *max_range > 0.0) {
                return Err(Error::config(
                    "observation.max_range",
                    format!("must be a positive finite number, found {max_range}"),
                ));
            }
        }
        Ok(())
    }

    /// Length of the goal-free observation.
    pub fn dim(&self) -> usize {
        match self {
            ObservationConfig::Position => 2,
            ObservationConfig::RangeSensors { rays, .. } => 2 + *rays as usize,
        }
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
}

impl ObservationBuilder {
    pub fn new(config: ObservationConfig, map: &Map) -> Result<Self, Error> {
        config.validate()?;
        let (rays, max_range) = match &config {
            ObservationConfig::Position => (Vec::new(), 1.0),
            ObservationConfig::RangeSensors { rays, max_range } => {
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
        Ok(Self {
            config,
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
        2 + self.rays.len()
    }

    /// Writes the goal-free observation at `pos` into `out[..self.dim()]`.
    pub fn write_observation(&self, map: &Map, pos: Point, out: &mut [f32]) {
        out[0] = scale(pos.x, self.width);
        out[1] = scale(pos.y, self.height);
        for (o, dir) in out[2..self.dim()].iter_mut().zip(&self.rays) {
            let d = map.ray_distance(pos, *dir, self.max_range);
            *o = scale(d, self.max_range);
        }
    }

    /// Writes the scaled goal into `out[..2]`.
    pub fn write_goal(&self, goal: Point, out: &mut [f32]) {
        out[0] = scale(goal.x, self.width);
        out[1] = scale(goal.y, self.height);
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
        };
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("observation.rays"));
    }
}
