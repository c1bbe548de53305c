//! The exact planner (`exact_shortest_path`: A* over the visibility graph) on grids of
//! growing size, each cell blocked with probability 0.2 by a seeded hash (as the MovingAI
//! `random-*-20` maps), at the grid maps' robot radius 0.25, from the first free cell of the
//! largest region to the cell of that region farthest from it; and on map2 (8 rectangles,
//! below the obstacle index's threshold).
//!
//! Run: `cargo bench -p rlpath-bench --bench planners`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use rlpath_map::movingai::{Cell, GridMap, GridMapOptions};
use rlpath_map::{parse_map, Map};
use rlpath_planners::exact_shortest_path;

fn random_grid(size: usize) -> Map {
    let blocked = |c: Cell| {
        let z = (c.x as u64 * 7919 + c.y as u64 * 104_729 + 17).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        (z >> 40) % 100 < 20
    };
    GridMap::from_fn(format!("random-{size}-20"), size, size, |c| !blocked(c))
        .to_map(&GridMapOptions::default())
        .expect("a connected grid")
}

fn exact(c: &mut Criterion) {
    let mut g = c.benchmark_group("exact");
    g.sample_size(10);
    let map2 = parse_map(include_str!("../../../maps/map2.toml"), None).expect("map2");
    g.bench_function("map2", |b| b.iter(|| exact_shortest_path(black_box(&map2))));
    for size in [32, 64, 128] {
        let map = random_grid(size);
        g.bench_function(format!("random-{size}-20"), |b| {
            b.iter(|| exact_shortest_path(black_box(&map)))
        });
    }
    g.finish();
}

criterion_group!(benches, exact);
criterion_main!(benches);
