//! [`shortcut_path`]: a path shortened by straight cuts wherever the map allows them.
//!
//! A post-processing of a path the robot took (say, a learned policy's greedy episode),
//! not what the robot did, in three passes, each cut checked with [`Map::segment_free`],
//! the exact test of every move:
//! 1. from each kept point the path jumps to the farthest later point it can reach in a
//!    straight line;
//! 2. splices between points *along* the path's segments (not only its corners): two
//!    points a given arc length apart, drawn by a fixed-seed generator (ChaCha8) at every
//!    scale from 0.3 % of the path to a third of it, are joined by a straight line where
//!    it is free, which pulls each bend in towards the obstacle it goes round (the
//!    randomised shortcutting of sampling-based planners, OMPL's
//!    `PathSimplifier::shortcutPath`);
//! 3. every corner whose neighbours see each other is dropped.
//!
//! The result is never longer than the path (each cut replaces a stretch by a straight
//! line), starts and ends where it does, is collision-free if the path was, and depends on
//! nothing but the path and the map. It keeps the path's way round each obstacle, so a
//! path that took the long way stays long. Reported beside the path itself, labelled as
//! such.

use crate::map::Map;
use crate::math::{polyline_length, Point};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Splices tried in pass 2. A path of the held-out maps has 3-40 corners after pass 1;
/// each splice tried costs three segment tests.
const SPLICE_TRIES: usize = 3000;
/// The shortest and longest arc length between a splice's two points, as fractions of
/// the path's length; drawn log-uniformly between them.
const SPLICE_SPAN: (f64, f64) = (0.003, 0.33);
/// The seed of the splices' draws (ChaCha8, whose stream is fixed by its seed).
const SPLICE_SEED: u64 = 15;

/// The shortcut form of `path` on `map`. See the [module docs](self).
pub fn shortcut_path(map: &Map, path: &[Point]) -> Vec<Point> {
    let mut out = straight_cuts(map, path);
    splice(map, &mut out);
    drop_free_corners(map, &mut out);
    out
}

/// Pass 1: from each kept point to the farthest later point seen in a straight line.
fn straight_cuts(map: &Map, path: &[Point]) -> Vec<Point> {
    let Some(&first) = path.first() else {
        return Vec::new();
    };
    let mut out = vec![first];
    let mut i = 0;
    while i + 1 < path.len() {
        // The farthest point seen in a straight line; the next point always qualifies
        // when the path's own moves are free (and is taken anyway otherwise).
        let j = (i + 2..path.len())
            .rev()
            .find(|&j| map.segment_free(path[i], path[j]))
            .unwrap_or(i + 1);
        out.push(path[j]);
        i = j;
    }
    out
}

/// Pass 2: straight splices between points along the segments (module docs).
fn splice(map: &Map, path: &mut Vec<Point>) {
    if path.len() < 3 {
        return;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(SPLICE_SEED);
    let (lo, hi) = (SPLICE_SPAN.0.ln(), SPLICE_SPAN.1.ln());
    for _ in 0..SPLICE_TRIES {
        let total = polyline_length(path);
        if total <= 0.0 {
            return;
        }
        let span = total * (lo + (hi - lo) * rng.random::<f64>()).exp();
        let from = rng.random::<f64>() * (total - span).max(0.0);
        let (Some((i, a)), Some((j, b))) = (locate(path, from), locate(path, from + span)) else {
            continue;
        };
        // Points on one segment, or on neighbouring ones with the corner between them
        // cut by nothing: j must lie past i's segment.
        if j <= i {
            continue;
        }
        if map.segment_free(a, b)
            && map.segment_free(path[i], a)
            && map.segment_free(b, path[j + 1])
        {
            // path[..=i], a, b, path[j + 1..]
            path.splice(i + 1..=j, [a, b]);
        }
    }
}

/// The segment `i` (from `path[i]` to `path[i + 1]`) holding the point at arc length `s`,
/// and that point.
fn locate(path: &[Point], s: f64) -> Option<(usize, Point)> {
    let mut walked = 0.0;
    for (i, w) in path.windows(2).enumerate() {
        let len = w[0].dist(w[1]);
        if s <= walked + len && len > 0.0 {
            let t = ((s - walked) / len).clamp(0.0, 1.0);
            return Some((i, w[0] + (w[1] - w[0]) * t));
        }
        walked += len;
    }
    None
}

/// Pass 3: drops each corner whose two neighbours are joined by a free line, until none is.
fn drop_free_corners(map: &Map, path: &mut Vec<Point>) {
    let mut i = 1;
    while i + 1 < path.len() {
        if map.segment_free(path[i - 1], path[i + 1]) {
            path.remove(i);
            i = i.saturating_sub(1).max(1);
        } else {
            i += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::polyline_length;
    use crate::{MapSpec, ObstacleSpec};

    fn map() -> Map {
        Map::new(MapSpec {
            name: "t".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.0, 1.0],
            goal: [9.0, 1.0],
            goal_tolerance: 0.5,
            obstacles: vec![ObstacleSpec {
                min: [4.0, 0.0],
                max: [5.0, 6.0],
            }],
            movers: Vec::new(),
        })
        .unwrap()
    }

    #[test]
    fn a_zigzag_in_the_open_becomes_a_line() {
        let m = map();
        let path: Vec<Point> = (0..6)
            .map(|i| Point::new(1.0 + 0.4 * i as f64, if i % 2 == 0 { 7.0 } else { 8.0 }))
            .collect();
        let s = shortcut_path(&m, &path);
        assert_eq!(s, vec![path[0], path[5]]);
    }

    #[test]
    fn a_path_round_a_wall_keeps_its_bend_and_gets_no_longer() {
        let m = map();
        let path = [
            Point::new(1.0, 1.0),
            Point::new(2.0, 4.0),
            Point::new(3.0, 7.0),
            Point::new(4.5, 7.5),
            Point::new(6.0, 7.0),
            Point::new(8.0, 3.0),
            Point::new(9.0, 1.0),
        ];
        let s = shortcut_path(&m, &path);
        assert_eq!((s[0], *s.last().unwrap()), (path[0], path[6]));
        assert!(s.len() >= 3, "a straight cut through the wall: {s:?}");
        assert!(polyline_length(&s) <= polyline_length(&path));
        for w in s.windows(2) {
            assert!(m.segment_free(w[0], w[1]), "{w:?}");
        }
        assert!(shortcut_path(&m, &[]).is_empty());
        assert_eq!(shortcut_path(&m, &path[..1]), vec![path[0]]);
    }
}
