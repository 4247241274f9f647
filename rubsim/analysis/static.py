"""Static analyses: bearing loads under weight, the static state and the seal's interference.

The bearing loads under weight (a beam on rigid pin supports, statically indeterminate for
more than two bearings, solved with the same finite elements as the dynamics) are a
model-level computation, :mod:`rubsim.model.statics`; they feed the journal-bearing
coefficients.

Two static states (``Rig.static_state``, docs/seal.md):

* ``"film_equilibrium"``: ``K(Omega) x_s = W + R``. The journal coordinates are measured
  from each journal's oil-film equilibrium, where the film carries the static bearing load
  ``R`` (applied as a constant force); the shaft sags between its journals.
* ``"linearised"``: the seed paper's eq. 25 at rest, ``K(Omega) x_s = W``. The coordinates
  are measured from the bearing centres, where the linearised film force ``-K_b x``
  vanishes; the weight pushes the journals into the film springs, so the static position
  moves with speed (horizontally too, through the cross-coupled ``k_xy``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from rubsim.assembly import assemble, constant_force_vector, gravity_vector
from rubsim.dofs import DofMap
from rubsim.errors import InputError
from rubsim.model.rig import STATIC_STATES, Contact, Rig
from rubsim.model.statics import (  # noqa: F401 (the static bearing loads live with the model)
    check_supported,
    reference_bearing_load,
    rigid_lever_arms,
    rotor_weight_vector,
    support_reactions,
)
from rubsim.units import RPM, UM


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
    dofs : DofMap
        The DOF map of ``displacement``.
    """

    displacement: np.ndarray
    bearing_loads: np.ndarray
    node_z: np.ndarray
    dofs: DofMap | None = None

    def vertical_deflection(self) -> np.ndarray:
        """Vertical deflection of every rotor node, m (0 where y is held by a pin)."""
        dofs = self.dofs or DofMap(n_nodes=len(self.node_z))
        return dofs.node_values(self.displacement, "y")


def _state(rig: Rig, static_state: str | None) -> str:
    state = rig.static_state if static_state is None else static_state
    if state not in STATIC_STATES:
        raise InputError(f"static_state {state!r}: must be one of {', '.join(STATIC_STATES)}")
    return state


