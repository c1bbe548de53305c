import numpy as np
import pytest

import rlpath
from rlpath import PathWorldEnv, PathWorldVecEnv
from gymnasium.vector import AutoresetMode


def single_reference(map_path, config, actions_per_step, i, goal_conditioned=False):
    """Instance i's episode in the single environment, resetting as the vector one does."""
    env = PathWorldEnv(map_path, config=config, goal_conditioned=False)
    obs, _ = env.reset(seed=0)
    rows = []
    for acts in actions_per_step:
        obs2, r, te, tr, info = env.step(acts[i])
        final = obs2
        if te or tr:
            obs2, _ = env.reset()
        rows.append((obs2, r, te, tr, final, info["collided"]))
    return rows


@pytest.mark.parametrize("config, engine", [
    ({"observation.kind": "position"}, "simd"),
    ({}, "loop"),
    ({"observation.kind": "ego", "observation.last_action": True}, "loop"),
])
def test_every_instance_steps_as_the_single_env_with_same_step_autoreset(map2, config, engine):
    n, steps = 5, 140
    venv = PathWorldVecEnv(n, map=map2, config=config)
    assert venv.engine == engine
    assert venv.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    rng = np.random.default_rng(1)
    actions = [rng.uniform(-1, 1, (n, 2)).astype(np.float32) for _ in range(steps)]
    obs, _ = venv.reset(seed=0)
    got = []
    for a in actions:
        obs, r, te, tr, info = venv.step(a)
        got.append((obs, r, te, tr, info))
    ended = sum(int((g[2] | g[3]).sum()) for g in got)
    assert ended >= n  # every instance's 100-step episode ended at least once
    for i in range(n):
        ref = single_reference(map2, config, actions, i)
        for t, ((o, r, te, tr, info), (ro, rr, rte, rtr, rfinal, rcol)) in enumerate(zip(got, ref)):
            np.testing.assert_allclose(o[i], ro, rtol=0, atol=1e-6, err_msg=f"instance {i}, step {t}")
            assert (r[i], te[i], tr[i], info["collided"][i]) == (rr, rte, rtr, rcol)
            if te[i] or tr[i]:
                assert info["_final_obs"][i]
                np.testing.assert_allclose(info["final_obs"][i], rfinal, atol=1e-6)


def test_random_starts_are_redrawn_at_each_reset_and_seeded(map1):
    venv = PathWorldVecEnv(8, map=map1, config={"observation.kind": "position"}, starts="random")
    a, _ = venv.reset(seed=3)
    b, _ = venv.reset(seed=3)
    np.testing.assert_array_equal(a, b)
    assert len({tuple(r) for r in a[:, 2:]}) == 8  # eight goals
    zero = np.zeros((8, 2), np.float32)
    for _ in range(100):
        obs, r, te, tr, info = venv.step(zero)
    assert tr.all() and info["_final_obs"].all()
    assert not np.array_equal(obs[:, 2:], a[:, 2:])  # new pairs after the time-outs
    np.testing.assert_array_equal(info["final_obs"], a)  # they ended where they started


def test_final_info_reports_success_and_lengths(open10):
    venv = PathWorldVecEnv(2, map=open10, config={"observation.kind": "position", "env.action_clip": "box"})
    venv.reset(seed=0)
    # (1,1) -> (7,6): five diagonal steps (each component clipped to 1) then one along x.
    for a in [[1.0, 1.0]] * 5:
        obs, r, te, tr, info = venv.step(np.array([a, [0.0, 0.0]]))
    obs, r, te, tr, info = venv.step(np.array([[1.0, 0.0], [0.0, 0.0]]))
    assert te[0] and not te[1] and r[0] == 10.0
    fi = info["final_info"]
    assert fi["is_success"][0] and fi["steps"][0] == 6
    assert fi["path_length"][0] == pytest.approx(5 * 2 ** 0.5 + 1)


@pytest.mark.parametrize("actions, text", [
    (np.zeros((3, 2)), r"shape \(4, 2\)"),
    (np.zeros((4, 2), np.int32), "int32"),
    (np.full((4, 2), np.nan), "finite|NaN"),
])
def test_bad_actions_raise_and_move_nothing(map1, actions, text):
    for config in ({"observation.kind": "position"}, {}):
        venv = PathWorldVecEnv(4, map=map1, config=config)
        obs, _ = venv.reset(seed=0)
        with pytest.raises(rlpath.ActionError, match=text):
            venv.step(actions)
        np.testing.assert_array_equal(venv.positions(), np.ones((4, 2)))


def test_bad_arguments(map1):
    with pytest.raises(ValueError, match="num_envs"):
        PathWorldVecEnv(0, map=map1)
    with pytest.raises(rlpath.ConfigError, match="observation.rays"):
        PathWorldVecEnv(2, map=map1, config={"observation.rays": -1})


def test_a_family_vector_env_with_movers_runs_in_the_loop_engine():
    venv = PathWorldVecEnv(
        4,
        family={"family": "sparse", "movers": {"count": [1, 2]}},
        config={"observation.kind": "ego", "observation.changes": True},
    )
    assert venv.engine == "loop"
    obs, _ = venv.reset(seed=0)
    struck = 0
    for _ in range(300):
        obs, r, te, tr, info = venv.step(np.random.default_rng(0).uniform(-1, 1, (4, 2)))
        struck += int(info["struck"].sum())
    assert np.isfinite(obs).all()


def test_sb3_vec_env_adapter(map1):
    pytest.importorskip("stable_baselines3")
    from rlpath.sb3 import PathWorldSB3VecEnv

    venv = PathWorldSB3VecEnv(3, map=map1, config={"observation.kind": "position"})
    obs = venv.reset()
    assert obs.shape == (3, 4)
    for _ in range(100):
        venv.step_async(np.zeros((3, 2), np.float32))
        obs, r, done, infos = venv.step_wait()
    assert done.all() and all(i["TimeLimit.truncated"] for i in infos)
    np.testing.assert_allclose(infos[0]["terminal_observation"][:2], obs[0][:2])
