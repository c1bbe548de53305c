//! The Adam optimizer (Kingma & Ba, 2015, arXiv:1412.6980), with PyTorch's semantics.

use super::error::NnError;
use super::kernels::multiversion;
use super::scalar::Scalar;
use crate::helper::{Helper, WORTH_SHARING};
use serde::{Deserialize, Serialize};

/// Hyperparameters of [`Adam`]; the defaults are PyTorch's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AdamConfig {
    /// Learning rate (step size), default `1e-3`.
    pub lr: f64,
    /// Decay of the first-moment (mean) estimate, default `0.9`.
    pub beta1: f64,
    /// Decay of the second-moment (uncentred variance) estimate, default `0.999`.
    pub beta2: f64,
    /// Added to the bias-corrected root of the second moment, default `1e-8`.
    pub eps: f64,
    /// L2 penalty added to the gradient (`g + weight_decay * p`, PyTorch `Adam`, not
    /// `AdamW`), default `0`.
    pub weight_decay: f64,
}

impl Default for AdamConfig {
    fn default() -> Self {
        Self {
            lr: 1e-3,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            weight_decay: 0.0,
        }
    }
}

/// Adam over one flat parameter vector.
///
/// One step `t` (from 1) with gradient `g`, as `torch.optim.Adam` (no amsgrad):
/// ```text
/// g  = g + weight_decay * p                   (if weight_decay != 0)
/// m  = m + (1 - beta1) (g - m)                (= beta1 m + (1 - beta1) g)
/// v  = beta2 v + (1 - beta2) g^2
/// p  = p - lr / (1 - beta1^t) * m / (sqrt(v) / sqrt(1 - beta2^t) + eps)
/// ```
/// Moments that fall below the smallest normal float are stored as zero (subnormals are
/// slow; the difference to the update is below `1e-30 * lr`).
#[derive(Clone, Debug, PartialEq)]
pub struct Adam<T: Scalar = f32> {
    config: AdamConfig,
    m: Vec<T>,
    v: Vec<T>,
    t: u64,
}

/// Per-step constants of the update, in the element type.
#[derive(Clone, Copy)]
struct StepConsts<T> {
    beta2: T,
    one_minus_beta1: T,
    one_minus_beta2: T,
    step_size: T,
    inv_bc2_sqrt: T,
    eps: T,
    weight_decay: T,
}

impl<T: Scalar> Adam<T> {
    /// Zero moments for `num_params` parameters, step 0.
    pub fn new(config: AdamConfig, num_params: usize) -> Self {
        Self {
            config,
            m: vec![T::ZERO; num_params],
            v: vec![T::ZERO; num_params],
            t: 0,
        }
    }

    /// The hyperparameters.
    pub fn config(&self) -> &AdamConfig {
        &self.config
    }

    /// Changes the learning rate (for schedules); the moments are kept.
    pub fn set_lr(&mut self, lr: f64) {
        self.config.lr = lr;
    }

    /// Number of parameters this optimizer was made for.
    pub fn num_params(&self) -> usize {
        self.m.len()
    }

    /// One update of `params` with `grads`. Never allocates.
    ///
    /// # Panics
    /// If `params` or `grads` does not have [`Adam::num_params`] elements.
    pub fn step(&mut self, params: &mut [T], grads: &[T]) {
        self.step_with(params, grads, None);
    }

