//! [`Curriculum`]: a reverse curriculum of training starts (Florensa et al. 2017, "Reverse
//! Curriculum Generation for Reinforcement Learning"), measured by the exact geodesic
//! distance to the goal.
//!
//! A share of the training episodes starts at a uniformly random free position whose
//! shortest path to the goal is at most the curriculum's radius. The radius begins small,
//! so those episodes reach the goal from the first updates on any map, and grows by
//! `growth` each time `success` of a window of `window` such episodes reached the goal:
//! the starts move out along the paths (round walls, through doors, out of pockets) only
//! as fast as the policy follows. The state (radius and the current window's counts) is
//! saved with the run, so a resumed run goes on exactly.
//!
//! Where in the radius: `along = "ball"` draws uniformly over the free positions within it;
//! `along = "path"` draws a point of the exact shortest path from the map's start whose
//! remaining length to the goal is uniform between the goal's tolerance and the radius,
//! moved by up to `jitter`
//! (a free point): narrow doors and corridors, a sliver of the ball, are then drawn as
//! often as their share of the path.

use rand::Rng;
use serde::{Deserialize, Serialize};

use rlpath_core::FieldError;
use rlpath_map::{Map, Point};
use rlpath_planners::GoalDistance;

/// How many candidate positions one draw tries before it gives up (the caller then falls
/// back to its other starts).
const TRIES: usize = 2_000;

/// The curriculum's settings (`train.curriculum = { fraction = 0.2, ... }`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CurriculumConfig {
    /// Share of the training episodes that start within the radius (drawn first; the
    /// other starts share the rest in their own proportions).
    pub fraction: f64,
    /// The first radius, world units of shortest path to the goal.
    pub start_radius: f64,
    /// Factor the radius grows by after a successful window.
    pub growth: f64,
    /// Share of a window's episodes that must reach the goal for the radius to grow.
    pub success: f64,
    /// Curriculum episodes per window.
    pub window: u32,
    /// Where the starts lie within the radius (see the [module docs](self)).
    pub along: Along,
    /// `along = "path"`: how far (world units) a start may lie off the path.
    pub jitter: f64,
}

/// Where a curriculum start lies within the radius.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Along {
    /// Uniformly over the free positions within the radius.
    Ball,
    /// On the exact shortest path from the map's start, within `jitter` of it.
    Path,
}

impl Default for CurriculumConfig {
    fn default() -> Self {
        Self {
            fraction: 0.2,
            start_radius: 2.0,
            growth: 1.5,
            success: 0.6,
            window: 10,
            along: Along::Ball,
            jitter: 0.25,
        }
    }
}

/// A radius beyond any map's paths: a curriculum that starts there draws from the whole
/// path at once ([`CurriculumConfig::whole_path`]).
pub const WHOLE_PATH: f64 = 1e9;

impl CurriculumConfig {
    /// Starts on the whole exact shortest path from the first episode on (the
    /// `train.path_start_fraction` of training episodes, each within `jitter` of a point
    /// drawn uniformly by length along the path): `along = "path"` with a radius that
    /// already covers it, so it never moves.
    pub fn whole_path(fraction: f64) -> Self {
        Self {
            fraction,
            start_radius: WHOLE_PATH,
            along: Along::Path,
            ..Self::default()
        }
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), FieldError> {
        let in_unit = |v: f64| v.is_finite() && (0.0..=1.0).contains(&v);
        if !in_unit(self.fraction) {
            return Err(FieldError::new(
                "fraction",
                format!("must be in [0, 1], found {}", self.fraction),
            ));
        }
        if !(self.start_radius.is_finite() && self.start_radius > 0.0) {
            return Err(FieldError::new(
                "start_radius",
                format!(
                    "must be a positive number of world units, found {}",
                    self.start_radius
                ),
            ));
        }
        if !(self.growth.is_finite() && self.growth > 1.0 && self.growth <= 10.0) {
            return Err(FieldError::new(
                "growth",
                format!("must be in (1, 10], found {}", self.growth),
            ));
        }
        if !(in_unit(self.success) && self.success > 0.0) {
            return Err(FieldError::new(
                "success",
                format!("must be in (0, 1], found {}", self.success),
            ));
        }
        if !(self.jitter.is_finite() && self.jitter >= 0.0) {
            return Err(FieldError::new(
                "jitter",
                format!(
                    "must be a number of world units >= 0, found {}",
                    self.jitter
                ),
            ));
        }
        if !(1..=10_000).contains(&self.window) {
            return Err(FieldError::new(
                "window",
                format!("must be in 1..=10000, found {}", self.window),
            ));
        }
        Ok(())
    }
}

/// Where the curriculum stands: saved with the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurriculumState {
    /// The current radius (world units of shortest path).
    pub radius: f64,
    /// Curriculum episodes in the current window, and how many of them reached the goal.
    pub tried: u32,
    pub reached: u32,
}

