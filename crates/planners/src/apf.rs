//! [`Apf`]: gradient descent on an artificial potential field.
//!
//! O. Khatib, "Real-time obstacle avoidance for manipulators and mobile robots",
//! *The International Journal of Robotics Research* 5(1), 1986, pp. 90-98.
//!
//! The robot follows the force `F = F_att + sum F_rep` in steps of fixed length
//! [`Apf::step`]:
//!
//! - attraction towards the goal `g`: `F_att = k_att (g - p) / max(|g - p|, 1)`, the
//!   gradient of a potential that is quadratic within distance 1 of the goal and conic
//!   (constant pull `k_att`) beyond it, so the pull neither explodes far away nor has a
//!   kink at the goal ([`Apf::attraction`] is `k_att`);
//! - Khatib's FIRAS repulsion from the nearest point of each grown obstacle and from each
//!   side of the shrunk world's border at distance `rho` below the influence distance
//!   `rho0` ([`Apf::influence`]): `F_rep = k_rep (1 / rho - 1 / rho0) / rho^2`, directed
//!   away from that nearest point ([`Apf::repulsion`] is `k_rep`).
//!
//! Every step must be [`Map::segment_free`]; a blocked step ends the run with
//! [`NoPath`](crate::ErrorKind::NoPath). Once the robot is within
//! [`Map::goal_tolerance`] of the goal and sees it over a free segment, the goal itself is
//! the last waypoint. APF is a local method and stops in local minima of the potential
//! (a cup opening away from the goal is the classic trap): when the robot has moved less
//! than a tenth of its travelled distance over the last [`APF_STUCK_WINDOW`] steps (it
//! oscillates about a minimum), when the force vanishes, or when
//! [`Apf::max_iterations`] steps did not reach the goal, the run ends with
//! [`Stuck`](crate::ErrorKind::Stuck). It never runs longer than `max_iterations` steps.

use rlpath_map::{Map, Point, Rect};

use crate::check;
use crate::error::Error;
use crate::plan::{Plan, Planner};

/// The number of steps over which [`Apf`] measures its progress: less than a tenth of
/// `APF_STUCK_WINDOW * step` of net displacement over that many steps means it is stuck.
pub const APF_STUCK_WINDOW: usize = 50;

/// Artificial potential field planner (Khatib 1986). See the [module docs](self).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Apf {
    /// Length of every step, in world units (finite, positive). Default 0.1.
    pub step: f64,
    /// The most steps taken before giving up (at least 1). Default 5000.
    pub max_iterations: usize,
    /// Attractive gain `k_att` (finite, positive). Default 1.0: a unit pull towards the
    /// goal beyond distance 1 of it.
    pub attraction: f64,
    /// Repulsive gain `k_rep` (finite, positive). Default 1.0: with the default influence
    /// the repulsion of one obstacle equals the default pull at about 0.6 units from it,
    /// which keeps the default 0.1 steps well clear of the grown obstacles.
    pub repulsion: f64,
    /// Influence distance `rho0` beyond which obstacles and border do not repel, in world
    /// units (finite, positive). Default 1.5.
    pub influence: f64,
}

impl Apf {
    /// The planner's name.
    pub const NAME: &'static str = "apf";

    fn validate(&self) -> Result<(), Error> {
        check::positive("step", self.step)?;
        check::nonzero("max_iterations", self.max_iterations)?;
        check::positive("attraction", self.attraction)?;
        check::positive("repulsion", self.repulsion)?;
        check::positive("influence", self.influence)
    }

    /// The FIRAS repulsion at distance `rho` along the unit vector `away`.
    fn repel(&self, rho: f64, away: Point) -> Point {
        if rho >= self.influence {
            return Point::default();
        }
        // On an obstacle's edge (rho = 0) the force is as large as a finite float allows.
        let rho = rho.max(1e-9);
        away * (self.repulsion * (1.0 / rho - 1.0 / self.influence) / (rho * rho))
    }

    /// The total force at `p`.
    fn force(&self, map: &Map, p: Point) -> Point {
        self.force_with(map, p, map.goal(), &[])
    }

    /// The force at `p` towards `goal`, with the rectangles `extra` (already grown by the
    /// robot's radius: the movers where they are) repelling like the grown obstacles.
    pub fn force_with(&self, map: &Map, p: Point, goal: Point, extra: &[Rect]) -> Point {
        let to_goal = goal - p;
        let mut f = to_goal * (self.attraction / to_goal.norm().max(1.0));
        for g in map.grown_obstacles().iter().chain(extra) {
            let (rho, away) = away_from_rect(p, g);
            f = f + self.repel(rho, away);
        }
        let b = map.bounds();
        for (rho, away) in [
            (p.x - b.min.x, Point::new(1.0, 0.0)),
            (b.max.x - p.x, Point::new(-1.0, 0.0)),
            (p.y - b.min.y, Point::new(0.0, 1.0)),
            (b.max.y - p.y, Point::new(0.0, -1.0)),
        ] {
            f = f + self.repel(rho, away);
        }
        f
    }
}

