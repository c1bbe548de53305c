//! `rlpath benchmark`'s figures through the public API, from hand-made results.

use std::path::Path;
use std::sync::Arc;

use rlpath_experiment::benchmark::{BenchEpisode, EpisodeResult, Example, MethodPath};
use rlpath_map::{load_map, Point};
use rlpath_report::figures::benchmark::{
    length_bins, write_benchmark_figures, EXAMPLE_PATHS, SPL_BY_GROUP, SUCCESS_BY_GROUP,
    SUCCESS_BY_LENGTH,
};

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

fn result(method: &str, group: &str, index: usize, success: bool) -> EpisodeResult {
    let optimal = 5.0 + 3.0 * index as f64;
    EpisodeResult {
        method: method.into(),
        group: group.into(),
        map: format!("{group}-{index}"),
        index,
        start_x: 1.0,
        start_y: 1.0,
        goal_x: 18.0,
        goal_y: 18.0,
        success,
        struck: false,
        collided: !success && index.is_multiple_of(2),
        timed_out: !success && !index.is_multiple_of(2),
        path_length: optimal * 1.2,
        path_to_region: optimal * 1.2 - 0.5,
        optimal_length: optimal,
        optimal_to_region: optimal - 0.5,
        published_length: None,
        spl: if success { 0.8 } else { 0.0 },
        steps: 20,
        seconds_per_decision: 1e-5,
    }
}

fn results() -> Vec<EpisodeResult> {
    let mut rs = Vec::new();
    for (method, every) in [("navigator", 2), ("navigator+astar", 3), ("exact", 1)] {
        for (g, group) in ["sparse", "rooms", "maze"].iter().enumerate() {
            for index in 0..6 {
                rs.push(result(
                    method,
                    group,
                    index,
                    (index + g).is_multiple_of(every),
                ));
            }
        }
    }
    rs
}

fn example() -> Example {
    let map =
        Arc::new(load_map(concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps/map1.toml")).unwrap());
    let (start, goal) = (map.start(), map.goal());
    let path = |method: &str, policy: bool, success: bool, points: Vec<Point>| MethodPath {
        method: method.into(),
        policy,
        success,
        waypoints: points,
    };
    Example {
        index: 0,
        exact: vec![start, Point::new(19.0, 1.0), goal],
        paths: vec![
            path("navigator", true, false, vec![start, Point::new(4.0, 2.0)]),
            path(
                "navigator+astar",
                true,
                true,
                vec![start, Point::new(19.0, 1.5), goal],
            ),
            path(
                "exact",
                false,
                true,
                vec![start, Point::new(19.0, 1.0), goal],
            ),
        ],
        episode: BenchEpisode {
            group: "map1".into(),
            map,
            start,
            goal,
            optimal_length: 30.0,
            published_length: None,
        },
    }
}

fn is_png(path: &Path) -> bool {
    std::fs::read(path).is_ok_and(|b| b.len() > 1000 && b[..8] == PNG_SIGNATURE)
}

#[test]
fn the_figures_are_written_as_png_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bench");
    let examples = vec![example(); 4];
    let written = write_benchmark_figures(&out, &results(), &examples).unwrap();
    assert_eq!(written.len(), 8);
    for stem in [
        SUCCESS_BY_GROUP,
        SPL_BY_GROUP,
        SUCCESS_BY_LENGTH,
        EXAMPLE_PATHS,
    ] {
        let png = out.join(format!("{stem}.png"));
        assert!(is_png(&png), "{}", png.display());
        assert!(written.contains(&png));
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{stem}");
        assert!(svg.contains("navigator+astar"), "{stem}: legend");
    }
    let bars = std::fs::read_to_string(out.join(format!("{SUCCESS_BY_GROUP}.svg"))).unwrap();
    assert!(bars.contains("rooms (n=6)") && bars.contains("success rate (%)"));
    // No examples: no example figure; the others as before.
    let out = dir.path().join("no-examples");
    let written = write_benchmark_figures(&out, &results(), &[]).unwrap();
    assert_eq!(written.len(), 6);
    assert!(!out.join(format!("{EXAMPLE_PATHS}.png")).exists());
    assert!(is_png(&out.join(format!("{SUCCESS_BY_LENGTH}.png"))));
}

#[test]
fn no_results_no_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("empty");
    assert!(write_benchmark_figures(&out, &[], &[]).unwrap().is_empty());
    assert!(!out.exists());
    // One episode of one method: one bin, one bar, still drawn.
    let one = [result("exact", "rooms", 0, true)];
    let written = write_benchmark_figures(&out, &one, &[]).unwrap();
    assert!(written.iter().all(|p| p.is_file()));
    assert_eq!(length_bins(&[4.0], 8).len(), 1);
}
