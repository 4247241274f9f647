"""Streamed results files: equal to the in-memory run, compressed and chunked, readable after
a SIGKILL up to the last finished chunk, and continued from there; old NetCDF3 files load."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

import rubsim.simulation.run as run_module
from rubsim.config.loader import load_rig
from rubsim.simulation.options import RunOptions
from rubsim.simulation.results import SimulationResult
from rubsim.simulation.run import simulate
from rubsim.simulation.writer import partial_path

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def rig():
    return load_rig("two_disk")


def test_streamed_file_equals_in_memory_run(rig, tmp_path, monkeypatch):
    """Five chunks streamed and joined: same records as in memory (displacements to float32
    precision, the rest exactly), compressed, chunked, time unlimited, no segments left."""
    monkeypatch.setattr(run_module, "_CHUNK_STEPS", 1000)
    opts = RunOptions(duration=0.45, speed_rpm=700, dt=1e-4, settle=0.0)
    mem = simulate(rig, opts)
    target = tmp_path / "run.nc"
    streamed = simulate(rig, opts, out=target)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc"]
    assert streamed.dataset.attrs["complete"] == 1
    np.testing.assert_array_equal(streamed.time, mem.time)
    for name, var in mem.dataset.data_vars.items():
        a, b = var.values, streamed.dataset[name].values
        if b.dtype == np.float32:
            np.testing.assert_allclose(b, a, rtol=1e-6, atol=1e-7 * np.abs(a).max())
        else:
            np.testing.assert_array_equal(b, a, err_msg=name)
    with h5py.File(target) as f:
        d = f["rotor_displacement"]
        assert d.compression == "gzip" and d.shuffle and d.maxshape[-1] is None
        assert d.chunks == (1, 1, 1001)  # one channel of one segment per HDF5 chunk
    s_mem, s_file = mem.summary(0.1), streamed.summary(0.1)
    assert s_file["contact_events"] == s_mem["contact_events"]
    assert s_file["orbit_pp_um"]["seal"]["x"] == pytest.approx(s_mem["orbit_pp_um"]["seal"]["x"],
                                                               rel=1e-5)


def test_old_netcdf3_files_still_load(rig, tmp_path):
    """A results file of the earlier format (NetCDF3, scipy) loads with the same summary."""
    res = simulate(rig, RunOptions(duration=0.2, speed_rpm=700, dt=1e-4))
    old = tmp_path / "old.nc"
    res.dataset.to_netcdf(old, engine="scipy")
    assert old.read_bytes()[:3] == b"CDF"
    again = SimulationResult.load(old)
    assert again.stations == res.stations
    assert again.summary(0.05)["contact_events"] == res.summary(0.05)["contact_events"]


def test_sigkill_leaves_segments_readable_and_continue_carries_on(rig, tmp_path):
    """Kill -9 a streamed run after its first chunks: the partial folder loads (complete = 0,
    records up to the state saved with the last chunk), the target was never created, and a
    run continued from the partial folder starts where it ended."""
    target = tmp_path / "r.nc"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen(
        [sys.executable, "-m", "rubsim", "simulate", "two_disk", "--speed", "700",
         "--duration", "100", "--out", str(target)],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    folder = partial_path(target)
    try:
        deadline = time.monotonic() + 60
        while not (folder / "000001.nc").exists():
            assert time.monotonic() < deadline and proc.poll() is None
            time.sleep(0.02)
        time.sleep(0.3)  # kill it mid-run: most likely stepping, perhaps writing a segment
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert not target.exists()
    partial = SimulationResult.load(folder)
    ds = partial.dataset
    assert ds.attrs["complete"] == 0
    assert partial.time.size >= 2 * 20_000 + 1
    assert float(ds.attrs["final_time"]) == pytest.approx(partial.time[-1], abs=1e-9)
    assert np.all(np.isfinite(ds["rotor_displacement"].values))
    more = simulate(rig, RunOptions(duration=0.01, speed_rpm=700, dt=1e-4),
                    continue_from=partial)
    assert more.time[0] == pytest.approx(partial.time[-1])
    # the continued start is the saved state: the first records agree
    a = more.dataset["rotor_displacement"].sel(station="seal").values[:, 0]
    b = ds["rotor_displacement"].sel(station="seal").values[:, -1]
    np.testing.assert_allclose(a, b, rtol=1e-6)


def test_summary_in_blocks_equals_summary_at_once(rig, monkeypatch):
    """The summary reads long records in blocks; small blocks give the same numbers (contact
    events that straddle a block edge are counted once)."""
    from rubsim.simulation import results

    res = simulate(rig, RunOptions(duration=0.3, speed_rpm=700, dt=1e-4))
    whole = res.summary(0.05)
    monkeypatch.setattr(results, "_BLOCK", 97)
    blocks = res.summary(0.05)
    assert blocks["contact_events"] == whole["contact_events"] > 0
    flat_blocks, flat_whole = _flat(blocks), _flat(whole)
    assert flat_blocks.keys() == flat_whole.keys()
    words = {k for k, v in flat_whole.items() if isinstance(v, str)}
    assert {k: flat_blocks[k] for k in words} == {k: flat_whole[k] for k in words}
    numbers = {k: v for k, v in flat_whole.items() if k not in words}
    assert {k: flat_blocks[k] for k in numbers} == pytest.approx(numbers, rel=1e-9)


def _flat(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        out.update(_flat(v, f"{prefix}{k}.") if isinstance(v, dict) else {f"{prefix}{k}": v})
    return out


def test_a_second_writer_of_the_same_target_keeps_its_own_segments(rig, tmp_path):
    """While another live process streams to the target, a run uses NAME.partial.PID and
    leaves the other's segments alone; both end in a valid file."""
    target = tmp_path / "r.nc"
    other = partial_path(target)
    other.mkdir()
    (other / "writer.pid").write_text(str(os.getppid()))  # a live process, not this one
    (other / "000000.nc").write_bytes(b"theirs")
    res = simulate(rig, RunOptions(duration=0.05, speed_rpm=700, dt=1e-4), out=target)
    assert res.dataset.attrs["complete"] == 1
    assert (other / "000000.nc").read_bytes() == b"theirs"
    assert not (tmp_path / f"{other.name}.{os.getpid()}").exists()


