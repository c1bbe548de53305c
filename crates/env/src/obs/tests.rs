//! Unit tests of the observation kinds.
use super::*;
use rlpath_map::{Map, Point};

#[test]
fn scale_roundtrip_and_range() {
    assert_eq!(scale(0.0, 20.0), -1.0);
    assert_eq!(scale(20.0, 20.0), 1.0);
    assert_eq!(scale(10.0, 20.0), 0.0);
    assert!((unscale(scale(3.7, 20.0), 20.0) - 3.7).abs() < 1e-5);
}

#[test]
fn bad_range_config_is_named() {
    let c = ObservationConfig::RangeSensors {
        rays: 0,
        max_range: 5.0,
        frequencies: 0,
        actor_features: false,
    };
    assert!(c
        .validate()
        .unwrap_err()
        .to_string()
        .contains("observation.rays"));
}

/// An obstacle-free map 20 wide and `height` high, start (1, 1), goal (15, 5).
fn empty_map(height: f64) -> Map {
    rlpath_map::parse_map(
        &format!(
            "width = 20.0\nheight = {height:?}\nrobot_radius = 0.25\ngoal_tolerance = 0.5\n\
             start = [1.0, 1.0]\ngoal = [15.0, 5.0]\n"
        ),
        None,
    )
    .unwrap()
}

#[test]
fn range_sensors_with_fourier_features() {
    let map = empty_map(20.0);
    let cfg = |frequencies, actor_features| ObservationConfig::RangeSensors {
        rays: 4,
        max_range: 3.0,
        frequencies,
        actor_features,
    };
    // Position, 4 readings, 2 octaves of 4 features; the goal and its 8 features.
    let c = cfg(2, false);
    assert_eq!((c.dim(), c.goal_dim(), c.input_dim()), (14, 10, 24));
    // The actor: position, readings, bare goal; never the features.
    assert_eq!(c.actor_columns(), Some(vec![0, 1, 2, 3, 4, 5, 14, 15]));
    assert_eq!(cfg(2, true).actor_columns(), None);
    assert_eq!(cfg(0, false).actor_columns(), None, "nothing to hide");
    assert_eq!(cfg(0, false).input_dim(), 8);

    let b = ObservationBuilder::new(c.clone(), &map).unwrap();
    let mut o = vec![0.0f32; 14];
    b.write_observation(&map, Point::new(1.0, 10.0), [0.0; 2], 0.0, &mut o);
    // +x: free for 3 (capped) -> 1; -x: the border 0.75 away.
    assert_eq!(o[2], 1.0);
    assert!((o[4] - (2.0 * 0.75 / 3.0 - 1.0) as f32).abs() < 1e-6);
    let f = ObservationBuilder::new(
        ObservationConfig::Fourier {
            frequencies: 2,
            actor_features: false,
        },
        &map,
    )
    .unwrap();
    let mut fo = vec![0.0f32; 10];
    f.write_observation(&map, Point::new(1.0, 10.0), [0.0; 2], 0.0, &mut fo);
    assert_eq!(&o[..2], &fo[..2]);
    assert_eq!(&o[6..], &fo[2..], "the same features, after the readings");
    let (mut g, mut fg) = (vec![0.0f32; 10], vec![0.0f32; 10]);
    b.write_goal(Point::default(), Point::new(15.0, 5.0), &mut g);
    f.write_goal(Point::default(), Point::new(15.0, 5.0), &mut fg);
    assert_eq!(g, fg);

    let too_many = cfg(17, false).validate().unwrap_err().to_string();
    assert!(too_many.contains("observation.frequencies"), "{too_many}");
    assert!(cfg(0, false).validate().is_ok() && cfg(16, true).validate().is_ok());
}

