//! [`Prm`]: the probabilistic roadmap.
//!
//! L. E. Kavraki, P. Svestka, J.-C. Latombe and M. H. Overmars, "Probabilistic roadmaps
//! for path planning in high-dimensional configuration spaces", *IEEE Transactions on
//! Robotics and Automation* 12(4), 1996, pp. 566-580.
//!
//! The roadmap's nodes are the start, the goal and [`Prm::samples`] points drawn uniformly
//! from the shrunk world ([`Map::bounds`]) that pass [`Map::point_free`]; two nodes are
//! joined when they are at most [`Prm::radius`] apart and the segment between them is
//! [`Map::segment_free`] (the simplified "sPRM" of Karaman & Frazzoli 2011 with a fixed
//! radius). A* with the Euclidean heuristic then finds the shortest roadmap path from the
//! start to the goal, reported raw (no shortcutting).
//!
//! Building the roadmap tests every pair of nodes, so the cost is quadratic in the number
//! of samples (1000 samples: about half a million distance tests).

use pathfinding::prelude::astar;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_map::{Map, Point};

use crate::check;
use crate::cost::Cost;
use crate::error::Error;
use crate::index::ObstacleIndex;
use crate::plan::{Plan, Planner};

/// How many draws per requested sample [`Prm`] makes at most before giving up on finding
/// more free points (a map almost filled by obstacles must not make it loop forever).
pub const PRM_MAX_DRAWS_PER_SAMPLE: usize = 100;

/// The probabilistic roadmap (Kavraki et al. 1996). See the [module docs](self).
///
/// Deterministic: the same configuration (including [`seed`](Self::seed)) on the same map
/// gives the same plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prm {
    /// Seed of the ChaCha8 generator the samples are drawn from.
    pub seed: u64,
    /// Number of free samples in the roadmap besides the start and the goal (at least 1;
    /// fewer when [`PRM_MAX_DRAWS_PER_SAMPLE`] times as many draws do not find them).
    /// Default 1000.
    pub samples: usize,
    /// Longest roadmap edge, in world units (finite, positive). Default 2.5.
    pub radius: f64,
}

impl Prm {
    /// The planner's name.
    pub const NAME: &'static str = "prm";

    /// A PRM with the default settings and this seed.
    pub fn with_seed(seed: u64) -> Self {
        Self {
            seed,
            ..Self::default()
        }
    }

    fn validate(&self) -> Result<(), Error> {
        check::nonzero("samples", self.samples)?;
        check::positive("radius", self.radius)
    }

    /// Start, goal, then the free samples (tested through `index`, exactly
    /// `Map::point_free`).
    fn nodes(&self, map: &Map, index: &ObstacleIndex<'_>) -> Vec<Point> {
        let bounds = map.bounds();
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut nodes = Vec::with_capacity(self.samples + 2);
        nodes.extend([map.start(), map.goal()]);
        let draws = self.samples.saturating_mul(PRM_MAX_DRAWS_PER_SAMPLE);
        for _ in 0..draws {
            if nodes.len() == self.samples + 2 {
                break;
            }
            let p = check::sample_in(&mut rng, &bounds);
            if index.point_free(p) {
                nodes.push(p);
            }
        }
        nodes
    }
}

impl Default for Prm {
    /// Seed 0, 1000 samples, radius 2.5.
    fn default() -> Self {
        Self {
            seed: 0,
            samples: 1000,
            radius: 2.5,
        }
    }
}

/// Index of the start among [`Prm::nodes`].
const START: usize = 0;
/// Index of the goal among [`Prm::nodes`].
const GOAL: usize = 1;

impl Planner for Prm {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    /// Builds the roadmap and searches it. [`Plan::expanded`] counts the roadmap nodes A*
    /// expanded.
    ///
    /// # Errors
    /// [`InvalidConfig`](crate::ErrorKind::InvalidConfig) naming the offending field;
    /// [`NoPath`](crate::ErrorKind::NoPath) when the roadmap does not join the start to
    /// the goal (which does not prove the goal unreachable).
    fn plan(&self, map: &Map) -> Result<Plan, Error> {
        self.validate()?;
        // Exactly `Map::segment_free` and `point_free`, through buckets on maps with many
        // obstacles.
        let index = ObstacleIndex::new(map);
        let nodes = self.nodes(map, &index);
        let mut edges: Vec<Vec<(usize, Cost)>> = vec![Vec::new(); nodes.len()];
        for i in 0..nodes.len() {
            for j in i + 1..nodes.len() {
                let d = nodes[i].dist(nodes[j]);
                if d <= self.radius && index.segment_free(nodes[i], nodes[j]) {
                    edges[i].push((j, Cost(d)));
                    edges[j].push((i, Cost(d)));
                }
            }
        }
        let goal = map.goal();
        let mut expanded = 0usize;
        let found = astar(
            &START,
            |&i: &usize| {
                expanded += 1;
                edges[i].iter().copied()
            },
            |&i: &usize| Cost(nodes[i].dist(goal)),
            |&i: &usize| i == GOAL,
        );
        let (path, _) = found.ok_or_else(|| Error::no_path(Self::NAME))?;
        let waypoints = path.into_iter().map(|i| nodes[i]).collect();
        Ok(Plan::new(Self::NAME, waypoints, expanded))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{bundled, check_seeded_planner, map10, WALL};
    use crate::ErrorKind;

    #[test]
    fn bundled_plans_are_valid_near_optimal_and_seeded() {
        check_seeded_planner(Prm::with_seed, Prm::NAME, |m| {
            crate::exact::exact_shortest_path(m).unwrap().length
        });
    }

    #[test]
    fn samples_are_free_and_counted() {
        let map = bundled("map1");
        let prm = Prm {
            samples: 200,
            ..Prm::default()
        };
        let nodes = prm.nodes(&map, &ObstacleIndex::new(&map));
        assert_eq!(nodes.len(), 202);
        assert!(nodes.iter().all(|&p| map.point_free(p)));
    }

    #[test]
    fn wall_across_the_world_gives_no_path() {
        let map = map10(&[WALL], [1.0, 1.0], [9.0, 9.0]);
        let e = Prm::default().plan(&map).unwrap_err();
        assert_eq!(*e.kind(), ErrorKind::NoPath { planner: "prm" });
    }

    #[test]
    fn a_world_filled_by_one_obstacle_still_terminates() {
        // Only a thin strip along the left border is free, so most draws fail: sampling
        // stays within its draw budget and the straight strip is still planned.
        let map = map10(&[[1.0, 0.0, 10.0, 10.0]], [0.5, 1.0], [0.5, 9.0]);
        let prm = Prm {
            samples: 50,
            radius: 9.0,
            ..Prm::default()
        };
        let plan = prm.plan(&map).unwrap();
        assert!(plan.is_valid_on(&map));
    }

    #[test]
    fn invalid_fields_are_named() {
        let map = map10(&[], [1.0, 1.0], [3.0, 9.0]);
        let cases: [(Prm, &str); 3] = [
            (
                Prm {
                    samples: 0,
                    ..Prm::default()
                },
                "samples",
            ),
            (
                Prm {
                    radius: -1.0,
                    ..Prm::default()
                },
                "radius",
            ),
            (
                Prm {
                    radius: f64::NAN,
                    ..Prm::default()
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
