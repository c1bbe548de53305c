//! [`GoalDistance`]: the exact geodesic distance from any point of a map to one goal.
//!
//! The exact planner's [`VisibilityGraph`] answers one start/goal query at a time. With the
//! goal fixed, one Dijkstra search from the goal over the graph's corners gives every
//! corner's exact distance to the goal, and then the distance from any free point `p` is
//! the smallest of `|p - goal|` (when the segment is free) and `|p - c| + D(c)` over the
//! corners `c` that `p` sees: a shortest path from `p` is straight to the goal, or straight
//! to the first corner it bends at and then shortest from there. That is the same length as
//! [`VisibilityGraph::shortest`]'s (a test holds it to 1e-9 on random maps and points), in
//! one pass over the corners per point instead of a search.
//!
//! Potential-based reward shaping (Ng, Harada and Russell 1999) uses it: the potential
//! `-distance(p)` leaves the optimal policy unchanged, and the map is known in this
//! global-planning task.

use std::collections::BinaryHeap;

use rlpath_map::{Map, Point};

use crate::cost::Open;
use crate::visibility::VisibilityGraph;

/// The exact shortest-path distance from any point of a map to one goal. See the
/// [module docs](self).
#[derive(Debug)]
pub struct GoalDistance<'m> {
    graph: VisibilityGraph<'m>,
    goal: Point,
    /// Per corner node: its exact distance to the goal (`INFINITY`: not connected; all of
    /// them when the goal is not free).
    to_goal: Vec<f64>,
    goal_free: bool,
    /// [`GoalDistance::bound`].
    bound: f64,
}

impl<'m> GoalDistance<'m> {
    /// The distance field of `map` towards `goal`. A goal that is not a free point of the
    /// map gives a field that is infinite everywhere.
    pub fn new(map: &'m Map, goal: Point) -> Self {
        let graph = VisibilityGraph::new(map);
        let n = graph.nodes.len();
        let mut to_goal = vec![f64::INFINITY; n];
        let goal_free = goal.is_finite() && graph.index.point_free(goal);
        if goal_free {
            let mut heap = BinaryHeap::new();
            for (j, &c) in graph.nodes.iter().enumerate() {
                if graph.tangents[j].allows(c - goal) && graph.index.segment_free(goal, c) {
                    to_goal[j] = goal.dist(c);
                    heap.push(Open {
                        f: to_goal[j],
                        g: to_goal[j],
                        node: j,
                    });
                }
            }
            let mut closed = vec![false; n];
            while let Some(Open { node: u, g, .. }) = heap.pop() {
                if closed[u] || g > to_goal[u] {
                    continue;
                }
                closed[u] = true;
                for &(j, w) in graph.corner_edges(u) {
                    let j = j as usize;
                    let cand = g + w;
                    if !closed[j] && cand < to_goal[j] {
                        to_goal[j] = cand;
                        heap.push(Open {
                            f: cand,
                            g: cand,
                            node: j,
                        });
                    }
                }
            }
        }
        let corners = to_goal
            .iter()
            .copied()
            .filter(|d| d.is_finite())
            .fold(0.0, f64::max);
        let bound = map.width().hypot(map.height()) + corners;
        Self {
            graph,
            goal,
            to_goal,
            goal_free,
            bound,
        }
    }

    /// A bound on every finite distance of the field: the map's diagonal plus the largest
    /// finite corner distance.
    pub fn bound(&self) -> f64 {
        self.bound
    }

    /// The shortest path from `p` to the goal (its first point `p`, its last the goal);
    /// `None` when there is none.
    pub fn path_from(&self, p: Point) -> Option<Vec<Point>> {
        self.graph
            .shortest(p, self.goal)
            .ok()
            .map(|plan| plan.waypoints)
    }

    /// The goal the distances are to.
    pub fn goal(&self) -> Point {
        self.goal
    }

    /// The length of the shortest collision-free path from `p` to the goal; `INFINITY`
    /// when there is none (or `p` is not a free point of the map).
    pub fn distance(&self, p: Point) -> f64 {
        if !(self.goal_free && p.is_finite() && self.graph.index.point_free(p)) {
            return f64::INFINITY;
        }
        if self.graph.index.segment_free(p, self.goal) {
            return p.dist(self.goal);
        }
        let mut best = f64::INFINITY;
        for (j, &c) in self.graph.nodes.iter().enumerate() {
            let via = self.to_goal[j];
            if !via.is_finite() {
                continue;
            }
            let d = p.dist(c) + via;
            if d < best
                && self.graph.tangents[j].allows(c - p)
                && self.graph.index.segment_free(p, c)
            {
                best = d;
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{bundled, map10, try_map10};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_free(map: &Map, rng: &mut ChaCha8Rng) -> Point {
        loop {
            let p = Point::new(
                rng.random_range(0.0..map.width()),
                rng.random_range(0.0..map.height()),
            );
            if map.point_free(p) {
                return p;
            }
        }
    }

    #[test]
    fn equals_the_exact_planners_length_from_any_point() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for map in [bundled("map1"), bundled("map2")] {
            let field = GoalDistance::new(&map, map.goal());
            let graph = VisibilityGraph::new(&map);
            for _ in 0..300 {
                let p = random_free(&map, &mut rng);
                let exact = graph.shortest(p, map.goal()).unwrap().length;
                let d = field.distance(p);
                assert!((d - exact).abs() < 1e-9, "{p:?}: {d} vs {exact}");
            }
            assert_eq!(field.distance(map.goal()), 0.0);
        }
    }

    #[test]
    fn random_maps_and_goals() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..30 {
            let obstacles: Vec<[f64; 4]> = (0..rng.random_range(1..7))
                .map(|_| {
                    let (x, y) = (rng.random_range(0.0..8.0), rng.random_range(0.0..8.0));
                    [
                        x,
                        y,
                        x + rng.random_range(0.3..4.0),
                        y + rng.random_range(0.3..4.0),
                    ]
                })
                .collect();
            let Ok(map) = try_map10(&obstacles, [0.3, 0.3], [9.7, 9.7]) else {
                continue;
            };
            let goal = random_free(&map, &mut rng);
            let field = GoalDistance::new(&map, goal);
            let graph = VisibilityGraph::new(&map);
            for _ in 0..40 {
                let p = random_free(&map, &mut rng);
                let d = field.distance(p);
                match graph.shortest(p, goal) {
                    Ok(plan) => assert!((d - plan.length).abs() < 1e-9, "{d} vs {}", plan.length),
                    Err(_) => assert_eq!(d, f64::INFINITY),
                }
            }
        }
    }

    #[test]
    fn blocked_points_and_walled_off_goals_are_infinitely_far() {
        // A wall across the whole map: the right half cannot reach the left.
        let map = map10(&[[4.0, 0.0, 5.0, 10.0]], [1.0, 1.0], [2.0, 8.0]);
        let field = GoalDistance::new(&map, Point::new(2.0, 8.0));
        assert_eq!(field.distance(Point::new(8.0, 5.0)), f64::INFINITY);
        assert_eq!(field.distance(Point::new(4.5, 5.0)), f64::INFINITY);
        assert_eq!(field.distance(Point::new(f64::NAN, 5.0)), f64::INFINITY);
        assert!((field.distance(Point::new(2.0, 5.0)) - 3.0).abs() < 1e-12);
        let nowhere = GoalDistance::new(&map, Point::new(4.5, 5.0));
        assert_eq!(nowhere.distance(Point::new(1.0, 1.0)), f64::INFINITY);
    }
}
