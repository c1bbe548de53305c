//! `symmetry = "dihedral"`: every sampled row is one of the eight images of a stored
//! transition, its two inputs and its action turned by the same symmetry; rewards and
//! everything else are the row's without it.

use crate::common::{map1, ACT_DIM, REWARD};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rlpath_env::{Dihedral, ObservationBuilder, ObservationConfig};
use rlpath_map::Point;
use rlpath_replay::{Batch, Episode, HerBuffer, HerConfig, HerSample, Symmetry};

pub(crate) const RAYS: usize = 8;

pub(crate) fn ego() -> ObservationBuilder {
    let cfg = ObservationConfig::Ego {
        rays: RAYS as u32,
        max_range: 5.0,
        goal_range: 10.0,
        last_action: true,
        changes: false,
        visits: None,
    };
    ObservationBuilder::new(cfg, &map1()).expect("builder")
}

fn buffer(symmetry: Symmetry) -> Result<HerBuffer, rlpath_replay::Error> {
    HerBuffer::new(
        HerConfig {
            k: 4,
            symmetry,
            ..HerConfig::default()
        },
        0.98,
        RAYS + 2,
        ACT_DIM,
        REWARD,
        ego(),
    )
}

/// Readings that tell every ray apart and step `t` apart; the last action and the
/// action at `t` are vectors of their own.
fn observation(t: usize) -> Vec<f32> {
    let mut o: Vec<f32> = (0..RAYS).map(|k| t as f32 + 0.01 * k as f32).collect();
    o.extend([0.3, -0.1 * t as f32]);
    o
}

#[test]
fn rows_are_images_of_stored_transitions_by_one_symmetry() {
    let (mut plain, mut turned) = (
        buffer(Symmetry::None).unwrap(),
        buffer(Symmetry::Dihedral).unwrap(),
    );
    let steps = 12;
    let at = |t: usize| Point::new(2.0 + 0.5 * t as f64, 3.0 + 0.2 * t as f64);
    let mut ep = Episode::new(Point::new(15.0, 15.0), &observation(0), at(0));
    for t in 0..steps {
        ep.push_step(
            &[0.5, -0.25 + 0.01 * t as f32],
            &observation(t + 1),
            at(t + 1),
            false,
        );
    }
    plain.push_episode(ep.clone()).unwrap();
    turned.push_episode(ep).unwrap();
    let dim = RAYS + 2 + 3;
    let (mut bp, mut bt) = (Batch::new(256, dim, ACT_DIM), Batch::new(256, dim, ACT_DIM));
    let (mut ip, mut it): (Vec<HerSample>, Vec<HerSample>) = (Vec::new(), Vec::new());
    plain
        .sample_with_info(&mut ChaCha8Rng::seed_from_u64(3), &mut bp, &mut ip)
        .unwrap();
    turned
        .sample_with_info(&mut ChaCha8Rng::seed_from_u64(3), &mut bt, &mut it)
        .unwrap();
    let builder = ego();
    let mut seen = [0usize; 8];
    let mut matched_rows = 0;
    for (i, sample) in it.iter().enumerate() {
        let row = i * dim..(i + 1) * dim;
        // Find the stored row with the same step and goal (the draws differ after the
        // first symmetry draw, so the plain buffer's row i is a different one).
        let Some(j) = ip
            .iter()
            .position(|p| p.step == sample.step && p.goal == sample.goal)
        else {
            continue;
        };
        matched_rows += 1;
        let prow = j * dim..(j + 1) * dim;
        let images: Vec<u8> = (0..8u8)
            .filter(|&g| {
                let g = Dihedral::from_index(g);
                let mut o = bp.obs[prow.clone()].to_vec();
                let mut n = bp.next_obs[prow.clone()].to_vec();
                builder.transform(g, &mut o);
                builder.transform(g, &mut n);
                let a = g.vector([bp.action[2 * j], bp.action[2 * j + 1]]);
                o == bt.obs[row.clone()]
                    && n == bt.next_obs[row.clone()]
                    && a == [bt.action[2 * i], bt.action[2 * i + 1]]
            })
            .collect();
        assert_eq!(images.len(), 1, "row {i}: images {images:?}");
        seen[images[0] as usize] += 1;
        assert_eq!(bt.reward[i], bp.reward[j], "the reward of the row itself");
        assert_eq!(bt.terminated[i], bp.terminated[j]);
    }
    assert!(matched_rows > 100, "{matched_rows} rows compared");
    assert!(
        seen.iter().all(|&n| n > 0),
        "every symmetry drawn: {seen:?}"
    );
}

#[test]
fn observations_that_cannot_turn_are_refused_naming_the_field() {
    let e = HerBuffer::new(
        HerConfig {
            symmetry: Symmetry::Dihedral,
            ..HerConfig::default()
        },
        0.98,
        2,
        ACT_DIM,
        REWARD,
        crate::common::goals(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("symmetry") && e.contains("ego"), "{e}");
    assert!(buffer(Symmetry::Dihedral).is_ok());
}
