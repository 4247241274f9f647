"""The records of a Newmark run: zeroed output arrays, the start state's row, the result.

Per-step arrays (contact forces, drive torque, speed, angle, and on request the non-linear
forces) have ``n_steps + 1`` rows, row 0 being the start state. Probes are recorded every
``record_every`` steps: displacements at ``probes`` and velocities at ``velocity_probes``
(usually far fewer: a run of :func:`rubsim.simulation.run.simulate` keeps only the drive
speed).
"""

from __future__ import annotations

import numpy as np

from .bundles import O_FRICTION, O_NORMAL, O_SLIDE, Records


def make_records(
    n_steps: int,
    n_dof: int,
    n_nl: int,
    n_contacts: int,
    probe_pos: np.ndarray,
    vprobe_pos: np.ndarray,
    record_every: int,
    state_every: int,
    record_nl: bool,
) -> Records:
    """Zeroed output arrays of a run.

    Parameters
    ----------
    n_steps, n_dof, n_nl, n_contacts : int
        Steps, DOF, non-linear DOF and contacts.
    probe_pos, vprobe_pos : numpy.ndarray
        Permuted positions of the displacement and the velocity probes.
    record_every, state_every : int
        Probe stride; full-state stride (0: never).
    record_nl : bool
        Record the non-linear forces every step.
    """
    n_rec = n_steps // record_every + 1
    n_st = n_steps // state_every + 1 if state_every > 0 else 0
    per_step = (n_steps + 1, n_contacts)
    return Records(
        probe_pos=np.ascontiguousarray(probe_pos, dtype=np.int64),
        vprobe_pos=np.ascontiguousarray(vprobe_pos, dtype=np.int64),
        record_every=np.int64(record_every),
        state_every=np.int64(state_every),
        record_nl=bool(record_nl),
        probe_x=np.zeros((n_rec, probe_pos.size)),
        probe_v=np.zeros((n_rec, vprobe_pos.size)),
        normal=np.zeros(per_step),
        friction=np.zeros(per_step),
        slide=np.zeros(per_step),
        flag=np.zeros(per_step, dtype=np.int64),
        torque=np.zeros(n_steps + 1),
        energy=np.zeros(per_step),
        angle=np.zeros(n_steps + 1),
        speed=np.zeros(n_steps + 1),
        nl_force=np.zeros((n_steps + 1 if record_nl else 0, n_nl)),
        state_x=np.zeros((n_st, n_dof)),
        state_v=np.zeros((n_st, n_dof)),
    )


def record_start(
    rec: Records,
    *,
    angle: float,
    speed: float,
    xp: np.ndarray,
    vp: np.ndarray,
    g_nl: np.ndarray,
    cout: np.ndarray,
    flags: np.ndarray,
    energy: np.ndarray,
    torque: float,
) -> None:
    """Fill row 0 of the records from the start state (permuted ``xp``, ``vp``; contact
    outputs ``cout``, flags and energies; the drive ``torque``)."""
    rec.normal[0] = cout[:, O_NORMAL]
    rec.friction[0] = cout[:, O_FRICTION]
    rec.slide[0] = cout[:, O_SLIDE]
    rec.flag[0] = flags
    rec.energy[0] = energy
    rec.torque[0] = torque
    rec.angle[0], rec.speed[0] = angle, speed
    if rec.record_nl:
        rec.nl_force[0] = g_nl
    rec.probe_x[0], rec.probe_v[0] = xp[rec.probe_pos], vp[rec.vprobe_pos]
    if rec.state_x.shape[0]:
        rec.state_x[0], rec.state_v[0] = xp, vp


def unpermuted_states(rec: Records, perm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The recorded full states in the global DOF order."""
    state_x, state_v = np.empty_like(rec.state_x), np.empty_like(rec.state_v)
    state_x[:, perm], state_v[:, perm] = rec.state_x, rec.state_v
    return state_x, state_v
