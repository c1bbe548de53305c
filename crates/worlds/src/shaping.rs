//! [`Shaping`]: potential-based reward shaping with the exact geodesic distance to the goal
//! (Ng, Harada and Russell 1999, "Policy invariance under reward transformations").
//!
//! The potential of a position `p` is `phi(p) = -weight * d(p) / max_action`, with `d(p)`
//! the exact shortest-path distance from `p` to the episode's goal (the
//! [`GoalDistance`] field of the exact planner): one step's worth of reward per step's
//! worth of progress along the shortest path. A step from `p` to `p'` then earns
//! `gamma * phi(p') - phi(p)` on top of the task's reward. The shaped and the unshaped task
//! have the same optimal policies; what changes is how soon a learner finds out that a
//! detour round a wall leads somewhere, which the step reward alone only tells it once it
//! has reached the goal that way.
//!
//! The potential is of the position alone (towards the episode's own goal), so a transition
//! relabelled with another goal by hindsight replay keeps the same shaping term, and its
//! shaping is still potential-based for that goal: each goal's optimal policy is kept. A
//! position that cannot reach the goal (a pocket walled off) gets the map's bound on any
//! finite distance, one constant: no step leaves such a component, so its shaping is that
//! of a constant potential.

use serde::{Deserialize, Serialize};

use rlpath_core::FieldError;
use rlpath_map::{Map, Point};
use rlpath_planners::GoalDistance;

/// Which potential the shaping uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Potential {
    /// Minus the exact geodesic (shortest collision-free path) distance to the goal.
    Geodesic,
}

/// Reward shaping settings (`train.shaping = { potential = "geodesic", weight = 1.0 }`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shaping {
    pub potential: Potential,
    /// Reward per `max_action` of progress towards the goal (1: a step straight along the
    /// shortest path earns back the paper's step cost of 1).
    #[serde(default = "default_weight")]
    pub weight: f64,
}

fn default_weight() -> f64 {
    1.0
}

/// The geodesic potential at weight 1 (rlpath's default for `train.shaping`).
impl Default for Shaping {
    fn default() -> Self {
        Self {
            potential: Potential::Geodesic,
            weight: default_weight(),
        }
    }
}

impl Shaping {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), FieldError> {
        if !(self.weight.is_finite() && self.weight > 0.0 && self.weight <= 100.0) {
            return Err(FieldError::new(
                "weight",
                format!("must be in (0, 100], found {}", self.weight),
            ));
        }
        Ok(())
    }

    /// The potentials of `positions` (an episode's achieved goals, in order) on `map`
    /// towards `goal`, for an environment whose largest action component is `max_action`.
    pub fn potentials(
        &self,
        map: &Map,
        goal: Point,
        positions: &[Point],
        max_action: f64,
    ) -> Vec<f64> {
        self.potentials_in(&GoalDistance::new(map, goal), positions, max_action)
    }

    /// [`Shaping::potentials`] with the goal's distance field already built.
    pub fn potentials_in(
        &self,
        field: &GoalDistance<'_>,
        positions: &[Point],
        max_action: f64,
    ) -> Vec<f64> {
        let Potential::Geodesic = self.potential;
        let scale = -self.weight / max_action;
        positions
            .iter()
            .map(|&p| {
                let d = field.distance(p);
                scale * if d.is_finite() { d } else { field.bound() }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::wall_map;

    #[test]
    fn the_potential_is_minus_the_scaled_geodesic_distance() {
        let map = wall_map();
        let s = Shaping {
            potential: Potential::Geodesic,
            weight: 2.0,
        };
        let goal = map.goal();
        let pts = [Point::new(2.0, 2.0), Point::new(7.0, 5.0), goal];
        let phi = s.potentials(&map, goal, &pts, 0.5);
        // Over the wall's grown corners (3.75, 8.25) and (5.25, 8.25).
        let d0 = Point::new(2.0, 2.0).dist(Point::new(3.75, 8.25))
            + 1.5
            + Point::new(5.25, 8.25).dist(goal);
        assert!((phi[0] - (-2.0 / 0.5) * d0).abs() < 1e-9, "{}", phi[0]);
        assert!((phi[1] - (-4.0 * 3.0)).abs() < 1e-9);
        assert_eq!(phi[2], 0.0);
        // Far round the wall is lower than close in sight.
        assert!(phi[0] < phi[1]);
    }

    #[test]
    fn weights_are_checked() {
        for w in [0.0, -1.0, f64::NAN, 1e3] {
            let s = Shaping {
                potential: Potential::Geodesic,
                weight: w,
            };
            assert_eq!(s.validate().unwrap_err().field, "weight");
        }
    }
}
