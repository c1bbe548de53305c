//! Soft actor-critic in two forms.
//!
//! - [`SacForm::Paper`] (`sac-v1`): Haarnoja et al. 2018, "Soft Actor-Critic: Off-Policy
//!   Maximum Entropy Deep Reinforcement Learning with a Stochastic Actor" (arXiv:1801.01290),
//!   as the HER-SAC paper writes it (its eqs. 13-20): a state-value network `V_psi` regressed
//!   on `min_i Q_i(s, a~) - alpha log pi(a~|s)` (eq. 5), two soft Q networks regressed on
//!   `r + gamma (1 - terminated) V_target(s')` (eqs. 7-8), the policy by the reparameterised
//!   objective `alpha log pi(a~|s) - min_i Q_i(s, a~)` (eqs. 12-13, the paper's eq. 20), and a
//!   Polyak-averaged target `V`. All three gradients are taken at the same parameters, as in
//!   the paper's Algorithm 1.
//! - [`SacForm::Modern`] (`sac`): Haarnoja et al. 2018b, "Soft Actor-Critic Algorithms and
//!   Applications" (arXiv:1812.05905), as Stable-Baselines3 and CleanRL implement it: no `V`
//!   network, twin target Q networks,
//!   `y = r + gamma (1 - terminated) (min_i Q_target_i(s', a') - alpha log pi(a'|s'))`,
//!   and the SB3 update order (temperature, critics, then actor against the updated
//!   critics).
//!
//! In both, the temperature is fixed or learned by `J(alpha) = E[-alpha (log pi + H_target)]`
//! (arXiv:1812.05905 eq. 18) over `log alpha`, with `H_target = -|A|` by default.
//! Time-outs are bootstrapped: only `terminated` cuts the target.

use rand::Rng;
use rand_distr::StandardNormal;

use crate::agent::{finite, finite_params, Agent, AgentError, AgentRng, UpdateStats};
use crate::critics::Critics;
use crate::helper::{join, Helper, WORTH_SHARING};
use crate::losses::{actor_loss, bellman_targets, mse, temperature};
use crate::net::{Net, Trained};
use crate::nn::{Activation, Adam, AdamConfig, NnError};
use crate::squash::{self, LogStdBounds};
use crate::tensors::{count, load_mlp, load_trained, save_net, save_trained, tensor};
use rlpath_core::{Batch, Tensor, TensorMap};

pub use crate::sac_config::{EntropyAnneal, SacConfig, SacForm};

/// Fills `out` with standard normal draws, in order.
fn draw_normal(out: &mut [f32], rng: &mut AgentRng) {
    for e in out {
        *e = rng.sample(StandardNormal);
    }
}

/// The value networks of the paper's form.
struct ValueNets {
    v: Trained,
    v_target: Net,
}

/// A SAC agent.
pub struct Sac {
    form: SacForm,
    config: SacConfig,
    obs_dim: usize,
    act_dim: usize,
    bounds: LogStdBounds,
    /// The configured target entropy (`-|A|` when none is given) ...
    target_entropy: f64,
    /// ... and the one in force now (`SacConfig::entropy_anneal`, by `set_progress`).
    target_now: f64,
    actor: Trained,
    /// The averaged actor of greedy actions (`SacConfig::policy_average`).
    average: Option<Net>,
    critics: Critics,
    value: Option<ValueNets>,
    log_alpha: f32,
    alpha_adam: Adam<f32>,
    updates: u64,
    // Preallocated buffers, `max_batch` rows each.
    head: Vec<f32>,
    eps: Vec<f32>,
    /// The policy head and draws at `s'` (modern form), beside those at `s`.
    head_next: Vec<f32>,
    eps_next: Vec<f32>,
    act: Vec<f32>,
    logp: Vec<f32>,
    next_act: Vec<f32>,
    next_logp: Vec<f32>,
    y: Vec<f32>,
    min_q: Vec<f32>,
    grad_act: Vec<f32>,
    grad_logp: Vec<f32>,
    grad_head: Vec<f32>,
    grad_v: Vec<f32>,
}

