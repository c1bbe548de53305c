"""``Policy``: a trained rlpath actor on NumPy batches."""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from . import _rlpath
from ._config import parse_toml

PathLike = Union[str, "os.PathLike[str]"]


class Policy:
    """The actor of a run directory (``rlpath train``'s, or ``rlpath.train``'s), a policy
    directory, or the bundled navigator (:meth:`navigator`).

    ``act(obs)`` takes rlpath's input vectors, shape ``(obs_dim,)`` or ``(n, obs_dim)``
    (what ``PathWorldEnv(..., goal_conditioned=False)`` and ``PathWorldVecEnv`` observe,
    or ``env.agent_input()``), and returns actions in world units, shape ``(2,)`` or
    ``(n, 2)``: the greedy policy, or with ``explore=True`` a sample of its exploration.
    """

    def __init__(self, native: "_rlpath.Policy") -> None:
        self._p = native

    @classmethod
    def load(cls, run_or_policy_dir: PathLike, best: bool = False) -> "Policy":
        """The actor of the directory's checkpoint; with ``best=True``, of the run's best
        evaluated policy (``best.safetensors``: its shortest successful greedy path, which
        the summary's ``best_path_length`` gives)."""
        path = os.fspath(run_or_policy_dir)
        if not os.path.isdir(path):
            raise _rlpath.RunError(f"{path}: not a run or policy directory (no such directory)")
        return cls(_rlpath.Policy.load(path, best))

    @classmethod
    def navigator(cls, name: str = "static") -> "Policy":
        """A bundled navigator, built into the package: ``"static"`` (policies/navigator,
        trained over map families with the transferable ``ego`` observation) or
        ``"movers"`` (policies/navigator-movers, trained among moving obstacles). Run it
        with the environment configured as it was trained (``PathWorldEnv(map,
        config=policy.env_config(), goal_conditioned=False)``)."""
        return cls(_rlpath.Policy.navigator(name))

    def act(self, obs: Any, explore: bool = False, seed: Optional[int] = None) -> np.ndarray:
        return self._p.act(obs, explore, seed)

    __call__ = act

    @property
    def obs_dim(self) -> int:
        return self._p.obs_dim

    @property
    def algo(self) -> str:
        return self._p.algo

    @property
    def max_action(self) -> float:
        return self._p.max_action

    @property
    def transferable(self) -> bool:
        """Whether its inputs carry over to maps it was not trained on (``ego``)."""
        return self._p.transferable

    @property
    def dir(self) -> Optional[str]:
        d = self._p.dir
        return None if d is None else os.fspath(d)

    @property
    def config_toml(self) -> str:
        return self._p.config_toml

    @property
    def config(self) -> Dict[str, Any]:
        """The run's configuration (Python 3.11+; ``{}`` before, see ``config_toml``)."""
        return parse_toml(self._p.config_toml)

    def env_config(self) -> List[str]:
        """The run's ``env`` and ``observation`` settings as ``key=value`` strings: give them
        to ``PathWorldEnv(config=...)`` so the environment shows what training showed."""
        toml = self._p.config_toml
        return _rlpath.env_sets(toml)

    def tensors(self, prefix: str = "actor.") -> List[Tuple[str, np.ndarray]]:
        """The actor's tensors by name (float32), in order: see examples/torch_actor.py.
        With ``sac.policy_average`` below 1 the greedy action is the averaged actor's:
        ``prefix="actor_average."``."""
        return self._p.tensors(prefix)

    def __repr__(self) -> str:
        where = self.dir or "the bundled navigator"
        return f"Policy({self.algo}, obs_dim={self.obs_dim}, from {where})"
