//! Statistical and behavioural tests of HER sampling (fixed seeds, wide tolerances),
//! errors, and saving / restoring a buffer.

use crate::common::{goals, her, line_episode, ACT_DIM, REWARD};
use crate::her_symmetry::{ego, RAYS};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_replay::{
    Batch, Capacity, EpisodeStore, ErrorKind, GoalSource, GoalStrategy, HerBuffer, HerConfig,
    HerSample, Symmetry,
};

/// `n` samples' descriptions.
fn draw(buf: &HerBuffer, n: usize, seed: u64) -> Vec<HerSample> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut batch = Batch::new(1000, buf.obs_dim(), buf.act_dim());
    let mut info = Vec::new();
    let mut all = Vec::with_capacity(n);
    while all.len() < n {
        buf.sample_with_info(&mut rng, &mut batch, &mut info)
            .expect("sample");
        all.extend_from_slice(&info);
    }
    all
}

fn filled(strategy: GoalStrategy, k: u32) -> HerBuffer {
    let mut buf = her(strategy, k, Capacity::Episodes(100), 2);
    for (id, steps) in [5, 17, 1, 40, 9].into_iter().enumerate() {
        buf.push_episode(line_episode(id as u64, steps, 2))
            .expect("push");
    }
    buf
}

#[test]
fn relabel_fraction_is_one_minus_one_over_k_plus_one() {
    for strategy in [GoalStrategy::Future, GoalStrategy::Random] {
        for k in [0u32, 1, 2, 4, 8] {
            let buf = filled(strategy, k);
            let n = 40_000;
            let relabelled = draw(&buf, n, 7)
                .iter()
                .filter(|s| s.goal_source != GoalSource::Desired)
                .count();
            let fraction = relabelled as f64 / n as f64;
            let expected = 1.0 - 1.0 / (f64::from(k) + 1.0);
            assert!(
                (fraction - expected).abs() < 0.015,
                "{strategy:?} k = {k}: relabelled {fraction}, expected {expected}"
            );
        }
    }
}

#[test]
fn transitions_are_uniform_over_all_transitions_not_over_episodes() {
    // Episodes of 1 and 99 steps: uniform over transitions draws the short one 1% of the
    // time; uniform over episodes would draw it 50%.
    let mut buf = her(GoalStrategy::Future, 4, Capacity::Episodes(10), 2);
    buf.push_episode(line_episode(0, 1, 2)).expect("push");
    buf.push_episode(line_episode(1, 99, 2)).expect("push");
    let n = 100_000;
    let samples = draw(&buf, n, 3);
    let short = samples.iter().filter(|s| s.episode_id == 0).count() as f64 / n as f64;
    assert!((short - 0.01).abs() < 0.003, "short episode drawn {short}");
    // Every step of the long episode is drawn about equally often.
    let mut counts = [0usize; 99];
    for s in samples.iter().filter(|s| s.episode_id == 1) {
        counts[s.step] += 1;
    }
    let mean = (n as f64 * 0.99) / 99.0;
    for (t, &c) in counts.iter().enumerate() {
        assert!(
            (c as f64 - mean).abs() < 0.2 * mean,
            "step {t} drawn {c} times, mean {mean}"
        );
    }
}

/// Counts of the relabelled goal index for step `t` of a single episode of `steps` steps.
fn index_counts(strategy: GoalStrategy, steps: usize, t: usize) -> Vec<usize> {
    let mut buf = her(strategy, 4, Capacity::Episodes(10), 2);
    buf.push_episode(line_episode(0, steps, 2)).expect("push");
    let mut counts = vec![0; steps + 1];
    for s in draw(&buf, 200_000, 11) {
        if let (true, GoalSource::Achieved { index, .. }) = (s.step == t, s.goal_source) {
            counts[index] += 1;
        }
    }
    counts
}

fn assert_uniform_on(counts: &[usize], support: std::ops::RangeInclusive<usize>) {
    let inside: usize = support.clone().map(|j| counts[j]).sum();
    let total: usize = counts.iter().sum();
    assert_eq!(inside, total, "goal index outside {support:?}: {counts:?}");
    let mean = total as f64 / support.clone().count() as f64;
    for j in support {
        assert!(
            (counts[j] as f64 - mean).abs() < 0.1 * mean,
            "index {j} drawn {} times, mean {mean}: {counts:?}",
            counts[j]
        );
    }
}

