//! Fuzz targets of the map parser and validation (`parse_map`, then the reachability
//! check `rlpath check-map` and every command run): arbitrary bytes, TOML-like text, and
//! structurally valid documents with wrong, extreme, missing or extra fields. Never a
//! panic; every error names the file, and the line or field when it is about one.
//!
//! `scripts/fuzz.sh` runs these for longer (see `tests/fuzz/harness.rs`).

use std::path::Path;

use proptest::prelude::*;
use rlpath_map::parse_map;
use rlpath_planners::validate_reachable;

use crate::harness::fuzz;

const FILE: &str = "fuzz_map.toml";

/// Parses and, when it parses, validates `src`: the property every target checks.
fn check(src: &str) -> Result<(), TestCaseError> {
    match parse_map(src, Some(Path::new(FILE))) {
        Err(e) => {
            let text = e.to_string();
            prop_assert!(text.contains(FILE), "error without the file: {text}");
        }
        Ok(map) => {
            if let Ok(plan) = validate_reachable(&map) {
                let direct = map.start().dist(map.goal());
                prop_assert!(plan.length.is_finite() && plan.length >= direct - 1e-9);
            }
        }
    }
    Ok(())
}

#[test]
fn fuzz_map_arbitrary_bytes() {
    fuzz(
        "map_arbitrary_bytes",
        2000,
        || proptest::collection::vec(any::<u8>(), 0..600),
        |bytes| check(&String::from_utf8_lossy(&bytes)),
    );
}

#[test]
fn fuzz_map_toml_like_text() {
    fuzz(
        "map_toml_like_text",
        1000,
        || {
            "([a-z_]{1,14} ?= ?(-?[0-9.e]{1,8}|\\[[-0-9., ]{0,12}\\]|\"[a-z]{0,6}\"|nan|inf|\\{ ?\\})?\n|\\[\\[obstacles\\]\\]\n|[\\[\\]{}=\",.#\n ]){0,30}"
        },
        |s| check(&s),
    );
}

/// A number as TOML writes it, including the extremes.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-5.0f64..25.0).prop_map(|v| format!("{v:?}")),
        1 => Just("nan".to_string()),
        1 => Just("inf".to_string()),
        1 => Just("-inf".to_string()),
        1 => Just("0.0".to_string()),
        1 => Just("-0.0".to_string()),
        1 => Just("1e308".to_string()),
        1 => Just("5e-324".to_string()),
        1 => Just("9223372036854775807".to_string()),
        1 => (-100i64..100).prop_map(|v| v.to_string()),
    ]
}

/// Any value: a number, a point, or something of the wrong type.
fn value() -> impl Strategy<Value = String> {
    let point = (number(), number()).prop_map(|(a, b)| format!("[{a}, {b}]"));
    prop_oneof![
        3 => point,
        2 => number(),
        1 => Just("[]".to_string()),
        1 => number().prop_map(|a| format!("[{a}]")),
        1 => (number(), number(), number()).prop_map(|(a, b, c)| format!("[{a}, {b}, {c}]")),
        1 => "[a-z]{0,8}".prop_map(|s| format!("\"{s}\"")),
        1 => Just("true".to_string()),
        1 => Just("{ x = 1 }".to_string()),
        1 => Just("[[1.0, 2.0], [3.0, 4.0]]".to_string()),
        1 => Just("1979-05-27".to_string()),
    ]
}

/// A field line: omitted, as expected, or wrong.
fn field(name: &'static str, good: impl Strategy<Value = String>) -> impl Strategy<Value = String> {
    prop_oneof![
        1 => Just(String::new()),
        3 => good.prop_map(move |v| format!("{name} = {v}\n")),
        2 => value().prop_map(move |v| format!("{name} = {v}\n")),
    ]
}

fn good_point() -> impl Strategy<Value = String> {
    (0.0f64..20.0, 0.0f64..20.0).prop_map(|(x, y)| format!("[{x:?}, {y:?}]"))
}

fn obstacle() -> impl Strategy<Value = String> {
    (
        field("min", good_point()),
        field("max", good_point()),
        prop_oneof![5 => Just(String::new()), 1 => value().prop_map(|v| format!("colour = {v}\n"))],
    )
        .prop_map(|(a, b, c)| format!("\n[[obstacles]]\n{a}{b}{c}"))
}

/// A map document whose every field may be missing, wrong, extreme or extra.
fn document() -> impl Strategy<Value = String> {
    (
        (
            field("name", "[a-z0-9_]{0,10}".prop_map(|s| format!("\"{s}\""))),
            field("width", number()),
            field("height", number()),
            field("robot_radius", (0.0f64..2.0).prop_map(|v| format!("{v:?}"))),
            field(
                "goal_tolerance",
                (0.0f64..2.0).prop_map(|v| format!("{v:?}")),
            ),
        ),
        field("start", good_point()),
        field("goal", good_point()),
        prop_oneof![6 => Just(String::new()), 1 => value().prop_map(|v| format!("speed = {v}\n"))],
        proptest::collection::vec(obstacle(), 0..5),
        prop_oneof![8 => Just(String::new()), 1 => Just("obstacles = 3\n".to_string())],
    )
        .prop_map(|((n, w, h, r, t), s, g, extra, obs, bad_obs)| {
            format!("{n}{w}{h}{r}{t}{s}{g}{extra}{bad_obs}{}", obs.concat())
        })
}

#[test]
fn fuzz_map_structurally_valid_but_wrong_documents() {
    fuzz("map_structurally_valid_but_wrong", 1000, document, |doc| {
        check(&doc)
    });
}

#[test]
fn every_bad_map_error_names_the_line_of_its_field() {
    // A field-level error in a document written one field per line points at that line.
    let src = "width = 10.0\nheight = -3.0\nstart = [1.0, 1.0]\ngoal = [5.0, 5.0]\n";
    let e = parse_map(src, Some(Path::new(FILE))).expect_err("negative height");
    let text = e.to_string();
    assert!(text.contains(FILE) && text.contains("line 2"), "{text}");
}
