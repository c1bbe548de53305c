//! [`StartGoalDistribution`]: where training episodes start and which goal they head for.
//!
//! The paper starts every episode at the map's start, towards the map's goal. rlpath can
//! also start a share of the training episodes from a uniformly random free position
//! ("exploring starts"), a share from a random free position near the goal and in its
//! sight, and send a share towards a random free goal; evaluations always use the map's
//! own start and goal. The trainer draws one `(start, goal)` per episode with
//! [`StartGoalDistribution::sample`].

use rand::Rng;

use rlpath_core::FieldError;
use rlpath_map::{Map, Point};

/// How many candidate positions a draw tries before it falls back to the map's own start
/// or goal (a map with almost no free space).
const TRIES: usize = 10_000;

/// The shares of training episodes that start or end somewhere else than the map's start
/// and goal. All zero is the paper's protocol.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartGoalDistribution {
    /// Episodes from a uniformly random free position.
    pub random_start_fraction: f64,
    /// Episodes from a uniformly random free position within `goal_start_radius` of the
    /// goal and in its line of sight. With `random_start_fraction`, at most 1 in all.
    pub goal_start_fraction: f64,
    /// World units.
    pub goal_start_radius: f64,
    /// Episodes towards a uniformly random free goal.
    pub random_goal_fraction: f64,
}

impl StartGoalDistribution {
    /// Every episode from the map's start towards the map's goal.
    pub const PAPER: StartGoalDistribution = StartGoalDistribution {
        random_start_fraction: 0.0,
        goal_start_fraction: 0.0,
        goal_start_radius: 1.0,
        random_goal_fraction: 0.0,
    };

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), FieldError> {
        if !(0.0..=1.0).contains(&self.random_start_fraction) {
            return Err(FieldError::new(
                "random_start_fraction",
                format!("must be in [0, 1], found {}", self.random_start_fraction),
            ));
        }
        if !(0.0..=1.0).contains(&self.goal_start_fraction) {
            return Err(FieldError::new(
                "goal_start_fraction",
                format!("must be in [0, 1], found {}", self.goal_start_fraction),
            ));
        }
        if self.goal_start_fraction + self.random_start_fraction > 1.0 + 1e-12 {
            return Err(FieldError::new(
                "goal_start_fraction",
                format!(
                    "{} and random_start_fraction = {} add up to more than 1 (they are shares \
                     of the training episodes); lower one of them, e.g. goal_start_fraction \
                     to {}",
                    self.goal_start_fraction,
                    self.random_start_fraction,
                    ((1.0 - self.random_start_fraction) * 1e6).round().max(0.0) / 1e6
                ),
            ));
        }
        if !(self.goal_start_radius.is_finite() && self.goal_start_radius > 0.0) {
            return Err(FieldError::new(
                "goal_start_radius",
                format!(
                    "must be a positive number of world units, found {}",
                    self.goal_start_radius
                ),
            ));
        }
        if !(0.0..=1.0).contains(&self.random_goal_fraction) {
            return Err(FieldError::new(
                "random_goal_fraction",
                format!("must be in [0, 1], found {}", self.random_goal_fraction),
            ));
        }
        Ok(())
    }

    /// One episode's start and goal on `map`. A draw that finds no position (almost no
    /// free space) falls back to the map's own start or goal. The random numbers drawn,
    /// in order: one uniform for the start when a start fraction is above 0, the start's
    /// candidates, one uniform for the goal when `random_goal_fraction` is above 0, the
    /// goal's candidates.
    pub fn sample<R: Rng + ?Sized>(&self, map: &Map, rng: &mut R) -> (Point, Point) {
        let (near, uniform) = (self.goal_start_fraction, self.random_start_fraction);
        let start = if near > 0.0 || uniform > 0.0 {
            let u = rng.random::<f64>();
            if u < near {
                near_goal_point(map, self.goal_start_radius, rng)
            } else if u < near + uniform {
                random_free_point(map, rng)
            } else {
                None
            }
            .unwrap_or(map.start())
        } else {
            map.start()
        };
        let goal =
            if self.random_goal_fraction > 0.0 && rng.random::<f64>() < self.random_goal_fraction {
                random_free_point(map, rng).unwrap_or(map.goal())
            } else {
                map.goal()
            };
        (start, goal)
    }
}

/// The first of up to [`TRIES`] positions drawn by `draw` that is free, outside the map
/// goal's tolerance and passes `also` (`None` when none does: almost no such space).
fn draw_free<R: Rng + ?Sized>(
    map: &Map,
    rng: &mut R,
    mut draw: impl FnMut(&mut R) -> Point,
    also: impl Fn(Point) -> bool,
) -> Option<Point> {
    (0..TRIES)
        .map(|_| draw(rng))
        .find(|&p| map.point_free(p) && p.dist(map.goal()) > map.goal_tolerance() && also(p))
}

