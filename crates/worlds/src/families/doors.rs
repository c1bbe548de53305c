//! `doors`: long walls across the world, each with narrow doors away from the straight
//! line between start and goal.
//!
//! `walls` walls of `wall_thickness` run from border to border (vertical walls from the
//! bottom to the top when `orientation` is `vertical`, horizontal ones when
//! `horizontal`, either per map when `any`), evenly spaced along the other axis and each
//! moved by up to a quarter of the space between two walls. The start is drawn in the
//! first band (between the border and the first wall), the goal in the last (which end
//! is the start is drawn too), at least `min_distance` apart. Then each wall gets its
//! count of doors from `doors`, each of free width drawn from `door_width` (rounded up to
//! 0.01), placed uniformly where it stays at least `door_offset` away from where the
//! straight start-goal line crosses the wall (the crossing taken over the wall grown by
//! the robot's clearance), and at least the narrowest door width away from the wall's
//! other doors; a door that would leave less than `wall_thickness` of wall at a border
//! moves flush to it. So the straight line is always blocked, and every wall can be
//! passed.

use rand::Rng;
use rlpath_core::FieldError;
use rlpath_map::{Point, Rect};

use crate::checks::{above, count_range, door_range, within};
use crate::layout::{
    count, flush, goal_region_free, q, q_up, uniform, wall, Failure, Layout, QUANTUM,
};
use crate::spec::{FamilySpec, Orientation, DOORS_DOORS, DOORS_DOOR_OFFSET, DOORS_WALLS};

/// Start/goal draws of one layout.
pub const PAIR_TRIES: usize = 200;
/// Draws of one door before the layout is given up.
pub const DOOR_TRIES: usize = 50;
/// A wall moves by up to this share of the even space between walls.
pub const WALL_SHIFT: f64 = 0.25;
/// The most walls, and doors per wall.
pub const MAX_WALLS: u32 = 20;
pub const MAX_DOORS: u32 = 10;

struct Params {
    walls: [u32; 2],
    doors: [u32; 2],
    door: [f64; 2],
    t: f64,
    offset: f64,
    orientation: Orientation,
}

fn params(spec: &FamilySpec) -> Params {
    Params {
        walls: spec.walls.unwrap_or(DOORS_WALLS),
        doors: spec.doors.unwrap_or(DOORS_DOORS),
        door: spec.door_width_or_default(),
        t: spec.wall_thickness_or_default(),
        offset: spec.door_offset.unwrap_or(DOORS_DOOR_OFFSET),
        orientation: spec.orientation.unwrap_or(Orientation::Any),
    }
}

/// The even space between walls (and between the border and the outer walls).
fn band(along: f64, k: u32, t: f64) -> f64 {
    (along - f64::from(k) * t) / f64::from(k + 1)
}

pub(crate) fn validate(spec: &FamilySpec) -> Result<(), FieldError> {
    let p = params(spec);
    let side = spec.width.min(spec.height);
    let r = spec.robot_radius;
    count_range("maps.walls", p.walls, 1, MAX_WALLS)?;
    count_range("maps.doors", p.doors, 1, MAX_DOORS)?;
    above("maps.wall_thickness", p.t, 0.0, side / 4.0)?;
    door_range("maps.door_width", p.door, r, side)?;
    within("maps.door_offset", p.offset, 0.0, side)?;
    let ways: &[(&str, f64, f64)] = match p.orientation {
        Orientation::Vertical => &[("vertical", spec.width, spec.height)],
        Orientation::Horizontal => &[("horizontal", spec.height, spec.width)],
        Orientation::Any => &[
            ("vertical", spec.width, spec.height),
            ("horizontal", spec.height, spec.width),
        ],
    };
    for &(way, along, across) in ways {
        let k = p.walls[1];
        let least = band(along, k, p.t) * (1.0 - 2.0 * WALL_SHIFT) - QUANTUM;
        if least <= 2.0 * r {
            return Err(FieldError::new(
                "maps.walls",
                format!(
                    "up to {k} is too many {way} walls of thickness {} for a world {along} \
                     across: the space between two can be as narrow as {least:.2}, too narrow \
                     for the robot (2 x robot_radius = {}); use fewer walls, thinner walls or a \
                     larger world",
                    p.t,
                    2.0 * r
                ),
            ));
        }
        let n = f64::from(p.doors[1]);
        let need = n * p.door[1] + (n - 1.0) * p.door[0] + 2.0 * p.offset;
        if need >= across {
            return Err(FieldError::new(
                "maps.doors",
                format!(
                    "up to {} is too many: doors of width up to {} with door_offset {} do not \
                     fit on a {way} wall {across} long; use fewer or narrower doors or a smaller \
                     door_offset",
                    p.doors[1], p.door[1], p.offset
                ),
            ));
        }
    }
    Ok(())
}

