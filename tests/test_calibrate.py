"""Tests of rubsim.calibrate: recover known parameters of small synthetic rigs.

Reference: a model calibrated to its own frequencies must return the parameters that produced
them (an identifiable problem has a unique least-squares minimum with zero residual; Friswell
& Mottershead, *Finite Element Model Updating in Structural Dynamics*, 1995, ch. 6).
"""

from __future__ import annotations

import numpy as np
import pytest

from rubsim.calibrate import (
    CalibrationError,
    ParameterSpec,
    Target,
    calibrate,
    get_path,
    mode_frequencies,
    set_path,
)
from rubsim.config.loader import build_rig, parse_rig
from rubsim.units import RPM


def torsion_rig(ip1: float = 0.05, ip3: float = 0.02) -> dict:
    """Two end disks of inertia ip1, ip3 (kg m^2) and a known middle disk on a 0.6 m, 30 mm
    steel shaft: a torsional chain with two well separated non-rigid modes (~135, ~235 Hz)."""
    return {
        "rig": {"name": "torsion_rig"},
        "materials": [{"name": "steel", "E": "210 GPa", "G": "81 GPa", "rho": 7850}],
        "shaft": [
            {"length": "0.25 m", "outer_diameter": "30 mm", "material": "steel", "elements": 3},
            {"length": "0.35 m", "outer_diameter": "30 mm", "material": "steel", "elements": 4},
        ],
        "labels": {"d1": 1, "d2": 4, "d3": 8},
        "disks": [
            {"node": "d1", "kind": "drive", "mass": 4.0, "Id": 0.01, "Ip": ip1},
            {"node": "d2", "kind": "drive", "mass": 4.0, "Id": 0.01, "Ip": 0.03},
            {"node": "d3", "kind": "drive", "mass": 4.0, "Id": 0.01, "Ip": ip3},
        ],
        "bearings": [
            {"node": 2, "type": "constant", "kxx": "50 MN/m", "kyy": "50 MN/m"},
            {"node": 7, "type": "constant", "kxx": "50 MN/m", "kyy": "50 MN/m"},
        ],
    }


def jeffcott_like(diameter: float = 0.04, kyy: float = 2e6) -> dict:
    """A 0.8 m shaft with a central disk on anisotropic constant bearings."""
    return {
        "rig": {"name": "jeffcott_like"},
        "materials": [{"name": "steel", "E": 2.1e11, "G": 8.1e10, "rho": 7850}],
        "shaft": [{"length": 0.8, "outer_diameter": diameter, "material": "steel", "elements": 8}],
        "labels": {"disk": 5},
        "disks": [{"node": "disk", "mass": 10.0, "Id": 0.02, "Ip": 0.04}],
        "bearings": [
            {"node": 1, "type": "constant", "kxx": 5e6, "kyy": kyy, "cxx": 200, "cyy": 200},
            {"node": 9, "type": "constant", "kxx": 5e6, "kyy": kyy, "cxx": 200, "cyy": 200},
        ],
    }


def _rig(data: dict):
    return build_rig(parse_rig(data))


def test_torsion_recovers_two_disk_inertias():
    """Both end-disk inertias are recovered from the first two torsional frequencies within
    0.1 % (the start is 60 % off); the report names parameters and targets."""
    truth = _rig(torsion_rig(0.05, 0.02))
    f = mode_frequencies(truth, 100 * RPM)["torsional"]
    targets = [Target("torsional", 1, f[0]), Target("torsional", 2, f[1])]
    params = [ParameterSpec("disks.1.Ip", 0.005, 0.5), ParameterSpec("disks.3.Ip", 0.005, 0.5)]
    result = calibrate(torsion_rig(0.08, 0.012), params, targets, 100 * RPM)
    assert result.success
    assert result.values["disks.1.Ip"] == pytest.approx(0.05, rel=1e-3)
    assert result.values["disks.3.Ip"] == pytest.approx(0.02, rel=1e-3)
    assert result.max_abs_error < 1e-4
    assert abs(result.initial_achieved[0] - f[0]) > 0.03 * f[0]
    assert 1 <= result.iterations < result.evaluations
    report = result.report_markdown()
    assert "`disks.1.Ip`" in report and "torsional #1" in report and "converged" in report


