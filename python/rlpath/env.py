"""``PathWorldEnv``: PathWorld as a goal-conditioned ``gymnasium.Env``."""

from __future__ import annotations

import os
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import gymnasium
import numpy as np
from gymnasium import spaces

from . import _rlpath
from ._config import ConfigLike, family_sets, parse_toml, to_sets

PathLike = Union[str, "os.PathLike[str]"]


def _goal_space(size: Optional[Tuple[float, float]]) -> spaces.Box:
    if size is None:  # maps of several sizes
        return spaces.Box(0.0, np.inf, shape=(2,), dtype=np.float64)
    return spaces.Box(np.zeros(2), np.array(size, dtype=np.float64), dtype=np.float64)


class _GoalOnly:
    """A method that exists only on goal-conditioned environments: Stable-Baselines3 takes
    any environment with ``compute_reward`` for a goal environment, which needs ``Dict``
    observations; on a ``goal_conditioned=False`` one the attribute is absent."""

    def __init__(self, fn: Any) -> None:
        self.fn = fn
        self.__doc__ = fn.__doc__

    def __get__(self, obj: Any, objtype: Any = None) -> Any:
        if obj is not None and not obj.__dict__.get("goal_conditioned", True):
            raise AttributeError(
                f"{self.fn.__name__}: only for goal_conditioned=True environments"
            )
        return self.fn.__get__(obj, objtype)


