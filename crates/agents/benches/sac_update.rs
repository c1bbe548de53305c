//! One full gradient update of each algorithm at the paper's sizes (hidden 2 x 128,
//! batch 256, PathWorld's 4 inputs and 2 actions), on a fixed random batch.
//!
//! `cargo bench -p rlpath-agents --bench sac_update`
//!
//! Criterion reports time per update; updates per second is its inverse.

use criterion::{criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rlpath_agents::{Agent, Sac, SacConfig, SacForm, Td3, Td3Config};
use rlpath_replay::Batch;

const BATCH: usize = 256;
const OBS: usize = 4;
const ACT: usize = 2;

fn batch(rng: &mut ChaCha8Rng) -> Batch {
    let mut b = Batch::new(BATCH, OBS, ACT);
    for v in b
        .obs
        .iter_mut()
        .chain(b.next_obs.iter_mut())
        .chain(b.action.iter_mut())
    {
        *v = rng.random_range(-1.0..1.0);
    }
    for (i, r) in b.reward.iter_mut().enumerate() {
        *r = if i % 10 == 0 { 10.0 } else { -1.0 };
    }
    for (i, t) in b.terminated.iter_mut().enumerate() {
        *t = if i % 10 == 0 { 1.0 } else { 0.0 };
    }
    b
}

fn updates(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let b = batch(&mut rng);
    let mut agents: Vec<(&str, Box<dyn Agent>)> = vec![
        (
            "sac_modern",
            Box::new(Sac::new(
                SacForm::Modern,
                SacConfig::default(),
                OBS,
                ACT,
                BATCH,
                &mut rng,
            )),
        ),
        (
            "sac_paper",
            Box::new(Sac::new(
                SacForm::Paper,
                SacConfig::default(),
                OBS,
                ACT,
                BATCH,
                &mut rng,
            )),
        ),
        (
            "td3",
            Box::new(Td3::new(
                "td3",
                Td3Config::default(),
                OBS,
                ACT,
                BATCH,
                &mut rng,
            )),
        ),
        (
            "ddpg",
            Box::new(Td3::new(
                "ddpg",
                Td3Config::ddpg(),
                OBS,
                ACT,
                BATCH,
                &mut rng,
            )),
        ),
    ];
    let mut g = c.benchmark_group("update_h128_b256");
    for (name, agent) in &mut agents {
        let mut urng = ChaCha8Rng::seed_from_u64(1);
        g.bench_function(*name, |bench| {
            bench.iter(|| agent.update(&b, &mut urng).expect("finite"))
        });
    }
    g.finish();
}

criterion_group!(benches, updates);
criterion_main!(benches);
