//! The scalar losses of the algorithms and their gradients, generic so that tests check
//! each against central finite differences in f64.
//!
//! - [`mse`]: `scale * mean_b (pred_b - target_b)^2` (critics: SAC uses 0.5, TD3 1.0;
//!   SAC's value network 0.5).
//! - [`temperature`]: SAC's `J(log alpha) = -mean_b log alpha (logp_b + H_target)`
//!   (arXiv:1812.05905 eq. 18), differentiated in `log alpha`.
//! - [`actor_loss`]: SAC's actor loss `mean_b (alpha logp_b - min Q_b)` and the weights its
//!   gradient carries back.
//! - [`bellman_targets`]: the critics' target `r + gamma^h (1 - terminated) V(s')`, the one
//!   place every algorithm forms it.

use rlpath_core::Batch;

use crate::nn::Scalar;

/// `scale * mean (pred - target)^2`; writes `d loss / d pred` into `grad`.
pub fn mse<T: Scalar>(pred: &[T], target: &[T], scale: T, grad: &mut [T]) -> T {
    let n = T::from_f64(pred.len() as f64);
    let two = T::from_f64(2.0);
    let mut loss = T::ZERO;
    for ((p, t), g) in pred.iter().zip(target).zip(grad.iter_mut()) {
        let d = *p - *t;
        loss += scale * d * d / n;
        *g = two * scale * d / n;
    }
    loss
}

/// `scale * mean w (pred - target)^2` with per-row weights `w` (prioritised replay's
/// importance weights); writes `d loss / d pred` into `grad`.
pub fn weighted_mse<T: Scalar>(
    pred: &[T],
    target: &[T],
    weight: &[T],
    scale: T,
    grad: &mut [T],
) -> T {
    let n = T::from_f64(pred.len() as f64);
    let two = T::from_f64(2.0);
    let mut loss = T::ZERO;
    for (((p, t), w), g) in pred.iter().zip(target).zip(weight).zip(grad.iter_mut()) {
        let d = *p - *t;
        loss += scale * *w * d * d / n;
        *g = two * scale * *w * d / n;
    }
    loss
}

/// SAC's temperature loss at `log_alpha` and its derivative in `log_alpha`.
pub fn temperature<T: Scalar>(log_alpha: T, logp: &[T], target_entropy: T) -> (T, T) {
    let n = T::from_f64(logp.len() as f64);
    let mut mean = T::ZERO;
    for &l in logp {
        mean += (l + target_entropy) / n;
    }
    (-log_alpha * mean, -mean)
}

/// SAC's actor loss `mean_b (alpha logp_b - min_q_b)` with its gradients:
/// `d/d logp_b = alpha / B` into `grad_logp`, and the weight `-1 / B` that `d/d min_q_b`
/// carries back through the critics (returned with the loss).
pub fn actor_loss<T: Scalar>(alpha: T, logp: &[T], min_q: &[T], grad_logp: &mut [T]) -> (T, T) {
    let n = T::from_f64(logp.len() as f64);
    let mut loss = T::ZERO;
    for ((l, q), g) in logp.iter().zip(min_q).zip(grad_logp.iter_mut()) {
        loss += (alpha * *l - *q) / n;
        *g = alpha / n;
    }
    (loss, -T::ONE / n)
}

/// The Bellman targets of the first `values.len()` rows of `batch`, in place:
/// `values[b]` holds the value of the next state (`V_target(s')`, `min Q_target(s', a')`, or
/// its soft form) on entry and
/// `r_b + gamma^{horizon_b} (1 - terminated_b) values[b]` on return. Only `terminated` cuts
/// the bootstrap: a time-out bootstraps. `horizon` is 1 for one-step transitions and up
/// to `n` for n-step returns.
pub fn bellman_targets(batch: &Batch, gamma: f32, values: &mut [f32]) {
    for (b, v) in values.iter_mut().enumerate() {
        *v = batch.reward[b]
            + gamma.powi(batch.horizon[b] as i32) * (1.0 - batch.terminated[b]) * *v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fd(f: impl Fn(&[f64]) -> f64, x: &[f64], k: usize) -> f64 {
        let h = 1e-6;
        let mut p = x.to_vec();
        p[k] += h;
        let mut m = x.to_vec();
        m[k] -= h;
        (f(&p) - f(&m)) / (2.0 * h)
    }

    #[test]
    fn mse_gradient_matches_finite_differences() {
        let target = [0.5, -1.0, 2.0];
        let pred = [0.1, 0.3, 2.5];
        for scale in [0.5, 1.0] {
            let mut g = [0.0; 3];
            mse(&pred, &target, scale, &mut g);
            for k in 0..3 {
                let f = |x: &[f64]| mse(x, &target, scale, &mut [0.0; 3]);
                assert!((fd(f, &pred, k) - g[k]).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn temperature_gradient_matches_finite_differences() {
        let logp = [-1.2, 0.4, -3.0];
        let (_, g) = temperature(0.3, &logp, -2.0);
        let f = |x: &[f64]| temperature(x[0], &logp, -2.0).0;
        assert!((fd(f, &[0.3], 0) - g).abs() < 1e-8);
        // Entropy below target (logp high) pushes alpha up: the gradient is negative.
        assert!(temperature(0.0, &[5.0], -2.0).1 < 0.0);
    }

    #[test]
    fn bellman_targets_cut_only_at_termination_and_discount_by_horizon() {
        let mut batch = Batch::new(3, 1, 1);
        batch.reward.copy_from_slice(&[1.0, -1.0, 0.5]);
        batch.terminated.copy_from_slice(&[0.0, 1.0, 0.0]);
        batch.horizon.copy_from_slice(&[1.0, 1.0, 3.0]);
        let mut v = [2.0f32, 100.0, 4.0];
        bellman_targets(&batch, 0.5, &mut v);
        assert_eq!(v, [1.0 + 0.5 * 2.0, -1.0, 0.5 + 0.125 * 4.0]);
    }

    #[test]
    fn actor_loss_gradients_match_finite_differences() {
        let logp = [-1.0, 0.5];
        let min_q = [2.0, -3.0];
        let alpha = 0.2;
        let mut g = [0.0; 2];
        let (_, wq) = actor_loss(alpha, &logp, &min_q, &mut g);
        for k in 0..2 {
            let f = |x: &[f64]| actor_loss(alpha, x, &min_q, &mut [0.0; 2]).0;
            assert!((fd(f, &logp, k) - g[k]).abs() < 1e-8);
            let f = |x: &[f64]| actor_loss(alpha, &logp, x, &mut [0.0; 2]).0;
            assert!((fd(f, &min_q, k) - wq).abs() < 1e-8);
        }
    }
}
