"""Type stubs of the native module (python/src/)."""

from os import PathLike
from typing import Any, Callable, List, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import NDArray

__version__: str

class RlpathError(ValueError): ...
class ConfigError(RlpathError): ...
class MapError(RlpathError): ...
class ActionError(RlpathError): ...
class RunError(RlpathError): ...

_Path = Union[str, PathLike[str]]
_Obs = Tuple[NDArray[np.float32], NDArray[np.float64], NDArray[np.float64]]

class World:
    def __init__(
        self,
        map: Optional[_Path] = None,
        sets: Sequence[str] = ...,
        config_file: Optional[_Path] = None,
        starts: str = "map",
        seed: Optional[int] = None,
    ) -> None: ...
    def reset(self, seed: Optional[int] = None) -> _Obs: ...
    def reset_to(self, start: Tuple[float, float], goal: Tuple[float, float]) -> _Obs: ...
    def step(
        self, action: Any
    ) -> Tuple[
        NDArray[np.float32], NDArray[np.float64], NDArray[np.float64],
        float, bool, bool, bool, bool, float, int,
    ]: ...
    def agent_input(self) -> NDArray[np.float32]: ...
    def compute_reward(
        self,
        achieved: NDArray[np.float64],
        desired: NDArray[np.float64],
        collided: NDArray[np.bool_],
        struck: Optional[NDArray[np.bool_]] = None,
    ) -> NDArray[np.float64]: ...
    def render_rgb(self) -> NDArray[np.uint8]: ...
    def map_toml(self) -> str: ...
    obs_dim: int
    observation_dim: int
    max_action: float
    observation_bounds: Tuple[List[float], List[float]]
    world_size: Optional[Tuple[float, float]]
    map_size: Tuple[float, float]
    map_name: str
    step_limit: int
    goal_tolerance: float
    optimal_length: float
    rewards: Tuple[float, float, float]
    trajectory: List[Tuple[float, float]]
    config_toml: str

class VecWorld:
    def __init__(
        self,
        n: int,
        map: Optional[_Path] = None,
        sets: Sequence[str] = ...,
        config_file: Optional[_Path] = None,
        starts: str = "map",
        seed: Optional[int] = None,
    ) -> None: ...
    def reset(self, seed: Optional[int] = None) -> NDArray[np.float32]: ...
    def step(
        self, actions: Any
    ) -> Tuple[
        NDArray[np.float32], NDArray[np.float64], NDArray[np.bool_], NDArray[np.bool_],
        NDArray[np.float32], NDArray[np.bool_], NDArray[np.bool_], NDArray[np.uint32],
        NDArray[np.float64],
    ]: ...
    def positions(self) -> NDArray[np.float64]: ...
    num_envs: int
    obs_dim: int
    max_action: float
    observation_bounds: Tuple[List[float], List[float]]
    engine: str
    config_toml: str

class Policy:
    @staticmethod
    def load(dir: _Path) -> "Policy": ...
    @staticmethod
    def navigator(name: str = "static") -> "Policy": ...
    def act(self, obs: Any, explore: bool = False, seed: Optional[int] = None) -> NDArray[np.float32]: ...
    def tensors(self, prefix: str = "actor.") -> List[Tuple[str, NDArray[np.float32]]]: ...
    obs_dim: int
    algo: str
    max_action: float
    transferable: bool
    config_toml: str
    dir: Optional[str]

def train(
    algo: Optional[str] = None,
    map: Optional[_Path] = None,
    sets: Sequence[str] = ...,
    config_file: Optional[_Path] = None,
    out: _Path = "runs",
    callback: Optional[Callable[[str, str], Optional[bool]]] = None,
    threads: Optional[int] = None,
    resume: Optional[_Path] = None,
    figures: bool = True,
) -> Tuple[str, str]: ...
def resolve_config(sets: Sequence[str], config_file: Optional[_Path] = None, algo: Optional[str] = None) -> str: ...
def env_sets(config_toml: str) -> List[str]: ...
