//! TD3 (Fujimoto et al. 2018, "Addressing Function Approximation Error in Actor-Critic
//! Methods", arXiv:1802.09477, Algorithm 1): clipped double Q-learning
//! `y = r + gamma (1 - terminated) min_i Q_target_i(s', a')`, target policy smoothing
//! `a' = clip(mu_target(s') + clip(N(0, sigma~), -c, c), -1, 1)`, and delayed policy and
//! target updates (every `policy_delay` critic updates), with the deterministic policy
//! gradient `-mean Q_1(s, mu(s))` (Silver et al. 2014).
//!
//! DDPG (Lillicrap et al. 2015, arXiv:1509.02971) is the preset [`Td3Config::ddpg`]: one
//! critic, policy delay 1, no target smoothing, as in Stable-Baselines3. Exploration adds
//! Gaussian noise `N(0, exploration_noise)` to the policy's action.

use rand::Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use crate::agent::{finite, finite_params, Agent, AgentError, AgentRng, UpdateStats};
use crate::critics::Critics;
use crate::discount::Discount;
use crate::helper::{join, Helper, WORTH_SHARING};
use crate::losses::bellman_targets;
use crate::net::{Net, Trained};
use crate::nn::{Activation, NnError};
use crate::sac_config::check_common;
use crate::tensors::{count, load_mlp, load_trained, save_net, save_trained};
use rlpath_core::{Batch, FieldError, Tensor, TensorMap};

/// TD3 / DDPG hyperparameters. `Default` is TD3 with the HER-SAC paper's protocol.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Td3Config {
    /// The input columns the actor sees (`None`: all of them). Not a configuration key:
    /// set from the observation's layout when the agent is built.
    #[serde(skip)]
    pub actor_inputs: Option<Vec<usize>>,
    /// Hidden layer sizes of every network.
    pub hidden: Vec<usize>,
    /// Adam learning rate of the policy.
    pub actor_lr: f64,
    /// Adam learning rate of the critics.
    pub critic_lr: f64,
    /// Discount factor: a number, or `"auto"` ([`Discount`]), which the trainer resolves
    /// on its map before building the agent (an agent built without one uses `auto`'s
    /// floor).
    pub gamma: Discount,
    /// Polyak coefficient of the target networks.
    pub tau: f64,
    /// Number of critics: 2 (TD3) or 1 (DDPG).
    pub n_critics: usize,
    /// Critic updates per policy and target update.
    pub policy_delay: u32,
    /// Standard deviation of the target policy smoothing noise (0 disables it).
    pub target_noise: f64,
    /// Clip of the target policy smoothing noise.
    pub target_noise_clip: f64,
    /// Standard deviation of the Gaussian exploration noise (actions are in [-1, 1]).
    pub exploration_noise: f64,
}

impl Default for Td3Config {
    fn default() -> Self {
        Self {
            actor_inputs: None,
            hidden: vec![128, 128],
            actor_lr: 1e-3,
            critic_lr: 1e-3,
            // The paper's is 0.98 (configs/paper/); "auto" is 0.98 on maps whose
            // optimal path takes at most 25 steps, and looks further ahead on longer ones
            // (BENCHMARKS.md, "Candidate I").
            gamma: Discount::Auto,
            tau: 0.005,
            n_critics: 2,
            policy_delay: 2,
            target_noise: 0.2,
            target_noise_clip: 0.5,
            exploration_noise: 0.1,
        }
    }
}

impl Td3Config {
    /// DDPG as a TD3 preset: one critic, policy delay 1, no target smoothing.
    pub fn ddpg() -> Self {
        Self {
            n_critics: 1,
            policy_delay: 1,
            target_noise: 0.0,
            target_noise_clip: 0.0,
            ..Self::default()
        }
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), FieldError> {
        check_common(&self.hidden, self.gamma, self.tau)?;
        for (name, v) in [("actor_lr", self.actor_lr), ("critic_lr", self.critic_lr)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(FieldError::new(
                    name,
                    format!("must be a positive finite number, found {v}"),
                ));
            }
        }
        for (name, v) in [
            ("target_noise", self.target_noise),
            ("target_noise_clip", self.target_noise_clip),
            ("exploration_noise", self.exploration_noise),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(FieldError::new(
                    name,
                    format!("must be a non-negative finite number, found {v}"),
                ));
            }
        }
        if !(1..=2).contains(&self.n_critics) {
            return Err(FieldError::new(
                "n_critics",
                format!("must be 1 or 2, found {}", self.n_critics),
            ));
        }
        if self.policy_delay == 0 {
            return Err(FieldError::new("policy_delay", "must be at least 1"));
        }
        Ok(())
    }
}

