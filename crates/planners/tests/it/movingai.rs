//! The MovingAI grid benchmarks in `shared/benchmarks/movingai/` (9 maps, 11 scenario
//! files, 7,151 rows; see its SOURCES.md): every row's published optimal length is
//! re-solved on the grid, and the exact planner on the converted map never needs more.
//!
//! - **Grid optimum, every row**: [`OctileSearch::shortest`] (jump point search, 8-connected,
//!   diagonal sqrt(2), no corner cutting) equals the published length to 1e-4.
//! - **Exact planner, a subset**: on the map converted with robot radius 0 and with 0.25,
//!   the [`VisibilityGraph`] path from the start cell's centre to the goal cell's centre
//!   is collision-free and never longer than the grid optimum (+1e-9; the published
//!   lengths are rounded to 7 or 8 decimals, so the row's optimum is re-solved exactly,
//!   and it matches the published one to 1e-4): every grid path is a path of the
//!   converted map at either radius. The subset, which keeps the test to a few seconds in
//!   the dev profile, is every 10th row of every file (rows 0, 10, 20, ... in file order,
//!   719 rows) at each radius.
//! - **The graph is the exact planner**: on the first row of every file (and every 100th
//!   of den312d), [`exact_shortest_path`] on the map with that start and goal has the
//!   graph's length.

use rlpath_map::movingai::{load_scenarios, GridMap, GridMapOptions};
use rlpath_map::Map;
use rlpath_planners::{exact_shortest_path, OctileSearch, VisibilityGraph};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The total number of scenario rows in the shared benchmarks (SOURCES.md).
const ROWS: usize = 7_151;
/// The robot radii the exact planner is checked at, each on every so many rows of each
/// file.
const EXACT_EVERY: [(f64, usize); 2] = [(0.0, 10), (0.25, 10)];

fn bench_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/movingai")
}

/// Every `.scen` file of the benchmarks, sorted; fails when the directory is missing.
fn scenario_files() -> Vec<PathBuf> {
    let dir = bench_dir();
    let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| {
        panic!(
            "the MovingAI benchmarks are missing: cannot read {} ({e}); this test needs \
             shared/benchmarks/movingai/ beside the workspace (see its SOURCES.md)",
            dir.display()
        )
    });
    let mut files: Vec<PathBuf> = entries
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "scen"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 11, "scenario files in {}", dir.display());
    files
}

fn converted(grid: &GridMap, robot_radius: f64) -> Map {
    let options = GridMapOptions {
        robot_radius,
        ..GridMapOptions::default()
    };
    grid.to_map(&options).expect("the grid converts")
}

#[test]
fn movingai_grid_optimum_matches_every_published_row() {
    let t0 = Instant::now();
    let mut rows = 0;
    for path in scenario_files() {
        let (file, grid) = load_scenarios(&path).unwrap_or_else(|e| panic!("{e}"));
        let mut search = OctileSearch::new(&grid);
        let mut worst: f64 = 0.0;
        for s in &file.scenarios {
            let found = search
                .shortest(s.start, s.goal)
                .unwrap_or_else(|| panic!("{}, line {}: no grid path", path.display(), s.line));
            let diff = (found.length - s.optimal_length).abs();
            assert!(
                diff <= 1e-4,
                "{}, line {}: grid optimum {} but published {}",
                path.display(),
                s.line,
                found.length,
                s.optimal_length
            );
            worst = worst.max(diff);
            rows += 1;
        }
        let name = path.file_name().unwrap_or_default().to_string_lossy();
        println!(
            "{name}: {} rows, largest |grid - published| {worst:.2e}",
            file.scenarios.len()
        );
    }
    assert_eq!(rows, ROWS, "scenario rows in {}", bench_dir().display());
    println!("{rows} rows in {:.2} s", t0.elapsed().as_secs_f64());
}

#[test]
fn movingai_exact_planner_never_exceeds_the_published_optimum() {
    let t0 = Instant::now();
    let mut checked = [0usize; 2];
    for path in scenario_files() {
        let (file, grid) = load_scenarios(&path).unwrap_or_else(|e| panic!("{e}"));
        let name = path.file_name().unwrap_or_default().to_string_lossy();
        let mut search = OctileSearch::new(&grid);
        for (r, (radius, every)) in EXACT_EVERY.into_iter().enumerate() {
            let map = converted(&grid, radius);
            let graph = VisibilityGraph::new(&map);
            let mut least_ratio = f64::INFINITY;
            for s in file.scenarios.iter().step_by(every) {
                let optimum = search
                    .shortest(s.start, s.goal)
                    .expect("a grid path")
                    .length;
                assert!((optimum - s.optimal_length).abs() <= 1e-4);
                let (a, b) = (grid.centre(s.start), grid.centre(s.goal));
                let plan = graph
                    .shortest(a, b)
                    .unwrap_or_else(|e| panic!("{name}, line {}, radius {radius}: {e}", s.line));
                assert!(
                    plan.length <= optimum + 1e-9,
                    "{name}, line {}, radius {radius}: exact {} exceeds the grid optimum {} \
                     (published {})",
                    s.line,
                    plan.length,
                    optimum,
                    s.optimal_length
                );
                let ends = plan.waypoints.first() == Some(&a) && plan.waypoints.last() == Some(&b);
                let free = plan
                    .waypoints
                    .windows(2)
                    .all(|w| map.segment_free(w[0], w[1]));
                assert!(
                    ends && free,
                    "{name}, line {}: {:?}",
                    s.line,
                    plan.waypoints
                );
                least_ratio = least_ratio.min(plan.length / optimum);
                checked[r] += 1;
            }
            println!(
                "{name}, radius {radius}: {} corners, exact / grid optimum >= {least_ratio:.4}",
                graph.corner_count()
            );
        }
    }
    for (r, (radius, every)) in EXACT_EVERY.into_iter().enumerate() {
        assert!(checked[r] >= ROWS / every, "radius {radius}: {checked:?}");
        println!("radius {radius}: {} rows", checked[r]);
    }
    println!("in {:.2} s", t0.elapsed().as_secs_f64());
}

#[test]
fn movingai_visibility_graph_is_the_exact_planner() {
    for path in scenario_files() {
        let (file, grid) = load_scenarios(&path).unwrap_or_else(|e| panic!("{e}"));
        let every = if grid.name() == "den312d" {
            100
        } else {
            usize::MAX
        };
        for radius in [0.0, 0.25] {
            let map = converted(&grid, radius);
            let graph = VisibilityGraph::new(&map);
            for s in file.scenarios.iter().step_by(every) {
                let (a, b) = (grid.centre(s.start), grid.centre(s.goal));
                let moved = map.with_start_goal(a, b).expect("start and goal are free");
                let exact = exact_shortest_path(&moved).expect("a path");
                let ours = graph.shortest(a, b).expect("a path");
                assert!(
                    (exact.length - ours.length).abs() <= 1e-9,
                    "{}, line {}, radius {radius}: exact_shortest_path {} but the graph {}",
                    path.display(),
                    s.line,
                    exact.length,
                    ours.length
                );
            }
        }
    }
}
