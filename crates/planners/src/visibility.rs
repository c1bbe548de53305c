//! [`VisibilityGraph`]: the exact planner's graph built once per map, for many
//! start/goal queries.
//!
//! The nodes are the free corners of the grown obstacles (as in [`crate::exact`]). Two
//! prunings keep maps with hundreds of rectangles (the MovingAI grids) fast, neither of
//! which changes a shortest path's length:
//!
//! - **Bending corners only.** A shortest path bends at a corner only round a rectangle
//!   it is a corner of, with free directions on both sides of that rectangle's quadrant
//!   (a wedge of less than 180 degrees round it). A corner lying on another rectangle's
//!   edge, or where the union of the rectangles is concave or straight, has none and is
//!   no node; the test is exact (sign comparisons on the 8 direction classes round the
//!   corner). On the MovingAI maps at radius 0, whose rectangles overlap, this halves the
//!   nodes.
//! - **Tangent edges only.** A shortest path bends at a corner only to wrap around the
//!   rectangle it is a corner of, so both path edges at the corner leave that rectangle's
//!   quadrant on one side of their line. For a lower-left or upper-right corner that
//!   holds iff the edge's `dx * dy <= 0`, for a lower-right or upper-left corner iff
//!   `dx * dy >= 0`; an edge failing it at either end corner is never part of a shortest
//!   path and is left out.
//! - **Lazy, cached edges.** A corner's edges to the other corners are found the first
//!   time a query expands it and kept for later queries; the start's and the goal's are
//!   found per query.
//!
//! Its moves are tested through [`ObstacleIndex`] (exactly [`Map::segment_free`]), and
//! only to the corners a point may see (a bound per direction from the obstacles round
//! it, in the private module `sight`: the same plans, faster).

use rlpath_map::{Map, Point};
use std::cell::{OnceCell, RefCell};
use std::collections::{BinaryHeap, HashMap};

use crate::cost::Open;
use crate::error::Error;
use crate::index::ObstacleIndex;
use crate::plan::Plan;
use crate::sight::Sight;

/// The planner name of plans found on the visibility graph.
pub(crate) const PLANNER_NAME: &str = "exact";

/// Which tangent directions a corner node allows (see the [module docs](self)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Tangents {
    /// A lower-left or upper-right corner: edges with `dx * dy <= 0`.
    falling: bool,
    /// A lower-right or upper-left corner: edges with `dx * dy >= 0`.
    rising: bool,
}

impl Tangents {
    pub(crate) fn allows(self, d: Point) -> bool {
        let (sx, sy) = (d.x > 0.0, d.y > 0.0);
        if d.x == 0.0 || d.y == 0.0 {
            true
        } else if sx == sy {
            self.rising
        } else {
            self.falling
        }
    }
}

/// The exact planner's visibility graph of one map, for many queries. See the
/// [module docs](self).
#[derive(Debug)]
pub struct VisibilityGraph<'m> {
    map: &'m Map,
    pub(crate) index: ObstacleIndex<'m>,
    pub(crate) nodes: Vec<Point>,
    pub(crate) tangents: Vec<Tangents>,
    /// Per corner, once computed: the corners it sees along tangent edges, with lengths.
    edges: Vec<OnceCell<Vec<(u32, f64)>>>,
    /// Which corners a point may see (all those it does see, in node order).
    sight: RefCell<Sight>,
}

fn key(p: Point) -> (u64, u64) {
    // +0.0 turns -0.0 into 0.0, so the two zeros are one key.
    ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits())
}

impl<'m> VisibilityGraph<'m> {
    /// The graph of `map`: its free grown corners where a shortest path may bend round
    /// the rectangle they are a corner of, in the order of [`Map::grown_obstacles`] and
    /// their [`Rect::corners`](rlpath_map::Rect::corners), each once.
    pub fn new(map: &'m Map) -> Self {
        let index = ObstacleIndex::new(map);
        let mut nodes = Vec::new();
        let mut tangents: Vec<Tangents> = Vec::new();
        let mut seen: HashMap<(u64, u64), usize> = HashMap::new();
        // corners(): lower-left, lower-right, upper-right, upper-left; the rectangle lies
        // in the quadrant of these signs from each.
        const INWARD: [(i8, i8); 4] = [(1, 1), (-1, 1), (-1, -1), (1, -1)];
        for g in map.grown_obstacles() {
            for (k, corner) in g.corners().into_iter().enumerate() {
                if !index.point_free(corner) {
                    continue;
                }
                let blocked = index.blocked_directions(corner);
                if !ObstacleIndex::may_bend(&blocked, INWARD[k]) {
                    continue;
                }
                let i = *seen.entry(key(corner)).or_insert_with(|| {
                    nodes.push(corner);
                    tangents.push(Tangents::default());
                    nodes.len() - 1
                });
                if k % 2 == 0 {
                    tangents[i].falling = true;
                } else {
                    tangents[i].rising = true;
                }
            }
        }
        let edges = nodes.iter().map(|_| OnceCell::new()).collect();
        let sight = RefCell::new(Sight::new(&index, &nodes));
        Self {
            map,
            index,
            nodes,
            tangents,
            edges,
            sight,
        }
    }