impl Default for Apf {
    /// Step 0.1, 5000 iterations, attraction 1.0, repulsion 1.0, influence 1.5.
    fn default() -> Self {
        Self {
            step: 0.1,
            max_iterations: 5000,
            attraction: 1.0,
            repulsion: 1.0,
            influence: 1.5,
        }
    }
}

/// Distance from the free point `p` to the rectangle `r` and the unit vector from the
/// rectangle's nearest point to `p` (on the edge, the outward normal).
fn away_from_rect(p: Point, r: &Rect) -> (f64, Point) {
    let nearest = Point::new(p.x.clamp(r.min.x, r.max.x), p.y.clamp(r.min.y, r.max.y));
    let v = p - nearest;
    let rho = v.norm();
    if rho > 0.0 {
        return (rho, v * (1.0 / rho));
    }
    let normal = if p.x <= r.min.x {
        Point::new(-1.0, 0.0)
    } else if p.x >= r.max.x {
        Point::new(1.0, 0.0)
    } else if p.y <= r.min.y {
        Point::new(0.0, -1.0)
    } else {
        Point::new(0.0, 1.0)
    };
    (0.0, normal)
}

impl Planner for Apf {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    /// Descends the potential from the start. [`Plan::expanded`] counts the steps taken.
    ///
    /// # Errors
    /// [`InvalidConfig`](crate::ErrorKind::InvalidConfig) naming the offending field;
    /// [`Stuck`](crate::ErrorKind::Stuck) in a local minimum or after
    /// [`max_iterations`](Self::max_iterations) steps;
    /// [`NoPath`](crate::ErrorKind::NoPath) when a step would collide.
    fn plan(&self, map: &Map) -> Result<Plan, Error> {
        self.validate()?;
        let goal = map.goal();
        let reached = |p: Point| p.dist(goal) <= map.goal_tolerance() && map.segment_free(p, goal);
        let mut waypoints = vec![map.start()];
        let mut p = map.start();
        for steps in 0..self.max_iterations {
            if reached(p) {
                return Ok(finish(waypoints, goal, steps));
            }
            let f = self.force(map, p);
            let norm = f.norm();
            if !(norm.is_finite() && norm > 1e-12) {
                return Err(Error::stuck(p.x, p.y, steps));
            }
            let next = p + f * (self.step / norm);
            if !map.segment_free(p, next) {
                return Err(Error::no_path(Self::NAME));
            }
            waypoints.push(next);
            p = next;
            let n = waypoints.len();
            if n > APF_STUCK_WINDOW {
                let moved = p.dist(waypoints[n - 1 - APF_STUCK_WINDOW]);
                if moved < 0.1 * APF_STUCK_WINDOW as f64 * self.step {
                    return Err(Error::stuck(p.x, p.y, steps + 1));
                }
            }
        }
        if reached(p) {
            return Ok(finish(waypoints, goal, self.max_iterations));
        }
        Err(Error::stuck(p.x, p.y, self.max_iterations))
    }
}

