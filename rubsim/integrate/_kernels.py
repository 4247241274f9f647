"""Compatibility names of the compiled integrator, now split by concern.

* :mod:`.bundles`: the bundles (``LinearOps``, ``NonlinearOps``, ``Forcing``, ``Records``)
  and the layouts of the parameter, output and counter rows;
* :mod:`.laws`: the normal force laws;
* :mod:`._contact_kernel`: contact geometry, friction, Jacobians, the sum over contacts;
* :mod:`._newton`: the Newton solve of a step;
* :mod:`._band_solve`: the right-hand side and the band solves;
* :mod:`.motor`: the drive torque;
* :mod:`._step_loop`: the step loop.
"""

from ._band_solve import FIXED_BAND, linear_predictor
from ._contact_kernel import (
    accumulate_jacobian,
    all_gaps_open,
    contact_eval,
    contact_gap,
    contact_geometry,
    contact_local,
    nonlinear_eval,
)
from ._newton import newton_contact, small_solve
from ._step_loop import add_unbalance, newmark_coefficients, newmark_run, speed_at
from .bundles import *  # the row layouts and bundles
from .motor import motor_torque_of

__all__ = [
    "FIXED_BAND",
    "accumulate_jacobian",
    "add_unbalance",
    "all_gaps_open",
    "contact_eval",
    "contact_gap",
    "contact_geometry",
    "contact_local",
    "linear_predictor",
    "motor_torque_of",
    "newmark_coefficients",
    "newmark_run",
    "newton_contact",
    "nonlinear_eval",
    "small_solve",
    "speed_at",
]
