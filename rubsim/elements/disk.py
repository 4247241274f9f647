"""Rigid disk lumped at a rotor node.

Node DOF order ``[x, y, rx, ry, rz]`` (``docs/conventions.md``). The disk adds
``M = diag(m, m, Id, Id, Ip)`` and, per unit spin speed, the gyroscopic block
``[[0, Ip], [-Ip, 0]]`` on (rx, ry) (Friswell et al. 2010, ch. 5, rigid disk element).

With the spin axis tilted to ``n = (ry, -rx, 1)``, the angular momentum is
``H = Id (rx', ry', 0) + Ip Omega n``, and ``dH/dt = moment`` gives
``Id rx'' + Omega Ip ry' = Mx`` and ``Id ry'' - Omega Ip rx' = My``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from rubsim.dofs import ROTOR_DOF

if TYPE_CHECKING:
    from rubsim.model.components import Disk

_RX, _RY = ROTOR_DOF.index("rx"), ROTOR_DOF.index("ry")


def disk_inertia_from_geometry(
    outer_diameter: float, inner_diameter: float, thickness: float, density: float
) -> tuple[float, float, float]:
    """Mass and moments of inertia of a uniform annular disk.

    ``m = rho pi (ro^2 - ri^2) h``, ``Id = m (3 (ro^2 + ri^2) + h^2) / 12`` and
    ``Ip = m (ro^2 + ri^2) / 2`` (thick annular cylinder about its centre of mass).

    Parameters
    ----------
    outer_diameter, inner_diameter : float
        Disk diameters, m (``inner_diameter`` 0 for a full disk).
    thickness : float
        Axial thickness h, m.
    density : float
        Density, kg/m^3.

    Returns
    -------
    mass : float
        kg.
    Id : float
        Diametral moment of inertia, kg m^2.
    Ip : float
        Polar moment of inertia, kg m^2.
    """
    if not 0.0 <= inner_diameter < outer_diameter or thickness <= 0.0 or density <= 0.0:
        raise ValueError("invalid disk geometry or density")
    ro2, ri2 = (outer_diameter / 2.0) ** 2, (inner_diameter / 2.0) ** 2
    mass = density * np.pi * (ro2 - ri2) * thickness
    i_d = mass * (3.0 * (ro2 + ri2) + thickness**2) / 12.0
    i_p = mass * (ro2 + ri2) / 2.0
    return float(mass), float(i_d), float(i_p)


def disk_matrices(disk: Disk) -> tuple[np.ndarray, np.ndarray]:
    """Mass and gyroscopic (per unit speed) matrices of a rigid disk on ``[x, y, rx, ry, rz]``.

    Parameters
    ----------
    disk : Disk
        Mass (kg) and inertias Id, Ip (kg m^2).

    Returns
    -------
    M : numpy.ndarray
        ``diag(m, m, Id, Id, Ip)``, shape (5, 5).
    G : numpy.ndarray
        Skew-symmetric, ``G[rx, ry] = Ip``, ``G[ry, rx] = -Ip``, shape (5, 5).
    """
    inertia = {"x": disk.mass, "y": disk.mass, "rx": disk.Id, "ry": disk.Id, "rz": disk.Ip}
    mass = np.diag([inertia[d] for d in ROTOR_DOF])
    gyro = np.zeros_like(mass)
    gyro[_RX, _RY], gyro[_RY, _RX] = disk.Ip, -disk.Ip
    return mass, gyro