    /// How many corner nodes the graph has.
    pub fn corner_count(&self) -> usize {
        self.nodes.len()
    }

    /// The map the graph is of.
    pub fn map(&self) -> &'m Map {
        self.map
    }

    /// The nodes `p` may see, ascending ([`Sight::candidates`]).
    fn near(&self, p: Point) -> Vec<usize> {
        let mut out = Vec::new();
        self.sight
            .borrow_mut()
            .candidates(&self.index, &self.nodes, p, &mut out);
        out
    }

    /// The corners node `i` sees along tangent edges (computed once).
    pub(crate) fn corner_edges(&self, i: usize) -> &[(u32, f64)] {
        self.edges[i].get_or_init(|| {
            let p = self.nodes[i];
            let t = self.tangents[i];
            self.near(p)
                .into_iter()
                .filter(|&j| j != i)
                .filter_map(|j| {
                    let q = self.nodes[j];
                    let d = q - p;
                    let ok =
                        t.allows(d) && self.tangents[j].allows(d) && self.index.segment_free(p, q);
                    ok.then(|| (j as u32, p.dist(q)))
                })
                .collect()
        })
    }

    /// The shortest collision-free path from `start` to `goal` (any free points of the
    /// map), its length the same as [`crate::exact_shortest_path`]'s for a map with that
    /// start and goal. [`Plan::expanded`] counts the nodes A* expanded.
    ///
    /// # Errors
    /// [`ErrorKind::NoPath`](crate::ErrorKind::NoPath) when no collision-free path joins
    /// them, or either is not a free point of the map.
    pub fn shortest(&self, start: Point, goal: Point) -> Result<Plan, Error> {
        let none = || Error::no_path(PLANNER_NAME);
        if !(self.map.point_free(start) && self.map.point_free(goal)) {
            return Err(none());
        }
        let n = self.nodes.len();
        let (s, t) = (n, n + 1);
        let point = |i: usize| match i {
            i if i == s => start,
            i if i == t => goal,
            i => self.nodes[i],
        };
        let mut g = vec![f64::INFINITY; n + 2];
        let mut parent = vec![usize::MAX; n + 2];
        let mut closed = vec![false; n + 2];
        let mut heap = BinaryHeap::new();
        g[s] = 0.0;
        heap.push(Open {
            f: start.dist(goal),
            g: 0.0,
            node: s,
        });
        let mut expanded = 0;
        let mut relax = |heap: &mut BinaryHeap<Open>, g: &mut [f64], from: usize, to: usize, w| {
            let cand = g[from] + w;
            if cand < g[to] {
                g[to] = cand;
                parent[to] = from;
                heap.push(Open {
                    f: cand + point(to).dist(goal),
                    g: cand,
                    node: to,
                });
            }
        };
        while let Some(Open { node: u, g: gu, .. }) = heap.pop() {
            if closed[u] || gu > g[u] {
                continue;
            }
            closed[u] = true;
            expanded += 1;
            if u == t {
                break;
            }
            let p = point(u);
            if self.index.segment_free(p, goal) && (u == s || self.tangents[u].allows(goal - p)) {
                relax(&mut heap, &mut g, u, t, p.dist(goal));
            }
            if u == s {
                // The first expansion: nothing else is closed yet.
                for j in self.near(p) {
                    let q = self.nodes[j];
                    if self.tangents[j].allows(q - p) && self.index.segment_free(p, q) {
                        relax(&mut heap, &mut g, u, j, p.dist(q));
                    }
                }
            } else {
                for &(j, w) in self.corner_edges(u) {
                    if !closed[j as usize] {
                        relax(&mut heap, &mut g, u, j as usize, w);
                    }
                }
            }
        }
        if !closed[t] {
            return Err(none());
        }
        let mut path = vec![goal];
        let mut i = t;
        while i != s {
            i = parent[i];
            path.push(point(i));
        }
        path.reverse();
        Ok(Plan::new(PLANNER_NAME, path, expanded))
    }
}
