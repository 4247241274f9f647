"""Tests of rubsim.calibrate's response targets and the response calibration.

References: a model calibrated to its own simulated responses must return the parameters that
produced them (Friswell & Mottershead, *Finite Element Model Updating in Structural Dynamics*,
1995, ch. 6); each target is checked on a synthetic record whose answer is known in closed form
(RMS of a sine A/sqrt(2); contact pulses counted by construction).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import xarray as xr

from rubsim.calibrate import (
    MASS_STIFFNESS_SCALE,
    CalibrationError,
    ParameterSpec,
    ResponseTarget,
    RunPlan,
    Target,
    calibrate_response,
    evaluate_targets,
    read_rig_table,
    scale_mass_stiffness,
    set_path,
)
from rubsim.calibrate.fit import _apply
from rubsim.calibrate.response import (
    contacts_per_arc,
    orbit_size,
    peak_normal_force,
    probe_rms,
    settling_time,
)
from rubsim.dofs import HOUSING_DOF
from rubsim.simulation.results import SimulationResult

FS = 10_000.0  # Hz
SPEED_HZ = 10.0  # rev/s


def synthetic(duration: float = 2.0, force=None, radius=(1e-6, 1e-6), housing_x=None):
    """A results record: shaft at SPEED_HZ, circular orbits of the given radius at station
    ``seal`` (x, y) and a housing x record; normal force as given (default none)."""
    t = np.arange(0.0, duration, 1.0 / FS)
    angle = 2 * np.pi * SPEED_HZ * t
    n = t.size
    force = np.zeros(n) if force is None else force(t, angle)
    rotor = np.zeros((1, 2, n))
    rotor[0, 0] = radius[0] * np.cos(angle)
    rotor[0, 1] = radius[1] * np.sin(angle)
    housing = np.zeros((6, n))
    if housing_x is not None:
        housing[0] = housing_x(t)
    ds = xr.Dataset(
        {
            "rotor_displacement": (("station", "axis", "time"), rotor),
            "torsion": (("station", "time"), 3e-6 * np.sin(2 * np.pi * 130 * t)[None, :]),
            "housing": (("housing_dof", "time"), housing),
            "shaft_angle": ("time", angle),
            "normal_force": ("time", force),
            "nominal_speed": ("time", np.full(n, 2 * np.pi * SPEED_HZ)),
        },
        coords={"time": t, "station": ["seal"], "axis": ["x", "y"],
                "housing_dof": list(HOUSING_DOF)},
    )
    return SimulationResult(ds)


def pulses(per_arc: int, peak=lambda t: 1.0):
    """``per_arc`` short force pulses, 0.02 rev apart, once per revolution."""

    def force(t, angle):
        phase = (angle / (2 * np.pi)) % 1.0
        out = np.zeros_like(t)
        for k in range(per_arc):
            on = np.abs(phase - (0.1 + 0.02 * k)) < 0.004
            out[on] = peak(t[on])
        return out

    return force


def test_rms_of_a_sine_is_amplitude_over_root_two():
    """RMS about the mean: A sin + offset gives A / sqrt(2); torsion and rotor probes too."""
    r = synthetic(housing_x=lambda t: 2e-6 + 0.5e-6 * np.sin(2 * np.pi * 71 * t))
    assert probe_rms(r, "housing.x", 0.5) == pytest.approx(0.5e-6 / math.sqrt(2), rel=1e-3)
    assert probe_rms(r, "torsion.seal", 0.5) == pytest.approx(3e-6 / math.sqrt(2), rel=1e-3)
    assert probe_rms(r, "rotor.seal.y", 0.5) == pytest.approx(1e-6 / math.sqrt(2), rel=1e-3)
    assert probe_rms(r, "housing.y", 0.5) == 0.0


@pytest.mark.parametrize("n", [1, 3, 4])
def test_contacts_per_arc_counts_the_pulses(n):
    """n pulses clustered in each revolution: n contacts per rubbing arc; no force: 0."""
    assert contacts_per_arc(synthetic(force=pulses(n)), 0.5) == pytest.approx(n)
    assert contacts_per_arc(synthetic(), 0.5) == 0.0


def test_peak_force_and_orbit_size():
    """Largest force after the settle time; orbit size = larger peak-to-peak of x and y, so a
    2 um / 1 um circular orbit pair has the ratio 2."""
    r = synthetic(force=pulses(2, peak=lambda t: 1.0 + 0.5 * t))
    last = 1.9 + (0.12 + 0.004) / SPEED_HZ  # end of the last pulse of the last revolution
    assert peak_normal_force(r, 0.5) == pytest.approx(1.0 + 0.5 * last, abs=1e-3)
    big, small = synthetic(radius=(2e-6, 1.5e-6)), synthetic(radius=(1e-6, 0.5e-6))
    assert orbit_size(big, "seal", 0.5) == pytest.approx(4e-6, rel=1e-3)
    assert orbit_size(big, "seal", 0.5) / orbit_size(small, "seal", 0.5) == pytest.approx(2.0,
                                                                                         rel=1e-3)


def test_settling_time_settles_never_settles_and_ends_mid_revolution():
    """Peak force 1 + 9 exp(-t / 0.5) settles within ±10 % of 1 once 9 exp(-t/0.5) < 0.1,
    t = 0.5 ln 90 = 2.25 s (to the next revolution start); a growing force never settles;
    a last partial revolution (record ending mid-revolution) with a low peak is ignored."""
    decay = synthetic(6.0, force=pulses(1, peak=lambda t: 1 + 9 * np.exp(-t / 0.5)))
    assert settling_time(decay) == pytest.approx(0.5 * math.log(90), abs=0.11)
    grow = synthetic(6.0, force=pulses(1, peak=lambda t: 1 + t))
    assert math.isnan(settling_time(grow))
    assert math.isnan(settling_time(synthetic(6.0)))  # no contact at all
    partial = synthetic(6.05, force=pulses(1, peak=lambda t: np.where(t > 6.0, 0.2, 1.0)))
    assert settling_time(partial) == pytest.approx(0.0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(kind="rmss", speed_rpm=700, value=1e-6, probe="housing.x"), "kind must be one of"),
        (dict(kind="rms", speed_rpm=700, value=1e-6, probe="housing.q"), "expected housing"),
        (dict(kind="rms", speed_rpm=700, value=1e-6), "needs a probe"),
        (dict(kind="contacts_per_arc", speed_rpm=700, value=3, probe="seal"), "takes no probe"),
        (dict(kind="force_ratio", speed_rpm=-1, value=0.05), "speed_rpm must be > 0"),
        (dict(kind="force_ratio", speed_rpm=700, value=0.0), "value must be > 0"),
    ],
)
def test_bad_targets_raise_cleanly(kwargs, match):
    with pytest.raises(CalibrationError, match=match):
        ResponseTarget(**kwargs)


def test_unknown_station_and_bad_setup_raise_before_any_run():
    data = read_rig_table("two_disk")
    plan = RunPlan(duration=0.3, settle=0.1)
    with pytest.raises(CalibrationError, match="no station 'nowhere'"):
        calibrate_response(data, [], [ResponseTarget("rms", 3000, 1e-6, probe="torsion.nowhere")],
                           plan)
    with pytest.raises(CalibrationError, match="has no field 'stifness'"):
        calibrate_response(data, [ParameterSpec("contact.stifness", 1e5, 1e7)],
                           [ResponseTarget("force_ratio", 3000, 0.05)], plan)
    with pytest.raises(CalibrationError, match="frequency_speed_rpm"):
        calibrate_response(data, [], [Target("lateral", 1, 11.3)], plan)
    with pytest.raises(CalibrationError, match="run plan: settle"):
        calibrate_response(data, [], [ResponseTarget("force_ratio", 3000, 0.05)],
                           RunPlan(duration=0.3, settle=0.5))


TRUTH = {"contact.stiffness": 2e6, MASS_STIFFNESS_SCALE: 1.0}
PARAMS = [ParameterSpec("contact.stiffness", 2e5, 2e7, "seal stiffness"),
          ParameterSpec(MASS_STIFFNESS_SCALE, 0.2, 5.0, "mass/stiffness scale")]
PLAN = RunPlan(duration=0.4, settle=0.2)
PROBES = [(3500, "housing.x"), (3500, "torsion.seal"), (3500, "rotor.disk1.x")]


def test_recovers_known_parameters_from_its_own_rms_values():
    """two_disk rig rubbing at 3500 rpm (0.4 s runs): the seal stiffness and the rotor's
    mass/stiffness scale are recovered within 2 % from three RMS values (housing, torsion at
    the seal, disk 1) simulated with the true parameters, starting 50 % and 30 % off."""
    data = read_rig_table("two_disk")
    truth = _apply(data, PARAMS, np.array(list(TRUTH.values())))
    values = evaluate_targets(truth, [ResponseTarget("rms", s, 1.0, probe=p) for s, p in PROBES],
                              PLAN)
    targets = [ResponseTarget("rms", s, v, probe=p) for (s, p), v in zip(PROBES, values)]
    # the scale starts at 1 by definition: start from a table 0.7 times as heavy and stiff
    start = scale_mass_stiffness(set_path(data, "contact.stiffness", 3e6), 0.7)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fit = calibrate_response(start, PARAMS, targets, PLAN, budget=30, workers=1,
                                 xtol=1e-3)
    assert fit.fitted["contact.stiffness"] == pytest.approx(2e6, rel=0.02)
    assert fit.fitted[MASS_STIFFNESS_SCALE] == pytest.approx(1 / 0.7, rel=0.02)
    assert np.all(np.abs(fit.ratios - 1) < 0.01)
    report = fit.report_markdown()
    assert "seal stiffness" in report and "fitted / measured" in report and "at bound" in report


def test_pool_gives_the_serial_numbers_and_force_and_orbit_ratio_are_what_they_say():
    """Two worker processes give the same values as one; the force ratio is the peak normal
    force over the mean static bearing load and the orbit ratio the rub / no-rub orbit sizes,
    both recomputed here from separate runs."""
    from rubsim.analysis.static import support_reactions
    from rubsim.config.loader import build_rig, parse_rig
    from rubsim.simulation.run import simulate

    data = read_rig_table("two_disk")
    plan = RunPlan(duration=0.3, settle=0.1)
    targets = [ResponseTarget("force_ratio", 3500, 0.05),
               ResponseTarget("orbit_ratio", 3500, 1.0, probe="bearing2"),
               ResponseTarget("contacts_per_arc", 3500, 1.0)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        serial = evaluate_targets(data, targets, plan, workers=1)
        pooled = evaluate_targets(data, targets, plan, workers=2)
        rig = build_rig(parse_rig(data))
        rub = simulate(rig, plan.options(3500, True))
        base = simulate(rig, plan.options(3500, False))
    assert pooled == pytest.approx(serial, rel=1e-12)
    load = np.max(np.abs(support_reactions(rig)))  # the more loaded bearing, as the study
    assert serial[0] == pytest.approx(peak_normal_force(rub, 0.1) / load, rel=1e-12)
    assert serial[1] == pytest.approx(orbit_size(rub, "bearing2", 0.1)
                                      / orbit_size(base, "bearing2", 0.1), rel=1e-12)
    assert serial[2] == pytest.approx(contacts_per_arc(rub, 0.1))
    assert 0 < serial[0] < 1 and serial[1] != 1.0


def test_budget_bounds_the_points_and_returns_the_best_seen():
    """A budget of 4 parameter points (start + 3 pre-scan points, then the local fit would
    need more): the search stops there and returns the best of the points it evaluated."""
    data = read_rig_table("two_disk")
    targets = [ResponseTarget("rms", 3500, 3e-6, probe="housing.x")]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fit = calibrate_response(data, PARAMS[:1], targets, RunPlan(duration=0.2, settle=0.1),
                                 budget=4, prescan=3, workers=1)
    assert fit.evaluations == 4 and fit.simulations == 4
    assert "budget of 4 parameter points used up" in fit.message
    assert abs(math.log(fit.ratios[0])) <= abs(math.log(fit.initial_achieved[0] / 3e-6))
