//! Each family has its shape: doors block the straight line, mazes are long ways round,
//! rooms and mazes are connected everywhere, blocks keep to their counts and sizes.

use rlpath_worlds::{Family, FamilySpec, Generated, Split};

use crate::common::{flood, mean_ratio, spec};

fn maps(s: &FamilySpec, n: u64) -> Vec<Generated> {
    (0..n)
        .map(|i| {
            s.generate(Split::Train, 11, i)
                .unwrap_or_else(|e| panic!("{e}"))
        })
        .collect()
}

#[test]
fn doors_block_the_straight_line_and_make_the_way_longer() {
    for (w, h) in [(20.0, 20.0), (40.0, 25.0)] {
        let all = maps(&spec(Family::Doors, w, h), 30);
        for g in &all {
            let m = &g.map;
            assert!(!m.segment_free(m.start(), m.goal()), "{}", m.name());
            assert!(
                g.optimal_length > 1.01 * m.straight_line_length(),
                "{}",
                m.name()
            );
        }
        let ratio = mean_ratio(&all);
        assert!(ratio > 1.2, "{w} x {h}: mean optimal / straight {ratio}");
    }
}

#[test]
fn mazes_are_long_ways_round() {
    let all = maps(&spec(Family::Maze, 20.0, 20.0), 30);
    let ratio = mean_ratio(&all);
    assert!(ratio > 2.0, "mean optimal / straight {ratio}");
    let longer = all
        .iter()
        .filter(|g| g.optimal_length > 1.2 * g.map.straight_line_length())
        .count();
    assert!(longer >= 20, "{longer} of 30");
}

#[test]
fn rooms_mazes_and_doors_are_connected_everywhere() {
    for f in [Family::Rooms, Family::Maze, Family::Doors] {
        for (w, h) in [(10.0, 10.0), (20.0, 20.0)] {
            for g in maps(&spec(f, w, h), 3) {
                let (reached, total) = flood(&g.map, 0.1);
                assert!(total > 0);
                assert_eq!(reached, total, "{}: a free region is cut off", g.map.name());
            }
        }
    }
}

#[test]
fn the_flood_fill_finds_a_cut_off_region() {
    // The checker must be able to fail: a wall from border to border cuts the world.
    let map = rlpath_map::parse_map(
        "width = 10\nheight = 10\nstart = [1, 1]\ngoal = [2, 2]\n\
         [[obstacles]]\nmin = [4, 0]\nmax = [5, 10]\n",
        None,
    )
    .unwrap();
    let (reached, total) = flood(&map, 0.1);
    assert!(reached < total, "{reached} {total}");
}

#[test]
fn blocks_keep_their_counts_and_sizes_and_do_not_overlap() {
    let s = FamilySpec {
        obstacles: Some([4, 6]),
        size: Some([1.5, 3.0]),
        ..FamilySpec::new(Family::Sparse)
    };
    for g in maps(&s, 20) {
        let obs = g.map.obstacles();
        assert!((4..=6).contains(&obs.len()), "{}", g.map.name());
        for (i, a) in obs.iter().enumerate() {
            assert!(a.width() >= 1.5 - 1e-9 && a.width() <= 3.0 + 1e-9, "{a:?}");
            assert!(
                a.height() >= 1.5 - 1e-9 && a.height() <= 3.0 + 1e-9,
                "{a:?}"
            );
            assert!(obs[i + 1..].iter().all(|b| !a.overlaps_open(b)), "{a:?}");
        }
    }
}

#[test]
fn rooms_obstacles_are_few_and_doors_are_wide_enough() {
    // (columns - 1) + (rows - 1) walls, each cut by its doors.
    let s = FamilySpec {
        rows: Some([3, 3]),
        columns: Some([3, 3]),
        ..FamilySpec::new(Family::Rooms)
    };
    for g in maps(&s, 10) {
        let n = g.map.obstacles().len();
        // 4 wall lines, cut by at least the 8 doors of a spanning tree of 9 rooms and at
        // most by all 12 shared walls' doors.
        assert!((5..=16).contains(&n), "{}: {n}", g.map.name());
        // Any gap between two pieces of one wall line lets the robot through.
        let obs = g.map.obstacles();
        for a in obs {
            for b in obs {
                let same_vertical_line =
                    a.min.x == b.min.x && a.max.x == b.max.x && a.max.y < b.min.y;
                if same_vertical_line {
                    assert!(
                        b.min.y - a.max.y > 2.0 * g.map.robot_radius(),
                        "{a:?} {b:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn crossing_maps_cross_a_circle_with_five_movers_between_antipodes() {
    for (w, h) in [(20.0, 20.0), (30.0, 14.0)] {
        let s = spec(Family::Crossing, w, h);
        let r = s.default_circle_radius();
        let c = rlpath_map::Point::new(0.5 * w, 0.5 * h);
        for g in maps(&s, 20) {
            let m = &g.map;
            assert!(m.obstacles().is_empty());
            // The robot's start and goal: the ends of a diameter (rounded to 0.01).
            assert!((m.start().dist(c) - r).abs() < 0.01, "{}", m.name());
            assert!((m.goal().dist(c) - r).abs() < 0.01, "{}", m.name());
            assert!((g.optimal_length - 2.0 * r).abs() < 0.02, "{}", m.name());
            assert_eq!(m.movers().len(), 5, "{}", m.name());
            for mover in m.movers() {
                let course = mover.course();
                let (first, last) = (course[0], course[course.len() - 1]);
                assert!((first.dist(c) - r).abs() < 0.01, "{}: {first:?}", m.name());
                // It ends at the antipode of where it began.
                let anti = rlpath_map::Point::new(2.0 * c.x - first.x, 2.0 * c.y - first.y);
                assert!(last.dist(anti) < 0.02, "{}: {last:?} vs {anti:?}", m.name());
                // Clear of the robot's start at step 0.
                assert!(!mover.rect_at(0.0, s.robot_radius).contains_open(m.start()));
            }
        }
    }
}

#[test]
fn crossing_movers_avoid_one_another_on_their_paths() {
    // Two movers meeting head on: ORCA bends their paths apart, so the courses are not
    // straight (a straight course would pass through the centre).
    let s = FamilySpec {
        movers: Some(rlpath_worlds::MoverRanges {
            count: [5, 5],
            speed: [1.0, 1.0],
            size: [1.0, 1.0],
            length: [4.0, 10.0],
        }),
        ..spec(Family::Crossing, 20.0, 20.0)
    };
    let bent = maps(&s, 10)
        .iter()
        .flat_map(|g| {
            g.map
                .movers()
                .iter()
                .map(|m| m.course().len())
                .collect::<Vec<_>>()
        })
        .filter(|&n| n > 2)
        .count();
    assert!(bent >= 25, "only {bent} of 50 courses bent");
}
