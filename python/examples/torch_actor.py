"""A checkpoint's actor in PyTorch: the same network, the same actions.

    python python/examples/torch_actor.py [RUN_OR_POLICY_DIR]   # default: the bundled navigator

rlpath's SAC actor is an MLP (ReLU between layers) whose last layer gives the mean and
log-std of a tanh-squashed Gaussian; the greedy action is tanh(mean) * max_action. Its
tensors are named as PyTorch's nn.Sequential names them ("actor.0.weight", ...), so
they load into one directly. A run trained with `sac.policy_average` below 1 acts greedily
with an averaged copy of the actor ("actor_average.*"), which is the one taken then.
"""

import sys

import numpy as np
import torch

import rlpath


def greedy_prefix(policy: rlpath.Policy) -> str:
    """The network of the greedy action: the averaged actor when the run kept one."""
    return "actor_average." if policy.tensors("actor_average.") else "actor."


def torch_actor(policy: rlpath.Policy) -> torch.nn.Sequential:
    prefix = greedy_prefix(policy)
    tensors = dict(policy.tensors(prefix))
    layers = sorted({int(n.split(".")[1]) for n in tensors})
    modules = []
    for k, i in enumerate(layers):
        w = tensors[f"{prefix}{i}.weight"]
        modules.append(torch.nn.Linear(w.shape[1], w.shape[0]))
        if k + 1 < len(layers):
            modules.append(torch.nn.ReLU())
    net = torch.nn.Sequential(*modules)
    state = {n[len(prefix):]: torch.from_numpy(np.ascontiguousarray(t)) for n, t in tensors.items()}
    net.load_state_dict(state)
    return net


def main() -> int:
    policy = rlpath.Policy.load(sys.argv[1]) if len(sys.argv) > 1 else rlpath.Policy.navigator()
    net = torch_actor(policy)
    if net[0].in_features != policy.obs_dim:
        print(f"the actor sees {net[0].in_features} of the {policy.obs_dim} inputs (Fourier "
              "features for the critics only): select its columns before the network")
        return 1
    obs = np.random.default_rng(0).uniform(-1, 1, (256, policy.obs_dim)).astype(np.float32)
    with torch.no_grad():
        out = net(torch.from_numpy(obs)).numpy()
    torch_act = np.tanh(out[:, :2]) * policy.max_action
    rust_act = policy.act(obs)
    diff = float(np.abs(torch_act - rust_act).max())
    print(f"{policy!r}: largest difference between PyTorch and rlpath on 256 inputs: {diff:.2e}")
    return 0 if diff < 1e-4 else 1


if __name__ == "__main__":
    sys.exit(main())
