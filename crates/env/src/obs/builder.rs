//! [`ObservationBuilder`]: writes the agent's input for one map.

use rlpath_map::{Map, Point};

use super::config::ObservationConfig;
use super::scale;
use super::symmetry::Dihedral;
use crate::error::Error;

/// Builds observations for one map; holds the precomputed ray directions.
#[derive(Clone, Debug)]
pub struct ObservationBuilder {
    config: ObservationConfig,
    width: f64,
    height: f64,
    rays: Vec<Point>,
    max_range: f64,
    frequencies: usize,
    /// The `ego` kind's cap on the goal's distance (unused by the other kinds).
    goal_range: f64,
}

/// `n` unit vectors evenly spaced over the full circle, the first along +x.
fn ray_directions(n: u32) -> Vec<Point> {
    let n = n as usize;
    (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            Point::new(a.cos(), a.sin())
        })
        .collect()
}

impl ObservationBuilder {
    /// A builder of `config`'s observation on `map` (the position kinds scale by its size).
    pub fn new(config: ObservationConfig, map: &Map) -> Result<Self, Error> {
        config.validate()?;
        let (rays, max_range, goal_range) = match &config {
            ObservationConfig::Position | ObservationConfig::Fourier { .. } => {
                (Vec::new(), 1.0, 1.0)
            }
            ObservationConfig::RangeSensors {
                rays, max_range, ..
            } => (ray_directions(*rays), *max_range, 1.0),
            ObservationConfig::Ego {
                rays,
                max_range,
                goal_range,
                ..
            } => (ray_directions(*rays), *max_range, *goal_range),
        };
        let frequencies = config.frequencies();
        Ok(Self {
            config,
            frequencies,
            width: map.width(),
            height: map.height(),
            rays,
            max_range,
            goal_range,
        })
    }

    /// The same builder for another map (the size the position kinds scale by).
    pub fn for_map(&self, map: &Map) -> Self {
        Self {
            width: map.width(),
            height: map.height(),
            ..self.clone()
        }
    }

    pub fn config(&self) -> &ObservationConfig {
        &self.config
    }

    /// Length of the goal-free observation.
    pub fn dim(&self) -> usize {
        self.config.dim()
    }

    /// Writes the goal-free observation at `pos` and time `time` (steps since the
    /// episode began: where the movers are, for the range readings) into
    /// `out[..self.dim()]`; `last_action` (the previous action in [-1, 1]) is used by the
    /// `ego` kind with `last_action` only.
    pub fn write_observation(
        &self,
        map: &Map,
        pos: Point,
        last_action: [f32; 2],
        time: f64,
        out: &mut [f32],
    ) {
        if let ObservationConfig::Ego {
            last_action: with, ..
        } = self.config
        {
            let n = self.rays.len();
            self.write_readings(map, pos, time, &mut out[..n]);
            if with {
                out[n..n + 2].copy_from_slice(&last_action);
            }
            if let Some(visits) = self.visits() {
                // The world that keeps the trail fills them in; none yet.
                out[visits].fill(-1.0);
            }
            if let Some(changes) = self.changes() {
                // The world that owns the previous readings fills them in.
                out[changes].fill(0.0);
            }
            return;
        }
        out[0] = scale(pos.x, self.width);
        out[1] = scale(pos.y, self.height);
        self.write_readings(map, pos, time, &mut out[2..2 + self.rays.len()]);
        let (x, y) = (out[0], out[1]);
        self.write_features(x, y, &mut out[2 + self.rays.len()..self.dim()]);
    }

    /// Where the range readings sit in the goal-free observation.
    pub fn readings(&self) -> std::ops::Range<usize> {
        let n = self.rays.len();
        match self.config {
            ObservationConfig::Ego { .. } => 0..n,
            _ => 2..2 + n,
        }
    }

    /// Where each reading's change since the last step sits (`ego` with `changes`).
    pub fn changes(&self) -> Option<std::ops::Range<usize>> {
        let n = self.rays.len();
        self.config.changes().then(|| self.dim() - n..self.dim())
    }

    /// Where the visit sectors sit in the goal-free observation (`ego` with `visits`).
    pub fn visits(&self) -> Option<std::ops::Range<usize>> {
        let v = self.config.visits()?;
        let start = self.rays.len() + if self.config.last_action() { 2 } else { 0 };
        Some(start..start + v.dim())
    }

