"""--continue-from checks the saved state: finite, same rig (content hash), same DOF layout,
same speed unless a change is asked for."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from rubsim.config.loader import load_rig
from rubsim.simulation.continuation import rig_fingerprint
from rubsim.simulation.options import RunOptions
from rubsim.simulation.results import SimulationResult
from rubsim.simulation.run import simulate


@pytest.fixture(scope="module")
def rig():
    return load_rig("two_disk")


@pytest.fixture(scope="module")
def saved(rig):
    return simulate(rig, RunOptions(duration=0.05, speed_rpm=700, dt=1e-4))


def _tampered(saved, **attrs) -> SimulationResult:
    ds = saved.dataset.copy(deep=True)
    ds.attrs.update(attrs)
    return SimulationResult(ds)


def test_fingerprint_is_stable_and_sees_physics_not_notes(rig):
    assert rig_fingerprint(load_rig("two_disk")) == rig_fingerprint(rig)
    assert rig_fingerprint(rig.replace(description="other words")) == rig_fingerprint(rig)
    stiffer = rig.replace(contact=replace(rig.contact, stiffness=2 * rig.contact.stiffness))
    assert rig_fingerprint(stiffer) != rig_fingerprint(rig)


@pytest.mark.parametrize("name", ["final_time", "final_angle", "final_integrator"])
def test_non_finite_saved_scalars_are_refused(rig, saved, name):
    bad = _tampered(saved, **{name: float("nan")})
    with pytest.raises(ValueError, match=f"{name} = nan in the file is not finite"):
        simulate(rig, RunOptions(duration=0.01, speed_rpm=700), continue_from=bad)


@pytest.mark.parametrize("value", [float("nan"), float("inf")])
def test_non_finite_saved_speed_is_refused(rig, saved, value):
    # before: a NaN final_speed passed the speed-change check (every comparison with NaN is
    # false) and the run went on
    bad = _tampered(saved, final_speed=value)
    with pytest.raises(ValueError, match=f"final_speed = {value} in the file is not finite"):
        simulate(rig, RunOptions(duration=0.01, speed_rpm=700), continue_from=bad)
    with pytest.raises(ValueError, match="final_speed"):
        simulate(rig, RunOptions(duration=0.01, speed_rpm=700, allow_speed_change=True),
                 continue_from=bad)


def test_non_finite_saved_state_names_the_dof(rig, saved):
    ds = saved.dataset.copy(deep=True)
    ds["final_v"].values[7] = np.inf
    with pytest.raises(ValueError, match=r"final_v of DOF 7 \(.*\) = inf"):
        simulate(rig, RunOptions(duration=0.01, speed_rpm=700),
                 continue_from=SimulationResult(ds))


def test_another_rig_version_is_refused(rig, saved):
    stiffer = rig.replace(contact=replace(rig.contact, stiffness=2 * rig.contact.stiffness))
    with pytest.raises(ValueError, match="another version of rig 'two_disk'"):
        simulate(stiffer, RunOptions(duration=0.01, speed_rpm=700), continue_from=saved)
    with pytest.raises(ValueError, match="saved run is of rig 'two_disk'"):
        simulate(load_rig("modarot"), RunOptions(duration=0.01, speed_rpm=700),
                 continue_from=saved)


def test_speed_change_must_be_explicit(rig, saved):
    with pytest.raises(ValueError, match="ends at 700 rpm but this run starts at 900 rpm"):
        simulate(rig, RunOptions(duration=0.01, speed_rpm=900), continue_from=saved)
    # a run-up starting at the saved speed is a continuation, not a jump
    ramp = simulate(rig, RunOptions(duration=0.01, profile=((0.0, 0.01), (700.0, 750.0))),
                    continue_from=saved)
    assert ramp.time[0] == pytest.approx(0.05)
    jump = simulate(rig, RunOptions(duration=0.01, speed_rpm=900, allow_speed_change=True),
                    continue_from=saved)
    assert jump.dataset["nominal_speed"].values[0] == pytest.approx(900 * np.pi / 30)


def test_unreadable_final_time_is_a_sentence(saved):
    # before: "its final state has final_time = np.float64(nan)" (a numpy repr, no reason)
    from rubsim.simulation.results_file import check_continuable

    ds = saved.dataset.copy(deep=True)
    ds.attrs["final_time"] = np.float64("nan")
    with pytest.raises(ValueError, match=r"r\.nc: its final state has final_time = nan, not a "
                                         "finite number; cannot continue from it"):
        check_continuable(ds, "r.nc")
