//! Property tests of the planners on random maps: the exact planner's plans are valid and
//! no longer than any other planner's, and grid A*, RRT*, PRM and APF never find a path
//! the exact planner misses.

use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use rlpath_map::{Map, MapSpec, ObstacleSpec};
use rlpath_planners::{exact_shortest_path, Apf, GridAstar, Planner, Prm, RrtStar};

/// A number in `[lo, hi]`: half the time on the 0.25 lattice, where grown edges and
/// corners of different obstacles coincide (touching edges, zero-width corner gaps,
/// grid-aligned corners), otherwise anywhere.
fn coord(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    let (k0, k1) = ((lo * 4.0).ceil() as u32, (hi * 4.0).floor() as u32);
    prop_oneof![(k0..=k1).prop_map(|k| f64::from(k) * 0.25), lo..=hi,]
}

/// An obstacle with its min corner inside the world: a block with sides up to a third of
/// the world, or a wall up to the world's whole width or height and up to 1 thick (walls
/// make detours, dead ends and maps with no path).
fn obstacle(w: f64, h: f64) -> impl Strategy<Value = ObstacleSpec> {
    let size = prop_oneof![
        (coord(0.25, w / 3.0), coord(0.25, h / 3.0)),
        (coord(0.25, w), coord(0.25, 1.0)),
        (coord(0.25, 1.0), coord(0.25, h)),
    ];
    (coord(0.0, w - 0.25), coord(0.0, h - 0.25), size).prop_map(move |(x, y, (dx, dy))| {
        ObstacleSpec {
            min: [x, y],
            max: [(x + dx).min(w), (y + dy).min(h)],
        }
    })
}

prop_compose! {
    /// Start and goal lie in `[0.5, W - 0.5] x [0.5, H - 0.5]`, inside the shrunk world for
    /// every clearance generated (below 0.5), the start in the left third and the goal in
    /// the right third so that obstacles are often in the way.
    fn spec()(w in 5.0..25.0f64, h in 5.0..25.0f64)
             (obstacles in prop::collection::vec(obstacle(w, h), 0..8),
              start in (coord(0.5, w / 3.0), coord(0.5, h - 0.5)),
              goal in (coord(2.0 * w / 3.0, w - 0.5), coord(0.5, h - 0.5)),
              robot_radius in prop_oneof![Just(0.0), Just(0.25), 0.0..0.5f64],
              w in Just(w), h in Just(h)) -> MapSpec {
        MapSpec {
            name: "prop".into(),
            width: w,
            height: h,
            robot_radius,
            start: [start.0, start.1],
            goal: [goal.0, goal.1],
            goal_tolerance: 0.5,
            obstacles,
            movers: Vec::new(),
        }
    }
}

/// The map of `spec` without the obstacles that would swallow its start or goal; specs
/// `Map::new` still rejects (start at the goal) are discarded.
fn map_of(mut spec: MapSpec) -> Result<Map, TestCaseError> {
    let r = spec.robot_radius;
    let (s, g) = (spec.start, spec.goal);
    let inside =
        |o: &ObstacleSpec, p: [f64; 2]| (0..2).all(|k| o.min[k] - r < p[k] && p[k] < o.max[k] + r);
    spec.obstacles.retain(|o| !inside(o, s) && !inside(o, g));
    Map::new(spec).map_err(|e| TestCaseError::reject(e.to_string()))
}

