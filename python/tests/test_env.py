import numpy as np
import pytest
import gymnasium
from gymnasium.utils.env_checker import check_env

import rlpath
from rlpath import PathWorldEnv


def rollout(env, actions, seed):
    obs, info = env.reset(seed=seed)
    out = [(obs, info)]
    for a in actions:
        obs, r, te, tr, info = env.step(a)
        out.append((obs, r, te, tr, info))
        if te or tr:
            break
    return out


def test_gymnasium_check_env_passes_goal_conditioned_and_flat(map1):
    check_env(PathWorldEnv(map1), skip_render_check=True)
    check_env(PathWorldEnv(map1, goal_conditioned=False), skip_render_check=True)
    check_env(PathWorldEnv(map1, render_mode="rgb_array"))


def test_registered_and_made_with_dotted_config(map1):
    env = gymnasium.make(
        "rlpath/PathWorld-v0",
        map=map1,
        config={"observation.kind": "position", "env.max_steps": 7},
    )
    obs, info = env.reset(seed=0)
    assert obs["observation"].shape == (2,)
    np.testing.assert_allclose(obs["desired_goal"], [11.0, 17.0])
    steps = 0
    while True:
        _, _, te, tr, info = env.step(np.array([-1.0, 0.0], np.float32))
        steps += 1
        if te or tr:
            break
    assert steps == 7 and tr and not te and info["steps"] == 7


def test_the_same_seed_gives_the_same_episode(map1):
    env = PathWorldEnv(map1, starts="random")
    acts = np.random.default_rng(3).uniform(-1, 1, (60, 2)).astype(np.float32)
    a, b = rollout(env, acts, 5), rollout(env, acts, 5)
    c = rollout(env, acts, 6)
    assert len(a) == len(b)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x[0]["observation"], y[0]["observation"])
        np.testing.assert_array_equal(x[-1]["position"], y[-1]["position"])
    assert not np.array_equal(a[0][0]["desired_goal"], c[0][0]["desired_goal"])


# PATHWORLD.md's world where it matters here (rlpath's defaults charge a blocked move -1, as
# any step, and limit a step's length to 1, not each component).
PAPER_REWARDS = {"env.r_collision": -10.0, "env.action_clip": "box"}


def test_a_step_follows_pathworld_rules(map1):
    env = PathWorldEnv(map1, config={"observation.kind": "position", **PAPER_REWARDS})
    obs, _ = env.reset(seed=0)
    # Clipped to max_action = 1 per component.
    obs, r, te, tr, info = env.step(np.array([5.0, 0.0], np.float32))
    np.testing.assert_allclose(info["position"], [2.0, 1.0])
    assert r == -1.0 and not info["collided"] and info["path_length"] == pytest.approx(1.0)
    # Leaving the world is blocked: the robot stays, r_collision.
    obs, r, te, tr, info = env.step(np.array([0.0, -1.0], np.float32))
    assert info["collided"] and r == -10.0
    np.testing.assert_allclose(info["position"], [2.0, 1.0])
    np.testing.assert_allclose(obs["achieved_goal"], info["position"])
    # rlpath's defaults: the same step costs what any step costs.
    env = PathWorldEnv(map1)
    env.reset(seed=0)
    env.step(np.array([1.0, 0.0], np.float32))
    _, r, _, _, info = env.step(np.array([0.0, -1.0], np.float32))
    assert info["collided"] and r == -1.0


def test_reaching_the_goal_terminates_with_success(open10):
    env = PathWorldEnv(open10)
    obs, _ = env.reset(seed=0, options={"start": (6.0, 6.0), "goal": (7.0, 6.0)})
    obs, r, te, tr, info = env.step(np.array([1.0, 0.0]))
    assert te and not tr and info["is_success"] and r == 10.0
    with pytest.raises(rlpath.ActionError, match="reset"):
        env.step(np.array([1.0, 0.0]))


def test_compute_reward_equals_the_step_reward_on_random_batches(map2):
    env = PathWorldEnv(map2, starts="random", config=PAPER_REWARDS)
    rng = np.random.default_rng(0)
    ach, des, infos, rewards = [], [], [], []
    env.reset(seed=0)
    for _ in range(3000):
        obs, r, te, tr, info = env.step(rng.uniform(-1, 1, 2))
        ach.append(obs["achieved_goal"])
        des.append(obs["desired_goal"])
        infos.append(info)
        rewards.append(r)
        if te or tr:
            env.reset()
    ach, des = np.array(ach), np.array(des)
    got = env.compute_reward(ach, des, np.array(infos, dtype=object))
    np.testing.assert_array_equal(got, np.array(rewards))
    assert {-10.0, -1.0} <= set(rewards)
    # Relabelled with the achieved goal, every transition is a success ...
    assert (env.compute_reward(ach, ach, infos) == 10.0).all()
    # ... single transitions give floats, and terminated follows the tolerance.
    assert env.compute_reward(ach[0], ach[0], infos[0]) == 10.0
    assert env.compute_terminated(ach, ach, infos).all()
    with pytest.raises(ValueError, match="same shape"):
        env.compute_reward(ach, des[:, :1], infos)