/// The start and goal, in (along, across) coordinates, or `None` after the tries.
#[allow(clippy::too_many_arguments)]
fn draw_pair<R: Rng + ?Sized>(
    rng: &mut R,
    spec: &FamilySpec,
    first_end: f64,
    last_start: f64,
    along: f64,
    across: f64,
    world: impl Fn(f64, f64) -> Point,
    grown_walls: &[Rect],
) -> Option<((f64, f64), (f64, f64))> {
    let r = spec.robot_radius;
    for k in 0..PAIR_TRIES {
        let a = (
            q(uniform(rng, r, first_end - r)),
            q(uniform(rng, r, across - r)),
        );
        let b = (
            q(uniform(rng, last_start + r, along - r)),
            q(uniform(rng, r, across - r)),
        );
        let (s, g) = if rng.random_bool(0.5) { (a, b) } else { (b, a) };
        let (ps, pg) = (world(s.0, s.1), world(g.0, g.1));
        let d = ps.dist(pg);
        if d < spec.min_distance || d <= spec.goal_tolerance {
            continue;
        }
        // The first half of the tries insist on a goal region clear of the walls.
        if k < PAIR_TRIES / 2 && !goal_region_free(grown_walls, pg, spec.goal_tolerance) {
            continue;
        }
        return Some((s, g));
    }
    None
}

/// Doors on one wall at `[p, p + t]` (along), away from the crossing of the line `s-g`.
fn doors_on<R: Rng + ?Sized>(
    rng: &mut R,
    p: &Params,
    r: f64,
    at: f64,
    across: f64,
    s: (f64, f64),
    g: (f64, f64),
) -> Result<Vec<(f64, f64)>, Failure> {
    let v_at = |u: f64| s.1 + (u - s.0) * (g.1 - s.1) / (g.0 - s.0);
    let (va, vb) = (v_at(at - r), v_at(at + p.t + r));
    let (lo, hi) = (va.min(vb) - p.offset, va.max(vb) + p.offset);
    let n = count(rng, p.doors);
    let mut gaps: Vec<(f64, f64)> = Vec::with_capacity(n as usize);
    for _ in 0..n {
        let placed = (0..DOOR_TRIES).find_map(|_| {
            let w = q_up(uniform(rng, p.door[0], p.door[1])).min(across);
            // A door [a, a + w] below the crossing (a in [0, below]) or above it (a in
            // [hi, above]), each side chosen in proportion to its room.
            let (below, above) = (lo - w, across - w);
            let w1 = if below >= 0.0 { below + QUANTUM } else { 0.0 };
            let w2 = if above >= hi {
                above - hi + QUANTUM
            } else {
                0.0
            };
            if w1 + w2 == 0.0 {
                return None;
            }
            let a = if uniform(rng, 0.0, w1 + w2) < w1 {
                q(uniform(rng, 0.0, below))
            } else {
                q(uniform(rng, hi, above))
            };
            let a = flush(a, w, 0.0, across, p.t);
            let fits = a >= 0.0 && a + w <= across + 1e-9 && (a + w <= lo || a >= hi);
            let apart = gaps
                .iter()
                .all(|&(b0, b1)| a + w + p.door[0] <= b0 || a >= b1 + p.door[0]);
            (fits && apart).then_some((a, a + w))
        });
        gaps.push(placed.ok_or(Failure::Placement)?);
    }
    Ok(gaps)
}