    /// The visit sectors at `pos` of the earlier positions `trail` into `out[..v.dim()]`
    /// ([`crate::Visits`]): a position within `range` counts in the sector of its
    /// direction from `pos` (nearest sector centre), one where the robot stands now (a
    /// blocked move, a standstill) in every sector; with `far_range`, one beyond `range`
    /// and within it counts in the far ring's sector. Nothing without `visits`.
    pub fn write_visits(&self, pos: Point, trail: &[Point], out: &mut [f32]) {
        let Some(v) = self.config.visits() else {
            return;
        };
        let s = v.sectors as usize;
        let mut counts = [0u32; 720];
        let counts = &mut counts[..v.dim()];
        let r2 = v.range * v.range;
        // The outer bound: the far ring's (validated above the range), else the range.
        let f2 = v.far_range.map_or(r2, |f| f * f);
        let per = std::f64::consts::TAU / s as f64;
        for p in trail {
            let (dx, dy) = (p.x - pos.x, p.y - pos.y);
            let d2 = dx * dx + dy * dy;
            if d2 > f2 {
                continue;
            }
            if d2 < 1e-18 {
                counts[..s].iter_mut().for_each(|c| *c += 1);
                continue;
            }
            let k = (dy.atan2(dx) / per).round().rem_euclid(s as f64) as usize % s;
            counts[if d2 > r2 { s + k } else { k }] += 1;
        }
        let cap = crate::obs::Visits::CAP;
        for (o, &c) in out[..v.dim()].iter_mut().zip(counts.iter()) {
            *o = 2.0 * c.min(cap) as f32 / cap as f32 - 1.0;
        }
    }

    /// The range readings at `pos` and `time` (movers where they are then), scaled to
    /// [-1, 1] by the range, into `out[..rays]`.
    pub fn write_readings(&self, map: &Map, pos: Point, time: f64, out: &mut [f32]) {
        const CHUNK: usize = 64;
        let mut d = [0.0f64; CHUNK];
        for (o, dirs) in out.chunks_mut(CHUNK).zip(self.rays.chunks(CHUNK)) {
            let d = &mut d[..dirs.len()];
            map.ray_distances_at(pos, dirs, self.max_range, time, d);
            for (o, d) in o.iter_mut().zip(d.iter()) {
                *o = scale(*d, self.max_range);
            }
        }
    }

    /// Length of the goal as the agent sees it: `(gx, gy)` scaled, then its Fourier
    /// features when the configuration has any (`frequencies` above 0); for the `ego`
    /// kind its capped distance and direction from the robot (3).
    pub fn goal_dim(&self) -> usize {
        self.config.goal_dim()
    }

    /// Fourier features of the scaled point `(x, y)` into `out[..4 * frequencies]`.
    fn write_features(&self, x: f32, y: f32, out: &mut [f32]) {
        let (x, y) = (f64::from(x), f64::from(y));
        for (k, f) in out.chunks_exact_mut(4).take(self.frequencies).enumerate() {
            let w = std::f64::consts::PI * (1u64 << k) as f64;
            let (sx, cx) = (w * x).sin_cos();
            let (sy, cy) = (w * y).sin_cos();
            f.copy_from_slice(&[sx as f32, cx as f32, sy as f32, cy as f32]);
        }
    }

    /// Writes `goal` as the agent sees it from `at` into `out[..self.goal_dim()]`: scaled
    /// (and its features) for the position kinds, which ignore `at`; relative to `at` for
    /// the `ego` kind.
    pub fn write_goal(&self, at: Point, goal: Point, out: &mut [f32]) {
        if let ObservationConfig::Ego { .. } = self.config {
            let (dx, dy) = (goal.x - at.x, goal.y - at.y);
            let d = dx.hypot(dy);
            out[0] = scale(d.min(self.goal_range), self.goal_range);
            let (ux, uy) = if d > 0.0 {
                (dx / d, dy / d)
            } else {
                (0.0, 0.0)
            };
            out[1] = ux as f32;
            out[2] = uy as f32;
            return;
        }
        out[0] = scale(goal.x, self.width);
        out[1] = scale(goal.y, self.height);
        let (x, y) = (out[0], out[1]);
        self.write_features(x, y, &mut out[2..self.goal_dim()]);
    }

    /// Whether inputs of this observation can be transformed by the square's symmetries
    /// ([`ObservationBuilder::transform`]; [`ObservationConfig::check_dihedral`]).
    pub fn check_dihedral(&self) -> Result<(), String> {
        self.config.check_dihedral()
    }

    /// Transforms `input` (the goal-free observation, then the goal as the agent sees it:
    /// `dim() + goal_dim()` numbers) into the input of the world turned by `g`: readings,
    /// visit sectors and readings' changes re-indexed, the last action and the goal's
    /// direction turned.
    /// Only for inputs [`ObservationBuilder::check_dihedral`] accepts.
    pub fn transform(&self, g: Dihedral, input: &mut [f32]) {
        debug_assert!(self.check_dihedral().is_ok());
        if g == Dihedral::IDENTITY {
            return;
        }
        let n = self.rays.len();
        g.permute(&mut input[..n]);
        if let (Some(visits), Some(v)) = (self.visits(), self.config.visits()) {
            // Each ring on its own: its sectors turn as the readings do.
            for ring in input[visits].chunks_mut(v.sectors as usize) {
                g.permute(ring);
            }
        }
        if let Some(changes) = self.changes() {
            g.permute(&mut input[changes]);
        }
        let mut turn = |at: usize| {
            let [x, y] = g.vector([input[at], input[at + 1]]);
            input[at] = x;
            input[at + 1] = y;
        };
        if self.config.last_action() {
            turn(n);
        }
        // The goal: its capped distance (unchanged), then its direction.
        turn(self.dim() + 1);
    }
}