    /// [`Adam::step`], the parameters split in two halves, one of them on `helper`. Each
    /// parameter's update is the same arithmetic either way (the update is element-wise),
    /// so the result is the same bit for bit.
    pub(crate) fn step_with(&mut self, params: &mut [T], grads: &[T], helper: Option<&Helper>) {
        assert_eq!(params.len(), self.m.len(), "Adam::step: params length");
        assert_eq!(grads.len(), self.m.len(), "Adam::step: grads length");
        self.t = self.t.saturating_add(1);
        let c = &self.config;
        let t = i32::try_from(self.t).unwrap_or(i32::MAX);
        let bc1 = 1.0 - c.beta1.powi(t);
        let bc2 = 1.0 - c.beta2.powi(t);
        let k = StepConsts {
            beta2: T::from_f64(c.beta2),
            one_minus_beta1: T::from_f64(1.0 - c.beta1),
            one_minus_beta2: T::from_f64(1.0 - c.beta2),
            step_size: T::from_f64(c.lr / bc1),
            inv_bc2_sqrt: T::from_f64(1.0 / bc2.sqrt()),
            eps: T::from_f64(c.eps),
            weight_decay: T::from_f64(c.weight_decay),
        };
        let wd = c.weight_decay != 0.0;
        let run = move |p: &mut [T], g: &[T], m: &mut [T], v: &mut [T]| {
            if wd {
                adam_update::<T, true>(p, g, m, v, k);
            } else {
                adam_update::<T, false>(p, g, m, v, k);
            }
        };
        // Halves on a 64-element boundary. A parameter's update (a square root, a division
        // and a few multiply-adds) counts as about eight multiply-adds against
        // `WORTH_SHARING`: networks of 4096 parameters or more are shared.
        let mid = (params.len() / 2) & !63;
        match helper.filter(|_| params.len() * 8 >= WORTH_SHARING) {
            Some(h) => {
                let (p0, p1) = params.split_at_mut(mid);
                let (g0, g1) = grads.split_at(mid);
                let (m0, m1) = self.m.split_at_mut(mid);
                let (v0, v1) = self.v.split_at_mut(mid);
                h.join(|| run(p0, g0, m0, v0), || run(p1, g1, m1, v1));
            }
            None => run(params, grads, &mut self.m, &mut self.v),
        }
    }

    /// First moments, second moments and step count, for checkpoints.
    pub fn state(&self) -> (&[T], &[T], u64) {
        (&self.m, &self.v, self.t)
    }

    /// Restores [`Adam::state`].
    ///
    /// # Errors
    /// If `m` or `v` does not have [`Adam::num_params`] elements (nothing is changed then).
    pub fn set_state(&mut self, m: &[T], v: &[T], t: u64) -> Result<(), NnError> {
        if m.len() != self.m.len() {
            return Err(NnError::length("Adam first moment", self.m.len(), m.len()));
        }
        if v.len() != self.v.len() {
            return Err(NnError::length("Adam second moment", self.v.len(), v.len()));
        }
        self.m.copy_from_slice(m);
        self.v.copy_from_slice(v);
        self.t = t;
        Ok(())
    }
}

/// The element-wise update, with the weight-decay branch resolved at compile time.
fn adam_update<T: Scalar, const WD: bool>(
    p: &mut [T],
    g: &[T],
    m: &mut [T],
    v: &mut [T],
    k: StepConsts<T>,
) {
    if WD {
        adam_update_wd(p, g, m, v, k);
    } else {
        adam_update_plain(p, g, m, v, k);
    }
}

macro_rules! adam_body {
    ($p:ident, $g:ident, $m:ident, $v:ident, $k:ident, $wd:expr) => {
        for (((p, &g), m), v) in $p.iter_mut().zip($g).zip($m.iter_mut()).zip($v.iter_mut()) {
            let g = if $wd { g + $k.weight_decay * *p } else { g };
            let mi = *m + $k.one_minus_beta1 * (g - *m);
            let vi = $k.beta2 * *v + $k.one_minus_beta2 * g * g;
            // Flush subnormal moments to zero: a parameter whose gradient stays zero (a dead
            // ReLU unit) would otherwise decay its moments into subnormals, which made a
            // whole Adam step several times slower. Their effect on the update is below
            // 1e-30 (they are divided by at least eps), so the result is unchanged.
            *m = if mi.abs() < T::MIN_POSITIVE {
                T::ZERO
            } else {
                mi
            };
            *v = if vi < T::MIN_POSITIVE { T::ZERO } else { vi };
            let denom = v.sqrt() * $k.inv_bc2_sqrt + $k.eps;
            *p -= $k.step_size * *m / denom;
        }
    };
}

