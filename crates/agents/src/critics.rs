//! One or two Q networks `Q(s, a)` with optional target copies: the critics of SAC, TD3
//! and DDPG.
//!
//! With [`Critics::set_threads`] above 1, the second critic's passes (forward,
//! regression step, input gradient, target forward) run on a standing helper thread while
//! the first critic's run on the caller's: every critic does exactly the arithmetic it
//! does alone, and what is combined across critics (the minimum, the summed loss, the
//! summed action gradient) is combined in the same order after both finish, so the
//! results are the same bit for bit whatever the thread count.

use rand::Rng;

use rlpath_core::{Tensor, TensorMap};

use crate::agent::{finite_params, AgentError};
use crate::helper::{Helper, WORTH_SHARING};
use crate::losses::{mse, weighted_mse};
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
    /// Per-critic output gradients.
    grad: Vec<Vec<f32>>,
    /// Per-critic action gradients of [`Critics::min_q_and_action_grad`] (`[batch, act]`).
    grad_act: Vec<Vec<f32>>,
    /// Per-target Q values of [`Critics::target_min`].
    target_q: Vec<Vec<f32>>,
    /// Which critic is the smallest, per sample.
    arg: Vec<usize>,
    /// The thread the second critic's work goes to (none: all on the caller's).
    helper: Option<Helper>,
    /// `|Q_1 - y|` per row of the last weighted [`Critics::regress`] (prioritised replay's
    /// TD errors).
    pub td: Vec<f32>,
}

/// The helper for passes of `macs` multiply-adds a row over `batch` rows: none when they
/// are too small to be worth sharing.
fn sharing(helper: &Option<Helper>, macs: usize, batch: usize) -> Option<&Helper> {
    helper.as_ref().filter(|_| batch * macs >= WORTH_SHARING)
}

