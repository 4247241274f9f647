"""The drive's terms: linear ones added to ``C`` and ``K``, and the compiled drive torque.

:class:`~rubsim.integrate.specs.MotorSpec` explains the three drives. Only ``"balance"`` is
non-linear (it is folded into the contacts' ``gmap``, :func:`.contact.contact_maps`); the hold
spring of ``"none"`` and the PI controller (a damper ``kp`` and a spring ``ki`` to ground on
the drive ``rz`` DOF plus a constant torque from the integrator's initial state) are exact
linear terms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numba import njit

from .bundles import O_TORQUE
from .specs import MOTOR_KIND_CODES, MotorSpec

Matrices = tuple[sp.sparray, sp.sparray, sp.sparray]


@dataclass(frozen=True)
class MotorTerms:
    """Linear drive terms on the drive ``rz`` DOF.

    Attributes
    ----------
    kind : int
        ``specs.MOTOR_KIND_CODES`` (0 without a motor).
    dof : int
        Global drive DOF (-1 without a motor).
    damping, stiffness : float
        Added to ``C[dof, dof]`` and ``K[dof, dof]`` (PI: ``kp``, ``ki``; none: the hold
        spring), N m s/rad and N m/rad.
    hold_stiffness : float
        The hold spring of ``"none"``, N m/rad (0 otherwise).
    """

    kind: int
    dof: int
    damping: float
    stiffness: float
    hold_stiffness: float

    @classmethod
    def of(cls, motor: MotorSpec | None, k_any: sp.csr_array) -> MotorTerms:
        """The terms of ``motor``; the default hold spring is 1e3 times ``K[dof, dof]`` (or
        the largest diagonal entry of ``k_any`` when that is zero)."""
        if motor is None:
            return cls(kind=0, dof=-1, damping=0.0, stiffness=0.0, hold_stiffness=0.0)
        d = int(motor.dof)
        code = MOTOR_KIND_CODES[motor.kind]
        if motor.kind == "none":
            k_hold = motor.hold_stiffness
            if k_hold is None:
                kd = abs(float(k_any[d, d]))
                k_hold = 1e3 * (kd if kd > 0 else float(np.abs(k_any.diagonal()).max()))
            return cls(kind=code, dof=d, damping=0.0, stiffness=float(k_hold),
                       hold_stiffness=float(k_hold))
        if motor.kind == "pi":
            return cls(kind=code, dof=d, damping=float(motor.kp), stiffness=float(motor.ki),
                       hold_stiffness=0.0)
        return cls(kind=code, dof=d, damping=0.0, stiffness=0.0, hold_stiffness=0.0)

    def add_to(self, mats: Matrices) -> Matrices:
        """``(M, C, K)`` with the damper and spring on the drive DOF (global order)."""
        m_, c_, k_ = mats
        if self.dof < 0 or not (self.damping or self.stiffness):
            return m_, c_, k_
        n = m_.shape[0]
        unit = sp.csr_array(([1.0], ([self.dof], [self.dof])), shape=(n, n))
        return m_, c_ + self.damping * unit, k_ + self.stiffness * unit

    def parameters(self) -> np.ndarray:
        """The kernel's motor row ``(kp, ki, torque0, k_hold)`` (``torque0`` set per run by
        :meth:`pi_torque0`)."""
        pi = self.kind == MOTOR_KIND_CODES["pi"]
        return np.array([self.damping if pi else 0.0, self.stiffness if pi else 0.0, 0.0,
                         self.hold_stiffness])

    def pi_torque0(self, integrator: float, x_drive: float) -> float:
        """Constant part of the PI torque of a run starting with integrator state
        ``integrator`` and drive angle ``x_drive``: ``T = kp e + ki I``, ``e = -theta'``,
        ``I = I0 + theta0 - theta``, constant part ``ki (I0 + theta0)``; 0 for other drives."""
        if self.kind != MOTOR_KIND_CODES["pi"]:
            return 0.0
        return self.stiffness * (integrator + x_drive)


@njit(cache=True)
def motor_torque_of(kind, pos, par, x_drive, v_drive, cout):  # pragma: no cover - compiled
    """Torque of the drive on its rz DOF, N m (balance: minus the total friction torque,
    the contact outputs' torque column; PI: ``-kp v - ki x + T0``; none: the hold spring
    ``-k x``)."""
    if kind == 1:
        tq = 0.0
        for c in range(cout.shape[0]):
            tq -= cout[c, O_TORQUE]
        return tq
    if pos < 0:
        return 0.0
    if kind == 2:
        return -par[0] * v_drive - par[1] * x_drive + par[2]
    return -par[3] * x_drive
