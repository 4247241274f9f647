"""Every number of a rig file and of the run options is finite and plausible before any
computation, and impossible rigs (a mechanism, Ip > 2 Id, a zero-width arc) are refused.

Reference: issue 9, items 3, 4 and 10; the ranges are ``rubsim.config.limits``.
"""

from __future__ import annotations

import copy
import math
import tomllib
from importlib import resources

import numpy as np
import pytest

from rubsim.analysis.static import check_supported, rigid_lever_arms
from rubsim.assembly import assemble
from rubsim.config import limits as lim
from rubsim.config.loader import RigFileError, load_rig, parse_rig, rig_from_data
from rubsim.config.units import parse_quantity
from rubsim.elements.bearings import ConstantBearing
from rubsim.elements.disk import disk_inertia_from_geometry
from rubsim.elements.rotor import assemble_rotor
from rubsim.simulation.options import RunOptions

BUILTIN = ("friswell_5_9_1", "two_disk", "modarot")


def _base(name: str = "friswell_5_9_1") -> dict:
    return tomllib.loads(resources.files("rubsim.rigs").joinpath(f"{name}.toml").read_text())


def _load(data: dict):
    return rig_from_data(data)


def _set(data: dict, path: tuple, value) -> dict:
    out = copy.deepcopy(data)
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return out


def _is_number(v) -> bool:
    if isinstance(v, bool):
        return False
    if isinstance(v, (int, float)):
        return True
    if isinstance(v, str):
        try:
            float(v.split(" ", 1)[0])
            return True
        except ValueError:
            return False
    return False


def numeric_leaves(data, path=()):
    """Paths of every number (or "<number> <unit>" string) in a parsed rig file."""
    if isinstance(data, dict):
        items = data.items()
    elif isinstance(data, list):
        items = enumerate(data)
    else:
        return [path] if _is_number(data) else []
    out = []
    for k, v in items:
        out += numeric_leaves(v, (*path, k))
    return out


def _field_name(path: tuple) -> str:
    """A TOML path as the messages print it: 1-based list indices."""
    return ".".join(str(p + 1) if isinstance(p, int) else str(p) for p in path)


def _with(value: float, old) -> object:
    """``value`` in the form of ``old``: with its unit when old had one."""
    if isinstance(old, str) and " " in old.strip():
        return f"{value!r} {old.split(' ', 1)[1]}"
    return value


CASES = [
    (name, path)
    for name in BUILTIN
    for path in numeric_leaves(_base(name))
    if path[0] not in ("rig", "notes")  # free text
]


@pytest.mark.parametrize("bad", [math.nan, math.inf, 1e300, -1e300])
@pytest.mark.parametrize(("rig", "path"), CASES, ids=[f"{r}:{_field_name(p)}" for r, p in CASES])
def test_every_numeric_field_refuses_non_finite_and_absurd(rig, path, bad):
    """NaN, ±inf and ±1e300 in any numeric field of a built-in rig: refused, field named."""
    data = _base(rig)
    old = data
    for key in path:
        old = old[key]
    mutated = _set(data, path, _with(bad, old))
    with pytest.raises(RigFileError) as err:
        parse_rig(mutated)
    assert _field_name(path) in str(err.value)


def test_message_names_field_value_and_range():
    """The example of the issue: an absurd diameter, with the range it should be in."""
    data = _set(_base("modarot"), ("shaft", 2, "outer_diameter"), 1e300)
    with pytest.raises(RigFileError) as err:
        parse_rig(data)
    assert ("shaft.3.outer_diameter: 1e300 m is not a plausible diameter "
            "(allowed 1e-4 .. 10 m)") in str(err.value)


def test_infinite_shaft_length_names_the_length_not_a_load():
    """An infinite section length used to surface as a bearing-load error."""
    data = _set(_base("two_disk"), ("shaft", 0, "length"), math.inf)
    with pytest.raises(RigFileError) as err:
        _load(data)
    assert "shaft.1.length" in str(err.value)
    assert "load" not in str(err.value)


