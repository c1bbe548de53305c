//! Shared test helpers: map1's goal scaling and reward, and synthetic episodes whose
//! observations identify their origin.

use std::sync::OnceLock;

use proptest::prelude::*;
use rlpath_env::{ObservationBuilder, ObservationConfig, RewardFn};
use rlpath_map::{parse_map, Map, Point};
use rlpath_replay::{Capacity, Episode, GoalStrategy, HerBuffer, HerConfig};

pub const REWARD: RewardFn = RewardFn {
    r_goal: 10.0,
    r_collision: -10.0,
    r_step: -1.0,
    tolerance: 0.5,
};

pub const ACT_DIM: usize = 2;

pub fn map1() -> Map {
    parse_map(
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps/map1.toml")),
        None,
    )
    .expect("map1 parses")
}

/// Goal scaling on map1 (built once: parsing the map is the slow part).
pub fn goals() -> ObservationBuilder {
    static GOALS: OnceLock<ObservationBuilder> = OnceLock::new();
    GOALS
        .get_or_init(|| {
            ObservationBuilder::new(ObservationConfig::Position, &map1()).expect("builder")
        })
        .clone()
}

pub fn her(
    strategy: GoalStrategy,
    k: u32,
    capacity: Capacity,
    observation_dim: usize,
) -> HerBuffer {
    HerBuffer::new(
        HerConfig {
            strategy,
            k,
            capacity,
            n_step: 1,
            priority: None,
            ..HerConfig::default()
        },
        0.98,
        observation_dim,
        ACT_DIM,
        REWARD,
        goals(),
    )
    .expect("valid buffer")
}

/// The scaled goal as the agent sees it.
pub fn scaled(goal: Point) -> [f32; 2] {
    static GOALS: OnceLock<ObservationBuilder> = OnceLock::new();
    let mut out = [0.0; 2];
    GOALS
        .get_or_init(goals)
        .write_goal(Point::default(), goal, &mut out);
    out
}

/// A code that identifies step `t` of episode `id`, stored as the first observation
/// component (exact in f32 for the sizes used here).
pub fn code(id: u64, t: usize) -> f32 {
    (id * 1000 + t as u64) as f32
}

pub fn decode(c: f32) -> (u64, usize) {
    let c = c as u64;
    (c / 1000, (c % 1000) as usize)
}

/// An episode with the given achieved goals (`T + 1` of them) and collided flags (`T`),
/// whose observation `o_t` starts with `code(id, t)` and whose action `a_t` is
/// `[code(id, t), -code(id, t)]`.
pub fn episode(
    id: u64,
    desired: Point,
    achieved: &[Point],
    collided: &[bool],
    observation_dim: usize,
) -> Episode {
    assert_eq!(achieved.len(), collided.len() + 1);
    let obs = |t: usize| {
        let mut o = vec![0.25; observation_dim];
        o[0] = code(id, t);
        o
    };
    let mut ep = Episode::new(desired, &obs(0), achieved[0]);
    for (t, &c) in collided.iter().enumerate() {
        ep.push_step(
            &[code(id, t), -code(id, t)],
            &obs(t + 1),
            achieved[t + 1],
            c,
        );
    }
    ep
}

/// An episode of `steps` steps moving along +x from `(1, 1)` in steps of 0.01.
pub fn line_episode(id: u64, steps: usize, observation_dim: usize) -> Episode {
    let achieved: Vec<Point> = (0..=steps)
        .map(|t| Point::new(1.0 + t as f64 * 0.01, 1.0))
        .collect();
    episode(
        id,
        Point::new(15.0, 15.0),
        &achieved,
        &vec![false; steps],
        observation_dim,
    )
}

/// The discount of [`nstep_buffer`].
pub const GAMMA: f64 = 0.9;

/// A HER buffer (future strategy, `k`, 100 episodes) with `n_step`-step returns at [`GAMMA`].
pub fn nstep_buffer(n_step: u32, k: u32) -> HerBuffer {
    HerBuffer::new(
        HerConfig {
            strategy: GoalStrategy::Future,
            k,
            capacity: Capacity::Episodes(100),
            n_step,
            priority: None,
            ..HerConfig::default()
        },
        GAMMA,
        2,
        ACT_DIM,
        REWARD,
        goals(),
    )
    .expect("valid buffer")
}

/// A point of an 8 x 8 lattice of spacing 0.4 from (1, 1), so that goals are often reached.
pub fn point() -> impl Strategy<Value = Point> {
    (0u8..8, 0u8..8)
        .prop_map(|(x, y)| Point::new(1.0 + f64::from(x) * 0.4, 1.0 + f64::from(y) * 0.4))
}