impl Sac {
    /// A new agent for inputs of `obs_dim` and actions of `act_dim`, trained on batches of
    /// at most `max_batch`.
    pub fn new(
        form: SacForm,
        config: SacConfig,
        obs_dim: usize,
        act_dim: usize,
        max_batch: usize,
        rng: &mut impl Rng,
    ) -> Self {
        let mut actor_sizes = vec![config.actor_inputs.as_ref().map_or(obs_dim, Vec::len)];
        actor_sizes.extend_from_slice(&config.hidden);
        actor_sizes.push(2 * act_dim);
        let mut actor_net = Net::new(actor_sizes, Activation::Identity, max_batch, rng);
        if let Some(cols) = &config.actor_inputs {
            actor_net = actor_net.with_columns(cols.clone(), obs_dim);
        }
        if form == SacForm::Modern {
            // The modern form's update samples at `s` and `s'` side by side.
            actor_net.reserve_spare();
        }
        let actor = Trained::new(actor_net, config.actor_lr);
        // tau = 1 would copy the actor after every update: the actor itself, without the copy.
        let average = (config.policy_average < 1.0).then(|| actor.net.duplicate(1));
        let modern = form == SacForm::Modern;
        let critics = Critics::new(
            2,
            obs_dim,
            act_dim,
            &config.hidden,
            config.critic_lr,
            modern,
            max_batch,
            rng,
        );
        let value = (!modern).then(|| {
            let mut sizes = vec![obs_dim];
            sizes.extend_from_slice(&config.hidden);
            sizes.push(1);
            let v = Trained::new(
                Net::new(sizes, Activation::Identity, max_batch, rng),
                config.critic_lr,
            );
            let v_target = v.net.duplicate(max_batch);
            ValueNets { v, v_target }
        });
        let b = max_batch;
        let target_entropy = config.target_entropy.unwrap_or(-(act_dim as f64));
        Self {
            form,
            bounds: LogStdBounds {
                min: config.log_std_min,
                max: config.log_std_max,
            },
            target_entropy,
            target_now: target_entropy,
            log_alpha: config.alpha.ln() as f32,
            alpha_adam: Adam::new(
                AdamConfig {
                    lr: config.alpha_lr,
                    ..AdamConfig::default()
                },
                1,
            ),
            config,
            obs_dim,
            act_dim,
            actor,
            average,
            critics,
            value,
            updates: 0,
            head: vec![0.0; b * 2 * act_dim],
            eps: vec![0.0; b * act_dim],
            head_next: vec![0.0; b * 2 * act_dim],
            eps_next: vec![0.0; b * act_dim],
            act: vec![0.0; b * act_dim],
            logp: vec![0.0; b],
            next_act: vec![0.0; b * act_dim],
            next_logp: vec![0.0; b],
            y: vec![0.0; b],
            min_q: vec![0.0; b],
            grad_act: vec![0.0; b * act_dim],
            grad_logp: vec![0.0; b],
            grad_head: vec![0.0; b * 2 * act_dim],
            grad_v: vec![0.0; b],
        }
    }

    pub fn config(&self) -> &SacConfig {
        &self.config
    }

    /// The current temperature.
    pub fn alpha(&self) -> f64 {
        f64::from(self.log_alpha.exp())
    }

    /// Samples `a ~ pi(.|obs)` into `act`/`logp` and `a' ~ pi(.|next_obs)` into
    /// `next_act`/`next_logp` for `batch` rows, with the draws already in `self.eps` and
    /// `self.eps_next`, keeping the actor's forward cache at `obs` (and `self.head`) for a
    /// backward pass. With a helper thread the two samples are taken side by side.
    fn sample_both(&mut self, obs: &[f32], next_obs: &[f32], batch: usize) {
        let (a, bounds) = (self.act_dim, self.bounds);
        let helper = self.critics.helper();
        let (h, hn) = self.actor.net.forward_two(obs, next_obs, batch, helper);
        self.head[..batch * 2 * a].copy_from_slice(h);
        self.head_next[..batch * 2 * a].copy_from_slice(hn);
        let (rows, n2) = (batch * a, batch * 2 * a);
        let sample = |head: &[f32], eps: &[f32], act: &mut [f32], logp: &mut [f32]| {
            squash::sample(
                &head[..n2],
                &eps[..rows],
                a,
                bounds,
                &mut act[..rows],
                &mut logp[..batch],
            );
        };
        let now = || sample(&self.head, &self.eps, &mut self.act, &mut self.logp);
        let next = || {
            sample(
                &self.head_next,
                &self.eps_next,
                &mut self.next_act,
                &mut self.next_logp,
            );
        };
        let worth = batch * self.actor.net.mlp.macs_per_row() >= WORTH_SHARING;
        join(helper.filter(|_| worth), now, next);
    }