def test_movers_strike_and_end_the_episode_as_a_failure(movers_map):
    env = PathWorldEnv(movers_map, config={"observation.kind": "ego", "observation.changes": True, **PAPER_REWARDS})
    obs, _ = env.reset(seed=0)
    struck = None
    for _ in range(100):
        obs, r, te, tr, info = env.step(np.array([1.0, 0.0]))
        if te or tr:
            struck = info
            break
    assert struck is not None and struck["struck"] and not struck["is_success"]
    assert r == -10.0 and te
    # Relabelling never turns a strike into a success.
    assert env.compute_reward(obs["achieved_goal"], obs["achieved_goal"], struck) == -10.0


def test_a_family_draws_a_new_map_per_episode():
    env = PathWorldEnv(family={"family": "rooms", "width": 20.0, "height": 20.0},
                       config={"observation.kind": "ego"})
    names = set()
    for s in range(4):
        obs, info = env.reset(seed=s)
        names.add(env.map_toml())
        assert env.optimal_length > 0
    assert len(names) == 4
    check_env(env, skip_render_check=True)


def test_render_returns_the_figure(map1):
    env = PathWorldEnv(map1, render_mode="rgb_array")
    env.reset(seed=0)
    env.step(np.array([1.0, 1.0]))
    img = env.render()
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert img.std() > 0 and env.trajectory.shape == (2, 2)


@pytest.mark.parametrize(
    "kwargs, error, text",
    [
        (dict(config={"env.max_stepz": 3}), rlpath.ConfigError, "max_stepz"),
        (dict(config={"env.max_steps": 0}), rlpath.ConfigError, "max_steps"),
        (dict(config={"observation.kind": "sonar"}), rlpath.ConfigError, "sonar"),
        (dict(starts="anywhere"), rlpath.ConfigError, "starts"),
        (dict(render_mode="human"), ValueError, "render_mode"),
        (dict(config=[1, 2]), TypeError, "key=value"),
        (dict(config={"train.shaping": object()}), TypeError, "train.shaping"),
    ],
)
def test_bad_arguments_raise_naming_them(map1, kwargs, error, text):
    with pytest.raises(error, match=text):
        PathWorldEnv(map1, **kwargs)


def test_bad_maps_raise_map_errors_naming_the_file(bad_maps, tmp_path):
    with pytest.raises(rlpath.MapError, match="nowhere.toml"):
        PathWorldEnv(tmp_path / "nowhere.toml")
    for name, text in [("unreachable.toml", "unreachable"), ("nan_width.toml", "width"),
                       ("mover_negative_speed.toml", "speed"), ("syntax_error.toml", "syntax_error.toml")]:
        with pytest.raises(rlpath.MapError, match=text):
            PathWorldEnv(bad_maps / name)
    with pytest.raises(rlpath.ConfigError, match="map"):
        PathWorldEnv()


@pytest.mark.parametrize(
    "action, text",
    [
        (np.array([1.0, 0.0, 0.0]), r"shape \(2,\)"),
        (np.array([[1.0, 0.0]]), r"shape \(2,\)"),
        (np.array([1, 0]), "int64"),
        (np.array([np.nan, 0.0]), "finite|NaN"),
        (np.array([np.inf, 0.0], np.float32), "finite|inf"),
        ("left", "str"),
    ],
)
def test_bad_actions_raise_action_errors(map1, action, text):
    env = PathWorldEnv(map1)
    env.reset(seed=0)
    with pytest.raises(rlpath.ActionError, match=text):
        env.step(action)
    # The state is unchanged: a good action still works from the start (a diagonal step is
    # at most 1 long under rlpath's default `env.action_clip = "disk"`).
    obs, *_ = env.step(np.array([1.0, 1.0]))
    np.testing.assert_allclose(obs["achieved_goal"], [1.0 + 0.5**0.5] * 2)


def test_sb3_check_env_passes(map1):
    sb3 = pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.env_checker import check_env as sb3_check

    sb3_check(PathWorldEnv(map1), warn=True)
    sb3_check(PathWorldEnv(map1, goal_conditioned=False), warn=True)


def test_sb3_her_replay_buffer_trains_on_it_unchanged(open10):
    sb3 = pytest.importorskip("stable_baselines3")
    from stable_baselines3 import HerReplayBuffer, SAC

    env = PathWorldEnv(open10, starts="random")
    model = SAC("MultiInputPolicy", env, replay_buffer_class=HerReplayBuffer,
                replay_buffer_kwargs=dict(n_sampled_goal=4, goal_selection_strategy="future"),
                learning_starts=200, batch_size=64, seed=0, device="cpu", verbose=0)
    model.learn(600)
    buf = model.replay_buffer
    assert buf.size() > 0
    # Relabelled rewards come from env.compute_reward: a sampled batch holds only the
    # three reward values of PathWorld.
    batch = buf.sample(256)
    assert set(np.unique(batch.rewards.numpy())) <= {-10.0, -1.0, 10.0}


def test_a_flat_env_has_no_goal_methods(map1):
    env = PathWorldEnv(map1, goal_conditioned=False)
    assert not hasattr(env, "compute_reward")
    assert hasattr(PathWorldEnv(map1), "compute_reward")
