//! `rooms`: a grid of rooms (`columns` x `rows`, each drawn from its range) separated by
//! walls of `wall_thickness` that run from border to border, joined by doors.
//!
//! The wall lines are evenly spaced, then each moves by up to `wall_jitter / 2` of a
//! room's side (so a room is at least `1 - wall_jitter` of the even size). Doors: the
//! shared walls of neighbouring rooms, in random order, build a spanning tree (Kruskal),
//! and each tree wall gets a door, so every room is reachable; every other shared wall
//! gets one with probability `extra_doors`. A door's free width is drawn from
//! `door_width` (rounded up to 0.01), its place uniformly along the shared wall; a door
//! that would leave less than `wall_thickness` of wall at an end moves flush to it. A wall
//! line is one obstacle per piece between its doors, so a map has
//! `(columns - 1) + (rows - 1) + doors` obstacles.

use rand::seq::SliceRandom;
use rand::Rng;
use rlpath_core::FieldError;
use rlpath_map::Rect;

use crate::checks::{above, count_range, door_range, within};
use crate::layout::{count, flush, q, q_up, uniform, wall, DisjointSets, Failure, Layout, QUANTUM};
use crate::spec::{FamilySpec, ROOMS_COLUMNS, ROOMS_EXTRA_DOORS, ROOMS_ROWS, ROOMS_WALL_JITTER};

/// The most rooms along one side.
pub const MAX_ROOMS_PER_SIDE: u32 = 50;
/// The largest `wall_jitter`.
pub const MAX_WALL_JITTER: f64 = 0.45;

struct Params {
    rows: [u32; 2],
    columns: [u32; 2],
    door: [f64; 2],
    t: f64,
    jitter: f64,
    extra: f64,
}

fn params(spec: &FamilySpec) -> Params {
    Params {
        rows: spec.rows.unwrap_or(ROOMS_ROWS),
        columns: spec.columns.unwrap_or(ROOMS_COLUMNS),
        door: spec.door_width_or_default(),
        t: spec.wall_thickness_or_default(),
        jitter: spec.wall_jitter.unwrap_or(ROOMS_WALL_JITTER),
        extra: spec.extra_doors.unwrap_or(ROOMS_EXTRA_DOORS),
    }
}

/// The even side of a room with `n` rooms of a side `len`.
fn room_side(len: f64, n: u32, t: f64) -> f64 {
    (len - f64::from(n - 1) * t) / f64::from(n)
}

pub(crate) fn validate(spec: &FamilySpec) -> Result<(), FieldError> {
    let p = params(spec);
    let side = spec.width.min(spec.height);
    count_range("maps.rows", p.rows, 1, MAX_ROOMS_PER_SIDE)?;
    count_range("maps.columns", p.columns, 1, MAX_ROOMS_PER_SIDE)?;
    if p.rows[0] * p.columns[0] < 2 {
        return Err(FieldError::new(
            "maps.rows",
            format!(
                "and `maps.columns` start at {} and {}: a map could be a single room without \
                 walls; let one of them start at 2",
                p.rows[0], p.columns[0]
            ),
        ));
    }
    above("maps.wall_thickness", p.t, 0.0, side / 4.0)?;
    within("maps.wall_jitter", p.jitter, 0.0, MAX_WALL_JITTER)?;
    within("maps.extra_doors", p.extra, 0.0, 1.0)?;
    door_range("maps.door_width", p.door, spec.robot_radius, side)?;
    for (field, what, n, len) in [
        ("maps.columns", "columns", p.columns[1], spec.width),
        ("maps.rows", "rows", p.rows[1], spec.height),
    ] {
        let least = room_side(len, n, p.t) * (1.0 - p.jitter) - QUANTUM;
        if least < p.door[1] {
            return Err(FieldError::new(
                field,
                format!(
                    "up to {n} is too many for a world {len} across: with wall_thickness {} and \
                     wall_jitter {} a room can be as narrow as {least:.2}, narrower than the \
                     widest door ({}); use fewer {what}, a larger world, thinner walls, less \
                     jitter or narrower doors",
                    p.t, p.jitter, p.door[1]
                ),
            ));
        }
    }
    Ok(())
}

