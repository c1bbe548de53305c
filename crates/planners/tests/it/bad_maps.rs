//! Every bad map in `tests/maps/bad/` is rejected with the error its first line expects:
//! `# expect: field=F line=L message=M` (`none` for "not given").
//! A new bad map file is a new test case; nothing here needs to change.

use std::path::{Path, PathBuf};

use rlpath_planners::load_validated_map;

fn bad_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/maps/bad")
}

struct Expect {
    field: Option<String>,
    line: Option<usize>,
    message: String,
}

fn expectation(src: &str, file: &Path) -> Expect {
    let head = src
        .lines()
        .next()
        .and_then(|l| l.strip_prefix("# expect: "))
        .unwrap_or_else(|| panic!("{} has no `# expect:` first line", file.display()));
    let rest = head.strip_prefix("field=").expect("field= first");
    let (field, rest) = rest.split_once(" line=").expect("line= second");
    let (line, message) = rest.split_once(" message=").expect("message= third");
    Expect {
        field: (field != "none").then(|| field.to_string()),
        line: (line != "none").then(|| line.parse().expect("line number")),
        message: message.to_string(),
    }
}

#[test]
fn every_bad_map_is_rejected_with_file_field_and_line() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(bad_dir())
        .expect("tests/maps/bad exists")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 20, "found only {} bad maps", files.len());
    for file in files {
        let src = std::fs::read_to_string(&file).expect("readable");
        let want = expectation(&src, &file);
        let err = match load_validated_map(&file) {
            Ok(_) => panic!("{} was accepted", file.display()),
            Err(e) => e,
        };
        let text = err.to_string();
        assert_eq!(
            err.field(),
            want.field.as_deref(),
            "{}: {text}",
            file.display()
        );
        // The line of the problem, offset by the `# expect` line the file starts with.
        assert_eq!(
            err.line(),
            want.line.map(|l| l + 1),
            "{}: {text}",
            file.display()
        );
        assert!(
            text.contains(&want.message),
            "{}: `{text}` lacks `{}`",
            file.display(),
            want.message
        );
        assert!(
            text.starts_with(&file.display().to_string()),
            "{}: error does not name the file: {text}",
            file.display()
        );
    }
}

#[test]
fn bundled_maps_are_valid() {
    for name in ["map1", "map2"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../maps/{name}.toml"));
        let (map, plan) = load_validated_map(&path).expect("bundled map is valid");
        assert_eq!(map.name(), name);
        assert!(plan.is_valid_on(&map));
    }
}