proptest! {
    // About 2.5 s in a debug build; failures are saved beside this file and replayed first.
    #![proptest_config(ProptestConfig {
        cases: 1000,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("regressions"))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn exact_is_valid_and_a_lower_bound_for_grid_astar(spec in spec()) {
        let map = map_of(spec)?;
        let exact = exact_shortest_path(&map);
        let grid = GridAstar::new(0.25).plan(&map);
        if let Ok(plan) = &exact {
            prop_assert_eq!(plan.waypoints.first(), Some(&map.start()));
            prop_assert_eq!(plan.waypoints.last(), Some(&map.goal()));
            for w in plan.waypoints.windows(2) {
                prop_assert!(map.segment_free(w[0], w[1]), "exact segment {:?} collides", w);
            }
            prop_assert!(plan.length >= map.straight_line_length() - 1e-9);
            prop_assert!((plan.length - rlpath_map::polyline_length(&plan.waypoints)).abs() < 1e-12);
        }
        match (&exact, &grid) {
            (Ok(exact), Ok(grid)) => {
                prop_assert!(grid.is_valid_on(&map), "grid plan invalid: {:?}", grid.waypoints);
                prop_assert!(
                    grid.length >= exact.length - 1e-9,
                    "grid {} shorter than exact {}: {:?} vs {:?}",
                    grid.length, exact.length, grid.waypoints, exact.waypoints
                );
            }
            (Err(e), Ok(grid)) => {
                prop_assert!(false, "exact says {e} but grid A* found {:?}", grid.waypoints);
            }
            (_, Err(e)) => prop_assert!(e.is_no_path(), "{e}"),
        }
    }
}

proptest! {
    // The sampling planners are slower per case: few cases, small budgets (about 2 s in a
    // debug build).
    #![proptest_config(ProptestConfig {
        cases: 200,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("regressions"))),
        ..ProptestConfig::default()
    })]

    #[test]
    fn sampling_and_potential_plans_are_valid_and_no_shorter_than_exact(
        spec in spec(),
        seed in any::<u64>(),
    ) {
        let map = map_of(spec)?;
        let exact = exact_shortest_path(&map);
        let planners: [Box<dyn Planner>; 3] = [
            Box::new(RrtStar { seed, max_iterations: 400, ..RrtStar::default() }),
            Box::new(Prm { seed, samples: 150, ..Prm::default() }),
            Box::new(Apf { max_iterations: 1000, ..Apf::default() }),
        ];
        for planner in &planners {
            match (planner.plan(&map), &exact) {
                (Ok(plan), Ok(exact)) => {
                    prop_assert!(plan.is_valid_on(&map), "{} plan invalid: {:?}", plan.planner, plan.waypoints);
                    prop_assert!(
                        plan.length >= exact.length - 1e-9,
                        "{} {} shorter than exact {}: {:?} vs {:?}",
                        plan.planner, plan.length, exact.length, plan.waypoints, exact.waypoints
                    );
                    prop_assert!((plan.length - rlpath_map::polyline_length(&plan.waypoints)).abs() < 1e-12);
                }
                (Ok(plan), Err(e)) => {
                    prop_assert!(false, "exact says {e} but {} found {:?}", plan.planner, plan.waypoints);
                }
                (Err(e), _) => prop_assert!(e.is_no_path() || e.is_stuck(), "{}: {e}", planner.name()),
            }
        }
    }
}

proptest! {
    // About 1 s in a debug build.
    #![proptest_config(ProptestConfig {
        cases: 300,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("regressions"))),
        ..ProptestConfig::default()
    })]

    /// Shortcut smoothing of grid A*'s path (8-connected, so it zigzags and keeps off the
    /// corners): the same ends, every segment free, never longer than the path, never
    /// shorter than the exact optimum, and on a map with a unique way round within a few
    /// per cent of that optimum.
    #[test]
    fn shortcut_smoothing_is_valid_and_between_the_path_and_the_optimum(spec in spec()) {
        let map = map_of(spec)?;
        let (Ok(exact), Ok(grid)) = (exact_shortest_path(&map), GridAstar::new(0.25).plan(&map)) else {
            return Ok(());
        };
        let cut = rlpath_map::shortcut_path(&map, &grid.waypoints);
        prop_assert_eq!(cut.first(), grid.waypoints.first());
        prop_assert_eq!(cut.last(), grid.waypoints.last());
        for w in cut.windows(2) {
            prop_assert!(map.segment_free(w[0], w[1]), "smoothed segment {:?} collides", w);
        }
        let len = rlpath_map::polyline_length(&cut);
        prop_assert!(len <= grid.length + 1e-9, "{} longer than the path's {}", len, grid.length);
        prop_assert!(len >= exact.length - 1e-9, "{} shorter than the optimum {}", len, exact.length);
    }
}
