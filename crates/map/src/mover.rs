//! Moving obstacles: rectangles whose centres follow a fixed course, and the exact test of
//! a robot's step against them in continuous time.
//!
//! A mover (`[[movers]]` in a map file, [`MoverSpec`]) is a `size[0]` x `size[1]`
//! rectangle whose centre runs along the polyline `path` at `speed` units per step, back
//! and forth (`bounce`) or round the closed polyline (`loop`, from the last waypoint back
//! to the first), starting `phase` units along it at time 0. Step `k` of an episode runs
//! from time `k` to `k + 1`. A mover keeps its course whatever the robot does and may pass
//! over static obstacles; the robot keeps its clearance from it as from them (the
//! rectangle grown by the robot's radius, touching allowed).
//!
//! **Exact collision in time** ([`Mover::hits`]): during a step the robot moves along
//! its segment at constant speed while the mover's centre moves along its path, which is
//! linear between the instants it passes a waypoint (or turns back). On each such piece of
//! the step, the robot's motion in the mover's frame is one straight segment against a
//! fixed rectangle, so the swept test of static obstacles stays exact: no tunnelling at
//! any speed.

use serde::{Deserialize, Serialize};

use crate::error::ErrorKind;
use crate::math::Point;
use crate::rect::Rect;
use crate::segment_rect::segment_hits_open_rect;

/// How a mover runs its path.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MoverMode {
    /// Back and forth along the open polyline.
    #[default]
    Bounce,
    /// Round the closed polyline (the last waypoint joined to the first).
    Loop,
}

/// A field of a `[[movers]]` table, for errors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MoverField {
    Size,
    Path,
    /// One waypoint of the path.
    Waypoint(usize),
    Speed,
    Mode,
    Phase,
    /// The table as a whole (it covers the start, say).
    Whole,
}

impl MoverField {
    /// What follows `movers[i]` in the field's path.
    pub fn suffix(self) -> String {
        match self {
            MoverField::Size => ".size".into(),
            MoverField::Path => ".path".into(),
            MoverField::Waypoint(j) => format!(".path[{j}]"),
            MoverField::Speed => ".speed".into(),
            MoverField::Mode => ".mode".into(),
            MoverField::Phase => ".phase".into(),
            MoverField::Whole => String::new(),
        }
    }
}

/// One moving obstacle as written in a map file (see the [module docs](self)).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MoverSpec {
    /// Width and height of the rectangle.
    pub size: [f64; 2],
    /// Waypoints of its centre, at least two.
    pub path: Vec<[f64; 2]>,
    /// Units per step along the path (0: it stands at `phase`).
    pub speed: f64,
    pub mode: MoverMode,
    /// Distance along the path at time 0.
    pub phase: f64,
}

/// More turns of its path than this in one step is refused (the swept test splits a step
/// at every waypoint it passes).
pub const MAX_TURNS_PER_STEP: f64 = 1000.0;

impl MoverSpec {
    /// Checks the mover of a map whose robot has clearance `radius` and starts at `start`
    /// with its goal at `goal`; an error names the field of the mover's table.
    pub fn check(
        &self,
        radius: f64,
        start: Point,
        goal: Point,
    ) -> Result<(), (MoverField, ErrorKind)> {
        for v in self.size {
            if !v.is_finite() {
                return Err((MoverField::Size, ErrorKind::NonFinite { value: v }));
            }
            if v <= 0.0 {
                return Err((
                    MoverField::Size,
                    ErrorKind::OutOfRange {
                        value: v,
                        expected: "a positive width and height",
                    },
                ));
            }
        }
        if self.path.len() < 2 {
            return Err((
                MoverField::Path,
                ErrorKind::MoverWaypoints {
                    found: self.path.len(),
                },
            ));
        }
        for (j, w) in self.path.iter().enumerate() {
            if let Some(&v) = w.iter().find(|v| !v.is_finite()) {
                return Err((MoverField::Waypoint(j), ErrorKind::NonFinite { value: v }));
            }
        }
        for (field, v, expected) in [
            (MoverField::Speed, self.speed, "a speed of 0 or more"),
            (MoverField::Phase, self.phase, "a distance of 0 or more"),
        ] {
            if !v.is_finite() {
                return Err((field, ErrorKind::NonFinite { value: v }));
            }
            if v < 0.0 {
                return Err((field, ErrorKind::OutOfRange { value: v, expected }));
            }
        }
        let m = Mover::new(self);
        if m.period > 0.0 && self.speed > MAX_TURNS_PER_STEP * m.period {
            return Err((
                MoverField::Speed,
                ErrorKind::MoverTooFast {
                    speed: self.speed,
                    period: m.period,
                },
            ));
        }
        if m.rect_at(0.0, radius).contains_open(start) {
            return Err((MoverField::Whole, ErrorKind::MoverCoversStart));
        }
        if m.always_covers(goal, radius) {
            return Err((MoverField::Whole, ErrorKind::MoverCoversGoal));
        }
        Ok(())
    }
}

