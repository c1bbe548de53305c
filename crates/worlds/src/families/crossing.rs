//! `crossing`: CrowdNav's circle crossing (Chen et al. 2019, "Crowd-robot interaction"):
//! an open world, the robot from one end of a diameter of a circle centred in the world to
//! the other, while movers ("humans") cross the same circle between antipodal points.
//!
//! The robot's diameter is drawn at a uniform angle; its start and goal are its two ends
//! (so `min_distance` may be at most the circle's diameter). The movers come from
//! `[maps.movers]` (by default [`CROSSING_MOVERS`](crate::spec::CROSSING_MOVERS) of side
//! [`CROSSING_MOVER_SIZE`](crate::spec::CROSSING_MOVER_SIZE), speeds as usual; the course
//! `length` does not apply). Each mover starts on the circle at a uniform angle, clear by
//! its speed and one step of the robot's start and goal and clear of the other movers'
//! starts, and heads for the antipodal point (a set that breaks a rule of the map file,
//! as a mover covering the goal for good, is drawn again, up to [`SET_TRIES`] times). As in CrowdNav, the movers avoid
//! one another with ORCA (van den Berg et al. 2011, the `dodgy_2d` crate: discs holding
//! their squares, time horizon [`ORCA_HORIZON`] steps) and do not see the robot (its
//! "invisible" setting): their paths are simulated step by step among themselves when the
//! map is drawn, and each mover then travels its path at its speed, back and forth
//! (`bounce`). rlpath's movers keep a constant speed along their course, so where ORCA
//! slowed one down it arrives a little earlier than in the simulation: the paths are
//! ORCA's, the timing is the course's.

use std::borrow::Cow;

use dodgy_2d::{Agent, AvoidanceOptions, Vec2};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rlpath_core::FieldError;
use rlpath_map::{Mover, MoverMode, MoverSpec, Point};

use crate::layout::{count, q, uniform, Failure, Layout};
use crate::movers::{MoverRanges, MOVER_TRIES};
use crate::spec::FamilySpec;

/// ORCA's time horizon among the movers, in steps.
pub const ORCA_HORIZON: f32 = 8.0;
/// Simulated steps at most, as a multiple of the steps a straight crossing takes.
pub const SIMULATION_FACTOR: f64 = 4.0;
/// A simulated path's points closer than this to the line through their neighbours are
/// dropped (the course keeps its shape to within it).
pub const PATH_TOLERANCE: f64 = 0.01;

fn centre(spec: &FamilySpec) -> Point {
    Point::new(0.5 * spec.width, 0.5 * spec.height)
}

fn radius(spec: &FamilySpec) -> f64 {
    spec.circle_radius
        .unwrap_or_else(|| spec.default_circle_radius())
}

/// The circle fits inside the world with the robot's clearance, and `min_distance` fits
/// on its diameter.
pub(crate) fn validate(spec: &FamilySpec) -> Result<(), FieldError> {
    let room = 0.5 * spec.width.min(spec.height) - spec.robot_radius;
    let r = radius(spec);
    if !(r.is_finite() && r > 0.0 && r <= room) {
        return Err(FieldError::new(
            "maps.circle_radius",
            format!(
                "must be a number above 0 and at most {room} (half the world's smaller side \
                 less the robot's clearance), found {r}"
            ),
        ));
    }
    if spec.min_distance > 2.0 * r {
        return Err(FieldError::new(
            "maps.min_distance",
            format!(
                "must be at most the circle's diameter {} in family `crossing` (start and \
                 goal are the ends of a diameter), found {}",
                2.0 * r,
                spec.min_distance
            ),
        ));
    }
    Ok(())
}

/// No obstacle; the robot's start and goal at the ends of a diameter at a uniform angle.
pub(crate) fn layout<R: Rng + ?Sized>(spec: &FamilySpec, rng: &mut R) -> Result<Layout, Failure> {
    let (c, r) = (centre(spec), radius(spec));
    let a = rng.random_range(0.0..std::f64::consts::TAU);
    let on = |a: f64| Point::new(q(c.x + r * a.cos()), q(c.y + r * a.sin()));
    Ok(Layout {
        obstacles: Vec::new(),
        pair: Some((on(a), on(a + std::f64::consts::PI))),
    })
}

/// The movers of one `crossing` map whose robot goes from `start` to `goal`. `None` when
/// one could not be placed in [`MOVER_TRIES`] draws.
pub(crate) fn draw_movers(
    spec: &FamilySpec,
    ranges: &MoverRanges,
    start: Point,
    goal: Point,
    rng: &mut ChaCha8Rng,
) -> Option<Vec<MoverSpec>> {
    (0..SET_TRIES).find_map(|_| draw_set(spec, ranges, start, goal, rng))
}

/// Sets of movers drawn for one map before it is given up.
pub const SET_TRIES: usize = 20;