/// The plan through `waypoints` ending exactly at the goal.
fn finish(mut waypoints: Vec<Point>, goal: Point, steps: usize) -> Plan {
    if waypoints.last() != Some(&goal) {
        waypoints.push(goal);
    }
    Plan::new(Apf::NAME, waypoints, steps)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{bundled, map10};
    use crate::ErrorKind;

    #[test]
    fn open_map_is_crossed_almost_straight() {
        let map = map10(&[], [1.0, 1.0], [8.0, 6.0]);
        let plan = Apf::default().plan(&map).unwrap();
        assert!(plan.is_valid_on(&map), "{plan:?}");
        let straight = map.straight_line_length();
        assert!(plan.length >= straight - 1e-9);
        assert!(
            plan.length <= 1.05 * straight,
            "{} vs straight {straight}",
            plan.length
        );
        assert_eq!(plan.planner, "apf");
    }

    #[test]
    fn stops_within_tolerance_and_ends_exactly_at_the_goal() {
        let map = map10(&[], [5.0, 5.0], [6.0, 5.0]);
        let plan = Apf::default().plan(&map).unwrap();
        let n = plan.waypoints.len();
        assert_eq!(plan.waypoints[n - 1], map.goal());
        let last = plan.waypoints[n - 2];
        assert!(last.dist(map.goal()) <= map.goal_tolerance());
        // It stopped at the first step within the tolerance: 0.5 of the 1.0 at 0.1 a step.
        assert!(last.dist(map.goal()) > map.goal_tolerance() - 0.1 - 1e-9);
        assert_eq!(plan.expanded, n - 2);
        assert!(plan.is_valid_on(&map));
    }

    /// A cup between start and goal opening towards the start (away from the goal): the
    /// robot runs into it and the attraction is balanced by the cup's back wall.
    fn cup() -> Map {
        map10(
            &[
                [6.0, 3.0, 6.5, 7.0], // back wall, facing the goal
                [4.0, 3.0, 6.5, 3.5], // lower arm
                [4.0, 6.5, 6.5, 7.0], // upper arm
            ],
            [1.0, 5.0],
            [9.0, 5.0],
        )
    }

    #[test]
    fn cup_traps_it_in_a_local_minimum() {
        let map = cup();
        let e = Apf::default().plan(&map).unwrap_err();
        match *e.kind() {
            ErrorKind::Stuck { x, y, steps } => {
                // Inside the cup, in front of the back wall.
                assert!((4.0..5.75).contains(&x), "{e}");
                assert!((y - 5.0).abs() < 1.0, "{e}");
                assert!(steps < Apf::default().max_iterations, "{e}");
            }
            ref other => panic!("expected Stuck, got {other:?}"),
        }
        assert!(e
            .to_string()
            .starts_with("APF stuck in a local minimum at ("));
        // The exact planner shows a path exists.
        assert!(crate::exact_shortest_path(&map).is_ok());
    }

    #[test]
    fn running_out_of_iterations_is_stuck_not_a_hang() {
        let map = map10(&[], [1.0, 1.0], [8.0, 6.0]);
        let apf = Apf {
            max_iterations: 10,
            ..Apf::default()
        };
        let e = apf.plan(&map).unwrap_err();
        assert!(
            matches!(*e.kind(), ErrorKind::Stuck { steps: 10, .. }),
            "{e}"
        );
    }

    #[test]
    fn bundled_maps_give_a_valid_plan_or_an_error_in_bounded_steps() {
        for name in ["map1", "map2"] {
            let map = bundled(name);
            let apf = Apf::default();
            match apf.plan(&map) {
                Ok(plan) => {
                    assert!(plan.is_valid_on(&map), "{name}: {plan:?}");
                    assert!(plan.expanded <= apf.max_iterations);
                    assert!(plan.waypoints.len() <= apf.max_iterations + 2);
                }
                Err(e) => match *e.kind() {
                    ErrorKind::Stuck { steps, .. } => {
                        assert!(steps <= apf.max_iterations, "{name}: {e}")
                    }
                    ErrorKind::NoPath { planner } => assert_eq!(planner, "apf"),
                    ref other => panic!("{name}: unexpected {other:?}"),
                },
            }
        }
    }

    #[test]
    fn repulsion_points_away_from_the_nearest_point() {
        let r = Rect::new(2.0, 2.0, 4.0, 4.0);
        let (rho, away) = away_from_rect(Point::new(5.0, 3.0), &r);
        assert_eq!((rho, away), (1.0, Point::new(1.0, 0.0)));
        let (rho, away) = away_from_rect(Point::new(2.0, 3.0), &r);
        assert_eq!((rho, away), (0.0, Point::new(-1.0, 0.0)));
        let apf = Apf::default();
        assert_eq!(apf.repel(1.5, away), Point::default());
        assert!(apf.repel(0.0, away).is_finite());
    }

    #[test]
    fn invalid_fields_are_named() {
        let map = map10(&[], [1.0, 1.0], [3.0, 9.0]);
        let cases: [(Apf, &str); 6] = [
            (
                Apf {
                    step: 0.0,
                    ..Apf::default()
                },
                "step",
            ),
            (
                Apf {
                    max_iterations: 0,
                    ..Apf::default()
                },
                "max_iterations",
            ),
            (
                Apf {
                    attraction: f64::NAN,
                    ..Apf::default()
                },
                "attraction",
            ),
            (
                Apf {
                    repulsion: -1.0,
                    ..Apf::default()
                },
                "repulsion",
            ),
            (
                Apf {
                    influence: f64::INFINITY,
                    ..Apf::default()
                },
                "influence",
            ),
            (
                Apf {
                    step: f64::NEG_INFINITY,
                    ..Apf::default()
                },
                "step",
            ),
        ];
        for (planner, field) in cases {
            let e = planner.plan(&map).unwrap_err();
            match e.kind() {
                ErrorKind::InvalidConfig { field: f, .. } => assert_eq!(*f, field),
                other => panic!("{field}: {other:?}"),
            }
        }
    }
}
