"""Static analyses: bearing loads under weight and the static deflection of the rotor.

Reference: a beam on rigid pin supports (statically indeterminate for more than two bearings)
solved with the same finite elements as the dynamics; the reactions are the bearing loads
that feed the journal-bearing coefficients.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from rubsim.assembly import assemble, gravity_vector
from rubsim.elements.rotor import assemble_rotor
from rubsim.model.rig import Rig


def rotor_weight_vector(rig: Rig) -> np.ndarray:
    """Weight of the rotor alone as a vector on the 5 n_nodes rotor DOF, N (consistent loads)."""
    rot = assemble_rotor(rig.n_nodes, rig.elements, rig.disks, rig.couplings)
    e_y = np.zeros(5 * rig.n_nodes)
    e_y[1::5] = 1.0
    return -rig.gravity * (rot.M @ e_y)


def rigid_lever_arms(rig: Rig) -> np.ndarray:
    """Lever arm of every node in the free rotor's rigid tilt, m.

    Without supports the rotor (shaft elements and flexible couplings) moves freely in each
    lateral plane in exactly two ways: a translation and a tilt. Beam elements keep the
    tilt's straight line (``u = u0 + theta s``, ``s`` growing with z); a coupling's
    difference springs keep the two flanges' displacement and slope equal, so ``s`` does not
    grow across a coupling. ``u_i = u0 + theta * s_i`` with ``ry = theta`` (``rx = -theta``
    in the y plane) is a zero-energy displacement of the rotor's stiffness matrix.
    """
    joined_by_coupling = {c.node for c in rig.couplings}
    z = np.asarray(rig.node_z, float)
    s = np.zeros(rig.n_nodes)
    for i in range(rig.n_nodes - 1):
        step = 0.0 if i in joined_by_coupling else z[i + 1] - z[i]
        s[i + 1] = s[i] + step
    return s


def _direct_support(model) -> tuple[float, float]:
    """Smallest direct stiffness (kxx, kyy) of a bearing model over its speeds, N/m."""
    from rubsim.elements.bearings import ShortJournalBearing

    if isinstance(model, ShortJournalBearing):
        return np.inf, np.inf  # a loaded oil film is stiff in both directions at any speed
    if hasattr(model, "speed_range"):
        K, _ = model.coefficients_many(np.linspace(*model.speed_range, 33))
    else:
        K, _ = model.coefficients_many([0.0])
    return float(K[:, 0, 0].min()), float(K[:, 1, 1].min())


def check_supported(rig: Rig) -> None:
    """Refuse a rotor that its bearings leave a mechanism in x or in y.

    The static lateral stiffness restricted to one direction is singular exactly when the
    supports with positive direct stiffness in that direction (a bearing, in series with its
    pedestal if any) do not restrain both rigid motions of the free rotor
    (:func:`rigid_lever_arms`): that needs at least two of them at different lever arms.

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
            k = _direct_support(b.model)[j]
            if b.pedestal is not None:
                kp = b.pedestal.kx if axis == "x" else b.pedestal.ky
                k = k if kp > 0 else 0.0
            if k > 0:
                arms.append(s[b.node])
                names.append(b.name or f"bearing{i + 1}")
        coeff = f"k{axis}{axis}"
        if not arms:
            raise ValueError(
                f"the rotor is not supported {words[axis]}: no bearing has {coeff} > 0, so the "
                "static stiffness is singular (the rotor is a mechanism)"
            )
        if np.ptp(arms) <= 1e-9 * span:
            raise ValueError(
                f"the rotor is not supported {words[axis]}: only {', '.join(names)} "
                f"({coeff} > 0) hold it, at one axial position of the rigid rotor, so it can "
                "tilt freely; it needs supports at two axial positions in each direction"
            )


