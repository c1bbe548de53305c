//! Helpers: a family at a world size, the checks every generated map must pass, and a
//! flood fill of the free space.

use rlpath_map::{parse_map, Map, Point};
use rlpath_planners::validate_reachable;
use rlpath_worlds::{Family, FamilySpec, Generated};

/// The world sizes the tests generate at.
pub const SIZES: [(f64, f64); 3] = [(10.0, 10.0), (20.0, 20.0), (40.0, 25.0)];

/// `family` with its defaults in a `w x h` world.
pub fn spec(family: Family, w: f64, h: f64) -> FamilySpec {
    FamilySpec {
        width: w,
        height: h,
        ..FamilySpec::new(family)
    }
}

/// Every rule a generated map keeps; panics naming the map.
pub fn check(g: &Generated, spec: &FamilySpec) {
    let map = &g.map;
    let name = map.name();
    assert!(name.starts_with(&format!("{}-", spec.family)), "{name}");
    assert_eq!(
        (
            map.width(),
            map.height(),
            map.robot_radius(),
            map.goal_tolerance()
        ),
        (
            spec.width,
            spec.height,
            spec.robot_radius,
            spec.goal_tolerance
        ),
        "{name}"
    );
    // The map file reads back to the same map, and passes the loader's validation.
    let again = parse_map(&map.spec().to_toml(), None).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(again.spec(), map.spec(), "{name}");
    let plan = validate_reachable(&again).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(plan.length, g.optimal_length, "{name}");
    assert_eq!(plan.waypoints, g.optimal_path, "{name}");
    assert!(map.straight_line_length() >= spec.min_distance, "{name}");
    assert!(
        g.optimal_length >= map.straight_line_length() - 1e-9,
        "{name}"
    );
    assert_eq!(g.optimal_path.first(), Some(&map.start()), "{name}");
    assert_eq!(g.optimal_path.last(), Some(&map.goal()), "{name}");
    assert!(
        g.optimal_path
            .windows(2)
            .all(|w| map.segment_free(w[0], w[1])),
        "{name}"
    );
    // Obstacles lie inside the world (touching the border at most).
    for o in map.obstacles() {
        assert!(
            o.min.x >= 0.0 && o.min.y >= 0.0 && o.max.x <= spec.width && o.max.y <= spec.height,
            "{name}: {o:?} leaves the world"
        );
        assert!(o.width() > 0.0 && o.height() > 0.0, "{name}: {o:?}");
    }
}

/// Free grid points (spacing `h`, offset by half of it) and how many of them the grid
/// walk from the first free point reaches (8 neighbours, each step `segment_free`).
pub fn flood(map: &Map, h: f64) -> (usize, usize) {
    let nx = (map.width() / h) as usize;
    let ny = (map.height() / h) as usize;
    let at = |i: usize, j: usize| Point::new((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
    let free: Vec<bool> = (0..nx * ny)
        .map(|k| map.point_free(at(k % nx, k / nx)))
        .collect();
    let total = free.iter().filter(|f| **f).count();
    let Some(first) = free.iter().position(|f| *f) else {
        return (0, 0);
    };
    let mut seen = vec![false; nx * ny];
    seen[first] = true;
    let mut stack = vec![first];
    let mut reached = 1;
    while let Some(k) = stack.pop() {
        let (i, j) = ((k % nx) as i64, (k / nx) as i64);
        for (di, dj) in [
            (1, 0),
            (-1, 0),
            (0, 1),
            (0, -1),
            (1, 1),
            (1, -1),
            (-1, 1),
            (-1, -1),
        ] {
            let (a, b) = (i + di, j + dj);
            if a < 0 || b < 0 || a >= nx as i64 || b >= ny as i64 {
                continue;
            }
            let n = b as usize * nx + a as usize;
            if free[n]
                && !seen[n]
                && map.segment_free(at(i as usize, j as usize), at(a as usize, b as usize))
            {
                seen[n] = true;
                reached += 1;
                stack.push(n);
            }
        }
    }
    (reached, total)
}

/// Mean of `optimal / straight line` over maps.
pub fn mean_ratio(maps: &[Generated]) -> f64 {
    maps.iter()
        .map(|g| g.optimal_length / g.map.straight_line_length())
        .sum::<f64>()
        / maps.len() as f64
}
