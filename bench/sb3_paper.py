#!/usr/bin/env python3
"""The paper's protocol in Stable-Baselines3, timed beside `rlpath train` (issue 18).

    target/full-venv/bin/python bench/sb3_paper.py --threads 1
    target/full-venv/bin/python bench/sb3_paper.py --threads 2

(`bash python/scripts/full_check.sh` makes target/full-venv with rlpath, Stable-Baselines3
and PyTorch; any environment with those three works.)

The run `rlpath train --algo her-sac --map maps/map1.toml --config
configs/paper/her-sac.toml` makes, in SB3's terms: SAC with `HerReplayBuffer` ('future',
k = 4), two hidden layers of 128, Adam at 1e-3 for actor, critics and temperature, gamma
0.98, tau 0.005, the temperature learned from 1.0 towards -|A|, batch 256; 1000 episodes
of at most 100 steps on rlpath's own environment with the paper's settings (the same TOML
file: `rlpath.PathWorldEnv(map, config=FILE)`, position observations as a goal `Dict`);
20 gradient steps after each episode once 200 episodes are stored (16,020 in all, as
rlpath's `summary.json` counts them). SB3 has no "start after N episodes", so the learner's
`learning_starts` is held past the horizon until the 200th episode ends (a callback), and
training stops at the 1000th episode (`StopTrainingOnMaxEpisodes`).

What rlpath's run does and this one does not: a greedy evaluation episode every 10
episodes and checkpoints every 100 (rlpath's time includes them). `torch.set_num_threads`
is `--threads`. Prints the wall time, the updates made and the episodes, and `--json`
writes them.
"""

import argparse
import json
import os
import sys
import time


def main() -> int:
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=1, help="torch.set_num_threads")
    ap.add_argument("--map", default=os.path.join(root, "maps", "map1.toml"))
    ap.add_argument("--config", default=os.path.join(root, "configs", "paper", "her-sac.toml"))
    ap.add_argument("--episodes", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", help="write the figures to this file")
    args = ap.parse_args()

    import torch
    from stable_baselines3 import SAC, HerReplayBuffer
    from stable_baselines3.common.callbacks import BaseCallback, CallbackList, StopTrainingOnMaxEpisodes

    import rlpath

    torch.set_num_threads(args.threads)
    env = rlpath.PathWorldEnv(args.map, config=args.config)
    start_after = 200
    never = 10**12

    class StartAfterEpisodes(BaseCallback):
        """Lets SB3 train only once `start_after` episodes have ended (rlpath's
        `minimal_episodes`)."""

        def __init__(self) -> None:
            super().__init__()
            self.episodes = 0

        def _on_step(self) -> bool:
            self.episodes += int(sum(self.locals["dones"]))
            if self.episodes >= start_after and self.model.learning_starts == never:
                self.model.learning_starts = 0
            return True

    model = SAC(
        "MultiInputPolicy",
        env,
        learning_rate=1e-3,
        buffer_size=1_000_000,
        learning_starts=never,
        batch_size=256,
        tau=0.005,
        gamma=0.98,
        train_freq=(1, "episode"),
        gradient_steps=20,
        ent_coef="auto_1.0",
        target_entropy="auto",
        replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs={"n_sampled_goal": 4, "goal_selection_strategy": "future"},
        policy_kwargs={"net_arch": [128, 128]},
        seed=args.seed,
        device="cpu",
        verbose=0,
    )
    callbacks = CallbackList([StartAfterEpisodes(), StopTrainingOnMaxEpisodes(args.episodes)])
    t0 = time.perf_counter()
    model.learn(total_timesteps=args.episodes * env.step_limit + 1, callback=callbacks)
    wall = time.perf_counter() - t0
    out = {
        "threads": args.threads,
        "wall_seconds": round(wall, 2),
        "updates": int(model._n_updates),
        "episodes": int(callbacks.callbacks[0].episodes),
        "timesteps": int(model.num_timesteps),
        "stable_baselines3": __import__("stable_baselines3").__version__,
        "torch": torch.__version__,
    }
    print(json.dumps(out))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
