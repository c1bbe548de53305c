#!/usr/bin/env python3
"""End-to-end timings of the `rlpath` binary (issue 5, item 4). Standard library only.

Build first (the script runs no cargo):  cargo build --release -p rlpath

    python3 bench/end_to_end.py paper             # paper protocol, her-sac, map1, seed 0
    python3 bench/end_to_end.py solve             # defaults, map1 + map2, seeds 0-4
    python3 bench/end_to_end.py compare           # rlpath compare --preset paper --seeds 5

* `paper`: `rlpath train --algo her-sac --map maps/map1.toml --config
  configs/paper/her-sac.toml` (1000 episodes, 16,020 updates of batch 256, hidden 128);
  prints summary.json's wall_seconds (and the process's own wall time), updates and
  updates per second. Target: under 30 s on one core.
* `solve`: `rlpath train --algo her-sac --map MAP --seed SEED` with rlpath's defaults, then
  the time to solve of each run (bench/time_to_solve.py: the elapsed time at `solved_at`,
  or an estimate with a warning while run directories do not record elapsed time).
  Target: under 10 s on one core, both maps.
* `compare`: `rlpath compare --preset paper --seeds N` into a fresh directory, timed; then
  the sum of its runs' wall_seconds and the ratio wall / sum (2 jobs at a time on the 2
  cores: 50 % is perfect). Target: under 60 %.

Run directories go under `--out` (default: a new directory in /tmp). `--cpu N` pins the
training processes to core N with taskset (`paper`, `solve`); `--rlpath` picks the binary
(default target/release/rlpath, or $RLPATH).
"""

import argparse
import glob
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import time_to_solve  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def rlpath_cmd(args):
    exe = args.rlpath or os.environ.get("RLPATH") or os.path.join(ROOT, "target/release/rlpath")
    if not os.path.isfile(exe):
        sys.exit(f"end_to_end: {exe} not found: cargo build --release -p rlpath")
    cmd = [exe]
    if getattr(args, "cpu", None) is not None:
        cmd = ["taskset", "-c", str(args.cpu)] + cmd
    return cmd


def out_dir(args, what):
    d = args.out or tempfile.mkdtemp(prefix=f"rlpath_bench_{what}_")
    os.makedirs(d, exist_ok=True)
    return d


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run(cmd, **kw):
    """Runs `cmd` in the repository; returns (process, wall seconds, CPU seconds)."""
    c, t = child_cpu(), time.perf_counter()
    p = subprocess.run(cmd, cwd=ROOT, **kw)
    wall, cpu = time.perf_counter() - t, child_cpu() - c
    if p.returncode != 0:
        sys.exit(f"end_to_end: {' '.join(cmd)} exited with {p.returncode}")
    return p, wall, cpu


def train(args, extra, out):
    cmd = rlpath_cmd(args) + ["train", "--json", "--quiet", "--out", out] + extra
    p, wall, cpu = run(cmd, stdout=subprocess.PIPE, text=True)
    return json.loads(p.stdout), wall, cpu


def cmd_paper(args):
    out = out_dir(args, "paper")
    print(f"run directories under {out}")
    print(f"{'algo':<11} {'map':<6} {'seed':>4} {'wall s':>8} {'process s':>9} {'cpu s':>8} "
          f"{'updates':>8} {'updates/s':>9} {'solved_at':>9}")
    for m in args.maps:
        for seed in args.seeds:
            s, wall, cpu = train(
                args,
                ["--algo", args.algo, "--map", f"maps/{m}.toml", "--seed", str(seed),
                 "--config", f"configs/paper/{args.algo}.toml"],
                out,
            )
            solved = "never" if s.get("solved_at") is None else s["solved_at"]
            print(f"{s['algo']:<11} {s['map']:<6} {seed:>4} {s['wall_seconds']:>8.2f} "
                  f"{wall:>9.2f} {cpu:>8.2f} {s['updates']:>8} {s['updates_per_second']:>9.0f} {solved:>9}",
                  flush=True)


def cmd_solve(args):
    out = out_dir(args, "solve")
    print(f"run directories under {out}", flush=True)
    for m in args.maps:
        for seed in args.seeds:
            s, wall, cpu = train(
                args, ["--algo", args.algo, "--map", f"maps/{m}.toml", "--seed", str(seed)], out
            )
            print(f"  {m} seed {seed}: wall {s['wall_seconds']:.2f} s, cpu {cpu:.2f} s "
                  f"({100 * cpu / max(wall, 1e-9):.0f} % of a core), solved_at "
                  f"{s.get('solved_at')}", flush=True)
    sys.argv = ["time_to_solve.py", out]
    time_to_solve.main()


def cmd_compare(args):
    out = args.out or os.path.join(tempfile.gettempdir(), "rlpath_bench_compare")
    if os.path.exists(out):
        if not args.fresh:
            sys.exit(f"end_to_end: {out} exists (compare would resume it): pass --fresh to "
                     "delete it first, or another --out")
        shutil.rmtree(out)
    cmd = rlpath_cmd(args) + ["compare", "--preset", "paper", "--seeds", str(args.compare_seeds),
                              "--out", out, "--json"]
    if args.jobs:
        cmd += ["--jobs", str(args.jobs)]
    print(" ".join(cmd), flush=True)
    _, wall, cpu = run(cmd, stdout=subprocess.DEVNULL)
    runs = []
    for f in sorted(glob.glob(os.path.join(out, "runs", "*", "summary.json"))):
        with open(f) as fh:
            runs.append(json.load(fh)["wall_seconds"])
    total = sum(runs)
    print(f"compare wall {wall:.1f} s; {len(runs)} runs, their wall_seconds sum to {total:.1f} s "
          f"(mean {total / max(1, len(runs)):.1f} s); wall / sum = {100 * wall / total:.1f} %; "
          f"CPU {cpu:.1f} s ({cpu / wall:.2f} cores busy on average)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("what", choices=["paper", "solve", "compare"])
    ap.add_argument("--rlpath", help="the rlpath binary (default target/release/rlpath)")
    ap.add_argument("--out", help="where the runs go (default: a new temporary directory)")
    ap.add_argument("--algo", default="her-sac")
    ap.add_argument("--maps", nargs="+", help="paper: map1; solve: map1 map2")
    ap.add_argument("--seeds", type=int, nargs="+", help="paper: 0; solve: 0 1 2 3 4")
    ap.add_argument("--cpu", type=int, help="pin the training process to this core (taskset)")
    ap.add_argument("--compare-seeds", type=int, default=5)
    ap.add_argument("--jobs", type=int, help="compare --jobs (default: rlpath's, the cores)")
    ap.add_argument("--fresh", action="store_true", help="compare: delete --out first")
    args = ap.parse_args()
    if args.what == "paper":
        args.maps = args.maps or ["map1"]
        args.seeds = args.seeds if args.seeds is not None else [0]
        cmd_paper(args)
    elif args.what == "solve":
        args.maps = args.maps or ["map1", "map2"]
        args.seeds = args.seeds if args.seeds is not None else [0, 1, 2, 3, 4]
        cmd_solve(args)
    else:
        cmd_compare(args)


if __name__ == "__main__":
    main()
