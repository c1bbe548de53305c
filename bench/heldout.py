#!/usr/bin/env python3
"""Train on maps the defaults were not tuned on and tabulate the outcome.

    python3 bench/heldout.py [--maps bench/maps/*.toml | bench/hard ...] [--seeds 0 1 2] [--jobs 2]
                             [--out /tmp/rlpath-heldout] [--algo her-sac]
                             [--summary-json FILE] [--svg FILE] [-- --set k=v ...]

Runs `rlpath train --algo ALGO --map MAP --seed SEED` (rlpath's defaults unless options
follow `--`) for every map and seed, `--jobs` at a time (each run then with `--threads 1`
unless the options after `--` give `--threads`), and prints a Markdown table: solved_at,
final success, final path against the map's exact optimum, seconds to solve and wall
seconds; then the count of solved runs. `--maps` takes map files and directories (every
*.toml below one, sorted); a map's set is the name of its directory (bench/hard/door/door-1.toml:
set door). A second table gives per set: runs, solved fraction, median solved_at over the
solved runs, median and largest path / optimal over the runs whose final evaluation
succeeded, and how many of those are more than 1.15 x the optimum; then a line over all
runs, the median path of the final path after shortcut smoothing, and the median and
largest path of each run's best evaluated policy (`best.safetensors`: its shortest
successful evaluation; from `evals.csv` for runs of binaries before it was kept).
`--summary-json` writes those figures and every run's row as JSON, `--svg` a figure of them
(three panels of bars, one bar a set: solved fraction, median solved_at, median path /
optimal). `--tabulate` trains nothing and tabulates the runs a previous call left under
`--out`. Standard library only; needs the release binary (`cargo build --release`).
"""

import argparse
import csv
import glob
import json
import os
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor, as_completed
from xml.sax.saxutils import escape

HERE = os.path.dirname(os.path.abspath(__file__))
SLOW = 1.15  # path / optimal above this counts as a poor path


def expand_maps(items):
    """Map files as given; a directory gives every *.toml below it, sorted, but not the
    `family.toml` that `rlpath gen-maps` writes beside its maps (the rule of rlpath's own
    `map_files_in`)."""
    out = []
    for item in items:
        if os.path.isdir(item):
            found = sorted(glob.glob(os.path.join(item, "**", "*.toml"), recursive=True))
            found = [f for f in found if os.path.basename(f) != "family.toml"]
            if not found:
                sys.exit(f"heldout.py: no *.toml below {item}")
            out += found
        else:
            out.append(item)
    return out


def set_of(map_path):
    return os.path.basename(os.path.dirname(os.path.abspath(map_path)))


def run(rlpath, algo, map_path, seed, out, run_dir, extra):
    run_out = os.path.join(out, run_dir, str(seed))
    os.makedirs(run_out, exist_ok=True)
    cmd = [rlpath, "train", "--algo", algo, "--map", map_path, "--seed", str(seed),
           "--out", run_out, "--quiet", "--json", *extra]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return None, r.stderr.strip() or f"exit status {r.returncode}"
    try:
        return json.loads(r.stdout), None
    except json.JSONDecodeError as e:
        return None, f"unreadable summary: {e}"


def saved(out, run_dir, seed):
    """The summary of the run already under `out` for `run_dir` and `seed` (`--tabulate`):
    the newest run directory there, with its path as `run_dir`."""
    found = sorted(glob.glob(os.path.join(out, run_dir, str(seed), "*", "summary.json")),
                   key=os.path.getmtime)
    if not found:
        return None, f"no run under {os.path.join(out, run_dir, str(seed))}"
    with open(found[-1]) as f:
        s = json.load(f)
    s["run_dir"] = os.path.dirname(found[-1])
    return s, None


def ratio_of(s):
    if s is None or not s.get("final_success") or not s.get("optimal_path_length"):
        return None
    return s["final_path_length"] / s["optimal_path_length"]


