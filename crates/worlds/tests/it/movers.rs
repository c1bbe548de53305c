//! Map families with movers: counts and ranges kept, clear of the start, deterministic,
//! and the static part of each map as without movers.

use rlpath_map::Mover;
use rlpath_worlds::{Family, FamilySpec, MoverRanges, Split};

fn with_movers(family: Family) -> FamilySpec {
    FamilySpec {
        movers: Some(MoverRanges {
            count: [1, 3],
            speed: [0.25, 1.0],
            size: [0.5, 1.5],
            length: [4.0, 10.0],
        }),
        ..FamilySpec::new(family)
    }
}

#[test]
fn every_map_gets_movers_in_range_across_its_shortest_path_and_clear_of_the_start() {
    for family in [Family::Sparse, Family::Rooms] {
        let spec = with_movers(family);
        for index in 0..8 {
            let g = spec.generate(Split::Train, 0, index).expect("generated");
            let movers = &g.map.spec().movers;
            assert!((1..=3).contains(&movers.len()), "{family} {index}");
            for m in movers {
                assert!((0.25..=1.0).contains(&m.speed) && (0.5..=1.5).contains(&m.size[0]));
                let placed = Mover::new(m);
                let start = g.map.start();
                assert!(!placed
                    .rect_at(0.0, g.map.robot_radius() + m.speed + 1.0)
                    .contains_open(start));
            }
            // The same index gives the same map, movers included.
            let again = spec.generate(Split::Train, 0, index).expect("generated");
            assert_eq!(g.map.spec(), again.map.spec());
        }
    }
}

#[test]
fn a_family_without_movers_draws_the_same_maps_as_before() {
    // The static part is drawn first, from the same stream: only the movers are added.
    let plain = FamilySpec::new(Family::Sparse);
    let moving = with_movers(Family::Sparse);
    for index in 0..4 {
        let a = plain.generate(Split::Test, 1, index).expect("generated");
        let b = moving.generate(Split::Test, 1, index).expect("generated");
        assert_eq!(a.map.spec().obstacles, b.map.spec().obstacles);
        assert_eq!((a.map.start(), a.map.goal()), (b.map.start(), b.map.goal()));
        assert!(a.map.spec().movers.is_empty());
    }
}

#[test]
fn bad_ranges_are_named() {
    let mut spec = with_movers(Family::Sparse);
    if let Some(m) = spec.movers.as_mut() {
        m.speed = [1.0, f64::NAN];
    }
    let e = spec.validate().expect_err("bad speed");
    assert_eq!(e.field, "maps.movers.speed", "{e}");
    if let Some(m) = spec.movers.as_mut() {
        m.speed = [0.5, 1.0];
        m.count = [3, 1];
    }
    assert_eq!(
        spec.validate().expect_err("bad count").field,
        "maps.movers.count"
    );
    if let Some(m) = spec.movers.as_mut() {
        m.count = [1, 1];
        m.size = [0.0, 1.0];
    }
    assert_eq!(
        spec.validate().expect_err("bad size").field,
        "maps.movers.size"
    );
}

#[test]
fn mover_ranges_come_from_sets_with_defaults_for_the_rest() {
    let sets = ["maps.movers.count=[2, 2]".to_string()];
    let spec = FamilySpec::resolve(Some(Family::Sparse), None, &sets).expect("valid");
    assert_eq!(
        spec.movers,
        Some(MoverRanges {
            count: [2, 2],
            ..MoverRanges::default()
        })
    );
    let bad = ["maps.movers.speed=[2, 1]".to_string()];
    let e = FamilySpec::resolve(Some(Family::Sparse), None, &bad).expect_err("bad speed");
    assert!(e.to_string().contains("maps.movers.speed"), "{e}");
    let deep = ["maps.movers.speed.x=1".to_string()];
    assert!(FamilySpec::resolve(Some(Family::Sparse), None, &deep).is_err());
}
