//! The uniform ring buffer: wrap-around, uniform sampling, determinism, errors, saving.

use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_replay::{Batch, ErrorKind, ReplayBuffer, Transition};

const OBS_DIM: usize = 3;
const ACT_DIM: usize = 2;

/// Transition number `i`: every field derives from `i`, so a row says which one it is.
struct Owned {
    obs: [f32; OBS_DIM],
    action: [f32; ACT_DIM],
    next_obs: [f32; OBS_DIM],
    i: usize,
}

fn owned(i: usize) -> Owned {
    let x = i as f32;
    Owned {
        obs: [x, x + 0.5, -x],
        action: [x * 0.25, -x * 0.25],
        next_obs: [x + 1.0, x + 1.5, -x - 1.0],
        i,
    }
}

impl Owned {
    fn transition(&self) -> Transition<'_> {
        Transition {
            obs: &self.obs,
            action: &self.action,
            reward: self.i as f32,
            next_obs: &self.next_obs,
            terminated: self.i.is_multiple_of(3),
            truncated: self.i % 3 == 1,
            collided: self.i.is_multiple_of(2),
        }
    }
}

fn filled(capacity: usize, pushes: usize) -> ReplayBuffer {
    let mut b = ReplayBuffer::new(capacity, OBS_DIM, ACT_DIM).expect("buffer");
    for i in 0..pushes {
        b.push(&owned(i).transition()).expect("push");
    }
    b
}

proptest! {
    #[test]
    fn the_ring_keeps_exactly_the_newest_capacity_transitions_in_order(
        capacity in 1usize..20,
        pushes in 0usize..70,
        seed in any::<u64>(),
    ) {
        let b = filled(capacity, pushes);
        let len = pushes.min(capacity);
        prop_assert_eq!(b.len(), len);
        prop_assert_eq!(b.is_empty(), len == 0);
        prop_assert_eq!(b.capacity(), capacity);
        let first = pushes - len;
        for k in 0..len {
            let o = owned(first + k);
            prop_assert_eq!(b.get(k), Some(o.transition()));
        }
        prop_assert_eq!(b.get(len), None);

        if len > 0 {
            let mut batch = Batch::new(64, OBS_DIM, ACT_DIM);
            b.sample(&mut ChaCha8Rng::seed_from_u64(seed), &mut batch).expect("sample");
            for r in 0..batch.size {
                let i = batch.reward[r] as usize;
                prop_assert!((first..pushes).contains(&i), "row {} is transition {}", r, i);
                let o = owned(i);
                prop_assert_eq!(batch.obs_row(r), &o.obs[..]);
                prop_assert_eq!(batch.next_obs_row(r), &o.next_obs[..]);
                prop_assert_eq!(batch.action_row(r), &o.action[..]);
                // terminated is the goal flag only; a time-out stays 0.
                prop_assert_eq!(batch.terminated[r], if i.is_multiple_of(3) { 1.0 } else { 0.0 });
            }
        }
    }
}

#[test]
fn sampling_is_uniform_with_replacement() {
    let b = filled(10, 25);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut batch = Batch::new(1000, OBS_DIM, ACT_DIM);
    let mut counts = [0usize; 25];
    for _ in 0..50 {
        b.sample(&mut rng, &mut batch).expect("sample");
        for &r in &batch.reward {
            counts[r as usize] += 1;
        }
    }
    assert!(counts[..15].iter().all(|&c| c == 0), "{counts:?}");
    for &c in &counts[15..] {
        assert!((c as f64 - 5000.0).abs() < 500.0, "{counts:?}");
    }
}

#[test]
fn sampling_is_deterministic_for_a_seed() {
    let b = filled(50, 80);
    let mut x = Batch::new(32, OBS_DIM, ACT_DIM);
    let mut y = Batch::new(32, OBS_DIM, ACT_DIM);
    b.sample(&mut ChaCha8Rng::seed_from_u64(5), &mut x)
        .expect("sample");
    b.sample(&mut ChaCha8Rng::seed_from_u64(5), &mut y)
        .expect("sample");
    assert_eq!(x, y);
    b.sample(&mut ChaCha8Rng::seed_from_u64(6), &mut y)
        .expect("sample");
    assert_ne!(x, y);
}

#[test]
fn empty_buffer_and_wrong_batch_are_errors() {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let b = filled(4, 0);
    let e = b
        .sample(&mut rng, &mut Batch::new(8, OBS_DIM, ACT_DIM))
        .unwrap_err();
    assert_eq!(e.kind(), &ErrorKind::EmptyBuffer);
    let b = filled(4, 2);
    for mut batch in [
        Batch::new(8, OBS_DIM + 1, ACT_DIM),
        Batch::new(8, OBS_DIM, 1),
    ] {
        let e = b.sample(&mut rng, &mut batch).unwrap_err();
        assert!(matches!(e.kind(), ErrorKind::BatchShape { .. }), "{e}");
    }
}

#[test]
fn wrong_lengths_are_errors_naming_the_field() {
    let mut b = filled(4, 1);
    let o = owned(1);
    let t = o.transition();
    for (bad, what) in [
        (
            Transition {
                obs: &o.obs[..2],
                ..t
            },
            "transition.obs",
        ),
        (
            Transition {
                next_obs: &[0.0; 4],
                ..t
            },
            "transition.next_obs",
        ),
        (
            Transition {
                action: &[0.0],
                ..t
            },
            "transition.action",
        ),
    ] {
        let e = b.push(&bad).unwrap_err();
        assert!(
            matches!(e.kind(), ErrorKind::Length { what: w, .. } if *w == what),
            "{e}"
        );
    }
    assert_eq!(b.len(), 1);
}

#[test]
fn a_saved_ring_resumes_where_it_left_off() {
    let b = filled(7, 19);
    let json = serde_json::to_string(&b).expect("serialize");
    let mut restored: ReplayBuffer = serde_json::from_str(&json).expect("deserialize");
    assert_eq!(restored, b);
    let mut b = b;
    for i in 19..23 {
        b.push(&owned(i).transition()).expect("push");
        restored.push(&owned(i).transition()).expect("push");
    }
    assert_eq!(restored, b);
    assert_eq!(restored.get(0).expect("stored").reward, 16.0);
}

#[test]
fn corrupt_saved_rings_are_errors() {
    let json = serde_json::to_value(filled(7, 19)).expect("serialize");
    let mut bad_next = json.clone();
    bad_next["next"] = serde_json::json!(7);
    assert!(serde_json::from_value::<ReplayBuffer>(bad_next).is_err());
    let mut short = json.clone();
    short["obs"].as_array_mut().expect("array").pop();
    assert!(serde_json::from_value::<ReplayBuffer>(short).is_err());
    let mut both = json.clone();
    both["truncated"][0] = serde_json::json!(true);
    both["terminated"][0] = serde_json::json!(true);
    assert!(serde_json::from_value::<ReplayBuffer>(both).is_err());
    let mut partial = filled(7, 3);
    partial.push(&owned(3).transition()).expect("push");
    let mut not_full = serde_json::to_value(partial).expect("serialize");
    not_full["next"] = serde_json::json!(2);
    assert!(serde_json::from_value::<ReplayBuffer>(not_full).is_err());
}
