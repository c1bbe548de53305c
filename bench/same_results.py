#!/usr/bin/env python3
"""Proof that a restructuring changed no result (issue 13). Standard library only.

Trains a fixed matrix of runs with one `rlpath` binary and writes a digest of what they
produced; two digests (two binaries, two commits) must then be identical.

    python3 bench/same_results.py record --rlpath BIN --out DIR     # DIR/digests.json
    python3 bench/same_results.py diff A/digests.json B/digests.json
    python3 bench/same_results.py check --base REV [--jobs 2]

`check` builds REV (a commit, e.g. the one before a refactoring) in a temporary git worktree
with its own target directory, builds the working tree, records both and diffs them: exit 0
when every required file is byte-identical (tensors bit-identical), 1 otherwise.

The matrix: `rlpath train` for her-sac, sac-v1, td3 and her-ddpg on maps/map1.toml and
maps/map2.toml, seeds 0 and 1, once with rlpath's defaults and once with configs/paper/ALGO.toml
(32 runs), and one small `rlpath compare` (her-sac and td3 on both maps, one seed, 120 episodes,
the exact, astar and rrt-star planners).

Required to be identical: each run's episodes.csv and evals.csv (bytes), every tensor of its
checkpoint.safetensors (name, dtype, shape and data; the header's metadata may change), and the
compare's table.csv but for its two timing columns (`wall_seconds`, `planning_ms`: wall times
differ from one run to the next), which are blanked before digesting. Also digested and reported,
but not required (their format may change on purpose): config.toml, summary.json without its
timing fields, state.bin, the checkpoint's metadata. Digests are machine-specific: the matrix kernels dispatch on the CPU's features, so
compare two binaries on the same machine.
"""

import argparse
import concurrent.futures
import csv
import hashlib
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ALGOS = ["her-sac", "sac-v1", "td3", "her-ddpg"]
MAPS = ["map1", "map2"]
SEEDS = [0, 1]
CONFIGS = ["default", "paper"]
PARTS = ["runs", "compare"]
TIMING_FIELDS = {"wall_seconds", "updates_per_second", "seconds_to_solve", "rlpath_version"}


def sha(data):
    return hashlib.sha256(data).hexdigest()


def file_sha(path):
    with open(path, "rb") as f:
        return sha(f.read())


def safetensors_digest(path):
    """Per-tensor digests and the metadata of a safetensors file (format: u64 LE header length,
    JSON header, data)."""
    with open(path, "rb") as f:
        raw = f.read()
    (n,) = struct.unpack("<Q", raw[:8])
    header = json.loads(raw[8 : 8 + n])
    data = raw[8 + n :]
    tensors = {}
    for name, info in sorted(header.items()):
        if name == "__metadata__":
            continue
        start, end = info["data_offsets"]
        tensors[name] = {
            "dtype": info["dtype"],
            "shape": info["shape"],
            "sha256": sha(data[start:end]),
        }
    return tensors, header.get("__metadata__", {})


def run_digest(run_dir):
    d = {"required": {}, "informative": {}}
    for name in ["episodes.csv", "evals.csv"]:
        d["required"][name] = file_sha(os.path.join(run_dir, name))
    tensors, meta = safetensors_digest(os.path.join(run_dir, "checkpoint.safetensors"))
    for name, t in tensors.items():
        d["required"][f"checkpoint.safetensors:{name}"] = t
    d["informative"]["checkpoint metadata"] = sha(json.dumps(meta, sort_keys=True).encode())
    for name in ["config.toml", "state.bin"]:
        p = os.path.join(run_dir, name)
        if os.path.exists(p):
            d["informative"][name] = file_sha(p)
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    for k in TIMING_FIELDS:
        summary.pop(k, None)
    d["informative"]["summary.json (no timings)"] = sha(json.dumps(summary, sort_keys=True).encode())
    return d


def only_subdir(path):
    subs = [s for s in os.listdir(path) if os.path.isdir(os.path.join(path, s))]
    if len(subs) != 1:
        sys.exit(f"same_results: expected one run directory in {path}, found {subs}")
    return os.path.join(path, subs[0])


