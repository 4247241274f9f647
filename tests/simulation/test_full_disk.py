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


JOIN_SCRIPT = textwrap.dedent(
    """
    import resource, shutil, signal, sys
    from collections import namedtuple
    import rubsim.simulation.budget as budget
    import rubsim.simulation.run as run_module
    from rubsim.simulation import writer
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    run_module._CHUNK_STEPS = 1000  # five segments
    budget.STREAM_MIN_STEPS = 1000  # streamed by the command line
    real_join, real_usage = writer.FileSink._join, shutil.disk_usage

    def join(self, final, attrs):
        if sys.argv[2] == "fills-during-join":  # room when checked, then another process fills
            sizes = [s.stat().st_size for s in self.segments]
            resource.setrlimit(resource.RLIMIT_FSIZE,
                               (sizes[0] + sum(sizes[1:]) // 2, resource.RLIM_INFINITY))
        else:  # too little room when the join starts
            usage = real_usage(self.target.parent)
            writer.shutil.disk_usage = lambda p: namedtuple("U", "total used free")(
                usage.total, usage.total, 1000)
        return real_join(self, final, attrs)

    writer.FileSink._join = join
    from rubsim.cli import app
    app(["simulate", "two_disk", "--speed", "700", "--duration", "0.45", "--out", sys.argv[1]])
    """
)


@pytest.mark.parametrize("case", ["fills-during-join", "full-before-join"])
def test_streamed_run_whose_join_fails_exits_4_with_the_records_kept(tmp_path, case):
    """Issue 9: a disk filled by another process during the HDF5 join crashed the process
    (SIGSEGV, run lost) and a refused join exited 2. Now the space is reserved before HDF5
    writes, the failure is one line, exit 4 ("finished but unsaved"), the summary is printed
    and the segments stay readable where the line says."""
    from rubsim.simulation.results import SimulationResult

    target = tmp_path / "r.nc"
    done = subprocess.run([sys.executable, "-c", JOIN_SCRIPT, str(target), case],
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 4, done.stderr[-3000:]
    errors = [line for line in done.stderr.splitlines() if not line.startswith("warning:")]
    assert len(errors) == 1 and errors[0].startswith(f"error: could not write {target} ("), \
        done.stderr[-3000:]
    folder = tmp_path / "r.partial"
    assert f"the run's records are kept in {folder}" in errors[0]
    assert "simulation summary" in done.stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.partial"]  # no target, no .part
    assert SimulationResult.load(folder).time[-1] == pytest.approx(0.45)