def test_builtin_rigs_are_inside_the_limits():
    """The shipped rigs load: the ranges admit a bench rig and its sub-µm seal clearance."""
    for name in BUILTIN:
        load_rig(name)


def test_industrial_values_are_admitted():
    """A 2 m turbine disk, 1 GN/m bearings and 1e3 kg m^2 inertias are plausible."""
    data = _base("friswell_5_9_1")
    data["disks"][1] = {"node": "disk2", "outer_diameter": "2 m", "inner_diameter": "50 mm",
                        "thickness": "200 mm", "material": "steel"}
    data["disks"][0] = {"node": "disk1", "mass": "5000 kg", "Id": "1000 kg*m^2",
                        "Ip": "1500 kg*m^2"}
    for b in data["bearings"]:
        b["kxx"] = b["kyy"] = "1000 MN/m"
    rig = _load(data)
    assert rig.disks[1].mass > 4000.0


@pytest.mark.parametrize(
    ("path", "value", "why"),
    [
        (("disks", 0, "node"), True, "expected a node number"),
        (("bearings", 0, "node"), 1.0, "expected a node number"),
        (("labels", "disk1"), True, "valid integer"),
        (("shaft", 0, "elements"), True, "valid integer"),
        (("shaft", 0, "elements"), 2.5, "valid integer"),
        (("bearings", 0, "kxx"), False, "got a boolean"),
        (("materials", 0, "rho"), [7810], "expected a density"),
        (("unbalance", 0, "me"), "1e-4", None),  # a bare string number is SI: accepted
    ],
)
def test_bools_and_floats_where_integers_belong(path, value, why):
    """``node = true`` is not node 1, ``elements = 2.5`` is not 2; a list is not a number."""
    data = _set(_base(), path, value)
    if why is None:
        _load(data)
        return
    with pytest.raises(RigFileError) as err:
        _load(data)
    assert _field_name(path) in str(err.value)
    assert why in str(err.value)


def test_bare_number_out_of_range_says_which_unit_was_assumed():
    """A density of 7.8 is refused with the SI unit it was read in and one that fits."""
    data = _set(_base(), ("materials", 0, "rho"), 7.8)
    with pytest.raises(RigFileError) as err:
        _load(data)
    msg = str(err.value)
    assert "materials.1.rho: 7.8 kg/m^3 is not a plausible density" in msg
    assert 'write "7.8 g/cm^3"?' in msg
    rig = _load(_set(_base(), ("materials", 0, "rho"), "7.81 g/cm^3"))
    assert rig.elements[0].material.rho == pytest.approx(7810.0)


def test_clearance_larger_than_the_shaft_radius_is_refused():
    """``clearance = "2"`` is 2 m on a 50 mm shaft: refused, with the assumed unit."""
    data = _set(_base("two_disk"), ("contact", "clearance"), "0.05")
    with pytest.raises(RigFileError) as err:
        _load(data)
    msg = str(err.value)
    assert "contact.clearance: 0.05 m (50 mm) is larger than the shaft radius (25 mm)" in msg
    assert 'bare numbers are SI metres: write "0.05 um"?' in msg
    data = _set(_base("two_disk"), ("contact", "clearance"), "2")
    with pytest.raises(RigFileError, match=r'contact\.clearance: 2 m .*write "2 um"\?'):
        _load(data)
    assert _load(_set(_base("two_disk"), ("contact", "clearance"), "0.5 um")).contact.clearance \
        == pytest.approx(5e-7)


@pytest.mark.parametrize(
    ("given", "says", "hint"),
    [("-30 mm", ("-0.03 m (-30 mm) is an interference (a clearance <= 0 is a preload) deeper "
                 "than the shaft radius (25 mm)"), False),
     ("30 mm", "0.03 m (30 mm) is larger than the shaft radius (25 mm)", False),
     ("-0.03", "-0.03 m (-30 mm) is an interference", True)],
)
def test_implausible_clearance_is_explained_as_given(given, says, hint):
    """A value given with its unit gets no "bare numbers are SI" hint (issue 9: "-30 mm" was
    told to write "-0.03 um"); a negative one is explained as the interference it is."""
    with pytest.raises(RigFileError) as err:
        _load(_set(_base("two_disk"), ("contact", "clearance"), given))
    msg = str(err.value)
    assert f"contact.clearance: {says}" in msg
    assert ("bare numbers are SI metres" in msg) == hint
    assert "\n" not in msg


