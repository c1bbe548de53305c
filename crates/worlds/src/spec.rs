//! [`FamilySpec`]: which family of maps, the world, and the family's parameters, with
//! their defaults ([`FamilySpec::new`], [`FamilySpec::resolved`]). The fields, their
//! defaults and ranges are listed in the crate's documentation and in `docs/FAMILIES.md`.

use crate::movers::MoverRanges;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize};

use crate::error::WorldsError;

/// Default world width and height.
pub const DEFAULT_SIZE: f64 = 20.0;
/// Default robot clearance.
pub const DEFAULT_ROBOT_RADIUS: f64 = 0.25;
/// Default goal tolerance.
pub const DEFAULT_GOAL_TOLERANCE: f64 = 0.5;
/// Default least start-goal distance.
pub const DEFAULT_MIN_DISTANCE: f64 = 5.0;

/// `sparse`: obstacle count range and side range (the paper's maps: 7 rectangles, sides
/// 2 to 5).
pub const SPARSE_OBSTACLES: [u32; 2] = [5, 9];
pub const SPARSE_SIZE: [f64; 2] = [2.0, 5.0];
/// `clutter`: obstacle count range and side range.
pub const CLUTTER_OBSTACLES: [u32; 2] = [30, 40];
pub const CLUTTER_SIZE: [f64; 2] = [1.0, 2.0];
/// `rooms`: room rows and columns, wall jitter, share of extra doors.
pub const ROOMS_ROWS: [u32; 2] = [2, 3];
pub const ROOMS_COLUMNS: [u32; 2] = [2, 3];
pub const ROOMS_WALL_JITTER: f64 = 0.25;
pub const ROOMS_EXTRA_DOORS: f64 = 0.25;
/// `rooms` and `doors`: a door's free width range.
pub const DEFAULT_DOOR_WIDTH: [f64; 2] = [0.8, 1.5];
/// `rooms`, `maze` and `doors`: wall thickness.
pub const DEFAULT_WALL_THICKNESS: f64 = 0.5;
/// `maze`: corridor width, share of extra openings.
pub const MAZE_CORRIDOR_WIDTH: f64 = 2.0;
pub const MAZE_LOOPS: f64 = 0.0;
/// `doors`: walls, doors per wall, least offset of a door from the straight line.
pub const DOORS_WALLS: [u32; 2] = [1, 3];
pub const DOORS_DOORS: [u32; 2] = [1, 2];
pub const DOORS_DOOR_OFFSET: f64 = 1.5;
/// `crossing`: the circle's radius as a share of the world's smaller side.
pub const CROSSING_CIRCLE_SHARE: f64 = 0.4;
/// `crossing`: the movers of a map (CrowdNav's circle crossing has five humans).
pub const CROSSING_MOVERS: [u32; 2] = [5, 5];
/// `crossing`: a mover's side (a disc of the robot's clearance doubled, as a square).
pub const CROSSING_MOVER_SIZE: [f64; 2] = [0.5, 0.5];

/// A family of maps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// A few large random rectangles, like the paper's maps.
    Sparse,
    /// Many small random blocks (a count or a covered fraction).
    Clutter,
    /// A grid of rooms separated by walls, joined by doors; every room reachable.
    Rooms,
    /// A perfect maze of corridors on a grid of cells.
    Maze,
    /// Long walls across the world with narrow doors off the start-goal line.
    Doors,
    /// CrowdNav's circle crossing: an open world, the robot crossing a circle along a
    /// diameter while movers cross it between antipodal points, on paths ORCA gives them
    /// among themselves.
    Crossing,
}

impl Family {
    /// Every family, in documentation order.
    pub const ALL: [Family; 6] = [
        Family::Sparse,
        Family::Clutter,
        Family::Rooms,
        Family::Maze,
        Family::Doors,
        Family::Crossing,
    ];

    /// The name used in spec files, map names and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Family::Sparse => "sparse",
            Family::Clutter => "clutter",
            Family::Rooms => "rooms",
            Family::Maze => "maze",
            Family::Doors => "doors",
            Family::Crossing => "crossing",
        }
    }

    /// The family's own parameters (keys under `[maps]` besides the common ones).
    pub fn parameters(self) -> &'static [&'static str] {
        match self {
            Family::Sparse => &["obstacles", "size"],
            Family::Clutter => &["obstacles", "density", "size"],
            Family::Rooms => &[
                "rows",
                "columns",
                "door_width",
                "wall_thickness",
                "wall_jitter",
                "extra_doors",
            ],
            Family::Maze => &["corridor_width", "wall_thickness", "algorithm", "loops"],
            Family::Doors => &[
                "walls",
                "doors",
                "door_width",
                "wall_thickness",
                "door_offset",
                "orientation",
            ],
            Family::Crossing => &["circle_radius"],
        }
    }
}

