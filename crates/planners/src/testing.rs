//! Maps shared by the unit tests.

use rlpath_map::{load_map, Map, MapSpec, ObstacleSpec};

/// A bundled map from the workspace's `maps/` folder.
pub(crate) fn bundled(name: &str) -> Map {
    let path = format!("{}/../../maps/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    load_map(path).expect("bundled maps are valid")
}

/// A wall across the whole height of a 10 x 10 world, cutting it in two.
pub(crate) const WALL: [f64; 4] = [4.0, 0.0, 5.0, 10.0];

/// A 10 x 10 world, clearance 0.25, with obstacles given as `[x_min, y_min, x_max, y_max]`.
pub(crate) fn map10(obstacles: &[[f64; 4]], start: [f64; 2], goal: [f64; 2]) -> Map {
    try_map10(obstacles, start, goal).expect("test maps are valid")
}

/// [`map10`], or the error when the start or goal is not free.
pub(crate) fn try_map10(
    obstacles: &[[f64; 4]],
    start: [f64; 2],
    goal: [f64; 2],
) -> Result<Map, rlpath_map::Error> {
    Map::new(MapSpec {
        name: "test".into(),
        width: 10.0,
        height: 10.0,
        robot_radius: 0.25,
        start,
        goal,
        goal_tolerance: 0.5,
        obstacles: obstacles
            .iter()
            .map(|o| ObstacleSpec {
                min: [o[0], o[1]],
                max: [o[2], o[3]],
            })
            .collect(),
        movers: Vec::new(),
    })
}

/// Two obstacles whose grown forms (clearance 0.25) touch only at the corner (4.75, 4.75)
/// when `overlap` is 0 and overlap by `overlap` in x and y otherwise. They close off the
/// lower-left and upper-right of the world, so the upper-left and lower-right halves are
/// joined only through that corner point.
pub(crate) fn corner_gap(overlap: f64, start: [f64; 2], goal: [f64; 2]) -> Map {
    let b = 5.0 - overlap;
    map10(&[[0.0, 0.0, 4.5, 4.5], [b, b, 10.0, 10.0]], start, goal)
}

/// A seeded planner on both bundled maps, seeds 0-2: every plan is valid, no shorter than
/// the optimum (`optimum(map)`: the exact planner's length) and at most 1.5 times it; the
/// same seed gives the same plan and another seed another one (on `map2`, seeds 3 and 4).
pub(crate) fn check_seeded_planner<P: crate::plan::Planner>(
    make: impl Fn(u64) -> P,
    name: &str,
    optimum: impl Fn(&Map) -> f64,
) {
    for map_name in ["map1", "map2"] {
        let map = bundled(map_name);
        let optimum = optimum(&map);
        for seed in 0..3 {
            let plan = make(seed).plan(&map).unwrap();
            assert!(plan.is_valid_on(&map), "{map_name} seed {seed}: {plan:?}");
            assert!(plan.length >= optimum - 1e-9, "{map_name}: {}", plan.length);
            assert!(
                plan.length <= 1.5 * optimum,
                "{map_name} seed {seed}: {} vs optimum {optimum}",
                plan.length
            );
            assert_eq!(plan.planner, name);
        }
    }
    let map = bundled("map2");
    let (a, b, c) = (
        make(3).plan(&map).unwrap(),
        make(3).plan(&map).unwrap(),
        make(4).plan(&map).unwrap(),
    );
    assert_eq!(a, b);
    assert_ne!(a.waypoints, c.waypoints);
}

/// Grids of `w` x `h` cells, each blocked with probability `percent` / 100 by a hash of
/// its cell and `seed`, for seeds `0..seeds`, at radius 0 and 0.25: the seed, the radius
/// and the map, for every one whose grid converts (a connected start and goal).
pub(crate) fn hashed_grids(
    w: usize,
    h: usize,
    percent: u64,
    seeds: u64,
) -> impl Iterator<Item = (u64, f64, Map)> {
    use rlpath_map::movingai::{Cell, GridMap, GridMapOptions};
    (0..seeds).flat_map(move |seed| {
        let blocked = move |c: Cell| {
            let z = (c.x as u64 * 7919 + c.y as u64 * 31 + seed * 977)
                .wrapping_mul(0x9E37_79B9_7F4A_7C15);
            (z >> 40) % 100 < percent
        };
        let grid = GridMap::from_fn("g", w, h, move |c| !blocked(c));
        [0.0, 0.25].into_iter().filter_map(move |robot_radius| {
            let options = GridMapOptions {
                robot_radius,
                ..GridMapOptions::default()
            };
            grid.to_map(&options).ok().map(|m| (seed, robot_radius, m))
        })
    })
}
