"""Hyperparameter sweeps of rlpath training on Ray Tune.

``python -m rlpath.tune SWEEP.toml`` (or ``rlpath-tune SWEEP.toml``) runs the sweep the
file describes (docs/PYTHON.md has the reference)::

    [sweep]
    algo = "her-sac"
    map = "maps/map2.toml"        # or maps.* keys in [config] (a family)
    episodes = 300
    num_samples = 8               # configurations drawn from [search]
    seeds = [0]                   # every configuration trained once per seed
    metric = "success"            # success (rate), spl, solved_at, return
    out = "sweeps/map2"
    num_cpus = 2                  # local Ray; or address = "auto" / "ray://host:10001"
    threads = 1                   # update threads per trial

    [sweep.asha]                  # early stopping (leave out for none)
    grace_period = 5              # evaluations before a trial can be stopped
    reduction_factor = 2

    [config]                      # fixed keys, as --set takes them
    "train.eval_every" = 10

    [search]                      # searched keys
    "sac.actor_lr" = { loguniform = [1e-4, 3e-3] }
    "train.batch_size" = { choice = [128, 256] }
    "train.n_train" = { randint = [20, 80] }    # upper bound excluded
    "sac.gamma" = { uniform = [0.95, 0.995] }

Every trial calls :func:`rlpath.train` (the interpreter released) and reports at every
evaluation ``success`` (the evaluation's success, or its rate over many maps), ``spl``,
``solved_at`` (the first evaluation from which every later one succeeded so far; the
episode count plus one while there is none), ``return`` and ``episode``; the scheduler
(ASHA on ``metric``) stops weak trials early. A trial's rlpath run directory, under
``out/runs/``, is its checkpoint: a restarted trial (``Tuner.restore``, a failed worker)
goes on from the run's last checkpoint exactly as ``rlpath train --resume``. The seed of
each trial is in its configuration and its results.

Written to ``out``: ``results.csv`` (one row per trial: its searched values, seed, last
metrics, run directory), ``best.json`` and ``best.toml`` (the best configuration, as a
configuration file ``rlpath train --config`` takes), and ``sweep.svg`` (the metric over
episodes, one line per trial, the best drawn thick).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple

from ._config import toml_value

METRICS = {"success": "max", "spl": "max", "solved_at": "min", "return": "max"}
SEARCHES = {"choice", "uniform", "loguniform", "randint", "grid"}


class SweepError(ValueError):
    """A sweep file that cannot be run (the key named)."""


def _load_toml(path: str) -> Dict[str, Any]:
    try:
        import tomllib  # type: ignore[import-not-found]
    except ImportError:  # Python < 3.11
        import tomli as tomllib  # type: ignore[no-redef]
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise SweepError(f"{path}: no such sweep file") from None
    except tomllib.TOMLDecodeError as e:
        raise SweepError(f"{path}: {e}") from None


def read_sweep(path: str) -> Dict[str, Any]:
    """The sweep file, checked: every unknown or bad key is an error naming it."""
    doc = _load_toml(path)
    unknown = set(doc) - {"sweep", "config", "search"}
    if unknown:
        raise SweepError(f"{path}: unknown sections {sorted(unknown)} (sweep, config, search)")
    sweep = dict(doc.get("sweep", {}))
    known = {"algo", "map", "episodes", "num_samples", "seeds", "metric", "out", "num_cpus",
             "address", "threads", "asha", "name"}
    bad = set(sweep) - known
    if bad:
        raise SweepError(f"{path}: unknown keys sweep.{sorted(bad)[0]} (known: {sorted(known)})")
    base = os.path.dirname(os.path.abspath(path))
    sweep.setdefault("algo", "her-sac")
    sweep.setdefault("episodes", 300)
    sweep.setdefault("num_samples", 4)
    sweep.setdefault("seeds", [0])
    sweep.setdefault("metric", "success")
    sweep.setdefault("threads", 1)
    sweep.setdefault("out", os.path.join("sweeps", os.path.splitext(os.path.basename(path))[0]))
    sweep["out"] = os.path.abspath(sweep["out"])  # Ray runs trials in other directories
    if sweep["metric"] not in METRICS:
        raise SweepError(f"{path}: sweep.metric must be one of {sorted(METRICS)}, found {sweep['metric']!r}")
    for key in ("episodes", "num_samples", "threads"):
        v = sweep[key]
        if not isinstance(v, int) or isinstance(v, bool) or v < 1:
            raise SweepError(f"{path}: sweep.{key} must be a positive integer, found {v!r}")
    seeds = sweep["seeds"]
    if not (isinstance(seeds, list) and seeds and all(isinstance(s, int) and s >= 0 for s in seeds)):
        raise SweepError(f"{path}: sweep.seeds must be a list of non-negative integers, found {seeds!r}")
    if "map" in sweep:
        m = sweep["map"]
        m = m if os.path.isabs(m) else os.path.join(base, m) if not os.path.exists(m) else os.path.abspath(m)
        if not os.path.exists(m):
            raise SweepError(f"{path}: sweep.map: no such map file {sweep['map']!r}")
        sweep["map"] = m
    asha = sweep.get("asha")
    if asha is not None:
        if not isinstance(asha, dict) or set(asha) - {"grace_period", "reduction_factor"}:
            raise SweepError(f"{path}: sweep.asha takes grace_period and reduction_factor")
    search = doc.get("search", {})
    for key, spec in search.items():
        if not (isinstance(spec, dict) and len(spec) == 1 and next(iter(spec)) in SEARCHES):
            raise SweepError(
                f"{path}: search.{key} must be one of {{ choice = [...] }}, {{ uniform = [lo, hi] }}, "
                f"{{ loguniform = [lo, hi] }}, {{ randint = [lo, hi] }}, {{ grid = [...] }}; found {spec!r}"
            )
        (kind, args), = spec.items()
        if kind in {"uniform", "loguniform", "randint"} and not (
            isinstance(args, list) and len(args) == 2 and all(isinstance(a, (int, float)) for a in args)
            and args[0] < args[1]
        ):
            raise SweepError(f"{path}: search.{key}.{kind} takes [low, high] with low < high, found {args!r}")
        if kind in {"choice", "grid"} and not (isinstance(args, list) and args):
            raise SweepError(f"{path}: search.{key}.{kind} takes a non-empty list, found {args!r}")
    config = doc.get("config", {})
    from ._rlpath import resolve_config

    # Every key, fixed or searched (at a sample value), must be a configuration key.
    probe = dict(config)
    for key, spec in search.items():
        (kind, args), = spec.items()
        probe[key] = args[0]
    try:
        resolve_config([f"{k}={toml_value(v, k)}" for k, v in probe.items()], None, sweep["algo"])
    except ValueError as e:
        raise SweepError(f"{path}: {e}") from None
    return {"sweep": sweep, "config": config, "search": search, "path": os.path.abspath(path)}


def _space(search: Mapping[str, Any]) -> Dict[str, Any]:
    from ray import tune

    space = {}
    for key, spec in search.items():
        (kind, args), = spec.items()
        space[key] = {
            "choice": lambda a: tune.choice(a),
            "grid": lambda a: tune.grid_search(a),
            "uniform": lambda a: tune.uniform(*a),
            "loguniform": lambda a: tune.loguniform(*a),
            "randint": lambda a: tune.randint(*a),
        }[kind](args)
    return space


class _Tracker:
    """The metrics of a trial, evaluation by evaluation."""

    def __init__(self, episodes: int) -> None:
        self.episodes = episodes
        self.streak: Optional[int] = None

    def metrics(self, rec: Mapping[str, Any]) -> Dict[str, Any]:
        many = rec.get("episodes", 1) > 1
        success = rec["success_rate"] if many else float(rec["success"])
        if success >= 1.0:
            if self.streak is None:
                self.streak = rec["episode"]
        else:
            self.streak = None
        return {
            "episode": rec["episode"],
            "success": success,
            "spl": rec.get("spl", float("nan")),
            "solved_at": self.streak if self.streak is not None else self.episodes + 1,
            "return": rec["return"],
            "path_length": rec["path_length"],
        }


def train_trial(
    setup: Dict[str, Any],
    params: Mapping[str, Any],
    trial_dir: str,
    resume_run: Optional[str] = None,
    report: Callable[[Dict[str, Any], Optional[str]], None] = lambda metrics, run_dir: None,
) -> Dict[str, Any]:
    """One trial without Ray: trains ``params`` (the searched keys and ``seed``) over the
    sweep's fixed configuration in ``trial_dir`` (or goes on with ``resume_run``, the
    trial's run directory from its checkpoint), calling ``report(metrics, run_dir)`` at
    every evaluation. Returns the run's summary."""
    import rlpath

    sweep = setup["sweep"]
    seed = int(params["seed"])
    searched = {k: v for k, v in params.items() if k != "seed"}
    config = {**setup["config"], **searched}
    tracker = _Tracker(sweep["episodes"])
    state: Dict[str, Optional[str]] = {"run_dir": resume_run}

    def on_record(rec: Dict[str, Any]) -> None:
        if rec["kind"] == "resumed_eval":  # the evaluations before the checkpoint
            tracker.metrics(rec)
            return
        if rec["kind"] != "eval":
            return
        m = tracker.metrics(rec)
        m["seed"] = seed
        state["run_dir"] = state["run_dir"] or _run_dir_in(trial_dir)
        m["run_dir"] = state["run_dir"] or ""
        report(m, state["run_dir"])

    if resume_run is not None:
        return rlpath.train(resume=resume_run, callback=on_record, threads=sweep["threads"])
    os.makedirs(trial_dir, exist_ok=True)
    return rlpath.train(
        sweep["algo"], sweep.get("map"), config=config, seed=seed,
        episodes=sweep["episodes"], out=trial_dir, callback=on_record,
        threads=sweep["threads"],
    )


