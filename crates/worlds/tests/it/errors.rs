//! Bad specs are refused with the key, file and line (or `--set`) named; impossible ones
//! are found up front or reported as exhausted tries naming the likely parameter.

use std::path::Path;

use rlpath_worlds::{Family, FamilySpec, Split, WorldsError};

fn from_toml_err(text: &str) -> WorldsError {
    FamilySpec::from_toml(text, Some(Path::new("fam.toml"))).unwrap_err()
}

#[test]
fn a_maps_table_or_a_bare_table_is_read_with_defaults() {
    let a = FamilySpec::from_toml("[maps]\nfamily = \"rooms\"\nwidth = 30\n", None).unwrap();
    let b = FamilySpec::from_toml("family = \"rooms\"\nwidth = 30.0\n", None).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.width, 30.0);
    assert_eq!(
        a,
        FamilySpec {
            width: 30.0,
            ..FamilySpec::new(Family::Rooms)
        }
        .resolved()
    );
    // The rest of a run configuration is not the spec's business.
    let c = FamilySpec::from_toml(
        "seed = 3\n[train]\nx = 1\n[maps]\nfamily = \"maze\"\n",
        None,
    );
    assert_eq!(c.unwrap().family, Family::Maze);
    // What to_toml writes reads back.
    for f in Family::ALL {
        let s = FamilySpec::new(f).resolved();
        assert_eq!(FamilySpec::from_toml(&s.to_toml(), None).unwrap(), s);
    }
}

#[test]
fn schema_errors_name_file_line_and_key() {
    let cases = [
        (
            "[maps]\nfamily = \"rooms\"\nwidht = 3\n",
            "maps.widht",
            Some(3),
            "unknown field",
        ),
        (
            "[maps]\nfamily = \"rooms\"\ndoor_width = [1, 2, 3]\n",
            "maps.door_width",
            Some(3),
            "found 3 elements, expected exactly 2",
        ),
        (
            "family = \"maze\"\nloops = [0.1]\n",
            "maps.loops",
            Some(2),
            "invalid type",
        ),
        (
            "[maps]\nfamily = \"forest\"\n",
            "maps.family",
            Some(2),
            "unknown variant",
        ),
        (
            "[maps]\nwidth = 20\n",
            "maps.family",
            None,
            "name the family",
        ),
        (
            "family = \"sparse\"\nobstacles = [3]\n",
            "maps.obstacles",
            Some(2),
            "found 1 elements, expected exactly 2",
        ),
    ];
    for (text, key, line, says) in cases {
        let e = from_toml_err(text);
        assert!(matches!(e, WorldsError::Parse { .. }), "{text}: {e}");
        assert_eq!(e.field(), Some(key), "{text}: {e}");
        assert_eq!(e.line(), line, "{text}: {e}");
        let msg = e.to_string();
        assert!(msg.starts_with("fam.toml, "), "{msg}");
        assert!(msg.contains(says), "{text}: {msg}");
    }
}

#[test]
fn impossible_parameters_are_named_with_their_line() {
    let cases = [
        (
            "family = \"crossing\"\ncircle_radius = 12\n",
            "maps.circle_radius",
            2,
            "at most 9.75",
        ),
        (
            "family = \"crossing\"\nwidth = 10\nheight = 10\nmin_distance = 9\n",
            "maps.min_distance",
            4,
            "the circle's diameter 8",
        ),
        (
            "family = \"rooms\"\ndoor_width = [0.4, 1.0]\n",
            "maps.door_width",
            2,
            "wider than the robot",
        ),
        (
            "family = \"doors\"\nrobot_radius = 0.5\n",
            "maps.door_width",
            1,
            "wider than the robot",
        ),
        (
            "family = \"rooms\"\nwidth = 10\ncolumns = [4, 6]\n",
            "maps.columns",
            3,
            "too many for a world 10 across",
        ),
        (
            "family = \"maze\"\nmin_distance = 40\n",
            "maps.min_distance",
            2,
            "diagonal",
        ),
        (
            "family = \"maze\"\ndoor_width = [1, 2]\n",
            "maps.door_width",
            2,
            "not a parameter of family `maze`",
        ),
        (
            "family = \"clutter\"\ndensity = 0.9\n",
            "maps.density",
            2,
            "at most 0.5",
        ),
        (
            "family = \"clutter\"\ndensity = 0.2\nobstacles = [3, 4]\n",
            "maps.density",
            2,
            "not both",
        ),
        (
            "family = \"maze\"\ncorridor_width = 0.4\n",
            "maps.corridor_width",
            2,
            "wider than the robot",
        ),
        (
            "family = \"sparse\"\nobstacles = [9, 3]\n",
            "maps.obstacles",
            2,
            "min <= max",
        ),
    ];
    for (text, key, line, says) in cases {
        let e = from_toml_err(text);
        assert!(matches!(e, WorldsError::InvalidAt { .. }), "{text}: {e}");
        assert_eq!(e.field(), Some(key), "{text}: {e}");
        // `robot_radius` makes the default doors too narrow: no door_width line to name.
        if key != "maps.door_width" || text.contains("door_width") {
            assert_eq!(e.line(), Some(line), "{text}: {e}");
        }
        assert!(e.to_string().contains(says), "{text}: {e}");
        assert!(e.to_string().contains(&format!("`{key}`")), "{e}");
    }
}

