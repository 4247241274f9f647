"""Assembly of the rotor-only matrices (shaft elements, disks and couplings).

The rotor parts are components (:mod:`rubsim.model.interface`); this sums them on the rotor
DOF alone with :func:`rubsim.assembly.assemble_components` (the DOF map of the rotor nodes).
Bearings, pedestals and the housing are added by the system assembly (``rubsim.assembly``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import scipy.sparse as sp

from rubsim.dofs import DofMap

if TYPE_CHECKING:
    from rubsim.model.components import Coupling, Disk, ShaftElement


@dataclass(frozen=True)
class RotorMatrices:
    """Rotor matrices on the ``5 n_nodes`` rotor DOF, for ``M q'' + Omega G q' + K q = f``.

    Attributes
    ----------
    M : scipy.sparse.csr_array
        Mass, kg (kg m^2 on rotations).
    K : scipy.sparse.csr_array
        Stiffness (bending, shear and torsion), N/m (N m/rad on rotations).
    K_bending : scipy.sparse.csr_array
        Bending and shear part of ``K`` (for internal damping), N/m.
    G : scipy.sparse.csr_array
        Gyroscopic matrix per unit spin speed, skew-symmetric, kg m^2.
    n_nodes : int
        Number of rotor nodes.
    C : scipy.sparse.csr_array or None
        Stationary damping of the couplings, N m s/rad (None without couplings).
    """

    M: sp.csr_array
    K: sp.csr_array
    K_bending: sp.csr_array
    G: sp.csr_array
    n_nodes: int
    C: sp.csr_array | None = None


def _check_nodes(
    n_nodes: int,
    elements: Sequence[ShaftElement],
    disks: Sequence[Disk],
    couplings: Sequence[Coupling] = (),
) -> None:
    """Raise ValueError if an element or disk refers to a node outside ``range(n_nodes)``."""
    bad = [e for e in elements if not 0 <= e.node < n_nodes - 1]
    bad += [c for c in couplings if not 0 <= c.node < n_nodes - 1]
    bad += [d for d in disks if not 0 <= d.node < n_nodes]
    if bad:
        raise ValueError(f"components outside nodes 0..{n_nodes - 1}: {bad}")


def assemble_rotor(
    n_nodes: int,
    elements: Sequence[ShaftElement],
    disks: Sequence[Disk],
    couplings: Sequence[Coupling] = (),
) -> RotorMatrices:
    """Assemble the rotor mass, stiffness and gyroscopic matrices from COO triplets.

    Parameters
    ----------
    n_nodes : int
        Number of rotor nodes; the matrices have size ``5 n_nodes``.
    elements : sequence of ShaftElement
        Shaft elements; element ``e`` joins nodes ``e.node`` and ``e.node + 1``.
    disks : sequence of Disk
        Rigid disks lumped at nodes.
    couplings : sequence of Coupling
        Massless flexible couplings, each joining ``c.node`` and ``c.node + 1``.

    Returns
    -------
    RotorMatrices
    """
    from rubsim.assembly import assemble_components

    _check_nodes(n_nodes, elements, disks, couplings)
    mats = assemble_components([*elements, *disks, *couplings], DofMap(n_nodes=n_nodes))
    return RotorMatrices(
        M=mats["M"], K=mats["K"], K_bending=mats["K_bending"], G=mats["G"], n_nodes=n_nodes,
        C=mats["C"] if couplings else None,
    )
