//! Baselines among moving obstacles: controllers that choose each step's move from what
//! the map and its movers look like *now*, the way a robot with a perfect tracker would.
//! The benchmark steps them in the same environment as the learned policy (the same
//! exact collision test in time, the same step limit and rewards).
//!
//! - [`ReactiveKind::ApfLive`]: Khatib's potential field ([`Apf`]) with every mover's
//!   rectangle where it is now (grown by the robot's radius) repelling as the obstacles
//!   do; each step integrates the field in ten sub-steps.
//! - [`ReactiveKind::AstarReplan`]: A* over the visibility graph of the current snapshot
//!   (the exact planner, [`exact_shortest_path`]), replanned every step: the static
//!   obstacles and, for every mover, the box its rectangle sweeps over this step; the
//!   robot moves up to one step along the new path. When that move is not safe over the
//!   step (the robot knows where each mover will be during it, as the swept boxes do),
//!   or no path exists, it takes the safe move (16 directions, two lengths, or waiting)
//!   that ends nearest the next corner.
//! - [`ReactiveKind::Orca`]: optimal reciprocal collision avoidance (van den Berg et al.
//!   2011, the `dodgy_2d` implementation of RVO2) steering towards the next corner of the
//!   static exact shortest path: the movers are agents of known velocity that do not give
//!   way (the robot takes the whole avoidance), each a disc round its rectangle; the static
//!   obstacles are ORCA's polygons.
//! - [`ReactiveKind::FollowExact`]: the static exact shortest path followed at full speed,
//!   blind to the movers (what a planner that ignores them would do; the reference the
//!   others improve on).

mod orca;

use rlpath_map::{Map, MapSpec, ObstacleSpec, Point, Rect};

use crate::apf::Apf;
use crate::error::Error;
use crate::exact::exact_shortest_path;

pub use orca::OrcaSettings;

/// Which baseline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ReactiveKind {
    ApfLive,
    AstarReplan,
    Orca,
    FollowExact,
}

impl ReactiveKind {
    pub const ALL: [ReactiveKind; 4] = [
        ReactiveKind::ApfLive,
        ReactiveKind::AstarReplan,
        ReactiveKind::Orca,
        ReactiveKind::FollowExact,
    ];

    /// The name in tables and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ReactiveKind::ApfLive => "apf-live",
            ReactiveKind::AstarReplan => "astar-replan",
            ReactiveKind::Orca => "orca",
            ReactiveKind::FollowExact => "exact-follow",
        }
    }

    /// One line for `--help`.
    pub fn description(self) -> &'static str {
        match self {
            ReactiveKind::ApfLive => "potential field with the movers repelling where they are now",
            ReactiveKind::AstarReplan => {
                "A* on the current snapshot (movers as obstacles), replanned every step"
            }
            ReactiveKind::Orca => {
                "ORCA velocity obstacles (dodgy_2d) steering along the exact shortest path"
            }
            ReactiveKind::FollowExact => {
                "the static exact shortest path at full speed, blind to the movers"
            }
        }
    }
}

impl std::str::FromStr for ReactiveKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        ReactiveKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown baseline {s:?}; expected one of {}",
                    ReactiveKind::ALL.map(|k| k.name()).join(", ")
                )
            })
    }
}

/// Directions [`ReactiveKind::AstarReplan`] tries when its planned move is not safe.
const ESCAPE_DIRECTIONS: usize = 16;
/// How much nearer a move must bring the robot to be preferred to waiting.
const WAIT_PENALTY: f64 = 0.05;

/// Sub-steps of [`ReactiveKind::ApfLive`] per environment step.
const APF_SUBSTEPS: usize = 10;

/// A baseline controller for one episode: [`Reactive::decide`] gives each step's move.
#[derive(Clone, Debug)]
pub struct Reactive {
    kind: ReactiveKind,
    goal: Point,
    max_step: f64,
    /// The static exact shortest path (`FollowExact`, `Orca`), and the index of the next
    /// corner to head for.
    path: Vec<Point>,
    next: usize,
    apf: Apf,
    orca: OrcaSettings,
    /// The last move (ORCA's current velocity).
    velocity: Point,
}

impl Reactive {
    /// A controller on `map` from `start` to `goal`, moving at most `max_step` a step
    /// (each component; the environment clips the same way).
    ///
    /// # Errors
    /// No static path from `start` to `goal` (for the baselines that follow one).
    pub fn new(
        kind: ReactiveKind,
        map: &Map,
        start: Point,
        goal: Point,
        max_step: f64,
    ) -> Result<Self, Error> {
        let path = match kind {
            ReactiveKind::FollowExact | ReactiveKind::Orca => {
                let m = map
                    .with_start_goal(start, goal)
                    .map_err(|_| Error::no_path(kind.name()))?;
                exact_shortest_path(&m)?.waypoints
            }
            _ => Vec::new(),
        };
        Ok(Self {
            kind,
            goal,
            max_step,
            path,
            next: 1,
            apf: Apf::default(),
            orca: OrcaSettings::default(),
            velocity: Point::new(0.0, 0.0),
        })
    }

    pub fn kind(&self) -> ReactiveKind {
        self.kind
    }

