"""What a Newmark run starts from and returns: states, start acceleration, result.

:class:`NewmarkState`, :func:`initial_acceleration` (eq. 26), :class:`NewmarkResult`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

#: The counters of a run (attributes of :class:`NewmarkResult`), summed over the chunks of a
#: long run except ``max_newton_iterations`` (the largest) and ``speed_bins_used``.
COUNTERS = (
    "steps",
    "newton_iterations",
    "max_newton_iterations",
    "newton_failures",
    "factorisations",
    "assemblies",
    "contact_events",
    "speed_bins_used",
)


@dataclass(frozen=True)
class NewmarkState:
    """Everything needed to continue a run.

    Attributes
    ----------
    x, v, a : numpy.ndarray
        Global displacements (m, rad), velocities, accelerations.
    time : float
        s.
    angle : float
        Nominal shaft angle ``integral(Omega dt)``, rad.
    speed : float
        Nominal speed at ``time``, rad/s.
    integrator : float
        PI controller integrator ``integral(e dt)``, rad (0 for other motors).
    friction_energy : numpy.ndarray
        Cumulative friction work per contact, J.
    friction_power : numpy.ndarray
        Friction power per contact at ``time``, W.
    in_contact : numpy.ndarray
        Contact flags (int) at ``time``.
    """

    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    time: float
    angle: float
    speed: float
    integrator: float = 0.0
    friction_energy: np.ndarray = field(default_factory=lambda: np.zeros(0))
    friction_power: np.ndarray = field(default_factory=lambda: np.zeros(0))
    in_contact: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))


@dataclass(frozen=True)
class NewmarkResult:
    """Output of a Newmark run (SI units; index 0 of every per-step array is the start state).

    Contact quantities are evaluated at the state at the end of each step (for the explicit
    scheme that is the force applied during the following step). The torsional angle of the
    unbalanced node is neglected in the unbalance phase.

    Attributes
    ----------
    time, speed, angle : numpy.ndarray
        Per step: s, nominal speed rad/s, nominal shaft angle rad.
    normal_force, friction_force, slide_velocity, friction_energy : numpy.ndarray
        Per step and contact: N (N), ``mu N s`` (N; the friction force on the rotor is
        ``-friction_force t``), ``v_slide`` (m/s), cumulative friction work (J, >= 0).
    in_contact : numpy.ndarray
        Per step and contact, bool.
    motor_torque : numpy.ndarray
        Per step, drive torque on the drive rz DOF, N m (balance, PI, or the hold spring).
    probe_dofs : numpy.ndarray
        Global indices of the probes.
    probe_time, probe_x, probe_v : numpy.ndarray
        Every ``record_every`` steps: s, displacements (m, rad), velocities.
    state_time, state_x, state_v : numpy.ndarray
        Every ``state_every`` steps the full state (empty when not asked for).
    nl_dofs, nl_forces : numpy.ndarray
        The non-linear DOF (global) and, when asked for, their generalised force per step.
    final_state : NewmarkState
    steps, newton_iterations, max_newton_iterations, newton_failures : int
        Steps run, Newton iterations in all, the most in one step, and the steps whose
        Newton solve did not converge (they took the last iterate).
    first_newton_failure_step : int
        Step of the first of those (1 = first step of the run; 0 if none).
    first_newton_failure_time : float
        Its end time, s (NaN if none).
    factorisations, assemblies, contact_events, speed_bins_used : int
    dt, beta, gamma : float
    scheme : str
    status : int
        scipy-style: 0 finished, 1 finished with Newton failures
        (:mod:`rubsim.integrate.diagnostics`).
    message : str
        What ``status`` means for this run.
    """

    time: np.ndarray
    speed: np.ndarray
    angle: np.ndarray
    normal_force: np.ndarray
    friction_force: np.ndarray
    slide_velocity: np.ndarray
    friction_energy: np.ndarray
    in_contact: np.ndarray
    motor_torque: np.ndarray
    probe_dofs: np.ndarray
    probe_time: np.ndarray
    probe_x: np.ndarray
    probe_v: np.ndarray
    state_time: np.ndarray
    state_x: np.ndarray
    state_v: np.ndarray
    nl_dofs: np.ndarray
    nl_forces: np.ndarray
    final_state: NewmarkState
    steps: int
    newton_iterations: int
    max_newton_iterations: int
    newton_failures: int
    first_newton_failure_step: int
    first_newton_failure_time: float
    factorisations: int
    assemblies: int
    contact_events: int
    speed_bins_used: int
    dt: float
    beta: float
    gamma: float
    scheme: str
    status: int = 0
    message: str = ""

    def counters(self) -> dict[str, int]:
        """Every counter of the run by name (steps, Newton iterations, maximum iterations in
        a step, Newton failures, factorisations, assemblies, contact events, speed bins)."""
        return {name: int(getattr(self, name)) for name in COUNTERS}


def initial_acceleration(M, K, rhs: np.ndarray) -> np.ndarray:
    """``a0`` of eq. 26, ``M a0 = rhs``, also when some DOF have no mass.

    DOF whose row and column of ``M`` are zero (a massless shaft's nodes) carry no inertia:
    ``a0`` is solved on the massive DOF alone, and the massless DOF follow them
    quasi-statically, ``a_s = -K_ss^-1 K_sm a_m`` (static condensation, exact when the massless
    DOF carry neither damping nor force; with average acceleration ``a`` of a massless DOF
    enters no later step).

    Parameters
    ----------
    M, K : sparse array
        Mass and stiffness matrices (any common DOF order).
    rhs : numpy.ndarray
        ``f - C v0 - K x0``, N.

    Returns
    -------
    numpy.ndarray
        ``a0``, m/s^2 (rad/s^2).

    Raises
    ------
    ValueError
        If the mass matrix of the massive DOF is singular.
    """
    M = sp.csr_array(M)
    weight = abs(M).sum(axis=0) + abs(M).sum(axis=1)
    massive = np.flatnonzero(weight > 0)
    a = np.zeros(M.shape[0])
    try:
        if massive.size == M.shape[0]:
            return spla.splu(sp.csc_matrix(M)).solve(rhs)
        if massive.size:
            mm = sp.csc_matrix(M[massive][:, massive])
            a[massive] = spla.splu(mm).solve(rhs[massive])
    except RuntimeError as err:  # singular M
        raise ValueError("M is singular: eq. 26 cannot give a0 (pass initial_state with a)"
                         ) from err
    free = np.flatnonzero(weight == 0)
    K = sp.csr_array(K)
    try:
        kss = sp.csc_matrix(K[free][:, free])
        a[free] = -spla.splu(kss).solve(K[free][:, massive] @ a[massive])
    except RuntimeError:  # the massless DOF alone are not held: leave them at zero
        a[free] = 0.0
    return a