    /// One Adam step of `log alpha` on `J = -mean(log alpha (logp + H_target))`.
    fn step_alpha(&mut self, batch: usize) {
        if !self.config.learn_alpha {
            return;
        }
        let (_, grad) = temperature(self.log_alpha, &self.logp[..batch], self.target_now as f32);
        let mut p = [self.log_alpha];
        self.alpha_adam.step(&mut p, &[grad]);
        self.log_alpha = p[0];
    }

    /// Actor step from `self.grad_act` (already `dL/da`) and `dL/dlogp = alpha / B`, using the
    /// actor's forward cache of the last sample at `s`. Returns the loss.
    fn step_actor(&mut self, batch: usize, alpha: f32) -> f64 {
        let a = self.act_dim;
        let (loss, _) = actor_loss(
            alpha,
            &self.logp[..batch],
            &self.min_q[..batch],
            &mut self.grad_logp[..batch],
        );
        squash::backward(
            &self.head[..batch * 2 * a],
            &self.eps[..batch * a],
            &self.act[..batch * a],
            a,
            self.bounds,
            &self.grad_act[..batch * a],
            &self.grad_logp[..batch],
            &mut self.grad_head[..batch * 2 * a],
        );
        self.actor
            .step_with(&self.grad_head[..batch * 2 * a], self.critics.helper());
        f64::from(loss)
    }

    fn update_modern(
        &mut self,
        batch: &Batch,
        rng: &mut AgentRng,
    ) -> Result<UpdateStats, AgentError> {
        let n = batch.size;
        let gamma = self.config.gamma.fixed() as f32;
        let alpha = self.log_alpha.exp();
        // a' ~ pi(.|s') for the target and a ~ pi(.|s) (kept for the actor step): the
        // draws in that order, then both samples.
        let a = self.act_dim;
        draw_normal(&mut self.eps_next[..n * a], rng);
        draw_normal(&mut self.eps[..n * a], rng);
        self.sample_both(&batch.obs, &batch.next_obs, n);
        // Target: y = r + gamma (1 - terminated) (min Q_target(s', a') - alpha log pi(a'|s')).
        self.critics
            .target_min(&batch.next_obs, &self.next_act, n, &mut self.y);
        for b in 0..n {
            self.y[b] -= alpha * self.next_logp[b];
        }
        bellman_targets(batch, gamma, &mut self.y[..n]);
        self.step_alpha(n);
        let (critic_loss, q_mean) =
            self.critics
                .regress(&batch.obs, &batch.action, &self.y, &batch.weight, n, 0.5);
        finite(critic_loss, "critic", "loss", self.updates + 1)?;
        finite(q_mean, "critic", "q_value", self.updates + 1)?;
        // Actor against the updated critics: d(-mean min Q)/da.
        self.critics.min_q_and_action_grad(
            &batch.obs,
            &self.act,
            n,
            -1.0 / n as f32,
            &mut self.min_q,
            &mut self.grad_act,
        );
        let actor_loss = finite(self.step_actor(n, alpha), "actor", "loss", self.updates + 1)?;
        self.critics.track(self.config.tau as f32);
        Ok(UpdateStats {
            critic_loss,
            actor_loss: Some(actor_loss),
            value_loss: None,
            alpha: Some(f64::from(alpha)),
            q_mean,
        })
    }

