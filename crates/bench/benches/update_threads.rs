//! One gradient update on one thread and on two (`Agent::set_threads`: the critics'
//! passes, the actor's samples and each layer's backward products side by side), wall time, for SAC (both forms) and TD3 at batch 256, on the
//! paper's inputs (4: position and goal) and the navigator's (35: 32 readings and the
//! goal's distance and direction). The networks come out the same bit for bit either
//! way (`crates/agents/tests/it/threads.rs`); only the time differs.
//!
//! `cargo bench -p rlpath-bench --bench update_threads` (shorter: `... -- --warm-up-time
//! 0.5 --measurement-time 2`). Run it on a quiet machine: the second thread needs the
//! second core.

mod common;

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_agents::{Agent, Sac, SacConfig, SacForm, Td3, Td3Config};
use rlpath_core::Batch;

const ACT: usize = 2;
const BATCH: usize = 256;

fn build(algo: &str, obs: usize, hidden: usize, rng: &mut ChaCha8Rng) -> Box<dyn Agent> {
    let h = vec![hidden, hidden];
    let sac = SacConfig {
        hidden: h.clone(),
        tau: 0.005,
        ..SacConfig::default()
    };
    match algo {
        "sac_modern" => Box::new(Sac::new(SacForm::Modern, sac, obs, ACT, BATCH, rng)),
        "sac_paper" => Box::new(Sac::new(SacForm::Paper, sac, obs, ACT, BATCH, rng)),
        _ => Box::new(Td3::new(
            "td3",
            Td3Config {
                hidden: h,
                ..Td3Config::default()
            },
            obs,
            ACT,
            BATCH,
            rng,
        )),
    }
}

fn batch(obs: usize, rng: &mut ChaCha8Rng) -> Batch {
    common::random_batch(BATCH, obs, ACT, rng)
}

fn bench(c: &mut Criterion) {
    for (inputs, obs) in [("paper", 4), ("navigator", 35)] {
        for hidden in [128, 256] {
            for algo in ["sac_modern", "sac_paper", "td3"] {
                let data = batch(obs, &mut ChaCha8Rng::seed_from_u64(42));
                let mut g = c.benchmark_group(format!("{algo}/{inputs}/h{hidden}_b{BATCH}"));
                g.sample_size(20);
                for threads in [1, 2] {
                    let mut rng = ChaCha8Rng::seed_from_u64(1);
                    let mut agent = build(algo, obs, hidden, &mut rng);
                    agent.set_threads(threads);
                    g.bench_function(BenchmarkId::new("threads", threads), |b| {
                        b.iter(|| {
                            if agent.update(black_box(&data), &mut rng).is_err() {
                                // Very many updates on one batch: start again.
                                agent = build(algo, obs, hidden, &mut rng);
                                agent.set_threads(threads);
                            }
                        })
                    });
                }
                g.finish();
            }
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
