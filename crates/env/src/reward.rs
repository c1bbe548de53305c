//! The pure reward function of PathWorld (PATHWORLD.md, "One step", item 4).
//!
//! Hindsight relabelling substitutes goals and recomputes rewards through this function,
//! never through a copy of its logic; the batched form is tested against the single one.

use rlpath_map::Point;

/// `reward(achieved, desired, collided)`: `r_goal` within `tolerance` of the goal, else
/// `r_collision` for a blocked move, else `r_step`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RewardFn {
    pub r_goal: f64,
    pub r_collision: f64,
    pub r_step: f64,
    /// Euclidean goal tolerance.
    pub tolerance: f64,
}

impl RewardFn {
    /// The goal counts as reached (the episode terminates): `|achieved - desired| <= tolerance`.
    #[inline]
    pub fn reached(&self, achieved: Point, desired: Point) -> bool {
        let dx = achieved.x - desired.x;
        let dy = achieved.y - desired.y;
        dx * dx + dy * dy <= self.tolerance * self.tolerance
    }

    /// The reward of a step that ended at `achieved` when the goal is `desired`.
    #[inline]
    pub fn reward(&self, achieved: Point, desired: Point, collided: bool) -> f64 {
        if self.reached(achieved, desired) {
            self.r_goal
        } else if collided {
            self.r_collision
        } else {
            self.r_step
        }
    }

    /// The batched form: `out[i] = reward(achieved[i], desired[i], collided[i])`.
    ///
    /// # Panics
    /// If the slices differ in length (a programming error, not an input error).
    pub fn reward_batch(
        &self,
        achieved: &[Point],
        desired: &[Point],
        collided: &[bool],
        out: &mut [f64],
    ) {
        assert!(
            achieved.len() == desired.len()
                && desired.len() == collided.len()
                && collided.len() == out.len(),
            "reward_batch: slices differ in length"
        );
        for (((a, d), &c), o) in achieved.iter().zip(desired).zip(collided).zip(out) {
            *o = self.reward(*a, *d, c);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: RewardFn = RewardFn {
        r_goal: 10.0,
        r_collision: -10.0,
        r_step: -1.0,
        tolerance: 0.5,
    };

    #[test]
    fn goal_beats_collision() {
        let g = Point::new(5.0, 5.0);
        assert_eq!(R.reward(Point::new(5.3, 5.3), g, true), 10.0);
        assert_eq!(R.reward(Point::new(5.0, 5.5), g, false), 10.0);
        assert_eq!(R.reward(Point::new(5.0, 5.51), g, true), -10.0);
        assert_eq!(R.reward(Point::new(5.0, 5.51), g, false), -1.0);
    }
}