def _trainable(params: Dict[str, Any], setup: Dict[str, Any]) -> None:
    """The Ray Tune function trainable: :func:`train_trial` with Tune's reports and
    checkpoints (a checkpoint names the trial's run directory)."""
    from ray import tune

    # Each trial its own directory: the one run directory in it is the trial's.
    trial_dir = os.path.join(setup["sweep"]["out"], "runs", tune.get_context().get_trial_id())
    resume = None
    ckpt = tune.get_checkpoint()
    if ckpt is not None:
        with ckpt.as_directory() as d:
            with open(os.path.join(d, "run.json")) as f:
                resume = json.load(f)["run_dir"]

    def report(metrics: Dict[str, Any], run_dir: Optional[str]) -> None:
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "run.json"), "w") as f:
                json.dump({"run_dir": run_dir, "seed": metrics["seed"]}, f)
            tune.report(metrics, checkpoint=tune.Checkpoint.from_directory(d))

    train_trial(setup, params, trial_dir, resume, report)


def _run_dir_in(runs: str) -> Optional[str]:
    """The run directory `rlpath.train` made in a trial's own directory."""
    dirs = [d for d in os.listdir(runs) if os.path.isdir(os.path.join(runs, d))]
    return os.path.join(runs, dirs[0]) if len(dirs) == 1 else None