    fn update_paper(
        &mut self,
        batch: &Batch,
        rng: &mut AgentRng,
    ) -> Result<UpdateStats, AgentError> {
        let n = batch.size;
        let gamma = self.config.gamma.fixed() as f32;
        let alpha = self.log_alpha.exp();
        let inv_b = 1.0 / n as f32;
        let a = self.act_dim;
        // a~ ~ pi(.|s) beside V(s) and V_target(s') (whose parameters change only at the
        // end of the update); then min Q(s, a~) and its action gradient at the current
        // critics.
        draw_normal(&mut self.eps[..n * a], rng);
        let Some(value) = self.value.as_mut() else {
            unreachable!("the paper's form always has value networks")
        };
        let worth = n * self.actor.net.mlp.macs_per_row() >= WORTH_SHARING;
        let helper = self.critics.helper().filter(|_| worth);
        let (actor, bounds) = (&mut self.actor, self.bounds);
        let (head, eps, act, logp) = (&mut self.head, &self.eps, &mut self.act, &mut self.logp);
        let policy = || {
            let h = actor.net.forward(&batch.obs, n);
            head[..n * 2 * a].copy_from_slice(h);
            squash::sample(
                &head[..n * 2 * a],
                &eps[..n * a],
                a,
                bounds,
                &mut act[..n * a],
                &mut logp[..n],
            );
        };
        let values = || {
            value.v.net.forward(&batch.obs, n);
            value.v_target.forward(&batch.next_obs, n);
        };
        join(helper, policy, values);
        self.critics.min_q_and_action_grad(
            &batch.obs,
            &self.act,
            n,
            -inv_b,
            &mut self.min_q,
            &mut self.grad_act,
        );
        // V(s) towards min Q(s, a~) - alpha log pi(a~|s) (eq. 5).
        for b in 0..n {
            self.y[b] = self.min_q[b] - alpha * self.logp[b];
        }
        let v = &value.v.net.out[..n];
        let value_loss = f64::from(mse(v, &self.y[..n], 0.5, &mut self.grad_v[..n]));
        finite(value_loss, "v", "loss", self.updates + 1)?;
        value.v.step_with(&self.grad_v[..n], self.critics.helper());
        // Q towards r + gamma (1 - terminated) V_target(s') (eqs. 7-8).
        self.y[..n].copy_from_slice(&value.v_target.out[..n]);
        bellman_targets(batch, gamma, &mut self.y[..n]);
        let (critic_loss, q_mean) =
            self.critics
                .regress(&batch.obs, &batch.action, &self.y, &batch.weight, n, 0.5);
        finite(critic_loss, "critic", "loss", self.updates + 1)?;
        finite(q_mean, "critic", "q_value", self.updates + 1)?;
        // Policy (eq. 20), with the gradient taken before the critic step above.
        let actor_loss = finite(self.step_actor(n, alpha), "actor", "loss", self.updates + 1)?;
        self.step_alpha(n);
        let Some(value) = self.value.as_mut() else {
            unreachable!("the paper's form always has value networks")
        };
        value.v_target.track(&value.v.net, self.config.tau as f32);
        Ok(UpdateStats {
            critic_loss,
            actor_loss: Some(actor_loss),
            value_loss: Some(value_loss),
            alpha: Some(f64::from(alpha)),
            q_mean,
        })
    }
}

/// The network of greedy actions: the averaged actor when there is one, else the actor.
fn greedy_net<'a>(average: &'a mut Option<Net>, actor: &'a mut Net) -> &'a mut Net {
    match average {
        Some(avg) => avg,
        None => actor,
    }
}

impl Sac {
    /// The actor's output (means and log-stds) for one input, into `self.head`: the
    /// actor's being trained when exploring, else the averaged actor's when there is one.
    fn policy_head(&mut self, obs: &[f32], explore: bool) {
        let a = self.act_dim;
        let net = if explore {
            &mut self.actor.net
        } else {
            greedy_net(&mut self.average, &mut self.actor.net)
        };
        self.head[..2 * a].copy_from_slice(net.forward(obs, 1));
    }

    /// The squashed sample of the policy head in `self.head` with the draws in `self.eps`.
    fn sample_head(&mut self, out: &mut [f32]) {
        let a = self.act_dim;
        squash::sample(
            &self.head[..2 * a],
            &self.eps[..a],
            a,
            self.bounds,
            &mut out[..a],
            &mut self.logp[..1],
        );
    }
}