/// A validated mover: its course with the arc lengths precomputed. See the
/// [module docs](self).
#[derive(Clone, Debug, PartialEq)]
pub struct Mover {
    half: Point,
    /// The waypoints (for `loop`, the first repeated at the end).
    points: Vec<Point>,
    /// Arc length from the first waypoint to each of `points`.
    arc: Vec<f64>,
    speed: f64,
    mode: MoverMode,
    phase: f64,
    /// Arc length of one period: twice the path for `bounce`, the closed path for `loop`.
    period: f64,
}

impl Mover {
    /// The mover of `spec` (which [`MoverSpec::check`] has accepted).
    pub fn new(spec: &MoverSpec) -> Self {
        let mut points: Vec<Point> = spec.path.iter().map(|&w| w.into()).collect();
        if spec.mode == MoverMode::Loop {
            if let Some(&first) = points.first() {
                points.push(first);
            }
        }
        let mut arc = Vec::with_capacity(points.len());
        let mut s = 0.0;
        for (k, p) in points.iter().enumerate() {
            if k > 0 {
                s += p.dist(points[k - 1]);
            }
            arc.push(s);
        }
        let length = s;
        Self {
            half: Point::new(0.5 * spec.size[0], 0.5 * spec.size[1]),
            points,
            arc,
            speed: spec.speed,
            mode: spec.mode,
            phase: spec.phase,
            period: match spec.mode {
                MoverMode::Bounce => 2.0 * length,
                MoverMode::Loop => length,
            },
        }
    }

    /// Units it moves along its course per step.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Half its width and height.
    pub fn half_size(&self) -> Point {
        self.half
    }

    /// The course of its centre: the waypoints, for `loop` with the first again at the end.
    pub fn course(&self) -> &[Point] {
        &self.points
    }

    /// Where its centre is at arc length `d` from the first waypoint, going on round its
    /// course.
    fn centre_at_arc(&self, d: f64) -> Point {
        let length = *self.arc.last().unwrap_or(&0.0);
        if length <= 0.0 {
            return self.points.first().copied().unwrap_or(Point::new(0.0, 0.0));
        }
        let mut u = d.rem_euclid(self.period);
        if self.mode == MoverMode::Bounce && u > length {
            u = self.period - u;
        }
        // The segment holding `u`: the last waypoint at or before it.
        let k = self
            .arc
            .partition_point(|&a| a <= u)
            .clamp(1, self.arc.len() - 1);
        let (a0, a1) = (self.arc[k - 1], self.arc[k]);
        let (p0, p1) = (self.points[k - 1], self.points[k]);
        if a1 <= a0 {
            return p1;
        }
        p0 + (p1 - p0) * ((u - a0) / (a1 - a0))
    }

    /// Its centre at time `t` (steps since the episode began).
    pub fn centre(&self, t: f64) -> Point {
        self.centre_at_arc(self.phase + self.speed * t)
    }

    /// Its rectangle at time `t`, grown by `radius`.
    pub fn rect_at(&self, t: f64, radius: f64) -> Rect {
        let c = self.centre(t);
        Rect::new(
            c.x - self.half.x - radius,
            c.y - self.half.y - radius,
            c.x + self.half.x + radius,
            c.y + self.half.y + radius,
        )
    }

    /// `p` lies inside its rectangle grown by `radius` at every instant.
    fn always_covers(&self, p: Point, radius: f64) -> bool {
        let inside = |c: Point| {
            (p.x - c.x).abs() < self.half.x + radius && (p.y - c.y).abs() < self.half.y + radius
        };
        if self.speed == 0.0 || self.period <= 0.0 {
            return inside(self.centre(0.0));
        }
        // It visits its whole path; the open box round `p` is convex, so the path lies in
        // it when its waypoints do.
        self.points.iter().all(|&c| inside(c))
    }

    /// Calls `visit` with the instants of the step from time `t0` to `t0 + 1`, as
    /// fractions in `(0, 1)` in increasing order and each once, at which the centre passes
    /// a waypoint or turns back: between them it moves in a straight line at constant
    /// speed. Stops early when `visit` returns `false`; returns whether it went through.
    fn each_break(&self, t0: f64, mut visit: impl FnMut(f64) -> bool) -> bool {
        if self.speed <= 0.0 || self.period <= 0.0 {
            return true;
        }
        let d0 = self.phase + self.speed * t0;
        let d1 = d0 + self.speed;
        let length = *self.arc.last().unwrap_or(&0.0);
        let bounce = self.mode == MoverMode::Bounce;
        let mut last = f64::NEG_INFINITY;
        let mut turn = (d0 / self.period).floor();
        while turn <= (d1 / self.period).floor() {
            let base = turn * self.period;
            // Out along the waypoints, then (bouncing) back along them: increasing arcs.
            let out = self.arc.iter().copied();
            let back = self.arc.iter().rev().map(|&a| 2.0 * length - a);
            let arcs = out.chain(back.take(if bounce { self.arc.len() } else { 0 }));
            for a in arcs {
                let d = base + a;
                if d > d0 && d < d1 && d > last {
                    last = d;
                    if !visit((d - d0) / self.speed) {
                        return false;
                    }
                }
            }
            turn += 1.0;
        }
        true
    }

