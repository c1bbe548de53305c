"""A Stable-Baselines3 ``VecEnv`` over rlpath's vector environment (needs stable-baselines3)."""

from __future__ import annotations

from typing import Any, List, Optional, Sequence

import numpy as np

from .vector import PathWorldVecEnv

try:
    from stable_baselines3.common.vec_env.base_vec_env import VecEnv
except ImportError as e:  # pragma: no cover - exercised only without SB3
    raise ImportError(
        "rlpath.sb3 needs stable-baselines3 (pip install stable-baselines3)"
    ) from e


class PathWorldSB3VecEnv(VecEnv):
    """``PathWorldVecEnv`` as Stable-Baselines3 expects a vector environment: observations
    and actions as NumPy arrays, a list of info dicts, ``terminal_observation`` and
    ``TimeLimit.truncated`` in the info of an instance whose episode just ended (reset in
    the same step, as SB3 does). Takes the arguments of ``PathWorldVecEnv``.
    """

    def __init__(self, num_envs: int, **kwargs: Any) -> None:
        self.venv = PathWorldVecEnv(num_envs, **kwargs)
        super().__init__(
            num_envs,
            self.venv.single_observation_space,
            self.venv.single_action_space,
        )
        self._actions: Optional[np.ndarray] = None
        self._seed: Optional[int] = None

    def reset(self) -> np.ndarray:
        obs, _ = self.venv.reset(seed=self._seed)
        self._seed = None
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self):
        obs, reward, terminated, truncated, infos = self.venv.step(self._actions)
        done = terminated | truncated
        out: List[dict] = [{} for _ in range(self.num_envs)]
        if done.any():
            final = infos["final_obs"]
            fi = infos["final_info"]
            for i in np.flatnonzero(done):
                out[i] = {
                    "terminal_observation": final[i],
                    "TimeLimit.truncated": bool(truncated[i]),
                    "is_success": bool(fi["is_success"][i]),
                    "path_length": float(fi["path_length"][i]),
                }
        return obs, reward.astype(np.float32), done, out

    def seed(self, seed: Optional[int] = None) -> Sequence[Optional[int]]:
        self._seed = seed
        return [seed] * self.num_envs

    def close(self) -> None:
        pass

    def get_attr(self, attr_name: str, indices: Any = None) -> List[Any]:
        return [getattr(self.venv, attr_name)] * len(self._indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *args: Any, indices: Any = None, **kwargs: Any) -> List[Any]:
        fn = getattr(self.venv, method_name)
        return [fn(*args, **kwargs) for _ in self._indices(indices)]

    def env_is_wrapped(self, wrapper_class: Any, indices: Any = None) -> List[bool]:
        return [False] * len(self._indices(indices))

    def _indices(self, indices: Any) -> Sequence[int]:
        if indices is None:
            return range(self.num_envs)
        if isinstance(indices, int):
            return [indices]
        return list(indices)