def run_sweep(path: str, address: Optional[str] = None, num_cpus: Optional[int] = None) -> Dict[str, Any]:
    """Runs the sweep of ``path``; returns the best trial's configuration and metrics."""
    setup = read_sweep(path)
    sweep = setup["sweep"]
    import ray
    from ray import tune
    from ray.tune.schedulers import ASHAScheduler

    address = address or sweep.get("address") or None
    if not ray.is_initialized():
        if address:
            ray.init(address=address)
        else:
            ray.init(num_cpus=num_cpus or sweep.get("num_cpus") or os.cpu_count(),
                     include_dashboard=False, log_to_driver=False)
    metric, mode = sweep["metric"], METRICS[sweep["metric"]]
    space = _space(setup["search"])
    space["seed"] = tune.grid_search(sweep["seeds"]) if len(sweep["seeds"]) > 1 else sweep["seeds"][0]
    scheduler = None
    if "asha" in sweep:
        asha = sweep["asha"]
        scheduler = ASHAScheduler(
            time_attr="training_iteration",
            max_t=max(1, sweep["episodes"]),
            grace_period=int(asha.get("grace_period", 3)),
            reduction_factor=float(asha.get("reduction_factor", 2)),
        )
    out = os.path.abspath(sweep["out"])
    os.makedirs(out, exist_ok=True)
    trainable = tune.with_resources(
        tune.with_parameters(_trainable, setup=setup), {"cpu": sweep["threads"]}
    )
    tuner = tune.Tuner(
        trainable,
        param_space=space,
        tune_config=tune.TuneConfig(
            metric=metric, mode=mode, num_samples=sweep["num_samples"], scheduler=scheduler
        ),
        run_config=tune.RunConfig(
            name=sweep.get("name", "rlpath"), storage_path=os.path.join(out, "ray"), verbose=1
        ),
    )
    results = tuner.fit()
    return _write_results(results, setup, out, metric, mode)


