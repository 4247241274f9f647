"""A save that hits a full disk raises OSError and leaves nothing behind (no crash)."""

import subprocess
import sys
import textwrap

import pytest

resource = pytest.importorskip("resource")

SCRIPT = textwrap.dedent(
    """
    import os, resource, signal, sys
    import numpy as np, xarray as xr
    from rubsim.simulation.results import save_dataset
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails with EFBIG
    resource.setrlimit(resource.RLIMIT_FSIZE, (200_000, resource.RLIM_INFINITY))
    t = np.arange(400_000.0)
    ds = xr.Dataset({"a": (("time",), np.random.default_rng(0).random(t.size, "float32"))},
                    coords={"time": t})
    try:
        save_dataset(ds, os.path.join(sys.argv[1], "x.nc"))
    except OSError as err:
        print("OSError", err.errno)
    print("files", sorted(os.listdir(sys.argv[1])))
    """
)


def test_full_disk_raises_oserror_without_crash(tmp_path):
    # before: HDF5 failed inside its own file writes and the process died with SIGSEGV
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path)], capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "OSError 27" in done.stdout  # EFBIG, what a full disk (ENOSPC) looks like here
    assert "files []" in done.stdout
    assert "Traceback" not in done.stderr
