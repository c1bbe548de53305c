//! HER sampling throughput: a batch of 256 with `future`, k = 4, from a buffer of 1000
//! episodes of 100 steps (observation_dim 2, so inputs of 4), the paper's setting.
//! Also the uniform `ReplayBuffer` with the same 100,000 transitions, for comparison, and
//! the navigator's setting (`configs/navigator.toml`): the `ego` observation with 32
//! readings and 8 visit sectors (inputs of 43), prioritised replay (alpha 0.6, beta 0.4)
//! and the square's symmetry, over the same number of transitions and over five times as
//! many (about what the navigator's buffer holds late in its training).
//!
//! Run: `cargo bench -p rlpath-bench --bench her_sample`. Criterion reports the
//! throughput in elements (= sampled transitions) per second.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rlpath_env::{ObservationBuilder, ObservationConfig, RewardFn, Visits};
use rlpath_map::{parse_map, Point};
use rlpath_replay::{
    Batch, Capacity, Episode, GoalStrategy, HerBuffer, HerConfig, PriorityConfig, ReplayBuffer,
    Symmetry, Transition,
};

const EPISODES: usize = 1000;
const STEPS: usize = 100;
const BATCH: usize = 256;

/// A random walk of `STEPS` steps from `(1, 1)` in a 20 x 20 world (a move out of it is
/// blocked), with the observation `obs` makes of each position.
fn random_walk(
    rng: &mut ChaCha8Rng,
    mut obs: impl FnMut(&mut ChaCha8Rng, Point) -> Vec<f32>,
) -> Episode {
    let mut p = Point::new(1.0, 1.0);
    let first = obs(rng, p);
    let mut ep = Episode::new(Point::new(11.0, 17.0), &first, p);
    for _ in 0..STEPS {
        let a = [rng.random_range(-1.0..=1.0), rng.random_range(-1.0..=1.0)];
        let q = Point::new(p.x + a[0], p.y + a[1]);
        let collided = !(0.25..=19.75).contains(&q.x) || !(0.25..=19.75).contains(&q.y);
        if !collided {
            p = q;
        }
        let o = obs(rng, p);
        ep.push_step(&[a[0] as f32, a[1] as f32], &o, p, collided);
    }
    ep
}

/// The paper's observation of a walk: the position scaled to [-1, 1].
fn random_episode(rng: &mut ChaCha8Rng) -> Episode {
    random_walk(rng, |_, p| {
        vec![(p.x / 10.0 - 1.0) as f32, (p.y / 10.0 - 1.0) as f32]
    })
}

/// The paper's rewards, with the map's goal tolerance.
fn paper_reward(map: &rlpath_map::Map) -> RewardFn {
    RewardFn {
        r_goal: 10.0,
        r_collision: -10.0,
        r_step: -1.0,
        tolerance: map.goal_tolerance(),
    }
}

fn her_sample(c: &mut Criterion) {
    let map = parse_map(include_str!("../../../maps/map1.toml"), None).expect("map1");
    let goals = ObservationBuilder::new(ObservationConfig::Position, &map).expect("builder");
    let reward = paper_reward(&map);
    let config = HerConfig {
        strategy: GoalStrategy::Future,
        k: 4,
        capacity: Capacity::Episodes(10_000),
        n_step: 1,
        priority: None,
        ..HerConfig::default()
    };
    let mut buf = HerBuffer::new(config, 0.98, 2, 2, reward, goals).expect("buffer");
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut uniform = ReplayBuffer::new(EPISODES * STEPS, 4, 2).expect("buffer");
    for _ in 0..EPISODES {
        let ep = random_episode(&mut rng);
        for t in 0..STEPS {
            let o = |t: usize| [ep.observations[2 * t], ep.observations[2 * t + 1], 0.1, 0.7];
            uniform
                .push(&Transition {
                    obs: &o(t),
                    action: &ep.actions[2 * t..2 * t + 2],
                    reward: -1.0,
                    next_obs: &o(t + 1),
                    terminated: false,
                    truncated: t + 1 == STEPS,
                    collided: ep.collided[t],
                })
                .expect("push");
        }
        buf.push_episode(ep).expect("push");
    }
    assert_eq!(buf.num_transitions(), EPISODES * STEPS);

    let mut batch = Batch::new(BATCH, buf.obs_dim(), buf.act_dim());
    let mut g = c.benchmark_group("her_sample");
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("future_k4_batch256_1000x100", |b| {
        b.iter(|| {
            buf.sample(&mut rng, &mut batch).expect("sample");
            black_box(&batch);
        })
    });
    g.bench_function("uniform_batch256_100000", |b| {
        b.iter(|| {
            uniform.sample(&mut rng, &mut batch).expect("sample");
            black_box(&batch);
        })
    });
    let nav = navigator_buffer(&map, &mut rng, EPISODES);
    let mut nav_batch = Batch::new(BATCH, nav.obs_dim(), nav.act_dim());
    g.bench_function("navigator_batch256_1000x100", |b| {
        b.iter(|| {
            nav.sample(&mut rng, &mut nav_batch).expect("sample");
            black_box(&nav_batch);
        })
    });
    drop(nav);
    let big = navigator_buffer(&map, &mut rng, 5 * EPISODES);
    g.bench_function("navigator_batch256_5000x100", |b| {
        b.iter(|| {
            big.sample(&mut rng, &mut nav_batch).expect("sample");
            black_box(&nav_batch);
        })
    });
    g.finish();
}

/// The navigator's buffer: `ego` inputs (32 readings, 8 visit sectors), prioritised
/// replay and the symmetry, filled with `episodes` random walks of `STEPS` steps whose
/// observations are arbitrary numbers of the right length.
fn navigator_buffer(map: &rlpath_map::Map, rng: &mut ChaCha8Rng, episodes: usize) -> HerBuffer {
    let ego = ObservationConfig::Ego {
        rays: 32,
        max_range: 5.0,
        goal_range: 30.0,
        last_action: false,
        changes: false,
        visits: Some(Visits {
            sectors: 8,
            range: 3.0,
            far_range: None,
        }),
    };
    let goals = ObservationBuilder::new(ego, map).expect("builder");
    let dim = goals.dim();
    let reward = paper_reward(map);
    let config = HerConfig {
        strategy: GoalStrategy::Future,
        k: 4,
        capacity: Capacity::Episodes(20_000),
        n_step: 1,
        priority: Some(PriorityConfig::default()),
        symmetry: Symmetry::Dihedral,
    };
    let mut buf = HerBuffer::new(config, 0.98, dim, 2, reward, goals).expect("buffer");
    for _ in 0..episodes {
        let ep = random_walk(rng, |rng, _| {
            (0..dim).map(|_| rng.random_range(-1.0..=1.0)).collect()
        });
        buf.push_episode(ep).expect("push");
    }
    buf
}

criterion_group!(benches, her_sample);
criterion_main!(benches);
