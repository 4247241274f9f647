"""Shared test set-up.

- Helper modules in tests/ (``synthetic.py``: synthetic runs for the report, plot, study and
  CLI tests) are importable by name: ``pythonpath = ["tests"]`` in pyproject.toml's
  ``[tool.pytest.ini_options]``; no test edits ``sys.path``.
- Markers (pyproject.toml): ``slow`` for the longer physics checks, ``nojit`` for the small
  subset that ``.ci/run`` runs a second time with ``NUMBA_DISABLE_JIT=1``, so that coverage
  sees the numba kernels' Python source.
- Fixtures: the built-in rigs, loaded once per session.
"""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def modarot():
    """The built-in MODAROT-like rig (rubsim/rigs/modarot.toml)."""
    from rubsim.config.loader import load_rig

    return load_rig("modarot")


@pytest.fixture(scope="session")
def two_disk():
    """The built-in two-disk rig on short journal bearings (rubsim/rigs/two_disk.toml)."""
    from rubsim.config.loader import load_rig

    return load_rig("two_disk")
