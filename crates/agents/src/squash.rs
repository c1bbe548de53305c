//! The tanh-squashed diagonal Gaussian policy head of SAC (Haarnoja et al. 2018,
//! "Soft Actor-Critic: Off-Policy Maximum Entropy Deep RL with a Stochastic Actor",
//! appendix C, eq. 21).
//!
//! The actor network outputs, per sample, `|A|` means followed by `|A|` log standard
//! deviations (clamped to `[log_std_min, log_std_max]`, with zero gradient outside, as in
//! Stable-Baselines3). With `u = mean + exp(log_std) * eps` and `a = tanh(u)`:
//!
//! `log pi(a|s) = sum_j [ -eps_j^2 / 2 - log_std_j - ln(2 pi) / 2 - ln(1 - tanh(u_j)^2) ]`,
//!
//! where `ln(1 - tanh(u)^2) = 2 (ln 2 - u - softplus(-2u))` is used for stability.

use crate::nn::Scalar;

/// Bounds of the log standard deviation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogStdBounds {
    pub min: f64,
    pub max: f64,
}

impl Default for LogStdBounds {
    /// Stable-Baselines3's bounds.
    fn default() -> Self {
        Self {
            min: -20.0,
            max: 2.0,
        }
    }
}

#[inline]
fn softplus<T: Scalar>(x: T) -> T {
    // max(x, 0) + ln(1 + exp(-|x|)), exact and overflow-free.
    x.max(T::ZERO) + (T::ONE + (-x.abs()).exp()).ln()
}

/// `ln(1 - tanh(u)^2)`, stable for large `|u|`.
#[inline]
pub fn log_one_minus_tanh_sq<T: Scalar>(u: T) -> T {
    let two = T::from_f64(2.0);
    two * (T::from_f64(std::f64::consts::LN_2) - u - softplus(-two * u))
}

/// Samples actions with the given standard-normal noise `eps` (`[batch, a_dim]`).
/// `head` is `[batch, 2 a_dim]`; writes `act = tanh(u)` (`[batch, a_dim]`) and
/// `logp` (`[batch]`).
pub fn sample<T: Scalar>(
    head: &[T],
    eps: &[T],
    a_dim: usize,
    bounds: LogStdBounds,
    act: &mut [T],
    logp: &mut [T],
) {
    let half_ln_2pi = T::from_f64(0.5 * (2.0 * std::f64::consts::PI).ln());
    let (lo, hi) = (T::from_f64(bounds.min), T::from_f64(bounds.max));
    let half = T::from_f64(0.5);
    for (b, lp) in logp.iter_mut().enumerate() {
        let row = &head[b * 2 * a_dim..(b + 1) * 2 * a_dim];
        let mut sum = T::ZERO;
        for j in 0..a_dim {
            let ls = row[a_dim + j].max(lo).min(hi);
            let e = eps[b * a_dim + j];
            let u = row[j] + ls.exp() * e;
            act[b * a_dim + j] = u.tanh();
            sum += -half * e * e - ls - half_ln_2pi - log_one_minus_tanh_sq(u);
        }
        *lp = sum;
    }
}

/// The deterministic action `tanh(mean)`.
pub fn mode<T: Scalar>(head: &[T], a_dim: usize, act: &mut [T]) {
    for (b, row) in head.chunks_exact(2 * a_dim).enumerate() {
        for j in 0..a_dim {
            act[b * a_dim + j] = row[j].tanh();
        }
    }
}