#[test]
fn future_goals_are_uniform_from_the_next_achieved_goal_to_the_last() {
    // Step t = 1 of 6: ag_2..=ag_6, including ag_{t+1} (the goal achieved by this very
    // step) and ag_T.
    assert_uniform_on(&index_counts(GoalStrategy::Future, 6, 1), 2..=6);
    // The last step can only be relabelled with ag_T.
    assert_uniform_on(&index_counts(GoalStrategy::Future, 6, 5), 6..=6);
}

#[test]
fn episode_goals_are_uniform_over_the_achieved_goals_after_the_start() {
    assert_uniform_on(&index_counts(GoalStrategy::Episode, 6, 3), 1..=6);
}

#[test]
fn final_goals_are_the_last_achieved_goal() {
    assert_uniform_on(&index_counts(GoalStrategy::Final, 6, 2), 6..=6);
}

#[test]
fn random_goals_come_from_the_whole_buffer_in_proportion_to_transitions() {
    let buf = filled(GoalStrategy::Random, 4);
    let lengths = [5usize, 17, 1, 40, 9];
    let total: usize = lengths.iter().sum();
    let mut per_episode = [0usize; 5];
    let samples = draw(&buf, 100_000, 5);
    for s in &samples {
        if let GoalSource::Achieved { episode_id, index } = s.goal_source {
            assert!((1..=lengths[episode_id as usize]).contains(&index));
            per_episode[episode_id as usize] += 1;
        }
    }
    let relabelled: usize = per_episode.iter().sum();
    for (e, &c) in per_episode.iter().enumerate() {
        let expected = relabelled as f64 * lengths[e] as f64 / total as f64;
        assert!(
            (c as f64 - expected).abs() < 0.1 * expected,
            "episode {e}: {c} goals, expected {expected}"
        );
    }
    // Random goals are usually from another episode.
    assert!(samples.iter().any(|s| matches!(
        s.goal_source,
        GoalSource::Achieved { episode_id, .. } if episode_id != s.episode_id
    )));
}

#[test]
fn different_seeds_give_different_batches() {
    let buf = filled(GoalStrategy::Future, 4);
    let mut a = Batch::new(64, 4, ACT_DIM);
    let mut b = Batch::new(64, 4, ACT_DIM);
    buf.sample(&mut ChaCha8Rng::seed_from_u64(1), &mut a)
        .expect("sample");
    buf.sample(&mut ChaCha8Rng::seed_from_u64(2), &mut b)
        .expect("sample");
    assert_ne!(a, b);
}

#[test]
fn sampling_an_empty_buffer_is_an_error() {
    let buf = her(GoalStrategy::Future, 4, Capacity::Episodes(10), 2);
    let mut batch = Batch::new(8, 4, ACT_DIM);
    let e = buf
        .sample(&mut ChaCha8Rng::seed_from_u64(0), &mut batch)
        .unwrap_err();
    assert_eq!(e.kind(), &ErrorKind::EmptyBuffer);
}

#[test]
fn a_batch_of_the_wrong_shape_is_an_error() {
    let buf = filled(GoalStrategy::Future, 4);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    // obs_dim must include the goal: 2 + 2.
    for mut batch in [Batch::new(8, 2, ACT_DIM), Batch::new(8, 4, 3)] {
        let e = buf.sample(&mut rng, &mut batch).unwrap_err();
        assert!(matches!(e.kind(), ErrorKind::BatchShape { .. }), "{e}");
    }
    let mut batch = Batch::new(8, 4, ACT_DIM);
    batch.reward.pop();
    assert!(buf.sample(&mut rng, &mut batch).is_err());
    // An empty batch is fine.
    buf.sample(&mut rng, &mut Batch::new(0, 4, ACT_DIM))
        .expect("empty batch");
}

