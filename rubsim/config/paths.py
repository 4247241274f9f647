"""Dotted paths into a rig-file table: ``"shaft.2.outer_diameter"``, list entries from 1.

One set of rules for every caller (the calibration's parameters, the sweep's axes). Light on
purpose: a sweep worker uses it without importing :mod:`rubsim.calibrate` (scipy.optimize,
matplotlib: 2.6 s). Each caller names its own error type and message prefix.
"""

from __future__ import annotations

import copy
from typing import Any


def _step(node: Any, token: str, path: str, error: type[Exception], prefix: str
          ) -> tuple[Any, Any]:
    """(container, key) for ``token`` in ``node``: a list entry from 1, or a mapping key."""
    if isinstance(node, list):
        if not token.isdigit() or not 1 <= int(token) <= len(node):
            raise error(f"{prefix}{path}: {token!r} is not an entry 1..{len(node)} of a list")
        return node, int(token) - 1
    if isinstance(node, dict):
        if token not in node:
            raise error(f"{prefix}{path}: no key {token!r} (keys: {', '.join(node)})")
        return node, token
    raise error(f"{prefix}{path}: cannot descend into {type(node).__name__} at {token!r}")


def get_path(data: Any, path: str, error: type[Exception] = KeyError, prefix: str = "") -> Any:
    """The value at a dotted path in a raw rig table or a validated schema object.

    Parameters
    ----------
    data : dict or pydantic model
        The raw TOML table (values as written, possibly with units) or the validated
        :class:`~rubsim.config.schema.RigFile` (values in SI).
    path : str
        Dotted path, list entries counted from 1.
    error : exception type
        Raised, with one line naming the path, when the path does not exist.
    prefix : str
        Put before the path in the message (``"--vary "``).

    Returns
    -------
    Any
        The value there.
    """
    node: Any = data
    for token in path.split("."):
        fields = getattr(type(node), "model_fields", None)
        if fields is not None:  # a pydantic model
            if token not in fields:
                raise error(f"{prefix}{path}: {type(node).__name__} has no field {token!r}")
            node = getattr(node, token)
            continue
        container, key = _step(node, token, path, error, prefix)
        node = container[key]
    return node


def set_path(data: dict, path: str, value: Any, error: type[Exception] = KeyError,
             prefix: str = "") -> dict:
    """A deep copy of a raw rig table with ``value`` at ``path``.

    Parameters
    ----------
    data : dict
        The raw TOML table.
    path : str
        Dotted path, list entries counted from 1; the containers must exist, the last key
        may be new (a field left at its schema default).
    value : Any
        The new value (a number is read as SI, a text may carry its unit).
    error : exception type
        Raised, with one line naming the path, when a container does not exist.
    prefix : str
        Put before the path in the message.

    Returns
    -------
    dict
        The changed copy.
    """
    out = copy.deepcopy(data)
    tokens = path.split(".")
    node: Any = out
    for token in tokens[:-1]:
        container, key = _step(node, token, path, error, prefix)
        node = container[key]
    if isinstance(node, dict):
        node[tokens[-1]] = value
        return out
    container, key = _step(node, tokens[-1], path, error, prefix)
    container[key] = value
    return out
