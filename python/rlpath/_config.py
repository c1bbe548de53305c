"""Configuration from Python: dotted keys and values, as ``rlpath train --set`` takes them."""

from __future__ import annotations

import json
import math
import os
import re
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

ConfigLike = Union[None, str, "os.PathLike[str]", Mapping[str, Any], Sequence[str]]

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def toml_value(value: Any, key: str = "value") -> str:
    """``value`` in TOML syntax (bool, int, float, str, lists, dicts as inline tables)."""
    # NumPy scalars have .item(); bool first, as bool is an int in Python.
    if hasattr(value, "item") and not isinstance(value, (list, tuple, dict, str)):
        try:
            value = value.item()
        except (TypeError, ValueError):
            pass
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v, key) for v in value) + "]"
    if isinstance(value, Mapping):
        parts = []
        for k, v in value.items():
            k = str(k)
            name = k if _BARE_KEY.match(k) else json.dumps(k)
            parts.append(f"{name} = {toml_value(v, f'{key}.{k}')}")
        return "{" + ", ".join(parts) + "}"
    raise TypeError(
        f"config key {key!r}: a value of type {type(value).__name__} has no TOML form "
        "(use bool, int, float, str, lists or dicts)"
    )


def to_sets(config: ConfigLike) -> Tuple[List[str], Optional[str]]:
    """The ``key=value`` overrides and the configuration file ``config`` stands for.

    ``config`` is ``None``; a path to a TOML configuration file; a mapping of dotted keys
    to values (``{"observation.kind": "position", "env.max_steps": 100}``; a value may be a
    dict, written as an inline table); or a sequence of ``"key=value"`` strings.
    """
    if config is None:
        return [], None
    if isinstance(config, (str, os.PathLike)):
        return [], os.fspath(config)
    if isinstance(config, Mapping):
        sets = []
        for key, value in config.items():
            if not isinstance(key, str) or not key:
                raise TypeError(f"config keys are dotted strings, found {key!r}")
            sets.append(f"{key}={toml_value(value, key)}")
        return sets, None
    if isinstance(config, Sequence):
        sets = []
        for s in config:
            if not isinstance(s, str) or "=" not in s:
                raise TypeError(f"config: expected 'key=value' strings, found {s!r}")
            sets.append(s)
        return sets, None
    raise TypeError(
        "config: expected None, a TOML file path, a dict of dotted keys or 'key=value' "
        f"strings, found {type(config).__name__}"
    )


def family_sets(family: Union[None, str, Mapping[str, Any]]) -> List[str]:
    """``family="rooms"`` or ``family={"family": "rooms", "width": 30.0}`` as ``maps.*`` keys."""
    if family is None:
        return []
    if isinstance(family, str):
        return [f"maps.family={json.dumps(family)}"]
    if isinstance(family, Mapping):
        if "family" not in family:
            raise ValueError("family: a dict needs its 'family' key (sparse, clutter, rooms, maze, doors, crossing)")
        return [f"maps.{k}={toml_value(v, f'maps.{k}')}" for k, v in family.items()]
    raise TypeError(f"family: expected a name or a dict, found {type(family).__name__}")


def parse_toml(text: str) -> Dict[str, Any]:
    """``text`` read as TOML (``tomllib``; ``tomli``, a dependency there, before 3.11)."""
    try:
        import tomllib  # type: ignore[import-not-found]
    except ImportError:  # Python < 3.11
        import tomli as tomllib  # type: ignore[no-redef]
    return tomllib.loads(text)
