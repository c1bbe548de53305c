//! A small generalist: trained over an easy map family (10 x 10 worlds with one or two
//! rectangles) with the transferable observation, then run zero-shot on maps of the
//! family's test split, which it never saw. It must reach the goal on most of them, and
//! far more often than the same policy before training.

use rlpath_experiment::benchmark::{run_benchmark, summarise, Method, SuiteOptions, SuiteSpec};
use rlpath_experiment::{Control, Navigator};
use rlpath_train::{Callback, RunConfig, RunDir, Trainer};
use rlpath_worlds::Split;

const FAMILY: &str =
    "[maps]\nfamily = \"sparse\"\nwidth = 10.0\nheight = 10.0\nmin_distance = 3.0\n";

fn config(episodes: usize) -> RunConfig {
    let sets = [
        format!("episodes={episodes}"),
        "env.max_steps=\"auto\"".into(),
        "env.action_clip=\"disk\"".into(),
        "observation={kind = \"ego\", rays = 8, max_range = 3.0, goal_range = 5.0}".into(),
        "train.minimal_episodes=10".into(),
        "train.n_train=30".into(),
        "train.batch_size=64".into(),
        "train.eval_every=1000".into(),
        "replay.k=4".into(),
        "sac.hidden=[32, 32]".into(),
        "maps={family = \"sparse\", width = 10.0, height = 10.0, min_distance = 3.0, eval_episodes = 5}".into(),
    ];
    RunConfig::resolve(Some(rlpath_train::Algo::HerSac), None, &sets).expect("valid config")
}

/// Trains `episodes` episodes into a run directory under `out`; returns the navigator.
fn trained(out: &std::path::Path, episodes: usize) -> Navigator {
    let trainer = Trainer::over_maps(config(episodes)).expect("trainer");
    let mut dir =
        RunDir::create_named(out, "easy", trainer.config(), trainer.map()).expect("run dir");
    {
        let mut cbs: [&mut dyn Callback; 1] = [&mut dir];
        trainer.run(&mut cbs).expect("training runs");
    }
    Navigator::load(dir.path()).expect("the run loads as a policy")
}

fn test_success(nav: &mut Navigator) -> f64 {
    let dir = tempfile::tempdir().expect("tempdir");
    let spec = dir.path().join("easy.toml");
    std::fs::write(&spec, FAMILY).expect("spec");
    let options = SuiteOptions {
        split: Split::Test,
        count: 40,
        limit: None,
        seed: 0,
    };
    let suite = SuiteSpec::parse(spec.to_str().expect("utf-8"), options)
        .expect("a family spec file")
        .load()
        .expect("suite");
    let results = run_benchmark(
        &suite,
        &[Method::Policy(Control::PLAIN)],
        Some(nav),
        0,
        |_| {},
    )
    .expect("benchmark runs");
    assert_eq!(results.len(), 40);
    summarise(&results)[0].success_rate
}

#[test]
fn a_generalist_reaches_the_goal_on_maps_it_never_saw() {
    let out = tempfile::tempdir().expect("tempdir");
    let before = test_success(&mut trained(out.path(), 1));
    let after = test_success(&mut trained(out.path(), 400));
    eprintln!("success on 40 unseen test maps: {before} untrained, {after} after 400 episodes");
    assert!(
        after >= 0.5 && after >= before + 0.25,
        "success on 40 unseen test maps: {after} after 400 episodes, {before} after 1"
    );
}
