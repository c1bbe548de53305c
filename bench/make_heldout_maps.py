#!/usr/bin/env python3
"""Regenerate the held-out maps in bench/maps/ (unseen1.toml ... unseen24.toml).

    python3 bench/make_heldout_maps.py [--rlpath target/release/rlpath] [SEED ...]

Maps no default was tuned on, to test rlpath's defaults on layouts they have never seen
(bench/heldout.py). Each is a 20 x 20 world with 6-9 random axis-aligned rectangles (3-8 by
1-2.5 units, either way round), a random start and goal at least 14 apart, robot radius
0.25, goal tolerance 0.5; a draw is kept once `rlpath check-map` finds it valid (start and
goal free, the goal reachable). Python's `random.Random(seed)` makes it repeatable; seeds
1-24 give the bundled files. Seeds 1-8 were drawn first and the defaults were later chosen
with them in view; seeds 9-16 were drawn on 2026-12-12 at 20:28, after that, and the
target entropy was then chosen with them in view too; seeds 17-24 were drawn at 20:58,
after that (BENCHMARKS.md, "Held-out maps"). Standard library only.
"""

import argparse
import json
import math
import os
import random
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))


def draw(rnd):
    obstacles = []
    for _ in range(rnd.randint(6, 9)):
        if rnd.random() < 0.5:
            w, h = rnd.uniform(3, 8), rnd.uniform(1, 2.5)
        else:
            w, h = rnd.uniform(1, 2.5), rnd.uniform(3, 8)
        x, y = rnd.uniform(0, 20 - w), rnd.uniform(0, 20 - h)
        obstacles.append((round(x, 1), round(y, 1), round(x + w, 1), round(y + h, 1)))
    start = (round(rnd.uniform(0.5, 19.5), 1), round(rnd.uniform(0.5, 19.5), 1))
    goal = (round(rnd.uniform(0.5, 19.5), 1), round(rnd.uniform(0.5, 19.5), 1))
    return obstacles, start, goal


def toml(name, obstacles, start, goal):
    t = (
        f'# Held-out map, drawn by bench/make_heldout_maps.py.\nname = "{name}"\n'
        "width = 20.0\nheight = 20.0\nrobot_radius = 0.25\ngoal_tolerance = 0.5\n"
        f"start = [{start[0]}, {start[1]}]\ngoal = [{goal[0]}, {goal[1]}]\n"
    )
    for o in obstacles:
        t += f"\n[[obstacles]]\nmin = [{o[0]}, {o[1]}]\nmax = [{o[2]}, {o[3]}]\n"
    return t


def make(seed, rlpath, out_dir):
    rnd = random.Random(seed)
    name = f"unseen{seed}"
    path = os.path.join(out_dir, f"{name}.toml")
    while True:
        obstacles, start, goal = draw(rnd)
        if math.dist(start, goal) < 14:
            continue
        with open(path, "w") as f:
            f.write(toml(name, obstacles, start, goal))
        r = subprocess.run([rlpath, "check-map", "--json", path], capture_output=True, text=True)
        info = json.loads(r.stdout)
        if info.get("valid"):
            print(f"{path}: start {start}, goal {goal}, optimal {info['optimal_length']:.3f}")
            return


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rlpath", default=os.path.join(HERE, "..", "target", "release", "rlpath"))
    ap.add_argument("--out", default=os.path.join(HERE, "maps"))
    ap.add_argument("seeds", nargs="*", type=int, default=list(range(1, 25)))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for s in args.seeds:
        make(s, args.rlpath, args.out)


if __name__ == "__main__":
    main()
