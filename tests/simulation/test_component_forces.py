"""Component forces turning with the shaft, massless DOF and constrained stations in a time
simulation.

References (independent of the integrator): the steady 1X response of the linear system,
``(K - Omega^2 M + i Omega C) X = F`` (:func:`rubsim.analysis.unbalance.unbalance_response`,
one complex solve per speed), and the Jeffcott rotor's closed form
``|X| = m e Omega^2 / |k - M Omega^2 + i c Omega|`` with the simply supported Timoshenko
beam's mid-span stiffness ``k = 1 / (L^3 / (48 E I) + L / (4 kappa G A))``
(Friswell et al. 2010, §3.7; Timoshenko & Gere).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import pytest

from rubsim.analysis.unbalance import unbalance_response
from rubsim.config.loader import rig_from_data
from rubsim.dofs import DofKey, node_keys
from rubsim.elements.shaft import cowper_shear_coefficient
from rubsim.errors import InputError
from rubsim.model.interface import ComponentMatrices
from rubsim.model.rig import Unbalance
from rubsim.simulation.options import RPM, RunOptions
from rubsim.simulation.records import RecordPlan
from rubsim.simulation.run import rotating_forces, simulate

E, G, RHO = 2.1e11, 8.1e10, 7850.0
SPEED_RPM = 600.0


@dataclass(frozen=True)
class GroundDamper:
    """A viscous damper to ground on a node's x and y."""

    node: int
    damping: float

    speed_dependent: ClassVar[bool] = False
    rotor: ClassVar[bool] = False

    def dof_keys(self) -> tuple[DofKey, ...]:
        return node_keys(self.node, ("x", "y"))

    def matrices(self, speed: float) -> ComponentMatrices:
        return ComponentMatrices(C=self.damping * np.eye(2))


@dataclass(frozen=True)
class TurningForce:
    """A generic force turning with the shaft: ``F = constant + Omega^2 per_speed_squared``
    on a node's (x, y, rx, ry); no matrices."""

    node: int
    constant: tuple = field(default=(0, 0, 0, 0))
    per_speed_squared: tuple = field(default=(0, 0, 0, 0))

    speed_dependent: ClassVar[bool] = False
    rotor: ClassVar[bool] = False

    def dof_keys(self) -> tuple[DofKey, ...]:
        return node_keys(self.node, ("x", "y", "rx", "ry"))

    def matrices(self, speed: float) -> ComponentMatrices:
        return ComponentMatrices()

    def rotating_force(self, speed: float) -> np.ndarray:
        return (np.asarray(self.constant, complex)
                + speed**2 * np.asarray(self.per_speed_squared, complex))


def _moment(m: float, phase: float = 0.0) -> tuple:
    """A bending moment ``m`` turning with the rotor (rotor-fixed): (0, 0, M_x, M_y)."""
    a = m * np.exp(1j * phase)
    return (0, 0, a, -1j * a)


def shaft_rig(massless: bool, elements: int = 4, bearing: dict | None = None,
              labels: dict | None = None) -> dict:
    """A 1 m, 20 mm steel shaft with a 10 kg disk at mid-span (node elements/2 + 1)."""
    mid = elements // 2 + 1
    support = bearing or {"type": "constant", "kxx": 2e5, "kyy": 2e5, "cxx": 300, "cyy": 300}
    return {
        "rig": {"name": "component_forces"},
        "materials": [{"name": "steel", "E": E, "G": G, "rho": RHO}],
        "shaft": [{"length": "1 m", "outer_diameter": "20 mm", "material": "steel",
                   "elements": elements, "massless": massless}],
        "labels": labels or {"seal": 2, "disk": mid},
        "disks": [{"node": "disk", "mass": "10 kg", "Id": 1e-3, "Ip": 2e-3}],
        "bearings": [{"node": 1, **support}, {"node": elements + 1, **support}],
    }


def _steady_1x(res, station: str, settle: float, speed: float) -> np.ndarray:
    """Complex 1X amplitude (x, y) of a station over a whole number of revolutions after
    ``settle`` (DFT at the spin speed, the mean removed)."""
    ds = res.dataset
    t = np.asarray(ds["time"])
    period = 2 * np.pi / speed
    n_rev = int((t[-1] - settle) / period)
    keep = (t >= t[-1] - n_rev * period + 1e-9)
    xy = np.asarray(ds["rotor_displacement"].sel(station=station))[:, keep]
    tk = t[keep]
    xy = xy - xy.mean(axis=1, keepdims=True)
    return 2 * (xy * np.exp(-1j * speed * tk)).mean(axis=1)


