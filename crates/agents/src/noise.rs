//! Temporally correlated ("coloured") exploration noise.
//!
//! SAC samples its policy with independent standard-normal draws at every step (white
//! noise), TD3 and DDPG add independent Gaussian noise to the mean action. A point robot
//! driven by white noise moves like a random walk: in 100 steps it drifts about 6 units on
//! a 20 x 20 map. Noise whose power spectrum falls as `1/f^beta` keeps each draw standard
//! normal but correlates neighbouring steps, so exploring trajectories travel further:
//! `beta = 1` is pink noise, which Eberhard et al. ("Pink Noise Is All You Need: Colored
//! Noise Exploration in Deep Reinforcement Learning", ICLR 2023) found the best default
//! across off-policy tasks; `beta = 2` is red (Brownian-like) noise.
//!
//! [`ColoredNoise`] draws one sequence per action dimension at the start of each episode
//! (the spectral method: random Fourier coefficients scaled by `f^(-beta/2)`, summed) and
//! hands out one value per step; a sequence that runs out is replaced by a fresh one.

use rand::Rng;
use rand_distr::StandardNormal;

/// The longest sequence drawn at once: longer episodes get fresh sequences of this length
/// (frequencies below `1 / MAX_LEN` per step are not represented).
pub const MAX_LEN: usize = 1024;

/// A source of standard-normal draws with a `1/f^beta` power spectrum, one stream per
/// action dimension.
#[derive(Clone, Debug)]
pub struct ColoredNoise {
    dims: usize,
    len: usize,
    /// `dims` sequences of `len` draws, dimension-major.
    seq: Vec<f32>,
    /// The next step's index into each sequence.
    pos: usize,
    /// `cos` and `sin` of `2 pi m / len` for `m` in `0..len`.
    cos: Vec<f64>,
    sin: Vec<f64>,
    /// Amplitude of frequency `k / len`, `k` in `0..=len/2`, scaled to unit variance.
    amp: Vec<f64>,
    /// One sequence being summed.
    acc: Vec<f64>,
}

impl ColoredNoise {
    /// Noise with exponent `beta` (finite, 0 white ... 2 red) for `dims` action dimensions
    /// and sequences of `len` steps (the episode's step limit; capped at [`MAX_LEN`]).
    pub fn new(beta: f64, dims: usize, len: usize) -> Self {
        let len = len.clamp(2, MAX_LEN);
        let (cos, sin): (Vec<f64>, Vec<f64>) = (0..len)
            .map(|m| {
                let t = std::f64::consts::TAU * m as f64 / len as f64;
                (t.cos(), t.sin())
            })
            .unzip();
        // Frequency k / len, the constant term held at the lowest frequency 1 / len (as
        // the `colorednoise` package does) so that its amplitude stays finite.
        let mut amp: Vec<f64> = (0..=len / 2)
            .map(|k| (k.max(1) as f64 / len as f64).powf(-beta / 2.0))
            .collect();
        // Every term a cos + b sin (a, b standard normal) has variance amp^2 at each step
        // (cos^2 + sin^2 = 1; the constant and the alternating term have one coefficient
        // each, and the same variance), so the sum is normalised exactly.
        let var: f64 = amp.iter().map(|s| s * s).sum();
        let norm = var.sqrt();
        for s in &mut amp {
            *s /= norm;
        }
        Self {
            dims,
            len,
            seq: vec![0.0; dims * len],
            pos: len,
            cos,
            sin,
            amp,
            acc: vec![0.0; len],
        }
    }

    /// Steps per drawn sequence.
    pub fn sequence_len(&self) -> usize {
        self.len
    }

    /// Starts new sequences (call at the start of each episode).
    pub fn reset<R: Rng + ?Sized>(&mut self, rng: &mut R) {
        let (len, half) = (self.len, self.len / 2);
        for d in 0..self.dims {
            let acc = &mut self.acc;
            acc.fill(0.0);
            for k in 0..=half {
                let a: f64 = rng.sample(StandardNormal);
                // The constant and (for even len) the alternating term have no sine part.
                let b: f64 = if k == 0 || 2 * k == len {
                    0.0
                } else {
                    rng.sample(StandardNormal)
                };
                let (a, b) = (a * self.amp[k], b * self.amp[k]);
                for (t, v) in acc.iter_mut().enumerate() {
                    let m = (k * t) % len;
                    *v += a * self.cos[m] + b * self.sin[m];
                }
            }
            let out = &mut self.seq[d * len..(d + 1) * len];
            for (o, v) in out.iter_mut().zip(acc.iter()) {
                *o = *v as f32;
            }
        }
        self.pos = 0;
    }

