//! The `ego` observation's `visits`: the world keeps the episode's trail, the sectors
//! show it, and a reset forgets it.

use std::sync::Arc;

use rlpath_env::{Env, EnvConfig, GoalEnv, ObservationConfig, PathWorld, Visits};
use rlpath_map::parse_map;

#[test]
fn the_trail_shows_in_the_sectors_and_a_reset_forgets_it() {
    let map = parse_map(
        "width = 20.0\nheight = 20.0\nstart = [5.0, 5.0]\ngoal = [15.0, 15.0]\n",
        None,
    )
    .expect("map");
    let cfg = ObservationConfig::Ego {
        rays: 8,
        max_range: 5.0,
        goal_range: 10.0,
        last_action: false,
        changes: false,
        visits: Some(Visits {
            sectors: 4,
            range: 2.0,
            far_range: None,
        }),
    };
    let mut env = PathWorld::with_observation(Arc::new(map), EnvConfig::paper(), cfg).expect("env");
    assert_eq!(env.observation_dim(), 12);
    let mut o = vec![0.0f32; 12];
    env.write_observation(&mut o);
    assert_eq!(&o[8..], &[-1.0; 4], "nothing behind at the start");
    // Two steps along +x: the start and the first position lie behind (-x).
    env.step(&[0.5, 0.0]).expect("step");
    env.step(&[0.5, 0.0]).expect("step");
    env.write_observation(&mut o);
    let scaled = |c: f32| 2.0 * c / Visits::CAP as f32 - 1.0;
    assert_eq!(&o[8..], &[-1.0, -1.0, scaled(2.0), -1.0], "{o:?}");
    // Back once: the position one step ahead (+x) and one behind (-x), and where the
    // robot stands again, which counts everywhere.
    env.step(&[-0.5, 0.0]).expect("step");
    env.write_observation(&mut o);
    assert_eq!(
        &o[8..],
        &[scaled(2.0), scaled(1.0), scaled(2.0), scaled(1.0)],
        "{o:?}"
    );
    env.reset();
    env.write_observation(&mut o);
    assert_eq!(&o[8..], &[-1.0; 4], "a reset forgets the trail");
}
