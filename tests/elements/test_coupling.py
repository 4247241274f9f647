"""Flexible couplings: massless springs between two nodes (lateral, angular, torsional).

References: two inertias on a torsional spring, omega = sqrt(k_t (J1 + J2) / (J1 J2));
two masses on a spring, omega = sqrt(k (m1 + m2) / (m1 m2)); rigid-body motions of the pair
are free (the spring acts on the relative motion only).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from rubsim.config.loader import RigFileError, build_rig, parse_rig
from rubsim.elements.coupling import coupling_matrices
from rubsim.elements.rotor import assemble_rotor
from rubsim.model.components import Coupling, Disk

KT, KL, KB = 1.33e5, 2e6, 3e3


def _pair():
    c = Coupling(0, 0.1, KT, KL, KB, torsional_damping=5.0)
    disks = [Disk(0, 3.0, 0.01, 0.2), Disk(1, 5.0, 0.02, 0.05)]
    return assemble_rotor(2, [], disks, [c])


def test_coupling_matrix_is_symmetric_with_rigid_body_modes():
    """K symmetric, PSD, with the 5 rigid motions of the pair (equal DOF at both nodes) free."""
    K, C = coupling_matrices(Coupling(0, 0.1, KT, KL, KB, 5.0))
    np.testing.assert_allclose(K, K.T)
    assert np.linalg.eigvalsh(K).min() > -1e-9
    for d in range(5):
        rigid = np.zeros(10)
        rigid[[d, 5 + d]] = 1.0
        np.testing.assert_allclose(K @ rigid, 0.0, atol=1e-9)
    assert C[4, 4] == 5.0 and C[4, 9] == -5.0


def test_two_inertias_on_the_coupling():
    """Torsion: sqrt(k_t (J1+J2)/(J1 J2)); lateral: sqrt(k (m1+m2)/(m1 m2))."""
    rot = _pair()
    K, M = rot.K.toarray(), rot.M.toarray()
    tz = [4, 9]
    w = np.sqrt(np.abs(sla.eigh(K[np.ix_(tz, tz)], M[np.ix_(tz, tz)], eigvals_only=True)))
    assert w[1] == pytest.approx(np.sqrt(KT * (0.2 + 0.05) / (0.2 * 0.05)), rel=1e-12)
    x = [0, 5]
    w = np.sqrt(np.abs(sla.eigh(K[np.ix_(x, x)], M[np.ix_(x, x)], eigvals_only=True)))
    assert w[1] == pytest.approx(np.sqrt(KL * 8.0 / 15.0), rel=1e-12)


def test_coupling_in_a_rig_file():
    """A shaft line with a coupling section: one more node, spring between its neighbours."""
    data = {
        "rig": {"name": "coupled"},
        "materials": [{"name": "steel", "E": 2.1e11, "G": 8.1e10, "rho": 7850}],
        "shaft": [
            {"type": "coupling", "length": "80 mm", "torsional_stiffness": "1.33e5 N*m/rad",
             "lateral_stiffness": "2 MN/m", "bending_stiffness": "3000 N*m/rad"},
            {"length": 1.0, "outer_diameter": 0.05, "material": "steel", "elements": 4},
        ],
        "disks": [{"node": 1, "kind": "drive", "mass": 10.0, "Id": 0.05, "Ip": 0.2}],
        "bearings": [{"node": n, "type": "constant", "kxx": 1e6, "kyy": 1e6} for n in (2, 6)],
    }
    rig = build_rig(parse_rig(data))
    assert rig.n_nodes == 6 and len(rig.couplings) == 1 and len(rig.elements) == 4
    assert rig.node_z[1] == pytest.approx(0.08)
    assert rig.elements[0].node == 1
    data["shaft"][0]["torsional_stiffness"] = "-1 N*m/rad"
    with pytest.raises(RigFileError, match=r"shaft\.1\.torsional_stiffness"):
        build_rig(parse_rig(data))