def test_bearing_clearance_must_be_small_against_the_journal():
    data = _set(_base("two_disk"), ("bearings", 0, "radial_clearance"), "5 mm")
    with pytest.raises(RigFileError, match=r"bearings\.1: radial_clearance .* tenth of the journal"):
        _load(data)


def test_disk_polar_inertia_at_most_twice_the_diametral():
    """Ip <= 2 Id for a rigid body; a lumped drive inertia (kind = "drive") is exempt."""
    disk = {"node": "disk1", "mass": 10.0, "Id": 0.1, "Ip": 0.25}
    data = _base()
    data["disks"][0] = disk
    with pytest.raises(RigFileError, match=r"disks\.1: Ip = 0\.25 kg m\^2 exceeds 2 Id"):
        _load(data)
    data["disks"][0] = {**disk, "Ip": 0.2}  # the flat-disk limit Ip = 2 Id is allowed
    _load(data)
    data["disks"][0] = {**disk, "kind": "drive"}
    assert _load(data).disks[0].Ip == 0.25


@pytest.mark.parametrize("h", [1e-4, 0.01, 0.1, 1.0, 10.0])
def test_geometric_disks_satisfy_the_inertia_inequality(h):
    """The thick annulus formulas give Ip <= 2 Id, approaching equality as h -> 0."""
    _, Id, Ip = disk_inertia_from_geometry(0.3, 0.05, h, 7800.0)
    assert Ip <= 2 * Id
    if h == 1e-4:
        assert Ip == pytest.approx(2 * Id, rel=1e-6)


@pytest.mark.parametrize(
    ("arc", "ok"),
    [(["0 deg", "0 deg"], False), (["90 deg", "-90 deg"], False), ([-3.0, 3.2], True),
     (["-180 deg", "180 deg"], True), (["-180 deg", "200 deg"], False),
     ([0.0, 1e-11], False), (["10 deg", "10.05 deg"], False), (["10 deg", "10.1 deg"], True)],
)
def test_contact_arc_needs_a_positive_width_of_at_most_one_turn(arc, ok):
    """A zero-width arc, or one numerically zero (1e-11 rad, narrower than 0.1 deg), would
    silently switch the rub off."""
    data = _base("two_disk")
    data["contact"] = {**data["contact"], "kind": "arc", "arc": arc}
    if ok:
        _load(data)
    else:
        with pytest.raises(RigFileError, match=r"contact: arc .* width"):
            _load(data)


def test_unsupported_rotor_is_refused_naming_the_direction():
    """kyy = 0 on both bearings: no vertical support; on one: the rotor pivots about it."""
    data = _base()
    for b in data["bearings"]:
        b["kyy"] = 0
    with pytest.raises(RigFileError, match=r"not supported vertically \(y\): no bearing has kyy"):
        _load(data)
    data = _base()
    data["bearings"][0]["kxx"] = 0
    with pytest.raises(RigFileError, match=r"not supported horizontally \(x\): only bearing2"):
        _load(data)
    data = _base()
    data["bearings"][0]["kyy"] = 1e-300  # "positive" but no support: refused as such
    with pytest.raises(RigFileError, match=r"bearings\.1\.kyy: a direct stiffness is 0"):
        _load(data)


def _plane_dofs(rig, axis: str) -> np.ndarray:
    """Rotor DOF of one lateral plane (x with ry, y with rx) plus pedestal ones."""
    d = rig.dofs
    rot = "ry" if axis == "x" else "rx"
    idx = d.rotor_dofs(axis) + d.rotor_dofs(rot)
    idx += [d.pedestal(k, axis) for k in range(len(rig.pedestals))]
    return np.array(sorted(idx))


