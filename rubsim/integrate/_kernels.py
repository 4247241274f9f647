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

from .bundles import *