#[test]
fn fourier_features_encode_position_and_goal() {
    let map = empty_map(10.0);
    let b = ObservationBuilder::new(
        ObservationConfig::Fourier {
            frequencies: 3,
            actor_features: false,
        },
        &map,
    )
    .unwrap();
    assert_eq!(b.dim(), 14);
    assert_eq!(b.goal_dim(), 14);
    assert_eq!(
        ObservationConfig::Fourier {
            frequencies: 3,
            actor_features: false
        }
        .dim(),
        14
    );
    assert_eq!(
        ObservationConfig::Fourier {
            frequencies: 3,
            actor_features: false
        }
        .input_dim(),
        28
    );
    assert_eq!(ObservationConfig::Position.input_dim(), 4);
    let f3 = ObservationConfig::Fourier {
        frequencies: 3,
        actor_features: false,
    };
    assert_eq!(f3.actor_columns(), Some(vec![0, 1, 14, 15]));
    let all = ObservationConfig::Fourier {
        frequencies: 3,
        actor_features: true,
    };
    assert_eq!(all.actor_columns(), None);
    assert_eq!(ObservationConfig::Position.actor_columns(), None);
    let mut o = vec![0.0f32; 14];
    b.write_observation(&map, Point::new(15.0, 2.5), [0.0; 2], 0.0, &mut o);
    let (x, y) = (0.5f64, -0.5f64);
    assert_eq!(&o[..2], &[x as f32, y as f32]);
    for k in 0..3 {
        let w = std::f64::consts::PI * f64::from(1u32 << k);
        let want = [(w * x).sin(), (w * x).cos(), (w * y).sin(), (w * y).cos()];
        for (j, v) in want.iter().enumerate() {
            assert!(
                (f64::from(o[2 + 4 * k + j]) - v).abs() < 1e-6,
                "k {k} j {j}"
            );
        }
    }
    let mut g = vec![0.0f32; 14];
    b.write_goal(Point::default(), Point::new(15.0, 2.5), &mut g);
    assert_eq!(g, o, "a goal is encoded as a position is");
    let bad = ObservationConfig::Fourier {
        frequencies: 0,
        actor_features: false,
    };
    assert!(bad
        .validate()
        .unwrap_err()
        .to_string()
        .contains("observation.frequencies"));
}

fn ego(last_action: bool) -> ObservationConfig {
    ego_with(last_action, None)
}

/// [`ego`] with visit sectors.
fn ego_visits(
    last_action: bool,
    sectors: u32,
    range: f64,
    far_range: Option<f64>,
) -> ObservationConfig {
    let visits = Visits {
        sectors,
        range,
        far_range,
    };
    ego_with(last_action, Some(visits))
}

fn ego_with(last_action: bool, visits: Option<Visits>) -> ObservationConfig {
    ObservationConfig::Ego {
        rays: 8,
        max_range: 3.0,
        goal_range: 10.0,
        last_action,
        changes: false,
        visits,
    }
}

/// A `w` x `h` world with one 2 x 2 block whose lower-left corner is at `(bx, by)`.
fn block_map(w: f64, h: f64, bx: f64, by: f64) -> Map {
    rlpath_map::parse_map(
        &format!(
            "width = {w:?}\nheight = {h:?}\nstart = [{:?}, {:?}]\ngoal = [{:?}, {:?}]\n\
             [[obstacles]]\nmin = [{bx:?}, {by:?}]\nmax = [{:?}, {:?}]\n",
            bx - 1.0,
            by + 1.0,
            bx + 4.0,
            by + 1.0,
            bx + 2.0,
            by + 2.0
        ),
        None,
    )
    .unwrap()
}

#[test]
fn ego_sizes_and_defaults() {
    let c = ego(false);
    assert_eq!((c.dim(), c.goal_dim(), c.input_dim()), (8, 3, 11));
    assert_eq!(ego(true).dim(), 10);
    assert!(c.is_transferable() && !ObservationConfig::Position.is_transferable());
    assert_eq!(c.actor_columns(), None);
    let d: ObservationConfig = toml::from_str("kind = \"ego\"").unwrap();
    assert_eq!(
        d,
        ObservationConfig::Ego {
            rays: DEFAULT_EGO_RAYS,
            max_range: DEFAULT_EGO_RANGE,
            goal_range: DEFAULT_GOAL_RANGE,
            last_action: false,
            changes: false,
            visits: None,
        }
    );
    let bad = ObservationConfig::Ego {
        rays: 8,
        max_range: 3.0,
        goal_range: f64::NAN,
        last_action: false,
        changes: false,
        visits: None,
    };
    assert!(bad
        .validate()
        .unwrap_err()
        .to_string()
        .contains("observation.goal_range"));
}

