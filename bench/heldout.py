#!/usr/bin/env python3
"""Train on maps the defaults were not tuned on and tabulate the outcome.

    python3 bench/heldout.py [--maps bench/maps/*.toml] [--seeds 0 1 2] [--jobs 2]
                             [--out /tmp/rlpath-heldout] [--algo her-sac] [-- --set k=v ...]

Runs `rlpath train --algo ALGO --map MAP --seed SEED` (rlpath's defaults unless options
follow `--`) for every map and seed, `--jobs` at a time, and prints a Markdown table:
solved_at, final success, final path against the map's exact optimum, seconds to solve
and wall seconds; then the count of solved runs. Standard library only; needs the release
binary (`cargo build --release`).
"""

import argparse
import glob
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor, as_completed

HERE = os.path.dirname(os.path.abspath(__file__))


def run(rlpath, algo, map_path, seed, out, extra):
    name = os.path.splitext(os.path.basename(map_path))[0]
    run_out = os.path.join(out, name, str(seed))
    os.makedirs(run_out, exist_ok=True)
    cmd = [rlpath, "train", "--algo", algo, "--map", map_path, "--seed", str(seed),
           "--out", run_out, "--quiet", "--json", *extra]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return name, seed, None, r.stderr.strip()
    return name, seed, json.loads(r.stdout), None


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", nargs="+", default=sorted(glob.glob(os.path.join(HERE, "maps", "*.toml"))))
    ap.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--algo", default="her-sac")
    ap.add_argument("--out", default="/tmp/rlpath-heldout")
    ap.add_argument("--rlpath", default=os.path.join(HERE, "..", "target", "release", "rlpath"))
    args = ap.parse_args(argv)
    jobs = [(m, s) for m in args.maps for s in args.seeds]
    results = [None] * len(jobs)
    with ThreadPoolExecutor(args.jobs) as pool:
        futures = {pool.submit(run, args.rlpath, args.algo, m, s, args.out, extra): i
                   for i, (m, s) in enumerate(jobs)}
        for done, f in enumerate(as_completed(futures), 1):
            results[futures[f]] = r = f.result()
            what = "error" if r[2] is None else f"solved_at {r[2]['solved_at']}"
            print(f"[{done}/{len(jobs)}] {r[0]} seed {r[1]}: {what}", file=sys.stderr, flush=True)
    print("| map | seed | solved_at | final_success | path | optimal | path/optimal | seconds to solve | wall s |")
    print("|---|---|---|---|---|---|---|---|---|")
    solved = 0
    for name, seed, s, err in results:
        if s is None:
            print(f"| {name} | {seed} | error: {err} | | | | | | |")
            continue
        ok = s["final_success"]
        solved += s["solved_at"] is not None
        ratio = f"{s['final_path_length'] / s['optimal_path_length']:.3f}" if ok else "-"
        tts = f"{s['seconds_to_solve']:.1f}" if s.get("seconds_to_solve") is not None else "-"
        print(f"| {name} | {seed} | {s['solved_at'] if s['solved_at'] is not None else 'never'} | {ok} | "
              f"{s['final_path_length']:.2f} | {s['optimal_path_length']:.3f} | {ratio} | {tts} | {s['wall_seconds']:.1f} |")
    print(f"\nsolved: {solved} of {len(results)} runs")


if __name__ == "__main__":
    main()
