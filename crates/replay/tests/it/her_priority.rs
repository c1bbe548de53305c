//! Prioritised replay in the hindsight buffer: rows carry their transition's place and an
//! importance weight in (0, 1]; a transition given a large TD error is drawn more often
//! and weighs less; evictions and resumes keep priorities with their transitions.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_replay::{Batch, Capacity, GoalStrategy, HerBuffer, HerConfig, PriorityConfig};

use crate::common::{decode, goals, line_episode, ACT_DIM, REWARD};

const OD: usize = 3;

fn buffer(capacity: usize) -> HerBuffer {
    HerBuffer::new(
        HerConfig {
            strategy: GoalStrategy::Future,
            k: 4,
            capacity: Capacity::Episodes(capacity),
            n_step: 1,
            priority: Some(PriorityConfig {
                alpha: 1.0,
                beta: 0.5,
                epsilon: 1e-6,
            }),
            ..HerConfig::default()
        },
        0.98,
        OD,
        ACT_DIM,
        REWARD,
        goals(),
    )
    .expect("valid buffer")
}

#[test]
fn a_large_td_error_is_drawn_more_and_weighs_less() {
    let mut buf = buffer(4);
    // Six episodes of 10 steps into room for four: ids 2..=5 stay, 40 transitions.
    for id in 0..6 {
        buf.push_episode(line_episode(id, 10, OD)).expect("push");
    }
    assert!(buf.is_prioritised());
    let mut batch = Batch::new(64, OD + 2, ACT_DIM);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    buf.sample(&mut rng, &mut batch).expect("sample");
    assert_eq!((batch.weight.len(), batch.index.len()), (64, 64));
    assert!(batch.weight.iter().all(|w| *w > 0.0 && *w <= 1.0));
    assert!(batch.index.iter().all(|&i| i < 40));
    // The row's place and its content agree: place i is step i % 10 of episode 2 + i / 10.
    for (row, &i) in batch.index.iter().enumerate() {
        let (id, t) = decode(batch.obs[row * (OD + 2)]);
        assert_eq!((id, t), (2 + (i / 10) as u64, i % 10), "row {row}");
    }
    // Every transition at TD error 0.01, but place 17 (episode 3, step 7) at 10.
    let all: Vec<usize> = (0..40).collect();
    let mut td = vec![0.01f32; 40];
    td[17] = 10.0;
    buf.update_priorities(&all, &td);
    let (mut hits, mut rows) = (0, 0);
    let mut weight_17 = None;
    for _ in 0..50 {
        buf.sample(&mut rng, &mut batch).expect("sample");
        for (row, &i) in batch.index.iter().enumerate() {
            rows += 1;
            if i == 17 {
                hits += 1;
                weight_17 = Some(batch.weight[row]);
                assert_eq!(decode(batch.obs[row * (OD + 2)]), (3, 7));
            }
        }
    }
    // P(17) = 10 / (10 + 39 * 0.01) = 0.96.
    assert!(hits as f64 > 0.9 * rows as f64, "{hits} of {rows}");
    let w = weight_17.expect("drawn");
    assert!(w < 0.2, "the favoured transition weighs least: {w}");
    // An episode pushed later evicts the oldest and starts at the largest priority.
    buf.push_episode(line_episode(6, 10, OD)).expect("push");
    let state = buf.priority_state().expect("priorities");
    assert_eq!(state.values.len(), 40);
    assert!(state.values[30..].iter().all(|&p| p == state.max));
    // Put back into a buffer around the same store: the same draws.
    let mut again = HerBuffer::from_store(
        buf.config().clone(),
        0.98,
        buf.store().clone(),
        REWARD,
        goals(),
    )
    .expect("from store");
    again.restore_priorities(Some(state)).expect("restores");
    let (mut r1, mut r2) = (ChaCha8Rng::seed_from_u64(9), ChaCha8Rng::seed_from_u64(9));
    let mut b2 = Batch::new(64, OD + 2, ACT_DIM);
    buf.sample(&mut r1, &mut batch).expect("sample");
    again.sample(&mut r2, &mut b2).expect("sample");
    assert_eq!(batch, b2);
    // Priorities that do not fit the store are refused.
    let mut short = buf.priority_state().expect("priorities");
    short.values.pop();
    assert!(again.restore_priorities(Some(short)).is_err());
    assert!(again.restore_priorities(None).is_err());
}
