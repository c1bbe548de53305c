//! Every family, at three world sizes, over many seeds and indices: every map valid, its
//! pair reachable with the exact optimal length, far enough apart.

use rlpath_worlds::{Family, Split};

use crate::common::{check, spec, SIZES};

/// 10 maps at each size: (seed, index) pairs spread over both.
fn every_map_is_valid(family: Family) {
    for (w, h) in SIZES {
        let s = spec(family, w, h);
        for k in 0..10u64 {
            let (seed, index) = (k % 4, k * 37 + 1);
            let split = Split::ALL[k as usize % 3];
            let g = s
                .generate(split, seed, index)
                .unwrap_or_else(|e| panic!("{family} {w} x {h}: {e}"));
            assert_eq!(g.map.name(), s.map_name(split, seed, index));
            check(&g, &s);
        }
    }
}

#[test]
fn sparse_maps_are_valid() {
    every_map_is_valid(Family::Sparse);
}

#[test]
fn clutter_maps_are_valid() {
    every_map_is_valid(Family::Clutter);
}

#[test]
fn rooms_maps_are_valid() {
    every_map_is_valid(Family::Rooms);
}

#[test]
fn maze_maps_are_valid() {
    every_map_is_valid(Family::Maze);
}

#[test]
fn doors_maps_are_valid() {
    every_map_is_valid(Family::Doors);
}

#[test]
fn other_parameters_give_valid_maps_too() {
    use rlpath_worlds::{FamilySpec, MazeAlgorithm, Orientation};
    let variants = [
        FamilySpec {
            density: Some(0.3),
            size: Some([0.5, 1.5]),
            min_distance: 8.0,
            ..FamilySpec::new(Family::Clutter)
        },
        FamilySpec {
            rows: Some([3, 4]),
            columns: Some([1, 4]),
            extra_doors: Some(1.0),
            wall_jitter: Some(0.0),
            robot_radius: 0.1,
            ..FamilySpec::new(Family::Rooms)
        },
        FamilySpec {
            algorithm: Some(MazeAlgorithm::Kruskal),
            loops: Some(0.2),
            corridor_width: Some(1.2),
            wall_thickness: Some(0.3),
            ..FamilySpec::new(Family::Maze)
        },
        FamilySpec {
            orientation: Some(Orientation::Horizontal),
            walls: Some([3, 3]),
            doors: Some([2, 3]),
            door_width: Some([0.6, 0.7]),
            width: 30.0,
            height: 15.0,
            ..FamilySpec::new(Family::Doors)
        },
        FamilySpec {
            robot_radius: 0.0,
            min_distance: 0.0,
            ..FamilySpec::new(Family::Sparse)
        },
    ];
    for s in variants {
        s.validate().unwrap_or_else(|e| panic!("{s:?}: {e}"));
        for i in 0..6 {
            let g = s
                .generate(Split::Train, 1, i)
                .unwrap_or_else(|e| panic!("{e}"));
            check(&g, &s);
        }
    }
}
