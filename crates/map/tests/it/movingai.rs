//! MovingAI `.map` and `.scen` files: every bad file is an error naming the file, line and
//! column (and field); the conversion to a map covers exactly the blocked cells; `load_map`
//! reads a `.map` path as a usable map.

use std::path::{Path, PathBuf};

use rlpath_map::movingai::{
    load_grid_map, load_scenarios, load_scenarios_with_map, parse_grid_map, Cell, CellRect,
    GridMap, GridMapOptions, ScenarioFile,
};
use rlpath_map::{load_map, Error, ErrorKind, Map, Point};

/// The shared benchmarks (see its SOURCES.md); tests that need them fail without them.
fn bench_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/movingai");
    assert!(
        dir.is_dir(),
        "the MovingAI benchmarks are missing: {} does not exist (see \
         shared/benchmarks/movingai/SOURCES.md)",
        dir.display()
    );
    dir
}

/// A scratch directory for files these tests write, unique to the test.
fn scratch(test: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("rlpath-map-movingai-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir
}

/// A small map written for these tests (not one of the benchmarks):
///
/// ```text
/// ......   row 0
/// .@@...   row 1
/// .@@.T.   row 2
/// ......   row 3
/// ```
const SMALL: &str = "type octile\nheight 4\nwidth 6\nmap\n......\n.@@...\n.@@.T.\n......\n";

fn small() -> GridMap {
    parse_grid_map(SMALL, Some(Path::new("small.map"))).expect("the small map parses")
}

/// `e` names `file`, `line` and `column` and says `what`, in its message too.
fn assert_at(e: &Error, file: &str, line: usize, column: usize, what: &str) {
    let text = e.to_string();
    assert_eq!(e.file(), Some(Path::new(file)), "{text}");
    assert_eq!(e.line(), Some(line), "{text}");
    assert_eq!(e.column(), Some(column), "{text}");
    assert!(
        text.starts_with(&format!("{file}, line {line}, column {column}")),
        "{text}"
    );
    assert!(text.contains(what), "{text:?} should say {what:?}");
}

#[test]
fn a_good_map_parses_with_lf_or_crlf() {
    let g = small();
    assert_eq!((g.name(), g.width(), g.height()), ("small", 6, 4));
    assert!(g.passable(Cell::new(0, 0)));
    assert!(!g.passable(Cell::new(1, 1)));
    assert_eq!(g.terrain(Cell::new(4, 2)), Some('T'));
    assert!(!g.passable(Cell::new(4, 2)));
    assert!(!g.passable(Cell::new(6, 0)), "outside the grid");
    assert_eq!(g.passable_count(), 24 - 5);
    let crlf = SMALL.replace('\n', "\r\n");
    assert_eq!(
        parse_grid_map(&crlf, Some(Path::new("small.map"))).unwrap(),
        g
    );
    // Width before height, no final newline, trailing empty lines: the same grid.
    let swapped = SMALL.replace("height 4\nwidth 6", "width 6\nheight 4");
    assert_eq!(
        parse_grid_map(swapped.trim_end(), Some(Path::new("small.map"))).unwrap(),
        g
    );
    let trailing = format!("{SMALL}\n\n");
    assert_eq!(
        parse_grid_map(&trailing, Some(Path::new("small.map"))).unwrap(),
        g
    );
    // Every terrain character.
    let all = "type octile\nheight 1\nwidth 7\nmap\n.GS@OTW\n";
    let g = parse_grid_map(all, None).unwrap();
    let passable: Vec<bool> = (0..7).map(|x| g.passable(Cell::new(x, 0))).collect();
    assert_eq!(passable, [true, true, true, false, false, false, false]);
}

#[test]
fn bad_maps_are_errors_naming_file_line_and_column() {
    let cases: &[(&str, usize, usize, &str)] = &[
        (
            "type tile\nheight 4\nwidth 6\nmap\n",
            1,
            1,
            "expected the line `type octile`",
        ),
        ("", 1, 1, "found an empty line or the end of the file"),
        (
            "type octile\nheight four\nwidth 6\nmap\n",
            2,
            8,
            "a positive whole number",
        ),
        (
            "type octile\nheight 0\nwidth 6\nmap\n",
            2,
            8,
            "a positive whole number",
        ),
        (
            "type octile\nheight 4\nheight 6\nmap\n",
            3,
            1,
            "`height H` or `width W`",
        ),
        (
            "type octile\nheight 4\nwidth 6\nmaps\n",
            4,
            1,
            "expected the line `map`",
        ),
        (
            "type octile\nheight 4\nwidth 6\n",
            4,
            1,
            "expected the line `map`",
        ),
    ];
    for &(src, line, column, what) in cases {
        let e = parse_grid_map(src, Some(Path::new("bad.map"))).unwrap_err();
        assert!(matches!(
            e.kind(),
            ErrorKind::Header { .. } | ErrorKind::BadNumber { .. }
        ));
        assert_at(&e, "bad.map", line, column, what);
    }
    let body = |rows: &str| format!("type octile\nheight 4\nwidth 6\nmap\n{rows}");
    let e = parse_grid_map(&body("......\n.@@..\n"), Some(Path::new("short.map"))).unwrap_err();
    assert!(matches!(
        e.kind(),
        ErrorKind::RowLength {
            expected: 6,
            found: 5
        }
    ));
    assert_at(
        &e,
        "short.map",
        6,
        6,
        "expected a row of 6 characters (the map's width), found 5",
    );
    let e = parse_grid_map(&body("......\n.@@....\n"), Some(Path::new("long.map"))).unwrap_err();
    assert!(matches!(
        e.kind(),
        ErrorKind::RowLength {
            expected: 6,
            found: 7
        }
    ));
    assert_at(&e, "long.map", 6, 7, "found 7");
    let e = parse_grid_map(&body("......\n.@x...\n"), Some(Path::new("char.map"))).unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::UnknownCell { found: 'x' }));
    assert_at(&e, "char.map", 6, 3, "unknown map character 'x'");
    let e = parse_grid_map(&body("......\n......\n"), Some(Path::new("few.map"))).unwrap_err();
    assert!(matches!(
        e.kind(),
        ErrorKind::RowCount {
            expected: 4,
            found: 2
        }
    ));
    assert_at(
        &e,
        "few.map",
        7,
        1,
        "expected 4 grid rows (the map's height), found 2",
    );
    let five = body("......\n......\n......\n......\n......\n");
    let e = parse_grid_map(&five, Some(Path::new("many.map"))).unwrap_err();
    assert!(matches!(
        e.kind(),
        ErrorKind::RowCount {
            expected: 4,
            found: 5
        }
    ));
    assert_at(&e, "many.map", 9, 1, "found 5");
}

