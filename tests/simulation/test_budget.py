"""Run size: estimates before a run and one-line refusals of runs that cannot fit."""

from __future__ import annotations

import pytest

from rubsim.config.loader import load_rig
from rubsim.simulation import budget
from rubsim.simulation.options import RunOptions
from rubsim.simulation.run import simulate


@pytest.fixture(scope="module")
def rig():
    return load_rig("modarot")


def test_estimate_scales_with_steps_stride_and_groups(rig):
    base = budget.estimate(rig, RunOptions(duration=10, speed_rpm=700), streamed=True)
    assert base.steps == 100_000 and base.records == 100_001
    # ~6 µs per step at 121 DOF (MODAROT measured 0.6 s per 100k steps)
    assert 0.3 < base.seconds < 1.2
    # the measured 10 s file is 8.0 MB: the estimate is within a factor 1.5
    assert 5e6 < base.file_bytes < 12e6
    sparse = budget.estimate(rig, RunOptions(duration=10, speed_rpm=700, record_every=10),
                             streamed=True)
    assert sparse.file_bytes == pytest.approx(base.file_bytes / 10, rel=1e-3)
    memory = budget.estimate(rig, RunOptions(duration=10, speed_rpm=700), streamed=False)
    assert memory.memory_bytes > base.memory_bytes  # records kept in memory


def test_too_many_steps_refused_before_any_computation(rig, monkeypatch):
    def no_assembly(*args, **kwargs):
        raise AssertionError("assembled before the size check")

    monkeypatch.setattr("rubsim.simulation.run.assemble", no_assembly)
    with pytest.raises(ValueError, match=r"1e\+11 steps .* limit of 1e\+09 .* --dt"):
        simulate(rig, RunOptions(duration=1e5, dt=1e-6, speed_rpm=700))


def test_memory_and_disk_refusals_name_the_option_that_helps(rig, monkeypatch, tmp_path):
    opts = RunOptions(duration=100, speed_rpm=700)
    monkeypatch.setattr(budget, "available_memory", lambda: 500e6)
    with pytest.raises(ValueError, match="memory, 500 MB available; give --out FILE"):
        budget.check_fits(budget.estimate(rig, opts, streamed=False), None)
    # streamed, the same run fits in that memory
    budget.check_fits(budget.estimate(rig, opts, streamed=True), tmp_path / "r.nc")

    class Tiny:
        free = 10**6

    monkeypatch.setattr(budget.shutil, "disk_usage", lambda path: Tiny)
    with pytest.raises(ValueError, match=r"results file will be about .* free at .*--record-every"):
        budget.check_fits(budget.estimate(rig, opts, streamed=True), tmp_path / "sub" / "r.nc")


def test_chunk_memory_matches_the_integrators_arrays(rig):
    """The memory estimate's chunk term (streamed: no records kept) covers the arrays one
    chunk of the integrator really returns, within 30 %: the probed displacements and only
    the drive's velocity (not a velocity per probe, which doubled it)."""
    import dataclasses
    import warnings

    import numpy as np

    from rubsim.simulation.records import RecordPlan
    from rubsim.simulation.run import _initial, _integrator

    opts = RunOptions(duration=budget.CHUNK_STEPS * 1e-4, speed_rpm=1000, dt=1e-4, rub=False)
    estimated = budget.estimate(rig, opts, streamed=True).memory_bytes - budget.BASE_MEMORY
    plan = RecordPlan.of(rig)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the torsional modes dt shifts
        integ = _integrator(rig, opts)
        res = integ.run(budget.CHUNK_STEPS, integ.initial_state(*_initial(rig, opts)),
                        probes=plan.probes, velocity_probes=plan.velocity_probes)
    actual = sum(v.nbytes for f in dataclasses.fields(res)
                 if isinstance(v := getattr(res, f.name), np.ndarray))
    assert actual <= estimated <= 1.3 * actual