def train_one(exe, out, algo, map_name, seed, config):
    key = f"{config}/{map_name}/{algo}/{seed}"
    dest = os.path.join(out, "runs", config, map_name, algo, str(seed))
    shutil.rmtree(dest, ignore_errors=True)
    os.makedirs(dest)
    cmd = [exe, "train", "--algo", algo, "--map", os.path.join(ROOT, "maps", f"{map_name}.toml"),
           "--seed", str(seed), "--out", dest]
    if config == "paper":
        cmd += ["--config", os.path.join(ROOT, "configs", "paper", f"{algo}.toml")]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit(f"same_results: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    return key, run_digest(only_subdir(dest))


TIMING_COLUMNS = {"wall_seconds", "planning_ms"}


def untimed_table(path):
    """table.csv with its timing columns blanked."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    drop = [i for i, name in enumerate(rows[0]) if name in TIMING_COLUMNS]
    for row in rows[1:]:
        for i in drop:
            row[i] = ""
    return "\n".join(",".join(r) for r in rows) + "\n"


def compare_one(exe, out):
    dest = os.path.join(out, "compare")
    shutil.rmtree(dest, ignore_errors=True)
    cmd = [exe, "compare", "--algos", "her-sac,td3",
           "--maps", ",".join(os.path.join(ROOT, "maps", f"{m}.toml") for m in MAPS),
           "--seeds", "1", "--episodes", "120", "--planners", "exact,astar,rrt-star",
           "--jobs", "2", "--out", dest]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit(f"same_results: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    table = untimed_table(os.path.join(dest, "table.csv"))
    with open(os.path.join(dest, "table.untimed.csv"), "w") as f:
        f.write(table)
    return {"required": {"table.csv (timing columns blanked)": sha(table.encode())},
            "informative": {}}


def record(exe, out, jobs, parts):
    exe = os.path.abspath(exe)
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "digests.json")
    digests = {}
    if os.path.exists(path):
        with open(path) as f:
            digests = json.load(f)
    if "runs" in parts:
        grid = [(a, m, s, c) for c in CONFIGS for m in MAPS for a in ALGOS for s in SEEDS]
        with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
            futures = [pool.submit(train_one, exe, out, *g) for g in grid]
            for i, fut in enumerate(concurrent.futures.as_completed(futures), 1):
                key, d = fut.result()
                digests[key] = d
                print(f"  [{i}/{len(grid)}] {key}", file=sys.stderr)
    if "compare" in parts:
        digests["compare"] = compare_one(exe, out)
        print("  compare", file=sys.stderr)
    with open(path + ".tmp", "w") as f:
        json.dump(dict(sorted(digests.items())), f, indent=1, sort_keys=True)
    os.replace(path + ".tmp", path)
    print(path)
    return path


def diff(a_path, b_path):
    with open(a_path) as f:
        a = json.load(f)
    with open(b_path) as f:
        b = json.load(f)
    failures, notes, checked = [], [], 0
    for key in sorted(set(a) | set(b)):
        if key not in a or key not in b:
            failures.append(f"{key}: only in {'the first' if key in a else 'the second'}")
            continue
        for part, bucket in [("required", failures), ("informative", notes)]:
            ra, rb = a[key][part], b[key][part]
            for name in sorted(set(ra) | set(rb)):
                if part == "required":
                    checked += 1
                if ra.get(name) != rb.get(name):
                    bucket.append(f"{key}: {name} differs")
    for n in notes:
        print(f"note (not required): {n}")
    for f_ in failures:
        print(f"DIFFERS: {f_}")
    print(f"{checked} required digests compared, {len(failures)} differ; "
          f"{len(notes)} informative differences")
    return 0 if not failures else 1


def build(tree, target_dir):
    env = dict(os.environ, CARGO_TARGET_DIR=target_dir)
    subprocess.run(["cargo", "build", "--release", "--locked", "-p", "rlpath"], cwd=tree, env=env,
                   check=True)
    return os.path.join(target_dir, "release", "rlpath")


def check(base, jobs, keep):
    work = tempfile.mkdtemp(prefix="rlpath_same_results_")
    tree = os.path.join(work, "base-tree")
    subprocess.run(["git", "worktree", "add", "--detach", tree, base], cwd=ROOT, check=True)
    try:
        base_exe = build(tree, os.path.join(work, "base-target"))
        head_exe = build(ROOT, os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")))
        a = record(base_exe, os.path.join(work, "base"), jobs, PARTS)
        b = record(head_exe, os.path.join(work, "head"), jobs, PARTS)
        return diff(a, b)
    finally:
        subprocess.run(["git", "worktree", "remove", "--force", tree], cwd=ROOT)
        if not keep:
            shutil.rmtree(work, ignore_errors=True)
        else:
            print(f"kept {work}")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record", help="train the matrix with one binary and write digests.json")
    r.add_argument("--rlpath", default=os.path.join(ROOT, "target/release/rlpath"))
    r.add_argument("--out", required=True)
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("--parts", default=",".join(PARTS),
                   help="what to record: runs, compare or both (added to an existing digests.json)")
    d = sub.add_parser("diff", help="compare two digests.json")
    d.add_argument("a")
    d.add_argument("b")
    c = sub.add_parser("check", help="build REV and the working tree, record both, diff")
    c.add_argument("--base", required=True)
    c.add_argument("--jobs", type=int, default=2)
    c.add_argument("--keep", action="store_true", help="keep the run directories")
    args = p.parse_args()
    if args.cmd == "record":
        record(args.rlpath, args.out, args.jobs, args.parts.split(","))
    elif args.cmd == "diff":
        sys.exit(diff(args.a, args.b))
    else:
        sys.exit(check(args.base, args.jobs, args.keep))


if __name__ == "__main__":
    main()
