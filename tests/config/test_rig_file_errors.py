"""Bad rig files stop with one message naming the field and the reason, never a traceback.

Reference: the rig-file contract of issue 2 (validation before any computation).
"""

from __future__ import annotations

import copy
import tomllib
from importlib import resources

import pytest

from rubsim.config.loader import RigFileError, build_rig, load_rig, parse_rig
from rubsim.config.units import parse_quantity


def _base() -> dict:
    text = resources.files("rubsim.rigs").joinpath("friswell_5_9_1.toml").read_text()
    return tomllib.loads(text)


def _load(data: dict):
    return build_rig(parse_rig(data))


def _mutate(path: str, value):
    data = copy.deepcopy(_base())
    *head, last = path.split(".")
    node = data
    for key in head:
        node = node[int(key)] if key.isdigit() else node[key]
    if value is _DELETE:
        del node[int(last) if last.isdigit() else last]
    elif last.isdigit():
        node[int(last)] = value
    else:
        node[last] = value
    return data


_DELETE = object()

CASES = [
    ("shaft.0.length", -1.0, "shaft.1.length", "must be greater than 0"),
    ("shaft.0.outer_diameter", "50 kg", "shaft.1.outer_diameter", "is a mass"),
    ("shaft.0.inner_diameter", "60 mm", "shaft.1", "inner_diameter must be smaller"),
    ("shaft.0.material", "unobtainium", "", "not in materials"),
    ("materials.0.rho", 0, "materials.1.rho", "greater than 0"),
    ("materials.0.G", "50 GPa", "materials.1", "Poisson"),
    ("disks.0.node", 42, "", "disks.1.node = 42"),
    ("disks.0.node", "nowhere", "", "not a label"),
    ("disks.1.thickness", _DELETE, "disks.2", "needs outer_diameter and thickness"),
    ("bearings.0.kxx", "1 MPa", "bearings.1.kxx", "is a pressure"),
    ("bearings.0.type", "magnetic", "bearings.1.type", "Input should be"),
    ("labels.disk1", 99, "", "labels.disk1 = 99"),
    ("unbalance.0.me", 0, "unbalance.1.me", "greater than 0"),
    ("rig", _DELETE, "rig", "Field required"),
    ("shaft.0.colour", "red", "shaft.1.colour", "Extra inputs"),
]


@pytest.mark.parametrize(("path", "value", "where", "why"), CASES)
def test_bad_field_names_field_and_reason(path, value, where, why):
    """Each mutation of a valid rig is rejected with the field's path and the reason."""
    data = _mutate(path, value)
    with pytest.raises(RigFileError) as err:
        _load(data)
    msg = str(err.value)
    assert where in msg
    assert why in msg


def test_unsorted_bearing_table():
    """A bearing table with unsorted speeds is rejected before any computation."""
    data = _base()
    data["bearings"][0] = {
        "node": "bearing1",
        "type": "table",
        "table": {
            "speeds_rpm": [1000, 500, 1500],
            **{k: [1e6, 1e6, 1e6] for k in ("kxx", "kyy", "cxx", "cyy")},
            **{k: [0, 0, 0] for k in ("kxy", "kyx", "cxy", "cyx")},
        },
    }
    with pytest.raises(RigFileError, match="strictly increasing"):
        _load(data)


def test_contact_without_housing():
    """A rub contact needs the seal-ring housing it rubs on."""
    data = _base()
    data["contact"] = {"node": "disk2", "clearance": "50 um", "stiffness": "1 MN/m"}
    with pytest.raises(RigFileError, match="housing"):
        _load(data)


def test_missing_file_and_bad_toml(tmp_path):
    """A path that does not exist, and a file that is not TOML, give one-line errors."""
    with pytest.raises(RigFileError, match="no such file"):
        load_rig(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[rig\nname = 1")
    with pytest.raises(RigFileError, match="not valid TOML"):
        load_rig(bad)


def test_units_are_converted_to_si():
    """Explicit units convert to SI: 50 mm = 0.05 m, 1 MN/m = 1e6 N/m, 60 rpm = 2π rad/s."""
    assert parse_quantity("50 mm", "length") == pytest.approx(0.05)
    assert parse_quantity("1 MN/m", "stiffness") == pytest.approx(1e6)
    assert parse_quantity("60 rpm", "speed") == pytest.approx(6.283185307)
    assert parse_quantity(3, "length") == 3.0
    with pytest.raises(ValueError, match="unknown unit"):
        parse_quantity("3 furlongs", "length")


def test_builtin_rig_geometry():
    """friswell_5_9_1: 7 nodes over 1.5 m, bored disks of the book's masses."""
    rig = load_rig("friswell_5_9_1")
    assert rig.n_nodes == 7
    assert rig.node_z[-1] == pytest.approx(1.5)
    # annulus 280/50 mm x 70 mm of steel 7810 kg/m^3
    import math

    m1 = 7810 * 0.07 * math.pi * (0.14**2 - 0.025**2)
    assert rig.disks[0].mass == pytest.approx(m1)
