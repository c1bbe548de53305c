"""rlpath from Python: PathWorld as gymnasium environments at native speed, rlpath's
trainer and policies.

- :class:`PathWorldEnv`: a goal-conditioned ``gymnasium.Env`` (registered as
  ``rlpath/PathWorld-v0``);
- :class:`PathWorldVecEnv`: a ``gymnasium.vector.VectorEnv`` stepped natively
  (``rlpath.sb3.PathWorldSB3VecEnv`` for Stable-Baselines3);
- :func:`train`: one training run, as ``rlpath train``;
- :class:`Policy`: a trained actor (``Policy.load(run_dir)``, ``Policy.navigator()``);
- ``python -m rlpath.tune SWEEP.toml``: hyperparameter sweeps on Ray Tune.

Errors are ``rlpath.RlpathError`` (a ``ValueError``): ``ConfigError``, ``MapError``,
``ActionError``, ``RunError``, each naming the key, file or argument.
"""

from ._rlpath import (
    ActionError,
    ConfigError,
    MapError,
    RlpathError,
    RunError,
    __version__,
)
from .env import PathWorldEnv
from .policy import Policy
from .training import train
from .vector import PathWorldVecEnv

__all__ = [
    "PathWorldEnv",
    "PathWorldVecEnv",
    "Policy",
    "train",
    "RlpathError",
    "ConfigError",
    "MapError",
    "ActionError",
    "RunError",
    "__version__",
]


def _register() -> None:
    import gymnasium

    if "rlpath/PathWorld-v0" not in gymnasium.registry:
        gymnasium.register(
            id="rlpath/PathWorld-v0",
            entry_point="rlpath.env:PathWorldEnv",
            disable_env_checker=False,
        )


_register()