/// A TD3 (or DDPG) agent.
pub struct Td3 {
    name: &'static str,
    config: Td3Config,
    obs_dim: usize,
    act_dim: usize,
    actor: Trained,
    actor_target: Net,
    critics: Critics,
    updates: u64,
    next_act: Vec<f32>,
    act: Vec<f32>,
    y: Vec<f32>,
    /// The weight `-1 / B` of each Q value in the actor's loss `-mean Q_1(s, mu(s))`: the
    /// output gradient sent back through `Q_1`.
    q_weights: Vec<f32>,
    grad_act: Vec<f32>,
}

impl Td3 {
    /// A new agent; `name` is what it reports (`td3`, `ddpg`, `her-td3`, ...).
    pub fn new(
        name: &'static str,
        config: Td3Config,
        obs_dim: usize,
        act_dim: usize,
        max_batch: usize,
        rng: &mut impl Rng,
    ) -> Self {
        let mut sizes = vec![config.actor_inputs.as_ref().map_or(obs_dim, Vec::len)];
        sizes.extend_from_slice(&config.hidden);
        sizes.push(act_dim);
        let mut actor_net = Net::new(sizes, Activation::Tanh, max_batch, rng);
        if let Some(cols) = &config.actor_inputs {
            actor_net = actor_net.with_columns(cols.clone(), obs_dim);
        }
        let actor = Trained::new(actor_net, config.actor_lr);
        let actor_target = actor.net.duplicate(max_batch);
        let critics = Critics::new(
            config.n_critics,
            obs_dim,
            act_dim,
            &config.hidden,
            config.critic_lr,
            true,
            max_batch,
            rng,
        );
        let b = max_batch;
        Self {
            name,
            config,
            obs_dim,
            act_dim,
            actor,
            actor_target,
            critics,
            updates: 0,
            next_act: vec![0.0; b * act_dim],
            act: vec![0.0; b * act_dim],
            y: vec![0.0; b],
            q_weights: vec![0.0; b],
            grad_act: vec![0.0; b * act_dim],
        }
    }

    pub fn config(&self) -> &Td3Config {
        &self.config
    }
}

