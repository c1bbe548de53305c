//! [`FamilySpec::generate`]: map `index` of a split, from its own random stream.
//!
//! Up to [`LAYOUT_TRIES`] layouts are drawn one after the other from the map's stream
//! (`split::map_rng`); for each, the family places the obstacles (and, for `doors`, the
//! start and goal), then up to [`PAIR_TRIES`] start/goal pairs are drawn on it
//! (`pair::find_pair`), of which at most [`PLANS_PER_LAYOUT`] may turn out unreachable
//! before the next layout. The first layout with a pair is the map; when every layout
//! fails the error names the most likely parameter.

use rlpath_map::{Map, MapSpec, ObstacleSpec, Point, Rect};
use rlpath_planners::exact_shortest_path;

use crate::error::WorldsError;
use crate::families;
use crate::layout::Failure;
use crate::movers::{draw_movers, MOVER_TRIES};
use crate::pair::{find_pair, PairStats};
use crate::spec::{Family, FamilySpec};
use crate::split::{map_rng, Split};

/// Layouts drawn for one map before giving up.
pub const LAYOUT_TRIES: usize = 20;
/// Start/goal draws on one layout.
pub const PAIR_TRIES: usize = 500;
/// Unreachable pairs on one layout before the next layout.
pub const PLANS_PER_LAYOUT: usize = 3;

/// A generated map (with its start and goal) and its exact shortest path.
#[derive(Clone, Debug)]
pub struct Generated {
    pub map: Map,
    /// The exact shortest path's length, start to goal (`exact_shortest_path`).
    pub optimal_length: f64,
    /// Its waypoints, from exactly the start to exactly the goal.
    pub optimal_path: Vec<Point>,
}

#[derive(Default)]
struct Stats {
    placement: usize,
    pair: PairStats,
}

fn obstacle_spec(r: &Rect) -> ObstacleSpec {
    ObstacleSpec {
        min: r.min.to_array(),
        max: r.max.to_array(),
    }
}

impl FamilySpec {
    /// The name of map `index` of `split` under `seed`: `rooms-train-7-000012`.
    pub fn map_name(&self, split: Split, seed: u64, index: u64) -> String {
        format!("{}-{}-{seed}-{index:06}", self.family, split)
    }

    /// Map `index` of `split` under `seed`: always the same map for the same spec, split,
    /// seed and index; never drawn from the stream of another split or index.
    ///
    /// # Errors
    /// [`WorldsError::Invalid`] when the spec does not validate;
    /// [`WorldsError::IndexTooLarge`]; [`WorldsError::Exhausted`] when no layout in
    /// [`LAYOUT_TRIES`] gave a map, naming the likely parameter.
    pub fn generate(&self, split: Split, seed: u64, index: u64) -> Result<Generated, WorldsError> {
        self.validate().map_err(WorldsError::invalid)?;
        let spec = self.resolved();
        let mut rng = map_rng(spec.family, split, seed, index)?;
        let name = self.map_name(split, seed, index);
        let mut stats = Stats::default();
        for _ in 0..LAYOUT_TRIES {
            let layout = match families::layout(&spec, &mut rng) {
                Ok(l) => l,
                Err(Failure::Placement) => {
                    stats.placement += 1;
                    continue;
                }
                Err(Failure::PairTooClose) => {
                    stats.pair.too_close += 1;
                    continue;
                }
            };
            let template = MapSpec {
                name: name.clone(),
                width: spec.width,
                height: spec.height,
                robot_radius: spec.robot_radius,
                start: [0.0, 0.0],
                goal: [0.0, 0.0],
                goal_tolerance: spec.goal_tolerance,
                obstacles: layout.obstacles.iter().map(obstacle_spec).collect(),
                movers: Vec::new(),
            };
            let found = match layout.pair {
                Some((s, g)) => {
                    let map = Map::new(MapSpec {
                        start: s.to_array(),
                        goal: g.to_array(),
                        ..template
                    })
                    .map_err(|source| WorldsError::Bug {
                        name: name.clone(),
                        source: Box::new(source),
                    })?;
                    match exact_shortest_path(&map) {
                        Ok(plan) => Some((map, plan)),
                        Err(_) => {
                            stats.pair.unreachable += 1;
                            None
                        }
                    }
                }
                None => find_pair(
                    &template,
                    spec.min_distance,
                    &mut rng,
                    PAIR_TRIES,
                    PLANS_PER_LAYOUT,
                    &mut stats.pair,
                ),
            };
            if let Some((mut map, plan)) = found {
                if let Some(ranges) = &spec.movers {
                    let crossing = spec.family == Family::Crossing;
                    let movers = if crossing {
                        families::crossing::draw_movers(
                            &spec,
                            ranges,
                            map.start(),
                            map.goal(),
                            &mut rng,
                        )
                    } else {
                        draw_movers(
                            ranges,
                            (spec.width, spec.height),
                            spec.robot_radius,
                            map.start(),
                            map.goal(),
                            &plan.waypoints,
                            &mut rng,
                        )
                    }
                    .ok_or_else(|| WorldsError::Exhausted {
                        name: name.clone(),
                        field: "maps.movers",
                        layouts: 1,
                        detail: if crossing {
                            format!(
                                "no set of movers clear of the start, the goal and one \
                                 another in {} draws",
                                families::crossing::SET_TRIES
                            )
                        } else {
                            format!(
                                "no mover crossing the shortest path clear of the start \
                                 and the goal in {MOVER_TRIES} draws"
                            )
                        },
                        hint: "fewer, smaller or slower movers (maps.movers.count, \
                               maps.movers.size, maps.movers.speed)"
                            .into(),
                    })?;
                    map = Map::new(MapSpec {
                        movers,
                        ..map.spec().clone()
                    })
                    .map_err(|source| WorldsError::Bug {
                        name: name.clone(),
                        source: Box::new(source),
                    })?;
                }
                return Ok(Generated {
                    map,
                    optimal_length: plan.length,
                    optimal_path: plan.waypoints,
                });
            }
        }
        Err(exhausted(&spec, name, &stats))
    }
}