def test_full_disk_mid_stream_names_the_segment_and_leaves_the_finished_ones(rig, tmp_path,
                                                                           monkeypatch):
    """The third segment hits a full disk: OSError naming it and where the records are; the
    finished segments stay readable and no half-written segment (``.tmp``) is left."""
    import errno

    from rubsim.simulation import writer

    monkeypatch.setattr(run_module, "_CHUNK_STEPS", 1000)
    real = writer.write_netcdf4

    def third_fails(ds, path, *args, **kwargs):
        if Path(path).name.startswith("000002"):
            Path(path).write_bytes(b"")  # what a refused write leaves behind
            raise OSError(errno.ENOSPC, "No space left on device")
        real(ds, path, *args, **kwargs)

    real_copy = writer._rewrite_segment

    def third_copy_fails(template, out, *args):
        if Path(out).name.startswith("000002"):
            Path(out).write_bytes(b"")
            raise OSError(errno.ENOSPC, "No space left on device")
        return real_copy(template, out, *args)

    monkeypatch.setattr(writer, "write_netcdf4", third_fails)
    monkeypatch.setattr(writer, "_rewrite_segment", third_copy_fails)
    target = tmp_path / "run.nc"
    with pytest.raises(OSError) as err:
        simulate(rig, RunOptions(duration=0.45, speed_rpm=700, dt=1e-4), out=target)
    folder = partial_path(target)
    assert err.value.errno == errno.ENOSPC
    assert err.value.filename == str(folder / "000002.nc")
    assert f"kept in {folder}" in err.value.strerror
    assert sorted(p.name for p in folder.iterdir()) == ["000000.nc", "000001.nc", "writer.pid"]
    assert SimulationResult.load(folder).time[-1] == pytest.approx(0.2)


