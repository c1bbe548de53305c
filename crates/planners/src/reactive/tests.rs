use super::*;
use rlpath_map::{parse_map, MoverMode, MoverSpec};

/// The environment's rule, in miniature: a blocked move stays put, a mover's strike ends
/// the episode. Returns (reached, struck, blocked moves, steps).
fn run(kind: ReactiveKind, map: &Map, limit: u32) -> (bool, bool, u32, u32) {
    let (mut p, goal) = (map.start(), map.goal());
    let mut c = Reactive::new(kind, map, p, goal, 1.0).expect("a static path");
    let mut blocked = 0;
    for t in 0..limit {
        let a = c.decide(map, p, f64::from(t));
        let a = Point::new(a.x.clamp(-1.0, 1.0), a.y.clamp(-1.0, 1.0));
        assert!(a.is_finite(), "{}: {a:?}", kind.name());
        let q = p + a;
        let free = map.segment_free(p, q);
        let to = if free { q } else { p };
        if map.struck_by_mover(p, to, f64::from(t)) {
            return (false, true, blocked, t + 1);
        }
        if free {
            p = q;
        } else {
            blocked += 1;
        }
        if p.dist(goal) <= map.goal_tolerance() {
            return (true, false, blocked, t + 1);
        }
    }
    (false, false, blocked, limit)
}

/// A 20 x 20 world, start (2, 10), goal (18, 10), a 1 x 1 mover going up and down
/// x = 10 timed to meet a robot that goes straight at full speed.
fn crossing() -> Map {
    let mut spec = parse_map(
        "name = \"cross\"\nwidth = 20.0\nheight = 20.0\nstart = [2.0, 10.0]\ngoal = [18.0, 10.0]\n",
        None,
    )
    .expect("map")
    .spec()
    .clone();
    spec.movers.push(MoverSpec {
        size: [1.0, 1.0],
        path: vec![[10.0, 3.0], [10.0, 17.0]],
        speed: 0.5,
        mode: MoverMode::Bounce,
        phase: 3.0,
    });
    Map::new(spec).expect("valid")
}

#[test]
fn blind_following_is_struck_and_the_baselines_that_see_movers_get_through() {
    let map = crossing();
    let (reached, struck, _, _) = run(ReactiveKind::FollowExact, &map, 100);
    assert!(
        struck && !reached,
        "the crossing mover is timed to meet a blind robot"
    );
    for kind in [
        ReactiveKind::AstarReplan,
        ReactiveKind::Orca,
        ReactiveKind::ApfLive,
    ] {
        let (reached, struck, blocked, steps) = run(kind, &map, 100);
        assert!(
            reached && !struck && blocked == 0,
            "{}: reached {reached}, struck {struck}, blocked {blocked}, steps {steps}",
            kind.name()
        );
    }
}

#[test]
fn without_movers_every_baseline_reaches_the_goal_round_a_wall() {
    let map = parse_map(
        "name = \"wall\"\nwidth = 20.0\nheight = 20.0\nstart = [2.0, 10.0]\ngoal = [18.0, 10.0]\n\
         [[obstacles]]\nmin = [9.0, 8.0]\nmax = [11.0, 15.0]\n",
        None,
    )
    .expect("map");
    // APF stops in front of a wall across its way (the classic local minimum); it passes
    // a block beside the straight line.
    let beside = parse_map(
        "name = \"beside\"\nwidth = 20.0\nheight = 20.0\nstart = [2.0, 10.0]\ngoal = [18.0, 10.0]\n\
         [[obstacles]]\nmin = [9.0, 10.6]\nmax = [11.0, 15.0]\n",
        None,
    )
    .expect("map");
    let (reached, _, blocked, steps) = run(ReactiveKind::ApfLive, &beside, 100);
    assert!(
        reached && blocked == 0,
        "apf-live beside a block: {steps} steps"
    );
    for kind in [
        ReactiveKind::AstarReplan,
        ReactiveKind::Orca,
        ReactiveKind::FollowExact,
    ] {
        let (reached, struck, blocked, steps) = run(kind, &map, 100);
        assert!(
            reached && !struck && blocked == 0,
            "{}: reached {reached}, blocked {blocked}, steps {steps}",
            kind.name()
        );
    }
    // The followers go the exact way: 16 units and a little round the wall.
    let (_, _, _, steps) = run(ReactiveKind::FollowExact, &map, 100);
    assert!(steps <= 19, "{steps}");
}

#[test]
fn names_parse_back_and_unknown_ones_are_listed() {
    for k in ReactiveKind::ALL {
        assert_eq!(k.name().parse::<ReactiveKind>(), Ok(k));
    }
    let e = "dwa".parse::<ReactiveKind>().unwrap_err();
    assert!(e.contains("astar-replan") && e.contains("dwa"), "{e}");
}