#[test]
fn an_episode_longer_than_a_transition_capacity_is_an_error() {
    let mut buf = her(GoalStrategy::Future, 4, Capacity::Transitions(10), 2);
    buf.push_episode(line_episode(0, 10, 2))
        .expect("fits exactly");
    let e = buf.push_episode(line_episode(1, 11, 2)).unwrap_err();
    assert_eq!(
        e.kind(),
        &ErrorKind::EpisodeTooLong {
            steps: 11,
            capacity: 10
        }
    );
    assert_eq!((buf.num_episodes(), buf.num_transitions()), (1, 10));
}

#[test]
fn bad_settings_are_named_errors() {
    for (config, act_dim, field) in [
        (
            HerConfig {
                capacity: Capacity::Episodes(0),
                ..HerConfig::default()
            },
            2,
            "capacity.episodes",
        ),
        (
            HerConfig {
                capacity: Capacity::Transitions(0),
                ..HerConfig::default()
            },
            2,
            "capacity.transitions",
        ),
        (HerConfig::default(), 0, "act_dim"),
    ] {
        let e = HerBuffer::new(config, 0.98, 2, act_dim, REWARD, goals()).unwrap_err();
        assert!(e.to_string().contains(field), "{e}");
    }
}

#[test]
fn a_saved_buffer_resumes_with_identical_samples() {
    let buf = filled(GoalStrategy::Future, 4);
    let json = serde_json::to_string(buf.store()).expect("serialize");
    let store: EpisodeStore = serde_json::from_str(&json).expect("deserialize");
    assert_eq!(&store, buf.store());
    let restored =
        HerBuffer::from_store(buf.config().clone(), 0.98, store, REWARD, goals()).expect("restore");
    assert_eq!(restored.num_transitions(), buf.num_transitions());
    let mut a = Batch::new(128, 4, ACT_DIM);
    let mut b = Batch::new(128, 4, ACT_DIM);
    buf.sample(&mut ChaCha8Rng::seed_from_u64(9), &mut a)
        .expect("sample");
    restored
        .sample(&mut ChaCha8Rng::seed_from_u64(9), &mut b)
        .expect("sample");
    assert_eq!(a, b);
}

#[test]
fn a_restored_buffer_keeps_evicting_and_numbering_where_it_left_off() {
    let mut buf = her(GoalStrategy::Future, 4, Capacity::Episodes(3), 2);
    for id in 0..5 {
        buf.push_episode(line_episode(id, 4, 2)).expect("push");
    }
    let json = serde_json::to_string(buf.store()).expect("serialize");
    let store: EpisodeStore = serde_json::from_str(&json).expect("deserialize");
    let mut restored =
        HerBuffer::from_store(buf.config().clone(), 0.98, store, REWARD, goals()).expect("restore");
    restored.push_episode(line_episode(5, 4, 2)).expect("push");
    let ids: Vec<u64> = (0..3)
        .map(|i| restored.episode(i).expect("stored").id())
        .collect();
    assert_eq!(ids, [3, 4, 5]);
}

#[test]
fn corrupt_or_mismatched_saved_states_are_errors() {
    let buf = filled(GoalStrategy::Future, 4);
    let json = serde_json::to_value(buf.store()).expect("serialize");

    let mut short = json.clone();
    short["episodes"][1]["collided"]
        .as_array_mut()
        .expect("array")
        .pop();
    assert!(serde_json::from_value::<EpisodeStore>(short).is_err());

    let mut over = json.clone();
    over["capacity"] = serde_json::json!({ "episodes": 2 });
    assert!(serde_json::from_value::<EpisodeStore>(over).is_err());

    let mut ids = json.clone();
    ids["episodes"][2]["id"] = serde_json::json!(0);
    assert!(serde_json::from_value::<EpisodeStore>(ids).is_err());

    let store: EpisodeStore = serde_json::from_value(json).expect("intact");
    let other = HerConfig {
        capacity: Capacity::Episodes(5),
        ..HerConfig::default()
    };
    assert!(HerBuffer::from_store(other, 0.98, store, REWARD, goals()).is_err());
}

