"""Dotted paths into a rig table: one set of rules (rubsim.config.paths) for the calibration
and the sweep, each with its own error type and message."""

from __future__ import annotations

import pytest

from rubsim.calibrate import CalibrationError
from rubsim.calibrate import get_path as calibrate_get
from rubsim.calibrate import set_path as calibrate_set
from rubsim.config import paths
from rubsim.errors import InputError
from rubsim.sweep import params

TABLE = {"shaft": [{"length": "1 m"}, {"length": 0.5, "outer_diameter": "30 mm"}],
         "contact": {"stiffness": 1e6}}


def test_get_and_set_follow_one_set_of_rules():
    for get, put in ((calibrate_get, calibrate_set), (params.get_path, params.set_path),
                     (paths.get_path, paths.set_path)):
        assert get(TABLE, "shaft.2.outer_diameter") == "30 mm"
        changed = put(TABLE, "shaft.1.inner_diameter", 0.01)  # a new last key
        assert changed["shaft"][0]["inner_diameter"] == 0.01
        assert "inner_diameter" not in TABLE["shaft"][0]  # a deep copy
    assert params.set_path(TABLE, "contact.stiffness", "2 MN/m")["contact"]["stiffness"] \
        == "2 MN/m"  # the sweep keeps a text with its unit; the calibration writes SI floats
    assert calibrate_set(TABLE, "contact.stiffness", 2)["contact"]["stiffness"] == 2.0


@pytest.mark.parametrize(("path", "message"), [
    ("shaft.3.length", "shaft.3.length: '3' is not an entry 1..2 of a list"),
    ("rotor.length", "rotor.length: no key 'rotor' \\(keys: shaft, contact\\)"),
    ("contact.stiffness.x", "contact.stiffness.x: cannot descend into float at 'x'"),
])
def test_errors_name_the_path_with_each_callers_type(path, message):
    with pytest.raises(CalibrationError, match=message):
        calibrate_get(TABLE, path)
    with pytest.raises(InputError, match="--vary " + message):
        params.get_path(TABLE, path)


def test_validated_schema_paths():
    from rubsim.config.loader import read_rig_file

    spec = read_rig_file("modarot")
    assert paths.get_path(spec, "contact.friction") == spec.contact.friction
    with pytest.raises(KeyError, match="ContactSection has no field 'mu'"):
        paths.get_path(spec, "contact.mu")
