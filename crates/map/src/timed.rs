//! Queries of a map with movers at a given time: whether a step meets one (exactly, in
//! continuous time) and the range readings with the movers where they are.

use crate::map::Map;
use crate::math::Point;
use crate::ray_rect::ray_rect;

impl Map {
    /// The move from `p` at time `t0` to `q` at time `t0 + 1` meets a mover (exactly, in
    /// continuous time: [`crate::Mover::hits`] with the robot's clearance).
    pub fn struck_by_mover(&self, p: Point, q: Point, t0: f64) -> bool {
        let r = self.robot_radius();
        self.movers().iter().any(|m| m.hits(p, q, t0, r))
    }

    /// [`Map::ray_distances`] with the movers, where they are at time `t`, as obstacles
    /// too (their rectangles grown by the robot's clearance, as the static ones are). The
    /// same numbers as [`Map::ray_distances`] on a map without movers.
    pub fn ray_distances_at(
        &self,
        p: Point,
        dirs: &[Point],
        max_range: f64,
        t: f64,
        out: &mut [f64],
    ) {
        self.ray_distances(p, dirs, max_range, out);
        let r = self.robot_radius();
        for m in self.movers() {
            let rect = m.rect_at(t, r);
            for (o, &dir) in out.iter_mut().zip(dirs) {
                if let Some(h) = ray_rect(p, dir, &rect) {
                    *o = o.min(h.max(0.0));
                }
            }
        }
    }
}