/// Found by `fuzz_state_structurally_valid_but_wrong_contents_then_resume` (train): a
/// restored store whose `next_id` is `u64::MAX` overflowed on the next push.
#[test]
fn regression_restored_store_with_next_id_at_u64_max_refuses_the_next_push() {
    let buf = filled(GoalStrategy::Future, 4);
    let mut json = serde_json::to_value(buf.store()).expect("serialize");
    json["next_id"] = serde_json::json!(u64::MAX);
    let store: EpisodeStore = serde_json::from_value(json).expect("ids below next_id");
    let mut restored =
        HerBuffer::from_store(buf.config().clone(), 0.98, store, REWARD, goals()).expect("restore");
    let before = restored.num_episodes();
    let e = restored
        .push_episode(line_episode(9, 4, 2))
        .expect_err("no id left");
    assert!(e.to_string().contains("no episode id is left"), "{e}");
    assert_eq!(restored.num_episodes(), before, "nothing changed");
}

/// What one row of a batch must be when its draws are made one row after another: the
/// transition, the relabelling coin, the strategy's index and (with the symmetry) the
/// image, in that order. The sampler draws a chunk of rows before reading any of them;
/// this pins that it makes exactly these draws, so a batch stays what it was.
fn row_by_row(buf: &HerBuffer, rng: &mut ChaCha8Rng, rows: usize) -> Vec<(u64, usize, GoalSource)> {
    use rand::Rng;
    let store = buf.store();
    let (k, strategy) = (buf.config().k, buf.config().strategy);
    let dihedral = buf.config().symmetry == Symmetry::Dihedral;
    (0..rows)
        .map(|_| {
            let (e, t) = store.sample_transition(rng).expect("filled");
            let ep = store.episode(e).expect("stored");
            let steps = ep.num_steps();
            let source = if k > 0 && rng.random_range(0..=k) != 0 {
                let (g, index) = match strategy {
                    GoalStrategy::Future => (e, rng.random_range(t + 1..=steps)),
                    GoalStrategy::Final => (e, steps),
                    GoalStrategy::Episode => (e, rng.random_range(1..=steps)),
                    GoalStrategy::Random => {
                        let (e2, t2) = store.sample_transition(rng).expect("filled");
                        (e2, t2 + 1)
                    }
                };
                GoalSource::Achieved {
                    episode_id: store.episode(g).expect("stored").id(),
                    index,
                }
            } else {
                GoalSource::Desired
            };
            if dihedral {
                let _image: u8 = rng.random_range(0..8u8);
            }
            (ep.id(), t, source)
        })
        .collect()
}

#[test]
fn a_batch_makes_the_draws_of_one_row_after_another() {
    for strategy in [
        GoalStrategy::Future,
        GoalStrategy::Final,
        GoalStrategy::Episode,
        GoalStrategy::Random,
    ] {
        for (k, symmetry) in [
            (0, Symmetry::None),
            (4, Symmetry::None),
            (2, Symmetry::Dihedral),
        ] {
            // The symmetry needs the `ego` observation (readings and the last action).
            let (dim, builder) = match symmetry {
                Symmetry::Dihedral => (RAYS + 2, ego()),
                Symmetry::None => (2, goals()),
            };
            let mut buf = HerBuffer::new(
                HerConfig {
                    strategy,
                    k,
                    capacity: Capacity::Episodes(100),
                    symmetry,
                    ..HerConfig::default()
                },
                0.98,
                dim,
                ACT_DIM,
                REWARD,
                builder,
            )
            .expect("buffer");
            for (id, steps) in [5, 17, 1, 40, 9, 63, 2].into_iter().enumerate() {
                buf.push_episode(line_episode(id as u64, steps, dim))
                    .expect("push");
            }
            // 75 rows: two whole chunks and a part one; three batches in a row.
            let (mut ra, mut rb) = (ChaCha8Rng::seed_from_u64(11), ChaCha8Rng::seed_from_u64(11));
            let mut batch = Batch::new(75, buf.obs_dim(), buf.act_dim());
            let mut info = Vec::new();
            for round in 0..3 {
                buf.sample_with_info(&mut ra, &mut batch, &mut info)
                    .expect("sample");
                let got: Vec<_> = info
                    .iter()
                    .map(|s| (s.episode_id, s.step, s.goal_source))
                    .collect();
                let want = row_by_row(&buf, &mut rb, 75);
                assert_eq!(
                    got, want,
                    "{strategy:?}, k = {k}, {symmetry:?}, batch {round}"
                );
            }
        }
    }
}
