"""Reading a results file that anyone may have written: checked before it is loaded.

A results file is opened lazily; its variables, dimensions and metadata are checked and the
memory its records would take (shape x item size, from the header alone) is compared with a
limit before a byte of data is read. So a small file that declares huge records — or a gzip'd
file that expands a thousandfold — is refused with the numbers instead of filling the memory.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from rubsim.errors import ResultsFileError

if TYPE_CHECKING:
    import xarray as xr

#: Records a results file must hold, with their dimensions (see rubsim.simulation.results).
REQUIRED = {
    "rotor_displacement": ("station", "axis", "time"),
    "torsion": ("station", "time"),
    "drive_speed": ("time",),
    "shaft_angle": ("time",),
    "normal_force": ("time",),
    "friction_force": ("time",),
    "in_contact": ("time",),
}
#: The probe group (RunOptions.record) each required record belongs to: a file that says it
#: did not record a group need not hold its records.
GROUP_OF = {"rotor_displacement": "rotor", "torsion": "torsion", "drive_speed": "speed",
            "shaft_angle": "speed", "normal_force": "contact", "friction_force": "contact",
            "in_contact": "contact"}
#: Fraction of the machine's memory the records of one file may take once loaded (the report
#: works on copies of them).
MEMORY_FRACTION = 0.125
_GZIP_MAGIC = b"\x1f\x8b"
GIB = 1024.0**3


def load_limit_bytes() -> int:
    """Largest record size loaded from one file, bytes: a fraction of the physical memory."""
    try:
        memory = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        memory = 8 * 1024**3
    return int(MEMORY_FRACTION * memory)


def _gib(n: float) -> str:
    return f"{n / GIB:.3g} GiB" if n >= 0.1 * GIB else f"{n / 1024**2:.3g} MiB"


def check_results_dataset(ds: xr.Dataset, path: str | Path, max_bytes: int | None = None) -> None:
    """Check an opened (not yet loaded) results dataset; raise ResultsFileError if unusable.

    Parameters
    ----------
    ds : xarray.Dataset
        Opened lazily (``xr.open_dataset``): only the header has been read.
    path : str or Path
        For the messages.
    max_bytes : int, optional
        Largest total size of the variables, bytes (default :func:`load_limit_bytes`).
    """
    recorded = str(ds.attrs.get("record_groups", ",".join(set(GROUP_OF.values())))).split(",")
    required = {k: v for k, v in REQUIRED.items() if GROUP_OF[k] in recorded}
    missing = [name for name in required if name not in ds.variables]
    if missing:
        raise ResultsFileError(
            f"{path}: not a rubsim results file (no {', '.join(missing)})"
        )
    for name, dims in required.items():
        if tuple(ds[name].dims) != dims:
            raise ResultsFileError(
                f"{path}: {name} has dimensions {tuple(ds[name].dims)}, expected {dims}"
            )
    if ds.sizes["time"] < 2:
        raise ResultsFileError(f"{path}: the run holds {ds.sizes['time']} samples; need >= 2")
    limit = load_limit_bytes() if max_bytes is None else max_bytes
    total = sum(int(np.prod(v.shape, dtype=float)) * v.dtype.itemsize
                for v in ds.variables.values())
    if total > limit:
        name, big = max(ds.variables.items(), key=lambda kv: kv[1].size * kv[1].dtype.itemsize)
        shape = " x ".join(f"{d} {n}" for d, n in zip(big.dims, big.shape))
        raise ResultsFileError(
            f"{path}: its records would take {_gib(total)} in memory (the largest, {name}, is "
            f"{shape}); the limit here is {_gib(limit)}"
        )
    for key in ("options", "counters"):
        try:
            table = json.loads(ds.attrs.get(key, "{}"))
        except (TypeError, ValueError):
            table = None
        if not isinstance(table, dict):
            raise ResultsFileError(f"{path}: the {key!r} metadata is not a JSON table")


def open_results(path: str | Path, max_bytes: int | None = None,
                 lazy_above: int | None = None) -> xr.Dataset:
    """Open, check and load a results file.

    Parameters
    ----------
    path : str or Path
    max_bytes : int, optional
        See :func:`check_results_dataset`.
    lazy_above : int, optional
        A file larger than this many bytes is checked but not loaded: it stays open and
        each variable is read when used (a streamed long run; no memory limit applies).

    Returns
    -------
    xarray.Dataset
        Loaded into memory, file closed.

    Raises
    ------
    rubsim.errors.ResultsFileError
        Missing, not a regular file, gzip'd, unreadable, not a rubsim run, or too large.
    """
    import xarray as xr

    path = Path(path)
    if not path.exists():
        raise ResultsFileError(f"{path}: no such results file")
    if not path.is_file():
        raise ResultsFileError(f"{path}: not a regular file")
    try:
        with open(path, "rb") as f:
            magic = f.read(2)
    except OSError as err:
        raise ResultsFileError(f"{path}: cannot be read ({err.strerror})") from None
    if magic == _GZIP_MAGIC:
        raise ResultsFileError(
            f"{path}: a gzip-compressed file; rubsim reads results files as written (gunzip "
            "it first, after checking its size)"
        )
    try:
        ds = xr.open_dataset(path, cache=False)
    except Exception as err:  # noqa: BLE001 -- any parser failure on a foreign file is input
        why = " ".join(f"{type(err).__name__}: {err}".split())[:200]
        if "did not find a match" in why:
            why = "not a NetCDF file"
        raise ResultsFileError(f"{path}: not a rubsim results file ({why})") from None
    if "station_node" in ds.data_vars:
        ds = ds.set_coords("station_node")
    # a streamed file's time is unlimited and last: not kept, so that the dataset can be
    # written again in any format (NetCDF3 allows only a first unlimited dimension)
    ds.encoding.pop("unlimited_dims", None)
    if lazy_above is not None and path.stat().st_size > lazy_above:
        check_results_dataset(ds, path, max_bytes=2**62)
        return ds
    with ds:
        check_results_dataset(ds, path, max_bytes)
        try:
            loaded = ds.load()
        except Exception as err:  # noqa: BLE001 -- truncated or corrupt data in the file
            why = " ".join(f"{type(err).__name__}: {err}".split())[:200]
            raise ResultsFileError(f"{path}: its records cannot be read ({why})") from None
    time = loaded["time"].values
    if not (np.issubdtype(time.dtype, np.number) and np.all(np.isfinite(time))
            and np.all(np.diff(time) > 0)):
        raise ResultsFileError(f"{path}: the time axis is not finite and increasing")
    return loaded


def check_continuable(ds: xr.Dataset, path: str | Path) -> None:
    """A run one can continue from holds its final state (time, angle, x, v, a, controller)."""
    attrs = ("final_time", "final_angle", "final_integrator")
    missing = [a for a in attrs if a not in ds.attrs]
    missing += [v for v in ("final_x", "final_v", "final_a") if v not in ds.variables]
    if missing:
        raise ResultsFileError(
            f"{path}: holds no final state ({', '.join(missing)} missing); cannot continue "
            "from it"
        )
    for a in attrs:
        try:
            value = float(ds.attrs[a])
        except (TypeError, ValueError):
            value = math.nan
        if not math.isfinite(value):
            shown = value if isinstance(ds.attrs[a], (int, float, np.number)) else ds.attrs[a]
            raise ResultsFileError(f"{path}: its final state has {a} = {shown!r}, not a "
                                   "finite number; cannot continue from it")
