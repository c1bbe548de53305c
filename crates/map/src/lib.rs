//! rlpath-map: the geometry of PathWorld (see `docs/PATHWORLD.md`, "World").
//!
//! - [`Map`]: a validated map (world size, robot clearance, start, goal, obstacles and
//!   their grown form) with the collision queries every other crate uses:
//!   [`Map::segment_free`] (the swept-segment test of one step), [`Map::point_free`],
//!   [`Map::ray_distance`].
//! - [`MapSpec`]: what a map file says; [`load_map`] / [`parse_map`] read TOML map files
//!   and report every problem as an [`Error`] naming the file, field and line.
//! - [`mover`]: moving obstacles ([`MoverSpec`] in a file's `[[movers]]`, [`Mover`]) and the
//!   exact test of a step against them in continuous time ([`Mover::hits`]); [`timed`]: a
//!   map's queries at a time, with its movers (strikes, range readings).
//! - [`movingai`]: MovingAI grid benchmarks, `.map` grids as maps ([`load_map`] reads a
//!   `.map` path as one) and `.scen` scenario files.
//! - [`Rect`], [`Point`]: the small geometric vocabulary; [`segment_hits_open_rect`] is
//!   the slab test behind every collision check.
//!
//! Reachability of the goal needs a planner and lives in `rlpath-planners`.

pub mod error;
pub mod file;
pub mod map;
pub mod math;
pub mod mover;
pub mod movingai;
pub mod passage;
pub mod ray_rect;
pub mod rect;
pub mod segment_rect;
pub mod shortcut;
pub mod timed;

pub use error::{Error, ErrorKind};
pub use file::{load_map, parse_map};
pub use map::{Field, Map, MapSpec, ObstacleSpec};
pub use math::{polyline_length, Point};
pub use mover::{Mover, MoverField, MoverMode, MoverSpec};
pub use movingai::{load_movingai_map, GridMap};
pub use rect::Rect;
pub use segment_rect::{or_hits_any, segment_hits_open_rect, Segment, LANES};
pub use shortcut::shortcut_path;
