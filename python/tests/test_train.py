import json
import os

import numpy as np
import pytest

import rlpath
from rlpath import PathWorldEnv, Policy


def test_train_writes_the_run_and_the_callback_sees_every_record(open10, tmp_path):
    records = []
    summary = rlpath.train("her-sac", open10, config={"train.eval_every": 5}, seed=0,
                           episodes=20, out=tmp_path, callback=records.append, threads=1)
    run = summary["run_dir"]
    for f in ["config.toml", "map.toml", "episodes.csv", "evals.csv", "summary.json",
              "checkpoint.safetensors", "path.png", "curves.png"]:
        assert os.path.exists(os.path.join(run, f)), f
    kinds = [r["kind"] for r in records]
    assert kinds.count("episode") == 20 and kinds.count("eval") == 4
    assert summary["complete"] and summary["episodes"] == 20
    assert json.load(open(os.path.join(run, "summary.json")))["episodes"] == 20
    # The same seed gives the same run.
    again = rlpath.train("her-sac", open10, config={"train.eval_every": 5}, seed=0,
                         episodes=20, out=tmp_path, threads=1)
    a = open(os.path.join(run, "episodes.csv")).read().splitlines()
    b = open(os.path.join(again["run_dir"], "episodes.csv")).read().splitlines()
    strip = lambda rows: [",".join(r.split(",")[:-1]) for r in rows]  # wall time last
    assert strip(a) == strip(b)


def test_a_callback_stops_the_run_and_resume_finishes_it(open10, tmp_path):
    def stop_at_12(record):
        return not (record["kind"] == "episode" and record["episode"] >= 12)

    s = rlpath.train("her-td3", open10, config={"train.checkpoint_every": 10}, seed=1,
                     episodes=30, out=tmp_path, callback=stop_at_12, threads=1)
    assert not s["complete"] and s["episodes"] == 12
    done = rlpath.train(resume=s["run_dir"], threads=1)
    assert done["complete"] and done["episodes"] == 30 and done["run_dir"] == s["run_dir"]
    again = rlpath.train(resume=s["run_dir"])
    assert again["complete"]


def test_an_exception_in_the_callback_stops_and_is_raised(open10, tmp_path):
    class Boom(Exception):
        pass

    def cb(record):
        if record["kind"] == "episode" and record["episode"] == 3:
            raise Boom("stop here")

    with pytest.raises(Boom):
        rlpath.train("her-sac", open10, episodes=10, out=tmp_path, callback=cb, threads=1)
    (run,) = list(tmp_path.iterdir())
    assert json.load(open(run / "summary.json"))["complete"] is False


def test_policy_load_reproduces_the_runs_greedy_episode(map1, tmp_path):
    s = rlpath.train("her-sac", map1, seed=0, episodes=100, out=tmp_path, threads=1)
    policy = Policy.load(s["run_dir"])
    assert policy.algo == "her-sac" and policy.dir == s["run_dir"]
    env = PathWorldEnv(map1, config=policy.env_config(), goal_conditioned=False)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (policy.obs_dim,)
    while True:
        obs, r, te, tr, info = env.step(policy.act(obs))
        if te or tr:
            break
    # Step for step the episode `rlpath train` ran at its end.
    assert info["is_success"] == s["final_success"]
    assert info["path_length"] == pytest.approx(s["final_path_length"], abs=1e-9)
    batch = np.stack([env.agent_input()] * 3)
    acts = policy.act(batch)
    assert acts.shape == (3, 2) and acts.dtype == np.float32
    assert (np.abs(acts) <= policy.max_action).all()
    with pytest.raises(rlpath.ActionError, match="obs"):
        policy.act(np.zeros(policy.obs_dim + 1))
    names = [n for n, _ in policy.tensors()]
    assert names and all(n.startswith("actor.") for n in names)
    # The best evaluated policy's episode is the one its evaluation ran.
    best = Policy.load(s["run_dir"], best=True)
    obs, _ = env.reset(seed=0)
    while True:
        obs, r, te, tr, info = env.step(best.act(obs))
        if te or tr:
            break
    assert info["is_success"]
    assert info["path_length"] == pytest.approx(s["best_path_length"], abs=1e-9)
    assert s["best_path_length"] <= s["final_path_length"] + 1e-9


