"""``train``: rlpath's trainer from Python."""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Dict, Optional, Union

from . import _rlpath
from ._config import ConfigLike, to_sets

PathLike = Union[str, "os.PathLike[str]"]
Record = Dict[str, Any]


def train(
    algo: Optional[str] = None,
    map: Optional[PathLike] = None,
    config: ConfigLike = None,
    seed: Optional[int] = None,
    episodes: Optional[int] = None,
    out: PathLike = "runs",
    callback: Optional[Callable[[Record], Optional[bool]]] = None,
    threads: Optional[int] = None,
    resume: Optional[PathLike] = None,
    figures: bool = True,
) -> Dict[str, Any]:
    """Train one run exactly as ``rlpath train`` does: the same run directory under ``out``
    (``config.toml``, ``map.toml``, ``episodes.csv``, ``evals.csv``, ``summary.json``,
    checkpoint, ``path.png`` and ``curves.png``), the same results for the same seed and
    thread count. The interpreter is released while it trains.

    Args:
        algo: ``her-sac`` (rlpath's default algorithm), ``sac``, ``sac-v1``, ``td3``,
            ``ddpg`` and their ``her-`` forms. Or ``algo`` in ``config``.
        map: a map file; leave it out for a configuration with a ``[maps]`` section.
        config: a TOML configuration file, a dict of dotted keys, or ``"key=value"``
            strings, over rlpath's defaults (as ``--config`` and ``--set``).
        seed, episodes: as ``--seed`` and ``--episodes``.
        callback: called with each record: ``{"kind": "episode", ...}`` after every
            training episode (the columns of ``episodes.csv``) and ``{"kind": "eval",
            ...}`` after every evaluation (``evals.csv``); a resumed run first hands over
            the records it had up to its checkpoint, as ``"resumed_episode"`` and
            ``"resumed_eval"``. Returning ``False`` stops the run
            at the next episode boundary; it is then saved (``summary["complete"]`` is
            false) and can be resumed. An exception in the callback stops it the same way
            and is raised once the run is saved; so is Ctrl-C.
        threads: threads per update (default: 2 on a machine of two cores or more).
        resume: an interrupted run's directory to go on from its last checkpoint (then
            leave out ``algo``, ``map``, ``config``, ``seed`` and ``episodes``).
        figures: draw ``path.png`` and ``curves.png`` at the end.

    Returns:
        the run's summary (``summary.json``) with ``run_dir``.
    """
    sets, config_file = to_sets(config)
    if seed is not None:
        if not isinstance(seed, int) or seed < 0:
            raise ValueError(f"seed: expected a non-negative int, found {seed!r}")
        sets.append(f"seed={seed}")
    if episodes is not None:
        if not isinstance(episodes, int) or episodes < 1:
            raise ValueError(f"episodes: expected a positive int, found {episodes!r}")
        sets.append(f"episodes={episodes}")
    if map is not None and not os.path.exists(os.fspath(map)):
        raise _rlpath.MapError(f"{os.fspath(map)}: no such map file")
    if resume is not None and (sets or config_file or algo or map):
        raise ValueError(
            "resume: a resumed run keeps its own algorithm, map and configuration; leave "
            "out algo, map, config, seed and episodes"
        )
    native_cb = None
    if callback is not None:
        if not callable(callback):
            raise TypeError("callback: expected a callable taking one record dict")

        def native_cb(kind: str, text: str) -> Optional[bool]:
            record = json.loads(text)
            record["kind"] = kind
            return callback(record)

    text, run_dir = _rlpath.train(
        algo,
        None if map is None else os.fspath(map),
        sets,
        config_file,
        os.fspath(out),
        native_cb,
        threads,
        None if resume is None else os.fspath(resume),
        figures,
    )
    summary = json.loads(text)
    summary["run_dir"] = os.fspath(run_dir)
    return summary