#[test]
fn a_missing_map_file_is_an_io_error_naming_it() {
    let e = load_grid_map("/nonexistent/x.map").unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::Io(_)));
    assert!(
        e.to_string()
            .starts_with("/nonexistent/x.map: cannot read the map file"),
        "{e}"
    );
    let e = load_map("/nonexistent/x.map").unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::Io(_)));
}

/// A scenario file's text on the small map, its rows given without the header.
fn scen(rows: &[&str]) -> String {
    let mut s = String::from("version 1\n");
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    s
}

const ROW: &str = "0\tsmall.map\t6\t4\t0\t0\t5\t3\t5.82842712";

#[test]
fn a_good_scenario_file_parses() {
    let src = scen(&[ROW, "", "1\tmaps/small.map\t6\t4\t3\t1\t0\t3\t3.82842712"]);
    let f = ScenarioFile::parse(&src, Some(Path::new("dir/small.scen"))).unwrap();
    assert_eq!(f.scenarios.len(), 2);
    let s = &f.scenarios[1];
    assert_eq!((s.line, s.bucket, s.map.as_str()), (4, 1, "maps/small.map"));
    assert_eq!((s.start, s.goal), (Cell::new(3, 1), Cell::new(0, 3)));
    assert_eq!(s.optimal_length, 3.82842712);
    assert_eq!(f.map_name(), Some("small.map"));
    assert_eq!(f.map_path().unwrap(), Path::new("dir/small.map"));
    f.check(&small()).unwrap();
    let v10 = src.replace("version 1\n", "version 1.0\r\n");
    assert_eq!(ScenarioFile::parse(&v10, None).unwrap().scenarios.len(), 2);
}