impl Agent for Td3 {
    fn name(&self) -> &'static str {
        self.name
    }

    fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    fn act_dim(&self) -> usize {
        self.act_dim
    }

    fn act(&mut self, obs: &[f32], explore: bool, rng: &mut AgentRng, out: &mut [f32]) {
        let a = self.act_dim;
        let mu = self.actor.net.forward(obs, 1);
        out[..a].copy_from_slice(&mu[..a]);
        if explore && self.config.exploration_noise > 0.0 {
            let sigma = self.config.exploration_noise as f32;
            for o in &mut out[..a] {
                let noise: f32 = rng.sample(StandardNormal);
                *o = (*o + sigma * noise).clamp(-1.0, 1.0);
            }
        }
    }

    fn act_greedy_rows(&mut self, obs: &[f32], rows: usize, out: &mut [f32]) {
        let (a, n) = (self.act_dim, self.obs_dim);
        self.actor.net.forward_rows(obs, rows, n, |r, mu| {
            out[r * a..(r + 1) * a].copy_from_slice(&mu[..a]);
        });
    }

    fn act_with_noise(&mut self, obs: &[f32], noise: &[f32], out: &mut [f32]) {
        let a = self.act_dim;
        let mu = self.actor.net.forward(obs, 1);
        out[..a].copy_from_slice(&mu[..a]);
        let sigma = self.config.exploration_noise as f32;
        for (o, &e) in out[..a].iter_mut().zip(&noise[..a]) {
            *o = (*o + sigma * e).clamp(-1.0, 1.0);
        }
    }

    fn update(&mut self, batch: &Batch, rng: &mut AgentRng) -> Result<UpdateStats, AgentError> {
        let n = batch.size;
        let a = self.act_dim;
        let gamma = self.config.gamma.fixed() as f32;
        let _hold = self.critics.helper().map(Helper::hold);
        let policy_step = (self.updates + 1).is_multiple_of(u64::from(self.config.policy_delay));
        // Target actions mu_target(s'), and on a policy step the actor's mu(s) beside them
        // (its parameters do not change before the actor step uses this pass).
        let worth = n * self.actor.net.mlp.macs_per_row() >= WORTH_SHARING;
        let helper = self.critics.helper().filter(|_| policy_step && worth);
        let (actor, actor_target) = (&mut self.actor, &mut self.actor_target);
        let (act, next_act) = (&mut self.act, &mut self.next_act);
        join(
            helper,
            || {
                if policy_step {
                    let mu = actor.net.forward(&batch.obs, n);
                    act[..n * a].copy_from_slice(mu);
                }
            },
            || {
                let mu_t = actor_target.forward(&batch.next_obs, n);
                next_act[..n * a].copy_from_slice(mu_t);
            },
        );
        // Smoothing noise, then the clipped double-Q target.
        if self.config.target_noise > 0.0 {
            let (s, c) = (
                self.config.target_noise as f32,
                self.config.target_noise_clip as f32,
            );
            for v in &mut self.next_act[..n * a] {
                let e: f32 = rng.sample(StandardNormal);
                *v = (*v + (s * e).clamp(-c, c)).clamp(-1.0, 1.0);
            }
        }
        self.critics
            .target_min(&batch.next_obs, &self.next_act, n, &mut self.y);
        bellman_targets(batch, gamma, &mut self.y[..n]);
        let (critic_loss, q_mean) =
            self.critics
                .regress(&batch.obs, &batch.action, &self.y, &batch.weight, n, 1.0);
        finite(critic_loss, "critic", "loss", self.updates + 1)?;
        finite(q_mean, "critic", "q_value", self.updates + 1)?;
        self.updates += 1;
        let mut actor_loss = None;
        if policy_step {
            // Deterministic policy gradient through Q_1 only, at mu(s) from above.
            let q1 = &mut self.critics.online[0].net;
            let q = q1.forward_pair(&batch.obs, self.obs_dim, &self.act, a, n);
            let loss = -q.iter().map(|&v| f64::from(v)).sum::<f64>() / n as f64;
            self.q_weights[..n].fill(-1.0 / n as f32);
            let gin = q1.input_grad(&self.q_weights[..n], n);
            let w = self.obs_dim + a;
            for b in 0..n {
                for j in 0..a {
                    self.grad_act[b * a + j] = gin[b * w + self.obs_dim + j];
                }
            }
            // Through the tanh output layer of the actor (part of the network).
            self.actor
                .step_with(&self.grad_act[..n * a], self.critics.helper());
            actor_loss = Some(finite(loss, "actor", "loss", self.updates)?);
            let tau = self.config.tau as f32;
            self.actor_target.track(&self.actor.net, tau);
            self.critics.track(tau);
            finite_params(self.actor.net.mlp.params(), "actor", self.updates)?;
        }
        self.critics.check_finite(self.updates)?;
        Ok(UpdateStats {
            critic_loss,
            actor_loss,
            value_loss: None,
            alpha: None,
            q_mean,
        })
    }

    fn set_threads(&mut self, threads: usize) {
        self.critics.set_threads(threads);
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
        save_net("actor_target", &self.actor_target, &mut out);
        self.critics.save(&mut out);
        out.push(Tensor::scalar("updates", self.updates as f32));
        out
    }

    fn load_tensors(&mut self, t: &TensorMap) -> Result<(), NnError> {
        load_trained("actor", &mut self.actor, t)?;
        load_mlp(&mut self.actor_target.mlp, t, "actor_target")?;
        self.critics.load(t)?;
        self.updates = count(t, "updates")?;
        Ok(())
    }
}
