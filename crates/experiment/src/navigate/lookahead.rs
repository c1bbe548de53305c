//! The shield's look ahead among movers: a move is kept only if, after it, the robot can
//! still keep clear of every mover for [`SHIELD_HORIZON`] more steps.
//!
//! A one-step check lets the robot step where a mover will sweep over it next step, with
//! no move left that gets away (a mover as fast as the robot, coming along a corridor).
//! [`escapable`] searches the moves of the next steps (staying, or [`SHIELD_DIRECTIONS`]
//! directions at full and half length) depth first for one sequence that meets no
//! obstacle and no mover, each step checked exactly in continuous time as the
//! environment does; a position no mover can reach within the remaining steps (its
//! distance to each mover's grown rectangle more than the mover's speed times the steps)
//! is escapable by staying, so the search only runs near movers. The movers' courses are
//! part of the map, as for the one-step check.

use rlpath_map::{Map, Point};

use super::SHIELD_DIRECTIONS;

/// Steps after a move during which the shield makes sure the robot can keep clear of every
/// mover: 5 (3 until 2026-12-25; 5 kept a few more episodes free of strikes at speed 1,
/// BENCHMARKS.md, "The shield looks five steps ahead").
pub const SHIELD_HORIZON: u32 = 5;

/// The moves tried at each step of the search, in order: staying, then
/// [`SHIELD_DIRECTIONS`] directions at full and at half of `max_action`.
pub(crate) fn moves(max_action: f64) -> impl Iterator<Item = [f64; 2]> {
    std::iter::once([0.0, 0.0]).chain((0..2 * SHIELD_DIRECTIONS).map(move |k| {
        let angle = std::f64::consts::TAU * (k / 2) as f64 / SHIELD_DIRECTIONS as f64;
        let length = if k % 2 == 0 {
            max_action
        } else {
            0.5 * max_action
        };
        [angle.cos() * length, angle.sin() * length]
    }))
}

/// The step from `p` to `q` that begins at time `t` meets no obstacle and no mover.
pub(crate) fn step_free(map: &Map, p: Point, q: Point, t: f64) -> bool {
    map.segment_free(p, q) && !map.struck_by_mover(p, q, t)
}

/// No mover can reach the robot standing at `p` from time `t` within `steps` steps.
fn out_of_reach(map: &Map, p: Point, t: f64, steps: u32) -> bool {
    let r = map.robot_radius();
    map.movers().iter().all(|m| {
        let rect = m.rect_at(t, r);
        let dx = (rect.min.x - p.x).max(p.x - rect.max.x).max(0.0);
        let dy = (rect.min.y - p.y).max(p.y - rect.max.y).max(0.0);
        (dx * dx + dy * dy).sqrt() > m.speed() * f64::from(steps)
    })
}

/// Steps the look ahead may check for one decision (all its candidate moves together):
/// where the robot is cornered and no sequence is safe, the search would otherwise try
/// every one of `33^3` sequences for each candidate. Past it, a move counts as unsafe (the
/// shield then takes the nearest free move), so a decision costs at most a few
/// milliseconds.
pub const SHIELD_BUDGET: u32 = 20_000;

/// From `p` at time `t`, some `steps` moves in a row meet no obstacle and no mover, found
/// within `budget` step checks (each check spends one; an exhausted budget answers no).
pub(crate) fn escapable(
    map: &Map,
    p: Point,
    t: f64,
    steps: u32,
    max_action: f64,
    budget: &mut u32,
) -> bool {
    if steps == 0 || out_of_reach(map, p, t, steps) {
        return true;
    }
    moves(max_action).any(|[dx, dy]| {
        if *budget == 0 {
            return false;
        }
        *budget -= 1;
        let q = Point::new(p.x + dx, p.y + dy);
        step_free(map, p, q, t) && escapable(map, q, t + 1.0, steps - 1, max_action, budget)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rlpath_map::parse_map;

    /// A corridor 2 high along y = 5 with a mover as wide as it coming from the right at
    /// the robot's speed.
    fn corridor(speed: f64) -> Map {
        parse_map(
            &format!(
                "name = \"corridor\"\nwidth = 20.0\nheight = 10.0\nrobot_radius = 0.25\n\
                 start = [2.0, 5.0]\ngoal = [18.0, 5.0]\n\
                 [[obstacles]]\nmin = [0.0, 0.0]\nmax = [20.0, 4.0]\n\
                 [[obstacles]]\nmin = [0.0, 6.0]\nmax = [20.0, 10.0]\n\
                 [[movers]]\nsize = [1.0, 1.9]\npath = [[19.0, 5.0], [1.0, 5.0]]\n\
                 speed = {speed}\nmode = \"bounce\"\n"
            ),
            None,
        )
        .expect("valid corridor")
    }

    #[test]
    fn a_mover_far_away_leaves_every_position_escapable() {
        let map = corridor(1.0);
        assert!(out_of_reach(
            &map,
            Point::new(2.0, 5.0),
            0.0,
            SHIELD_HORIZON
        ));
        // Out of reach: no step needs checking at all.
        assert!(escapable(
            &map,
            Point::new(2.0, 5.0),
            0.0,
            SHIELD_HORIZON,
            1.0,
            &mut 0
        ));
    }

    #[test]
    fn a_mover_filling_the_corridor_leaves_no_escape_close_in_front_of_it() {
        let map = corridor(1.0);
        // At time 10 the mover's centre is at x = 9; its grown front edge at 8.25.
        let t = 10.0;
        // 1.25 in front of it: running away at full speed keeps the gap.
        let near = Point::new(7.0, 5.0);
        let mut budget = SHIELD_BUDGET;
        assert!(
            escapable(&map, near, t, 2, 1.0, &mut budget),
            "running ahead of it keeps the gap"
        );
        // From a mover twice as fast there is no way out: it catches up in the second step.
        let fast = corridor(2.0);
        let t_fast = 5.0; // centre at x = 9 again
        budget = SHIELD_BUDGET;
        assert!(!escapable(&fast, near, t_fast, 2, 1.0, &mut budget));
        // The whole tree of two steps was searched: 33 moves, then 33 after each free one.
        assert!(SHIELD_BUDGET - budget > 33, "{budget}");
        // Far enough ahead of the fast one, two steps are still safe.
        assert!(escapable(
            &fast,
            Point::new(2.0, 5.0),
            t_fast,
            2,
            1.0,
            &mut budget
        ));
    }

    #[test]
    fn an_exhausted_budget_answers_no() {
        let fast = corridor(2.0);
        let near = Point::new(7.0, 5.0);
        // Running ahead of the slow one is safe, but not found in 0 or 1 checks.
        let slow = corridor(1.0);
        assert!(escapable(&slow, near, 10.0, 2, 1.0, &mut 1000));
        assert!(!escapable(&slow, near, 10.0, 2, 1.0, &mut 0));
        assert!(!escapable(&fast, near, 5.0, 2, 1.0, &mut 1000));
    }

    #[test]
    fn the_moves_start_with_staying_and_stay_within_max_action() {
        let m: Vec<[f64; 2]> = moves(0.8).collect();
        assert_eq!(m.len(), 1 + 2 * SHIELD_DIRECTIONS);
        assert_eq!(m[0], [0.0, 0.0]);
        for [x, y] in m {
            assert!((x * x + y * y).sqrt() <= 0.8 + 1e-12);
        }
    }
}