    /// The next step's draws, one per dimension, into `out`; draws fresh sequences from
    /// `rng` when the current ones are used up.
    pub fn next<R: Rng + ?Sized>(&mut self, rng: &mut R, out: &mut [f32]) {
        if self.pos >= self.len {
            self.reset(rng);
        }
        for (d, o) in out[..self.dims].iter_mut().enumerate() {
            *o = self.seq[d * self.len + self.pos];
        }
        self.pos += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// Mean, variance and lag-1 autocorrelation over many sequences.
    fn moments(beta: f64, len: usize) -> (f64, f64, f64) {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut noise = ColoredNoise::new(beta, 2, len);
        let (mut n, mut s, mut ss, mut lag) = (0.0, 0.0, 0.0, 0.0);
        let mut x = [0.0f32; 2];
        for _ in 0..400 {
            noise.reset(&mut rng);
            let mut prev = None::<[f32; 2]>;
            for _ in 0..len {
                noise.next(&mut rng, &mut x);
                for d in 0..2 {
                    let v = f64::from(x[d]);
                    n += 1.0;
                    s += v;
                    ss += v * v;
                    if let Some(p) = prev {
                        lag += v * f64::from(p[d]);
                    }
                }
                prev = Some(x);
            }
        }
        let mean = s / n;
        let var = ss / n - mean * mean;
        let pairs = n * (len as f64 - 1.0) / len as f64;
        (mean, var, lag / pairs / var)
    }

    #[test]
    fn every_draw_has_unit_variance_whatever_the_colour() {
        for beta in [0.0, 1.0, 2.0] {
            let (_, var, _) = moments(beta, 100);
            assert!((var - 1.0).abs() < 0.1, "beta {beta}: variance {var}");
        }
    }

    #[test]
    fn redder_noise_is_more_correlated_from_step_to_step() {
        let (_, _, white) = moments(0.0, 100);
        let (_, _, pink) = moments(1.0, 100);
        let (_, _, red) = moments(2.0, 100);
        assert!(white.abs() < 0.05, "white lag-1 correlation {white}");
        assert!(pink > 0.4, "pink lag-1 correlation {pink}");
        assert!(red > pink + 0.2, "red {red} against pink {pink}");
    }

    #[test]
    fn pink_noise_drifts_further_than_white_in_an_episode() {
        // The displacement of a walk driven by the draws: the reason for the noise.
        let drift = |beta: f64| {
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            let mut noise = ColoredNoise::new(beta, 1, 100);
            let mut x = [0.0f32];
            let mut total = 0.0;
            for _ in 0..200 {
                noise.reset(&mut rng);
                let mut pos = 0.0f64;
                for _ in 0..100 {
                    noise.next(&mut rng, &mut x);
                    pos += f64::from(x[0]);
                }
                total += pos.abs();
            }
            total / 200.0
        };
        let (white, pink) = (drift(0.0), drift(1.0));
        assert!(
            pink > 3.0 * white,
            "pink drift {pink} against white {white}"
        );
    }

    #[test]
    fn a_long_episode_gets_fresh_sequences_and_the_same_seed_the_same_draws() {
        let run = || {
            let mut rng = ChaCha8Rng::seed_from_u64(11);
            let mut noise = ColoredNoise::new(1.0, 2, 5000);
            assert_eq!(noise.sequence_len(), MAX_LEN);
            noise.reset(&mut rng);
            let mut x = [0.0f32; 2];
            let mut all = Vec::new();
            for _ in 0..3000 {
                noise.next(&mut rng, &mut x);
                assert!(x.iter().all(|v| v.is_finite()));
                all.extend_from_slice(&x);
            }
            all
        };
        let a = run();
        assert_eq!(a, run());
        // The second sequence is not the first one again.
        assert_ne!(a[..20], a[2 * MAX_LEN..2 * MAX_LEN + 20]);
    }
}
