#!/usr/bin/env python3
"""Steps per second of rlpath's Python environments against gymnasium's SyncVectorEnv
over a pure-Python PathWorld (issue 17's targets: the vector env >= 20 M steps/s on one
core at 4,096 environments, the single gymnasium.Env >= 200 k steps/s).

    pip install ./python            # the package, built in release
    python3 bench/python_env.py [--envs 4096] [--seconds 3]

Each figure is the best of three timed runs (random actions drawn beforehand), one after
the other on one thread; run it with nothing else on the machine. The pure-Python world
follows the same rules (clipped actions, the swept segment test against the grown
rectangles, blocked moves stay put, +10/-10/-1, 100 steps) with NumPy scalars nowhere in
its step, the fastest form such code takes.
"""

import argparse
import os
import sys
import time

import numpy as np
import gymnasium
from gymnasium import spaces

HERE = os.path.dirname(os.path.abspath(__file__))
MAP1 = os.path.join(HERE, "..", "maps", "map1.toml")


class PyPathWorld(gymnasium.Env):
    """map1's PathWorld in plain Python (position observation)."""

    def __init__(self):
        import tomllib

        with open(MAP1, "rb") as f:
            m = tomllib.load(f)
        self.w, self.h = m["width"], m["height"]
        r = m.get("robot_radius", 0.25)
        self.rects = [(o["min"][0] - r, o["min"][1] - r, o["max"][0] + r, o["max"][1] + r)
                      for o in m["obstacles"]]
        self.r = r
        self.start, self.goal = tuple(m["start"]), tuple(m["goal"])
        self.tol = m.get("goal_tolerance", 0.5)
        self.observation_space = spaces.Box(-1, 1, (4,), np.float32)
        self.action_space = spaces.Box(-1, 1, (2,), np.float32)

    def _obs(self):
        w, h = self.w, self.h
        return np.array([2 * self.x / w - 1, 2 * self.y / h - 1,
                         2 * self.goal[0] / w - 1, 2 * self.goal[1] / h - 1], np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x, self.y = self.start
        self.t = 0
        return self._obs(), {}

    def _free(self, x0, y0, x1, y1):
        r = self.r
        if not (r <= x1 <= self.w - r and r <= y1 <= self.h - r):
            return False
        dx, dy = x1 - x0, y1 - y0
        for (a, b, c, d) in self.rects:  # Liang-Barsky against each grown rectangle
            t0, t1 = 0.0, 1.0
            hit = True
            for p, q in ((-dx, x0 - a), (dx, c - x0), (-dy, y0 - b), (dy, d - y0)):
                if p == 0:
                    if q < 0:
                        hit = False
                        break
                else:
                    t = q / p
                    if p < 0:
                        if t > t1:
                            hit = False
                            break
                        t0 = max(t0, t)
                    else:
                        if t < t0:
                            hit = False
                            break
                        t1 = min(t1, t)
            if hit and t0 <= t1:
                return False
        return True

    def step(self, action):
        ax = min(1.0, max(-1.0, float(action[0])))
        ay = min(1.0, max(-1.0, float(action[1])))
        nx, ny = self.x + ax, self.y + ay
        collided = not self._free(self.x, self.y, nx, ny)
        if not collided:
            self.x, self.y = nx, ny
        self.t += 1
        dx, dy = self.x - self.goal[0], self.y - self.goal[1]
        reached = dx * dx + dy * dy <= self.tol * self.tol
        reward = 10.0 if reached else (-10.0 if collided else -1.0)
        return self._obs(), reward, reached, (not reached) and self.t >= 100, {}


def best_of(fn, runs=3):
    return max(fn() for _ in range(runs))


def time_single(make, seconds, actions):
    def run():
        env = make()
        env.reset(seed=0)
        n, k = 0, len(actions)
        t0 = time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            for i in range(2000):
                _, _, te, tr, _ = env.step(actions[(n + i) % k])
                if te or tr:
                    env.reset()
            n += 2000
        return n / (time.perf_counter() - t0)
    return best_of(run)


def time_vec(env, seconds, actions):
    def run():
        env.reset(seed=0)
        n, k = 0, len(actions)
        t0 = time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            env.step(actions[n % k])
            n += 1
        return n * env.num_envs / (time.perf_counter() - t0)
    return best_of(run)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--envs", type=int, default=4096)
    ap.add_argument("--seconds", type=float, default=3.0)
    args = ap.parse_args()
    import rlpath

    rng = np.random.default_rng(0)
    single_actions = [a for a in rng.uniform(-1, 1, (4096, 2)).astype(np.float32)]
    n = args.envs
    vec_actions = [rng.uniform(-1, 1, (n, 2)).astype(np.float32) for _ in range(16)]
    rows = []
    rows.append(("rlpath.PathWorldEnv (Dict observation)", 1,
                 time_single(lambda: rlpath.PathWorldEnv(MAP1), args.seconds, single_actions)))
    rows.append(("rlpath.PathWorldEnv (goal_conditioned=False)", 1,
                 time_single(lambda: rlpath.PathWorldEnv(MAP1, goal_conditioned=False), args.seconds, single_actions)))
    rows.append(("rlpath.PathWorldEnv, position observation", 1,
                 time_single(lambda: rlpath.PathWorldEnv(MAP1, config={"observation.kind": "position"}), args.seconds, single_actions)))
    rows.append(("pure-Python PathWorld (gymnasium.Env)", 1,
                 time_single(PyPathWorld, args.seconds, single_actions)))
    v = rlpath.PathWorldVecEnv(n, map=MAP1, config={"observation.kind": "position"})
    rows.append((f"rlpath.PathWorldVecEnv, position observation ({v.engine})", n,
                 time_vec(v, args.seconds, vec_actions)))
    v = rlpath.PathWorldVecEnv(n, map=MAP1)
    rows.append((f"rlpath.PathWorldVecEnv, default observation ({v.engine})", n,
                 time_vec(v, args.seconds, vec_actions)))
    m = min(n, 64)
    sync = gymnasium.vector.SyncVectorEnv([PyPathWorld] * m,
                                          autoreset_mode=gymnasium.vector.AutoresetMode.SAME_STEP)
    rows.append((f"gymnasium SyncVectorEnv over the pure-Python world", m,
                 time_vec(sync, args.seconds, [a[:m] for a in vec_actions])))
    print(f"| environment | instances | steps/s |\n|---|---|---|")
    for name, k, sps in rows:
        print(f"| {name} | {k} | {sps:,.0f} |")


if __name__ == "__main__":
    sys.exit(main())
