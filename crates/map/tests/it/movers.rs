//! Moving obstacles: the exact test of a step in continuous time against a fine
//! time-sampled reference, at ordinary and at high speed (no tunnelling).

use proptest::prelude::*;
use rlpath_map::{Mover, MoverMode, MoverSpec, Point};

const RADIUS: f64 = 0.25;

fn mover() -> impl Strategy<Value = MoverSpec> {
    (
        prop::collection::vec((0.0..20.0f64, 0.0..20.0f64), 2..5),
        (0.2..3.0f64, 0.2..3.0f64),
        0.0..3.0f64,
        any::<bool>(),
        0.0..10.0f64,
    )
        .prop_map(|(path, size, speed, looped, phase)| MoverSpec {
            size: [size.0, size.1],
            path: path.into_iter().map(|(x, y)| [x, y]).collect(),
            speed,
            mode: if looped {
                MoverMode::Loop
            } else {
                MoverMode::Bounce
            },
            phase,
        })
}

/// The robot's step, from `p` to within 1.5 of it.
fn step() -> impl Strategy<Value = (Point, Point)> {
    (0.0..20.0f64, 0.0..20.0f64, -1.5..1.5f64, -1.5..1.5f64)
        .prop_map(|(x, y, dx, dy)| (Point::new(x, y), Point::new(x + dx, y + dy)))
}

/// The reference: `n + 1` instants of the step, the robot strictly inside the mover's
/// rectangle grown by `radius` at one of them.
fn sampled(m: &Mover, p: Point, q: Point, t0: f64, radius: f64, n: u32) -> bool {
    (0..=n).any(|i| {
        let s = f64::from(i) / f64::from(n);
        let r = m.rect_at(t0 + s, radius);
        r.contains_open(p + (q - p) * s)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Whatever the sampled reference sees is a hit; and whatever the exact test sees
    /// with a margin of 0.05 less clearance the reference sees too (inside that margin the
    /// robot stays at least 0.05 / 4.5 of a step: the relative speed is at most 1.5 + 3).
    #[test]
    fn the_exact_test_agrees_with_a_fine_time_sampled_reference(
        spec in mover(), (p, q) in step(), t0 in 0u32..60
    ) {
        let m = Mover::new(&spec);
        let t0 = f64::from(t0);
        if sampled(&m, p, q, t0, RADIUS, 2000) {
            prop_assert!(m.hits(p, q, t0, RADIUS));
        }
        if m.hits(p, q, t0, RADIUS - 0.05) {
            prop_assert!(sampled(&m, p, q, t0, RADIUS, 2000));
        }
    }

    /// A mover of up to 100 units a step that crosses a standing or slow robot within a
    /// step is caught, where the positions at the step's ends alone would miss it.
    #[test]
    fn fast_movers_do_not_tunnel(
        speed in 10.0..100.0f64, y in 2.0..18.0f64, x in 3.0..17.0f64, t0 in 0u32..20
    ) {
        let spec = MoverSpec {
            size: [0.5, 0.5],
            path: vec![[0.0, y], [20.0, y]],
            speed,
            mode: MoverMode::Bounce,
            phase: 0.0,
        };
        let m = Mover::new(&spec);
        let p = Point::new(x, y);
        let t0 = f64::from(t0);
        // In one step it covers at least 10 units of its 40-unit round trip, so over four
        // steps it passes x at least once: some step must hit.
        prop_assert!((0..4).any(|k| m.hits(p, p, t0 + f64::from(k), RADIUS)));
        // Each hit is confirmed by a fine reference.
        for k in 0..4 {
            let t = t0 + f64::from(k);
            if m.hits(p, p, t, RADIUS - 0.05) {
                prop_assert!(sampled(&m, p, p, t, RADIUS, 100_000));
            }
        }
    }
}