#[test]
fn ego_goal_is_relative_and_capped() {
    let map = block_map(20.0, 20.0, 8.0, 8.0);
    let b = ObservationBuilder::new(ego(false), &map).unwrap();
    let mut g = [0.0f32; 3];
    b.write_goal(Point::new(1.0, 1.0), Point::new(4.0, 5.0), &mut g);
    assert!((g[0] - (2.0 * 5.0 / 10.0 - 1.0) as f32).abs() < 1e-6);
    assert!(
        (g[1] - 0.6).abs() < 1e-6 && (g[2] - 0.8).abs() < 1e-6,
        "{g:?}"
    );
    b.write_goal(Point::new(1.0, 1.0), Point::new(19.0, 1.0), &mut g);
    assert_eq!(g, [1.0, 1.0, 0.0], "capped at the goal range");
    b.write_goal(Point::new(3.0, 3.0), Point::new(3.0, 3.0), &mut g);
    assert_eq!(g, [-1.0, 0.0, 0.0], "on the goal");
    let with = ObservationBuilder::new(ego(true), &map).unwrap();
    let mut o = [0.0f32; 10];
    with.write_observation(&map, Point::new(5.0, 9.0), [0.25, -1.0], 0.0, &mut o);
    assert_eq!(&o[8..], &[0.25, -1.0]);
}

/// The same local situation in a map, its translated copy and its enlarged copy gives the
/// same input: nothing depends on the world's size or on absolute coordinates.
#[test]
fn ego_inputs_are_invariant_to_translation_and_world_size() {
    let cases = [
        block_map(20.0, 20.0, 8.0, 8.0),
        block_map(20.0, 20.0, 11.5, 6.25),
        block_map(40.0, 25.0, 20.0, 13.0),
    ];
    let mut inputs = Vec::new();
    for map in &cases {
        let b = ObservationBuilder::new(ego(true), map).unwrap();
        let o0 = map.obstacles()[0].min;
        let pos = Point::new(o0.x - 1.0, o0.y + 1.0);
        let goal = Point::new(o0.x + 4.0, o0.y + 1.0);
        let mut v = vec![0.0f32; 13];
        b.write_observation(map, pos, [0.5, 0.5], 0.0, &mut v[..10]);
        b.write_goal(pos, goal, &mut v[10..]);
        inputs.push(v);
    }
    // The block is 1 unit (0.75 grown) to the right of the robot; the others are free.
    assert!(inputs[0][0] < 0.0, "{:?}", inputs[0]);
    for v in &inputs[1..] {
        for (a, b) in inputs[0].iter().zip(v) {
            assert!((a - b).abs() < 1e-5, "{:?} vs {v:?}", inputs[0]);
        }
    }
    // The position kinds are not invariant: the check above can fail.
    let p = |map: &Map| {
        let b = ObservationBuilder::new(ObservationConfig::Position, map).unwrap();
        let mut v = [0.0f32; 2];
        let o0 = map.obstacles()[0].min;
        b.write_observation(
            map,
            Point::new(o0.x - 1.0, o0.y + 1.0),
            [0.0; 2],
            0.0,
            &mut v,
        );
        v
    };
    assert_ne!(p(&cases[0]), p(&cases[1]));
}

/// The image of `p` under `g` in a `w` x `h` world turned with it (a quarter turn maps
/// `[0, w] x [0, h]` onto `[0, h] x [0, w]`).
fn turned_point(g: Dihedral, p: Point, w: f64, h: f64) -> (Point, f64, f64) {
    let (mut x, mut y, mut w, mut h) = (p.x, p.y, w, h);
    if g.mirror {
        y = h - y;
    }
    for _ in 0..g.quarter_turns {
        (x, y, w, h) = (h - y, x, h, w);
    }
    (Point::new(x, y), w, h)
}