def shortcut_ratio_of(s):
    """The final path after shortcut smoothing over the optimum (rlpath's summary has it on
    successes; absent from older binaries)."""
    if ratio_of(s) is None or s.get("final_shortcut_length") is None:
        return None
    return s["final_shortcut_length"] / s["optimal_path_length"]


def best_ratio_of(s):
    """The best evaluated policy's path over the optimum (`best.safetensors`): the summary's
    figure, or, from a binary before it kept one, the same selection from the run's
    `evals.csv` (the first evaluation of the highest SPL above 0)."""
    if s is None or not s.get("optimal_path_length"):
        return None
    if "best_path_length_over_optimal" in s:
        return s["best_path_length_over_optimal"]
    run_dir = s.get("run_dir")
    if not run_dir or not os.path.exists(os.path.join(run_dir, "evals.csv")):
        return None
    best = None
    with open(os.path.join(run_dir, "evals.csv")) as f:
        for row in csv.DictReader(f):
            spl = float(row["spl"])
            if spl > 0 and (best is None or spl > best[0]):
                best = (spl, float(row["path_length"]))
    return None if best is None else best[1] / s["optimal_path_length"]


def figures(rows):
    """The per-set figures of a list of run rows."""
    solved = [r["solved_at"] for r in rows if r["solved_at"] is not None]
    ratios = [r["path_over_optimal"] for r in rows if r["path_over_optimal"] is not None]
    cuts = [r["shortcut_over_optimal"] for r in rows if r.get("shortcut_over_optimal") is not None]
    bests = [r["best_over_optimal"] for r in rows if r.get("best_over_optimal") is not None]
    return {
        "runs": len(rows),
        "errors": sum(r["error"] is not None for r in rows),
        "solved": len(solved),
        "solved_fraction": len(solved) / len(rows) if rows else None,
        "median_solved_at": statistics.median(solved) if solved else None,
        "final_success": len(ratios),
        "median_path_over_optimal": statistics.median(ratios) if ratios else None,
        "max_path_over_optimal": max(ratios) if ratios else None,
        "over_1_15": sum(x > SLOW for x in ratios),
        "median_shortcut_over_optimal": statistics.median(cuts) if cuts else None,
        "best_policies": len(bests),
        "median_best_over_optimal": statistics.median(bests) if bests else None,
        "max_best_over_optimal": max(bests) if bests else None,
        "best_over_1_15": sum(x > SLOW for x in bests),
    }


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def svg_figure(sets, title):
    """Three panels of horizontal bars, one bar a set: solved fraction, median solved_at,
    median path / optimal (with a line at 1.15; bars beyond it red)."""
    names = list(sets)
    label_w, panel_w, gap, bar_h, top = 90, 220, 45, 16, 56
    height = top + len(names) * (bar_h + 6) + 34
    width = label_w + 3 * panel_w + 2 * gap + 50
    solved_at = [sets[n]["median_solved_at"] for n in names]
    ratios = [sets[n]["median_path_over_optimal"] for n in names]
    max_solved = max([v for v in solved_at if v is not None] or [1])
    panels = [
        ("solved fraction", [sets[n]["solved_fraction"] for n in names], 0.0, 1.0, ".2f", None),
        ("median solved_at (episodes)", solved_at, 0.0, max_solved * 1.1, ".0f", None),
        ("median path / optimal", ratios, 1.0, max([v for v in ratios if v is not None] + [SLOW]) * 1.02,
         ".3f", SLOW),
    ]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="sans-serif" font-size="11">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text x="{width / 2}" y="18" text-anchor="middle" font-size="14">{escape(title)}</text>']
    for i, n in enumerate(names):
        y = top + i * (bar_h + 6)
        out.append(f'<text x="{label_w - 6}" y="{y + bar_h - 4}" text-anchor="end">{escape(n)}</text>')
    for k, (label, values, lo, hi, spec, mark) in enumerate(panels):
        x0 = label_w + k * (panel_w + gap)
        scale = panel_w / (hi - lo) if hi > lo else 0.0
        out.append(f'<text x="{x0 + panel_w / 2}" y="{top - 12}" text-anchor="middle">{escape(label)}</text>')
        out.append(f'<line x1="{x0}" y1="{top - 4}" x2="{x0}" y2="{height - 30}" stroke="black"/>')
        for i, v in enumerate(values):
            y = top + i * (bar_h + 6)
            if v is None:
                out.append(f'<text x="{x0 + 4}" y="{y + bar_h - 4}" fill="gray">none</text>')
                continue
            w = max(0.0, min(panel_w, (v - lo) * scale))
            colour = "#c0392b" if mark is not None and v > mark else "#2e86c1"
            out.append(f'<rect x="{x0}" y="{y}" width="{w:.1f}" height="{bar_h}" fill="{colour}"/>')
            out.append(f'<text x="{x0 + w + 3:.1f}" y="{y + bar_h - 4}">{format(v, spec)}</text>')
        out.append(f'<text x="{x0}" y="{height - 16}" text-anchor="middle" fill="gray">{lo:g}</text>')
        if mark is None or abs(hi - mark) * scale > 30:
            out.append(f'<text x="{x0 + panel_w}" y="{height - 16}" text-anchor="middle" fill="gray">'
                       f'{format(hi, ".3g")}</text>')
        if mark is not None and lo < mark < hi:
            xm = x0 + (mark - lo) * scale
            out.append(f'<line x1="{xm:.1f}" y1="{top - 4}" x2="{xm:.1f}" y2="{height - 30}" '
                       f'stroke="gray" stroke-dasharray="3,3"/>')
            out.append(f'<text x="{xm:.1f}" y="{height - 16}" text-anchor="middle" fill="gray">{mark:g}</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", nargs="+", default=sorted(glob.glob(os.path.join(HERE, "maps", "*.toml"))),
                    help="map files or directories (every *.toml below, sorted); default bench/maps/*.toml")
    ap.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (each with --threads 1 when above 1)")
    ap.add_argument("--algo", default="her-sac")
    ap.add_argument("--out", default="/tmp/rlpath-heldout")
    ap.add_argument("--rlpath", default=os.path.join(HERE, "..", "target", "release", "rlpath"))
    ap.add_argument("--summary-json", metavar="FILE", help="write the per-set figures and per-run rows as JSON")
    ap.add_argument("--svg", metavar="FILE", help="write a figure of the per-set figures (SVG)")
    ap.add_argument("--tabulate", action="store_true",
                    help="train nothing: tabulate the runs a previous call left under --out")
    args = ap.parse_args(argv)
    if args.jobs < 1:
        ap.error("--jobs must be at least 1")
    maps = expand_maps(args.maps)
    if args.jobs > 1 and not any(a == "--threads" or a.startswith("--threads=") for a in extra):
        extra = [*extra, "--threads", "1"]
    # a map's name, and its runs' directory under --out; set/name where two maps share a name
    names = [os.path.splitext(os.path.basename(m))[0] for m in maps]
    shared = {n for n in names if names.count(n) > 1}
    labels = [f"{set_of(m)}/{n}" if n in shared else n for m, n in zip(maps, names)]
    jobs = [(m, label, s) for m, label in zip(maps, labels) for s in args.seeds]
    results = [None] * len(jobs)
    with ThreadPoolExecutor(args.jobs) as pool:
        if args.tabulate:
            futures = {pool.submit(saved, args.out, label, s): i for i, (m, label, s) in enumerate(jobs)}
        else:
            futures = {pool.submit(run, args.rlpath, args.algo, m, s, args.out, label, extra): i
                       for i, (m, label, s) in enumerate(jobs)}
        for done, f in enumerate(as_completed(futures), 1):
            i = futures[f]
            results[i] = summary, err = f.result()
            what = "error" if summary is None else f"solved_at {summary['solved_at']}"
            print(f"[{done}/{len(jobs)}] {jobs[i][1]} seed {jobs[i][2]}: {what}", file=sys.stderr, flush=True)
    rows = []
    print("| map | seed | solved_at | final_success | path | optimal | path/optimal | seconds to solve | wall s |")
    print("|---|---|---|---|---|---|---|---|---|")
    solved = 0
    for (map_path, name, seed), (s, err) in zip(jobs, results):
        row = {"set": set_of(map_path), "map": name, "file": map_path, "seed": seed, "error": err,
               "solved_at": None, "final_success": None, "final_path_length": None,
               "optimal_path_length": None, "path_over_optimal": None, "seconds_to_solve": None,
               "wall_seconds": None}
        rows.append(row)
        if s is None:
            print(f"| {name} | {seed} | error: {err} | | | | | | |")
            continue
        for key in ("solved_at", "final_success", "final_path_length", "optimal_path_length",
                    "seconds_to_solve", "wall_seconds"):
            row[key] = s.get(key)
        row["path_over_optimal"] = ratio_of(s)
        row["shortcut_over_optimal"] = shortcut_ratio_of(s)
        row["best_over_optimal"] = best_ratio_of(s)
        ok = s["final_success"]
        solved += s["solved_at"] is not None
        ratio = f"{row['path_over_optimal']:.3f}" if row["path_over_optimal"] is not None else "-"
        tts = f"{s['seconds_to_solve']:.1f}" if s.get("seconds_to_solve") is not None else "-"
        print(f"| {name} | {seed} | {s['solved_at'] if s['solved_at'] is not None else 'never'} | {ok} | "
              f"{s['final_path_length']:.2f} | {s['optimal_path_length']:.3f} | {ratio} | {tts} | {s['wall_seconds']:.1f} |")
    print(f"\nsolved: {solved} of {len(results)} runs")

    sets = {}
    for row in rows:
        sets.setdefault(row["set"], []).append(row)
    per_set = {name: figures(rs) for name, rs in sets.items()}
    overall = figures(rows)
    print(f"\n| set | runs | solved | median solved_at | median path/optimal | max path/optimal | path/optimal > {SLOW} | median shortcut/optimal | best policy: median path/optimal | max | > {SLOW} |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, f in [*per_set.items(), ("**all**", overall)]:
        errors = f" ({f['errors']} error{'s' if f['errors'] > 1 else ''})" if f["errors"] else ""
        print(f"| {name} | {f['runs']}{errors} | {f['solved']} ({fmt(f['solved_fraction'], '.0%')}) | "
              f"{fmt(f['median_solved_at'], 'g')} | {fmt(f['median_path_over_optimal'], '.3f')} | "
              f"{fmt(f['max_path_over_optimal'], '.3f')} | {f['over_1_15']} of {f['final_success']} | "
              f"{fmt(f['median_shortcut_over_optimal'], '.3f')} | "
              f"{fmt(f['median_best_over_optimal'], '.3f')} | {fmt(f['max_best_over_optimal'], '.3f')} | "
              f"{f['best_over_1_15']} of {f['best_policies']} |")
    print(f"\noverall: {overall['solved']} of {overall['runs']} runs solved ({fmt(overall['solved_fraction'], '.0%')}), "
          f"median solved_at {fmt(overall['median_solved_at'], 'g')}, path/optimal median "
          f"{fmt(overall['median_path_over_optimal'], '.3f')} max {fmt(overall['max_path_over_optimal'], '.3f')}, "
          f"{overall['over_1_15']} of {overall['final_success']} final paths over {SLOW} x optimal")

    if args.summary_json:
        doc = {"algo": args.algo, "seeds": args.seeds, "extra_args": extra, "sets": per_set,
               "overall": overall, "runs": rows}
        with open(args.summary_json, "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")
    if args.svg:
        title = f"{args.algo}, seeds {' '.join(map(str, args.seeds))}: {overall['solved']} of {overall['runs']} runs solved"
        with open(args.svg, "w") as f:
            f.write(svg_figure(per_set, title))


if __name__ == "__main__":
    main()