fn draw_set(
    spec: &FamilySpec,
    ranges: &MoverRanges,
    start: Point,
    goal: Point,
    rng: &mut ChaCha8Rng,
) -> Option<Vec<MoverSpec>> {
    let (c, r) = (centre(spec), radius(spec));
    let draw = |rng: &mut ChaCha8Rng, v: [f64; 2]| uniform(rng, v[0], v[1]);
    let count = count(rng, ranges.count);
    // (start, side, speed) of each mover.
    let mut placed: Vec<(Point, f64, f64)> = Vec::with_capacity(count as usize);
    for _ in 0..count {
        let found = (0..MOVER_TRIES).find_map(|_| {
            let side = draw(rng, ranges.size);
            let speed = draw(rng, ranges.speed);
            let a = rng.random_range(0.0..std::f64::consts::TAU);
            let p = Point::new(q(c.x + r * a.cos()), q(c.y + r * a.sin()));
            let clear = |o: Point, gap: f64| p.dist(o) > gap;
            // Beyond the corner of its square grown by the clearance, its speed and a step.
            let away = std::f64::consts::SQRT_2 * (0.5 * side + spec.robot_radius + speed + 1.0);
            (clear(start, away)
                && clear(goal, away)
                && placed
                    .iter()
                    .all(|&(o, s, _)| clear(o, 0.5 * std::f64::consts::SQRT_2 * (side + s))))
            .then_some((p, side, speed))
        })?;
        placed.push(found);
    }
    let goals: Vec<Point> = placed
        .iter()
        .map(|&(p, _, _)| Point::new(q(2.0 * c.x - p.x), q(2.0 * c.y - p.y)))
        .collect();
    let paths = simulate(&placed, &goals, 2.0 * r);
    let movers: Vec<MoverSpec> = placed
        .iter()
        .zip(paths)
        .map(|(&(_, side, speed), path)| MoverSpec {
            size: [side, side],
            path: path.iter().map(|p| p.to_array()).collect(),
            speed,
            mode: MoverMode::Bounce,
            phase: 0.0,
        })
        .collect();
    // The robot must be able to start and to finish.
    movers
        .iter()
        .all(|m| {
            let near = Mover::new(m)
                .rect_at(0.0, spec.robot_radius + m.speed + 1.0)
                .contains_open(start);
            !near && m.check(spec.robot_radius, start, goal).is_ok()
        })
        .then_some(movers)
}

/// ORCA among the movers, from their starts towards their goals, one step at a time; each
/// mover's positions, thinned to [`PATH_TOLERANCE`], at least two.
fn simulate(movers: &[(Point, f64, f64)], goals: &[Point], across: f64) -> Vec<Vec<Point>> {
    let fastest = movers.iter().map(|m| m.2).fold(0.0, f64::max);
    let steps = if fastest > 0.0 {
        (SIMULATION_FACTOR * across / fastest).ceil() as usize
    } else {
        0
    };
    let v = |p: Point| Vec2::new(p.x as f32, p.y as f32);
    let mut agents: Vec<Agent> = movers
        .iter()
        .map(|&(p, side, _)| Agent {
            position: v(p),
            velocity: Vec2::ZERO,
            radius: (0.5 * std::f64::consts::SQRT_2 * side) as f32,
            avoidance_responsibility: 1.0,
        })
        .collect();
    let mut paths: Vec<Vec<Point>> = movers.iter().map(|&(p, _, _)| vec![p]).collect();
    let options = AvoidanceOptions {
        obstacle_margin: 0.0,
        time_horizon: ORCA_HORIZON,
        obstacle_time_horizon: ORCA_HORIZON,
    };
    for _ in 0..steps {
        let mut arrived = true;
        let next: Vec<Vec2> = (0..agents.len())
            .map(|i| {
                let (pos, goal, speed) = (agents[i].position, v(goals[i]), movers[i].2 as f32);
                let to = goal - pos;
                let d = to.length();
                if d < 1e-3 {
                    return Vec2::ZERO;
                }
                arrived = false;
                let preferred = to * (speed.min(d) / d);
                let others: Vec<Cow<'_, Agent>> = agents
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, a)| Cow::Borrowed(a))
                    .collect();
                let out = agents[i].compute_avoiding_velocity(
                    &others,
                    &[],
                    preferred,
                    speed,
                    1.0,
                    &options,
                );
                if out.x.is_finite() && out.y.is_finite() {
                    out
                } else {
                    preferred
                }
            })
            .collect();
        if arrived {
            break;
        }
        for ((a, vel), path) in agents.iter_mut().zip(next).zip(paths.iter_mut()) {
            a.velocity = vel;
            a.position += vel;
            path.push(Point::new(f64::from(a.position.x), f64::from(a.position.y)));
        }
    }
    paths
        .into_iter()
        .zip(goals)
        .map(|(path, &goal)| {
            let mut thin = thin_path(&path);
            // It ends at its goal exactly (the simulation stops within a hair of it or
            // runs out of steps; either way the course is closed off at the goal).
            if thin.last().is_none_or(|&l| l.dist(goal) > 0.0) {
                thin.push(goal);
            }
            thin.iter()
                .map(|p| Point::new(q(p.x), q(p.y)))
                .collect::<Vec<_>>()
        })
        .map(|mut p: Vec<Point>| {
            p.dedup();
            if p.len() < 2 {
                let only = p.first().copied().unwrap_or(Point::new(0.0, 0.0));
                p = vec![only, only];
            }
            p
        })
        .collect()
}

/// Drops the points of `path` within [`PATH_TOLERANCE`] of the segment between the kept
/// point before and the next point (a greedy line simplification).
fn thin_path(path: &[Point]) -> Vec<Point> {
    let Some((&first, rest)) = path.split_first() else {
        return Vec::new();
    };
    let mut out = vec![first];
    for (k, &p) in rest.iter().enumerate() {
        let Some(&next) = rest.get(k + 1) else {
            out.push(p);
            break;
        };
        let a = *out.last().unwrap_or(&first);
        if distance_to_segment(p, a, next) > PATH_TOLERANCE {
            out.push(p);
        }
    }
    out
}

fn distance_to_segment(p: Point, a: Point, b: Point) -> f64 {
    let ab = b - a;
    let len2 = ab.x * ab.x + ab.y * ab.y;
    if len2 == 0.0 {
        return p.dist(a);
    }
    let t = (((p - a).x * ab.x + (p - a).y * ab.y) / len2).clamp(0.0, 1.0);
    p.dist(a + ab * t)
}
