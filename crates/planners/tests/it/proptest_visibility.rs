//! Property tests of the many-query structures against the one-query exact planner, on
//! random maps with many obstacles (so that the obstacle index is in use) on the 0.5
//! lattice, where rectangles touch along edges and at corners and lie flush with the
//! border: [`ObstacleIndex`] answers as [`Map::segment_free`] and [`Map::point_free`],
//! and [`VisibilityGraph::shortest`] finds the length of [`exact_shortest_path`].

use proptest::prelude::*;
use rlpath_map::{Map, MapSpec, ObstacleSpec, Point, Rect};
use rlpath_planners::{exact_shortest_path, ObstacleIndex, VisibilityGraph};

/// A lattice coordinate `k / 2` in `[0, n / 2]`.
fn half(n: u32) -> impl Strategy<Value = f64> {
    (0..=n).prop_map(|k| f64::from(k) * 0.5)
}

prop_compose! {
    fn spec()(size in 6u32..14)
             (obstacles in prop::collection::vec(
                  (half(2 * size - 1), half(2 * size - 1), 1u32..5, 1u32..5), 32..48),
              start in (half(2 * size), half(2 * size)),
              goal in (half(2 * size), half(2 * size)),
              robot_radius in prop_oneof![Just(0.0), Just(0.25), 0.0..0.3f64],
              size in Just(size)) -> MapSpec {
        let s = f64::from(size);
        MapSpec {
            name: "prop".into(),
            width: s,
            height: s,
            robot_radius,
            start: [start.0, start.1],
            goal: [goal.0, goal.1],
            goal_tolerance: 0.5,
            obstacles: obstacles
                .into_iter()
                .map(|(x, y, w, h)| ObstacleSpec {
                    min: [x, y],
                    max: [(x + f64::from(w) * 0.5).min(s), (y + f64::from(h) * 0.5).min(s)],
                })
                .collect(),
            movers: Vec::new(),
        }
    }
}

/// The map of `spec`, its start and goal moved into the shrunk world and the obstacles
/// that would swallow them left out; specs `Map::new` still rejects are discarded.
fn map_of(mut spec: MapSpec) -> Result<Map, TestCaseError> {
    let r = spec.robot_radius;
    let (w, h) = (spec.width, spec.height);
    let clamp = |p: [f64; 2]| [p[0].clamp(r, w - r), p[1].clamp(r, h - r)];
    spec.start = clamp(spec.start);
    spec.goal = clamp(spec.goal);
    let (s, g) = (Point::from(spec.start), Point::from(spec.goal));
    spec.obstacles.retain(|o| {
        let grown = Rect::new(o.min[0], o.min[1], o.max[0], o.max[1]).grown(r);
        !grown.contains_open(s) && !grown.contains_open(g)
    });
    Map::new(spec).map_err(|e| TestCaseError::reject(e.to_string()))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn index_and_graph_agree_with_the_exact_planner(spec in spec(), probes in
        prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64), 40)) {
        let map = map_of(spec)?;
        let index = ObstacleIndex::new(&map);
        let (w, h) = (map.width(), map.height());
        // Lattice points (where edges and corners are) and arbitrary ones.
        let snap = |v: f64, s: f64| (v * s * 2.0).round() / 2.0;
        for (k, &(a, b, c, d)) in probes.iter().enumerate() {
            let (p, q) = if k % 2 == 0 {
                (Point::new(snap(a, w), snap(b, h)), Point::new(snap(c, w), snap(d, h)))
            } else {
                (Point::new(a * w, b * h), Point::new(c * w, d * h))
            };
            prop_assert_eq!(index.segment_free(p, q), map.segment_free(p, q), "{:?} {:?}", p, q);
            prop_assert_eq!(index.point_free(p), map.point_free(p), "{:?}", p);
        }
        let graph = VisibilityGraph::new(&map);
        let exact = exact_shortest_path(&map);
        let ours = graph.shortest(map.start(), map.goal());
        if let Ok(o) = &ours {
            prop_assert!(o.waypoints.windows(2).all(|s| map.segment_free(s[0], s[1])));
        }
        match (&exact, &ours) {
            (Ok(e), Ok(o)) => {
                let (e, o) = (e.length, o.length);
                prop_assert!((e - o).abs() <= 1e-9, "exact {} graph {}", e, o);
            }
            (Err(_), Err(_)) => {}
            _ => prop_assert!(false, "exact {:?} but graph {:?}", exact, ours),
        }
        // A second query on the same graph (its cached edges reused).
        let (a, b) = (map.goal(), map.start());
        if let (Ok(moved), Ok(o)) = (map.with_start_goal(a, b), graph.shortest(a, b)) {
            let e = exact_shortest_path(&moved).map(|p| p.length).unwrap_or(f64::NAN);
            let o = o.length;
            prop_assert!((e - o).abs() <= 1e-9, "reversed: exact {} graph {}", e, o);
        }
    }
}
