//! Environment steps per second on map1 with uniformly random actions in [-1, 1]^2:
//! one `PathWorld`, and a `VecPathWorld` of 1024 instances.
//!
//! Run: `cargo bench -p rlpath-bench --bench env_step`. Criterion reports the throughput
//! in elements (= environment steps) per second. Actions are drawn once from a seeded
//! ChaCha8 generator into a table that the loop cycles through, so the figure measures
//! the environment, not the random number generator.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rlpath_env::{Env, EnvConfig, PathWorld, VecPathWorld, VecStep};
use rlpath_map::{parse_map, Map};

fn map1() -> Arc<Map> {
    Arc::new(parse_map(include_str!("../../../maps/map1.toml"), None).expect("map1"))
}

fn random_actions(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| rng.random_range(-1.0..=1.0)).collect()
}

fn single(c: &mut Criterion) {
    let mut env = PathWorld::new(map1(), EnvConfig::paper()).expect("env");
    let table = random_actions(2 * 65_536, 0);
    let steps = 65_536u64;
    let mut g = c.benchmark_group("env_step");
    g.throughput(Throughput::Elements(steps));
    g.bench_function("single", |b| {
        b.iter(|| {
            let mut reward = 0.0;
            for a in table.chunks_exact(2) {
                let s = env.step(a).expect("finite action");
                reward += s.reward;
                if s.done() {
                    env.reset();
                }
            }
            black_box(reward)
        })
    });
    g.finish();
}

fn vectorised(c: &mut Criterion) {
    let n = 1024;
    let batches = 64;
    let mut venv = VecPathWorld::new(map1(), EnvConfig::paper(), n).expect("env");
    let table = random_actions(2 * n * batches, 1);
    let mut out = VecStep::new(n);
    let mut g = c.benchmark_group("env_step");
    g.throughput(Throughput::Elements((n * batches) as u64));
    g.bench_function("vectorised_1024", |b| {
        b.iter(|| {
            for actions in table.chunks_exact(2 * n) {
                venv.step(actions, &mut out).expect("finite actions");
            }
            black_box(out.reward[0])
        })
    });
    g.finish();
}

criterion_group!(benches, single, vectorised);
criterion_main!(benches);
