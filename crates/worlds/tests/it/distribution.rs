//! The `[maps]` section and the distribution of a run over many maps: every form reads and
//! writes back the same; bad sections are named; draws are reproducible; evaluation
//! episodes come from the validation split (families) or the files' own pairs.

use std::path::PathBuf;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_worlds::{Family, MapDistribution, MapSource, MapsConfig};

#[derive(serde::Deserialize, serde::Serialize)]
struct Doc {
    maps: MapsConfig,
}

fn read(text: &str) -> Result<MapsConfig, String> {
    toml::from_str::<Doc>(text)
        .map(|d| d.maps)
        .map_err(|e| e.to_string())
}

fn round_trip(c: &MapsConfig) -> MapsConfig {
    let text = toml::to_string(&Doc { maps: c.clone() }).expect("serialises");
    read(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

#[test]
fn one_family_with_its_parameters_beside_it() {
    let c = read(
        "[maps]\nfamily = \"rooms\"\nwidth = 30.0\nmin_distance = 8.0\npool = 12\n\
         eval_episodes = 5\nseed = 3\n",
    )
    .unwrap();
    let MapSource::Families(specs) = &c.source else {
        panic!("{c:?}")
    };
    assert_eq!(specs.len(), 1);
    assert_eq!(specs[0].family, Family::Rooms);
    assert_eq!(specs[0].width, 30.0);
    // `min_distance` beside `family` is the family's own parameter.
    assert_eq!(specs[0].min_distance, 8.0);
    assert_eq!((c.pool, c.seed, c.eval_episodes), (12, 3, 5));
    assert_eq!(round_trip(&c), c);
}

#[test]
fn a_mix_files_and_a_directory() {
    let c = read(
        "[maps]\neval_episodes = 4\n[[maps.mix]]\nfamily = \"sparse\"\n\
         [[maps.mix]]\nfamily = \"maze\"\ncorridor_width = 2.5\n",
    )
    .unwrap();
    let MapSource::Families(specs) = &c.source else {
        panic!("{c:?}")
    };
    assert_eq!(
        specs.iter().map(|s| s.family).collect::<Vec<_>>(),
        [Family::Sparse, Family::Maze]
    );
    assert_eq!(specs[1].corridor_width, Some(2.5));
    assert_eq!(round_trip(&c), c);
    let f = read("[maps]\nfiles = [\"a.toml\", \"b.map\"]\nmin_distance = 3\n").unwrap();
    assert_eq!(
        f.source,
        MapSource::Files(vec![PathBuf::from("a.toml"), PathBuf::from("b.map")])
    );
    assert_eq!(f.min_distance, 3.0);
    assert_eq!(round_trip(&f), f);
    let d = read("[maps]\ndir = \"maps\"\n").unwrap();
    assert_eq!(d.source, MapSource::Dir(PathBuf::from("maps")));
    assert_eq!(round_trip(&d), d);
}

#[test]
fn bad_sections_are_named() {
    for (text, want) in [
        ("[maps]\npool = 3\n", "exactly one of"),
        (
            "[maps]\nfamily = \"rooms\"\ndir = \"x\"\n",
            "exactly one of",
        ),
        ("[maps]\nfamily = \"castle\"\n", "castle"),
        (
            "[maps]\nfamily = \"rooms\"\ndoor_width = [1.0, 2.0, 3.0]\n",
            "door_width",
        ),
        (
            "[maps]\ndir = \"x\"\nwidth = 3.0\n",
            "family parameters need `family`",
        ),
        ("[maps]\nfiles = \"a.toml\"\n", "maps.files"),
        ("[maps]\npool = -1\nfamily = \"rooms\"\n", "maps.pool"),
        (
            "[maps]\nwidth = 3.0\n[[maps.mix]]\nfamily = \"sparse\"\n",
            "beside `mix`",
        ),
        (
            "[maps]\n[[maps.mix]]\nfamily = \"sparse\"\nbogus = 1\n",
            "maps.mix[0]",
        ),
    ] {
        let e = read(text).expect_err(text);
        assert!(e.contains(want), "{text}: {e}");
    }
    // A parameter of another family reads, and validation names it.
    let other = read("[maps]\nfamily = \"rooms\"\nwalls = [1, 2]\n").unwrap();
    let e = other.validate().unwrap_err();
    assert!(e.to_string().contains("walls"), "{e}");
    let mut c = read("[maps]\nfamily = \"doors\"\neval_episodes = 0\n").unwrap();
    let e = c.validate().unwrap_err();
    assert_eq!(e.field, "eval_episodes");
    c.eval_episodes = 1;
    let MapSource::Families(specs) = &mut c.source else {
        panic!()
    };
    specs[0].door_width = Some([0.2, 0.3]);
    let e = c.validate().unwrap_err();
    assert!(e.field.contains("door_width"), "{e}");
    let e = MapDistribution::new(&c).unwrap_err().to_string();
    assert!(e.contains("maps.door_width"), "{e}");
}

#[test]
fn draws_are_reproducible_and_evaluations_use_the_validation_split() {
    let c = read("[maps]\neval_episodes = 4\n[[maps.mix]]\nfamily = \"sparse\"\n[[maps.mix]]\nfamily = \"doors\"\n")
        .unwrap();
    let mut a = MapDistribution::new(&c).unwrap();
    let mut b = MapDistribution::new(&c).unwrap();
    let (mut ra, mut rb) = (ChaCha8Rng::seed_from_u64(5), ChaCha8Rng::seed_from_u64(5));
    let mut families = std::collections::BTreeSet::new();
    for _ in 0..12 {
        let (x, y) = (a.draw(&mut ra).unwrap(), b.draw(&mut rb).unwrap());
        assert_eq!(x.map.spec(), y.map.spec());
        assert_eq!((x.start, x.goal), (y.start, y.goal));
        assert!(x.map.name().contains("-train-"), "{}", x.map.name());
        assert!(x.optimal_length >= x.start.dist(x.goal) - 1e-9);
        families.insert(x.map.name().split('-').next().unwrap_or("").to_string());
    }
    assert_eq!(families.len(), 2, "both families are drawn: {families:?}");
    let names: Vec<&str> = a.eval_set().iter().map(|e| e.map.name()).collect();
    assert_eq!(
        names,
        [
            "sparse-validation-0-000000",
            "doors-validation-0-000000",
            "sparse-validation-0-000001",
            "doors-validation-0-000001"
        ]
    );
    assert_eq!(a.name(), "sparse+doors");
    assert_eq!(a.one_size(), Some((20.0, 20.0)));
}

#[test]
fn a_family_listed_twice_is_evaluated_on_distinct_maps() {
    // doors twice: drawn twice as often, and its evaluation maps are 0, 1, 2, 3 in turn,
    // never one map twice.
    let c = read(
        "[maps]\neval_episodes = 6\n[[maps.mix]]\nfamily = \"sparse\"\n\
         [[maps.mix]]\nfamily = \"doors\"\n[[maps.mix]]\nfamily = \"doors\"\n",
    )
    .unwrap();
    let d = MapDistribution::new(&c).unwrap();
    let names: Vec<&str> = d.eval_set().iter().map(|e| e.map.name()).collect();
    assert_eq!(
        names,
        [
            "sparse-validation-0-000000",
            "doors-validation-0-000000",
            "doors-validation-0-000001",
            "sparse-validation-0-000001",
            "doors-validation-0-000002",
            "doors-validation-0-000003"
        ]
    );
}

#[test]
fn a_pool_repeats_its_maps_and_files_get_random_pairs() {
    let c = read("[maps]\nfamily = \"sparse\"\npool = 2\n").unwrap();
    let mut d = MapDistribution::new(&c).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let names: std::collections::BTreeSet<String> = (0..20)
        .map(|_| d.draw(&mut rng).unwrap().map.name().to_string())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");

    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../maps");
    let files = MapsConfig {
        source: MapSource::Files(vec![root.join("map1.toml"), root.join("map2.toml")]),
        ..MapsConfig::family(rlpath_worlds::FamilySpec::new(Family::Sparse))
    };
    let mut d = MapDistribution::new(&files).unwrap();
    assert_eq!(d.eval_set().len(), 2);
    assert_eq!(
        d.eval_set()[0].start,
        d.eval_set()[0].map.start(),
        "the file's own pair"
    );
    for _ in 0..10 {
        let ep = d.draw(&mut rng).unwrap();
        assert!(ep.map.point_free(ep.start) && ep.map.point_free(ep.goal));
        assert!(ep.start.dist(ep.goal) >= files.min_distance);
    }
    let mixed = read(
        "[maps]\n[[maps.mix]]\nfamily = \"sparse\"\n[[maps.mix]]\nfamily = \"rooms\"\n\
         goal_tolerance = 0.8\n",
    )
    .unwrap();
    let e = MapDistribution::new(&mixed).unwrap_err().to_string();
    assert!(e.contains("goal tolerances 0.5 and 0.8"), "{e}");
    let missing = MapsConfig {
        source: MapSource::Dir(root.join("no-such-dir")),
        ..files.clone()
    };
    let e = MapDistribution::new(&missing).unwrap_err().to_string();
    assert!(e.contains("no-such-dir"), "{e}");
}

#[test]
fn local_episodes_put_the_goal_in_sight_and_in_range() {
    let c = read(
        "[maps]\nfamily = \"clutter\"\nlocal_fraction = 0.5\nlocal_range = 2.5\n\
         eval_episodes = 3\n",
    )
    .unwrap();
    assert_eq!((c.local_fraction, c.local_range), (0.5, 2.5));
    assert_eq!(round_trip(&c), c);
    let mut d = MapDistribution::new(&c).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut local = 0;
    for _ in 0..200 {
        let ep = d.draw(&mut rng).unwrap();
        let m = &ep.map;
        assert!(m.point_free(ep.start) && m.point_free(ep.goal));
        let dist = ep.start.dist(ep.goal);
        assert!(dist > m.goal_tolerance());
        if dist <= 2.5 && m.segment_free(ep.start, ep.goal) {
            local += 1;
            assert!((ep.optimal_length - dist).abs() < 1e-9, "straight: {ep:?}");
        }
    }
    // Half of them local; the family's own pairs are at least 5 apart.
    assert!((70..=130).contains(&local), "{local} local of 200");
    // Evaluations are the validation split's own pairs, never local.
    let plain = MapDistribution::new(&MapsConfig {
        local_fraction: 0.0,
        ..c.clone()
    })
    .unwrap();
    for (a, b) in d.eval_set().iter().zip(plain.eval_set()) {
        assert_eq!((a.start, a.goal), (b.start, b.goal));
    }
    // Without local episodes the key is not written (configs keep their hash).
    let text = toml::to_string(&Doc {
        maps: MapsConfig {
            local_fraction: 0.0,
            ..c.clone()
        },
    })
    .unwrap();
    assert!(!text.contains("local"), "{text}");
    for bad in [
        "local_fraction = 1.5",
        "local_fraction = -0.1",
        "local_range = 0",
    ] {
        let c = read(&format!("[maps]\nfamily = \"sparse\"\n{bad}\n")).unwrap();
        let e = MapDistribution::new(&c).unwrap_err().to_string();
        assert!(e.contains(bad.split(' ').next().unwrap()), "{bad}: {e}");
    }
}