/// Runs `f` on every item and returns the results in order: the second item on the
/// helper (when there is one) while this thread does the first, then any others here.
/// Takes the items as an iterator and collects nothing it does not return, so a pass
/// whose results are `()` allocates nothing.
fn each<T: Send, R: Send>(
    items: impl IntoIterator<Item = T>,
    helper: Option<&Helper>,
    f: impl Fn(T) -> R + Sync,
) -> Vec<R> {
    let mut items = items.into_iter();
    let mut out = Vec::new();
    let Some(first) = items.next() else {
        return out;
    };
    let Some(second) = items.next() else {
        out.push(f(first));
        return out;
    };
    let f = &f;
    let (r0, r1) = match helper {
        Some(h) => h.join(|| f(first), move || f(second)),
        None => (f(first), f(second)),
    };
    out.push(r0);
    out.push(r1);
    out.extend(items.map(f));
    out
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
            grad: vec![vec![0.0; max_batch]; n],
            grad_act: vec![vec![0.0; max_batch * act_dim]; n],
            target_q: vec![vec![0.0; max_batch]; n],
            arg: vec![0; max_batch],
            helper: None,
            td: Vec::new(),
        }
    }

    /// Lets the per-critic work use up to `threads` threads (see the [module docs](self);
    /// the results do not depend on it).
    pub fn set_threads(&mut self, threads: usize) {
        if threads <= 1 {
            self.helper = None;
        } else if self.helper.is_none() {
            self.helper = Helper::new();
        }
    }

    /// The helper thread, when there is one: the agent's own passes (the actor's, the
    /// value network's) use it too, between the critics' calls.
    pub(crate) fn helper(&self) -> Option<&Helper> {
        self.helper.as_ref()
    }

    /// Multiply-adds of one critic's forward pass over one row.
    fn macs(&self) -> usize {
        self.online.first().map_or(0, |c| c.net.mlp.macs_per_row())
    }

    pub fn len(&self) -> usize {
        self.online.len()
    }

    pub fn is_empty(&self) -> bool {
        self.online.is_empty()
    }

    /// Q values of every online critic at `(obs, act)`, into `self.q`.
    pub fn forward(&mut self, obs: &[f32], act: &[f32], batch: usize) {
        let (od, ad) = (self.obs_dim, self.act_dim);
        let helper = sharing(&self.helper, self.macs(), batch);
        let pairs = self.online.iter_mut().zip(&mut self.q);
        each(pairs, helper, |(c, q)| {
            let out = c.net.forward_pair(obs, od, act, ad, batch);
            q[..batch].copy_from_slice(out);
        });
    }

    /// `out[b] = min_i Q_target_i(obs_b, act_b)` (the only target for a single critic).
    pub fn target_min(&mut self, obs: &[f32], act: &[f32], batch: usize, out: &mut [f32]) {
        let (od, ad) = (self.obs_dim, self.act_dim);
        let helper = sharing(&self.helper, self.macs(), batch);
        let pairs = self.target.iter_mut().zip(&mut self.target_q);
        each(pairs, helper, |(t, q)| {
            let v = t.forward_pair(obs, od, act, ad, batch);
            q[..batch].copy_from_slice(v);
        });
        out[..batch].fill(f32::INFINITY);
        for q in &self.target_q[..self.target.len()] {
            for (o, &v) in out.iter_mut().zip(&q[..batch]) {
                *o = o.min(v);
            }
        }
    }

    /// One regression step of every critic towards `y`: loss `scale * mean (Q - y)^2`
    /// summed over the critics (SAC: 0.5, TD3: 1.0), each row weighted by `weight` when
    /// it is not empty (prioritised replay; then [`Critics::td`] gets `|Q_1 - y|` per
    /// row, before the step). Returns the loss and the mean Q.
    #[allow(clippy::too_many_arguments)] // the batch's parts, named at every call
    pub fn regress(
        &mut self,
        obs: &[f32],
        act: &[f32],
        y: &[f32],
        weight: &[f32],
        batch: usize,
        scale: f32,
    ) -> (f64, f64) {
        let (od, ad) = (self.obs_dim, self.act_dim);
        let weighted = !weight.is_empty();
        if weighted {
            self.td.resize(batch, 0.0);
        }
        let helper = sharing(&self.helper, self.macs(), batch);
        let inner = self.helper.as_ref().filter(|_| self.online.len() < 2);
        let td = &mut self.td;
        let mut td_slot = weighted.then_some(td);
        let jobs = self
            .online
            .iter_mut()
            .zip(&mut self.grad)
            .map(|p| (p, td_slot.take()));
        let each_loss = each(jobs, helper, |((c, grad), td)| {
            let q = c.net.forward_pair(obs, od, act, ad, batch);
            let q_sum: f64 = q.iter().map(|&v| f64::from(v)).sum();
            let loss = if weighted {
                if let Some(td) = td {
                    for ((d, &q), &y) in td.iter_mut().zip(q).zip(&y[..batch]) {
                        *d = (q - y).abs();
                    }
                }
                weighted_mse(q, &y[..batch], &weight[..batch], scale, &mut grad[..batch])
            } else {
                mse(q, &y[..batch], scale, &mut grad[..batch])
            };
            c.step_with(&grad[..batch], inner);
            (loss, q_sum)
        });
        let mut loss = 0.0f64;
        for (l, _) in &each_loss {
            loss += f64::from(*l);
        }
        let q_sum = each_loss.first().map_or(0.0, |&(_, q)| q);
        (loss, q_sum / batch as f64)
    }

    /// At `(obs, act)` with `act` from the policy: `min_i Q_i` into `min_q` and
    /// `d (weight * sum_b min_q[b]) / d act` into `grad_act` (`[batch, act_dim]`): the
    /// gradient flows through whichever critic is the smaller for each sample. Weight
    /// gradients are not computed.
    ///
    /// Each critic's forward pass and its action gradient for every sample (`weight`
    /// per row) are one piece of work, the critics side by side with a helper; then each
    /// sample takes its row from the smaller critic. A row's input gradient depends on
    /// that row alone, so this is the gradient of the masked sum, to the bit.
    pub fn min_q_and_action_grad(
        &mut self,
        obs: &[f32],
        act: &[f32],
        batch: usize,
        weight: f32,
        min_q: &mut [f32],
        grad_act: &mut [f32],
    ) {
        let (od, ad) = (self.obs_dim, self.act_dim);
        let w = od + ad;
        let helper = sharing(&self.helper, self.macs(), batch);
        let jobs = self
            .online
            .iter_mut()
            .zip(&mut self.q)
            .zip(&mut self.grad)
            .zip(&mut self.grad_act);
        each(jobs, helper, |(((c, q), grad), out)| {
            let v = c.net.forward_pair(obs, od, act, ad, batch);
            q[..batch].copy_from_slice(v);
            grad[..batch].fill(weight);
            let gin = c.net.input_grad(&grad[..batch], batch);
            for b in 0..batch {
                out[b * ad..(b + 1) * ad].copy_from_slice(&gin[b * w + od..b * w + w]);
            }
        });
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
            // `0.0 +`: a zero of either sign comes out as the sum over the critics' masked
            // gradients gives it (+0).
            for j in 0..ad {
                grad_act[b * ad + j] = 0.0 + self.grad_act[best][b * ad + j];
            }
        }
    }

    /// Polyak-averages the targets towards the online critics.
    pub fn track(&mut self, tau: f32) {
        // Polyak is one multiply-add a parameter.
        let n = self.online.first().map_or(0, |c| c.net.mlp.num_params());
        let helper = sharing(&self.helper, n, 1);
        let pairs = self.target.iter_mut().zip(&self.online);
        each(pairs, helper, |(t, c)| t.track(&c.net, tau));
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
