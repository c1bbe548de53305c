//! [`Dihedral`]: the eight symmetries of the square, and what each does to an `ego` input.
//!
//! A quarter turn of a PathWorld (or its mirror image) is again a PathWorld: axis-aligned
//! rectangles stay axis-aligned, the step rule (blocked moves, the swept tests against
//! movers) and both action clips (the box and the disk) commute with it, and distances,
//! hence rewards, are unchanged. The `ego` observation sees nothing absolute, so the input
//! of the turned world at the turned position is the old input with its range readings
//! re-indexed and its vectors (the goal's direction, the last action) turned: a sampled
//! transition so transformed, with its action turned too, is a transition of the turned
//! world. Replay can therefore hand the learner any of the eight images of a transition
//! (`replay.symmetry = "dihedral"`), eight times the experience for the same steps.

/// One of the eight symmetries of the square: first the mirror across the x axis (when
/// `mirror`), then `quarter_turns` counter-clockwise quarter turns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dihedral {
    pub quarter_turns: u8,
    pub mirror: bool,
}

impl Dihedral {
    /// The identity.
    pub const IDENTITY: Dihedral = Dihedral {
        quarter_turns: 0,
        mirror: false,
    };

    /// Element `i` of the eight (`i % 8`): turns `i % 4`, mirrored when `i >= 4`.
    pub fn from_index(i: u8) -> Self {
        Self {
            quarter_turns: i % 4,
            mirror: (i % 8) >= 4,
        }
    }

    /// The image of the vector `v`.
    pub fn vector(self, v: [f32; 2]) -> [f32; 2] {
        let [mut x, mut y] = v;
        if self.mirror {
            y = -y;
        }
        for _ in 0..self.quarter_turns % 4 {
            (x, y) = (-y, x);
        }
        [x, y]
    }

    /// The symmetry that undoes this one: a mirror image is its own inverse, `k` quarter
    /// turns are undone by `4 - k`.
    pub fn inverse(self) -> Self {
        if self.mirror {
            self
        } else {
            Self {
                quarter_turns: (4 - self.quarter_turns % 4) % 4,
                mirror: false,
            }
        }
    }

    /// Where ray `k` of `n` (evenly spaced, ray 0 along +x, counter-clockwise) goes; `n`
    /// must be a multiple of 4.
    pub fn ray(self, k: usize, n: usize) -> usize {
        let k = if self.mirror { (n - k) % n } else { k };
        (k + usize::from(self.quarter_turns % 4) * n / 4) % n
    }
}

impl Dihedral {
    /// Re-indexes `part`, `n = part.len()` values for `n` evenly spaced directions (ray 0
    /// along +x, counter-clockwise; `n` a multiple of 4), in place: the value at `k` goes to
    /// [`Dihedral::ray`]`(k, n)`. The mirror `k -> (n - k) % n` keeps index 0 and reverses
    /// the rest; a quarter turn rotates by `n / 4`. Only moves values, so their bits are
    /// kept.
    pub fn permute(self, part: &mut [f32]) {
        let n = part.len();
        if n == 0 {
            return;
        }
        if self.mirror {
            part[1..].reverse();
        }
        part.rotate_right(usize::from(self.quarter_turns % 4) * n / 4);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_inverse_undoes_its_symmetry() {
        let v = [0.3f32, -0.7];
        for i in 0..8 {
            let g = Dihedral::from_index(i);
            assert_eq!(g.inverse().vector(g.vector(v)), v, "g {i}");
            assert_eq!(g.vector(g.inverse().vector(v)), v, "g {i}");
            for k in 0..32 {
                assert_eq!(g.inverse().ray(g.ray(k, 32), 32), k, "g {i}, ray {k}");
            }
        }
        assert_eq!(Dihedral::IDENTITY.inverse(), Dihedral::IDENTITY);
    }

    #[test]
    fn permute_moves_each_value_where_ray_says() {
        for n in [4usize, 8, 12, 32, 360] {
            let values: Vec<f32> = (0..n).map(|k| k as f32 + 0.5).collect();
            for i in 0..8 {
                let g = Dihedral::from_index(i);
                let mut got = values.clone();
                g.permute(&mut got);
                for (k, &v) in values.iter().enumerate() {
                    assert_eq!(got[g.ray(k, n)], v, "g {i}, n {n}, ray {k}");
                }
            }
        }
    }

    #[test]
    fn rays_go_where_their_directions_go() {
        let n = 32;
        for i in 0..8 {
            let g = Dihedral::from_index(i);
            for k in 0..n {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                let d = g.vector([a.cos() as f32, a.sin() as f32]);
                let j = g.ray(k, n);
                let b = std::f64::consts::TAU * j as f64 / n as f64;
                assert!((f64::from(d[0]) - b.cos()).abs() < 1e-6, "g {i}, ray {k}");
                assert!((f64::from(d[1]) - b.sin()).abs() < 1e-6, "g {i}, ray {k}");
            }
        }
    }

    #[test]
    fn the_eight_are_distinct_and_the_identity_is_one() {
        let v = [0.3f32, 0.8];
        let images: Vec<[f32; 2]> = (0..8).map(|i| Dihedral::from_index(i).vector(v)).collect();
        for a in 0..8 {
            for b in a + 1..8 {
                assert_ne!(images[a], images[b], "{a} and {b}");
            }
        }
        assert_eq!(Dihedral::from_index(0), Dihedral::IDENTITY);
        assert_eq!(Dihedral::IDENTITY.vector(v), v);
    }
}
