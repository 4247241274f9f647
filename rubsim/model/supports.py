"""Bearings and pedestals as components: the film between journal and pedestal, the pedestal mass.

A bearing acts on the journal displacement relative to its pedestal (or to ground on a rigid
foundation), seed paper eqs. 12-17: on ``[journal x, y, pedestal x, y]`` its stiffness is
``[[Kb, -Kb], [-Kb, Kb]]`` (likewise its damping), ``Kb`` and ``Cb`` the bearing model's
coefficients at the speed (``rubsim.elements.bearing_models``). A pinned support gives no
matrix: it holds the journal's x and y at zero (``constrained_keys``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from rubsim.dofs import PEDESTAL_DOF, DofKey, node_keys
from rubsim.errors import InputError
from rubsim.model.interface import ComponentMatrices
from rubsim.units import RPM

if TYPE_CHECKING:
    from rubsim.model.components import Pedestal
    from rubsim.model.rig import BearingSupport

_JOURNAL = ("x", "y")


@dataclass(frozen=True)
class BearingFilm:
    """The bearing of a :class:`~rubsim.model.rig.BearingSupport` as a component.

    Parameters
    ----------
    support : BearingSupport
    pedestal_index : int or None
        0-based pedestal of the support (None on a rigid foundation).
    """

    support: BearingSupport
    pedestal_index: int | None = None

    speed_dependent: ClassVar[bool] = True
    rotor: ClassVar[bool] = False

    def dof_keys(self) -> tuple[DofKey, ...]:
        """Journal x, y, then the pedestal's x, y (if any)."""
        keys = node_keys(self.support.node, _JOURNAL)
        if self.pedestal_index is None:
            return keys
        return keys + tuple(("pedestal", self.pedestal_index, d) for d in PEDESTAL_DOF)

    def constrained_keys(self) -> tuple[DofKey, ...]:
        """The journal DOF a pinned support holds (none for a film or spring)."""
        names = getattr(self.support.model, "constrained_dofs", ())
        return node_keys(self.support.node, tuple(names))

    def matrices(self, speed: float) -> ComponentMatrices:
        """Film stiffness and damping on the journal relative to the pedestal or ground."""
        try:
            Kb, Cb = self.support.model.coefficients(speed)
        except ValueError as err:  # name the bearing and the speed in the one-line error
            name = self.support.name or f"bearing at node {self.support.node + 1}"
            raise InputError(f"{name} at {speed / RPM:.6g} rpm: {err}") from None
        if self.pedestal_index is None:
            return ComponentMatrices(K=Kb, C=Cb)
        pair = np.array([[1.0, -1.0], [-1.0, 1.0]])
        return ComponentMatrices(K=np.kron(pair, Kb), C=np.kron(pair, Cb))


@dataclass(frozen=True)
class PedestalMass:
    """A :class:`~rubsim.model.components.Pedestal` as a component (its mass and springs)."""

    pedestal: Pedestal
    index: int

    speed_dependent: ClassVar[bool] = False
    rotor: ClassVar[bool] = False

    def dof_keys(self) -> tuple[DofKey, ...]:
        """The pedestal's x, y."""
        return tuple(("pedestal", self.index, d) for d in PEDESTAL_DOF)

    def matrices(self, speed: float = 0.0) -> ComponentMatrices:
        """Diagonal mass, damping and stiffness to ground."""
        return self.pedestal.matrices()
