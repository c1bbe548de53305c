#!/usr/bin/env python3
"""The SAC update of rlpath in PyTorch (CPU, one thread), as a speed reference.

    pip install torch
    python3 bench/sac_update_torch.py                      # every size, both forms
    python3 bench/sac_update_torch.py --hidden 128 --batch 256 --form modern

It times the same update as `cargo bench -p rlpath-bench --bench sac_update` (the rows
`sac_modern` and `sac_paper`), on the same shapes: observation 4 (x, y, goal x, goal y),
action 2, two hidden layers of `--hidden` units with ReLU, batch `--batch`:

* actor `[4, h, h, 4]`: means and log standard deviations, log-std clamped to [-20, 2],
  `a = tanh(mean + exp(log_std) * eps)` with its log-likelihood (the stable
  `log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u))`);
* two critics `[6, h, h, 1]`; Adam (lr 1e-3) for every network and for `log alpha`
  (learned, target entropy -2, starting at alpha = 1); gamma 0.98, Polyak tau 0.005.
* `modern` (rlpath's `sac`, SB3's order): target `y = r + gamma (1 - d) (min Q_targ(s', a')
  - alpha log pi(a'|s'))`, temperature step, critic step (0.5 x MSE each), actor step
  against the updated critics, Polyak step of the two target critics.
* `paper` (rlpath's `sac-v1`): a value network `[4, h, h, 1]` and its Polyak target; the
  actor and `V(s)` target from `min Q(s, a~)` at the current critics, critics towards
  `r + gamma (1 - d) V_targ(s')`, temperature step.

The critics' parameters are frozen (requires_grad False) while the actor's loss is
back-propagated, so that PyTorch, like rlpath, computes no critic weight gradients there:
the matrix products are then exactly those counted in the Rust bench (printed as MFLOP per
update; GFLOP/s = 2 x multiply-adds / time). Each configuration is warmed up, then timed
`--repeats` times over about `--seconds` each; the median is printed, in the process's
CPU time (on a quiet machine the wall time; on a busy one it leaves out the waits for a
core) and, as `upd/s wall`, in wall time.

`--adam` picks torch.optim.Adam's implementation: `default` (what `Adam(params)` does on
CPU: the per-parameter loop), `foreach` or `fused`. Polyak averaging uses
`torch._foreach_lerp_` (one call per network).
"""

import argparse
import math
import os
import statistics
import sys
import time
import warnings

# One thread, before torch starts its pools.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

# The PyPI wheel warns at import when NumPy is absent; nothing here needs NumPy.
warnings.filterwarnings("ignore", message="Failed to initialize NumPy")
try:
    import torch
    import torch.nn.functional as F
    from torch import nn
except ImportError:
    sys.exit("bench/sac_update_torch.py needs PyTorch: pip install torch")

OBS, ACT = 4, 2
LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0
GAMMA, TAU, LR = 0.98, 0.005, 1e-3
HALF_LN_2PI = 0.5 * math.log(2 * math.pi)
LN2 = math.log(2.0)


def mlp(sizes):
    layers = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:])):
        layers.append(nn.Linear(a, b))
        if i < len(sizes) - 2:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


def macs(sizes, batch, passes):
    """Multiply-adds of network passes, as counted in crates/agents/benches/sac_update.rs:
    F = forward, Bw = backward for the weights (no input gradient), Bx = input gradient
    only."""
    layer = [batch * a * b for a, b in zip(sizes[:-1], sizes[1:])]
    per = {"F": sum(layer), "Bw": 2 * sum(layer) - layer[0], "Bx": sum(layer)}
    return sum(per[p] for p in passes)