#[test]
fn bad_scenario_files_are_errors_naming_file_line_column_and_field() {
    let file = Some(Path::new("bad.scen"));
    let e = ScenarioFile::parse("version 2\n", file).unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::Header { .. }));
    assert_at(
        &e,
        "bad.scen",
        1,
        1,
        "expected the line `version 1` (or `version 1.0`), found \"version 2\"",
    );
    let e = ScenarioFile::parse(&scen(&[ROW, "0\tsmall.map\t6\t4\t0\t0\t5"]), file).unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::FieldCount { found: 7 }));
    assert_at(&e, "bad.scen", 3, 22, "expected 9 tab-separated fields");
    // (field, replacement row, column, message)
    let cases: &[(&str, &str, usize, &str)] = &[
        (
            "bucket",
            "x\tsmall.map\t6\t4\t0\t0\t5\t3\t5.8",
            1,
            "expected a whole number, found \"x\"",
        ),
        (
            "map width",
            "0\tsmall.map\t0\t4\t0\t0\t5\t3\t5.8",
            13,
            "a positive whole number",
        ),
        (
            "start x",
            "0\tsmall.map\t6\t4\t6\t0\t5\t3\t5.8",
            17,
            "cell (6, 0) is outside the 6 x 4 grid",
        ),
        (
            "goal y",
            "0\tsmall.map\t6\t4\t0\t0\t5\t4\t5.8",
            23,
            "cell (5, 4) is outside the 6 x 4 grid",
        ),
        (
            "start y",
            "0\tsmall.map\t6\t4\t0\t-1\t5\t3\t5.8",
            19,
            "expected a whole number, found \"-1\"",
        ),
        (
            "optimal length",
            "0\tsmall.map\t6\t4\t0\t0\t5\t3\tinf",
            25,
            "expected a finite number, found inf",
        ),
        (
            "optimal length",
            "0\tsmall.map\t6\t4\t0\t0\t5\t3\tNaN",
            25,
            "expected a finite number",
        ),
        (
            "optimal length",
            "0\tsmall.map\t6\t4\t0\t0\t5\t3\t-2",
            25,
            "a non-negative optimal length",
        ),
        (
            "optimal length",
            "0\tsmall.map\t6\t4\t0\t0\t5\t3\tfive",
            25,
            "expected a number",
        ),
        (
            "map",
            "0\tother.map\t6\t4\t0\t0\t5\t3\t5.8",
            3,
            "names the map \"other.map\", but the file's first row (line 2) names \"small.map\"",
        ),
    ];
    for &(field, row, column, what) in cases {
        let e = ScenarioFile::parse(&scen(&[ROW, row]), file).unwrap_err();
        assert_eq!(e.field(), Some(field), "{e}");
        assert_at(&e, "bad.scen", 3, column, what);
    }
}

#[test]
fn scenario_rows_are_checked_against_their_map() {
    let map = small();
    let file = Some(Path::new("rows.scen"));
    // Start on the blocked (1, 1).
    let f =
        ScenarioFile::parse(&scen(&[ROW, "0\tsmall.map\t6\t4\t1\t1\t5\t3\t5.8"]), file).unwrap();
    let e = f.check(&map).unwrap_err();
    assert!(matches!(
        e.kind(),
        ErrorKind::CellBlocked {
            x: 1,
            y: 1,
            found: '@'
        }
    ));
    assert_eq!(e.field(), Some("start x"));
    assert_at(&e, "rows.scen", 3, 17, "cell (1, 1) is blocked ('@')");
    // Goal on the tree (4, 2).
    let f = ScenarioFile::parse(&scen(&["0\tsmall.map\t6\t4\t0\t0\t4\t2\t4.8"]), file).unwrap();
    let e = f.check(&map).unwrap_err();
    assert_eq!(e.field(), Some("goal x"));
    assert_at(&e, "rows.scen", 2, 21, "blocked ('T')");
    // Another size than the map's.
    let f = ScenarioFile::parse(&scen(&["0\tsmall.map\t7\t4\t0\t0\t4\t2\t4.8"]), file).unwrap();
    let e = f.check(&map).unwrap_err();
    assert_eq!(e.field(), Some("map width"));
    assert_at(
        &e,
        "rows.scen",
        2,
        13,
        "the row says the map is 7 x 4, but small is 6 x 4",
    );
    // Another map than the one given.
    let f = ScenarioFile::parse(&scen(&[ROW]), file).unwrap();
    let e = f.check_map_name(Path::new("maps/other.map")).unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::OtherMap { .. }));
    assert_at(&e, "rows.scen", 2, 3, "the map given is maps/other.map");
    f.check_map_name(Path::new("elsewhere/small.map")).unwrap();
    // No rows: no map.
    let f = ScenarioFile::parse("version 1\n", file).unwrap();
    assert!(matches!(
        f.map_path().unwrap_err().kind(),
        ErrorKind::NoScenarios
    ));
}