impl Agent for Sac {
    fn name(&self) -> &'static str {
        match self.form {
            SacForm::Paper => "sac-v1",
            SacForm::Modern => "sac",
        }
    }

    fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    fn act_dim(&self) -> usize {
        self.act_dim
    }

    fn act(&mut self, obs: &[f32], explore: bool, rng: &mut AgentRng, out: &mut [f32]) {
        let a = self.act_dim;
        self.policy_head(obs, explore);
        if explore {
            for e in &mut self.eps[..a] {
                *e = rng.sample(StandardNormal);
            }
            self.sample_head(out);
        } else {
            squash::mode(&self.head[..2 * a], a, &mut out[..a]);
        }
    }

    fn act_greedy_rows(&mut self, obs: &[f32], rows: usize, out: &mut [f32]) {
        let (a, n) = (self.act_dim, self.obs_dim);
        greedy_net(&mut self.average, &mut self.actor.net).forward_rows(obs, rows, n, |r, head| {
            squash::mode(head, a, &mut out[r * a..(r + 1) * a]);
        });
    }

    fn act_with_noise(&mut self, obs: &[f32], noise: &[f32], out: &mut [f32]) {
        let a = self.act_dim;
        self.policy_head(obs, true);
        self.eps[..a].copy_from_slice(&noise[..a]);
        self.sample_head(out);
    }

    fn update(&mut self, batch: &Batch, rng: &mut AgentRng) -> Result<UpdateStats, AgentError> {
        let _hold = self.critics.helper().map(Helper::hold);
        let stats = match self.form {
            SacForm::Modern => self.update_modern(batch, rng),
            SacForm::Paper => self.update_paper(batch, rng),
        }?;
        self.updates += 1;
        if let Some(avg) = &mut self.average {
            avg.track(&self.actor.net, self.config.policy_average as f32);
        }
        if !self.log_alpha.is_finite() {
            return Err(AgentError::NonFinite {
                network: "log_alpha",
                what: "parameter",
                update: self.updates,
            });
        }
        // The parameters each step changed (targets are convex combinations of them).
        finite_params(self.actor.net.mlp.params(), "actor", self.updates)?;
        self.critics.check_finite(self.updates)?;
        if let Some(v) = &self.value {
            finite_params(v.v.net.mlp.params(), "v", self.updates)?;
        }
        Ok(stats)
    }

    fn set_threads(&mut self, threads: usize) {
        self.critics.set_threads(threads);
    }

    fn set_progress(&mut self, progress: f64) {
        if let Some(a) = self.config.entropy_anneal {
            self.target_now = a.target(self.target_entropy, progress);
        }
    }

    fn td_errors(&self) -> &[f32] {
        &self.critics.td
    }

    fn updates(&self) -> u64 {
        self.updates
    }

    fn tensors(&self) -> Vec<Tensor> {
        let mut out = Vec::new();
        save_trained("actor", &self.actor, &mut out);
        if let Some(avg) = &self.average {
            save_net("actor_average", avg, &mut out);
        }
        self.critics.save(&mut out);
        if let Some(v) = &self.value {
            save_trained("v", &v.v, &mut out);
            save_net("v_target", &v.v_target, &mut out);
        }
        out.push(Tensor::scalar("log_alpha", self.log_alpha));
        let (m, v, t) = self.alpha_adam.state();
        out.push(Tensor::flat("optim.log_alpha.m", m.to_vec()));
        out.push(Tensor::flat("optim.log_alpha.v", v.to_vec()));
        out.push(Tensor::scalar("optim.log_alpha.t", t as f32));
        out.push(Tensor::scalar("updates", self.updates as f32));
        out
    }

    fn load_tensors(&mut self, t: &TensorMap) -> Result<(), NnError> {
        load_trained("actor", &mut self.actor, t)?;
        if let Some(avg) = &mut self.average {
            load_mlp(&mut avg.mlp, t, "actor_average")?;
        }
        self.critics.load(t)?;
        if let Some(v) = &mut self.value {
            load_trained("v", &mut v.v, t)?;
            load_mlp(&mut v.v_target.mlp, t, "v_target")?;
        }
        self.log_alpha = tensor(t, "log_alpha", 1)?[0];
        let m = tensor(t, "optim.log_alpha.m", 1)?;
        let v = tensor(t, "optim.log_alpha.v", 1)?;
        let step = count(t, "optim.log_alpha.t")?;
        self.alpha_adam.set_state(m, v, step)?;
        self.updates = count(t, "updates")?;
        Ok(())
    }
}
