"""``PathWorldVecEnv``: many PathWorld instances stepped in one native call."""

from __future__ import annotations

import os
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _rlpath
from ._config import ConfigLike, family_sets, parse_toml, to_sets

PathLike = Union[str, "os.PathLike[str]"]


class PathWorldVecEnv(VectorEnv):
    """``num_envs`` PathWorld instances as a ``gymnasium.vector.VectorEnv``.

    Observations are rlpath's input vectors, shape ``(num_envs, obs_dim)`` float32 (what
    ``rlpath.Policy.act`` takes); actions ``(num_envs, 2)`` float32 or float64 in world
    units. Autoreset is ``SAME_STEP`` (declared in ``metadata["autoreset_mode"]``): an
    instance whose episode ends is reset within the same ``step``, which returns its new
    first observation; the last one is ``infos["final_obs"][i]`` (a float array of shape
    ``(num_envs, obs_dim)``, rows valid where ``infos["_final_obs"]``), and
    ``infos["final_info"]`` holds ``is_success``, ``path_length`` and ``steps`` of the
    ended episodes. Every step's ``infos`` has ``collided`` and ``struck``.

    The arguments are those of ``rlpath.PathWorldEnv``. On one map with the paper's
    position observation and no movers, the instances are stepped by
    rlpath's struct-of-arrays engine (SIMD collision tests); otherwise one native world
    per instance, in a native loop. ``engine`` says which. No Python runs per instance.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        map: Optional[PathLike] = None,
        config: ConfigLike = None,
        family: Union[None, str, Mapping[str, Any]] = None,
        starts: str = "map",
        seed: Optional[int] = None,
    ) -> None:
        if not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs: expected a positive int, found {num_envs!r}")
        sets, config_file = to_sets(config)
        sets = family_sets(family) + sets
        map_path = None if map is None else os.fspath(map)
        if map_path is not None and not os.path.exists(map_path):
            raise _rlpath.MapError(f"{map_path}: no such map file")
        self._vec = _rlpath.VecWorld(int(num_envs), map_path, sets, config_file, starts, seed)
        self.num_envs = int(num_envs)
        low, high = self._vec.observation_bounds
        m = self._vec.max_action
        self.single_observation_space = spaces.Box(
            np.array(low, dtype=np.float32), np.array(high, dtype=np.float32), dtype=np.float32
        )
        self.single_action_space = spaces.Box(-m, m, shape=(2,), dtype=np.float32)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        if options:
            raise ValueError("options: the vector environment takes none")
        if seed is not None:
            self._np_random, self._np_random_seed = _seeding(seed)
        obs = self._vec.reset(None if seed is None else int(seed))
        return obs, {}

    def step(
        self, actions: Any
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        obs, reward, terminated, truncated, final_obs, collided, struck, steps, length = (
            self._vec.step(actions)
        )
        infos: Dict[str, Any] = {"collided": collided, "struck": struck}
        ended = terminated | truncated
        if ended.any():
            infos["final_obs"] = final_obs
            infos["_final_obs"] = ended
            infos["final_info"] = {
                "is_success": terminated & ~struck,
                "_is_success": ended,
                "path_length": length,
                "_path_length": ended,
                "steps": steps,
                "_steps": ended,
            }
            infos["_final_info"] = ended
        return obs, reward, terminated, truncated, infos

    def positions(self) -> np.ndarray:
        """Every instance's position, shape (num_envs, 2), world units."""
        return self._vec.positions()

    @property
    def engine(self) -> str:
        """``"simd"`` or ``"loop"`` (see the class docs)."""
        return self._vec.engine

    @property
    def config(self) -> Dict[str, Any]:
        return parse_toml(self._vec.config_toml)

    def close_extras(self, **kwargs: Any) -> None:
        pass


def _seeding(seed: int):
    from gymnasium.utils import seeding

    rng, s = seeding.np_random(seed)
    return rng, s