    /// [`Mover::each_break`]'s instants, collected.
    #[cfg(test)]
    fn breaks(&self, t0: f64, out: &mut Vec<f64>) {
        out.clear();
        self.each_break(t0, |s| {
            out.push(s);
            true
        });
    }

    /// The robot, moving from `p` at time `t0` to `q` at time `t0 + 1` at constant speed,
    /// enters the open interior of this mover's rectangle grown by `radius` at some
    /// instant of the step (exactly; see the [module docs](self)).
    pub fn hits(&self, p: Point, q: Point, t0: f64, radius: f64) -> bool {
        let rect = Rect::new(
            -self.half.x - radius,
            -self.half.y - radius,
            self.half.x + radius,
            self.half.y + radius,
        );
        let at = |s: f64| {
            let robot = p + (q - p) * s;
            robot - self.centre(t0 + s)
        };
        // Piece by piece, with no allocation: this runs for every mover at every step.
        let mut a = at(0.0);
        let clear = self.each_break(t0, |s| {
            let b = at(s);
            let hit = segment_hits_open_rect(a, b, &rect);
            a = b;
            !hit
        });
        !clear || segment_hits_open_rect(a, at(1.0), &rect)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(path: &[[f64; 2]], speed: f64, mode: MoverMode, phase: f64) -> MoverSpec {
        MoverSpec {
            size: [1.0, 1.0],
            path: path.to_vec(),
            speed,
            mode,
            phase,
        }
    }

    fn close(a: Point, b: [f64; 2]) -> bool {
        (a.x - b[0]).abs() < 1e-12 && (a.y - b[1]).abs() < 1e-12
    }

    #[test]
    fn bounce_runs_back_and_forth_from_its_phase() {
        let m = Mover::new(&spec(
            &[[0.0, 0.0], [4.0, 0.0], [4.0, 2.0]],
            1.0,
            MoverMode::Bounce,
            1.0,
        ));
        assert!(close(m.centre(0.0), [1.0, 0.0]));
        assert!(close(m.centre(3.0), [4.0, 0.0]));
        assert!(close(m.centre(4.5), [4.0, 1.5]));
        assert!(close(m.centre(5.0), [4.0, 2.0])); // the far end
        assert!(close(m.centre(6.0), [4.0, 1.0])); // on its way back
        assert!(close(m.centre(10.0), [1.0, 0.0])); // 12 units: one period later
        assert!(close(m.centre(11.0), [0.0, 0.0]));
        assert!(close(m.centre(12.0), [1.0, 0.0]));
    }

    #[test]
    fn loop_closes_its_path_and_a_speed_of_zero_stands_still() {
        let m = Mover::new(&spec(
            &[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]],
            0.5,
            MoverMode::Loop,
            0.0,
        ));
        assert!(close(m.centre(4.0), [2.0, 0.0]));
        assert!(close(m.centre(14.0), [0.0, 1.0])); // 7 units: on the closing edge
        assert!(close(m.centre(16.0), [0.0, 0.0])); // 8 units: round once
        let still = Mover::new(&spec(&[[0.0, 0.0], [2.0, 0.0]], 0.0, MoverMode::Loop, 0.5));
        assert!(close(still.centre(100.0), [0.5, 0.0]));
    }

    #[test]
    fn breaks_fall_where_the_centre_turns() {
        let m = Mover::new(&spec(
            &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
            2.0,
            MoverMode::Bounce,
            0.0,
        ));
        let mut b = Vec::new();
        // Time 0 to 1: arc 0 to 2, the corner at arc 1 (s = 0.5); the far end at arc 2 is
        // the end of the step itself.
        m.breaks(0.0, &mut b);
        assert_eq!(b, vec![0.5]);
        // Time 0.75 to 1.75: arc 1.5 to 3.5: the far end at 2 (s = 0.25), back at the corner
        // at 3 (s = 0.75).
        m.breaks(0.75, &mut b);
        assert_eq!(b, vec![0.25, 0.75]);
    }

    #[test]
    fn a_fast_mover_crossing_a_still_robot_hits_it() {
        // A unit square running 50 units a step along y = 5 passes over a robot standing at
        // (10, 5): at any step where its course covers it, whatever the instants sampled.
        let m = Mover::new(&spec(
            &[[0.0, 5.0], [20.0, 5.0]],
            50.0,
            MoverMode::Bounce,
            0.0,
        ));
        let p = Point::new(10.0, 5.0);
        assert!(m.hits(p, p, 0.0, 0.25));
        // Beside its course (0.5 + 0.25 below it, touching allowed), it never does.
        let beside = Point::new(10.0, 4.25);
        assert!((0..20).all(|k| !m.hits(beside, beside, f64::from(k), 0.25)));
    }
}
