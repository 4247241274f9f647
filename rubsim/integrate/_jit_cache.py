"""Keep numba's on-disk cache of the integrator's kernels consistent across its modules.

numba checks a cached function against the modification time of the file that defines it
only; a kernel that calls (and inlines) a function of another module, or reads a constant
from one, keeps its old machine code when only that other module changes (numba's
documentation, "Notes on caching"). The step loop spans several modules, so
:func:`refresh` hashes all of them and, when the hash differs from the one stored beside
the cache, removes the cached kernels of these modules before any is loaded. Called once
when :mod:`rubsim.integrate` is imported (about a millisecond).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

#: The modules whose compiled code ends up in the step loop.
KERNEL_MODULES = (
    "bundles",
    "laws",
    "banded",
    "motor",
    "_contact_kernel",
    "_newton",
    "_band_solve",
    "_step_loop",
)
_HERE = Path(__file__).resolve().parent
_STAMP = "kernel-sources.sha256"


def sources_hash(folder: Path = _HERE) -> str:
    """SHA-256 of the kernel modules' sources, in :data:`KERNEL_MODULES` order."""
    h = hashlib.sha256()
    for name in KERNEL_MODULES:
        h.update((folder / f"{name}.py").read_bytes())
    return h.hexdigest()


def refresh(folder: Path = _HERE) -> bool:
    """Drop the cached kernels in ``folder/__pycache__`` if any kernel module changed since
    they were stored; returns True when something was dropped. Does nothing when numba's
    cache lives elsewhere (``NUMBA_CACHE_DIR``) or the folder cannot be written."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return False
    cache = folder / "__pycache__"
    try:
        digest = sources_hash(folder)
        stamp = cache / _STAMP
        if stamp.is_file() and stamp.read_text().strip() == digest:
            return False
        dropped = False
        for name in KERNEL_MODULES:
            for path in list(cache.glob(f"{name}.*.nbi")) + list(cache.glob(f"{name}.*.nbc")):
                path.unlink(missing_ok=True)
                dropped = True
        cache.mkdir(exist_ok=True)
        stamp.write_text(digest + "\n")
        return dropped
    except OSError:
        return False
