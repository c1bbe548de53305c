#!/usr/bin/env python3
"""Time to solve: wall seconds from the start of a run until its `solved_at` evaluation.

    python3 bench/time_to_solve.py RUN_DIR_OR_RESULTS_DIR [...] [--json]

Each argument is a run directory (it holds summary.json) or a directory searched
recursively for run directories (a `rlpath compare` results directory, a `--out` of
several runs). Standard library only.

`solved_at` (summary.json) is the episode after which the first evaluation ran from which
every later evaluation succeeded; the time to solve is the run's elapsed wall time at that
episode. It is read, in this order of preference, from:

1. evals.csv, column `elapsed_seconds`, the row of episode `solved_at` (elapsed time when
   that evaluation finished);
2. metrics.jsonl, the record of episode `solved_at` with key `eval/elapsed_seconds`, then
   `train/elapsed_seconds` or `elapsed_seconds`;
3. episodes.csv, column `elapsed_seconds`, the row of episode `solved_at`.

Run directories written before those fields existed have none of them; then the time is
estimated as `wall_seconds * solved_at / episodes` and a warning says so (the estimate is
high when updates start late, since the first episodes are cheap).

Columns: run directory, algorithm, map, seed, solved_at, episodes, wall seconds of the
whole run, time to solve in seconds ("-" when never solved), and where it came from.
"""

import argparse
import csv
import json
import os
import sys

KEYS = ("eval/elapsed_seconds", "train/elapsed_seconds", "elapsed_seconds")


def run_dirs(paths):
    for p in paths:
        if os.path.isfile(os.path.join(p, "summary.json")):
            yield p
            continue
        if not os.path.isdir(p):
            sys.exit(f"time_to_solve: {p}: no such directory")
        found = False
        for root, dirs, files in os.walk(p):
            dirs.sort()
            if "summary.json" in files:
                found = True
                dirs[:] = []  # a run directory holds no further runs
                yield root
        if not found:
            sys.exit(f"time_to_solve: {p}: no run directory (summary.json) inside")


def csv_elapsed(path, episode):
    if not os.path.isfile(path):
        return None
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if "elapsed_seconds" not in row:
                return None
            if int(row["episode"]) == episode and row["elapsed_seconds"] not in ("", None):
                return float(row["elapsed_seconds"])
    return None


def jsonl_elapsed(path, episode):
    if not os.path.isfile(path):
        return None
    best = {}
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            rec = json.loads(line)
            if rec.get("episode") != episode:
                continue
            for k in KEYS:
                if rec.get(k) is not None:
                    best.setdefault(k, float(rec[k]))
    for k in KEYS:
        if k in best:
            return best[k]
    return None


def time_to_solve(d):
    """(summary, seconds or None, source)."""
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    solved = s.get("solved_at")
    if solved is None:
        return s, None, "never solved"
    for name, fn in (
        ("evals.csv elapsed_seconds", lambda: csv_elapsed(os.path.join(d, "evals.csv"), solved)),
        ("metrics.jsonl elapsed_seconds", lambda: jsonl_elapsed(os.path.join(d, "metrics.jsonl"), solved)),
        ("episodes.csv elapsed_seconds", lambda: csv_elapsed(os.path.join(d, "episodes.csv"), solved)),
    ):
        v = fn()
        if v is not None:
            return s, v, name
    est = s["wall_seconds"] * solved / max(1, s["episodes"])
    print(
        f"warning: {d}: no elapsed_seconds in evals.csv, metrics.jsonl or episodes.csv; "
        f"estimated as wall_seconds * solved_at / episodes = {s['wall_seconds']:.2f} * "
        f"{solved} / {s['episodes']}",
        file=sys.stderr,
    )
    return s, est, "estimate: wall_seconds * solved_at / episodes"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="+", help="run directories or directories of runs")
    ap.add_argument("--json", action="store_true", help="one JSON object per run")
    args = ap.parse_args()
    rows = []
    for d in run_dirs(args.dirs):
        s, t, src = time_to_solve(d)
        rows.append(
            {
                "run": d,
                "algo": s.get("algo"),
                "map": s.get("map"),
                "seed": s.get("seed"),
                "solved_at": s.get("solved_at"),
                "episodes": s.get("episodes"),
                "complete": s.get("complete", True),
                "wall_seconds": s.get("wall_seconds"),
                "time_to_solve_seconds": t,
                "source": src,
            }
        )
    if args.json:
        for r in rows:
            print(json.dumps(r))
        return
    print(
        f"{'run':<48} {'algo':<11} {'map':<6} {'seed':>4} {'solved_at':>9} {'episodes':>8} "
        f"{'wall s':>8} {'solve s':>8}  source"
    )
    for r in rows:
        run = r["run"] if len(r["run"]) <= 48 else "..." + r["run"][-45:]
        t = "-" if r["time_to_solve_seconds"] is None else f"{r['time_to_solve_seconds']:.2f}"
        solved = "never" if r["solved_at"] is None else r["solved_at"]
        print(
            f"{run:<48} {r['algo']:<11} {r['map']:<6} {r['seed']:>4} {solved:>9} "
            f"{r['episodes']:>8} {r['wall_seconds']:>8.2f} {t:>8}  {r['source']}"
        )


if __name__ == "__main__":
    main()