def test_a_segment_that_does_not_fit_its_template_is_written_whole(tmp_path):
    """A copied segment is used only when every variable and attribute matches the template:
    otherwise nothing is left and the caller writes it through xarray."""
    import xarray as xr

    from rubsim.simulation.writer import _rewrite_segment, write_netcdf4

    template = tmp_path / "t.nc"
    ds = xr.Dataset({"x": (("time",), np.arange(4.0)), "final_x": (("dof",), np.zeros(2))},
                    coords={"time": np.arange(4.0)}, attrs={"rig": "a", "n": 1})
    write_netcdf4(ds, template)
    out = tmp_path / "o.nc"
    final = {"final_x": (("dof",), np.ones(2), {})}
    records = {"time": np.arange(4.0) + 4, "x": np.arange(4.0) * 2}
    assert _rewrite_segment(template, out, records, final, {"rig": "bb", "n": 2})
    with xr.open_dataset(out, engine="h5netcdf") as got:
        np.testing.assert_array_equal(got["x"].values, records["x"])
        np.testing.assert_array_equal(got["final_x"].values, [1.0, 1.0])
        assert got.attrs["rig"] == "bb" and got.attrs["n"] == 2
    for attrs in ({"rig": "a"}, {"rig": "a", "n": 1.5}, {"rig": "a", "n": 1, "m": 0}):
        assert not _rewrite_segment(template, out, records, final, attrs)
        assert not out.exists()
    assert not _rewrite_segment(template, out, {**records, "x": np.arange(5.0)}, final,
                                {"rig": "a", "n": 1})
    assert not out.exists()


def test_join_refused_on_a_disk_too_full_keeps_the_segments(rig, tmp_path, monkeypatch):
    """At the end of a streamed run the free disk is checked before HDF5 joins the segments
    (running out of disk inside HDF5 crashed the process): OSError, segments kept."""
    import errno
    from collections import namedtuple

    from rubsim.simulation import writer

    monkeypatch.setattr(run_module, "_CHUNK_STEPS", 1000)
    real = writer.shutil.disk_usage
    calls = []

    def full_at_the_end(path):
        calls.append(path)
        usage = real(path)
        if len(calls) == 1:  # the check before the run sees room
            return usage
        return namedtuple("Usage", "total used free")(usage.total, usage.total, 1000)

    monkeypatch.setattr(writer.shutil, "disk_usage", full_at_the_end)
    target = tmp_path / "run.nc"
    with pytest.raises(OSError) as err:
        simulate(rig, RunOptions(duration=0.45, speed_rpm=700, dt=1e-4), out=target)
    assert err.value.errno == errno.ENOSPC
    assert "to join the records" in str(err.value) and "kept in" in str(err.value)
    folder = partial_path(target)
    assert isinstance(err.value, writer.RecordsKept) and err.value.folder == folder
    assert not target.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".part")]
    assert SimulationResult.load(folder).time[-1] == pytest.approx(0.45)


def test_a_stride_longer_than_a_chunk_still_ends(rig, monkeypatch):
    """``record_every`` above the chunk size: chunks become one stride long (they used to be
    cut to 0 steps, and the run looped for ever); same records as a run in one chunk."""
    opts = RunOptions(duration=0.04, speed_rpm=700, dt=1e-4, settle=0.0, record_every=15)
    whole = simulate(rig, opts)
    monkeypatch.setattr(run_module, "_CHUNK_STEPS", 10)
    chunked = simulate(rig, opts)
    assert chunked.time.size == whole.time.size == 27  # steps 0, 15, ..., 390 of 400
    np.testing.assert_allclose(chunked.time, whole.time, rtol=1e-12)  # t0 + k dt per chunk
    np.testing.assert_allclose(chunked.dataset["rotor_displacement"].values,
                               whole.dataset["rotor_displacement"].values, rtol=1e-9, atol=1e-15)
