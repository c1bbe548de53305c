//! Start/goal pairs on a map's obstacles: drawn uniformly in the world shrunk by the
//! robot's clearance, free, at least `min_distance` apart (and farther than the goal
//! tolerance), with a goal region clear of obstacles in the first half of the tries, and
//! reachable (the exact planner); [`draw_pair`] for existing maps.

use rand::Rng;
use rlpath_core::FieldError;
use rlpath_map::{Map, MapSpec, Point, Rect};
use rlpath_planners::{exact_shortest_path, Plan};

use crate::error::WorldsError;
use crate::layout::{free, goal_region_free, q, uniform};

/// Why drawn pairs were refused.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct PairStats {
    /// A point outside the free space (or a goal region not clear, early on).
    pub not_free: usize,
    /// Start and goal closer than `min_distance`.
    pub too_close: usize,
    /// Free and far enough apart, but not joined by a path.
    pub unreachable: usize,
}

impl PairStats {
    pub fn describe(&self) -> String {
        format!(
            "{} points not free, {} pairs closer than min_distance, {} pairs unreachable",
            self.not_free, self.too_close, self.unreachable
        )
    }
}

fn sample<R: Rng + ?Sized>(rng: &mut R, b: &Rect) -> Point {
    Point::new(
        q(uniform(rng, b.min.x, b.max.x)),
        q(uniform(rng, b.min.y, b.max.y)),
    )
}

/// The first acceptable pair in `tries` draws on the obstacles of `template` (its world,
/// clearance, tolerance and name too), as a map with its exact shortest path; `None`
/// after the tries or after `max_plans` unreachable pairs. Coordinates are rounded to
/// 0.01.
pub(crate) fn find_pair<R: Rng + ?Sized>(
    template: &MapSpec,
    min_distance: f64,
    rng: &mut R,
    tries: usize,
    max_plans: usize,
    stats: &mut PairStats,
) -> Option<(Map, Plan)> {
    let r = template.robot_radius;
    let tol = template.goal_tolerance;
    let bounds = Rect::new(r, r, template.width - r, template.height - r);
    let grown: Vec<Rect> = template
        .obstacles
        .iter()
        .map(|o| Rect::new(o.min[0], o.min[1], o.max[0], o.max[1]).grown(r))
        .collect();
    let mut plans = 0;
    for k in 0..tries {
        let s = sample(rng, &bounds);
        if !free(&bounds, &grown, s) {
            stats.not_free += 1;
            continue;
        }
        let g = sample(rng, &bounds);
        if !free(&bounds, &grown, g) {
            stats.not_free += 1;
            continue;
        }
        let d = s.dist(g);
        if d < min_distance || d <= tol {
            stats.too_close += 1;
            continue;
        }
        if k < tries / 2 && !goal_region_free(&grown, g, tol) {
            stats.not_free += 1;
            continue;
        }
        let spec = MapSpec {
            start: s.to_array(),
            goal: g.to_array(),
            ..template.clone()
        };
        let Ok(map) = Map::new(spec) else {
            stats.not_free += 1;
            continue;
        };
        match exact_shortest_path(&map) {
            Ok(plan) => return Some((map, plan)),
            Err(_) => {
                stats.unreachable += 1;
                plans += 1;
                if plans >= max_plans {
                    return None;
                }
            }
        }
    }
    None
}

/// Draws another start and goal on `map`'s obstacles: free, at least `min_distance` apart
/// (and farther apart than the goal tolerance), reachable; returns them with the exact
/// shortest path's length. Each of the `tries` draws two uniform points in the world
/// shrunk by the clearance (rounded to 0.01); a draw that passes the cheap tests runs the
/// exact planner. In the first half of the tries the goal's tolerance circle must also be
/// clear of obstacles. The same `rng` state gives the same pair.
///
/// # Errors
/// [`WorldsError::Invalid`] for a negative or non-finite `min_distance`;
/// [`WorldsError::NoPair`] when no draw is accepted.
pub fn draw_pair<R: Rng + ?Sized>(
    map: &Map,
    min_distance: f64,
    rng: &mut R,
    tries: usize,
) -> Result<(Point, Point, f64), WorldsError> {
    if !(min_distance.is_finite() && min_distance >= 0.0) {
        return Err(WorldsError::invalid(FieldError::new(
            "min_distance",
            format!("must be a non-negative number, found {min_distance}"),
        )));
    }
    let mut stats = PairStats::default();
    find_pair(map.spec(), min_distance, rng, tries, usize::MAX, &mut stats)
        .map(|(m, plan)| (m.start(), m.goal(), plan.length))
        .ok_or_else(|| WorldsError::NoPair {
            map: map.name().to_string(),
            min_distance,
            tries,
            detail: stats.describe(),
        })
}

