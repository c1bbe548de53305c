#!/usr/bin/env python3
"""The navigator and the baselines among moving obstacles, by mover speed (issue 16).

    cargo build --release -p rlpath
    python3 bench/movers.py [--policy policies/navigator-movers] [--count 40] [--out DIR]

Runs `rlpath benchmark` on the test split of the five families with movers at 0.25, 0.5,
0.75 and 1.0 units a step (each family's default [maps.movers] otherwise: 1-3 movers a
map whose courses cross its shortest path), the policy alone, with exact subgoals, with
the shield, both, and the baselines apf-live, astar-replan, orca and exact-follow; then
prints success, collision (of them movers' strikes) and time-out rates and SPL per
method and speed over the five families, as a markdown table.
"""

import argparse
import collections
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
FAMILIES = ["sparse", "clutter", "rooms", "maze", "doors"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rlpath", default=os.path.join(HERE, "..", "target", "release", "rlpath"))
    ap.add_argument("--policy", default=os.path.join(HERE, "..", "policies", "navigator-movers"))
    ap.add_argument("--count", type=int, default=40, help="maps of each family at each speed")
    ap.add_argument("--speeds", default="0.25,0.5,0.75,1.0")
    ap.add_argument("--planners", default="apf-live,astar-replan,orca,exact-follow")
    ap.add_argument("--out", help="the benchmark's directory (tables, figures, report.html)")
    args = ap.parse_args()
    cmd = [args.rlpath, "benchmark", "--json", "--count", str(args.count),
           "--mover-speeds", args.speeds, "--policy", args.policy,
           "--subgoals", "none,exact", "--shield", "also", "--planners", args.planners]
    for f in FAMILIES:
        cmd += ["--suite", f]
    if args.out:
        cmd += ["--out", args.out]
    rows = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    agg = collections.defaultdict(lambda: collections.Counter())
    methods, speeds = [], []
    for r in rows:
        if " speed " not in r["group"]:
            continue
        speed = float(r["group"].rsplit(" speed ", 1)[1])
        if r["method"] not in methods:
            methods.append(r["method"])
        if speed not in speeds:
            speeds.append(speed)
        a, n = agg[(r["method"], speed)], r["episodes"]
        a["n"] += n
        for k in ("success_rate", "collision_rate", "strike_rate", "timeout_rate", "spl"):
            a[k] += r[k] * n
    print("| method | speed | episodes | success | collisions (movers') | time-outs | SPL |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for m in methods:
        for s in sorted(speeds):
            a = agg[(m, s)]
            n = a["n"]
            print(f"| {m} | {s:g} | {n} | {100 * a['success_rate'] / n:.1f} % | "
                  f"{100 * a['collision_rate'] / n:.1f} % ({100 * a['strike_rate'] / n:.1f} %) | "
                  f"{100 * a['timeout_rate'] / n:.1f} % | {a['spl'] / n:.3f} |")


if __name__ == "__main__":
    sys.exit(main())
