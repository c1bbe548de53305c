//! rlpath-worlds: families of PathWorld maps, generated from a seeded family spec
//! (`docs/FAMILIES.md` has the same reference with figures).
//!
//! - [`FamilySpec`]: the family ([`Family`]: `sparse`, `clutter`, `rooms`, `maze`,
//!   `doors`), the world, and the family's parameters, read from a `[maps]` table
//!   ([`FamilySpec::from_toml`], [`FamilySpec::resolve`] with `--set` overrides) and
//!   checked by [`FamilySpec::validate`].
//! - [`FamilySpec::generate`]: map `index` of a [`Split`] under a seed, with its start,
//!   goal and exact shortest path ([`Generated`]). Every map passes `Map::new` and its goal
//!   is reachable; the same (spec, split, seed, index) always gives the same map.
//! - [`draw_pair`]: another free, reachable start/goal pair on any map.
//! - [`MapsConfig`] / [`MapDistribution`]: a run's `[maps]` section and the episodes of a
//!   run over many maps (generated families, or map files); [`map_files_in`]: the map
//!   files of a directory (a set `rlpath gen-maps` wrote).
//! - [`map_rng`]: the random stream of one map. Its key is the seed and the family's name;
//!   its stream id is `index * 3 + split` (train 0, test 1, validation 2), so the splits
//!   never share a stream, by construction.
//!
//! # The spec
//!
//! ```toml
//! [maps]
//! family = "rooms"
//! width = 20.0
//! height = 20.0
//! robot_radius = 0.25
//! goal_tolerance = 0.5
//! min_distance = 5.0
//! door_width = [0.8, 1.5]
//! ```
//!
//! Unknown keys, keys of another family, and arrays of another length are errors naming
//! the key (`maps.door_width`), its file and line. Ranges `[min, max]` are inclusive; one
//! number `v` stands for `[v, v]`. A family parameter left out takes its default; the
//! default obstacle counts scale with the world's area (`W H / 400`, rounded, at least
//! 1). Random coordinates and lengths are rounded to 0.01.
//!
//! Common to every family:
//!
//! | key | default | range | meaning |
//! |---|---|---|---|
//! | `family` | (required) | `sparse` `clutter` `rooms` `maze` `doors` | the family |
//! | `width`, `height` | 20 | [2, 1000] | the world `[0, W] x [0, H]` |
//! | `robot_radius` | 0.25 | [0, side / 4) | clearance from obstacles and border |
//! | `goal_tolerance` | 0.5 | (0, side / 2] | the goal is reached within it |
//! | `min_distance` | 5 | [0, diagonal of the shrunk world) | least start-goal distance |
//!
//! `sparse`: non-overlapping random rectangles, like the paper's maps (7 of sides 2-5).
//!
//! | key | default | range | meaning |
//! |---|---|---|---|
//! | `obstacles` | [5, 9] at 20 x 20, scaled with the area | within [0, 1000] | obstacle count |
//! | `size` | [2, 5] | (0, side] | each side of an obstacle |
//!
//! `clutter`: many small non-overlapping blocks, by count or by covered share.
//!
//! | key | default | range | meaning |
//! |---|---|---|---|
//! | `obstacles` | [30, 40] at 20 x 20, scaled with the area | within [0, 1000] | block count (not with `density`) |
//! | `density` | (none) | (0, 0.5] | blocks are added until they cover this share |
//! | `size` | [1, 2] | (0, side] | each side of a block |
//!
//! `rooms`: a grid of rooms, walls from border to border, doors so that every room is
//! reachable (a random spanning tree of the rooms, plus extra doors).
//!
//! | key | default | range | meaning |
//! |---|---|---|---|
//! | `rows`, `columns` | [2, 3] | within [1, 50], at least 2 rooms | rooms up and across |
//! | `door_width` | [0.8, 1.5] | above 2 x robot_radius | a door's free width |
//! | `wall_thickness` | 0.5 | (0, side / 4] | |
//! | `wall_jitter` | 0.25 | [0, 0.45] | how far wall lines move off even spacing, share of a room |
//! | `extra_doors` | 0.25 | [0, 1] | probability of a door on a wall the tree did not open |
//!
//! The widest door must fit the narrowest room: `(side - (n - 1) t) / n x (1 -
//! wall_jitter) >= door_width[1]` for the most rows and columns, else an error naming
//! `maps.rows` or `maps.columns`.
//!
//! `maze`: a perfect maze (one way between any two cells) on a grid of cells.
//!
//! | key | default | range | meaning |
//! |---|---|---|---|
//! | `corridor_width` | 2.0 | above 2 x robot_radius | least free width of a corridor |
//! | `wall_thickness` | 0.5 | (0, side / 4] | |
//! | `algorithm` | `dfs` | `dfs`, `kruskal` | randomised depth-first search or Kruskal |
//! | `loops` | 0 | [0, 1] | share of the remaining walls opened again |
//!
//! `doors`: long walls across the world, doors off the straight start-goal line.
//!
//! | key | default | range | meaning |
//! |---|---|---|---|
//! | `walls` | [1, 3] | within [1, 20] | number of walls |
//! | `doors` | [1, 2] | within [1, 10] | doors per wall |
//! | `door_width` | [0.8, 1.5] | above 2 x robot_radius | a door's free width |
//! | `wall_thickness` | 0.5 | (0, side / 4] | |
//! | `door_offset` | 1.5 | [0, side] | least distance of a door from the start-goal line |
//! | `orientation` | `any` | `vertical`, `horizontal`, `any` | which way the walls run |
//!
//! Start and goal are in the first and the last space between walls, so the straight
//! line always crosses every wall, and never through a door.
//!
//! # Generating
//!
//! ```
//! use rlpath_worlds::{Family, FamilySpec, Split};
//!
//! let spec = FamilySpec::new(Family::Rooms);
//! let g = spec.generate(Split::Train, 7, 12).unwrap();
//! assert_eq!(g.map.name(), "rooms-train-7-000012");
//! assert!(g.optimal_length >= g.map.straight_line_length());
//! let again = spec.generate(Split::Train, 7, 12).unwrap();
//! assert_eq!(g.map.spec(), again.map.spec());
//! ```

mod checks;
pub mod curriculum;
pub mod distribution;
pub mod error;
pub mod families;
mod file;
pub mod generate;
pub mod layout;
pub mod maps_config;
pub mod movers;
pub mod pair;
pub mod shaping;
pub mod spec;
pub mod split;
#[cfg(test)]
mod testing;
mod validate;

pub use curriculum::{Along, Curriculum, CurriculumConfig, CurriculumState};
pub use distribution::{map_files_in, EpisodeSpec, MapDistribution};
pub use error::WorldsError;
pub use generate::{Generated, LAYOUT_TRIES, PAIR_TRIES, PLANS_PER_LAYOUT};
pub use layout::QUANTUM;
pub use maps_config::{MapSource, MapsConfig};
pub use movers::MoverRanges;
pub use pair::{draw_local_pair, draw_pair};
pub use rlpath_planners::GoalDistance;
pub use shaping::{Potential, Shaping};
pub use spec::{Family, FamilySpec, MazeAlgorithm, Orientation};
pub use split::{map_rng, stream_id, Split, MAX_INDEX};
pub use validate::{MAX_SIDE, MIN_SIDE};