def flop_per_update(form, h, batch):
    actor, critic, value = [OBS, h, h, 2 * ACT], [OBS + ACT, h, h, 1], [OBS, h, h, 1]
    if form == "modern":
        m = macs(actor, batch, ["F", "F", "Bw"])
        m += 2 * macs(critic, batch, ["F", "F", "Bw", "F", "Bx"])
    else:
        m = macs(actor, batch, ["F", "Bw"])
        m += 2 * macs(critic, batch, ["F", "Bx", "F", "Bw"])
        m += macs(value, batch, ["F", "Bw", "F"])
    return 2 * m


def make_adam(params, kind):
    if kind == "default":
        return torch.optim.Adam(params, lr=LR)
    if kind == "foreach":
        return torch.optim.Adam(params, lr=LR, foreach=True)
    return torch.optim.Adam(params, lr=LR, fused=True)


class Sac:
    def __init__(self, form, h, adam):
        self.form = form
        self.actor = mlp([OBS, h, h, 2 * ACT])
        self.q = [mlp([OBS + ACT, h, h, 1]) for _ in range(2)]
        self.actor_opt = make_adam(self.actor.parameters(), adam)
        self.q_params = [p for q in self.q for p in q.parameters()]
        self.q_opt = make_adam(self.q_params, adam)
        self.log_alpha = torch.zeros(1, requires_grad=True)
        self.alpha_opt = make_adam([self.log_alpha], adam)
        self.target_entropy = -float(ACT)
        if form == "modern":
            self.q_targ = [mlp([OBS + ACT, h, h, 1]) for _ in range(2)]
            for t, q in zip(self.q_targ, self.q):
                t.load_state_dict(q.state_dict())
            self.targ_params = [p for t in self.q_targ for p in t.parameters()]
            self.online_params = self.q_params
        else:
            self.v = mlp([OBS, h, h, 1])
            self.v_targ = mlp([OBS, h, h, 1])
            self.v_targ.load_state_dict(self.v.state_dict())
            self.v_opt = make_adam(self.v.parameters(), adam)
            self.targ_params = list(self.v_targ.parameters())
            self.online_params = list(self.v.parameters())
        for p in self.targ_params:
            p.requires_grad_(False)

    def sample(self, obs):
        mean, log_std = self.actor(obs).chunk(2, dim=1)
        log_std = log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)
        eps = torch.randn_like(mean)
        u = mean + log_std.exp() * eps
        a = torch.tanh(u)
        log_one_minus_tanh_sq = 2.0 * (LN2 - u - F.softplus(-2.0 * u))
        logp = (-0.5 * eps * eps - log_std - HALF_LN_2PI - log_one_minus_tanh_sq).sum(1)
        return a, logp

    def min_q(self, nets, obs, act):
        x = torch.cat([obs, act], dim=1)
        return torch.min(nets[0](x), nets[1](x)).squeeze(1)

    def freeze_critics(self, frozen):
        for p in self.q_params:
            p.requires_grad_(not frozen)

    def step(self, opt, loss):
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()

    def step_alpha(self, logp):
        loss = -(self.log_alpha * (logp.detach() + self.target_entropy)).mean()
        self.step(self.alpha_opt, loss)

    def critic_loss(self, b, y):
        x = torch.cat([b["obs"], b["action"]], dim=1)
        return sum(0.5 * F.mse_loss(q(x).squeeze(1), y) for q in self.q)

    def polyak(self):
        with torch.no_grad():
            torch._foreach_lerp_(self.targ_params, self.online_params, TAU)

    def update(self, b):
        alpha = self.log_alpha.detach().exp()
        if self.form == "modern":
            with torch.no_grad():
                a2, logp2 = self.sample(b["next_obs"])
                soft = self.min_q(self.q_targ, b["next_obs"], a2) - alpha * logp2
                y = b["reward"] + GAMMA * (1.0 - b["terminated"]) * soft
            a, logp = self.sample(b["obs"])
            self.step_alpha(logp)
            self.step(self.q_opt, self.critic_loss(b, y))
            self.freeze_critics(True)
            actor_loss = (alpha * logp - self.min_q(self.q, b["obs"], a)).mean()
            self.step(self.actor_opt, actor_loss)
            self.freeze_critics(False)
        else:
            a, logp = self.sample(b["obs"])
            self.freeze_critics(True)
            q_pi = self.min_q(self.q, b["obs"], a)
            actor_loss = (alpha * logp - q_pi).mean()
            self.step(self.actor_opt, actor_loss)
            self.freeze_critics(False)
            v_target = (q_pi - alpha * logp).detach()
            v_loss = 0.5 * F.mse_loss(self.v(b["obs"]).squeeze(1), v_target)
            self.step(self.v_opt, v_loss)
            with torch.no_grad():
                y = b["reward"] + GAMMA * (1.0 - b["terminated"]) * self.v_targ(
                    b["next_obs"]
                ).squeeze(1)
            self.step(self.q_opt, self.critic_loss(b, y))
            self.step_alpha(logp)
        self.polyak()
        return actor_loss