/// A transformed input is the input of the turned world at the turned position, for each
/// of the eight symmetries: readings, changes, last action and goal.
#[test]
fn dihedral_images_are_the_inputs_of_the_turned_world() {
    let (w, h) = (20.0, 12.0);
    let blocks = [((3.0, 2.0), (6.0, 4.5)), ((9.0, 7.0), (10.0, 11.0))];
    let cfg = ObservationConfig::Ego {
        rays: 16,
        max_range: 5.0,
        goal_range: 10.0,
        last_action: true,
        changes: true,
        visits: Some(Visits {
            sectors: 8,
            range: 1.5,
            far_range: Some(3.0),
        }),
    };
    let (pos, goal, last) = (Point::new(7.3, 5.1), Point::new(15.0, 9.0), [0.6f32, -0.3]);
    // Earlier positions: here (every sector), near in several directions, one too far.
    let trail = [
        Point::new(7.3, 5.1),
        Point::new(8.3, 5.2),
        Point::new(6.0, 6.4),
        Point::new(7.1, 3.2),
        Point::new(8.1, 3.9),
        Point::new(12.0, 5.0),
    ];
    let input_in = |g: Dihedral| {
        let (p, tw, th) = turned_point(g, pos, w, h);
        let (q, _, _) = turned_point(g, goal, w, h);
        let mut text = format!(
            "width = {tw:?}\nheight = {th:?}\nstart = [{:?}, {:?}]\ngoal = [{:?}, {:?}]\n",
            p.x, p.y, q.x, q.y
        );
        for ((x0, y0), (x1, y1)) in blocks {
            let (a, _, _) = turned_point(g, Point::new(x0, y0), w, h);
            let (b, _, _) = turned_point(g, Point::new(x1, y1), w, h);
            text += &format!(
                "[[obstacles]]\nmin = [{:?}, {:?}]\nmax = [{:?}, {:?}]\n",
                a.x.min(b.x),
                a.y.min(b.y),
                a.x.max(b.x),
                a.y.max(b.y)
            );
        }
        let map = rlpath_map::parse_map(&text, None).unwrap();
        let b = ObservationBuilder::new(cfg.clone(), &map).unwrap();
        let mut v = vec![0.0f32; cfg.input_dim()];
        let n = cfg.dim();
        b.write_observation(&map, p, g.vector(last), 0.0, &mut v[..n]);
        let turned: Vec<Point> = trail.iter().map(|&t| turned_point(g, t, w, h).0).collect();
        b.write_visits(p, &turned, &mut v[b.visits().unwrap()]);
        // Changes: made up, but each ray's own, so that re-indexing them shows.
        let changes = b.changes().unwrap();
        for k in 0..16 {
            let a = std::f64::consts::TAU * k as f64 / 16.0;
            let d = g.vector([a.cos() as f32, a.sin() as f32]);
            let j = (0..16)
                .min_by(|&i, &j| {
                    let e = |i: usize| {
                        let b = std::f64::consts::TAU * i as f64 / 16.0;
                        (b.cos() - f64::from(d[0])).hypot(b.sin() - f64::from(d[1]))
                    };
                    e(i).total_cmp(&e(j))
                })
                .unwrap();
            v[changes.start + j] = 0.01 * k as f32;
        }
        b.write_goal(p, q, &mut v[n..]);
        (b, v)
    };
    let (b, original) = input_in(Dihedral::IDENTITY);
    b.check_dihedral().unwrap();
    let mut distinct = 0;
    for i in 0..8 {
        let g = Dihedral::from_index(i);
        let (_, expected) = input_in(g);
        let mut got = original.clone();
        b.transform(g, &mut got);
        for (k, (a, e)) in got.iter().zip(&expected).enumerate() {
            assert!((a - e).abs() < 1e-5, "g {g:?}, input {k}: {a} vs {e}");
        }
        distinct += usize::from(got != original);
    }
    assert_eq!(
        distinct, 7,
        "every element but the identity changes this input"
    );
    let odd = ObservationConfig::Ego {
        rays: 6,
        max_range: 5.0,
        goal_range: 10.0,
        last_action: false,
        changes: false,
        visits: None,
    };
    let map = block_map(20.0, 20.0, 8.0, 8.0);
    let e = ObservationBuilder::new(odd, &map)
        .unwrap()
        .check_dihedral()
        .unwrap_err();
    assert!(e.contains("multiple of 4"), "{e}");
    let e = ObservationBuilder::new(ObservationConfig::Position, &map)
        .unwrap()
        .check_dihedral()
        .unwrap_err();
    assert!(e.contains("ego"), "{e}");
}