/// The lower edges of the `n - 1` wall lines across a side of length `len`.
fn wall_lines<R: Rng + ?Sized>(rng: &mut R, len: f64, n: u32, t: f64, jitter: f64) -> Vec<f64> {
    let room = room_side(len, n, t);
    (0..n - 1)
        .map(|k| {
            let even = f64::from(k + 1) * room + f64::from(k) * t;
            q(even + uniform(rng, -jitter, jitter) * room / 2.0)
        })
        .collect()
}

/// The rooms' extents along a side, between the wall lines.
fn extents(lines: &[f64], len: f64, t: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(lines.len() + 1);
    let mut from = 0.0;
    for &l in lines {
        out.push((from, l));
        from = l + t;
    }
    out.push((from, len));
    out
}

/// A shared wall between two rooms: which line (vertical or horizontal, its index), the
/// stretch along it, and the two rooms.
struct Shared {
    vertical: bool,
    line: usize,
    span: (f64, f64),
    rooms: (usize, usize),
}

pub(crate) fn layout<R: Rng + ?Sized>(spec: &FamilySpec, rng: &mut R) -> Result<Layout, Failure> {
    let p = params(spec);
    let cols = count(rng, p.columns);
    let rows = count(rng, p.rows);
    let xl = wall_lines(rng, spec.width, cols, p.t, p.jitter);
    let yl = wall_lines(rng, spec.height, rows, p.t, p.jitter);
    let (xs, ys) = (
        extents(&xl, spec.width, p.t),
        extents(&yl, spec.height, p.t),
    );
    let (cols, rows) = (cols as usize, rows as usize);
    let room = |i: usize, j: usize| j * cols + i;
    let mut shared = Vec::new();
    for (j, &span) in ys.iter().enumerate() {
        for i in 0..cols - 1 {
            shared.push(Shared {
                vertical: true,
                line: i,
                span,
                rooms: (room(i, j), room(i + 1, j)),
            });
        }
    }
    for j in 0..rows - 1 {
        for (i, &span) in xs.iter().enumerate() {
            shared.push(Shared {
                vertical: false,
                line: j,
                span,
                rooms: (room(i, j), room(i, j + 1)),
            });
        }
    }
    shared.shuffle(rng);
    let mut sets = DisjointSets::new(cols * rows);
    let mut v_doors = vec![Vec::new(); cols - 1];
    let mut h_doors = vec![Vec::new(); rows - 1];
    for s in &shared {
        let tree = sets.join(s.rooms.0, s.rooms.1);
        let extra = rng.random_bool(p.extra);
        if !(tree || extra) {
            continue;
        }
        let (lo, hi) = s.span;
        let w = q_up(uniform(rng, p.door[0], p.door[1])).min(hi - lo);
        let a = flush(q(uniform(rng, lo, hi - w)), w, lo, hi, p.t);
        let doors = if s.vertical {
            &mut v_doors[s.line]
        } else {
            &mut h_doors[s.line]
        };
        doors.push((a, a + w));
    }
    let mut obstacles: Vec<Rect> = Vec::new();
    for (l, doors) in xl.iter().zip(&v_doors) {
        obstacles.extend(wall(true, *l, l + p.t, 0.0, spec.height, doors));
    }
    for (l, doors) in yl.iter().zip(&h_doors) {
        obstacles.extend(wall(false, *l, l + p.t, 0.0, spec.width, doors));
    }
    Ok(Layout {
        obstacles,
        pair: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::Family;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_two_by_two_grid_has_at_least_three_doors() {
        let spec = FamilySpec {
            rows: Some([2, 2]),
            columns: Some([2, 2]),
            extra_doors: Some(0.0),
            ..FamilySpec::new(Family::Rooms)
        };
        validate(&spec).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let l = layout(&spec, &mut rng).unwrap();
        // Two wall lines cut by the three doors of a spanning tree of four rooms.
        assert_eq!(l.obstacles.len(), 2 + 3, "{:?}", l.obstacles);
    }

    #[test]
    fn too_many_rooms_for_the_world_name_the_side() {
        let spec = FamilySpec {
            width: 10.0,
            columns: Some([2, 8]),
            ..FamilySpec::new(Family::Rooms)
        };
        let e = validate(&spec).unwrap_err();
        assert_eq!(e.field, "maps.columns");
        assert!(e.reason.contains("up to 8 is too many"), "{e}");
        let spec = FamilySpec {
            door_width: Some([0.5, 1.0]),
            ..FamilySpec::new(Family::Rooms)
        };
        assert_eq!(validate(&spec).unwrap_err().field, "maps.door_width");
    }
}