def batch(n, gen):
    def u(*shape):
        return torch.rand(*shape, generator=gen) * 2.0 - 1.0

    i = torch.arange(n)
    return {
        "obs": u(n, OBS),
        "next_obs": u(n, OBS),
        "action": u(n, ACT),
        "reward": torch.where(i % 10 == 0, 10.0, -1.0),
        "terminated": (i % 10 == 0).float(),
    }


def time_config(form, h, n, args):
    torch.manual_seed(0)
    b = batch(n, torch.Generator().manual_seed(42))
    agent = Sac(form, h, args.adam)
    t0 = time.perf_counter()
    warm = 0
    while warm < args.warmup or time.perf_counter() - t0 < args.warmup_seconds:
        loss = agent.update(b)
        warm += 1
    if not torch.isfinite(loss):
        sys.exit(f"{form} h{h} b{n}: the update diverged")
    per = (time.perf_counter() - t0) / warm
    count = max(5, int(args.seconds / per))
    wall, cpu = [], []
    for _ in range(args.repeats):
        t, c = time.perf_counter(), time.process_time()
        for _ in range(count):
            agent.update(b)
        wall.append(count / (time.perf_counter() - t))
        cpu.append(count / (time.process_time() - c))
    return statistics.median(wall), statistics.median(cpu)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--form", choices=["modern", "paper", "both"], default="both")
    ap.add_argument("--hidden", type=int, nargs="+", default=[64, 128, 256])
    ap.add_argument("--batch", type=int, nargs="+", default=[64, 256])
    ap.add_argument("--adam", choices=["default", "foreach", "fused"], default="default")
    ap.add_argument("--seconds", type=float, default=2.0, help="per timed repeat")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--warmup", type=int, default=50, help="updates before timing")
    ap.add_argument("--warmup-seconds", type=float, default=1.0)
    args = ap.parse_args()

    torch.set_num_threads(1)
    torch.set_num_interop_threads(1)
    forms = ["modern", "paper"] if args.form == "both" else [args.form]
    print(
        f"PyTorch {torch.__version__}, {torch.get_num_threads()} thread, Adam {args.adam}: "
        f"median of {args.repeats} x ~{args.seconds:g} s, in process CPU time "
        "(upd/s wall: in wall time)"
    )
    print(
        f"{'algo':<11} {'hidden':>6} {'batch':>5} {'upd/s wall':>10} {'upd/s':>10} "
        f"{'us/update':>10} {'MFLOP/upd':>10} {'GFLOP/s':>8}"
    )
    for n in args.batch:
        for h in args.hidden:
            for form in forms:
                wall, rate = time_config(form, h, n, args)
                flop = flop_per_update(form, h, n)
                print(
                    f"{'sac_' + form:<11} {h:>6} {n:>5} {wall:>10.0f} {rate:>10.0f} "
                    f"{1e6 / rate:>10.1f} {flop / 1e6:>10.2f} {flop * rate / 1e9:>8.1f}",
                    flush=True,
                )


if __name__ == "__main__":
    main()
