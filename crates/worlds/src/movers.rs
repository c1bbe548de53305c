//! Map families with movers: `[maps.movers]` adds moving rectangles to every generated map.
//!
//! ```toml
//! [maps]
//! family = "sparse"
//! [maps.movers]
//! count = [1, 3]        # movers per map, an inclusive range
//! speed = [0.25, 1.0]   # units per step, each mover's drawn in the range
//! size = [0.5, 1.5]     # a mover's side (squares)
//! length = [4.0, 10.0]  # the length of its course (a straight segment, back and forth)
//! ```
//!
//! Each key is optional, with the value shown as its default. Each range may also be one
//! number, for a value that does not vary (`speed = 0.5`).
//!
//! Each mover's course crosses the exact shortest path of the static map at a random
//! point of it, in a random direction (clipped to the world), so that the movers are in
//! the way; it bounces along its course from a random phase. A mover that would cover the
//! start at step 0, come within its speed and one step of the start then, or cover the
//! goal at every step is drawn again. Maps of a family without `[maps.movers]` are drawn
//! exactly as before (no random number is spent on movers).

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rlpath_core::FieldError;
use rlpath_map::{Mover, MoverMode, MoverSpec, Point};
use serde::{Deserialize, Serialize};

use crate::checks::{count_range, length_range};

/// Most movers a map may get.
pub const MAX_MOVERS: u32 = 50;
/// Fastest mover, in units per step.
pub const MAX_SPEED: f64 = 10.0;
/// Tries to draw one mover before the map is given up.
pub const MOVER_TRIES: usize = 200;

/// The ranges movers are drawn from (`[maps.movers]`). See the [module docs](self).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MoverRanges {
    #[serde(default = "d_count", deserialize_with = "rlpath_core::exact::range")]
    pub count: [u32; 2],
    #[serde(default = "d_speed", deserialize_with = "rlpath_core::exact::range")]
    pub speed: [f64; 2],
    #[serde(default = "d_size", deserialize_with = "rlpath_core::exact::range")]
    pub size: [f64; 2],
    #[serde(default = "d_length", deserialize_with = "rlpath_core::exact::range")]
    pub length: [f64; 2],
}

/// The ranges of a `[maps.movers]` table that gives none (the module docs' example).
impl Default for MoverRanges {
    fn default() -> Self {
        Self {
            count: d_count(),
            speed: d_speed(),
            size: d_size(),
            length: d_length(),
        }
    }
}

fn d_count() -> [u32; 2] {
    [1, 3]
}
fn d_speed() -> [f64; 2] {
    [0.25, 1.0]
}
fn d_size() -> [f64; 2] {
    [0.5, 1.5]
}
fn d_length() -> [f64; 2] {
    [4.0, 10.0]
}

impl MoverRanges {
    /// Checks the ranges for a world whose smaller side is `side`.
    pub fn validate(&self, side: f64) -> Result<(), FieldError> {
        count_range("maps.movers.count", self.count, 0, MAX_MOVERS)?;
        let [lo, hi] = self.speed;
        if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi && hi <= MAX_SPEED) {
            return Err(FieldError::new(
                "maps.movers.speed",
                format!(
                    "must be a range [min, max] with 0 <= min <= max <= {MAX_SPEED}, found \
                     [{lo}, {hi}]"
                ),
            ));
        }
        length_range("maps.movers.size", self.size, 0.0, side / 4.0)?;
        length_range("maps.movers.length", self.length, 0.0, 2.0 * side)?;
        Ok(())
    }
}

/// Draws the movers of one map with start `start`, goal `goal`, robot clearance `radius`
/// in a `width` x `height` world, whose exact shortest path is `path`. `None` when some
/// mover could not be placed in [`MOVER_TRIES`] draws.
#[allow(clippy::too_many_arguments)]
pub(crate) fn draw_movers(
    ranges: &MoverRanges,
    (width, height): (f64, f64),
    radius: f64,
    start: Point,
    goal: Point,
    path: &[Point],
    rng: &mut ChaCha8Rng,
) -> Option<Vec<MoverSpec>> {
    let count = rng.random_range(ranges.count[0]..=ranges.count[1]);
    let mut movers = Vec::with_capacity(count as usize);
    for _ in 0..count {
        let mover = (0..MOVER_TRIES).find_map(|_| {
            let m = draw_one(ranges, (width, height), path, rng);
            let placed = Mover::new(&m);
            // Not on the start, nor so near it that the first step cannot escape.
            let near = placed
                .rect_at(0.0, radius + m.speed + 1.0)
                .contains_open(start);
            (!near && m.check(radius, start, goal).is_ok()).then_some(m)
        })?;
        movers.push(mover);
    }
    Some(movers)
}

/// One mover across `path`.
fn draw_one(
    ranges: &MoverRanges,
    (width, height): (f64, f64),
    path: &[Point],
    rng: &mut ChaCha8Rng,
) -> MoverSpec {
    let draw = |rng: &mut ChaCha8Rng, r: [f64; 2]| {
        if r[1] > r[0] {
            rng.random_range(r[0]..=r[1])
        } else {
            r[0]
        }
    };
    let side = draw(rng, ranges.size);
    let speed = draw(rng, ranges.speed);
    let length = draw(rng, ranges.length);
    let centre = point_along(path, rng.random_range(0.0..=1.0));
    let angle = rng.random_range(0.0..std::f64::consts::PI);
    let (dx, dy) = (0.5 * length * angle.cos(), 0.5 * length * angle.sin());
    let clamp = |p: Point| Point::new(p.x.clamp(0.0, width), p.y.clamp(0.0, height));
    let a = clamp(Point::new(centre.x - dx, centre.y - dy));
    let b = clamp(Point::new(centre.x + dx, centre.y + dy));
    let phase = rng.random_range(0.0..=2.0 * a.dist(b).max(f64::MIN_POSITIVE));
    MoverSpec {
        size: [side, side],
        path: vec![a.to_array(), b.to_array()],
        speed,
        mode: MoverMode::Bounce,
        phase,
    }
}

/// The point a share `u` of the way along the polyline `path`.
fn point_along(path: &[Point], u: f64) -> Point {
    let total: f64 = path.windows(2).map(|w| w[0].dist(w[1])).sum();
    let mut left = u * total;
    for w in path.windows(2) {
        let l = w[0].dist(w[1]);
        if left <= l && l > 0.0 {
            return w[0] + (w[1] - w[0]) * (left / l);
        }
        left -= l;
    }
    path.last().copied().unwrap_or(Point::new(0.0, 0.0))
}