def support_reactions(rig: Rig) -> np.ndarray:
    """Vertical bearing loads under weight with the rotor on rigid pins at the bearings.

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
        raise ValueError("the static bearing loads need at least two bearings")
    rot = assemble_rotor(rig.n_nodes, rig.elements, rig.disks, rig.couplings)
    n = 5 * rig.n_nodes
    f = rotor_weight_vector(rig)
    fixed = set()
    for b in rig.bearings:
        fixed |= {5 * b.node, 5 * b.node + 1}
    fixed |= set(range(4, n, 5))  # torsion takes no weight
    free = np.array([i for i in range(n) if i not in fixed])
    K = rot.K.tocsc()
    q = np.zeros(n)
    q[free] = spla.spsolve(K[free][:, free], f[free])
    residual = K @ q - f  # support forces acting on the rotor
    return np.array([residual[5 * b.node + 1] for b in rig.bearings])


@dataclass(frozen=True)
class StaticResult:
    """Static deflection under weight.

    Attributes
    ----------
    displacement : numpy.ndarray
        Global static displacement vector, m and rad.
    bearing_loads : numpy.ndarray
        Upward bearing reactions on rigid supports, N.
    node_z : numpy.ndarray
        Axial node positions, m.
    """

    displacement: np.ndarray
    bearing_loads: np.ndarray
    node_z: np.ndarray

    def vertical_deflection(self) -> np.ndarray:
        """Vertical deflection of every rotor node, m."""
        return self.displacement[1 : 5 * len(self.node_z) : 5]


def static_load_vector(rig: Rig) -> tuple[np.ndarray, np.ndarray]:
    """Static load on the linear system: weight plus the static oil-film forces.

    The linearised bearing coefficients act on displacements *from* the static equilibrium
    of each journal in its bearing, where the film already carries the bearing load. That
    static film force is applied explicitly: the reaction ``R`` (rigid-pin bearing loads,
    :func:`support_reactions`) acts upward on the journal and downward on its pedestal, if
    any. Without it the journals would sink a second time, by ``R / k_b``, into springs that
    already stand for the film at its loaded eccentricity.

    Parameters
    ----------
    rig : Rig

    Returns
    -------
    load : numpy.ndarray, shape (n_dof,)
        Global force vector, N (N m on rotations).
    reactions : numpy.ndarray, shape (n_bearings,)
        Upward bearing loads, N.
    """
    dofs = rig.dofs
    load = gravity_vector(rig).copy()
    reactions = support_reactions(rig)
    p = 0
    for b, r in zip(rig.bearings, reactions):
        load[dofs.rotor(b.node, "y")] += r
        if b.pedestal is not None:
            load[dofs.pedestal(p, "y")] -= r
            p += 1
    return load, reactions


def static_deflection(rig: Rig, speed: float = 0.0) -> StaticResult:
    """Static deflection under weight at a spin speed: solve ``K(Omega) q = W_total``.

    ``W_total`` is the weight (:func:`rubsim.assembly.gravity_vector`) plus the static bearing
    reactions as constant forces (:func:`static_load_vector`). So the shaft sags between its
    bearings while each journal stays at its static equilibrium in the bearing (for two
    bearings on a rigid foundation the journals do not move at all; on pedestals they follow
    the pedestal, which carries its own weight and the bearing load). The torsional DOF
    (rz), singular when the rotor is free in torsion and unloaded by weight, are kept at 0.

    Parameters
    ----------
    rig : Rig
        Needs at least two bearings.
    speed : float
        Spin speed Omega, rad/s, for the speed-dependent bearing coefficients (> 0 for oil-film
        bearings) and the circulatory internal-damping stiffness.

    Returns
    -------
    StaticResult
        Displacement (m, rad) and the bearing loads (N).
    """
    system = assemble(rig, speed)
    load, reactions = static_load_vector(rig)
    dofs = system.dofs
    free = np.setdiff1d(np.arange(dofs.size), dofs.rotor_dofs("rz"))
    K = system.K.tocsc()[free][:, free]
    q = np.zeros(dofs.size)
    q[free] = spla.spsolve(sp.csc_matrix(K), load[free])
    return StaticResult(displacement=q, bearing_loads=reactions, node_z=np.asarray(rig.node_z))