/// A reverse curriculum in progress. See the [module docs](self).
#[derive(Clone, Debug, PartialEq)]
pub struct Curriculum {
    config: CurriculumConfig,
    state: CurriculumState,
    /// `along = "path"`: the exact shortest path, from the goal back to the start, with
    /// each point's remaining length to the goal (empty until [`Curriculum::with_path`]).
    path: Vec<(Point, f64)>,
}

impl Curriculum {
    /// A curriculum at its first radius.
    pub fn new(config: CurriculumConfig) -> Self {
        let state = CurriculumState {
            radius: config.start_radius,
            tried: 0,
            reached: 0,
        };
        Self {
            config,
            state,
            path: Vec::new(),
        }
    }

    /// The same curriculum drawing `along = "path"` starts on `path` (start to goal: the
    /// exact shortest path of the map; [`GoalDistance::path_from`]).
    pub fn with_path(mut self, path: &[Point]) -> Self {
        let mut remaining = 0.0;
        let mut back = Vec::with_capacity(path.len());
        for (i, &p) in path.iter().enumerate().rev() {
            if let Some(&next) = path.get(i + 1) {
                remaining += p.dist(next);
            }
            back.push((p, remaining));
        }
        self.path = back;
        self
    }

    /// This curriculum (its settings and path) at a saved state.
    ///
    /// # Errors
    /// A state that could not have been saved (a radius not positive and finite, more
    /// successes than tries, a window past its size) names its field.
    pub fn restored(self, state: CurriculumState) -> Result<Self, FieldError> {
        let config = &self.config;
        if !(state.radius.is_finite() && state.radius > 0.0) {
            return Err(FieldError::new("radius", format!("{}", state.radius)));
        }
        if state.reached > state.tried || state.tried >= config.window {
            return Err(FieldError::new(
                "tried",
                format!(
                    "{} tried, {} reached, in a window of {}",
                    state.tried, state.reached, config.window
                ),
            ));
        }
        Ok(Self { state, ..self })
    }

    pub fn config(&self) -> &CurriculumConfig {
        &self.config
    }

    pub fn state(&self) -> &CurriculumState {
        &self.state
    }

    /// Whether this episode is a curriculum episode (one draw from `rng`).
    pub fn pick<R: Rng + ?Sized>(&self, rng: &mut R) -> bool {
        rng.random::<f64>() < self.config.fraction
    }

    /// A uniformly random free position of `map` within the radius of `field`'s goal
    /// (shortest path), not in the goal's tolerance circle; `None` when `TRIES` draws
    /// found none.
    pub fn draw<R: Rng + ?Sized>(
        &self,
        map: &Map,
        field: &GoalDistance<'_>,
        rng: &mut R,
    ) -> Option<Point> {
        if self.config.along == Along::Path {
            return self.draw_on_path(map, rng);
        }
        let goal = field.goal();
        let r = self.state.radius;
        // The shortest path is at least the straight line: draw in the disc round the goal.
        let (x0, x1) = ((goal.x - r).max(0.0), (goal.x + r).min(map.width()));
        let (y0, y1) = ((goal.y - r).max(0.0), (goal.y + r).min(map.height()));
        let tol = map.goal_tolerance();
        (0..TRIES).find_map(|_| {
            let p = Point::new(rng.random_range(x0..=x1), rng.random_range(y0..=y1));
            let d = p.dist(goal);
            (d <= r && d > tol && map.point_free(p) && field.distance(p) <= r).then_some(p)
        })
    }

    /// A point of the path `s` short of the goal, `s` uniform in `[tolerance, min(radius,
    /// length)]`, moved by up to `jitter` to a free position (else the point itself).
    fn draw_on_path<R: Rng + ?Sized>(&self, map: &Map, rng: &mut R) -> Option<Point> {
        let total = self.path.last()?.1;
        // Past the goal's tolerance circle: an episode started inside it would end at once.
        let hi = self.state.radius.min(total);
        let s = rng.random_range(map.goal_tolerance().min(hi)..=hi);
        let k = self.path.iter().position(|&(_, r)| r >= s)?;
        let (q, rq) = self.path[k];
        let on = if k == 0 {
            q
        } else {
            // Between path[k - 1] (nearer the goal, remaining rp <= s) and path[k].
            let (p, rp) = self.path[k - 1];
            let t = if rq > rp { (s - rp) / (rq - rp) } else { 0.0 };
            p + (q - p) * t
        };
        let j = self.config.jitter;
        let tol = map.goal_tolerance();
        let goal = self.path[0].0;
        let jittered = (0..64).find_map(|_| {
            let (a, r) = (
                rng.random_range(0.0..std::f64::consts::TAU),
                j * rng.random::<f64>().sqrt(),
            );
            let p = on + Point::new(r * a.cos(), r * a.sin());
            (map.point_free(p) && p.dist(goal) > tol).then_some(p)
        });
        jittered.or_else(|| (map.point_free(on) && on.dist(goal) > tol).then_some(on))
    }