def test_lateral_recovers_diameter_and_bearing_stiffness_given_with_units():
    """A diameter written as "46 mm" and a bearing stiffness are recovered from the two
    lowest lateral damped frequencies (horizontal and vertical, split by the anisotropy)."""
    truth = _rig(jeffcott_like(0.042, 3e6))
    f = mode_frequencies(truth, 1000 * RPM)["lateral"]
    start = jeffcott_like(0.042, 3e6)
    start["shaft"][0]["outer_diameter"] = "46 mm"
    start["bearings"][0]["kyy"] = "1.5 MN/m"  # the second bearing keeps its known 3 MN/m
    targets = [Target("lateral", 1, f[0]), Target("lateral", 2, f[1])]
    params = [
        ParameterSpec("shaft.1.outer_diameter", 0.03, 0.06),
        ParameterSpec("bearings.1.kyy", 5e5, 2e7),
    ]
    result = calibrate(start, params, targets, 1000 * RPM)
    assert result.values["shaft.1.outer_diameter"] == pytest.approx(0.042, rel=1e-3)
    assert result.values["bearings.1.kyy"] == pytest.approx(3e6, rel=1e-3)
    assert np.all(np.abs(result.errors) < 1e-3)
    # the calibrated table is a valid rig file holding the values as plain SI numbers
    rig = result.rig()
    assert get_path(result.data, "shaft.1.outer_diameter") == pytest.approx(0.042, rel=1e-3)
    assert rig.elements[0].outer_diameter == pytest.approx(0.042, rel=1e-3)


def test_target_by_nearest_frequency():
    """Without an index the mode nearest to the target frequency is matched."""
    truth = _rig(torsion_rig(0.05, 0.02))
    f2 = mode_frequencies(truth, 100 * RPM)["torsional"][1]
    result = calibrate(
        torsion_rig(0.05, 0.025),
        [ParameterSpec("disks.3.Ip", 0.005, 0.5)],
        [Target("torsional", None, f2)],
        100 * RPM,
    )
    assert result.values["disks.3.Ip"] == pytest.approx(0.02, rel=1e-3)


def test_housing_frequencies_follow_the_rig_file():
    """Housing damped frequencies from ``damped_frequencies_hz`` come back exactly."""
    data = torsion_rig()
    data["housing"] = {
        "mass": 10.0,
        "inertia": [0.1, 0.2, 0.3],
        "damped_frequencies_hz": [20.0, 30.0, 40.0, 50.0, 60.0, 70.0],
        "damping_ratio": 0.05,
    }
    f = mode_frequencies(_rig(data), 100 * RPM)["housing"]
    assert f == pytest.approx([20.0, 30.0, 40.0, 50.0, 60.0, 70.0], rel=1e-12)


def test_paths_and_errors():
    """Paths count list entries from 1; bad paths, bounds and targets are rejected."""
    data = torsion_rig()
    assert get_path(data, "shaft.2.outer_diameter") == "30 mm"
    assert get_path(parse_rig(data), "shaft.2.outer_diameter") == pytest.approx(0.03)
    changed = set_path(data, "disks.3.Ip", 0.04)
    assert changed["disks"][2]["Ip"] == 0.04 and data["disks"][2]["Ip"] == 0.02
    assert set_path(data, "shaft.1.inner_diameter", 0.01)["shaft"][0]["inner_diameter"] == 0.01
    with pytest.raises(CalibrationError, match="entry 1..2"):
        get_path(data, "shaft.3.length")
    with pytest.raises(CalibrationError, match="invalid"):
        calibrate(  # a shaft bore above its outer diameter fails the schema
            set_path(data, "shaft.1.inner_diameter", 0.02),
            [ParameterSpec("shaft.1.outer_diameter", 0.005, 0.019)],
            [Target("torsional", 1, 100.0)],
            1.0,
        )
    with pytest.raises(CalibrationError, match="no key"):
        get_path(data, "disks.1.Iq")
    with pytest.raises(CalibrationError, match="bounds"):
        ParameterSpec("disks.1.Ip", 0.0, 1.0)
    with pytest.raises(CalibrationError, match="kind"):
        Target("axial", 1, 10.0)  # type: ignore[arg-type]
    with pytest.raises(CalibrationError, match="only"):
        calibrate(
            data, [ParameterSpec("disks.1.Ip", 0.01, 0.1)], [Target("torsional", 999, 1e3)], 1.0
        )


def test_bounds_the_schema_refuses_are_refused_before_any_trial():
    """An upper bound of 50 m on a shaft diameter: one CalibrationError naming the path and
    the bound before the first trial (it used to come out of a trial midway); bounds inside
    the schema's range still fit."""
    from rubsim.calibrate import read_rig_table

    data = read_rig_table("two_disk")
    with pytest.raises(CalibrationError, match=r"shaft\.1\.outer_diameter: the upper bound 50"):
        calibrate(data, [ParameterSpec("shaft.1.outer_diameter", 0.01, 50.0)],
                  [Target("torsional", 1, 5000.0)], 100.0)
    fit = calibrate(data, [ParameterSpec("shaft.1.outer_diameter", 0.01, 0.1)],
                    [Target("torsional", 1, 500.0)], 100.0)
    assert 0.01 <= fit.values["shaft.1.outer_diameter"] <= 0.1