#[test]
fn resolve_names_the_set_or_the_file_line() {
    let dir = std::env::temp_dir().join(format!("rlpath-worlds-it-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("fam.toml");
    std::fs::write(
        &file,
        "[maps]\nfamily = \"rooms\"\nwidth = 10\ncolumns = [2, 3]\n",
    )
    .unwrap();
    let sets = |s: &[&str]| s.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let ok = FamilySpec::resolve(None, Some(&file), &sets(&["maps.height=12"])).unwrap();
    assert_eq!(
        (ok.family, ok.width, ok.height),
        (Family::Rooms, 10.0, 12.0)
    );
    let ok = FamilySpec::resolve(Some(Family::Maze), None, &sets(&["maps.loops=0.5"])).unwrap();
    assert_eq!(ok.loops, Some(0.5));
    // A --set's error names it.
    let e =
        FamilySpec::resolve(None, Some(&file), &sets(&["maps.door_width=[0.3, 1]"])).unwrap_err();
    assert_eq!(e.field(), Some("maps.door_width"));
    assert!(
        e.to_string()
            .starts_with("--set `maps.door_width=[0.3, 1]`: `maps.door_width`"),
        "{e}"
    );
    let e = FamilySpec::resolve(None, Some(&file), &sets(&["maps.door_widht=1"])).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("--set `maps.door_widht=1`, key `maps.door_widht`: unknown field"),
        "{e}"
    );
    let e = FamilySpec::resolve(None, Some(&file), &sets(&["width=3"])).unwrap_err();
    assert!(e.to_string().contains("expected `maps.KEY=VALUE`"), "{e}");
    // The file's own bad value names its line, once a --set makes it impossible.
    let e = FamilySpec::resolve(
        None,
        Some(&file),
        &sets(&["maps.wall_jitter=0.4", "maps.door_width=[1.5, 2.8]"]),
    )
    .unwrap_err();
    assert_eq!(e.field(), Some("maps.columns"), "{e}");
    assert_eq!(e.line(), Some(4), "{e}");
    // --family completes a file without one, and a family's defaults fill the rest.
    std::fs::write(&file, "width = 30\n").unwrap();
    let ok = FamilySpec::resolve(Some(Family::Doors), Some(&file), &[]).unwrap();
    assert_eq!(
        ok,
        FamilySpec {
            width: 30.0,
            ..FamilySpec::new(Family::Doors)
        }
        .resolved()
    );
    let e = FamilySpec::resolve(None, Some(&file), &[]).unwrap_err();
    assert_eq!(e.field(), Some("maps.family"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn exhausted_tries_name_the_likely_parameter() {
    // Start and goal nearly a diagonal apart among 40 blocks: hardly ever placed.
    let s = FamilySpec {
        min_distance: 26.0,
        ..FamilySpec::new(Family::Clutter)
    };
    s.validate().unwrap();
    let e = s.generate(Split::Train, 0, 0).unwrap_err();
    assert!(matches!(e, WorldsError::Exhausted { .. }), "{e}");
    assert_eq!(e.field(), Some("maps.min_distance"), "{e}");
    // Dense tiny blocks: the free space falls apart.
    let s = FamilySpec {
        density: Some(0.5),
        size: Some([0.3, 0.6]),
        width: 10.0,
        height: 10.0,
        ..FamilySpec::new(Family::Clutter)
    };
    s.validate().unwrap();
    let e = s.generate(Split::Train, 0, 0).unwrap_err();
    assert_eq!(e.field(), Some("maps.density"), "{e}");
    assert!(e.to_string().contains("no valid map in 20 layouts"), "{e}");
    // An index beyond the streams.
    let e = FamilySpec::new(Family::Rooms)
        .generate(Split::Test, 0, u64::MAX)
        .unwrap_err();
    assert!(matches!(e, WorldsError::IndexTooLarge { .. }), "{e}");
    // generate validates first.
    let bad = FamilySpec {
        door_width: Some([0.2, 0.3]),
        ..FamilySpec::new(Family::Rooms)
    };
    assert_eq!(
        bad.generate(Split::Train, 0, 0).unwrap_err().field(),
        Some("maps.door_width")
    );
}
