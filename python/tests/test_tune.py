import csv
import os

import pytest

ray = pytest.importorskip("ray")

from rlpath import tune as rtune
from rlpath._rlpath import resolve_config


def write_sweep(tmp_path, open10, extra=""):
    p = tmp_path / "sweep.toml"
    p.write_text(
        f"""
[sweep]
algo = "her-sac"
map = "{open10}"
episodes = 30
num_samples = 2
seeds = [0, 1]
metric = "success"
out = "{tmp_path / 'out'}"
num_cpus = 2
threads = 1
{extra}
[config]
"train.eval_every" = 10

[search]
"train.n_train" = {{ choice = [20, 40] }}
"sac.actor_lr" = {{ loguniform = [1e-4, 1e-3] }}
"""
    )
    return str(p)


def test_a_tiny_sweep_runs_and_writes_its_results(tmp_path, open10):
    path = write_sweep(tmp_path, open10, "[sweep.asha]\ngrace_period = 1\nreduction_factor = 2\n")
    best = rtune.run_sweep(path, num_cpus=2)
    ray.shutdown()
    out = tmp_path / "out"
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert len(rows) == 4  # 2 samples x 2 seeds
    assert sorted(r["seed"] for r in rows) == ["0", "0", "1", "1"]
    assert all(r["error"] == "" for r in rows)
    for r in rows:
        assert os.path.isdir(r["run_dir"]) and str(out) in r["run_dir"]
        assert os.path.exists(os.path.join(r["run_dir"], "evals.csv"))
    assert best["metric"] == "success" and best["value"] is not None
    assert (out / "sweep.svg").read_text().startswith("<svg")
    # best.toml is a configuration rlpath takes.
    resolve_config([], str(out / "best.toml"), None)


@pytest.mark.parametrize("extra, text", [
    ('metric = "speed"', "sweep.metric"),
    ('colour = "red"', "sweep.colour"),
])
def test_bad_sweep_files_name_the_key(tmp_path, open10, extra, text):
    path = write_sweep(tmp_path, open10)
    src = open(path).read().replace('metric = "success"\n', "") + ""
    src = src.replace("[sweep]\n", f"[sweep]\n{extra}\n")
    open(path, "w").write(src)
    with pytest.raises(rtune.SweepError, match=text):
        rtune.read_sweep(path)


def test_a_bad_config_key_in_a_sweep_is_named(tmp_path, open10):
    path = write_sweep(tmp_path, open10)
    open(path, "a").write('"train.n_trian" = { choice = [1, 2] }\n')
    with pytest.raises(rtune.SweepError, match="n_trian"):
        rtune.read_sweep(path)
    assert rtune.main(["--check", path]) == 2


def test_a_trial_killed_mid_run_goes_on_from_its_run_directory(tmp_path, open10):
    setup = rtune.read_sweep(write_sweep(tmp_path, open10))
    params = {"train.n_train": 20, "sac.actor_lr": 3e-4, "seed": 1}
    whole = []
    s = rtune.train_trial(setup, params, str(tmp_path / "whole"), report=lambda m, d: whole.append(m))

    class Killed(Exception):
        pass

    seen = []

    def dies_after_two(m, run_dir):
        seen.append(m)
        if len(seen) == 2:
            raise Killed()

    with pytest.raises(Killed):
        rtune.train_trial(setup, params, str(tmp_path / "cut"), report=dies_after_two)
    run_dir = seen[-1]["run_dir"]
    assert run_dir.startswith(str(tmp_path / "cut"))
    rest = []
    done = rtune.train_trial(setup, params, str(tmp_path / "cut"), resume_run=run_dir,
                             report=lambda m, d: rest.append(m))
    assert done["complete"] and done["episodes"] == s["episodes"]
    strip = lambda m: {k: v for k, v in m.items() if k != "run_dir"}
    # The evaluations after the cut are those of the uninterrupted trial, solved_at included.
    assert [strip(m) for m in seen[:2] + rest] == [strip(m) for m in whole]
    cols = lambda p: [",".join(r.split(",")[:-1]) for r in open(p).read().splitlines()]
    assert cols(os.path.join(run_dir, "episodes.csv")) == cols(os.path.join(s["run_dir"], "episodes.csv"))