impl fmt::Display for Family {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Family {
    type Err = WorldsError;

    fn from_str(s: &str) -> Result<Self, WorldsError> {
        Family::ALL
            .into_iter()
            .find(|f| f.name() == s.trim())
            .ok_or_else(|| WorldsError::UnknownName {
                what: "map family",
                found: s.to_string(),
                expected: "sparse, clutter, rooms, maze, doors, crossing",
            })
    }
}

/// How a `maze` is carved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MazeAlgorithm {
    /// Randomised depth-first search (recursive backtracker): long winding corridors.
    Dfs,
    /// Randomised Kruskal: many short dead ends.
    Kruskal,
}

/// Which way the walls of a `doors` map run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Orientation {
    /// Walls from the bottom border to the top, spaced along x.
    Vertical,
    /// Walls from the left border to the right, spaced along y.
    Horizontal,
    /// Either, drawn per map with equal probability.
    Any,
}

/// The movers of a `crossing` map without `[maps.movers]`: [`CROSSING_MOVERS`] of them,
/// [`CROSSING_MOVER_SIZE`], at the default speeds (the course length does not apply: a
/// mover crosses the circle).
pub fn crossing_movers() -> MoverRanges {
    MoverRanges {
        count: CROSSING_MOVERS,
        size: CROSSING_MOVER_SIZE,
        ..MoverRanges::default()
    }
}

/// Reads an optional fixed-length array with exactly its length (`rlpath_core::exact`).
/// A range `[min, max]`, or one number as the range of that number alone.
fn opt_range<'de, D, T>(d: D) -> Result<Option<[T; 2]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de> + Clone,
{
    rlpath_core::exact::range(d).map(Some)
}

fn d_size() -> f64 {
    DEFAULT_SIZE
}
fn d_radius() -> f64 {
    DEFAULT_ROBOT_RADIUS
}
fn d_tolerance() -> f64 {
    DEFAULT_GOAL_TOLERANCE
}
fn d_min_distance() -> f64 {
    DEFAULT_MIN_DISTANCE
}

/// A family of maps and its parameters: what `[maps]` says.
///
/// The common fields always apply; of the family parameters (the `Option` fields) only
/// those of [`Family::parameters`] may be given, and `None` means the family's default
/// ([`FamilySpec::resolved`] fills them in). Ranges `[min, max]` are inclusive.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FamilySpec {
    /// The family.
    pub family: Family,
    /// World width W (the world is `[0, W] x [0, H]`).
    #[serde(default = "d_size")]
    pub width: f64,
    /// World height H.
    #[serde(default = "d_size")]
    pub height: f64,
    /// Clearance kept from every obstacle and from the border.
    #[serde(default = "d_radius")]
    pub robot_radius: f64,
    /// The goal is reached within this Euclidean distance.
    #[serde(default = "d_tolerance")]
    pub goal_tolerance: f64,
    /// Start and goal are at least this far apart (Euclidean).
    #[serde(default = "d_min_distance")]
    pub min_distance: f64,
    /// `sparse`, `clutter`: the number of obstacles, an inclusive range.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "opt_range"
    )]
    pub obstacles: Option<[u32; 2]>,
    /// `clutter`: instead of `obstacles`, blocks are added until they cover this share of
    /// the world.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// `sparse`, `clutter`: the range of an obstacle's sides (each drawn on its own).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "opt_range"
    )]
    pub size: Option<[f64; 2]>,
    /// `rooms`: rows of rooms, an inclusive range.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "opt_range"
    )]
    pub rows: Option<[u32; 2]>,
    /// `rooms`: columns of rooms, an inclusive range.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "opt_range"
    )]
    pub columns: Option<[u32; 2]>,
    /// `rooms`, `doors`: the free width of a door, a range; more than twice the robot's
    /// clearance.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "opt_range"
    )]
    pub door_width: Option<[f64; 2]>,
    /// `rooms`, `maze`, `doors`: the thickness of a wall.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_thickness: Option<f64>,
    /// `rooms`: how far a wall line may move from its even spacing, as a share of a room's
    /// side (each neighbour moves by up to half of it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_jitter: Option<f64>,
    /// `rooms`: the probability of a door between two neighbouring rooms beyond those that
    /// connect all rooms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extra_doors: Option<f64>,
    /// `maze`: the least free width of a corridor (a cell's side).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub corridor_width: Option<f64>,
    /// `maze`: how the maze is carved.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub algorithm: Option<MazeAlgorithm>,
    /// `maze`: the share of the perfect maze's walls removed again (0: a perfect maze,
    /// exactly one way between two cells).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loops: Option<f64>,
    /// `doors`: the number of walls, an inclusive range.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "opt_range"
    )]
    pub walls: Option<[u32; 2]>,
    /// `doors`: doors per wall, an inclusive range.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "opt_range"
    )]
    pub doors: Option<[u32; 2]>,
    /// `doors`: the least distance between a door and where the straight start-goal line
    /// crosses its wall (with the robot's clearance).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub door_offset: Option<f64>,
    /// `doors`: which way the walls run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orientation: Option<Orientation>,
    /// `crossing`: the radius of the circle the robot and the movers cross (centred in
    /// the world).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub circle_radius: Option<f64>,
    /// Any family: movers added to every map (`[maps.movers]`, [`crate::movers`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub movers: Option<MoverRanges>,
}