    /// The move for the step from `p` at time `t` (steps since the episode began).
    pub fn decide(&mut self, map: &Map, p: Point, t: f64) -> Point {
        let a = match self.kind {
            ReactiveKind::ApfLive => self.apf_move(map, p, t),
            ReactiveKind::AstarReplan => self.replan_move(map, p, t),
            ReactiveKind::FollowExact => {
                let target = self.carrot(map, p);
                toward(p, target, self.max_step)
            }
            ReactiveKind::Orca => {
                let target = self.carrot(map, p);
                let preferred = toward(p, target, self.max_step);
                orca::avoid(
                    &self.orca,
                    map,
                    p,
                    self.velocity,
                    preferred,
                    t,
                    self.max_step,
                )
            }
        };
        self.velocity = a;
        a
    }

    /// The corner of the static path to head for: the farthest one in sight (from the
    /// next one on), so that the robot cuts no corner it cannot see round.
    fn carrot(&mut self, map: &Map, p: Point) -> Point {
        while self.next + 1 < self.path.len() && map.segment_free(p, self.path[self.next + 1]) {
            self.next += 1;
        }
        if self.next < self.path.len() && p.dist(self.path[self.next]) < 1e-9 {
            self.next = (self.next + 1).min(self.path.len() - 1);
        }
        self.path.get(self.next).copied().unwrap_or(self.goal)
    }

    fn apf_move(&self, map: &Map, p: Point, t: f64) -> Point {
        let r = map.robot_radius();
        let movers: Vec<Rect> = map.movers().iter().map(|m| m.rect_at(t, r)).collect();
        let h = self.max_step / APF_SUBSTEPS as f64;
        let mut q = p;
        for _ in 0..APF_SUBSTEPS {
            if q.dist(self.goal) <= h {
                q = self.goal;
                break;
            }
            let f = self.apf.force_with(map, q, self.goal, &movers);
            let n = f.norm();
            if !(n.is_finite() && n > 1e-12) {
                break;
            }
            q = q + f * (h / n);
        }
        q - p
    }

    fn replan_move(&self, map: &Map, p: Point, t: f64) -> Point {
        let target = snapshot_path(map, p, self.goal, t).and_then(|w| w.get(1).copied());
        // Boxed in for now (or a mover on the robot or the goal, left out of the
        // snapshot): the safest move nearest the goal.
        let wanted = target.map_or(Point::new(0.0, 0.0), |q| toward(p, q, self.max_step));
        let ok = |a: Point| map.segment_free(p, p + a) && !map.struck_by_mover(p, p + a, t);
        if target.is_some() && ok(wanted) {
            return wanted;
        }
        let aim = target.unwrap_or(self.goal);
        let mut best: Option<(f64, Point)> =
            ok(Point::new(0.0, 0.0)).then(|| (p.dist(aim) + WAIT_PENALTY, Point::new(0.0, 0.0)));
        for k in 0..ESCAPE_DIRECTIONS {
            let angle = std::f64::consts::TAU * k as f64 / ESCAPE_DIRECTIONS as f64;
            for length in [self.max_step, 0.5 * self.max_step] {
                let a = Point::new(angle.cos(), angle.sin()) * length;
                if ok(a) && best.is_none_or(|(d, _)| (p + a).dist(aim) < d) {
                    best = Some(((p + a).dist(aim), a));
                }
            }
        }
        best.map_or(wanted, |(_, a)| a)
    }
}

/// At most `max_step` from `p` towards `target` (the whole way when nearer).
fn toward(p: Point, target: Point, max_step: f64) -> Point {
    let d = target - p;
    let n = d.norm();
    if n <= max_step {
        d
    } else {
        d * (max_step / n)
    }
}

/// The exact shortest path from `p` to `goal` on the snapshot of the movers at time `t`
/// (see [`snapshot`]), or `None` when there is none for now.
pub fn snapshot_path(map: &Map, p: Point, goal: Point, t: f64) -> Option<Vec<Point>> {
    let s = snapshot(map, p, goal, t)?;
    exact_shortest_path(&s).ok().map(|plan| plan.waypoints)
}

/// The map with every mover's box over `[t, t + 1]` as a static obstacle, from `p` to
/// `goal`; a mover whose box holds `p` or the goal is left out (it cannot be planned
/// round). `None` if even that map is invalid.
pub fn snapshot(map: &Map, p: Point, goal: Point, t: f64) -> Option<Map> {
    let r = map.robot_radius();
    let mut spec: MapSpec = map.spec().clone();
    spec.movers.clear();
    spec.start = [p.x, p.y];
    spec.goal = [goal.x, goal.y];
    for m in map.movers() {
        let (a, b) = (m.rect_at(t, 0.0), m.rect_at(t + 1.0, 0.0));
        let swept = Rect::new(
            a.min.x.min(b.min.x),
            a.min.y.min(b.min.y),
            a.max.x.max(b.max.x),
            a.max.y.max(b.max.y),
        );
        let grown = Rect::new(
            swept.min.x - r,
            swept.min.y - r,
            swept.max.x + r,
            swept.max.y + r,
        );
        // Inside (not on the edge, where the last plan's corners put the robot).
        let inside = |q: Point| {
            q.x > grown.min.x && q.x < grown.max.x && q.y > grown.min.y && q.y < grown.max.y
        };
        if inside(p) || inside(goal) {
            continue;
        }
        // Clipped to the world: a mover may pass beyond the border.
        let (w, h) = (map.width(), map.height());
        let (x0, y0) = (swept.min.x.max(0.0), swept.min.y.max(0.0));
        let (x1, y1) = (swept.max.x.min(w), swept.max.y.min(h));
        if x1 > x0 && y1 > y0 {
            spec.obstacles.push(ObstacleSpec {
                min: [x0, y0],
                max: [x1, y1],
            });
        }
    }
    Map::new(spec).ok()
}

#[cfg(test)]
mod tests;