class PathWorldEnv(gymnasium.Env):
    """The point robot of PathWorld (docs/PATHWORLD.md) on a map file or a map family.

    Args:
        map: a map file (TOML or MovingAI ``.map``). Leave it out with ``family=`` or with
            ``maps.*`` keys in ``config``.
        config: rlpath's configuration, as ``rlpath train --set`` takes it: a dict of dotted
            keys (``{"observation.kind": "position", "env.max_steps": 100}``), a TOML
            configuration file, or ``"key=value"`` strings. rlpath's defaults fill the rest
            (the same defaults as ``rlpath train``, so a policy trained there sees here what
            it saw in training).
        family: a generated map family for every episode: its name (``"rooms"``) or its
            ``[maps]`` keys as a dict (``{"family": "doors", "width": 30.0}``).
        starts: ``"map"`` (the map's start and goal: the paper's task), ``"random"`` (a
            free, reachable pair at least 2 apart) or ``"train"`` (the configuration's
            training distribution of starts). Families draw their own pairs.
        goal_conditioned: a ``Dict`` observation with ``observation``, ``achieved_goal``
            and ``desired_goal`` (the goals in world units), for hindsight relabelling
            (Stable-Baselines3's ``HerReplayBuffer``); ``False`` gives rlpath's own input
            vector as a ``Box`` (what ``rlpath.Policy.act`` takes).
        render_mode: ``"rgb_array"``: ``render()`` returns rlpath's figure of the episode so
            far (map, path, robot, movers) as an (H, W, 3) ``uint8`` array.

    ``info`` of every step: ``position`` (world units), ``collided`` (a blocked move),
    ``struck`` (a mover hit the robot: the episode ends, a failure), ``is_success`` (the
    goal reached), ``path_length`` and ``steps`` so far. ``reset(options={"start": (x, y),
    "goal": (x, y)})`` starts from a chosen pair on the current map.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        map: Optional[PathLike] = None,
        config: ConfigLike = None,
        family: Union[None, str, Mapping[str, Any]] = None,
        starts: str = "map",
        goal_conditioned: bool = True,
        render_mode: Optional[str] = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode: expected None or 'rgb_array', found {render_mode!r}"
            )
        sets, config_file = to_sets(config)
        sets = family_sets(family) + sets
        map_path = None if map is None else os.fspath(map)
        if map_path is not None and not os.path.exists(map_path):
            raise _rlpath.MapError(f"{map_path}: no such map file")
        self._world = _rlpath.World(map_path, sets, config_file, starts, None)
        self.render_mode = render_mode
        self.goal_conditioned = bool(goal_conditioned)
        w = self._world
        low, high = w.observation_bounds
        m = w.max_action
        self.action_space = spaces.Box(-m, m, shape=(2,), dtype=np.float32)
        if self.goal_conditioned:
            goal = _goal_space(w.world_size)
            self.observation_space = spaces.Dict(
                {
                    "observation": spaces.Box(
                        np.array(low, dtype=np.float32),
                        np.array(high, dtype=np.float32),
                        dtype=np.float32,
                    ),
                    "achieved_goal": goal,
                    "desired_goal": goal,
                }
            )
        else:
            n = w.obs_dim
            lo = np.full(n, -1.0, dtype=np.float32)
            hi = np.full(n, 1.0, dtype=np.float32)
            lo[: len(low)] = low
            hi[: len(high)] = high
            self.observation_space = spaces.Box(lo, hi, dtype=np.float32)

    # -- the gymnasium API -------------------------------------------------------------

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[Any, Dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None and not (isinstance(seed, (int, np.integer)) and seed >= 0):
            raise ValueError(f"seed: expected a non-negative int, found {seed!r}")
        options = options or {}
        unknown = set(options) - {"start", "goal"}
        if unknown:
            raise ValueError(f"options: unknown keys {sorted(unknown)} (known: start, goal)")
        if "start" in options or "goal" in options:
            if "start" not in options or "goal" not in options:
                raise ValueError("options: give both 'start' and 'goal'")
            start = tuple(float(v) for v in options["start"])
            goal = tuple(float(v) for v in options["goal"])
            if seed is not None:
                self._world.reset(int(seed))
            obs, ag, dg = self._world.reset_to(start, goal)
        else:
            obs, ag, dg = self._world.reset(None if seed is None else int(seed))
        info = {
            "position": ag.copy(),
            "collided": False,
            "struck": False,
            "is_success": False,
            "path_length": 0.0,
            "steps": 0,
        }
        return self._obs(obs, ag, dg), info

    def step(self, action: Any) -> Tuple[Any, float, bool, bool, Dict[str, Any]]:
        obs, ag, dg, reward, terminated, truncated, collided, struck, length, steps = (
            self._world.step(action)
        )
        info = {
            "position": ag.copy(),
            "collided": collided,
            "struck": struck,
            "is_success": terminated and not struck,
            "path_length": length,
            "steps": steps,
        }
        return self._obs(obs, ag, dg), reward, terminated, truncated, info

    def render(self) -> Optional[np.ndarray]:
        if self.render_mode == "rgb_array":
            return self._world.render_rgb()
        if self.render_mode is None:
            gymnasium.logger.warn(
                "render() without a render_mode: make the env with render_mode='rgb_array'"
            )
        return None

    # -- goal-conditioned helpers (the gymnasium-robotics GoalEnv interface) ----------

    @_GoalOnly
    def compute_reward(self, achieved_goal: Any, desired_goal: Any, info: Any) -> Any:
        """The step reward for achieved and desired goals (world units), on batches.

        ``info`` is a step's ``info`` dict, a sequence or array of them (as
        Stable-Baselines3's ``HerReplayBuffer`` passes), or ``None`` (no collisions). A
        blocked move costs ``r_collision`` unless the goal is reached; a mover's strike
        always does.
        """
        a = np.asarray(achieved_goal, dtype=np.float64)
        d = np.asarray(desired_goal, dtype=np.float64)
        if a.shape != d.shape or a.shape[-1:] != (2,):
            raise ValueError(
                "compute_reward: achieved_goal and desired_goal must have the same shape "
                f"(..., 2), found {a.shape} and {d.shape}"
            )
        batch = a.shape[:-1]
        n = int(np.prod(batch)) if batch else 1
        collided, struck = _flags(info, n)
        r = self._world.compute_reward(a.reshape(n, 2), d.reshape(n, 2), collided, struck)
        return float(r[0]) if not batch else r.reshape(batch)

    @_GoalOnly
    def compute_terminated(self, achieved_goal: Any, desired_goal: Any, info: Any) -> Any:
        """Whether the goal is reached (or a mover struck), on batches as compute_reward."""
        a = np.asarray(achieved_goal, dtype=np.float64)
        d = np.asarray(desired_goal, dtype=np.float64)
        reached = np.linalg.norm(a - d, axis=-1) <= self._world.goal_tolerance
        batch = a.shape[:-1]
        _, struck = _flags(info, int(np.prod(batch)) if batch else 1)
        if not batch:
            return bool(reached or struck[0])
        return reached | struck.reshape(batch)

    @_GoalOnly
    def compute_truncated(self, achieved_goal: Any, desired_goal: Any, info: Any) -> Any:
        """Truncation depends on the step count alone, never on the goals: all False."""
        a = np.asarray(achieved_goal)
        return np.zeros(a.shape[:-1], dtype=bool) if a.ndim > 1 else False

    # -- rlpath extras ----------------------------------------------------------------

    def agent_input(self) -> np.ndarray:
        """rlpath's input vector in the current state (what ``rlpath.Policy.act`` takes)."""
        return self._world.agent_input()

    @property
    def trajectory(self) -> np.ndarray:
        """The episode's positions so far, one row per time step, world units."""
        return np.array(self._world.trajectory, dtype=np.float64).reshape(-1, 2)

    @property
    def optimal_length(self) -> float:
        """The exact shortest path's length from this episode's start to its goal."""
        return self._world.optimal_length

    @property
    def step_limit(self) -> int:
        return self._world.step_limit

    @property
    def map_name(self) -> str:
        return self._world.map_name

    @property
    def config(self) -> Dict[str, Any]:
        """The resolved configuration (as a run's ``config.toml``), as a dict."""
        return parse_toml(self._world.config_toml)

    @property
    def config_toml(self) -> str:
        return self._world.config_toml

    def map_toml(self) -> str:
        """The current map as a map file's TOML."""
        return self._world.map_toml()

    # -- internals --------------------------------------------------------------------

    def _obs(self, obs: np.ndarray, ag: np.ndarray, dg: np.ndarray) -> Any:
        if self.goal_conditioned:
            return {"observation": obs, "achieved_goal": ag, "desired_goal": dg}
        return self._world.agent_input()


def _flags(info: Any, n: int) -> Tuple[np.ndarray, np.ndarray]:
    """``collided`` and ``struck`` of ``n`` transitions from their info dict(s)."""
    if info is None:
        return np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    if isinstance(info, Mapping):
        infos = [info] * n if n != 1 else [info]
    else:
        infos = list(np.asarray(info, dtype=object).reshape(-1))
        if len(infos) != n:
            raise ValueError(f"compute_reward: {len(infos)} info dicts for {n} goals")
    collided = np.fromiter((bool(i.get("collided", False)) for i in infos), bool, count=n)
    struck = np.fromiter((bool(i.get("struck", False)) for i in infos), bool, count=n)
    return collided, struck