/// Draws a *local* pair on `map`: a free start, and a goal in its line of sight (the
/// straight move from one to the other is free) at a distance drawn uniformly in
/// `(tolerance, range]`, in a uniform direction; returns them with their distance, which
/// is then the exact shortest path's length. These are the goals a local controller gets
/// under a global plan (`--subgoals astar`: a carrot on the path, in sight, a few units
/// ahead). `None` when `tries` draws find none (or `range` does not exceed the goal
/// tolerance). Coordinates are rounded to 0.01.
pub fn draw_local_pair<R: Rng + ?Sized>(
    map: &Map,
    range: f64,
    rng: &mut R,
    tries: usize,
) -> Option<(Point, Point, f64)> {
    let spec = map.spec();
    let r = spec.robot_radius;
    let tol = spec.goal_tolerance;
    if !(range.is_finite() && range > tol) {
        return None;
    }
    let bounds = Rect::new(r, r, spec.width - r, spec.height - r);
    for _ in 0..tries {
        let s = sample(rng, &bounds);
        if !map.point_free(s) {
            continue;
        }
        let d = uniform(rng, tol, range);
        let a = uniform(rng, 0.0, std::f64::consts::TAU);
        let g = Point::new(q(s.x + d * a.cos()), q(s.y + d * a.sin()));
        let d = s.dist(g);
        if d > tol && map.point_free(g) && map.segment_free(s, g) {
            return Some((s, g, d));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rlpath_map::ObstacleSpec;

    fn walled(gap: bool) -> Map {
        // A wall across x in [4, 5]; with `gap`, open above y = 8.
        let top = if gap { 8.0 } else { 10.0 };
        Map::new(MapSpec {
            name: "walled".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.0, 1.0],
            goal: [2.0, 2.0],
            goal_tolerance: 0.5,
            obstacles: vec![ObstacleSpec {
                min: [4.0, 0.0],
                max: [5.0, top],
            }],
            movers: Vec::new(),
        })
        .unwrap()
    }

    #[test]
    fn pairs_are_free_far_enough_and_reachable_with_their_length() {
        let map = walled(true);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        for _ in 0..20 {
            let (s, g, len) = draw_pair(&map, 6.0, &mut rng, 1000).unwrap();
            assert!(map.point_free(s) && map.point_free(g));
            assert!(s.dist(g) >= 6.0);
            let again = Map::new(MapSpec {
                start: s.to_array(),
                goal: g.to_array(),
                ..map.spec().clone()
            })
            .unwrap();
            let plan = exact_shortest_path(&again).unwrap();
            assert_eq!(plan.length, len);
        }
        let mut a = ChaCha8Rng::seed_from_u64(9);
        let mut b = ChaCha8Rng::seed_from_u64(9);
        assert_eq!(
            draw_pair(&map, 6.0, &mut a, 100).unwrap(),
            draw_pair(&map, 6.0, &mut b, 100).unwrap()
        );
    }

    #[test]
    fn no_pair_across_a_closed_wall_or_beyond_the_world() {
        let map = walled(false);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        // The free halves are 3.5 x 9.5 and 4.5 x 9.5 (diagonals 10.12 and 10.51): pairs
        // 10.6 apart would have to cross the wall.
        let e = draw_pair(&map, 10.6, &mut rng, 300).unwrap_err();
        assert!(matches!(e, WorldsError::NoPair { .. }), "{e}");
        assert!(e.to_string().contains("min_distance"), "{e}");
        assert!(draw_pair(&map, 20.0, &mut rng, 50).is_err());
        assert!(draw_pair(&map, f64::NAN, &mut rng, 50).is_err());
    }
}
