//! ORCA for [`ReactiveKind::Orca`](super::ReactiveKind::Orca): one call of
//! `dodgy_2d::Agent::compute_avoiding_velocity` per step, with the movers as agents that
//! do not give way and the static obstacles (and the world's border) as polygons.

use std::borrow::Cow;

use dodgy_2d::{Agent, AvoidanceOptions, Obstacle, Vec2};
use rlpath_map::{Map, Point};

/// ORCA's horizons, in steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrcaSettings {
    /// How far ahead collisions with movers are avoided. Default 4.
    pub time_horizon: f32,
    /// How far ahead collisions with static obstacles are avoided. Default 1.
    pub obstacle_time_horizon: f32,
}

impl Default for OrcaSettings {
    fn default() -> Self {
        Self {
            time_horizon: 4.0,
            obstacle_time_horizon: 1.0,
        }
    }
}

/// ORCA's margin from the (already grown) obstacles: float slack, not clearance.
const OBSTACLE_HAIR: f32 = 1e-3;

fn v(p: Point) -> Vec2 {
    Vec2::new(p.x as f32, p.y as f32)
}

/// The avoiding move at `p` (current velocity `velocity`, wanted `preferred`) at time `t`.
pub fn avoid(
    s: &OrcaSettings,
    map: &Map,
    p: Point,
    velocity: Point,
    preferred: Point,
    t: f64,
    max_step: f64,
) -> Point {
    let r = map.robot_radius();
    let me = Agent {
        position: v(p),
        velocity: v(velocity),
        radius: r as f32,
        avoidance_responsibility: 1.0,
    };
    // Movers: discs round their rectangles, moving at their velocity of this step, taking
    // none of the avoidance (they do not see the robot).
    let neighbours: Vec<Cow<'_, Agent>> = map
        .movers()
        .iter()
        .map(|m| {
            let (c0, c1) = (m.centre(t), m.centre(t + 1.0));
            // The environment's test is the rectangle grown by the robot's radius into a
            // larger rectangle (square corners): the disc must hold its corners.
            let half = m.half_size();
            let grown = Point::new(half.x + r, half.y + r);
            Cow::Owned(Agent {
                position: v(c0),
                velocity: v(c1 - c0),
                radius: (grown.norm() - r) as f32,
                avoidance_responsibility: 1e-6,
            })
        })
        .collect();
    // Static obstacles as the environment tests them, grown by the robot's radius with
    // square corners, counter-clockwise (solid inside); the shrunk world's border
    // clockwise (solid outside); no margin beyond that but a hair.
    let mut obstacles: Vec<Cow<'_, Obstacle>> = map
        .grown_obstacles()
        .iter()
        .map(|r| {
            Cow::Owned(Obstacle::Closed {
                vertices: vec![
                    Vec2::new(r.min.x as f32, r.min.y as f32),
                    Vec2::new(r.max.x as f32, r.min.y as f32),
                    Vec2::new(r.max.x as f32, r.max.y as f32),
                    Vec2::new(r.min.x as f32, r.max.y as f32),
                ],
            })
        })
        .collect();
    let b = map.bounds();
    let (x0, y0, x1, y1) = (
        b.min.x as f32,
        b.min.y as f32,
        b.max.x as f32,
        b.max.y as f32,
    );
    obstacles.push(Cow::Owned(Obstacle::Closed {
        vertices: vec![
            Vec2::new(x0, y0),
            Vec2::new(x0, y1),
            Vec2::new(x1, y1),
            Vec2::new(x1, y0),
        ],
    }));
    let options = AvoidanceOptions {
        obstacle_margin: OBSTACLE_HAIR,
        time_horizon: s.time_horizon,
        obstacle_time_horizon: s.obstacle_time_horizon,
    };
    let out = me.compute_avoiding_velocity(
        &neighbours,
        &obstacles,
        v(preferred),
        max_step as f32,
        1.0,
        &options,
    );
    let a = Point::new(f64::from(out.x), f64::from(out.y));
    if a.is_finite() {
        a
    } else {
        Point::new(0.0, 0.0)
    }
}
