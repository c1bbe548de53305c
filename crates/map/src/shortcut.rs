//! [`shortcut_path`]: a path shortened by straight cuts wherever the map allows them.
//!
//! A post-processing of a path the robot took (say, a learned policy's greedy episode),
//! not what the robot did: from each kept point the path jumps to the farthest later point
//! it can reach in a straight collision-free line ([`Map::segment_free`], the exact test of
//! every move). The result is never longer than the path (triangle inequality), starts and
//! ends where it does, and is collision-free if the path was. Reported beside the path
//! itself, labelled as such.

use crate::map::Map;
use crate::math::Point;

/// The shortcut form of `path` on `map`. See the [module docs](self).
pub fn shortcut_path(map: &Map, path: &[Point]) -> Vec<Point> {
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