    /// Counts a finished curriculum episode; after a full window the radius grows if
    /// enough of it reached the goal (up to `max_radius`), and a new window begins.
    pub fn record(&mut self, reached: bool, max_radius: f64) {
        let s = &mut self.state;
        s.tried += 1;
        s.reached += u32::from(reached);
        if s.tried >= self.config.window {
            if f64::from(s.reached) >= self.config.success * f64::from(s.tried) {
                s.radius = (s.radius * self.config.growth).min(max_radius.max(s.radius));
            }
            s.tried = 0;
            s.reached = 0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::wall_map;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn config() -> CurriculumConfig {
        CurriculumConfig {
            window: 4,
            success: 0.75,
            growth: 2.0,
            start_radius: 1.0,
            fraction: 0.5,
            ..CurriculumConfig::default()
        }
    }

    #[test]
    fn the_radius_grows_only_after_a_successful_window() {
        let mut c = Curriculum::new(config());
        for reached in [true, true, false, false] {
            c.record(reached, 100.0);
        }
        assert_eq!(c.state().radius, 1.0, "2 of 4 is below 75 %");
        for reached in [true, true, true] {
            c.record(reached, 100.0);
            assert_eq!(c.state().radius, 1.0, "not before the window is full");
        }
        c.record(false, 100.0);
        assert_eq!(c.state().radius, 2.0, "3 of 4");
        assert_eq!((c.state().tried, c.state().reached), (0, 0));
        for _ in 0..4 {
            c.record(true, 3.0);
        }
        assert_eq!(c.state().radius, 3.0, "capped");
    }

    #[test]
    fn draws_lie_within_the_radius_along_the_shortest_path() {
        let map = wall_map();
        let field = GoalDistance::new(&map, map.goal());
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut c = Curriculum::new(config());
        for _ in 0..3 {
            c.record(true, 100.0);
        }
        c.record(true, 100.0);
        c.record(true, 100.0);
        for _ in 0..3 {
            c.record(true, 100.0);
        }
        let r = c.state().radius;
        assert_eq!(r, 4.0);
        for _ in 0..200 {
            let p = c.draw(&map, &field, &mut rng).unwrap();
            assert!(map.point_free(p));
            assert!(field.distance(p) <= r);
            // Never beyond the wall: the geodesic distance from there is more than 4.
            assert!(p.x > 5.0, "{p:?}");
        }
    }

    #[test]
    fn path_starts_follow_the_shortest_path_out_from_the_goal() {
        let map = wall_map();
        let field = GoalDistance::new(&map, map.goal());
        let path = field.path_from(map.start()).unwrap();
        let c = CurriculumConfig {
            along: Along::Path,
            jitter: 0.0,
            start_radius: 3.0,
            ..config()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let cur = Curriculum::new(c.clone()).with_path(&path);
        for _ in 0..100 {
            let p = cur.draw(&map, &field, &mut rng).unwrap();
            // On the last leg, from the corner (5.25, 8.25) down to the goal (7, 2).
            let d = field.distance(p);
            assert!(d <= 3.0 + 1e-9 && d > 0.5, "{p:?} at {d}");
            assert!(p.x >= 5.25 - 1e-9, "{p:?}");
        }
        // A radius past the path's length: anywhere along it, the wall's far side too.
        let far = Curriculum::new(CurriculumConfig {
            start_radius: 100.0,
            jitter: 0.3,
            ..c
        })
        .with_path(&path);
        let west = (0..300)
            .filter_map(|_| far.draw(&map, &field, &mut rng))
            .inspect(|&p| assert!(map.point_free(p)))
            .filter(|p| p.x < 3.75)
            .count();
        assert!(west > 30, "{west} of 300 west of the wall");
    }

    #[test]
    fn bad_settings_and_states_name_their_field() {
        let bad = [
            CurriculumConfig {
                fraction: 1.5,
                ..config()
            },
            CurriculumConfig {
                start_radius: 0.0,
                ..config()
            },
            CurriculumConfig {
                growth: 1.0,
                ..config()
            },
            CurriculumConfig {
                success: 0.0,
                ..config()
            },
            CurriculumConfig {
                window: 0,
                ..config()
            },
            CurriculumConfig {
                jitter: -1.0,
                ..config()
            },
        ];
        let fields: Vec<_> = bad
            .iter()
            .map(|c| c.validate().unwrap_err().field)
            .collect();
        assert_eq!(
            fields,
            [
                "fraction",
                "start_radius",
                "growth",
                "success",
                "window",
                "jitter"
            ]
        );
        let state = CurriculumState {
            radius: 2.0,
            tried: 1,
            reached: 2,
        };
        assert_eq!(
            Curriculum::new(config()).restored(state).unwrap_err().field,
            "tried"
        );
        let state = CurriculumState {
            radius: f64::NAN,
            tried: 0,
            reached: 0,
        };
        assert_eq!(
            Curriculum::new(config()).restored(state).unwrap_err().field,
            "radius"
        );
    }
}
