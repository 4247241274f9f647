"""The component interface: what every part of a rotor system gives the assembly.

A component declares the DOF it acts on (:meth:`Component.dof_keys`, keys of
:mod:`rubsim.dofs`) and gives its local matrices at a spin speed (:meth:`Component.matrices`);
``rubsim.assembly.assemble`` is one loop over ``Rig.components()``. In local order the
component's contribution to ``M q'' + C(Omega) q' + K(Omega) q = f`` is

    M,   C(Omega) = C + Omega G,   K(Omega) = K + Omega K_circ,

where ``C`` and ``K`` may themselves depend on the speed (bearings: ``speed_dependent``).
Rotor parts (``rotor = True``) also take the rotor's Rayleigh damping (``Rig.damping``), and
a shaft element's ``K_bending`` its internal damping. A component may also give, on its
``dof_keys``:

* ``constant_force() -> ndarray``: a static force besides its weight, N (added to the
  static load, :func:`rubsim.analysis.static.static_load_vector`);
* ``rotating_force(speed) -> complex ndarray``: the amplitude ``F`` of a force
  ``Re(F e^{i Omega t})`` turning with the shaft, N (:class:`rubsim.model.rig.Unbalance`:
  ``Omega^2 me e^{i phase} (1, -i)``; :func:`rubsim.analysis.unbalance.unbalance_force`);
* ``constrained_keys() -> keys``: DOF it holds at zero (a pin), eliminated from the system.

See docs/extending.md.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Protocol, runtime_checkable

import numpy as np

from rubsim.dofs import DofKey


@dataclass(frozen=True)
class ComponentMatrices:
    """Local matrices of one component (square, in the order of its ``dof_keys``).

    Attributes
    ----------
    M : numpy.ndarray or None
        Mass, kg (kg m^2 on rotations).
    C : numpy.ndarray or None
        Damping at the speed, N s/m (N m s/rad on rotations).
    K : numpy.ndarray or None
        Stiffness at the speed, N/m (N m/rad on rotations).
    G : numpy.ndarray or None
        Gyroscopic matrix per unit spin speed, skew-symmetric, kg m^2.
    K_circ : numpy.ndarray or None
        Circulatory stiffness per unit spin speed, N s/m.
    K_bending : numpy.ndarray or None
        The part of K that internal (rotating) damping acts on (shaft bending), N/m.

    None means zero.
    """

    M: np.ndarray | None = None
    C: np.ndarray | None = None
    K: np.ndarray | None = None
    G: np.ndarray | None = None
    K_circ: np.ndarray | None = None
    K_bending: np.ndarray | None = None


#: The fields of :class:`ComponentMatrices`, in the order assembly sums them.
MATRIX_FIELDS = ("M", "C", "K", "G", "K_circ", "K_bending")


@runtime_checkable
class Component(Protocol):
    """What a part of a rotor system declares (its DOF) and gives (its matrices)."""

    #: Whether ``matrices`` changes with the speed (then assembled at every speed).
    speed_dependent: ClassVar[bool]
    #: Whether the part belongs to the rotor (takes the rotor's Rayleigh damping).
    rotor: ClassVar[bool]

    def dof_keys(self) -> tuple[DofKey, ...]:
        """The DOF the local matrices act on, in local order."""
        ...

    def matrices(self, speed: float) -> ComponentMatrices:
        """Local matrices at spin speed ``speed`` (rad/s)."""
        ...


def constrained_keys(component: object) -> tuple[DofKey, ...]:
    """DOF a component holds at zero (a pinned support), eliminated from the system."""
    method = getattr(component, "constrained_keys", None)
    return tuple(method()) if method is not None else ()
