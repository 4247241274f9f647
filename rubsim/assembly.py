"""Global matrices of the rotor-bearing-pedestal-housing system (seed paper eqs. 18-21).

``assemble(rig, speed)`` returns sparse M, C(Omega), K(Omega) and G with the DOF map. The
speed-independent parts (rotor, pedestals, housing) are built once per rig and cached; only
the bearing coefficients and the speed-proportional terms change with speed.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.sparse as sp

from rubsim.dofs import DofMap
from rubsim.elements.rotor import assemble_rotor
from rubsim.elements.shaft import internal_damping
from rubsim.errors import InputError
from rubsim.model.rig import Rig


@dataclass(frozen=True)
class SystemMatrices:
    """Linear system ``M q'' + C q' + K q = f`` at one spin speed.

    Attributes
    ----------
    M, C, K : scipy.sparse.csr_array
        Mass (kg), damping including ``speed * G`` (N s/m) and stiffness including the
        bearings and the circulatory internal-damping term (N/m).
    G : scipy.sparse.csr_array
        Gyroscopic matrix per unit spin speed (skew-symmetric).
    speed : float
        Spin speed, rad/s.
    dofs : DofMap
    """

    M: sp.csr_array
    C: sp.csr_array
    K: sp.csr_array
    G: sp.csr_array
    speed: float
    dofs: DofMap


@dataclass(frozen=True)
class _SpeedIndependent:
    M: sp.csr_array
    C0: sp.csr_array  # stationary damping: Rayleigh, internal, pedestals, housing
    K0: sp.csr_array  # shaft, pedestals, housing
    G: sp.csr_array
    Kc: sp.csr_array  # circulatory stiffness per unit speed
    dofs: DofMap


def _embed(A: sp.spmatrix, n: int) -> sp.csr_array:
    """Place an ``m x m`` matrix in the top-left corner of an ``n x n`` one."""
    A = sp.coo_array(A)
    return sp.csr_array((A.data, (A.row, A.col)), shape=(n, n))


def _diag_at(index: list[int], values: list[float], n: int) -> sp.csr_array:
    return sp.csr_array((np.asarray(values, float), (index, index)), shape=(n, n))


@lru_cache(maxsize=32)
def _speed_independent(rig: Rig) -> _SpeedIndependent:
    dofs = rig.dofs
    n = dofs.size
    rot = assemble_rotor(rig.n_nodes, rig.elements, rig.disks, rig.couplings)
    M = _embed(rot.M, n)
    K0 = _embed(rot.K, n)
    G = _embed(rot.G, n)
    damping = rig.damping
    C_int, Kc_int = internal_damping(rot.K_bending, damping.internal)
    C0 = _embed(C_int, n) + damping.rayleigh_mass * M + damping.rayleigh_stiffness * K0
    if rot.C is not None:
        C0 = C0 + _embed(rot.C, n)
    Kc = _embed(Kc_int, n)

    idx, m, k, c = [], [], [], []
    for p, ped in enumerate(rig.pedestals):
        for d, kk, cc in (("x", ped.kx, ped.cx), ("y", ped.ky, ped.cy)):
            idx.append(dofs.pedestal(p, d))
            m.append(ped.mass)
            k.append(kk)
            c.append(cc)
    if rig.housing is not None:
        h = rig.housing
        for j, d in enumerate(("x", "y", "z", "rx", "ry", "rz")):
            idx.append(dofs.housing(d))
            m.append(h.mass_diag[j])
            k.append(h.stiffness_diag[j])
            c.append(h.damping_diag[j])
    if idx:
        M = M + _diag_at(idx, m, n)
        K0 = K0 + _diag_at(idx, k, n)
        C0 = C0 + _diag_at(idx, c, n)
    return _SpeedIndependent(
        M=sp.csr_array(M), C0=sp.csr_array(C0), K0=sp.csr_array(K0), G=G, Kc=Kc, dofs=dofs
    )


def bearing_coupling(rig: Rig, speed: float) -> tuple[sp.csr_array, sp.csr_array]:
    """Bearing stiffness and damping in global coordinates (eqs. 12-17).

    The oil film acts on the journal displacement relative to its pedestal (or to ground on
    a rigid foundation): for each bearing the 2x2 blocks ``+Kb`` on (journal, journal) and
    (pedestal, pedestal), ``-Kb`` on the cross blocks; likewise for ``Cb``.

    Parameters
    ----------
    rig : Rig
    speed : float
        Spin speed, rad/s.

    Returns
    -------
    K_b, C_b : scipy.sparse.csr_array
    """
    dofs = rig.dofs
    n = dofs.size
    rows, cols, kv, cv = [], [], [], []
    p = 0
    for i, b in enumerate(rig.bearings):
        try:
            Kb, Cb = b.model.coefficients(speed)
        except ValueError as err:  # name the bearing and the speed in the one-line error
            name = b.name or f"bearing{i + 1}"
            raise InputError(f"{name} at {speed * 30 / np.pi:.6g} rpm: {err}") from None
        j = [dofs.rotor(b.node, "x"), dofs.rotor(b.node, "y")]
        pairs = [(j, j, 1.0)]
        if b.pedestal is not None:
            f = [dofs.pedestal(p, "x"), dofs.pedestal(p, "y")]
            pairs += [(f, f, 1.0), (j, f, -1.0), (f, j, -1.0)]
            p += 1
        for r_idx, c_idx, sign in pairs:
            for a in range(2):
                for bb in range(2):
                    rows.append(r_idx[a])
                    cols.append(c_idx[bb])
                    kv.append(sign * Kb[a, bb])
                    cv.append(sign * Cb[a, bb])
    shape = (n, n)
    return (
        sp.csr_array((kv, (rows, cols)), shape=shape),
        sp.csr_array((cv, (rows, cols)), shape=shape),
    )


def assemble(rig: Rig, speed: float) -> SystemMatrices:
    """Assemble the global system at spin speed ``speed`` (rad/s), eqs. 18-21.

    Parameters
    ----------
    rig : Rig
    speed : float
        Spin speed, rad/s (>= 0).

    Returns
    -------
    SystemMatrices
    """
    base = _speed_independent(rig)
    K_b, C_b = bearing_coupling(rig, speed)
    C = base.C0 + speed * base.G + C_b
    K = base.K0 + speed * base.Kc + K_b
    return SystemMatrices(
        M=base.M, C=sp.csr_array(C), K=sp.csr_array(K), G=base.G, speed=speed, dofs=base.dofs
    )


def gravity_vector(rig: Rig) -> np.ndarray:
    """Weight of the rotor, pedestals and housing as a global force vector (N), along -y.

    Consistent nodal loads from the mass matrix: ``f = -g M e_y`` where ``e_y`` is a unit
    rigid translation in y (for beam elements this also gives the consistent end moments).
    """
    base = _speed_independent(rig)
    dofs = base.dofs
    e_y = np.zeros(dofs.size)
    e_y[dofs.rotor_dofs("y")] = 1.0
    for p in range(dofs.n_pedestals):
        e_y[dofs.pedestal(p, "y")] = 1.0
    if dofs.has_housing:
        e_y[dofs.housing("y")] = 1.0
    return -rig.gravity * (base.M @ e_y)