def static_load_vector(
    rig: Rig, static_state: str | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Static load on the linear system: the weight, plus the static film forces if any.

    ``"film_equilibrium"``: the linearised bearing coefficients act on displacements *from*
    the static equilibrium of each journal in its bearing, where the film already carries
    the bearing load. That static film force is applied explicitly: the reaction ``R``
    (rigid-pin bearing loads, :func:`support_reactions`) acts upward on the journal and
    downward on its pedestal, if any. Without it the journals would sink a second time, by
    ``R / k_b``, into springs that already stand for the film at its loaded eccentricity.

    ``"linearised"`` (seed paper eq. 25): the weight ``W`` alone, carried by the linearised
    film springs about the bearing centres.

    Parameters
    ----------
    rig : Rig
    static_state : str, optional
        ``"film_equilibrium"`` or ``"linearised"``; default ``rig.static_state``.

    Returns
    -------
    load : numpy.ndarray, shape (n_dof,)
        Global force vector, N (N m on rotations).
    reactions : numpy.ndarray, shape (n_bearings,)
        Upward rigid-pin bearing loads, N (the loads of the film models in either state).
    """
    state = _state(rig, static_state)
    dofs = rig.dofs
    load = gravity_vector(rig) + constant_force_vector(rig.components(), dofs)
    reactions = support_reactions(rig)
    if state == "linearised":
        return load, reactions
    p = 0
    for b, r in zip(rig.bearings, reactions):
        if not dofs.is_free(b.node, "y"):  # a pin carries its reaction itself
            continue
        load[dofs.rotor(b.node, "y")] += r
        if b.pedestal is not None:
            load[dofs.pedestal(p, "y")] -= r
            p += 1
    return load, reactions


def static_deflection(
    rig: Rig, speed: float = 0.0, static_state: str | None = None
) -> StaticResult:
    """Static deflection under weight at a spin speed: solve ``K(Omega) x_s = f_static``.

    ``f_static`` is :func:`static_load_vector`. With ``"film_equilibrium"`` it is the weight
    (:func:`rubsim.assembly.gravity_vector`) plus the static bearing reactions as constant
    forces: the shaft sags between its bearings while each journal stays at its static
    equilibrium in the bearing (for bearings on a rigid foundation the journals do not move
    at all; on pedestals they follow the pedestal, which carries its own weight and the
    bearing load). With ``"linearised"`` (seed paper eq. 25) it is the weight alone,
    ``x_s = K(Omega)^-1 W``: the journals sink into the linearised films, along and across
    the load. The torsional DOF (rz), singular when the rotor is free in torsion and
    unloaded by weight, are kept at 0.

    Parameters
    ----------
    rig : Rig
        Needs at least two bearings.
    speed : float
        Spin speed Omega, rad/s, for the speed-dependent bearing coefficients (> 0 for oil-film
        bearings) and the circulatory internal-damping stiffness.
    static_state : str, optional
        ``"film_equilibrium"`` or ``"linearised"``; default ``rig.static_state``.

    Returns
    -------
    StaticResult
        Displacement (m, rad) and the bearing loads (N).
    """
    system = assemble(rig, speed)
    load, reactions = static_load_vector(rig, static_state)
    dofs = system.dofs
    free = np.setdiff1d(np.arange(dofs.size), dofs.rotor_dofs("rz"))
    K = system.K.tocsc()[free][:, free]
    q = np.zeros(dofs.size)
    q[free] = spla.spsolve(sp.csc_matrix(K), load[free])
    return StaticResult(
        displacement=q, bearing_loads=reactions, node_z=np.asarray(rig.node_z), dofs=dofs
    )


def journal_static_positions(
    rig: Rig, speed: float, static_state: str | None = None
) -> np.ndarray:
    """Each journal's static centre relative to its bearing centre that the coordinates
    leave out, m: where the coordinate ``0`` of a journal lies from its bearing centre.

    ``"film_equilibrium"``: the journal's film-equilibrium position ``e_0`` (eccentricity
    ``eps c`` at the attitude angle from the load) for a short-journal bearing; 0 for
    constant and tabulated bearings, whose static position is not known. ``"linearised"``:
    0 (the coordinates are measured from the bearing centres).

    Returns
    -------
    numpy.ndarray, shape (n_bearings, 2)
        (x, y) per bearing, m.
    """
    out = np.zeros((len(rig.bearings), 2))
    if _state(rig, static_state) == "film_equilibrium":
        for i, b in enumerate(rig.bearings):
            if hasattr(b.model, "static_position"):
                out[i] = b.model.static_position(speed)
    return out


def bearing_line_at(
    rig: Rig, node: int, speed: float, static_state: str | None = None,
    static: StaticResult | None = None,
) -> np.ndarray:
    """The straight line through the bearing centres at a node, at static equilibrium.

    Bearing centre ``i`` is at ``p_i - e_i`` in rubsim's coordinates: ``p_i`` the static
    displacement of its pedestal (0 on a rigid foundation), ``e_i`` the journal's static
    position that the coordinates leave out (:func:`journal_static_positions`: the film
    equilibrium of a short-journal bearing, else 0). The line runs through the two bearings
    either side of the node (the two nearest for an overhung node).

    Parameters
    ----------
    rig : Rig
    node : int
        0-based node.
    speed : float
        Spin speed, rad/s.
    static_state : str, optional
        Default ``rig.static_state``.
    static : StaticResult, optional
        The static deflection in that state at that speed (computed when not given).

    Returns
    -------
    numpy.ndarray, shape (2,)
        (x, y) of the line at the node's axial position, m.
    """
    if len(rig.bearings) < 2:
        raise InputError("the bearing line needs at least two bearings")
    if static is None:
        static = static_deflection(rig, speed, static_state)
    dofs, q = rig.dofs, static.displacement
    centres, p = -journal_static_positions(rig, speed, static_state), 0
    for i, b in enumerate(rig.bearings):
        if b.pedestal is not None:
            centres[i] += [q[dofs.pedestal(p, "x")], q[dofs.pedestal(p, "y")]]
            p += 1
    z = np.array([rig.node_z[b.node] for b in rig.bearings])
    order = np.argsort(z)
    z, centres = z[order], centres[order]
    z0 = rig.node_z[node]
    k = int(np.clip(np.searchsorted(z, z0), 1, len(z) - 1))
    w = (z0 - z[k - 1]) / (z[k] - z[k - 1])
    return (1.0 - w) * centres[k - 1] + w * centres[k]


def _housing_seal_point(rig: Rig, q: np.ndarray) -> np.ndarray:
    """Displacement (x, y) of the housing's seal centre: translation plus the small
    rotation about the housing's centre of mass carried to the seal (the contact law's
    kinematics, :mod:`rubsim.integrate.contact`)."""
    if rig.housing is None:
        return np.zeros(2)
    d = rig.dofs
    ox, oy, oz = (float(c) for c in rig.housing.contact_offset)
    x, y = q[d.housing("x")], q[d.housing("y")]
    rx, ry, rz = q[d.housing("rx")], q[d.housing("ry")], q[d.housing("rz")]
    return np.array([x + oz * ry - oy * rz, y + ox * rz - oz * rx])


@dataclass(frozen=True)
class SealInterference:
    """The seal at static equilibrium (no unbalance, no contact force), at one speed.

    Attributes
    ----------
    speed : float
        Spin speed, rad/s.
    static_state : str
        ``"film_equilibrium"`` or ``"linearised"``.
    reference : str
        ``"static"`` or ``"bearing_line"``: what the seal centre is placed from.
    rotor : numpy.ndarray, shape (2,)
        The rotor's static position (x, y) at the contact node, m.
    bearing_line : numpy.ndarray, shape (2,)
        The bearing centre line at the contact node, m (:func:`bearing_line_at`).
    seal_centre : numpy.ndarray, shape (2,)
        The seal centre, m: ``reference point + offset``.
    direction : float
        Contact normal, rad from +x towards +y: the point contact's direction, else the
        direction of ``rotor - seal_centre`` (the contact's ``direction`` when they coincide).
    clearance : float
        Radial clearance, m (<= 0: a preload).
    interference : float
        Penetration of the rotor into the seal along ``direction``, m: positive = interference
        (contact at rest), negative = the open gap. ``(rotor - seal_centre) . n - clearance``
        for a point contact, ``|rotor - seal_centre| - clearance`` for arc and annular seals.
    facing : bool
        False for an arc seal whose arc does not contain ``direction`` (no contact possible at
        rest whatever the interference).
    normal_force : float
        ``k_c * interference`` when in contact at rest, else 0, N: the contact force at t = 0
        of a run started at rest.
    contact_origin : numpy.ndarray, shape (2,)
        The seal centre with the housing at zero displacement, m: the contact law uses
        ``d = (rotor - housing seal point) - contact_origin``.
    """

    speed: float
    static_state: str
    reference: str
    rotor: np.ndarray
    bearing_line: np.ndarray
    seal_centre: np.ndarray
    direction: float
    clearance: float
    interference: float
    facing: bool
    normal_force: float
    contact_origin: np.ndarray

    @property
    def gap(self) -> float:
        """Open gap at rest along ``direction``, m (``-interference``)."""
        return -self.interference

    @property
    def in_contact(self) -> bool:
        """True when the seal touches the rotor at rest."""
        return self.facing and self.interference > 0.0

    def to_dict(self) -> dict[str, Any]:
        """Plain data in the CLI's units: rpm, µm, deg, N."""
        um = lambda v: [float(c) / UM for c in v]
        return {
            "speed_rpm": self.speed / RPM,
            "static_state": self.static_state,
            "reference": self.reference,
            "rotor_um": um(self.rotor),
            "bearing_line_um": um(self.bearing_line),
            "seal_centre_um": um(self.seal_centre),
            "direction_deg": float(np.degrees(self.direction)),
            "clearance_um": self.clearance / UM,
            "interference_um": self.interference / UM,
            "in_contact": self.in_contact,
            "normal_force_N": self.normal_force,
        }


def static_contact_force(contact: Contact, penetration: float) -> float:
    """The contact's normal force at a static penetration (``p' = 0``), N, by its law.

    The penalty law is ``k p``; any other law of :data:`rubsim.integrate.laws.LAWS` (Hertz:
    ``k p^n``) is evaluated by its own (uncompiled) function, so the static force and the
    time integration use one definition.

    Parameters
    ----------
    contact : Contact
        The rig's contact (its law, stiffness, damping and law parameters).
    penetration : float
        Static penetration p > 0, m.

    Returns
    -------
    float
        Normal force, N (>= 0).
    """
    if contact.law == "penalty":
        return contact.stiffness * penetration
    from rubsim.integrate.laws import law_of  # numba: only for a law other than penalty

    law = law_of(contact.law)
    values = {"stiffness": contact.stiffness, "damping": contact.damping,
              **dict(contact.law_parameters)}
    row = law.row({k: v for k, v in values.items() if k in law.parameters})
    function = getattr(law.function, "py_func", law.function)  # (JIT disabled: itself)
    force = function(float(penetration), 0.0, row)[0]
    return max(float(force), 0.0)


def seal_interference(
    rig: Rig, speed: float, static_state: str | None = None
) -> SealInterference:
    """The seal's static interference with the rotor at a spin speed.

    The rotor's static position ``r`` at the contact node is :func:`static_deflection` in the
    chosen state. The seal centre is ``S = a + o``: ``o`` the contact's offset and ``a`` its
    reference, ``r`` itself (``"static"``) or the bearing centre line (``"bearing_line"``,
    :func:`bearing_line_at`). With ``s = r - S`` and the normal ``n`` (the point contact's
    direction; ``s / |s|`` for arc and annular seals) the interference is
    ``s . n - clearance`` (positive: contact at rest, with force ``k_c`` times it).

    So with ``reference = "static"`` the interference is ``-o . n - clearance`` whatever the
    speed; with ``"bearing_line"`` and ``"linearised"`` it moves with speed as the journals
    sink into the films (seed paper eq. 25), and with ``"film_equilibrium"`` as the journals'
    film equilibria move (short-journal bearings) and the pedestals sag.

    Parameters
    ----------
    rig : Rig
        With a ``contact``.
    speed : float
        Spin speed, rad/s.
    static_state : str, optional
        Default ``rig.static_state``.

    Returns
    -------
    SealInterference
    """
    c = rig.contact
    if c is None:
        raise InputError(f"rig {rig.name!r} has no [contact]")
    if c.reference not in ("static", "bearing_line"):
        raise InputError(f"contact.reference {c.reference!r}: must be static or bearing_line")
    state = _state(rig, static_state)
    static = static_deflection(rig, speed, state)
    dofs, q = rig.dofs, static.displacement
    rotor = np.array([q[dofs.rotor(c.node, "x")], q[dofs.rotor(c.node, "y")]])
    line = bearing_line_at(rig, c.node, speed, state, static)
    centre = (rotor if c.reference == "static" else line) + np.asarray(c.offset, float)
    s = rotor - centre
    rho = float(np.hypot(*s))
    facing = True
    if c.kind == "point" or rho == 0.0:
        direction = float(c.direction)
        n = np.array([np.cos(direction), np.sin(direction)])
        penetration = float(s @ n) - c.clearance if c.kind == "point" else -c.clearance
    else:
        direction = float(np.arctan2(s[1], s[0]))
        penetration = rho - c.clearance
        if c.kind == "arc":
            span = c.arc[1] - c.arc[0]
            span = span if span >= 2 * np.pi else span % (2 * np.pi)
            facing = (direction - c.arc[0]) % (2 * np.pi) <= span
    touching = facing and penetration > 0.0
    return SealInterference(
        speed=float(speed),
        static_state=state,
        reference=c.reference,
        rotor=rotor,
        bearing_line=line,
        seal_centre=centre,
        direction=direction,
        clearance=float(c.clearance),
        interference=penetration,
        facing=facing,
        normal_force=static_contact_force(c, penetration) if touching else 0.0,
        contact_origin=centre - _housing_seal_point(rig, q),
    )
