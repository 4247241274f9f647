"""What a rig file can now say: massless shafts, pinned supports, torsion-only inertias, a
rigid stator, housing values with units. Each against an independent result.

References: Jeffcott rotor ``omega = sqrt(k / m)`` with the simply supported beam's mid-span
stiffness ``k = 1 / (L^3 / (48 E I) + L / (4 kappa G A))`` (Euler-Bernoulli ``48 E I / L^3``
plus the Timoshenko shear term; Timoshenko & Gere, *Mechanics of Materials*); the uniform
simply supported beam under its weight, ``5 q L^4 / (384 E I) + q L^2 / (8 kappa G A)``; the
two-inertia torsional system ``omega = sqrt(k (J1 + J2) / (J1 J2))`` (Den Hartog,
*Mechanical Vibrations*, §6); two springs in series for a rotor pressed on a rigid stator.
"""

from __future__ import annotations

import copy
import math
import warnings

import numpy as np
import pytest

from rubsim.analysis.modal import modal
from rubsim.analysis.static import seal_interference, static_deflection
from rubsim.config.loader import RigFileError, rig_from_data
from rubsim.elements.shaft import cowper_shear_coefficient

E, G, RHO = 2.1e11, 8.1e10, 7850.0
NU = E / (2 * G) - 1
KAPPA = cowper_shear_coefficient(NU, 1.0, 0.0)


def _beam_stiffness(L: float, d: float) -> float:
    """Mid-span stiffness of a simply supported Timoshenko beam, N/m."""
    inertia, area = math.pi * d**4 / 64, math.pi * d**2 / 4
    return 1 / (L**3 / (48 * E * inertia) + L / (4 * KAPPA * G * area))