impl FamilySpec {
    /// The family with every default: a 20 x 20 world, clearance 0.25, tolerance 0.5, start
    /// and goal at least 5 apart, and every family parameter `None`, which is its default
    /// for the world it ends up in (`FamilySpec { width: 40.0, ..FamilySpec::new(f) }`
    /// gets the obstacle count of a 40 x 20 world); [`FamilySpec::resolved`] writes them out.
    pub fn new(family: Family) -> Self {
        FamilySpec {
            family,
            width: DEFAULT_SIZE,
            height: DEFAULT_SIZE,
            robot_radius: DEFAULT_ROBOT_RADIUS,
            goal_tolerance: DEFAULT_GOAL_TOLERANCE,
            min_distance: DEFAULT_MIN_DISTANCE,
            obstacles: None,
            density: None,
            size: None,
            rows: None,
            columns: None,
            door_width: None,
            wall_thickness: None,
            wall_jitter: None,
            extra_doors: None,
            corridor_width: None,
            algorithm: None,
            loops: None,
            walls: None,
            doors: None,
            door_offset: None,
            orientation: None,
            circle_radius: None,
            movers: (family == Family::Crossing).then(crossing_movers),
        }
    }

    /// The same spec with every parameter of its family that is `None` set to its default
    /// for this world (`clutter` gets its default `obstacles` only when no `density` is
    /// given). Parameters
    /// of other families are left as they are (and refused by [`FamilySpec::validate`]).
    pub fn resolved(&self) -> Self {
        let mut s = self.clone();
        match s.family {
            Family::Sparse => {
                s.obstacles.get_or_insert(self.default_obstacles());
                s.size.get_or_insert(SPARSE_SIZE);
            }
            Family::Clutter => {
                if s.density.is_none() {
                    s.obstacles.get_or_insert(self.default_obstacles());
                }
                s.size.get_or_insert(CLUTTER_SIZE);
            }
            Family::Rooms => {
                s.rows.get_or_insert(ROOMS_ROWS);
                s.columns.get_or_insert(ROOMS_COLUMNS);
                s.door_width.get_or_insert(DEFAULT_DOOR_WIDTH);
                s.wall_thickness.get_or_insert(DEFAULT_WALL_THICKNESS);
                s.wall_jitter.get_or_insert(ROOMS_WALL_JITTER);
                s.extra_doors.get_or_insert(ROOMS_EXTRA_DOORS);
            }
            Family::Maze => {
                s.corridor_width.get_or_insert(MAZE_CORRIDOR_WIDTH);
                s.wall_thickness.get_or_insert(DEFAULT_WALL_THICKNESS);
                s.algorithm.get_or_insert(MazeAlgorithm::Dfs);
                s.loops.get_or_insert(MAZE_LOOPS);
            }
            Family::Doors => {
                s.walls.get_or_insert(DOORS_WALLS);
                s.doors.get_or_insert(DOORS_DOORS);
                s.door_width.get_or_insert(DEFAULT_DOOR_WIDTH);
                s.wall_thickness.get_or_insert(DEFAULT_WALL_THICKNESS);
                s.door_offset.get_or_insert(DOORS_DOOR_OFFSET);
                s.orientation.get_or_insert(Orientation::Any);
            }
            Family::Crossing => {
                s.circle_radius.get_or_insert(self.default_circle_radius());
                s.movers.get_or_insert_with(crossing_movers);
            }
        }
        s
    }

    /// The default `circle_radius` of `crossing`: [`CROSSING_CIRCLE_SHARE`] of the world's
    /// smaller side.
    pub fn default_circle_radius(&self) -> f64 {
        (CROSSING_CIRCLE_SHARE * self.width.min(self.height) * 100.0).round() / 100.0
    }