#[test]
fn scenario_files_find_their_map_beside_them() {
    let dir = scratch("beside");
    std::fs::write(dir.join("small.map"), SMALL).unwrap();
    let path = dir.join("small.map.scen");
    std::fs::write(
        &path,
        scen(&[ROW, "1\tsome/dir/small.map\t6\t4\t3\t1\t0\t3\t3.8"]),
    )
    .unwrap();
    let (f, map) = load_scenarios(&path).unwrap();
    assert_eq!((f.scenarios.len(), map.name()), (2, "small"));
    let (_, map) = load_scenarios_with_map(&path, dir.join("small.map")).unwrap();
    assert_eq!(map, small());
    std::fs::write(dir.join("other.map"), SMALL).unwrap();
    let e = load_scenarios_with_map(&path, dir.join("other.map")).unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::OtherMap { .. }), "{e}");
    assert_eq!(e.file(), Some(path.as_path()));
    // A row out of the map's bounds is found against the map.
    std::fs::write(&path, scen(&["0\tsmall.map\t6\t4\t0\t0\t2\t2\t1.0"])).unwrap();
    let e = load_scenarios(&path).unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::CellBlocked { .. }), "{e}");
    assert_eq!((e.file(), e.line()), (Some(path.as_path()), Some(2)));
    std::fs::remove_dir_all(&dir).ok();
}

/// Checks that `rects` (world rectangles) cover exactly the blocked cells: every blocked
/// cell's centre is strictly inside one, every passable cell's centre inside none.
fn assert_covers_exactly(grid: &GridMap, map: &Map) {
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            let cell = Cell::new(x, y);
            let c = grid.centre(cell);
            let inside = map.obstacles().iter().any(|r| r.contains_open(c));
            assert_eq!(
                inside,
                !grid.passable(cell),
                "{}: cell {cell:?}",
                grid.name()
            );
        }
    }
}

/// The blocked cells' area equals the rectangles' area: with exact coverage of centres,
/// disjoint rectangles.
fn assert_disjoint(grid: &GridMap, rects: &[CellRect]) {
    let area: usize = rects.iter().map(|r| r.width * r.height).sum();
    let blocked = grid.width() * grid.height() - grid.passable_count();
    assert_eq!(area, blocked, "{}", grid.name());
}

#[test]
fn conversion_covers_the_blocked_cells_exactly_on_every_shared_map() {
    let mut maps: Vec<PathBuf> = std::fs::read_dir(bench_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "map"))
        .collect();
    maps.sort();
    assert_eq!(maps.len(), 9);
    for path in maps {
        let grid = load_grid_map(&path).unwrap();
        let rects = grid.blocked_rects();
        assert_disjoint(&grid, &rects);
        let map = grid.to_map(&GridMapOptions::default()).unwrap();
        assert_eq!(map.obstacles().len(), rects.len());
        assert_covers_exactly(&grid, &map);
        let point = GridMapOptions {
            robot_radius: 0.0,
            ..GridMapOptions::default()
        };
        let seam_free = grid.to_map(&point).unwrap();
        assert_covers_exactly(&grid, &seam_free);
        println!(
            "{}: {} x {}, {} blocked cells, {} rectangles ({} seam-free, for radius 0)",
            grid.name(),
            grid.width(),
            grid.height(),
            grid.width() * grid.height() - grid.passable_count(),
            rects.len(),
            seam_free.obstacles().len()
        );
    }
}

