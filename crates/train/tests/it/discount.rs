//! `gamma = "auto"`: resolved on the run's map before the agent is built.

use rlpath_agents::Discount;
use rlpath_train::{Algo, EpisodeRecord};

use super::training::{open_map, tiny, train};

#[test]
fn an_auto_discount_follows_the_map() {
    // The episodes of a short run, and the discount and step limit its summary reports.
    let run = |map, gamma: &str| -> (Vec<EpisodeRecord>, Option<f64>, Option<u32>) {
        let config = tiny(12, 3)
            .with_sets(&[format!("sac.gamma={gamma}")])
            .expect("sets");
        let rec = train(Algo::HerSac, config, map);
        let summary = rec.summary.expect("a summary");
        (rec.episodes, summary.discount, summary.step_limit)
    };
    // 10 x 10, start (1, 1), goal (8, 8): 10 optimal steps, a horizon below the floor's 50.
    let short = open_map(10.0, [8.0, 8.0], vec![]);
    let (auto, discount, limit) = run(short.clone(), "auto");
    assert_eq!((discount, limit), (Some(Discount::AUTO_FLOOR), Some(30)));
    assert_eq!(auto, run(short, &Discount::AUTO_FLOOR.to_string()).0);
    // 30 x 30 to (28, 28): 39 optimal steps, a horizon of 78 (gamma 1 - 1/78).
    let long = open_map(30.0, [28.0, 28.0], vec![]);
    let steps = (27.0_f64 * 2.0_f64.sqrt()).ceil();
    let resolved = Discount::Auto.value(Some(steps));
    assert!((1.0 / (1.0 - resolved) - 78.0).abs() < 1e-9, "{resolved}");
    let (auto, discount, _) = run(long.clone(), "auto");
    assert_eq!(discount, Some(resolved));
    assert_eq!(auto, run(long.clone(), &format!("{resolved:?}")).0);
    assert_ne!(auto, run(long, "0.98").0);
}