/// A uniformly random free position of `map` outside the goal's tolerance: a start, or a
/// random goal.
pub fn random_free_point<R: Rng + ?Sized>(map: &Map, rng: &mut R) -> Option<Point> {
    let b = map.bounds();
    let draw = |rng: &mut R| {
        Point::new(
            rng.random_range(b.min.x..=b.max.x),
            rng.random_range(b.min.y..=b.max.y),
        )
    };
    draw_free(map, rng, draw, |_| true)
}

/// A uniformly random free position within `radius` of the goal, outside its tolerance
/// and in its line of sight.
pub fn near_goal_point<R: Rng + ?Sized>(map: &Map, radius: f64, rng: &mut R) -> Option<Point> {
    let g = map.goal();
    let draw = |rng: &mut R| {
        // Uniform in the disk: the distance goes as the square root of a uniform draw.
        let (u, theta): (f64, f64) = (rng.random(), rng.random_range(0.0..std::f64::consts::TAU));
        let d = radius * u.sqrt();
        Point::new(g.x + d * theta.cos(), g.y + d * theta.sin())
    };
    draw_free(map, rng, draw, |p| map.segment_free(p, g))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rlpath_map::{MapSpec, ObstacleSpec};

    fn map(obstacles: Vec<ObstacleSpec>) -> Map {
        Map::new(MapSpec {
            name: "t".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.0, 1.0],
            goal: [5.0, 5.0],
            goal_tolerance: 0.5,
            obstacles,
            movers: Vec::new(),
        })
        .expect("valid map")
    }

    #[test]
    fn near_goal_points_are_free_close_in_sight_and_spread_over_the_disk() {
        // A wall just left of the goal: the disk's left part is out of sight.
        let m = map(vec![ObstacleSpec {
            min: [3.5, 2.0],
            max: [4.0, 8.0],
        }]);
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let starts: Vec<Point> = (0..2000)
            .map(|_| near_goal_point(&m, 3.0, &mut rng).expect("a start exists"))
            .collect();
        for p in &starts {
            let d = p.dist(m.goal());
            assert!(d <= 3.0 + 1e-9 && d > 0.5, "{p:?} at {d}");
            assert!(m.point_free(*p) && m.segment_free(*p, m.goal()), "{p:?}");
            assert!(p.x > 3.5, "{p:?} is behind the wall");
        }
        // Uniform over the area: about half the starts lie beyond 3 / sqrt(2) from the goal.
        let far = starts
            .iter()
            .filter(|p| p.dist(m.goal()) > 3.0 / 2f64.sqrt())
            .count();
        assert!(
            (800..1200).contains(&far),
            "{far} of 2000 in the outer half"
        );
        // Nowhere to start inside the goal's own tolerance.
        assert_eq!(near_goal_point(&m, 0.4, &mut rng), None);
    }

    #[test]
    fn the_paper_always_starts_at_the_start_and_shares_are_respected() {
        let m = map(vec![]);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..100 {
            assert_eq!(
                StartGoalDistribution::PAPER.sample(&m, &mut rng),
                (m.start(), m.goal())
            );
        }
        let d = StartGoalDistribution {
            random_start_fraction: 0.5,
            goal_start_fraction: 0.25,
            goal_start_radius: 2.0,
            random_goal_fraction: 0.5,
        };
        d.validate().expect("valid");
        let draws: Vec<(Point, Point)> = (0..4000).map(|_| d.sample(&m, &mut rng)).collect();
        let at_start = draws.iter().filter(|(s, _)| *s == m.start()).count();
        let near = draws
            .iter()
            .filter(|(s, _)| *s != m.start() && s.dist(m.goal()) <= 2.0)
            .count();
        let other_goal = draws.iter().filter(|(_, g)| *g != m.goal()).count();
        assert!(
            (850..1150).contains(&at_start),
            "{at_start} of 4000 at the start"
        );
        // The near-goal quarter, and the few uniform starts that land near the goal too.
        assert!((950..1400).contains(&near), "{near} of 4000 near the goal");
        assert!(
            (1800..2200).contains(&other_goal),
            "{other_goal} of 4000 other goals"
        );
        for (s, g) in draws {
            assert!(m.point_free(s) && m.point_free(g));
        }
    }

    #[test]
    fn bad_shares_are_named() {
        let ok = StartGoalDistribution::PAPER;
        let e = StartGoalDistribution {
            goal_start_fraction: 0.5,
            random_start_fraction: 0.7,
            ..ok
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.field, "goal_start_fraction");
        assert!(e.reason.contains("to 0.3"), "{e}");
        for (d, field) in [
            (
                StartGoalDistribution {
                    random_start_fraction: -0.1,
                    ..ok
                },
                "random_start_fraction",
            ),
            (
                StartGoalDistribution {
                    goal_start_radius: f64::INFINITY,
                    ..ok
                },
                "goal_start_radius",
            ),
            (
                StartGoalDistribution {
                    random_goal_fraction: 1.5,
                    ..ok
                },
                "random_goal_fraction",
            ),
        ] {
            assert_eq!(d.validate().unwrap_err().field, field);
        }
    }
}
