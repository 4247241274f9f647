"""The simulation orchestrator on a real rig: linear check, continuation, files written whole.

References: the harmonic unbalance response (validated against the Jeffcott closed form in
tests/analysis) for the no-contact steady state; Newmark's average-acceleration period error
f' = atan(pi f dt)/(pi dt) bounds the expected difference.
"""

from __future__ import annotations

import numpy as np
import pytest

from rubsim.analysis.unbalance import unbalance_response
from rubsim.config.loader import load_rig
from rubsim.signal import harmonic_vectors
from rubsim.simulation.options import RPM, RunOptions
from rubsim.simulation.results import SimulationResult
from rubsim.simulation.run import simulate


@pytest.fixture(scope="module")
def rig():
    return load_rig("two_disk")


def test_no_contact_steady_state_equals_harmonic_response(rig):
    """Without rub, starting on the harmonic orbit, Newmark stays on it: 1X amplitude and
    phase at the seal within 0.5 % / 0.5 deg of the harmonic solution (K - W^2 M + iWC)X = F."""
    speed = 700.0
    res = simulate(rig, RunOptions(duration=0.6, speed_rpm=speed, rub=False, dt=1e-4))
    u = unbalance_response(rig, np.array([speed * RPM]))
    ds = res.dataset
    fs = res.sample_rate
    for axis in ("x", "y"):
        sig = ds["rotor_displacement"].sel(station="seal", axis=axis).values
        hv = harmonic_vectors(sig, fs, speed / 60.0, orders=(1,))
        X = u.complex_amplitude("seal", axis)[0]
        assert abs(hv.vector(1)) == pytest.approx(abs(X), rel=5e-3)
        # harmonic_vectors: x = A cos(w t + phi); the response: x = Re(X e^{iwt})
        dphi = np.angle(hv.vector(1) / X, deg=True)
        assert abs(dphi) < 0.5


def test_continuation_matches_one_long_run(rig):
    """Two chained runs of 0.2 s equal one run of 0.4 s (state, time and angle carried)."""
    opts = RunOptions(duration=0.2, speed_rpm=900, dt=1e-4, settle=0.0)
    first = simulate(rig, opts)
    second = simulate(rig, opts, continue_from=first)
    whole = simulate(rig, RunOptions(duration=0.4, speed_rpm=900, dt=1e-4, settle=0.0))
    a = second.dataset["rotor_displacement"].sel(station="seal").values[:, -1]
    b = whole.dataset["rotor_displacement"].sel(station="seal").values[:, -1]
    assert second.time[0] == pytest.approx(0.2)
    np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-12)


def test_results_file_written_whole_or_not_at_all(rig, tmp_path, monkeypatch):
    """A failure while writing leaves neither the target nor a partial file behind."""
    res = simulate(rig, RunOptions(duration=0.05, speed_rpm=700, dt=1e-4))
    target = tmp_path / "run.nc"

    def boom(*args, **kwargs):
        raise OSError("disk full")

    from rubsim.simulation import writer

    monkeypatch.setattr(writer, "netcdf4_bytes", boom)
    with pytest.raises(OSError):
        res.save(target)
    assert list(tmp_path.iterdir()) == []
    monkeypatch.setattr(type(res.dataset), "to_netcdf", boom)  # a dataset is saved alike
    with pytest.raises(OSError):
        res.save(target)
    assert list(tmp_path.iterdir()) == []


def test_loading_a_non_results_file_is_a_clear_error(tmp_path):
    """Loading a file that is not a results file says so."""
    bad = tmp_path / "x.nc"
    bad.write_text("hello")
    with pytest.raises(ValueError, match="not a rubsim results file"):
        SimulationResult.load(bad)
    with pytest.raises(ValueError, match="no such results file"):  # a ResultsFileError
        SimulationResult.load(tmp_path / "missing.nc")


def test_time_step_warning_names_shifted_modes():
    """At dt = 1e-4 s the MODAROT rig's third torsional mode (1180.6 Hz) is shown near 1130 Hz
    (average acceleration: f' = atan(pi f dt)/(pi dt), -4.2 %): the pre-run check says so."""
    from rubsim.simulation.run import warn_unresolved_modes

    rig = load_rig("modarot")
    with pytest.warns(UserWarning, match="torsional 1180"):
        messages = warn_unresolved_modes(rig, 700 * RPM, 1e-4)
    third = [m for m in messages if "1180" in m]
    assert third and "1130" in third[0]
