"""Static condensation of massless DOF (a massless shaft's rotations, its torsion ends).

A DOF with no mass and no damping has a static equation, ``K_ss q_s + K_sm q_m = 0``, so
``q_s = T q_m`` with ``T = -K_ss^-1 K_sm`` exactly, at every frequency (Guyan, "Reduction of
stiffness and mass matrices", AIAA J. 3 (1965) 380: exact when the condensed DOF carry no
inertia). The reduced stiffness is ``K_mm + K_ms T``; mass and damping keep their master
blocks. The modal solvers need it: a singular mass matrix breaks ARPACK's B-inner product.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


@dataclass(frozen=True)
class ReducedMatrices:
    """``M``, ``C``, ``K`` on the DOF that keep mass (sparse)."""

    M: sp.csr_array
    C: sp.csr_array
    K: sp.csr_array


def massless_dofs(M: sp.sparray) -> np.ndarray:
    """DOF with no mass at all: the empty rows of ``M``.

    Parameters
    ----------
    M : scipy.sparse array
        Mass matrix.

    Returns
    -------
    numpy.ndarray of int
        Their indices (empty for a mass matrix without empty rows).
    """
    return np.flatnonzero(np.asarray(abs(sp.csr_array(M)).sum(axis=1)).ravel() == 0.0)


def condense_massless(system, s: np.ndarray) -> tuple[ReducedMatrices, np.ndarray, np.ndarray]:
    """Condense the massless DOF ``s`` out of ``system`` (with ``M``, ``C``, ``K``).

    Parameters
    ----------
    system : SystemMatrices
    s : numpy.ndarray of int
        The massless DOF (:func:`massless_dofs`).

    Returns
    -------
    reduced : ReducedMatrices
    m : numpy.ndarray of int
        The DOF kept, in order.
    T : numpy.ndarray, shape (len(s), len(m))
        ``q_s = T q_m``.

    Raises
    ------
    ValueError
        If the massless DOF carry damping (then they are not static) or are free to move.
    """
    n = system.M.shape[0]
    m = np.setdiff1d(np.arange(n), s)
    C = sp.csr_array(system.C)
    if abs(C[s]).sum() or abs(C[:, s]).sum():
        raise ValueError(
            f"{len(s)} DOF have no mass but damping (Rayleigh stiffness-proportional or "
            "internal damping on a massless shaft): give them mass or leave out that damping"
        )
    K = sp.csc_array(system.K)
    try:
        T = -spla.splu(sp.csc_matrix(K[s][:, s])).solve(K[s][:, m].toarray())
    except RuntimeError:  # exactly singular
        raise ValueError(
            f"{len(s)} DOF have no mass and together no stiffness either (a massless part "
            "free to move): give it mass or hold it"
        ) from None
    reduced = ReducedMatrices(
        M=sp.csr_array(system.M)[m][:, m],
        C=C[m][:, m],
        K=sp.csr_array(K[m][:, m] + sp.csr_array(K[m][:, s] @ T)),
    )
    return reduced, m, T


def expand_states(Zm: np.ndarray, m: np.ndarray, s: np.ndarray, T: np.ndarray) -> np.ndarray:
    """State vectors ``[q; q']`` on the kept DOF back to every DOF (``q_s = T q_m``).

    Parameters
    ----------
    Zm : numpy.ndarray, shape (2 len(m), k)
    m, s : numpy.ndarray of int
        Kept and condensed DOF.
    T : numpy.ndarray
        From :func:`condense_massless`.

    Returns
    -------
    numpy.ndarray, shape (2 n, k)
    """
    n = m.size + s.size
    Z = np.zeros((2 * n, Zm.shape[1]), dtype=Zm.dtype)
    for half in (0, 1):
        part = Zm[half * m.size:(half + 1) * m.size]
        Z[half * n + m] = part
        Z[half * n + s] = T @ part
    return Z
