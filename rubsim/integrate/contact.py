"""Kinematic maps of the contact, its parameter row, and a Python entry point to evaluate it.

The compiled contact lives in :mod:`rubsim.integrate._contact_kernel` (geometry, friction)
and :mod:`rubsim.integrate.laws` (the normal force law); this module turns a
:class:`~rubsim.integrate.specs.ContactSpec` into its three small maps over the ``m``
non-linear DOF (see the ContactSpec docstring for the physics):

* ``amap`` (2 x m): ``d = amap u - centre``, the rotor centre relative to the seal centre,
  ``d = (x_r - x_h - (ry_h o_z - rz_h o_y), y_r - y_h - (rz_h o_x - rx_h o_z)) - centre``
  (the kernel subtracts the constant ``centre``, :attr:`ContactSpec.centre`);
* ``bmap`` (3 x m): rows ``amap`` and ``w = rz_r' - rz_h'`` (relative spin rate);
* ``gmap`` (m x 3): generalised force ``g = gmap (F_x, F_y, T)`` of the force ``F`` and
  torque ``T`` on the rotor, ``gmap = bmap^T`` (virtual work), with ``-1`` added on the drive
  ``rz`` row of the torque column for the balancing motor (seed paper eq. 23).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from . import bundles as lay
from ._contact_kernel import contact_eval
from .laws import law_of
from .specs import CONTACT_KIND_CODES, ContactSpec


def contact_parameters(contact: ContactSpec) -> np.ndarray:
    """The kernel's parameter row of one contact (layout ``bundles.P_*``): geometry and
    friction, then the force law's code and its own row."""
    par = np.zeros(lay.N_CONTACT_PARAMS)
    par[lay.P_CLEARANCE] = contact.clearance
    par[lay.P_MU] = contact.friction
    par[lay.P_RADIUS] = contact.rotor_radius
    par[lay.P_NX] = np.cos(contact.direction)
    par[lay.P_NY] = np.sin(contact.direction)
    par[lay.P_ARC_START] = contact.arc[0] % (2.0 * np.pi)
    span = contact.arc[1] - contact.arc[0]
    par[lay.P_ARC_SPAN] = span if span >= 2.0 * np.pi else span % (2.0 * np.pi)
    par[lay.P_VREG] = contact.regularisation_velocity
    par[lay.P_CX] = contact.centre[0]
    par[lay.P_CY] = contact.centre[1]
    par[lay.P_LAW_CODE] = law_of(contact.law).code
    par[lay.P_LAW :] = contact.law_row()
    return par


def contact_maps(
    contact: ContactSpec, local: dict[int, int], m: int, motor_local: int = -1
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(amap, bmap, gmap)`` of a contact over the non-linear DOF.

    Parameters
    ----------
    contact : ContactSpec
    local : dict
        Global DOF index -> position among the ``m`` non-linear DOF.
    m : int
        Number of non-linear DOF.
    motor_local : int
        Position of the balancing motor's ``rz`` DOF, or -1 for none.
    """
    amap = np.zeros((2, m))
    bmap = np.zeros((3, m))
    rx, ry, rz = contact.rotor_dofs
    amap[0, local[rx]] += 1.0
    amap[1, local[ry]] += 1.0
    if rz is not None:
        bmap[2, local[rz]] += 1.0
    if contact.housing_dofs is not None:
        hx, hy, _hz, hrx, hry, hrz = (local[i] for i in contact.housing_dofs)
        ox, oy, oz = (float(c) for c in contact.offset)
        amap[0, hx] -= 1.0
        amap[0, hry] -= oz
        amap[0, hrz] += oy
        amap[1, hy] -= 1.0
        amap[1, hrz] -= ox
        amap[1, hrx] += oz
        bmap[2, hrz] -= 1.0
    bmap[:2] = amap
    gmap = np.ascontiguousarray(bmap.T)
    if motor_local >= 0 and rz is not None:  # no torsion DOF: no friction torque to balance
        gmap[motor_local, 2] -= 1.0
    return amap, bmap, gmap


def contact_forces(
    contacts: ContactSpec | Sequence[ContactSpec],
    x: np.ndarray,
    v: np.ndarray,
    speed: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Evaluate the contact law for a state (diagnostics and tests; not the hot loop).

    Parameters
    ----------
    contacts : ContactSpec or sequence of them
    x, v : numpy.ndarray
        Global displacement (m, rad) and velocity (m/s, rad/s) vectors.
    speed : float
        Nominal spin speed, rad/s.

    Returns
    -------
    force : numpy.ndarray
        Generalised contact force on every global DOF (N, N m), same length as ``x``.
    info : numpy.ndarray
        One row per contact: normal force N (N), friction ``mu N s`` (N, the friction force
        on the rotor is ``-info[:, 1] t``), slide speed (m/s), rotor torque T (N m),
        penetration (m).
    """
    if isinstance(contacts, ContactSpec):
        contacts = [contacts]
    dofs: list[int] = []
    for c in contacts:
        dofs += [d for d in c.dofs if d not in dofs]
    local = {d: i for i, d in enumerate(dofs)}
    m = len(dofs)
    u = np.ascontiguousarray(np.asarray(x, dtype=np.float64)[dofs])
    vel = np.ascontiguousarray(np.asarray(v, dtype=np.float64)[dofs])
    g = np.zeros(m)
    ju = np.zeros((m, m))
    jv = np.zeros((m, m))
    info = np.zeros((len(contacts), lay.N_CONTACT_OUT))
    for i, c in enumerate(contacts):
        amap, bmap, gmap = contact_maps(c, local, m)
        contact_eval(
            CONTACT_KIND_CODES[c.kind],
            contact_parameters(c),
            amap,
            bmap,
            gmap,
            u,
            vel,
            float(speed),
            g,
            ju,
            jv,
            info[i],
            np.zeros((4, 5)),
        )
    out = np.zeros(np.asarray(x).shape[0])
    out[dofs] = g
    return out, info
