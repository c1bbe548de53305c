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
