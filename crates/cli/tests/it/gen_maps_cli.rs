//! `rlpath gen-maps`: writes valid maps that `check-map` accepts, the same files for the
//! same seed, and nothing at all on a bad parameter.

use std::fs;
use std::path::Path;

use crate::common::{predicate, rlpath};

/// The files of `dir`, by name, with their contents.
fn files(dir: &Path) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = fs::read_dir(dir)
        .expect("the directory exists")
        .map(|e| {
            let p = e.expect("entry").path();
            let name = p
                .file_name()
                .expect("a name")
                .to_string_lossy()
                .into_owned();
            (name, fs::read_to_string(&p).expect("readable"))
        })
        .collect();
    out.sort();
    out
}

#[test]
fn gen_maps_writes_valid_maps_the_same_for_the_same_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b, c) = (
        tmp.path().join("a"),
        tmp.path().join("b"),
        tmp.path().join("c"),
    );
    let args = [
        "gen-maps", "--family", "rooms", "--count", "4", "--seed", "3",
    ];
    rlpath()
        .args(args)
        .arg("--out")
        .arg(&a)
        .assert()
        .success()
        .stdout(predicate::str::contains("wrote 4 rooms maps"));
    let written = files(&a);
    let names: Vec<&str> = written.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "family.toml",
            "index.csv",
            "rooms-train-3-000000.toml",
            "rooms-train-3-000001.toml",
            "rooms-train-3-000002.toml",
            "rooms-train-3-000003.toml",
        ]
    );
    for (name, _) in written.iter().filter(|(n, _)| n.starts_with("rooms-")) {
        rlpath()
            .arg("check-map")
            .arg(a.join(name))
            .assert()
            .success()
            .stdout(predicate::str::contains(": valid"));
    }
    let index = &written[1].1;
    assert_eq!(index.lines().count(), 5, "{index}");
    assert!(
        index.starts_with("name,file,split,seed,index,start_x"),
        "{index}"
    );
    // The same seed: the same files, byte for byte; another seed: other maps.
    rlpath().args(args).arg("--out").arg(&b).assert().success();
    assert_eq!(files(&b), written);
    rlpath()
        .args([
            "gen-maps", "--family", "rooms", "--count", "4", "--seed", "4", "--out",
        ])
        .arg(&c)
        .assert()
        .success();
    assert_ne!(files(&c)[2].1, written[2].1);
    // family.toml reads back as --config and gives the same maps.
    let d = tmp.path().join("d");
    rlpath()
        .args(["gen-maps", "--count", "4", "--seed", "3", "--config"])
        .arg(a.join("family.toml"))
        .arg("--out")
        .arg(&d)
        .assert()
        .success();
    assert_eq!(files(&d), written);
}

#[test]
fn gen_maps_takes_sets_splits_and_json() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("maze");
    let o = rlpath()
        .args([
            "gen-maps", "--family", "maze", "--count", "2", "--first", "5", "--split",
        ])
        .args([
            "test",
            "--set",
            "maps.width=30",
            "--set",
            "maps.algorithm=kruskal",
            "--json",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["maps"][0]["name"], "maze-test-0-000005");
    assert_eq!(v["maps"][1]["name"], "maze-test-0-000006");
    assert!(v["maps"][0]["optimal_length"].as_f64().unwrap() > 5.0);
    let family = fs::read_to_string(out.join("family.toml")).unwrap();
    assert!(
        family.contains("width = 30.0") && family.contains("algorithm = \"kruskal\""),
        "{family}"
    );
    let map = fs::read_to_string(out.join("maze-test-0-000005.toml")).unwrap();
    assert!(map.contains("width = 30.0"), "{map}");
}

#[test]
fn gen_maps_with_a_bad_parameter_names_it_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let cases: [(&[&str], &str); 4] = [
        (
            &["--family", "rooms", "--set", "maps.door_width=[0.3, 1.0]"],
            "`maps.door_width` must be wider than the robot",
        ),
        (
            &["--family", "maze", "--set", "maps.door_width=[1, 2]"],
            "not a parameter of family `maze`",
        ),
        (
            &["--family", "doors", "--set", "maps.min_distance=100"],
            "`maps.min_distance`",
        ),
        (&["--set", "maps.width=30"], "`maps.family`"),
    ];
    for (args, says) in cases {
        rlpath()
            .arg("gen-maps")
            .args(args)
            .arg("--out")
            .arg(&out)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(says));
        assert!(!out.exists(), "{args:?} left {}", out.display());
    }
    // Impossible in practice: every layout tried fails, the error names the likely cause.
    rlpath()
        .args([
            "gen-maps",
            "--family",
            "clutter",
            "--count",
            "3",
            "--set",
            "maps.min_distance=26",
        ])
        .arg("--out")
        .arg(&out)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "the likely cause is `maps.min_distance`",
        ));
    assert!(!out.exists());
    // Nothing beside --out either (the set is written into a directory beside it).
    assert_eq!(fs::read_dir(tmp.path()).unwrap().count(), 0);
    // A --out that holds files is refused before anything is generated.
    fs::create_dir(&out).unwrap();
    fs::write(out.join("keep.txt"), "mine").unwrap();
    rlpath()
        .args(["gen-maps", "--family", "sparse", "--out"])
        .arg(&out)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("is not empty"));
    assert_eq!(files(&out), [("keep.txt".to_string(), "mine".to_string())]);
    rlpath()
        .args(["gen-maps", "--family", "forest", "--out"])
        .arg(&out)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("unknown map family `forest`"));
}