def _write_results(results: Any, setup: Dict[str, Any], out: str, metric: str, mode: str) -> Dict[str, Any]:
    searched = list(setup["search"])
    rows: List[Dict[str, Any]] = []
    curves: List[Tuple[str, List[Tuple[float, float]]]] = []
    for i, r in enumerate(results):
        row = {f"config/{k}": r.config.get(k) for k in searched}
        row["seed"] = r.config.get("seed")
        m = r.metrics or {}
        for k in ("episode", "success", "spl", "solved_at", "return", "run_dir"):
            row[k] = m.get(k)
        row["error"] = "" if r.error is None else str(r.error).splitlines()[0][:200]
        rows.append(row)
        df = r.metrics_dataframe
        pts: List[Tuple[float, float]] = []
        if df is not None and metric in df and "episode" in df:
            pts = [(float(e), float(v)) for e, v in zip(df["episode"], df[metric]) if v == v]
        label = ", ".join(f"{k.split('.')[-1]}={_short(r.config.get(k))}" for k in searched)
        last = m.get(metric)
        label = f"{i}: {label}, seed {r.config.get('seed')} -> {_short(last)}"
        curves.append((label, pts))
    _atomic_write(os.path.join(out, "results.csv"), _csv(rows))
    best = results.get_best_result(metric=metric, mode=mode)
    best_config = {**setup["config"], **{k: best.config[k] for k in searched}}
    best_doc = {
        "metric": metric, "mode": mode, "value": (best.metrics or {}).get(metric),
        "seed": best.config.get("seed"), "config": best_config,
        "run_dir": (best.metrics or {}).get("run_dir"),
    }
    _atomic_write(os.path.join(out, "best.json"), json.dumps(best_doc, indent=2, default=str) + "\n")
    _atomic_write(os.path.join(out, "best.toml"), _config_toml(setup["sweep"], best_config, best_doc))
    best_index = next((i for i, r in enumerate(results) if r.path == best.path), -1)
    _atomic_write(os.path.join(out, "sweep.svg"), _svg(curves, metric, best_index, setup["sweep"]))
    return best_doc


def _config_toml(sweep: Mapping[str, Any], config: Mapping[str, Any], best: Mapping[str, Any]) -> str:
    lines = [
        f"# The best configuration of the sweep ({best['metric']} = {best['value']}, seed {best['seed']}).",
        f"# rlpath train --config best.toml" + (f" --map {sweep['map']}" if "map" in sweep else ""),
        f"algo = {toml_value(sweep['algo'])}",
        f"episodes = {sweep['episodes']}",
        f"seed = {int(best['seed'] or 0)}",
    ]
    sections: Dict[str, Dict[str, Any]] = {}
    for key, value in config.items():
        head, _, rest = key.partition(".")
        if rest:
            sections.setdefault(head, {})[rest] = value
        else:
            lines.append(f"{key} = {toml_value(value, key)}")
    for head, items in sections.items():
        lines.append(f"\n[{head}]")
        for k, v in items.items():
            lines.append(f"{k} = {toml_value(v, head + '.' + k)}")
    return "\n".join(lines) + "\n"


def _short(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.3g}"
    return str(v)


def _csv(rows: List[Dict[str, Any]]) -> str:
    import csv
    import io

    keys: List[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=keys)
    w.writeheader()
    w.writerows(rows)
    return buf.getvalue()


