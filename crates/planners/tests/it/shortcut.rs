//! Shortcut smoothing ([`rlpath_map::shortcut_path`]) against the exact optimum.

use rlpath_map::{polyline_length, shortcut_path, Map, MapSpec, ObstacleSpec, Point};
use rlpath_planners::exact_shortest_path;

/// A serpentine: three walls alternating from the bottom and top borders.
fn serpentine() -> Map {
    let wall = |x: f64, bottom: bool| ObstacleSpec {
        min: [x, if bottom { 0.0 } else { 4.0 }],
        max: [x + 0.5, if bottom { 16.0 } else { 20.0 }],
    };
    Map::new(MapSpec {
        name: "serpentine".into(),
        width: 20.0,
        height: 20.0,
        robot_radius: 0.25,
        start: [1.0, 1.0],
        goal: [19.0, 1.0],
        goal_tolerance: 0.5,
        obstacles: vec![wall(5.0, true), wall(10.0, false), wall(15.0, true)],
        movers: Vec::new(),
    })
    .expect("a valid map")
}

/// The serpentine's corridors driven down their middles, in steps of at most 0.5 (as a
/// policy that keeps its distance from the walls would).
fn down_the_middles() -> Vec<Point> {
    let corners = [
        (1.0, 1.0),
        (2.75, 18.0),
        (7.75, 18.0),
        (7.75, 2.0),
        (12.75, 2.0),
        (12.75, 18.0),
        (17.5, 18.0),
        (19.0, 1.0),
    ]
    .map(|(x, y)| Point::new(x, y));
    let mut path = vec![corners[0]];
    for w in corners.windows(2) {
        let n = (w[0].dist(w[1]) / 0.5).ceil() as usize;
        path.extend((1..=n).map(|i| w[0] + (w[1] - w[0]) * (i as f64 / n as f64)));
    }
    path
}

#[test]
fn a_path_down_the_corridors_middles_is_pulled_to_within_half_a_percent_of_the_optimum() {
    let map = serpentine();
    let exact = exact_shortest_path(&map).expect("a path");
    let path = down_the_middles();
    for w in path.windows(2) {
        assert!(map.segment_free(w[0], w[1]), "{w:?}");
    }
    let before = polyline_length(&path);
    assert!(before > 1.1 * exact.length, "{before} vs {}", exact.length);
    let cut = shortcut_path(&map, &path);
    let len = polyline_length(&cut);
    assert!(
        len >= exact.length - 1e-9,
        "{len} below the optimum {}",
        exact.length
    );
    assert!(
        len <= 1.005 * exact.length,
        "{len} against the optimum {}",
        exact.length
    );
    for w in cut.windows(2) {
        assert!(map.segment_free(w[0], w[1]), "{w:?}");
    }
    // Deterministic: the same path gives the same points.
    assert_eq!(cut, shortcut_path(&map, &path));
}

#[test]
fn a_path_the_long_way_round_stays_the_long_way_round() {
    // One block in the middle; the exact path passes below it, this path goes over it.
    let map = Map::new(MapSpec {
        name: "block".into(),
        width: 20.0,
        height: 20.0,
        robot_radius: 0.25,
        start: [2.0, 8.0],
        goal: [18.0, 8.0],
        goal_tolerance: 0.5,
        obstacles: vec![ObstacleSpec {
            min: [8.0, 2.0],
            max: [12.0, 16.0],
        }],
        movers: Vec::new(),
    })
    .expect("a valid map");
    let exact = exact_shortest_path(&map).expect("a path");
    let over = [
        Point::new(2.0, 8.0),
        Point::new(7.0, 17.0),
        Point::new(13.0, 17.0),
        Point::new(18.0, 8.0),
    ];
    let cut = shortcut_path(&map, &over);
    let len = polyline_length(&cut);
    assert!(
        cut.iter().any(|p| p.y > 16.0),
        "still over the block: {cut:?}"
    );
    assert!(len > 1.1 * exact.length, "{len} against {}", exact.length);
    assert!(len <= polyline_length(&over));
}
