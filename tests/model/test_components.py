"""The component interface: every part declares its DOF and gives its matrices; a part the
rig file does not know can be added in Python (``Rig.parts``) and every analysis sees it.

Reference: a Jeffcott rotor (massless shaft, disk m, pinned ends) with an extra spring k_s to
ground at the disk has ``omega = sqrt((k + k_s) / m)`` (springs in parallel).
"""

from __future__ import annotations

import dataclasses
import math
from typing import ClassVar

import numpy as np
import pytest

from rubsim.analysis.modal import modal
from rubsim.analysis.static import static_deflection
from rubsim.analysis.unbalance import unbalance_force
from rubsim.assembly import assemble
from rubsim.config.loader import load_rig, rig_from_data
from rubsim.dofs import DofKey, node_keys
from rubsim.elements.shaft import cowper_shear_coefficient
from rubsim.model.interface import Component, ComponentMatrices

E, G = 2.1e11, 8.1e10


def _beam_stiffness(L: float, d: float) -> float:
    """Mid-span stiffness of a simply supported Timoshenko beam, N/m."""
    kappa = cowper_shear_coefficient(E / (2 * G) - 1, 1.0, 0.0)
    inertia, area = math.pi * d**4 / 64, math.pi * d**2 / 4
    return 1 / (L**3 / (48 * E * inertia) + L / (4 * kappa * G * area))


def jeffcott() -> dict:
    """A massless 1 m, 20 mm shaft pinned at both ends with a 10 kg disk at mid-span."""
    return {
        "rig": {"name": "jeffcott"},
        "materials": [{"name": "steel", "E": E, "G": G, "rho": 7850}],
        "shaft": [{"length": "1 m", "outer_diameter": "20 mm", "material": "steel",
                   "elements": 2, "massless": True}],
        "labels": {"disk": 2},
        "disks": [{"node": "disk", "mass": "10 kg", "Id": 1e-3, "Ip": 2e-3}],
        "bearings": [{"node": 1, "type": "pinned"}, {"node": 3, "type": "pinned"}],
    }


@dataclasses.dataclass(frozen=True)
class GroundSpring:
    """A user component: an isotropic spring to ground on a node's x and y."""

    node: int
    stiffness: float

    speed_dependent: ClassVar[bool] = False
    rotor: ClassVar[bool] = False

    def dof_keys(self) -> tuple[DofKey, ...]:
        return node_keys(self.node, ("x", "y"))

    def matrices(self, speed: float) -> ComponentMatrices:
        return ComponentMatrices(K=self.stiffness * np.eye(2))


@pytest.mark.parametrize("name", ["modarot", "two_disk", "friswell_5_9_1"])
def test_every_part_is_a_component(name):
    """Every part of the built-in rigs satisfies the interface and its local matrices match
    the number of DOF it declares."""
    rig = load_rig(name)
    for part in rig.components():
        assert isinstance(part, Component)
        n = len(part.dof_keys())
        mats = part.matrices(100.0)
        for field in dataclasses.fields(mats):
            value = getattr(mats, field.name)
            assert value is None or np.shape(value) == (n, n)


def test_user_component_in_every_analysis():
    """A spring added through Rig.parts raises the Jeffcott frequency to sqrt((k + k_s)/m)
    (1e-9) and lowers the static sag to m g / (k + k_s); without it the result differs."""
    base = rig_from_data(jeffcott())
    ks = 5e4
    rig = base.replace(parts=(GroundSpring(1, ks),))
    k, m = _beam_stiffness(1.0, 0.02), 10.0
    for r, stiffness in ((rig, k + ks), (base, k)):
        res = modal(r, 0.0, n_modes=3)
        f = res.frequency_hz[np.asarray(res.kind) == "lateral"][0]
        assert f == pytest.approx(math.sqrt(stiffness / m) / (2 * math.pi), rel=1e-9)
        sag = static_deflection(r, 0.0).vertical_deflection()[1]
        assert sag == pytest.approx(-m * 9.81 / stiffness, rel=1e-9)
    K = assemble(rig, 0.0).K - assemble(base, 0.0).K
    assert K.nnz == 2 and K.sum() == pytest.approx(2 * ks)


def test_unbalance_force_from_its_component_hook():
    """The unbalance gives its own rotating force: me e^{i phase} (1, -i) per unit Omega^2."""
    rig = load_rig("friswell_5_9_1")
    u = rig.unbalances[0]
    f = unbalance_force(rig, rig.unbalances)
    a = u.me * np.exp(1j * u.phase)
    assert f[rig.dofs.rotor(u.node, "x")] == a and f[rig.dofs.rotor(u.node, "y")] == -1j * a
    assert np.count_nonzero(f) == 2


def test_fingerprints_of_earlier_results_files_still_match():
    """The content hash that ``--continue-from`` checks is the one results files written
    before the component interface carry (values of the previous release), and a rig that
    uses a new part (Rig.parts) hashes differently."""
    from rubsim.simulation.continuation import rig_fingerprint

    earlier = {"friswell_5_9_1": "017a5a8069838852", "modarot": "667e45344d11e595",
               "two_disk": "c686b1fc2e5e1c94"}
    for name, value in earlier.items():
        assert rig_fingerprint(load_rig(name)) == value
    rig = load_rig("friswell_5_9_1")
    assert rig_fingerprint(rig.replace(parts=(GroundSpring(1, 1e4),))) != earlier["friswell_5_9_1"]