pub(crate) fn layout<R: Rng + ?Sized>(spec: &FamilySpec, rng: &mut R) -> Result<Layout, Failure> {
    let p = params(spec);
    let r = spec.robot_radius;
    let vertical = match p.orientation {
        Orientation::Vertical => true,
        Orientation::Horizontal => false,
        Orientation::Any => rng.random_bool(0.5),
    };
    let (along, across) = if vertical {
        (spec.width, spec.height)
    } else {
        (spec.height, spec.width)
    };
    let world = |u: f64, v: f64| {
        if vertical {
            Point::new(u, v)
        } else {
            Point::new(v, u)
        }
    };
    let k = count(rng, p.walls);
    let b = band(along, k, p.t);
    let at: Vec<f64> = (0..k)
        .map(|m| {
            let even = f64::from(m + 1) * b + f64::from(m) * p.t;
            q(even + uniform(rng, -WALL_SHIFT, WALL_SHIFT) * b)
        })
        .collect();
    let (Some(&first), Some(&last)) = (at.first(), at.last()) else {
        return Err(Failure::Placement);
    };
    let grown: Vec<Rect> = at
        .iter()
        .flat_map(|&u| wall(vertical, u, u + p.t, 0.0, across, &[]))
        .map(|w| w.grown(r))
        .collect();
    let (s, g) = draw_pair(rng, spec, first, last + p.t, along, across, world, &grown)
        .ok_or(Failure::PairTooClose)?;
    let mut obstacles = Vec::new();
    for &u in &at {
        let gaps = doors_on(rng, &p, r, u, across, s, g)?;
        obstacles.extend(wall(vertical, u, u + p.t, 0.0, across, &gaps));
    }
    Ok(Layout {
        obstacles,
        pair: Some((world(s.0, s.1), world(g.0, g.1))),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::Family;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn every_wall_has_its_doors_off_the_line() {
        let spec = FamilySpec {
            walls: Some([2, 2]),
            doors: Some([1, 1]),
            orientation: Some(Orientation::Vertical),
            ..FamilySpec::new(Family::Doors)
        };
        validate(&spec).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..20 {
            let l = layout(&spec, &mut rng).unwrap();
            let (s, g) = l.pair.unwrap();
            // Start and goal lie on either side of both walls.
            for o in &l.obstacles {
                assert!(
                    s.x.min(g.x) < o.min.x && o.max.x < s.x.max(g.x),
                    "{s:?} {g:?} {o:?}"
                );
            }
            // Each wall is two pieces, or one when its door touches a border.
            assert!((2..=4).contains(&l.obstacles.len()), "{:?}", l.obstacles);
        }
    }

    #[test]
    fn too_many_walls_or_doors_are_named() {
        let spec = FamilySpec {
            width: 10.0,
            height: 10.0,
            walls: Some([1, 9]),
            ..FamilySpec::new(Family::Doors)
        };
        assert_eq!(validate(&spec).unwrap_err().field, "maps.walls");
        let spec = FamilySpec {
            width: 10.0,
            height: 10.0,
            doors: Some([1, 6]),
            ..FamilySpec::new(Family::Doors)
        };
        assert_eq!(validate(&spec).unwrap_err().field, "maps.doors");
        let spec = FamilySpec {
            door_width: Some([0.4, 1.0]),
            ..FamilySpec::new(Family::Doors)
        };
        assert_eq!(validate(&spec).unwrap_err().field, "maps.door_width");
    }
}