/// The error after every layout failed, naming the likely parameter.
fn exhausted(spec: &FamilySpec, name: String, stats: &Stats) -> WorldsError {
    let blocks = matches!(spec.family, Family::Sparse | Family::Clutter);
    let count_field = if spec.density.is_some() {
        "maps.density"
    } else {
        "maps.obstacles"
    };
    let p = &stats.pair;
    let (field, hint) = if stats.placement * 2 > LAYOUT_TRIES {
        if blocks {
            (
                count_field,
                "the blocks do not fit without overlapping: ask for fewer or smaller blocks \
                 (`maps.size`), or a larger world",
            )
        } else {
            (
                "maps.doors",
                "the doors do not fit beside the start-goal line: ask for fewer or narrower \
                 doors, or a smaller `maps.door_offset`",
            )
        }
    } else if blocks
        && (p.unreachable > p.too_close || p.not_free > 10 * (p.too_close + p.unreachable))
    {
        (
            count_field,
            "the obstacles leave too little connected free space for a start and a goal: \
             ask for fewer or smaller obstacles",
        )
    } else {
        (
            "maps.min_distance",
            "start and goal can hardly be placed that far apart in the free space: lower it",
        )
    };
    WorldsError::Exhausted {
        name,
        field,
        layouts: LAYOUT_TRIES,
        detail: format!(
            "{} layouts whose obstacles did not fit, {}",
            stats.placement,
            p.describe()
        ),
        hint: hint.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_carry_family_split_seed_and_index() {
        let s = FamilySpec::new(Family::Rooms);
        assert_eq!(s.map_name(Split::Train, 7, 12), "rooms-train-7-000012");
        assert_eq!(
            s.map_name(Split::Validation, 0, 1_234_567),
            "rooms-validation-0-1234567"
        );
    }

    #[test]
    fn a_map_is_valid_and_its_length_is_the_exact_one() {
        for f in Family::ALL {
            let g = FamilySpec::new(f).generate(Split::Train, 0, 0).unwrap();
            let plan = exact_shortest_path(&g.map).unwrap();
            assert_eq!(plan.length, g.optimal_length, "{f}");
            assert_eq!(plan.waypoints, g.optimal_path, "{f}");
            assert!(g.map.straight_line_length() >= 5.0, "{f}");
            assert_eq!(g.map.name(), format!("{f}-train-0-000000"));
        }
    }
}