/// Back-propagates `dL/d act` (`grad_act`, `[batch, a_dim]`) and `dL/d logp`
/// (`grad_logp`, `[batch]`) through [`sample`] to `dL/d head` (`[batch, 2 a_dim]`,
/// overwritten). `act` is what `sample` wrote for the same `head` and `eps`.
#[allow(clippy::too_many_arguments)] // the sample's inputs and outputs, each a plain slice
pub fn backward<T: Scalar>(
    head: &[T],
    eps: &[T],
    act: &[T],
    a_dim: usize,
    bounds: LogStdBounds,
    grad_act: &[T],
    grad_logp: &[T],
    grad_head: &mut [T],
) {
    let (lo, hi) = (T::from_f64(bounds.min), T::from_f64(bounds.max));
    let two = T::from_f64(2.0);
    for (b, &gl) in grad_logp.iter().enumerate() {
        let row = &head[b * 2 * a_dim..(b + 1) * 2 * a_dim];
        let g = &mut grad_head[b * 2 * a_dim..(b + 1) * 2 * a_dim];
        for j in 0..a_dim {
            let raw = row[a_dim + j];
            let ls = raw.max(lo).min(hi);
            let a = act[b * a_dim + j];
            let e = eps[b * a_dim + j];
            // d act / du = 1 - a^2; d logp / du = 2 a (from -ln(1 - tanh^2 u)).
            let du = grad_act[b * a_dim + j] * (T::ONE - a * a) + gl * two * a;
            g[j] = du;
            let inside = raw >= lo && raw <= hi;
            g[a_dim + j] = if inside {
                du * ls.exp() * e - gl
            } else {
                T::ZERO
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// L(head) = sum_b [ w_b logp_b + sum_j c_bj act_bj ]: every path through the head.
    fn loss(head: &[f64], eps: &[f64], a_dim: usize, w: &[f64], c: &[f64]) -> f64 {
        let b = w.len();
        let mut act = vec![0.0; b * a_dim];
        let mut logp = vec![0.0; b];
        sample(
            head,
            eps,
            a_dim,
            LogStdBounds::default(),
            &mut act,
            &mut logp,
        );
        (0..b).map(|i| w[i] * logp[i]).sum::<f64>()
            + act.iter().zip(c).map(|(a, c)| a * c).sum::<f64>()
    }

    #[test]
    fn backward_matches_central_finite_differences() {
        let a_dim = 2;
        // Two samples; the second has a log-std beyond the upper clamp (zero gradient).
        let head = vec![0.3, -1.2, -0.5, 0.4, 2.5, 0.1, -1.0, 3.0];
        let eps = vec![0.7, -0.2, 1.5, -0.9];
        let w = vec![0.8, -0.3];
        let c = vec![1.1, -0.4, 0.6, 2.0];
        let mut act = vec![0.0; 4];
        let mut logp = vec![0.0; 2];
        let bounds = LogStdBounds::default();
        sample(&head, &eps, a_dim, bounds, &mut act, &mut logp);
        let mut g = vec![0.0; head.len()];
        backward(&head, &eps, &act, a_dim, bounds, &c, &w, &mut g);
        let h = 1e-6;
        for k in 0..head.len() {
            let mut hp = head.clone();
            hp[k] += h;
            let mut hm = head.clone();
            hm[k] -= h;
            let fd = (loss(&hp, &eps, a_dim, &w, &c) - loss(&hm, &eps, a_dim, &w, &c)) / (2.0 * h);
            assert!(
                (fd - g[k]).abs() <= 1e-7 * (1.0 + fd.abs()),
                "d/dhead[{k}]: analytic {} vs finite difference {fd}",
                g[k]
            );
        }
        assert_eq!(g[7], 0.0, "clamped log-std has no gradient");
    }

    #[test]
    fn log_prob_matches_the_naive_formula_where_it_is_accurate() {
        let head = [0.2f64, -0.3];
        let eps = [0.5f64];
        let mut act = [0.0];
        let mut logp = [0.0];
        sample(&head, &eps, 1, LogStdBounds::default(), &mut act, &mut logp);
        let std = (-0.3f64).exp();
        let u = 0.2 + std * 0.5;
        let normal = -0.5 * 0.25 - (-0.3) - 0.5 * (2.0 * std::f64::consts::PI).ln();
        let naive = normal - (1.0 - u.tanh().powi(2)).ln();
        assert!((logp[0] - naive).abs() < 1e-12);
        assert_eq!(act[0], u.tanh());
    }

    #[test]
    fn stable_correction_stays_finite_for_large_u() {
        assert!(log_one_minus_tanh_sq(40.0f32).is_finite());
        assert!(log_one_minus_tanh_sq(-40.0f32).is_finite());
        let v: f64 = log_one_minus_tanh_sq(30.0);
        assert!((v - 2.0 * (std::f64::consts::LN_2 - 30.0)).abs() < 1e-9);
    }
}
