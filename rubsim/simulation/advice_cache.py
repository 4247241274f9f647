"""The pre-run time-step warnings, remembered on disk per rig, speed, time step and contact.

Checking the time step solves 40 modes and the contact mode: ~0.1-0.2 s of every run that
only repeats the same warnings for the same rig, speed and dt. The messages are kept as JSON
in ``$RUBSIM_CACHE_DIR`` (default ``$XDG_CACHE_HOME/rubsim`` or ``~/.cache/rubsim``) under a
key made of the rig's content hash (after the per-run overrides), the start speed, dt, the
contact, and a fingerprint of rubsim's own source files (their sizes and modification times,
so an edited or reinstalled rubsim never reuses old advice); ``RUBSIM_CACHE_DIR=off`` switches the cache off. A cache that
cannot be read or written is ignored.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import warnings
from collections.abc import Callable
from pathlib import Path

import rubsim


def cache_dir() -> Path | None:
    """Where the cache lives (None when switched off)."""
    env = os.environ.get("RUBSIM_CACHE_DIR")
    if env == "off":
        return None
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "rubsim"


@functools.cache
def code_fingerprint() -> str:
    """A digest of the size and modification time of every module of the installed rubsim."""
    root = Path(rubsim.__file__).parent
    digest = hashlib.sha256(rubsim.__version__.encode())
    for path in sorted(root.rglob("*.py")):
        st = path.stat()
        digest.update(f"{path.relative_to(root)}:{st.st_size}:{st.st_mtime_ns};".encode())
    return digest.hexdigest()


def cached_warnings(key_parts: tuple, compute: Callable[[], None]) -> list[str]:
    """Issue the warnings ``compute()`` issues, computing them only on a cache miss.

    Parameters
    ----------
    key_parts : tuple
        What the warnings depend on (JSON-serialisable).
    compute : callable
        Runs the checks; its ``UserWarning``\\ s are recorded and re-issued.

    Returns
    -------
    list of str
        The messages.
    """
    folder = cache_dir()
    key = hashlib.sha256(json.dumps([code_fingerprint(), *key_parts]).encode()).hexdigest()
    path = folder / f"advice-{key[:24]}.json" if folder is not None else None
    messages = None
    if path is not None:
        try:
            messages = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            messages = None
    if messages is None:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            compute()
        messages = [str(w.message) for w in caught if issubclass(w.category, UserWarning)]
        if path is not None:
            try:
                from rubsim.atomic import write_text_atomic

                write_text_atomic(path, json.dumps(messages))
            except OSError:
                pass
    for text in messages:
        warnings.warn(text, UserWarning, stacklevel=4)
    return messages