#[test]
fn seam_free_rectangles_hold_every_pair_of_side_by_side_blocked_cells() {
    let g = load_grid_map(bench_dir().join("room-32-32-4.map")).unwrap();
    let rects = g.seam_free_rects();
    for y in 0..g.height() {
        for x in 0..g.width() {
            let a = Cell::new(x, y);
            for b in [Cell::new(x + 1, y), Cell::new(x, y + 1)] {
                let both_blocked = g.terrain(b).is_some() && !g.passable(a) && !g.passable(b);
                if both_blocked {
                    assert!(
                        rects.iter().any(|r| r.contains(a) && r.contains(b)),
                        "{a:?} {b:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn cells_and_world_points() {
    let g = small();
    assert_eq!(g.centre(Cell::new(0, 0)), Point::new(0.5, 3.5));
    assert_eq!(g.centre(Cell::new(5, 3)), Point::new(5.5, 0.5));
    for i in 0..24 {
        let c = g.cell(i);
        assert_eq!(g.cell_at(g.centre(c)), Some(c));
    }
    assert_eq!(g.cell_at(Point::new(6.0, 1.0)), None);
    assert_eq!(g.cell_at(Point::new(1.0, -0.1)), None);
    assert_eq!(g.cell_at(Point::new(f64::NAN, 1.0)), None);
    // Cell (1, 1) is the world square [1, 2] x [2, 3].
    let r = g.world_rect(CellRect {
        x: 1,
        y: 1,
        width: 1,
        height: 1,
    });
    assert_eq!((r.min, r.max), (Point::new(1.0, 2.0), Point::new(2.0, 3.0)));
}

#[test]
fn default_start_and_goal_follow_the_documented_rule() {
    // Two components: {(0,0)} alone, and the 2 x 3 block on the right, the larger.
    let g = GridMap::from_fn("two", 4, 3, |c| c == Cell::new(0, 0) || c.x >= 2);
    let (start, goal) = g.default_start_goal().unwrap();
    assert_eq!(
        start,
        Cell::new(2, 0),
        "the first cell of the largest component"
    );
    assert_eq!(
        goal,
        Cell::new(3, 2),
        "the farthest from it in 4-connected steps"
    );
    let (start, goal) = small().default_start_goal().unwrap();
    assert_eq!((start, goal), (Cell::new(0, 0), Cell::new(5, 3)));
    // Ties: the first in reading order.
    let g = GridMap::from_fn("ring", 3, 3, |c| c != Cell::new(1, 1));
    assert_eq!(
        g.default_start_goal().unwrap(),
        (Cell::new(0, 0), Cell::new(2, 2))
    );
    let lonely = GridMap::from_fn("lonely", 3, 1, |c| c.x == 1);
    assert!(matches!(
        lonely.default_start_goal().unwrap_err().kind(),
        ErrorKind::NoStartGoal
    ));
}

#[test]
fn start_and_goal_can_be_given_as_cells_or_points() {
    let g = small();
    let options = GridMapOptions {
        start: Some(Cell::new(3, 1)),
        ..GridMapOptions::default()
    };
    let map = g.to_map(&options).unwrap();
    assert_eq!(map.start(), g.centre(Cell::new(3, 1)));
    // 6 steps round either end of the block.
    assert_eq!(
        map.goal(),
        g.centre(Cell::new(0, 2)),
        "the farthest from the start given"
    );
    let blocked = GridMapOptions {
        goal: Some(Cell::new(2, 2)),
        ..GridMapOptions::default()
    };
    let e = g.to_map(&blocked).unwrap_err();
    assert_eq!(e.field(), Some("goal"));
    assert!(matches!(
        e.kind(),
        ErrorKind::CellBlocked { x: 2, y: 2, .. }
    ));
    let moved = map
        .with_start_goal(Point::new(5.5, 3.5), Point::new(0.5, 0.5))
        .unwrap();
    assert_eq!(
        (moved.start(), moved.goal()),
        (Point::new(5.5, 3.5), Point::new(0.5, 0.5))
    );
    assert_eq!(moved.obstacles(), map.obstacles());
    let e = map
        .with_start_goal(Point::new(1.5, 2.5), Point::new(0.5, 0.5))
        .unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::InsideObstacle { .. }), "{e}");
    assert_eq!(e.field(), Some("start"));
}

#[test]
fn load_map_reads_a_dot_map_path_as_a_movingai_grid() {
    let path = bench_dir().join("den312d.map");
    let map = load_map(&path).unwrap();
    assert_eq!(map.name(), "den312d");
    assert_eq!((map.width(), map.height()), (65.0, 81.0));
    assert_eq!((map.robot_radius(), map.goal_tolerance()), (0.25, 0.5));
    assert_eq!(map.source(), Some(path.as_path()));
    let grid = load_grid_map(&path).unwrap();
    let (start, goal) = grid.default_start_goal().unwrap();
    assert_eq!(
        (map.start(), map.goal()),
        (grid.centre(start), grid.centre(goal))
    );
    assert!(map.point_free(map.start()) && map.point_free(map.goal()));
    assert_eq!(map.obstacles().len(), grid.blocked_rects().len());
    // Any case of the extension; a bad .map names its file.
    let dir = scratch("load");
    let upper = dir.join("SMALL.MAP");
    std::fs::write(&upper, SMALL).unwrap();
    assert_eq!(load_map(&upper).unwrap().name(), "SMALL");
    let bad = dir.join("bad.map");
    std::fs::write(&bad, SMALL.replace(".@@.T.", ".@@.X.")).unwrap();
    let e = load_map(&bad).unwrap_err();
    assert_eq!(
        (e.file(), e.line(), e.column()),
        (Some(bad.as_path()), Some(7), Some(5))
    );
    let lonely = dir.join("lonely.map");
    std::fs::write(&lonely, "type octile\nheight 1\nwidth 3\nmap\n@.@\n").unwrap();
    let e = load_map(&lonely).unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::NoStartGoal));
    assert!(
        e.to_string()
            .starts_with(&format!("{}: ", lonely.display())),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