    /// The family parameters given (`Some`), by key.
    pub fn given_parameters(&self) -> Vec<&'static str> {
        let given = [
            ("obstacles", self.obstacles.is_some()),
            ("density", self.density.is_some()),
            ("size", self.size.is_some()),
            ("rows", self.rows.is_some()),
            ("columns", self.columns.is_some()),
            ("door_width", self.door_width.is_some()),
            ("wall_thickness", self.wall_thickness.is_some()),
            ("wall_jitter", self.wall_jitter.is_some()),
            ("extra_doors", self.extra_doors.is_some()),
            ("corridor_width", self.corridor_width.is_some()),
            ("algorithm", self.algorithm.is_some()),
            ("loops", self.loops.is_some()),
            ("walls", self.walls.is_some()),
            ("doors", self.doors.is_some()),
            ("door_offset", self.door_offset.is_some()),
            ("orientation", self.orientation.is_some()),
            ("circle_radius", self.circle_radius.is_some()),
        ];
        given
            .into_iter()
            .filter_map(|(k, g)| g.then_some(k))
            .collect()
    }

    /// The spec as a `[maps]` table in TOML (what [`FamilySpec::from_toml`] reads back).
    pub fn to_toml(&self) -> String {
        #[derive(Serialize)]
        struct Wrapped<'a> {
            maps: &'a FamilySpec,
        }
        // Plain numbers, strings and arrays: serialising cannot fail.
        toml::to_string(&Wrapped { maps: self }).unwrap_or_default()
    }

    /// The default `obstacles` of `sparse` and `clutter`: the range for the 20 x 20 world
    /// ([`SPARSE_OBSTACLES`], [`CLUTTER_OBSTACLES`]) scaled with the world's area
    /// (`W H / 400`), rounded, at least 1.
    pub fn default_obstacles(&self) -> [u32; 2] {
        let base = match self.family {
            Family::Clutter => CLUTTER_OBSTACLES,
            _ => SPARSE_OBSTACLES,
        };
        let scale = self.width * self.height / (DEFAULT_SIZE * DEFAULT_SIZE);
        let lo = (f64::from(base[0]) * scale).round().clamp(1.0, 1000.0);
        let hi = (f64::from(base[1]) * scale).round().clamp(lo, 1000.0);
        // Finite and within [1, 1000] (NaN saturates to 0, for an unvalidated spec).
        [lo as u32, hi as u32]
    }

    /// The effective value of a parameter: given, else the family's default.
    pub(crate) fn door_width_or_default(&self) -> [f64; 2] {
        self.door_width.unwrap_or(DEFAULT_DOOR_WIDTH)
    }

    pub(crate) fn wall_thickness_or_default(&self) -> f64 {
        self.wall_thickness.unwrap_or(DEFAULT_WALL_THICKNESS)
    }

    /// The side range of `sparse` or `clutter` blocks.
    pub(crate) fn size_or_default(&self) -> [f64; 2] {
        let d = match self.family {
            Family::Clutter => CLUTTER_SIZE,
            _ => SPARSE_SIZE,
        };
        self.size.unwrap_or(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_known_ones() {
        for f in Family::ALL {
            assert_eq!(f.name().parse::<Family>().unwrap(), f);
            assert_eq!(f.to_string(), f.name());
        }
        let e = "forest".parse::<Family>().unwrap_err();
        assert!(e.to_string().contains("`forest`"), "{e}");
        assert!(e.to_string().contains("rooms, maze"), "{e}");
    }

    #[test]
    fn resolved_gives_exactly_the_family_parameters() {
        for f in Family::ALL {
            assert!(FamilySpec::new(f).given_parameters().is_empty());
            let s = FamilySpec::new(f).resolved();
            let mut given = s.given_parameters();
            let mut want: Vec<&str> = f.parameters().to_vec();
            if f == Family::Clutter {
                want.retain(|p| *p != "density");
            }
            given.sort_unstable();
            want.sort_unstable();
            assert_eq!(given, want, "{f}");
            assert_eq!(s.resolved(), s);
        }
    }

    #[test]
    fn default_counts_scale_with_the_area() {
        let at = |f, w: f64, h: f64| {
            FamilySpec {
                width: w,
                height: h,
                ..FamilySpec::new(f)
            }
            .default_obstacles()
        };
        assert_eq!(at(Family::Sparse, 20.0, 20.0), SPARSE_OBSTACLES);
        assert_eq!(at(Family::Sparse, 10.0, 10.0), [1, 2]);
        assert_eq!(at(Family::Clutter, 40.0, 20.0), [60, 80]);
        assert_eq!(at(Family::Sparse, 2.0, 2.0), [1, 1]);
        assert_eq!(at(Family::Clutter, 1000.0, 1000.0), [1000, 1000]);
    }

    #[test]
    fn to_toml_is_a_maps_table_without_unset_parameters() {
        let t = FamilySpec::new(Family::Maze).resolved().to_toml();
        assert!(t.starts_with("[maps]\nfamily = \"maze\"\n"), "{t}");
        assert!(t.contains("algorithm = \"dfs\""), "{t}");
        assert!(!t.contains("door_width"), "{t}");
    }
}
