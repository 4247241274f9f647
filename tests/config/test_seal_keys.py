"""The rig file's seal placement and static-state keys: read, defaulted, and bad values named.

Reference: the rig-file contract (one message naming the field and the reason) and issue 8
item 1 (seal offset from a named reference, preload, static state).
"""

from __future__ import annotations

import copy
import tomllib
import warnings
from importlib import resources

import pytest

from rubsim.config.loader import PreloadWarning, RigFileError, build_rig, parse_rig


def _base() -> dict:
    text = resources.files("rubsim.rigs").joinpath("two_disk.toml").read_text()
    return tomllib.loads(text)


def _load(**changes):
    data = copy.deepcopy(_base())
    static = changes.pop("static", None)
    data["contact"].update(changes)
    if static is not None:
        data["static"] = static
    return build_rig(parse_rig(data))


def test_defaults_are_todays_behaviour():
    rig = _load()
    assert rig.contact.reference == "static"
    assert rig.contact.offset == (0.0, 0.0)
    assert rig.static_state == "film_equilibrium"


def test_offset_reference_and_static_state_are_read_in_si():
    rig = _load(reference="bearing_line", offset=["2 um", "-0.5 mm"],
                static={"state": "linearised"})
    assert rig.contact.reference == "bearing_line"
    assert rig.contact.offset == pytest.approx((2e-6, -5e-4))
    assert rig.static_state == "linearised"


@pytest.mark.parametrize(("clearance", "says"), [
    ("-3 um", "preload.*interferes with the rotor by 3 µm at rest"),
    ("0 um", "preload.*touches the rotor at rest.*interference 0 µm"),
])
def test_preload_is_accepted_with_a_warning_in_micrometres(clearance, says):
    with pytest.warns(PreloadWarning, match=says):
        rig = _load(clearance=clearance)
    assert rig.contact.clearance == pytest.approx(float(clearance.split()[0]) * 1e-6)


def test_positive_clearance_gives_no_preload_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error", PreloadWarning)
        _load(clearance="4 um")


BAD = [
    ({"clearance": float("nan")}, "contact.clearance", "finite"),
    ({"clearance": float("inf")}, "contact.clearance", "finite"),
    ({"clearance": "3 kg"}, "contact.clearance", "is a mass"),
    ({"offset": ["1 um"]}, "contact.offset", "at least 2"),
    ({"offset": ["1 um", "2 um", "3 um"]}, "contact.offset", "at most 2"),
    ({"offset": ["1 um", float("nan")]}, "contact.offset", "finite"),
    ({"offset": ["1 um", "1 rad"]}, "contact.offset", "is a angle"),
    ({"reference": "housing"}, "contact.reference", "'static' or 'bearing_line'"),
    ({"static": {"state": "sagging"}}, "static.state", "'film_equilibrium' or 'linearised'"),
    ({"static": {"mode": "linearised"}}, "static.mode", "Extra inputs"),
]


@pytest.mark.parametrize(("change", "where", "why"), BAD)
def test_bad_seal_values_name_the_field_and_reason(change, where, why):
    with pytest.raises(RigFileError) as err:
        _load(**change)
    msg = str(err.value)
    assert where in msg and why in msg, msg
