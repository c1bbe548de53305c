//! `sac.entropy_anneal`: the trainer tells the agent how far the run is before each
//! episode, and SAC's temperature then learns towards the lowered target: the run is the
//! plain one's exactly until the target starts to move, and its temperature ends lower.

use std::ops::ControlFlow;

use rlpath_planners::validate_reachable;
use rlpath_train::{Algo, Callback, EpisodeRecord, RunConfig, Trainer, UpdateInfo};

use crate::resume::open_map;

/// The temperature after each episode's updates.
#[derive(Default)]
struct Alphas(Vec<f64>);

impl Callback for Alphas {
    fn on_episode(&mut self, _: &EpisodeRecord, u: &UpdateInfo) -> ControlFlow<()> {
        self.0.push(u.alpha.unwrap_or(f64::NAN));
        ControlFlow::Continue(())
    }
}

fn alphas(extra: &[&str]) -> Vec<f64> {
    let map = open_map();
    let mut sets: Vec<String> = [
        "episodes=20",
        "train.minimal_episodes=2",
        "train.n_train=20",
        "train.batch_size=32",
        "train.eval_every=100",
        "env.max_steps=20",
        "sac.hidden=[16, 16]",
        // A fast temperature, so that 20 episodes show where it goes.
        "sac.alpha_lr=0.05",
    ]
    .map(String::from)
    .to_vec();
    sets.extend(extra.iter().map(|s| s.to_string()));
    let config = RunConfig::resolve(Some(Algo::HerSac), None, &sets).expect("valid config");
    let optimal = validate_reachable(&map).expect("reachable").length;
    let t = Trainer::new(config, map, optimal).expect("trainer");
    let mut rec = Alphas::default();
    let mut cbs: [&mut dyn Callback; 1] = [&mut rec];
    t.run(&mut cbs).expect("trains");
    rec.0
}

#[test]
fn the_temperature_follows_the_lowered_target_only_once_it_moves() {
    let plain = alphas(&[]);
    // From half the run (episode 11: 10 of 20 begun) down to -8 at the last episode.
    let annealed = alphas(&["sac.entropy_anneal={ to = -8.0, after = 0.5 }"]);
    assert_eq!(plain.len(), 20);
    // Episodes 1-11 begin at progress <= 0.5: the same run, bit for bit.
    for e in 0..11 {
        assert!(
            plain[e].to_bits() == annealed[e].to_bits()
                || (plain[e].is_nan() && annealed[e].is_nan()),
            "episode {}: {} against {}",
            e + 1,
            plain[e],
            annealed[e]
        );
    }
    // Then a lower target: the temperature falls below the plain run's, and stays below.
    for e in 13..20 {
        assert!(
            annealed[e] < plain[e],
            "episode {}: {} not below {}",
            e + 1,
            annealed[e],
            plain[e]
        );
    }
    assert!(
        annealed[19] < 0.8 * plain[19],
        "the last temperature {} is not well below {}",
        annealed[19],
        plain[19]
    );
}

#[test]
fn a_bad_anneal_is_refused_naming_its_key() {
    for (set, key) in [
        (
            "sac.entropy_anneal={ to = -3.0, after = 1.0 }",
            "sac.entropy_anneal.after",
        ),
        (
            "sac.entropy_anneal={ to = -3.0, after = -0.1 }",
            "sac.entropy_anneal.after",
        ),
        (
            "sac.entropy_anneal={ to = nan, after = 0.5 }",
            "sac.entropy_anneal.to",
        ),
        (
            "sac.entropy_anneal={ to = inf, after = 0.5 }",
            "sac.entropy_anneal.to",
        ),
    ] {
        let e = RunConfig::resolve(Some(Algo::HerSac), None, &[set.to_string()]).expect_err(set);
        assert_eq!(e.key.as_deref(), Some(key), "{set}: {e}");
    }
    let e = RunConfig::resolve(
        Some(Algo::HerSac),
        None,
        &["sac.entropy_anneal={ to = -3.0 }".to_string()],
    )
    .expect_err("no `after`");
    assert!(e.to_string().contains("after"), "{e}");
    // A fixed temperature has no target to move.
    let e = RunConfig::resolve(
        Some(Algo::HerSac),
        None,
        &[
            "sac.learn_alpha=false".to_string(),
            "sac.entropy_anneal={ to = -3.0, after = 0.5 }".to_string(),
        ],
    )
    .expect_err("a fixed temperature");
    assert_eq!(e.key.as_deref(), Some("sac.entropy_anneal"), "{e}");
    assert!(e.to_string().contains("learn_alpha"), "{e}");
}
