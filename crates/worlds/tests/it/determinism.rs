//! The same (spec, split, seed, index) gives the same map, in this run and in every run;
//! the splits never share a map.

use std::collections::BTreeSet;

use rlpath_core::fnv1a64;
use rlpath_worlds::{Family, FamilySpec, Generated, Split};

/// The map's file, but for its name (which always differs between splits).
fn content(g: &Generated) -> String {
    let mut spec = g.map.spec().clone();
    spec.name = String::new();
    spec.to_toml()
}

#[test]
fn the_same_inputs_give_the_same_map() {
    for f in Family::ALL {
        let s = FamilySpec::new(f);
        for (split, seed, index) in [
            (Split::Train, 0, 0),
            (Split::Test, 9, 41),
            (Split::Validation, 3, 7),
        ] {
            let a = s.generate(split, seed, index).unwrap();
            let b = s.generate(split, seed, index).unwrap();
            assert_eq!(a.map.spec(), b.map.spec(), "{f}");
            assert_eq!(a.optimal_length, b.optimal_length, "{f}");
            assert_eq!(a.optimal_path, b.optimal_path, "{f}");
            // The explicit defaults are the same spec.
            let c = s.resolved().generate(split, seed, index).unwrap();
            assert_eq!(a.map.spec(), c.map.spec(), "{f}");
        }
    }
}

/// Pinned maps: the same on every run, machine and build. A deliberate change of a
/// generator changes these hashes (and every map set generated before): update them then.
#[test]
fn maps_are_the_same_on_every_run() {
    let want: [(Family, u64); 6] = [
        (Family::Sparse, 0x871d3769577bee40),
        (Family::Clutter, 0x2b313266082e6505),
        (Family::Rooms, 0x4f5a6874d0df07dc),
        (Family::Maze, 0x3e8b7a2fee97e516),
        (Family::Doors, 0x7c686908d7e15dc0),
        (Family::Crossing, 0xc9bedcbe95cde8e1),
    ];
    let got: Vec<(Family, u64)> = want
        .iter()
        .map(|&(f, _)| {
            // Eight maps of the family, their files one after the other.
            let files: String = (0..8)
                .map(|i| {
                    let g = FamilySpec::new(f).generate(Split::Train, 2024, i).unwrap();
                    g.map.spec().to_toml()
                })
                .collect();
            (f, fnv1a64(files.as_bytes()))
        })
        .collect();
    assert_eq!(got, want, "got {got:#x?}");
}

#[test]
fn train_test_and_validation_maps_never_coincide() {
    for (f, n) in [
        (Family::Sparse, 200),
        (Family::Rooms, 200),
        (Family::Maze, 60),
        (Family::Doors, 60),
    ] {
        let s = FamilySpec::new(f);
        let mut seen = BTreeSet::new();
        for split in Split::ALL {
            for i in 0..n {
                let g = s.generate(split, 5, i).unwrap();
                assert!(
                    seen.insert(content(&g)),
                    "{}: a map seen before",
                    g.map.name()
                );
            }
        }
    }
}

#[test]
fn seeds_and_indices_give_other_maps() {
    let s = FamilySpec::new(Family::Clutter);
    let a = content(&s.generate(Split::Train, 0, 0).unwrap());
    assert_ne!(a, content(&s.generate(Split::Train, 1, 0).unwrap()));
    assert_ne!(a, content(&s.generate(Split::Train, 0, 1).unwrap()));
    assert_ne!(a, content(&s.generate(Split::Test, 0, 0).unwrap()));
}

#[test]
fn draw_pair_is_reproducible_on_a_generated_map() {
    use rand::SeedableRng;
    let g = FamilySpec::new(Family::Rooms)
        .generate(Split::Train, 0, 0)
        .unwrap();
    let mut a = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let mut b = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    for _ in 0..5 {
        let p = rlpath_worlds::draw_pair(&g.map, 5.0, &mut a, 1000).unwrap();
        assert_eq!(
            p,
            rlpath_worlds::draw_pair(&g.map, 5.0, &mut b, 1000).unwrap()
        );
        assert!(p.0.dist(p.1) >= 5.0 && g.map.point_free(p.0) && g.map.point_free(p.1));
    }
}