def test_the_bundled_navigator_loads_and_drives_on_an_unseen_map(map2):
    nav = Policy.navigator()
    assert nav.transferable and nav.dir is None
    env = PathWorldEnv(map2, config=nav.env_config(), goal_conditioned=False)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (nav.obs_dim,)
    start = env.trajectory[0].copy()
    for _ in range(20):
        obs, r, te, tr, info = env.step(nav.act(obs))
        if te or tr:
            break
    assert info["path_length"] > 1.0 and not np.allclose(info["position"], start)
    movers = Policy.navigator("movers")
    assert movers.transferable and "changes" in movers.config_toml
    with pytest.raises(rlpath.ConfigError, match="navigator"):
        Policy.navigator("fast")


def test_bad_runs_and_arguments(open10, tmp_path):
    with pytest.raises(rlpath.ConfigError, match="train.batch_sise"):
        rlpath.train("her-sac", open10, config={"train.batch_sise": 4}, out=tmp_path)
    with pytest.raises(rlpath.ConfigError, match="algo"):
        rlpath.train("her-ppo", open10, out=tmp_path)
    with pytest.raises(rlpath.ConfigError, match="algo"):
        rlpath.train(map=open10, out=tmp_path)
    with pytest.raises(rlpath.MapError, match="missing.toml"):
        rlpath.train("her-sac", tmp_path / "missing.toml", out=tmp_path)
    with pytest.raises(ValueError, match="episodes"):
        rlpath.train("her-sac", open10, episodes=0, out=tmp_path)
    with pytest.raises(ValueError, match="resume"):
        rlpath.train("her-sac", resume=tmp_path)
    with pytest.raises(rlpath.RunError, match="not a run"):
        Policy.load(tmp_path / "nope")
    s = rlpath.train("her-sac", open10, episodes=2, out=tmp_path, threads=1, figures=False)
    ck = os.path.join(s["run_dir"], "checkpoint.safetensors")
    data = open(ck, "rb").read()
    open(ck, "wb").write(data[: len(data) // 2])
    with pytest.raises(rlpath.RunError, match="checkpoint"):
        Policy.load(s["run_dir"])


def test_the_actor_loads_in_pytorch(root):
    pytest.importorskip("torch")
    import runpy
    import sys

    sys.argv = ["torch_actor.py"]
    with pytest.raises(SystemExit) as e:
        runpy.run_path(str(root / "python" / "examples" / "torch_actor.py"), run_name="__main__")
    assert e.value.code == 0


def test_the_python_episode_is_rlpath_evals_step_for_step(map2, root, tmp_path):
    import shutil
    import subprocess

    cli = next((p for p in [root / "target" / "debug" / "rlpath", root / "target" / "release" / "rlpath"]
                if p.exists()), None) or shutil.which("rlpath")
    if cli is None:
        pytest.skip("no rlpath binary built (cargo build)")
    s = rlpath.train("her-sac", map2, seed=2, episodes=40, out=tmp_path, threads=1, figures=False)
    # `rlpath eval` exits 1 when the greedy episode fails; its JSON is printed either way.
    out = subprocess.run([str(cli), "eval", s["run_dir"], "--json"], capture_output=True,
                         text=True)
    assert out.returncode in (0, 1), out.stderr
    rust = json.loads(out.stdout)["waypoints"]
    policy = Policy.load(s["run_dir"])
    env = PathWorldEnv(map2, config=policy.env_config(), goal_conditioned=False)
    obs, info = env.reset(seed=0)
    py = [list(info["position"])]
    while True:
        obs, r, te, tr, info = env.step(policy.act(obs))
        if not info["collided"]:
            py.append(list(info["position"]))
        if te or tr:
            break
    assert len(rust) > 2
    assert py == rust  # bit for bit: the same floats