multiversion! {
    fn adam_update_plain<T: Scalar>(p: &mut [T], g: &[T], m: &mut [T], v: &mut [T], k: StepConsts<T>) {
        adam_body!(p, g, m, v, k, false);
    }
}

multiversion! {
    fn adam_update_wd<T: Scalar>(p: &mut [T], g: &[T], m: &mut [T], v: &mut [T], k: StepConsts<T>) {
        adam_body!(p, g, m, v, k, true);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adam_in_two_halves_on_two_threads_gives_the_bits_of_one() {
        let helper = Helper::new().expect("a thread");
        let n = 5000;
        let mut one = Adam::<f32>::new(AdamConfig::default(), n);
        let mut two = Adam::<f32>::new(AdamConfig::default(), n);
        let mut p1: Vec<f32> = (0..n).map(|i| (i as f32 * 0.37).sin()).collect();
        let mut p2 = p1.clone();
        for step in 0..5 {
            let g: Vec<f32> = (0..n)
                .map(|i| ((i * 7 + step) as f32 * 0.11).cos())
                .collect();
            one.step(&mut p1, &g);
            two.step_with(&mut p2, &g, Some(&helper));
        }
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&p1), bits(&p2));
        assert_eq!(bits(one.state().0), bits(two.state().0));
        assert_eq!(bits(one.state().1), bits(two.state().1));
        assert_eq!(one.state().2, two.state().2);
    }

    /// Two steps worked by hand, lr 0.1, default betas, eps 1e-8, one parameter p0 = 1:
    ///
    /// step 1, g = 2:   m = 0.2, v = 0.004, m^ = 2, v^ = 4, p = 1 - 0.1 * 2 / (2 + 1e-8)
    ///                  = 0.9 + 5e-10
    /// step 2, g = -1:  m = 0.9 * 0.2 - 0.1 = 0.08, v = 0.999 * 0.004 + 0.001 = 0.004996,
    ///                  m^ = 0.08 / 0.19, v^ = 0.004996 / 0.001999,
    ///                  p = p1 - 0.1 * m^ / (sqrt(v^) + 1e-8).
    #[test]
    fn adam_two_steps_by_hand() {
        let cfg = AdamConfig {
            lr: 0.1,
            ..AdamConfig::default()
        };
        let mut adam = Adam::<f64>::new(cfg, 1);
        let mut p = [1.0];
        adam.step(&mut p, &[2.0]);
        let p1 = 1.0 - 0.1 * 2.0 / (2.0 + 1e-8);
        assert!((p[0] - p1).abs() < 1e-15, "{}", p[0]);
        assert!((p[0] - 0.9).abs() < 2e-9);
        adam.step(&mut p, &[-1.0]);
        let mhat = 0.08 / 0.19;
        let vhat: f64 = 0.004996 / 0.001999;
        let p2 = p1 - 0.1 * mhat / (vhat.sqrt() + 1e-8);
        assert!((p[0] - p2).abs() < 1e-12, "{} vs {p2}", p[0]);
        // p2 = 0.9 - 0.1 * 0.421053 / 1.580917 = 0.873366...
        assert!((p[0] - 0.873366).abs() < 1e-5, "{}", p[0]);
        let (m, v, t) = adam.state();
        assert!((m[0] - 0.08).abs() < 1e-15 && (v[0] - 0.004996).abs() < 1e-15 && t == 2);
    }

    /// On f(p) = p^2 / 2 from p0 with beta1 = beta2 = 0 (so m = g, v = g^2) Adam is sign
    /// descent: every step moves p by exactly lr * |g| / (|g| + eps) towards 0.
    #[test]
    fn adam_closed_form_on_quadratic() {
        let cfg = AdamConfig {
            lr: 0.01,
            beta1: 0.0,
            beta2: 0.0,
            eps: 1e-8,
            weight_decay: 0.0,
        };
        let mut adam = Adam::<f64>::new(cfg, 2);
        let mut p = [3.0, -2.0];
        for _ in 0..100 {
            let g = p;
            adam.step(&mut p, &g);
        }
        assert!((p[0] - 2.0).abs() < 1e-6, "{}", p[0]);
        assert!((p[1] + 1.0).abs() < 1e-6, "{}", p[1]);
    }

    /// With the default betas and a constant gradient g, m^ = g and v^ = g^2 exactly at every
    /// step (bias correction undoes the zero start), so each step is lr * g / (|g| + eps).
    #[test]
    fn adam_bias_correction_constant_gradient() {
        let mut adam = Adam::<f64>::new(AdamConfig::default(), 1);
        let mut p = [0.0];
        for _ in 0..50 {
            adam.step(&mut p, &[0.5]);
        }
        let want = -50.0 * 1e-3 * 0.5 / (0.5 + 1e-8);
        assert!((p[0] - want).abs() < 1e-10, "{} vs {want}", p[0]);
    }

    /// A parameter with a zero gradient after one nonzero one: its moments decay, and are
    /// flushed to zero instead of going subnormal.
    #[test]
    fn adam_flushes_subnormal_moments() {
        let mut adam = Adam::<f32>::new(AdamConfig::default(), 1);
        let mut p = [0.0f32];
        adam.step(&mut p, &[1e-3]);
        for _ in 0..2000 {
            adam.step(&mut p, &[0.0]);
            let (m, v, _) = adam.state();
            assert!(m[0] == 0.0 || m[0].is_normal(), "m = {:e}", m[0]);
            assert!(v[0] == 0.0 || v[0].is_normal(), "v = {:e}", v[0]);
        }
        assert_eq!(adam.state().0[0], 0.0, "m decayed past the normal range");
    }

    #[test]
    fn adam_weight_decay_is_l2_on_gradient() {
        let cfg = AdamConfig {
            lr: 0.1,
            weight_decay: 0.5,
            ..AdamConfig::default()
        };
        let mut a = Adam::<f64>::new(cfg.clone(), 1);
        let mut b = Adam::<f64>::new(
            AdamConfig {
                weight_decay: 0.0,
                ..cfg
            },
            1,
        );
        let (mut pa, mut pb) = ([2.0], [2.0]);
        a.step(&mut pa, &[1.0]);
        b.step(&mut pb, &[1.0 + 0.5 * 2.0]);
        assert_eq!(pa, pb);
    }

    #[test]
    fn adam_f32_matches_f64() {
        let mut a = Adam::<f32>::new(AdamConfig::default(), 3);
        let mut b = Adam::<f64>::new(AdamConfig::default(), 3);
        let (mut pa, mut pb) = ([0.5f32, -1.0, 2.0], [0.5f64, -1.0, 2.0]);
        for s in 0..20 {
            let g = [s as f64 * 0.1 - 1.0, 0.3, -0.7];
            a.step(&mut pa, &g.map(|x| x as f32));
            b.step(&mut pb, &g);
        }
        for (x, y) in pa.iter().zip(&pb) {
            assert!((*x as f64 - y).abs() < 1e-5, "{x} vs {y}");
        }
    }

    #[test]
    fn adam_state_roundtrip_and_length_error() {
        let mut a = Adam::<f32>::new(AdamConfig::default(), 2);
        let mut p = [1.0f32, 2.0];
        a.step(&mut p, &[0.1, -0.2]);
        let (m, v, t) = a.state();
        let (m, v) = (m.to_vec(), v.to_vec());
        let mut b = Adam::<f32>::new(AdamConfig::default(), 2);
        b.set_state(&m, &v, t).expect("same length");
        assert_eq!(a, b);
        let e = b.set_state(&m[..1], &v, t).expect_err("short m");
        assert!(e.to_string().contains("expected 2 values, found 1"), "{e}");
        assert_eq!(a, b, "failed set_state changed nothing");
    }

    #[test]
    fn adam_config_serde_defaults() {
        let c: AdamConfig = serde_json::from_str(r#"{"lr": 0.0003}"#).expect("valid");
        assert_eq!(
            c,
            AdamConfig {
                lr: 3e-4,
                ..AdamConfig::default()
            }
        );
    }
}