def _rigid_mode(rig, axis: str, u0: float, theta: float) -> np.ndarray:
    d = rig.dofs
    v = np.zeros(d.size)
    s = rigid_lever_arms(rig)
    v[d.rotor_dofs(axis)] = u0 + theta * s
    v[d.rotor_dofs("ry" if axis == "x" else "rx")] = theta if axis == "x" else -theta
    return v


def test_rigid_lever_arms_are_zero_energy_modes_of_the_rotor():
    """Independent check of the rule: K_rotor v = 0 for the translation and the tilt (modarot
    has a flexible coupling, across which the lever arm does not grow)."""
    rig = load_rig("modarot")
    rot = assemble_rotor(rig.n_nodes, rig.elements, rig.disks, rig.couplings)
    n = 5 * rig.n_nodes
    for axis in "xy":
        for u0, theta in ((1.0, 0.0), (0.0, 1.0)):
            v = _rigid_mode(rig, axis, u0, theta)[:n]
            scale = abs(rot.K).max() * np.abs(v).max()
            assert np.abs(rot.K @ v).max() < 1e-9 * scale


def test_support_rule_agrees_with_the_static_stiffness():
    """Supported: the plane's stiffness is positive definite; refused: it has a null vector."""
    rig = load_rig("friswell_5_9_1")
    check_supported(rig)
    for axis in "xy":
        idx = _plane_dofs(rig, axis)
        K = assemble(rig, 0.0).K.toarray()[np.ix_(idx, idx)]
        assert np.linalg.eigvalsh((K + K.T) / 2).min() > 0
    one_y = (rig.bearings[0], rig.bearings[1].__class__(
        rig.bearings[1].node, ConstantBearing(1e6, 0, 0, 0.0), None, "bearing2"))
    free = rig.replace(bearings=one_y)
    with pytest.raises(ValueError, match=r"vertically \(y\): only bearing1"):
        check_supported(free)
    K = assemble(free, 0.0).K
    v = _rigid_mode(free, "y", 0.0, 1.0)  # pivots about bearing 1 (lever arm 0)
    assert np.abs(K @ v).max() < 1e-9 * abs(K).max()
    check_supported(rig.replace(bearings=(rig.bearings[0], rig.bearings[1].__class__(
        rig.bearings[1].node, ConstantBearing(0.0, 0, 0, 1e6), None, "b2"),
        rig.bearings[1].__class__(3, ConstantBearing(1e6, 0, 0, 0.0), None, "b3"))))


def test_loader_messages_name_the_field():
    """Two bearings on one node, a mass-less rig: each message names its field."""
    data = _base()
    data["bearings"][1]["node"] = "bearing1"
    with pytest.raises(RigFileError, match=r"bearings\.2\.node: on the same node as bearings\.1"):
        _load(data)
    data = _base()
    del data["bearings"][1]
    with pytest.raises(RigFileError, match=r"bearings: 1 given"):
        _load(data)
    data = _base("two_disk")
    data["gravity"] = 0
    with pytest.raises(RigFileError, match=r"bearings\.1\.load: the static load"):
        _load(data)


def test_deeply_nested_array_and_huge_or_binary_file(tmp_path):
    """A 5000-deep nested array, a 5 MiB file and a binary file: one clean error each."""
    deep = tmp_path / "deep.toml"
    deep.write_text("x = " + "[" * 5000 + "]" * 5000 + "\n")
    with pytest.raises(RigFileError, match="nested too deeply"):
        load_rig(deep)
    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * (5 * 2**20) + "\n")
    with pytest.raises(RigFileError, match="too large for a rig file"):
        load_rig(big)
    binary = tmp_path / "bin.toml"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(RigFileError, match="not a text"):
        load_rig(binary)


