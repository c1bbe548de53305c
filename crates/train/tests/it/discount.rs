//! `gamma = "auto"`: resolved on the run's map before the agent is built.

use rlpath_agents::Discount;
use rlpath_train::Algo;

use super::training::{open_map, tiny, train};

#[test]
fn an_auto_discount_follows_the_map() {
    let episodes = |map, gamma: &str| {
        let config = tiny(12, 3)
            .with_sets(&[format!("sac.gamma={gamma}")])
            .expect("sets");
        train(Algo::HerSac, config, map).episodes
    };
    // 10 x 10, start (1, 1), goal (8, 8): 10 optimal steps, a horizon below the floor's 50.
    let short = open_map(10.0, [8.0, 8.0], vec![]);
    assert_eq!(
        episodes(short.clone(), "auto"),
        episodes(short, &Discount::AUTO_FLOOR.to_string())
    );
    // 30 x 30 to (28, 28): 39 optimal steps, a horizon of 78 (gamma 1 - 1/78).
    let long = open_map(30.0, [28.0, 28.0], vec![]);
    let steps = (27.0_f64 * 2.0_f64.sqrt()).ceil();
    let resolved = Discount::Auto.value(Some(steps));
    assert!(resolved > 0.98, "{resolved}");
    let auto = episodes(long.clone(), "auto");
    assert_eq!(auto, episodes(long.clone(), &format!("{resolved:?}")));
    assert_ne!(auto, episodes(long, "0.98"));
}