def _opts(duration: float, **kw) -> RunOptions:
    return RunOptions(duration=duration, speed_rpm=SPEED_RPM, rub=False, dt=1e-4,
                      motor="none", initial="rest", **kw)


def test_rotating_moment_pair_same_orbit_in_time_and_1x_response():
    """A rotor-fixed bending moment pair (a bow's equivalent load) from ``Rig.parts``: the
    steady orbit of a simulation started at rest equals the 1X response to < 1 % at the
    seal and the disk; without the parts the orbit is zero (the force really comes from the
    component)."""
    rig = rig_from_data(shaft_rig(massless=False))
    parts = (TurningForce(1, constant=_moment(0.08, 0.3)),
             TurningForce(3, constant=_moment(-0.08, 0.3)),
             GroundDamper(rig.labels["disk"], 150.0))
    rig = rig.replace(parts=parts)
    speed = SPEED_RPM * RPM
    ref = unbalance_response(rig, [speed])
    res = simulate(rig, _opts(2.0))
    for station in ("seal", "disk"):
        X = _steady_1x(res, station, 1.0, speed)
        expected = np.array([ref.complex_amplitude(station, d)[0] for d in ("x", "y")])
        assert np.abs(expected).min() > 1e-6  # a real orbit (~9 µm at the seal)
        assert np.abs(X - expected).max() < 0.01 * np.abs(expected).max()
    # the unbalance response without the components' forces is zero: they do the work
    assert not unbalance_response(rig, [speed], components=False).response.any()


def test_force_equal_to_an_unbalance_gives_its_response():
    """A generic component with ``Omega^2 me e^{i phase} (1, -i)`` on a node's x, y: the 1X
    response equals the unbalance's to 1e-12, and a run-up with it (its tangential term
    ``me dOmega/dt`` included) follows the unbalance's run to 1e-9."""
    me, phase = 2e-4, 0.7
    base = rig_from_data(shaft_rig(massless=False))
    node = base.labels["disk"]
    damper = GroundDamper(node, 150.0)
    a = me * np.exp(1j * phase)
    as_part = base.replace(parts=(damper, TurningForce(node, per_speed_squared=(a, -1j * a, 0, 0))))
    as_unbalance = base.replace(parts=(damper,), unbalances=(Unbalance(node, me, phase),))
    speeds = np.linspace(10.0, 150.0, 8)
    np.testing.assert_allclose(unbalance_response(as_part, speeds).response,
                               unbalance_response(as_unbalance, speeds).response,
                               rtol=1e-12, atol=1e-18)
    opts = RunOptions(duration=0.3, profile=((0.0, 0.3), (300.0, 900.0)), rub=False, dt=1e-4,
                      motor="none", initial="rest")
    forces = rotating_forces(as_part, opts)
    assert len(forces) == 1 and np.allclose(forces[0].per_speed_squared[:2], [a, -1j * a])
    run_part = simulate(as_part, opts).dataset["rotor_displacement"].values
    run_unb = simulate(as_unbalance, opts).dataset["rotor_displacement"].values
    swing = np.ptp(run_unb, axis=-1).max()
    assert swing > 1e-6
    assert np.abs(run_part - run_unb).max() < 1e-9 * swing


def test_rotating_force_of_another_form_only_at_constant_speed():
    """``F(Omega)`` that is not ``A + B Omega^2`` is taken at the start speed of a constant-
    speed run, and refused with a speed profile."""

    @dataclass(frozen=True)
    class Odd(TurningForce):
        def rotating_force(self, speed: float) -> np.ndarray:
            return np.array([speed, -1j * speed, 0, 0], complex)

    rig = rig_from_data(shaft_rig(massless=False))
    rig = rig.replace(parts=(Odd(3),))
    (force,) = rotating_forces(rig, _opts(0.1))
    assert force.constant[0] == pytest.approx(SPEED_RPM * RPM) and not force.per_speed_squared.any()
    profile = RunOptions(duration=0.3, profile=((0.0, 0.3), (300.0, 900.0)), rub=False)
    with pytest.raises(InputError, match="not of the form A \\+ B Omega\\^2"):
        rotating_forces(rig, profile)


