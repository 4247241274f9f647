"""Static bearing loads of a rig: the rotor on rigid pins at its bearings under its weight.

A model-level computation (the rig file's ``load = "auto"`` needs it while the rig is built,
before any analysis): the rotor's own finite elements, statically indeterminate for more
than two bearings. Also whether the bearings hold the rotor at all (``check_supported``).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.sparse.linalg as spla

from rubsim.assembly import assemble_components, weight_vector
from rubsim.dofs import DofMap
from rubsim.errors import InputError
from rubsim.model.interface import constrained_keys
from rubsim.model.rig import Rig


def rotor_dof_map(rig: Rig) -> DofMap:
    """The DOF map of the rotor alone (no pedestals, housing or bearing constraints).

    Parameters
    ----------
    rig : Rig

    Returns
    -------
    DofMap
        Rotor nodes only; DOF held by rotor parts (a torsion-only inertia) left out.
    """
    rotor = [c for c in rig.components() if getattr(c, "rotor", False)]
    held = frozenset(k for c in rotor for k in constrained_keys(c))
    return DofMap(n_nodes=rig.n_nodes, labels=dict(rig.labels), constrained=held)


def _rotor_parts(rig: Rig) -> list:
    return [c for c in rig.components() if getattr(c, "rotor", False)]


@lru_cache(maxsize=32)
def _rotor_stiffness(rig: Rig):
    """The rotor's stiffness on :func:`rotor_dof_map` (CSC) and its weight vector."""
    dofs = rotor_dof_map(rig)
    mats = assemble_components(_rotor_parts(rig), dofs)
    if dofs.constrained:
        weight = weight_vector(_rotor_parts(rig), dofs, rig.gravity)
    else:
        weight = -rig.gravity * (mats["M"] @ dofs.unit_translation("y"))
    return dofs, mats["K"].tocsc(), weight


def rotor_weight_vector(rig: Rig) -> np.ndarray:
    """Weight of the rotor alone (consistent nodal loads).

    Parameters
    ----------
    rig : Rig

    Returns
    -------
    numpy.ndarray
        On the DOF of :func:`rotor_dof_map`, N (N m on rotations).
    """
    return _rotor_stiffness(rig)[2].copy()


def rigid_lever_arms(rig: Rig) -> np.ndarray:
    """Lever arm of every node in the free rotor's rigid tilt, m.

    Without supports the rotor (shaft elements and flexible couplings) moves freely in each
    lateral plane in exactly two ways: a translation and a tilt. Beam elements keep the
    tilt's straight line (``u = u0 + theta s``, ``s`` growing with z); a coupling's
    difference springs keep the two flanges' displacement and slope equal, so ``s`` does not
    grow across a coupling. ``u_i = u0 + theta * s_i`` with ``ry = theta`` (``rx = -theta``
    in the y plane) is a zero-energy displacement of the rotor's stiffness matrix.

    Parameters
    ----------
    rig : Rig

    Returns
    -------
    numpy.ndarray, shape (n_nodes,)
        ``s_i``, m.
    """
    joined_by_coupling = {c.node for c in rig.couplings}
    z = np.asarray(rig.node_z, float)
    s = np.zeros(rig.n_nodes)
    for i in range(rig.n_nodes - 1):
        step = 0.0 if i in joined_by_coupling else z[i + 1] - z[i]
        s[i + 1] = s[i] + step
    return s


def check_supported(rig: Rig) -> None:
    """Refuse a rotor that its bearings leave a mechanism in x or in y.

    The static lateral stiffness restricted to one direction is singular exactly when the
    supports with positive direct stiffness in that direction (a bearing, in series with its
    pedestal if any) do not restrain both rigid motions of the free rotor
    (:func:`rigid_lever_arms`): that needs at least two of them at different lever arms.

    Parameters
    ----------
    rig : Rig

    Raises
    ------
    ValueError
        Naming the direction and the bearings that do support it.
    """
    s = rigid_lever_arms(rig)
    span = max(float(np.ptp(s)), float(np.ptp(rig.node_z)), 1e-12)
    words = {"x": "horizontally (x)", "y": "vertically (y)"}
    for j, axis in enumerate("xy"):
        arms, names = [], []
        for i, b in enumerate(rig.bearings):
            k = b.model.support_stiffness()[j]
            if b.pedestal is not None:
                kp = b.pedestal.kx if axis == "x" else b.pedestal.ky
                k = k if kp > 0 else 0.0
            if k > 0:
                arms.append(s[b.node])
                names.append(b.name or f"bearing{i + 1}")
        coeff = f"k{axis}{axis}"
        if not arms:
            raise InputError(
                f"the rotor is not supported {words[axis]}: no bearing has {coeff} > 0, so the "
                "static stiffness is singular (the rotor is a mechanism)"
            )
        if np.ptp(arms) <= 1e-9 * span:
            raise InputError(
                f"the rotor is not supported {words[axis]}: only {', '.join(names)} "
                f"({coeff} > 0) hold it, at one axial position of the rigid rotor, so it can "
                "tilt freely; it needs supports at two axial positions in each direction"
            )


def support_reactions(rig: Rig) -> np.ndarray:
    """Vertical bearing loads under weight with the rotor on rigid pins at the bearings.

    Parameters
    ----------
    rig : Rig

    Returns
    -------
    numpy.ndarray
        Upward reaction of each bearing, N (in ``rig.bearings`` order).

    Raises
    ------
    ValueError
        If fewer than two bearings support the rotor.
    """
    if len(rig.bearings) < 2:
        raise InputError("the static bearing loads need at least two bearings")
    dofs, K, f = _rotor_stiffness(rig)
    pins = {dofs.rotor(b.node, d) for b in rig.bearings for d in ("x", "y")}
    fixed = pins | set(dofs.rotor_dofs("rz"))  # torsion takes no weight
    free = np.array([i for i in range(dofs.size) if i not in fixed])
    q = np.zeros(dofs.size)
    q[free] = spla.spsolve(K[free][:, free], f[free])
    residual = K @ q - f  # support forces acting on the rotor
    return np.array([residual[dofs.rotor(b.node, "y")] for b in rig.bearings])


def reference_bearing_load(rig: Rig) -> float:
    """The static load of the more loaded bearing, N: the denominator of the seed paper's
    "contact force about 0.05 of the static bearing load" (one definition for the study and
    for calibration targets)."""
    return float(np.max(np.abs(support_reactions(rig))))
