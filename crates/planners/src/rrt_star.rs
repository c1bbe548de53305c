//! [`RrtStar`]: the asymptotically optimal rapidly-exploring random tree.
//!
//! S. Karaman and E. Frazzoli, "Sampling-based algorithms for optimal motion planning",
//! *The International Journal of Robotics Research* 30(7), 2011, pp. 846-894.
//!
//! Each iteration samples a point uniformly in the shrunk world ([`Map::bounds`]), or the
//! goal itself with probability [`RrtStar::goal_bias`], steers from the nearest tree node
//! towards it by at most [`RrtStar::step`], and keeps the new node only if that move is
//! [`Map::segment_free`]. The new node's parent is the neighbour within
//! [`RrtStar::radius`] that reaches it most cheaply over a free segment, and every
//! neighbour that becomes cheaper through the new node is rewired to it (the cost change
//! is propagated to its subtree). A fixed neighbourhood radius stands in for the paper's
//! shrinking `gamma (log n / n)^(1/d)` ball: on a bounded map with a few thousand nodes
//! the difference is small, and a fixed radius keeps the planner's cost predictable.
//!
//! Every new node that sees the goal over a free segment is a candidate goal connection;
//! after the last iteration the plan goes through the candidate with the lowest
//! cost-to-come plus straight distance to the goal, with the costs as rewired by then.
//! The path is reported raw (no shortcutting).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rlpath_map::{Map, Point};

use crate::check;
use crate::error::Error;
use crate::index::ObstacleIndex;
use crate::plan::{Plan, Planner};

/// RRT* (Karaman & Frazzoli 2011). See the [module docs](self).
///
/// Deterministic: the same configuration (including [`seed`](Self::seed)) on the same map
/// gives the same plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RrtStar {
    /// Seed of the ChaCha8 generator the samples are drawn from.
    pub seed: u64,
    /// Number of sampling iterations (at least 1). Default 5000.
    pub max_iterations: usize,
    /// Longest edge the tree grows by, in world units (finite, positive). Default 1.0.
    pub step: f64,
    /// Probability of sampling the goal instead of a uniform point (in `[0, 1]`).
    /// Default 0.05.
    pub goal_bias: f64,
    /// Radius of the neighbourhood searched for a parent and rewired, in world units
    /// (finite, positive). Default 2.0.
    pub radius: f64,
}

impl RrtStar {
    /// The planner's name.
    pub const NAME: &'static str = "rrt-star";

    /// RRT* with the default settings and this seed.
    pub fn with_seed(seed: u64) -> Self {
        Self {
            seed,
            ..Self::default()
        }
    }

    fn validate(&self) -> Result<(), Error> {
        check::nonzero("max_iterations", self.max_iterations)?;
        check::positive("step", self.step)?;
        check::probability("goal_bias", self.goal_bias)?;
        check::positive("radius", self.radius)
    }
}

impl Default for RrtStar {
    /// Seed 0, 5000 iterations, step 1.0, goal bias 0.05, radius 2.0.
    fn default() -> Self {
        Self {
            seed: 0,
            max_iterations: 5000,
            step: 1.0,
            goal_bias: 0.05,
            radius: 2.0,
        }
    }
}

/// The tree: node positions, parents (the root's is itself), costs-to-come and children.
struct Tree {
    points: Vec<Point>,
    parent: Vec<usize>,
    cost: Vec<f64>,
    children: Vec<Vec<usize>>,
}

impl Tree {
    fn new(root: Point) -> Self {
        Self {
            points: vec![root],
            parent: vec![0],
            cost: vec![0.0],
            children: vec![Vec::new()],
        }
    }

    fn nearest(&self, p: Point) -> usize {
        let mut best = (0, f64::INFINITY);
        for (i, q) in self.points.iter().enumerate() {
            let d = q.dist(p);
            if d < best.1 {
                best = (i, d);
            }
        }
        best.0
    }

    fn near(&self, p: Point, radius: f64) -> Vec<usize> {
        (0..self.points.len())
            .filter(|&i| self.points[i].dist(p) <= radius)
            .collect()
    }

    fn push(&mut self, p: Point, parent: usize, cost: f64) -> usize {
        let id = self.points.len();
        self.points.push(p);
        self.parent.push(parent);
        self.cost.push(cost);
        self.children.push(Vec::new());
        self.children[parent].push(id);
        id
    }

    /// Makes `new_parent` the parent of `node` at cost `cost`, updating its subtree.
    fn rewire(&mut self, node: usize, new_parent: usize, cost: f64) {
        let old = self.parent[node];
        self.children[old].retain(|&c| c != node);
        self.children[new_parent].push(node);
        self.parent[node] = new_parent;
        let delta = cost - self.cost[node];
        let mut stack = vec![node];
        while let Some(n) = stack.pop() {
            self.cost[n] += delta;
            stack.extend(self.children[n].iter().copied());
        }
    }

    /// Positions from the root to `node`.
    fn path_to(&self, mut node: usize) -> Vec<Point> {
        let mut path = vec![self.points[node]];
        while node != 0 {
            node = self.parent[node];
            path.push(self.points[node]);
        }
        path.reverse();
        path
    }
}