def test_massless_jeffcott_steady_orbit_matches_closed_form():
    """A massless shaft (its nodes carry no inertia) on pins with a disk, an unbalance and a
    damper at the disk: ``simulate`` starts (``a0`` on the massive DOF) and the steady orbit
    from rest has the Jeffcott amplitude ``m e Omega^2 / |k - M Omega^2 + i c Omega|`` to
    < 1 %; the pinned stations record only their free DOF (x, y are 0)."""
    me, mass, c = 1e-4, 10.0, 120.0
    data = shaft_rig(massless=True, elements=2, bearing={"type": "pinned"},
                     labels={"pin": 1, "disk": 2})
    rig = rig_from_data(data)
    disk = rig.labels["disk"]
    rig = rig.replace(parts=(GroundDamper(disk, c),), unbalances=(Unbalance(disk, me),))
    kappa = cowper_shear_coefficient(E / (2 * G) - 1, 1.0, 0.0)
    inertia, area = math.pi * 0.02**4 / 64, math.pi * 0.02**2 / 4
    k = 1 / (1.0 / (48 * E * inertia) + 1.0 / (4 * kappa * G * area))
    speed = SPEED_RPM * RPM
    expected = me * speed**2 / abs(k - mass * speed**2 + 1j * c * speed)
    res = simulate(rig, _opts(3.0))
    X = _steady_1x(res, "disk", 1.5, speed)
    assert np.abs(X) == pytest.approx([expected, expected], rel=0.01)
    assert X[1] / X[0] == pytest.approx(-1j, abs=0.01)  # forward circular whirl
    pinned = res.dataset["rotor_displacement"].sel(station="pin").values
    assert not pinned.any()


def test_record_plan_probes_only_free_dofs():
    """A label on a pinned node probes its rz alone, one on a torsion-only inertia too; a
    free station probes x, y, rz."""
    data = shaft_rig(massless=True, elements=2, bearing={"type": "pinned"},
                     labels={"pin": 1, "disk": 2})
    rig = rig_from_data(data)
    plan = RecordPlan.of(rig)
    dofs = rig.dofs
    cols = dict(zip(plan.stations, plan.station_columns.tolist()))
    assert cols["pin"][:2] == [-1, -1] and cols["pin"][2] >= 0
    assert plan.probes[cols["pin"][2]] == dofs.rotor("pin", "rz")
    assert all(v >= 0 for v in cols["disk"])
    assert [plan.probes[v] for v in cols["disk"]] == [dofs.rotor("disk", d)
                                                      for d in ("x", "y", "rz")]


def test_torsion_only_station_records_its_torsion():
    """A motor as a torsion-only inertia (label ``drive``) on a coupling: its station
    probes rz alone; a short run records its torsion (the rz DOF's own value) and zero
    x, y; an unbalance on a pinned node does not stop the run."""
    data = {
        "rig": {"name": "two_inertia"},
        "materials": [{"name": "steel", "E": E, "G": G, "rho": RHO}],
        "shaft": [
            {"type": "coupling", "length": "50 mm", "torsional_stiffness": 3.2e4,
             "lateral_stiffness": "1 MN/m", "bending_stiffness": "1 kN*m/rad"},
            {"length": "0.3 m", "outer_diameter": "40 mm", "material": "steel",
             "massless": True},
        ],
        "labels": {"drive": 1, "disk": 2},
        "disks": [
            {"node": "drive", "kind": "torsion", "Ip": 0.06},
            {"node": "disk", "mass": 5.0, "Id": 0.01, "Ip": 0.02},
        ],
        "bearings": [{"node": 2, "type": "pinned"}, {"node": 3, "type": "pinned"}],
    }
    rig = rig_from_data(data)
    plan = RecordPlan.of(rig)
    cols = dict(zip(plan.stations, plan.station_columns.tolist()))
    assert cols["drive"][:2] == [-1, -1] and cols["drive"][2] >= 0
    # an unbalance on the pinned disk node: its force goes into the pins (no crash)
    rig = rig.replace(unbalances=(Unbalance(rig.labels["disk"], 1e-4),))
    res = simulate(rig, RunOptions(duration=0.05, profile=((0.0, 0.05), (600.0, 900.0)),
                                   rub=False, dt=1e-4, motor="pi", initial="rest"))
    drive = res.dataset["rotor_displacement"].sel(station="drive").values
    assert not drive.any()
    torsion = res.dataset["torsion"].sel(station="drive").values
    final = res.dataset["final_x"].values[rig.dofs.rotor("drive", "rz")]
    assert np.all(np.isfinite(torsion)) and torsion[-1] == np.float32(final)