def jeffcott(massless: bool = True, bearing: dict | None = None, elements: int = 2) -> dict:
    """A 1 m, 20 mm shaft pinned at both ends with a 10 kg disk at mid-span."""
    support = bearing or {"type": "pinned"}
    return {
        "rig": {"name": "jeffcott"},
        "materials": [{"name": "steel", "E": E, "G": G, "rho": RHO}],
        "shaft": [{"length": "1 m", "outer_diameter": "20 mm", "material": "steel",
                   "elements": elements, "massless": massless}],
        "labels": {"disk": elements // 2 + 1},
        "disks": [{"node": "disk", "mass": "10 kg", "Id": 1e-3, "Ip": 2e-3}],
        "bearings": [{"node": 1, **support}, {"node": elements + 1, **support}],
    }


def test_jeffcott_massless_shaft_on_pins():
    """Massless shaft + disk on pinned supports: the first lateral frequency is sqrt(k/m) to
    1e-9 (the Timoshenko element is exact in statics), 0.04 % below Euler-Bernoulli's
    48 E I / L^3 (the shear term, really in the model); the pins are no stiff springs: the
    system has 4 DOF fewer and no mode above the disk's own."""
    rig = rig_from_data(jeffcott())
    k, m = _beam_stiffness(1.0, 0.02), 10.0
    res = modal(rig, 0.0, n_modes=3)
    lateral = res.frequency_hz[np.asarray(res.kind) == "lateral"]
    assert lateral[:2] == pytest.approx([math.sqrt(k / m) / (2 * math.pi)] * 2, rel=1e-9)
    eb = math.sqrt(48 * E * (math.pi * 0.02**4 / 64) / m) / (2 * math.pi)
    assert 1e-4 < 1 - lateral[0] / eb < 1e-3
    assert rig.dofs.size == 5 * 3 - 4
    # a shaft with its mass is lower: the option really removes the shaft's inertia
    heavy = modal(rig_from_data(jeffcott(massless=False)), 0.0, n_modes=3)
    assert heavy.frequency_hz[np.asarray(heavy.kind) == "lateral"][0] < 0.99 * lateral[0]


def test_pinned_beam_static_deflection():
    """A uniform simply supported beam under its own weight, pinned in the seed paper's
    "linearised" state (the weight on the supports): mid-span deflection equals the closed
    form to 1e-6 and the pins do not move; 1 MN/m spring supports sink by R/k instead."""
    data = jeffcott(massless=False, elements=16)
    data["disks"] = []
    data["static"] = {"state": "linearised"}
    rig = rig_from_data(data)
    area, inertia = math.pi * 0.02**2 / 4, math.pi * 0.02**4 / 64
    q = RHO * area * 9.81
    expected = 5 * q / (384 * E * inertia) + q / (8 * KAPPA * G * area)
    v = static_deflection(rig, 0.0).vertical_deflection()
    assert -v[8] == pytest.approx(expected, rel=1e-6)
    assert v[0] == 0.0 and v[16] == 0.0
    spring = copy.deepcopy(data)
    for b in spring["bearings"]:
        b.update(type="constant", kxx=1e6, kyy=1e6)
    sunk = static_deflection(rig_from_data(spring), 0.0).vertical_deflection()
    assert sunk[0] == pytest.approx(-q / 2 / 1e6, rel=1e-9)


def test_pinned_support_refuses_a_pedestal():
    data = jeffcott()
    data["bearings"][0]["pedestal"] = {"mass": 1.0, "kx": 1e6, "ky": 1e6}
    with pytest.raises(RigFileError, match="bearings.1: .*pinned support .*no pedestal"):
        rig_from_data(data)


def two_inertia(j1: float, j2: float, k: float) -> dict:
    """A motor (torsion-only inertia j1 on its own bearings) coupled by k to a disk j2 on a
    massless, pinned stub shaft (its far end free in torsion: it carries no torque)."""
    return {
        "rig": {"name": "two_inertia"},
        "materials": [{"name": "steel", "E": E, "G": G, "rho": RHO}],
        "shaft": [
            {"type": "coupling", "length": "50 mm", "torsional_stiffness": k,
             "lateral_stiffness": "1 MN/m", "bending_stiffness": "1 kN*m/rad"},
            {"length": "0.3 m", "outer_diameter": "40 mm", "material": "steel",
             "massless": True},
        ],
        "labels": {"drive": 1, "disk": 2},
        "disks": [
            {"node": "drive", "kind": "torsion", "Ip": j1},
            {"node": "disk", "mass": 5.0, "Id": 0.01, "Ip": j2},
        ],
        "bearings": [{"node": 2, "type": "pinned"}, {"node": 3, "type": "pinned"}],
    }


def test_two_inertia_torsional_frequency():
    """J1 - k - J2: the torsional frequency is sqrt(k (J1 + J2) / (J1 J2)) to 1e-9; the motor
    node has only its torsion DOF."""
    j1, j2, k = 0.06, 0.02, 3.2e4
    rig = rig_from_data(two_inertia(j1, j2, k))
    res = modal(rig, 0.0, n_modes=6)
    torsional = res.frequency_hz[(np.asarray(res.kind) == "torsional") & (res.frequency_hz > 0)]
    assert torsional[0] == pytest.approx(
        math.sqrt(k * (j1 + j2) / (j1 * j2)) / (2 * math.pi), rel=1e-9)
    assert not rig.dofs.is_free("drive", "x") and rig.dofs.is_free("drive", "rz")


def test_torsion_inertia_only_on_a_coupling_node():
    """A torsion-only inertia on a shaft node (which it would pin) is refused, as is a
    bearing on its node."""
    data = two_inertia(0.06, 0.02, 3.2e4)
    data["disks"][0]["node"] = 3
    with pytest.raises(RigFileError, match="disks.1: .*node 3 is on the shaft"):
        rig_from_data(data)
    data = two_inertia(0.06, 0.02, 3.2e4)
    data["disks"][0]["mass"] = 1.0
    with pytest.raises(RigFileError, match="given by Ip alone, not mass"):
        rig_from_data(data)


def test_rigid_stator_contact_series_springs():
    """A rotor pressed on a fixed rigid stator (no housing) by an interference p settles at
    the series-spring force N = k k_c p / (k + k_c), k the shaft's mid-span stiffness."""
    from rubsim.simulation.options import RunOptions
    from rubsim.simulation.run import simulate

    data = jeffcott(massless=False, elements=4)
    data["damping"] = {"rayleigh_mass": 200.0}
    p, kc = 20e-6, 2e5
    data["contact"] = {"node": "disk", "stator": "rigid", "kind": "point", "clearance": "0 um",
                       "stiffness": kc, "friction": 0.0, "direction": -math.pi / 2,
                       "offset": [0.0, p]}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rig = rig_from_data(data)
        assert rig.housing is None
        assert seal_interference(rig, 1.0).interference == pytest.approx(p)
        run = simulate(rig, RunOptions(duration=0.3, speed_rpm=1.0, dt=1e-4, initial="rest"))
    k = _beam_stiffness(1.0, 0.02)
    force = float(run.dataset["normal_force"][-1])
    assert force == pytest.approx(k * kc * p / (k + kc), rel=1e-3)
    assert force < 0.9 * kc * p  # the shaft gives way: not the stator's force alone
    data.pop("contact")
    with pytest.raises(RigFileError, match="housing"):
        rig_from_data({**data, "contact": {"node": "disk", "clearance": "5 um",
                                           "stiffness": kc}})


def test_housing_values_with_units():
    """Housing stiffness and damping take units like every other field (N/m on x, y, z,
    N m/rad on rx, ry, rz); a unit of the wrong kind names the field."""
    from rubsim.calibrate.fit import read_rig_table
    from rubsim.config.loader import load_rig

    data = read_rig_table("two_disk")
    data["housing"].pop("damped_frequencies_hz")
    data["housing"]["stiffness"] = ["1 MN/m", "2 MN/m", "3 MN/m", "4 kN*m/rad", "5 N m/rad", 6]
    data["housing"]["damping"] = ["1 kN s/m", 2, 3, "4 N m s/rad", 5, 6]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rig = rig_from_data(data)
        assert load_rig("two_disk").housing is not None
    np.testing.assert_array_equal(rig.housing.stiffness_diag, [1e6, 2e6, 3e6, 4e3, 5, 6])
    np.testing.assert_array_equal(rig.housing.damping_diag, [1e3, 2, 3, 4, 5, 6])
    data["housing"]["stiffness"][3] = "4 MN/m"
    with pytest.raises(RigFileError, match="housing.stiffness: .*torsional"):
        rig_from_data(data)


@pytest.mark.parametrize("data", [jeffcott(), two_inertia(0.06, 0.02, 3.2e4)],
                         ids=["jeffcott", "two_inertia"])
def test_mass_stiffness_scale_covers_the_new_parts(data):
    """rubsim.calibrate's mass/stiffness scale multiplies a torsion-only inertia and leaves
    pins alone: the natural frequencies stay the same (M^-1 K unchanged) while the masses
    halve."""
    from rubsim.calibrate.scale import scale_mass_stiffness

    rig, half = rig_from_data(data), rig_from_data(scale_mass_stiffness(data, 0.5))
    f0 = modal(rig, 0.0, n_modes=3).frequency_hz
    np.testing.assert_allclose(modal(half, 0.0, n_modes=3).frequency_hz, f0, rtol=1e-9)
    mass = lambda r: [d.mass for d in r.disks] + [t.Ip for t in r.inertias]  # noqa: E731
    np.testing.assert_allclose(mass(half), 0.5 * np.array(mass(rig)), rtol=1e-12)


def test_point_mass_on_a_massless_shaft_needs_a_polar_inertia():
    """A point mass (Id = Ip = 0) on a massless shaft leaves the torsion without any mass:
    refused in one line; with a small disk (1e-6 kg m^2) the Jeffcott frequency is sqrt(k/m)."""
    data = jeffcott()
    data["disks"][0].update(Id=0.0, Ip=0.0)
    with pytest.raises(RigFileError, match="no disk has a polar inertia Ip"):
        rig_from_data(data)
    data["disks"][0].update(Id=1e-6, Ip=1e-6)
    res = modal(rig_from_data(data), 0.0, n_modes=3)
    k = _beam_stiffness(1.0, 0.02)
    lateral = res.frequency_hz[np.asarray(res.kind) == "lateral"]
    assert lateral[0] == pytest.approx(math.sqrt(k / 10.0) / (2 * math.pi), rel=1e-9)


def test_calibration_frequencies_of_massless_shafts_equal_the_closed_forms():
    """rubsim.calibrate's block-wise frequencies condense massless DOF as modal does: the
    Jeffcott rotor's sqrt(k/m) and the two-inertia torsional frequency to 1e-9 (the dense
    solve used to fail with 'B is not positive definite')."""
    from rubsim.calibrate import mode_frequencies

    k, m = _beam_stiffness(1.0, 0.02), 10.0
    lateral = mode_frequencies(rig_from_data(jeffcott()), 0.0, kinds=("lateral",))["lateral"]
    assert lateral[:2] == pytest.approx([math.sqrt(k / m) / (2 * math.pi)] * 2, rel=1e-9)
    j1, j2, kt = 0.06, 0.02, 3.2e4
    torsional = mode_frequencies(rig_from_data(two_inertia(j1, j2, kt)), 0.0,
                                 kinds=("torsional",))["torsional"]
    assert torsional[0] == pytest.approx(
        math.sqrt(kt * (j1 + j2) / (j1 * j2)) / (2 * math.pi), rel=1e-9)
