//! One or two Q networks `Q(s, a)` with optional target copies: the critics of SAC, TD3
//! and DDPG.

use rand::Rng;

use rlpath_core::{Tensor, TensorMap};

use crate::agent::{finite_params, AgentError};
use crate::losses::mse;
use crate::net::{Net, Trained};
use crate::nn::{Activation, NnError};
use crate::tensors::{load_mlp, load_trained, save_net, save_trained};

/// The critics and (optionally) their Polyak-averaged targets.
pub struct Critics {
    pub online: Vec<Trained>,
    pub target: Vec<Net>,
    obs_dim: usize,
    act_dim: usize,
    /// Per-critic Q values of the last [`Critics::forward`] (`[n][batch]`).
    pub q: Vec<Vec<f32>>,
    grad: Vec<f32>,
    /// Which critic is the smallest, per sample.
    arg: Vec<usize>,
}

impl Critics {
    /// `n` critics `[obs_dim + act_dim, hidden..., 1]`, with targets when `with_targets`.
    #[allow(clippy::too_many_arguments)] // plain sizes and rates, named at every call
    pub fn new(
        n: usize,
        obs_dim: usize,
        act_dim: usize,
        hidden: &[usize],
        lr: f64,
        with_targets: bool,
        max_batch: usize,
        rng: &mut impl Rng,
    ) -> Self {
        let mut sizes = vec![obs_dim + act_dim];
        sizes.extend_from_slice(hidden);
        sizes.push(1);
        let online: Vec<Trained> = (0..n)
            .map(|_| {
                Trained::new(
                    Net::new(sizes.clone(), Activation::Identity, max_batch, rng),
                    lr,
                )
            })
            .collect();
        let target = if with_targets {
            online.iter().map(|c| c.net.duplicate(max_batch)).collect()
        } else {
            Vec::new()
        };
        Self {
            online,
            target,
            obs_dim,
            act_dim,
            q: vec![vec![0.0; max_batch]; n],
            grad: vec![0.0; max_batch],
            arg: vec![0; max_batch],
        }
    }

    pub fn len(&self) -> usize {
        self.online.len()
    }

    pub fn is_empty(&self) -> bool {
        self.online.is_empty()
    }

    /// Q values of every online critic at `(obs, act)`, into `self.q`.
    pub fn forward(&mut self, obs: &[f32], act: &[f32], batch: usize) {
        for (c, q) in self.online.iter_mut().zip(&mut self.q) {
            let out = c
                .net
                .forward_pair(obs, self.obs_dim, act, self.act_dim, batch);
            q[..batch].copy_from_slice(out);
        }
    }

    /// `out[b] = min_i Q_target_i(obs_b, act_b)` (the only target for a single critic).
    pub fn target_min(&mut self, obs: &[f32], act: &[f32], batch: usize, out: &mut [f32]) {
        out[..batch].fill(f32::INFINITY);
        for t in &mut self.target {
            let q = t.forward_pair(obs, self.obs_dim, act, self.act_dim, batch);
            for (o, &v) in out.iter_mut().zip(q) {
                *o = o.min(v);
            }
        }
    }

    /// One regression step of every critic towards `y`: loss `scale * mean (Q - y)^2`
    /// summed over the critics (SAC: 0.5, TD3: 1.0). Returns the loss and the mean Q.
    pub fn regress(
        &mut self,
        obs: &[f32],
        act: &[f32],
        y: &[f32],
        batch: usize,
        scale: f32,
    ) -> (f64, f64) {
        let mut loss = 0.0f64;
        let mut q_sum = 0.0f64;
        for (i, c) in self.online.iter_mut().enumerate() {
            let q = c
                .net
                .forward_pair(obs, self.obs_dim, act, self.act_dim, batch);
            if i == 0 {
                q_sum = q.iter().map(|&v| f64::from(v)).sum();
            }
            loss += f64::from(mse(q, &y[..batch], scale, &mut self.grad[..batch]));
            c.step(&self.grad[..batch]);
        }
        (loss, q_sum / batch as f64)
    }

    /// At `(obs, act)` with `act` from the policy: `min_i Q_i` into `min_q` and
    /// `d (weight * sum_b min_q[b]) / d act` into `grad_act` (`[batch, act_dim]`): the
    /// gradient flows through whichever critic is the smaller for each sample. Weight
    /// gradients are not computed.
    pub fn min_q_and_action_grad(
        &mut self,
        obs: &[f32],
        act: &[f32],
        batch: usize,
        weight: f32,
        min_q: &mut [f32],
        grad_act: &mut [f32],
    ) {
        self.forward(obs, act, batch);
        let n = self.online.len();
        for b in 0..batch {
            let mut best = 0;
            for i in 1..n {
                if self.q[i][b] < self.q[best][b] {
                    best = i;
                }
            }
            min_q[b] = self.q[best][b];
            self.arg[b] = best;
        }
        grad_act[..batch * self.act_dim].fill(0.0);
        let w = self.obs_dim + self.act_dim;
        for i in 0..n {
            let mut any = false;
            for b in 0..batch {
                let chosen = self.arg[b] == i;
                self.grad[b] = if chosen { weight } else { 0.0 };
                any |= chosen;
            }
            if !any {
                continue;
            }
            let gin = self.online[i].net.input_grad(&self.grad[..batch], batch);
            for b in 0..batch {
                for j in 0..self.act_dim {
                    grad_act[b * self.act_dim + j] += gin[b * w + self.obs_dim + j];
                }
            }
        }
    }

    /// Polyak-averages the targets towards the online critics.
    pub fn track(&mut self, tau: f32) {
        for (t, c) in self.target.iter_mut().zip(&self.online) {
            t.track(&c.net, tau);
        }
    }

    /// Checks every online critic's parameters (the targets are convex combinations of
    /// them), naming the first bad one (`q1`, `q2`, ...).
    pub fn check_finite(&self, update: u64) -> Result<(), AgentError> {
        const NAMES: [&str; 8] = ["q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8"];
        for (i, c) in self.online.iter().enumerate() {
            finite_params(
                c.net.mlp.params(),
                NAMES.get(i).copied().unwrap_or("critic"),
                update,
            )?;
        }
        Ok(())
    }

    /// Named tensors: `q1.*`, `q2.*`, `q1_target.*`, ... and their optimiser states.
    pub fn save(&self, out: &mut Vec<Tensor>) {
        for (i, c) in self.online.iter().enumerate() {
            save_trained(&format!("q{}", i + 1), c, out);
        }
        for (i, t) in self.target.iter().enumerate() {
            save_net(&format!("q{}_target", i + 1), t, out);
        }
    }

    /// Restores what [`Critics::save`] wrote.
    pub fn load(&mut self, t: &TensorMap) -> Result<(), NnError> {
        for (i, c) in self.online.iter_mut().enumerate() {
            load_trained(&format!("q{}", i + 1), c, t)?;
        }
        for (i, n) in self.target.iter_mut().enumerate() {
            load_mlp(&mut n.mlp, t, &format!("q{}_target", i + 1))?;
        }
        Ok(())
    }
}
