//! `sparse` and `clutter`: random axis-aligned blocks inside the world that do not overlap
//! each other (they may touch, and touch the border).
//!
//! Each block's sides are drawn uniformly from `size` (each on its own, rounded to 0.01),
//! its lower-left corner uniformly where the block fits in the world. A block that
//! overlaps one placed before is drawn again, up to [`PLACE_TRIES`] times; then the whole
//! layout is given up. The count is drawn from `obstacles`, or (`clutter` with `density`)
//! blocks are added until their area reaches `density` times the world's.

use rand::Rng;
use rlpath_core::FieldError;
use rlpath_map::Rect;

use crate::checks::{above, count_range, length_range};
use crate::layout::{count, q, uniform, Failure, Layout, QUANTUM};
use crate::spec::{Family, FamilySpec};

/// Draws of one block before the layout is given up.
pub const PLACE_TRIES: usize = 200;
/// The most obstacles a layout may ask for.
pub const MAX_OBSTACLES: u32 = 1000;
/// The largest `density`: random placement of non-overlapping blocks jams well before
/// the world is full.
pub const MAX_DENSITY: f64 = 0.5;

/// The count range, or `None` with a `density`.
fn count_range_of(spec: &FamilySpec) -> Option<[u32; 2]> {
    match (spec.family, spec.density) {
        (Family::Clutter, Some(_)) => spec.obstacles,
        _ => Some(spec.obstacles.unwrap_or(spec.default_obstacles())),
    }
}

pub(crate) fn validate(spec: &FamilySpec) -> Result<(), FieldError> {
    let side = spec.width.min(spec.height);
    let size = spec.size_or_default();
    length_range("maps.size", size, 0.0, side)?;
    if let (Some(_), Some(_)) = (spec.density, spec.obstacles) {
        return Err(FieldError::new(
            "maps.density",
            "cannot be given with `maps.obstacles`: give a count range or a share of the world, \
             not both",
        ));
    }
    let world = spec.width * spec.height;
    if let Some(d) = spec.density {
        above("maps.density", d, 0.0, MAX_DENSITY)?;
        return Ok(());
    }
    if let Some(n) = count_range_of(spec) {
        count_range("maps.obstacles", n, 0, MAX_OBSTACLES)?;
        let least = f64::from(n[0]) * size[0] * size[0];
        if least > MAX_DENSITY * world {
            return Err(FieldError::new(
                "maps.obstacles",
                format!(
                    "asks for at least {} blocks of at least {} x {}, which cover {least:.1}, more \
                     than {MAX_DENSITY} of the world's area {world}: they cannot be placed without \
                     overlapping; use fewer or smaller blocks, or a larger world",
                    n[0], size[0], size[0]
                ),
            ));
        }
    }
    Ok(())
}

/// One block of sides drawn from `size`, inside the world.
fn draw<R: Rng + ?Sized>(rng: &mut R, size: [f64; 2], w: f64, h: f64) -> Rect {
    let bw = q(uniform(rng, size[0], size[1].min(w))).max(QUANTUM);
    let bh = q(uniform(rng, size[0], size[1].min(h))).max(QUANTUM);
    let x = q(uniform(rng, 0.0, w - bw));
    let y = q(uniform(rng, 0.0, h - bh));
    Rect::new(x, y, (x + bw).min(w), (y + bh).min(h))
}

pub(crate) fn layout<R: Rng + ?Sized>(spec: &FamilySpec, rng: &mut R) -> Result<Layout, Failure> {
    let size = spec.size_or_default();
    let (w, h) = (spec.width, spec.height);
    let (target_count, target_area) = match (count_range_of(spec), spec.density) {
        (Some(n), _) => (count(rng, n) as usize, f64::INFINITY),
        (None, Some(d)) => (usize::MAX, d * w * h),
        (None, None) => (0, f64::INFINITY),
    };
    let mut placed: Vec<Rect> = Vec::new();
    let mut area = 0.0;
    while placed.len() < target_count && area < target_area {
        let block = (0..PLACE_TRIES)
            .map(|_| draw(rng, size, w, h))
            .find(|b| !placed.iter().any(|p| p.overlaps_open(b)))
            .ok_or(Failure::Placement)?;
        area += block.width() * block.height();
        placed.push(block);
    }
    Ok(Layout {
        obstacles: placed,
        pair: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn blocks_lie_inside_the_world_and_do_not_overlap() {
        let spec = FamilySpec::new(Family::Clutter);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..20 {
            let l = layout(&spec, &mut rng).unwrap();
            let n = l.obstacles.len() as u32;
            assert!((30..=40).contains(&n), "{n}");
            for (i, a) in l.obstacles.iter().enumerate() {
                assert!(a.min.x >= 0.0 && a.min.y >= 0.0 && a.max.x <= 20.0 && a.max.y <= 20.0);
                assert!(a.width() >= 1.0 - 1e-9 && a.width() <= 2.0 + 1e-9, "{a:?}");
                for b in &l.obstacles[i + 1..] {
                    assert!(!a.overlaps_open(b), "{a:?} {b:?}");
                }
            }
        }
    }

    #[test]
    fn density_fills_the_share_of_the_world() {
        let spec = FamilySpec {
            density: Some(0.25),
            ..FamilySpec::new(Family::Clutter)
        };
        validate(&spec).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let l = layout(&spec, &mut rng).unwrap();
        let area: f64 = l.obstacles.iter().map(|b| b.width() * b.height()).sum();
        assert!((100.0..100.0 + 4.0).contains(&area), "{area}");
    }

    #[test]
    fn impossible_counts_and_both_count_and_density_are_refused() {
        let spec = FamilySpec {
            obstacles: Some([100, 120]),
            size: Some([2.0, 3.0]),
            ..FamilySpec::new(Family::Sparse)
        };
        assert_eq!(validate(&spec).unwrap_err().field, "maps.obstacles");
        let spec = FamilySpec {
            density: Some(0.2),
            ..FamilySpec::new(Family::Clutter).resolved()
        };
        assert_eq!(validate(&spec).unwrap_err().field, "maps.density");
        let spec = FamilySpec {
            density: Some(0.7),
            ..FamilySpec::new(Family::Clutter)
        };
        assert_eq!(validate(&spec).unwrap_err().field, "maps.density");
    }
}
