//! The blocked collision kernel (`or_hits_any`) answers exactly as the one-off test
//! (`segment_hits_open_rect`), on random segments and on the cases that need care:
//! moves along an edge, ending on an edge or a corner, zero-length and axis-parallel ones.

use proptest::prelude::*;
use rlpath_map::{or_hits_any, segment_hits_open_rect, Point, Rect, LANES};

/// Coordinates on a coarse lattice half the time, so that segments start, end and run
/// exactly on rectangle edges and corners.
fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![(0i32..=16).prop_map(|k| f64::from(k) * 0.5), 0.0f64..8.0,]
}

fn rect() -> impl Strategy<Value = Rect> {
    (coord(), coord(), 0.0f64..3.0, 0.0f64..3.0)
        .prop_map(|(x, y, w, h)| Rect::new(x, y, x + w.round() * 0.5 + 0.25, y + h))
}

fn segment() -> impl Strategy<Value = (Point, Point)> {
    (coord(), coord(), coord(), coord(), 0u8..4).prop_map(|(a, b, c, d, kind)| {
        let p = Point::new(a, b);
        let q = match kind {
            0 => Point::new(c, b), // horizontal
            1 => Point::new(a, d), // vertical
            2 => p,                // no move
            _ => Point::new(c, d),
        };
        (p, q)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn blocked_kernel_equals_the_one_off_test(
        segs in prop::collection::vec(segment(), 0..3 * LANES + 3),
        rects in prop::collection::vec(rect(), 0..6),
        already in any::<u64>(),
    ) {
        let n = segs.len();
        let px: Vec<f64> = segs.iter().map(|s| s.0.x).collect();
        let py: Vec<f64> = segs.iter().map(|s| s.0.y).collect();
        let qx: Vec<f64> = segs.iter().map(|s| s.1.x).collect();
        let qy: Vec<f64> = segs.iter().map(|s| s.1.y).collect();
        // Flags already set stay set (the kernel ors into them).
        let before: Vec<bool> = (0..n).map(|i| already >> (i % 64) & 1 == 1).collect();
        let mut blocked = before.clone();
        or_hits_any(&px, &py, &qx, &qy, &rects, &mut blocked);
        for i in 0..n {
            let expected = before[i]
                || rects.iter().any(|r| segment_hits_open_rect(segs[i].0, segs[i].1, r));
            prop_assert_eq!(blocked[i], expected, "segment {} {:?}", i, segs[i]);
        }
    }
}

#[test]
fn a_hit_in_any_lane_of_a_block_is_found() {
    let r = Rect::new(1.0, 1.0, 2.0, 2.0);
    for k in 0..2 * LANES + 1 {
        let n = 2 * LANES + 1;
        let mut px = vec![0.0; n];
        let mut py = vec![0.0; n];
        let mut qx = vec![0.5; n];
        let mut qy = vec![0.5; n];
        // Only segment k crosses the rectangle.
        (px[k], py[k], qx[k], qy[k]) = (0.0, 1.5, 3.0, 1.5);
        let mut blocked = vec![false; n];
        or_hits_any(&px, &py, &qx, &qy, &[r], &mut blocked);
        let expected: Vec<bool> = (0..n).map(|i| i == k).collect();
        assert_eq!(blocked, expected, "lane {k}");
    }
}
