//! Fuzz targets of the MovingAI readers (`parse_grid_map`, `ScenarioFile::parse`) and the
//! conversion of what they accept: arbitrary bytes, and valid files with bytes changed,
//! inserted or removed. Never a panic; every error names the file and a line.
//!
//! `scripts/fuzz.sh` runs these for longer (see `tests/fuzz/harness.rs`).

use std::path::Path;

use proptest::prelude::*;
use rlpath_map::movingai::{parse_grid_map, Cell, GridMapOptions, ScenarioFile};

use crate::harness::fuzz;

const MAP: &str =
    "type octile\nheight 5\nwidth 7\nmap\n.......\n.@@.T..\n...@...\nW......\n..S..G.\n";
const SCEN: &str = "version 1\n0\tf.map\t7\t5\t0\t0\t6\t4\t7.65685425\n\
                    1\tf.map\t7\t5\t3\t1\t0\t4\t4.41421356\n";

/// Reads `bytes` as a map and as a scenario file; what parses is converted and checked.
fn check(bytes: &[u8]) -> Result<(), TestCaseError> {
    let src = String::from_utf8_lossy(bytes);
    match parse_grid_map(&src, Some(Path::new("f.map"))) {
        Err(e) => {
            prop_assert_eq!(e.file(), Some(Path::new("f.map")));
            prop_assert!(e.line().is_some(), "no line: {}", e);
        }
        Ok(grid) => {
            let rects = grid.blocked_rects();
            let area: usize = rects.iter().map(|r| r.width * r.height).sum();
            prop_assert_eq!(area, grid.width() * grid.height() - grid.passable_count());
            for r in [0.0, 0.25] {
                let options = GridMapOptions {
                    robot_radius: r,
                    ..GridMapOptions::default()
                };
                if let Ok(map) = grid.to_map(&options) {
                    prop_assert!(map.point_free(map.start()) && map.point_free(map.goal()));
                }
            }
            if let Ok(f) = ScenarioFile::parse(SCEN, Some(Path::new("f.scen"))) {
                let _ = f.check(&grid);
            }
            let _ = grid.cell_at(grid.centre(Cell::new(0, 0)));
        }
    }
    match ScenarioFile::parse(&src, Some(Path::new("f.scen"))) {
        Err(e) => {
            prop_assert_eq!(e.file(), Some(Path::new("f.scen")));
            prop_assert!(e.line().is_some(), "no line: {}", e);
        }
        Ok(f) => {
            for s in &f.scenarios {
                prop_assert!(s.optimal_length.is_finite() && s.optimal_length >= 0.0);
                prop_assert!(s.start.x < s.width && s.goal.y < s.height);
            }
            let _ = f.map_path();
        }
    }
    Ok(())
}

#[test]
fn fuzz_movingai_arbitrary_bytes() {
    fuzz(
        "movingai_arbitrary_bytes",
        2000,
        || proptest::collection::vec(any::<u8>(), 0..300),
        |bytes| check(&bytes),
    );
}

/// A valid file with a few bytes replaced, inserted or deleted (among them the characters
/// the formats care about).
fn mutated(base: &'static str) -> impl Strategy<Value = Vec<u8>> {
    let byte = prop_oneof![
        Just(b'\n'),
        Just(b'\r'),
        Just(b'\t'),
        Just(b'.'),
        Just(b'@'),
        Just(b'-'),
        Just(b'9'),
        Just(b' '),
        any::<u8>(),
    ];
    let edit = (0..base.len() + 1, 0u8..3, byte);
    proptest::collection::vec(edit, 1..6).prop_map(move |edits| {
        let mut b = base.as_bytes().to_vec();
        for (at, kind, v) in edits {
            let at = at.min(b.len());
            match kind {
                0 if at < b.len() => b[at] = v,
                1 => b.insert(at, v),
                _ if at < b.len() => {
                    b.remove(at);
                }
                _ => b.push(v),
            }
        }
        b
    })
}

#[test]
fn fuzz_movingai_mutated_map() {
    fuzz(
        "movingai_mutated_map",
        2000,
        || mutated(MAP),
        |bytes| check(&bytes),
    );
}

#[test]
fn fuzz_movingai_mutated_scen() {
    fuzz(
        "movingai_mutated_scen",
        2000,
        || mutated(SCEN),
        |bytes| check(&bytes),
    );
}