/// Visit sectors count the earlier positions within range by direction, the current
/// position in every sector, and saturate at the cap.
#[test]
fn visits_count_earlier_positions_by_direction() {
    let map = block_map(20.0, 20.0, 14.0, 14.0);
    let cfg = ego_visits(true, 4, 2.0, None);
    assert_eq!(cfg.dim(), 8 + 2 + 4);
    let b = ObservationBuilder::new(cfg, &map).unwrap();
    assert_eq!(b.visits(), Some(10..14));
    let at = Point::new(5.0, 5.0);
    let mut o = [0.0f32; 14];
    b.write_observation(&map, at, [0.0; 2], 0.0, &mut o);
    assert_eq!(&o[10..], &[-1.0; 4], "no trail: empty sectors");
    let trail = [
        Point::new(6.0, 5.2), // +x
        Point::new(6.5, 4.5), // +x
        Point::new(5.1, 6.5), // +y
        Point::new(3.0, 5.0), // -x, at the range
        Point::new(5.0, 2.9), // -y, beyond it
        Point::new(5.0, 5.0), // here: every sector
    ];
    let mut v = [0.0f32; 4];
    b.write_visits(at, &trail, &mut v);
    let scaled = |c: f32| 2.0 * c / Visits::CAP as f32 - 1.0;
    assert_eq!(v, [scaled(3.0), scaled(2.0), scaled(2.0), scaled(1.0)]);
    let many = vec![Point::new(5.5, 5.0); 20];
    b.write_visits(at, &many, &mut v);
    assert_eq!(v, [1.0, -1.0, -1.0, -1.0], "capped");
    let bad = ego_visits(false, 0, 2.0, None);
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("observation.visits.sectors"), "{e}");
    let parsed: ObservationConfig =
        toml::from_str("kind = \"ego\"\nvisits = { sectors = 8 }").unwrap();
    assert_eq!(
        parsed.visits(),
        Some(Visits {
            sectors: 8,
            range: 3.0,
            far_range: None,
        })
    );
    // A far ring: positions beyond the range and within the far range, in sectors of
    // their own after the near ones.
    let far = ego_visits(true, 4, 2.0, Some(6.0));
    assert_eq!(far.dim(), 8 + 2 + 8);
    let b = ObservationBuilder::new(far, &map).unwrap();
    assert_eq!(b.visits(), Some(10..18));
    let mut v = [0.0f32; 8];
    b.write_visits(at, &trail, &mut v);
    // Near as before; far: the one at 2.1 below (-y); the one at 7 to the right is out.
    let mut more = trail.to_vec();
    more.push(Point::new(12.0, 5.0));
    let mut w = [0.0f32; 8];
    b.write_visits(at, &more, &mut w);
    assert_eq!(v, w, "beyond the far range: nowhere");
    assert_eq!(
        v,
        [
            scaled(3.0),
            scaled(2.0),
            scaled(2.0),
            scaled(1.0),
            -1.0,
            -1.0,
            -1.0,
            scaled(1.0)
        ]
    );
    let bad = ego_visits(false, 4, 2.0, Some(1.0));
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("observation.visits.far_range"), "{e}");
}