def test_friction_has_one_range_for_rig_file_and_run_option():
    """``--friction 11`` and ``friction = 11`` are refused alike, at the same bound."""
    top = lim.FRICTION.hi
    for value, ok in ((top, True), (top * 1.001, False), (11.0, False), (-0.1, False)):
        data = _set(_base("two_disk"), ("contact", "friction"), value)
        if ok:
            _load(data)
            RunOptions(duration=1.0, speed_rpm=700, friction=value)
            continue
        with pytest.raises(RigFileError, match="contact.friction"):
            _load(data)
        with pytest.raises(ValueError, match=r"^friction: .*allowed 0 \.\. 2"):
            RunOptions(duration=1.0, speed_rpm=700, friction=value)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"duration": math.nan}, "duration"),
        ({"duration": 1e300}, "duration"),
        ({"dt": math.inf}, "dt"),
        ({"dt": 1e-300}, "dt"),
        ({"speed_rpm": math.nan}, "speed"),
        ({"speed_rpm": 1e300}, "speed"),
        ({"speed_rpm": -5.0}, "speed"),
        ({"clearance": math.nan}, "clearance"),
        ({"clearance": 1e300}, "clearance"),
        ({"contact_stiffness": math.inf}, "contact_stiffness"),
        ({"contact_stiffness": 0.0}, "contact_stiffness"),
        ({"friction": math.nan}, "friction"),
        ({"settle": math.nan}, "settle"),
        ({"settle": -1.0}, "settle"),
        ({"settle": 5.0}, "settle"),
        ({"motor_bandwidth_hz": math.inf}, "motor_bandwidth_hz"),
        ({"record_every": True}, "record_every"),
        ({"record_every": 0}, "record_every"),
        ({"speed_rpm": None, "profile": ((0.0, math.inf), (500.0, 1000.0))}, "profile"),
        ({"speed_rpm": None, "profile": ((0.0, 1.0), (500.0, math.nan))}, "profile"),
    ],
)
def test_run_options_refuse_non_finite_and_absurd(kwargs, field):
    """Each option: one ``field: reason`` message before anything is computed."""
    args = {"duration": 2.0, "speed_rpm": 700.0, **kwargs}
    with pytest.raises(ValueError) as err:
        RunOptions(**args)
    assert str(err.value).startswith(f"{field}: ")


def test_units_table_reads_density_in_g_per_cm3():
    assert parse_quantity("7.85 g/cm^3", "density") == pytest.approx(7850.0)


def test_docs_list_every_range():
    """docs/rig_file.md shows each range of rubsim.config.limits as the messages print it."""
    from pathlib import Path

    doc = (Path(__file__).parents[2] / "docs" / "rig_file.md").read_text()
    for name, limit in vars(lim).items():
        if isinstance(limit, lim.Limit):
            assert limit.allowed in doc, (name, limit.allowed)


@pytest.mark.parametrize("field", ["Id", "Ip"])
def test_coupling_only_node_needs_its_disk_inertia(field):
    """modarot's motor node is joined only by the coupling: Id = 0 or Ip = 0 there would
    leave a massless DOF (a singular mass matrix) and is refused naming the disk field."""
    for tiny in (0.0, 1e-300):
        data = _base("modarot")
        data["disks"][0][field] = tiny
        with pytest.raises(RigFileError, match=rf"disks\.1\.{field}: node 1 is joined only by"):
            _load(data)
    data = _base("modarot")
    del data["disks"][0]
    with pytest.raises(RigFileError, match=r"shaft: node 1 is joined only by couplings"):
        _load(data)


def test_bearing_model_errors_name_the_bearing_and_speed():
    """A bearing model that cannot give coefficients at a speed: the message says which."""

    class Refusing(ConstantBearing):
        def coefficients(self, speed):
            raise ValueError("eccentricity ratios must lie in the open interval (0, 1)")

    rig = load_rig("friswell_5_9_1")
    b = rig.bearings[1]
    bad = rig.replace(bearings=(rig.bearings[0], b.__class__(b.node, Refusing(1, 0, 0, 1),
                                                              None, "bearing2")))
    with pytest.raises(ValueError, match=r"^bearing2 at 600 rpm: eccentricity"):
        assemble(bad, 600 * 2 * math.pi / 60)