def _svg(curves: List[Tuple[str, List[Tuple[float, float]]]], metric: str, best: int, sweep: Mapping[str, Any]) -> str:
    """The metric over episodes, one line per trial (the best thick), as a plain SVG."""
    W, H, L, R, T, B = 1200, 520, 70, 400, 40, 60
    xs = [x for _, pts in curves for x, _ in pts] or [0.0, 1.0]
    ys = [y for _, pts in curves for _, y in pts] or [0.0, 1.0]
    x0, x1 = 0.0, max(xs) or 1.0
    y0, y1 = min(0.0, min(ys)), max(ys) if max(ys) > min(0.0, min(ys)) else 1.0
    if metric in ("success", "spl"):
        y0, y1 = 0.0, 1.0
    px = lambda x: L + (x - x0) / (x1 - x0 or 1) * (W - L - R)
    py = lambda y: H - B - (y - y0) / (y1 - y0 or 1) * (H - T - B)
    palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#bcbd22", "#17becf"]
    s = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="DejaVu Sans, sans-serif" font-size="13">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{W / 2}" y="24" text-anchor="middle" font-size="16">{sweep["algo"]} sweep: {metric} by episode ({len(curves)} trials)</text>']
    for k in range(6):
        y = y0 + (y1 - y0) * k / 5
        s.append(f'<line x1="{L}" x2="{W - R}" y1="{py(y):.1f}" y2="{py(y):.1f}" stroke="#ddd"/>')
        s.append(f'<text x="{L - 8}" y="{py(y) + 4:.1f}" text-anchor="end">{y:.3g}</text>')
    for k in range(6):
        x = x0 + (x1 - x0) * k / 5
        s.append(f'<text x="{px(x):.1f}" y="{H - B + 20}" text-anchor="middle">{x:.0f}</text>')
    s.append(f'<text x="{(L + W - R) / 2}" y="{H - 15}" text-anchor="middle">episode</text>')
    s.append(f'<text x="18" y="{(T + H - B) / 2}" text-anchor="middle" transform="rotate(-90 18 {(T + H - B) / 2})">{metric}</text>')
    s.append(f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" stroke="#333"/>')
    for i, (label, pts) in enumerate(curves):
        if not pts:
            continue
        d = " ".join(f"{px(x):.1f},{py(y):.1f}" for x, y in pts)
        width = 3.5 if i == best else 1.3
        color = palette[i % len(palette)]
        s.append(f'<polyline points="{d}" fill="none" stroke="{color}" stroke-width="{width}" opacity="{1 if i == best else 0.75}"><title>{_esc(label)}</title></polyline>')
        for x, y in pts:
            s.append(f'<circle cx="{px(x):.1f}" cy="{py(y):.1f}" r="{3.5 if i == best else 2.5}" fill="{color}"/>')
    # The legend: each trial's searched values, seed and last value; the best in bold.
    for i, (label, _) in enumerate(curves[:24]):
        y = T + 14 + 18 * i
        color = palette[i % len(palette)]
        weight = ' font-weight="bold"' if i == best else ""
        s.append(f'<line x1="{W - R + 15}" x2="{W - R + 40}" y1="{y - 4}" y2="{y - 4}" stroke="{color}" stroke-width="{3.5 if i == best else 1.5}"/>')
        s.append(f'<text x="{W - R + 46}" y="{y}" font-size="12"{weight}>{_esc(label)}{" (best)" if i == best else ""}</text>')
    if len(curves) > 24:
        s.append(f'<text x="{W - R + 15}" y="{T + 14 + 18 * 24}" font-size="12">... {len(curves) - 24} more in results.csv</text>')
    s.append("</svg>")
    return "\n".join(s) + "\n"


def _esc(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def _atomic_write(path: str, text: str) -> None:
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m rlpath.tune", description="Sweep rlpath training on Ray Tune.")
    ap.add_argument("sweep", help="the sweep file (TOML; see the module docs)")
    ap.add_argument("--address", help="an existing Ray cluster's address (default: a local Ray)")
    ap.add_argument("--num-cpus", type=int, help="CPUs of the local Ray (default: the file's num_cpus, else all)")
    ap.add_argument("--check", action="store_true", help="check the sweep file and stop")
    args = ap.parse_args(argv)
    try:
        if args.check:
            read_sweep(args.sweep)
            print(f"{args.sweep}: ok")
            return 0
        best = run_sweep(args.sweep, address=args.address, num_cpus=args.num_cpus)
    except SweepError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(json.dumps(best, indent=2, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