impl Planner for RrtStar {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    /// Grows the tree for [`max_iterations`](Self::max_iterations) iterations and returns
    /// the best goal connection found. [`Plan::expanded`] counts the tree's nodes.
    ///
    /// # Errors
    /// [`InvalidConfig`](crate::ErrorKind::InvalidConfig) naming the offending field;
    /// [`NoPath`](crate::ErrorKind::NoPath) when no tree node ever saw the goal (which
    /// does not prove it unreachable).
    fn plan(&self, map: &Map) -> Result<Plan, Error> {
        self.validate()?;
        let (start, goal, bounds) = (map.start(), map.goal(), map.bounds());
        // Exactly `Map::segment_free`, through buckets on maps with many obstacles.
        let index = ObstacleIndex::new(map);
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut tree = Tree::new(start);
        let mut goal_links: Vec<usize> = Vec::new();
        if index.segment_free(start, goal) {
            goal_links.push(0);
        }
        for _ in 0..self.max_iterations {
            let sample = if rng.random::<f64>() < self.goal_bias {
                goal
            } else {
                check::sample_in(&mut rng, &bounds)
            };
            let nearest = tree.nearest(sample);
            let from = tree.points[nearest];
            let d = from.dist(sample);
            if d == 0.0 {
                continue;
            }
            let new = if d <= self.step {
                sample
            } else {
                from + (sample - from) * (self.step / d)
            };
            if !index.segment_free(from, new) {
                continue;
            }
            // Choose the cheapest parent among the neighbours (the nearest is one of them
            // when it lies within the radius, and the fallback otherwise).
            let near = tree.near(new, self.radius);
            let mut parent = (nearest, tree.cost[nearest] + from.dist(new));
            for &n in &near {
                let c = tree.cost[n] + tree.points[n].dist(new);
                if c < parent.1 && index.segment_free(tree.points[n], new) {
                    parent = (n, c);
                }
            }
            let id = tree.push(new, parent.0, parent.1);
            // Rewire the neighbourhood through the new node.
            for &n in &near {
                if n == parent.0 {
                    continue;
                }
                let c = parent.1 + new.dist(tree.points[n]);
                if c < tree.cost[n] && index.segment_free(new, tree.points[n]) {
                    tree.rewire(n, id, c);
                }
            }
            if index.segment_free(new, goal) {
                goal_links.push(id);
            }
        }
        let best = goal_links
            .iter()
            .copied()
            .min_by(|&a, &b| {
                let ca = tree.cost[a] + tree.points[a].dist(goal);
                let cb = tree.cost[b] + tree.points[b].dist(goal);
                ca.total_cmp(&cb)
            })
            .ok_or_else(|| Error::no_path(Self::NAME))?;
        let mut waypoints = tree.path_to(best);
        if waypoints.last() != Some(&goal) {
            waypoints.push(goal);
        }
        Ok(Plan::new(Self::NAME, waypoints, tree.points.len()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{bundled, check_seeded_planner, map10, WALL};
    use crate::ErrorKind;

    #[test]
    fn bundled_plans_are_valid_near_optimal_and_seeded() {
        check_seeded_planner(RrtStar::with_seed, RrtStar::NAME, |m| {
            crate::exact::exact_shortest_path(m).unwrap().length
        });
    }

    #[test]
    fn more_iterations_never_lengthen_the_path() {
        // The same seed replays the same first iterations, and rewiring only lowers the
        // costs of the goal connections found in them.
        let map = bundled("map2");
        let short = RrtStar {
            max_iterations: 1500,
            ..RrtStar::default()
        };
        let plan = short.plan(&map).unwrap();
        assert!(plan.is_valid_on(&map));
        let long = RrtStar::default().plan(&map).unwrap();
        assert!(
            long.length <= plan.length + 1e-9,
            "{} vs {}",
            long.length,
            plan.length
        );
    }

    #[test]
    fn wall_across_the_world_gives_no_path() {
        let map = map10(&[WALL], [1.0, 1.0], [9.0, 9.0]);
        let planner = RrtStar {
            max_iterations: 1000,
            ..RrtStar::default()
        };
        let e = planner.plan(&map).unwrap_err();
        assert_eq!(
            *e.kind(),
            ErrorKind::NoPath {
                planner: "rrt-star"
            }
        );
    }

    #[test]
    fn free_straight_line_is_found_exactly() {
        let map = map10(&[], [1.0, 1.0], [3.0, 9.0]);
        let plan = RrtStar::default().plan(&map).unwrap();
        assert_eq!(plan.waypoints, vec![map.start(), map.goal()]);
    }

    #[test]
    fn invalid_fields_are_named() {
        let map = map10(&[], [1.0, 1.0], [3.0, 9.0]);
        let cases: [(RrtStar, &str); 5] = [
            (
                RrtStar {
                    max_iterations: 0,
                    ..RrtStar::default()
                },
                "max_iterations",
            ),
            (
                RrtStar {
                    step: 0.0,
                    ..RrtStar::default()
                },
                "step",
            ),
            (
                RrtStar {
                    step: f64::NAN,
                    ..RrtStar::default()
                },
                "step",
            ),
            (
                RrtStar {
                    goal_bias: 1.5,
                    ..RrtStar::default()
                },
                "goal_bias",
            ),
            (
                RrtStar {
                    radius: f64::INFINITY,
                    ..RrtStar::default()
                },
                "radius",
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
