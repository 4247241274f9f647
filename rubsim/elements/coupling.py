"""Stiffness and damping of a massless flexible coupling between two rotor nodes."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from rubsim.dofs import ROTOR_DOF

if TYPE_CHECKING:
    from rubsim.model.components import Coupling


def coupling_matrices(coupling: Coupling) -> tuple[np.ndarray, np.ndarray]:
    """10x10 stiffness and damping of a coupling on [node a (5 DOF), node b (5 DOF)].

    Each DOF pair (a, b) gets the spring ``k [[1, -1], [-1, 1]]``: the coupling transmits
    force only through the relative displacement of its two flanges, so rigid-body motions
    of the pair are free (no net force, no net moment at zero length).

    Parameters
    ----------
    coupling : Coupling

    Returns
    -------
    K, C : numpy.ndarray
        N/m, N m/rad; N m s/rad (torsion only).
    """
    n = len(ROTOR_DOF)
    K = np.zeros((2 * n, 2 * n))
    C = np.zeros((2 * n, 2 * n))
    springs = {
        "x": coupling.lateral_stiffness,
        "y": coupling.lateral_stiffness,
        "rx": coupling.bending_stiffness,
        "ry": coupling.bending_stiffness,
        "rz": coupling.torsional_stiffness,
    }
    pair = np.array([[1.0, -1.0], [-1.0, 1.0]])
    for name, k in springs.items():
        dof = ROTOR_DOF.index(name)
        K[np.ix_([dof, n + dof], [dof, n + dof])] += k * pair
    rz = ROTOR_DOF.index("rz")
    C[np.ix_([rz, n + rz], [rz, n + rz])] += coupling.torsional_damping * pair
    return K, C
