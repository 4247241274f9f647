"""Compiled contact forces on the non-linear DOF: geometry, force law, friction, Jacobians.

The pieces, for contact ``c`` (physics in :class:`~rubsim.integrate.specs.ContactSpec`):

* :func:`contact_gap` and :func:`contact_geometry`: the relative displacement ``d = amap u -
  centre``, the penetration ``p``, the normal ``n`` and tangent ``t``, the penetration rate
  ``p'`` and the slide speed ``v_slide`` (``R`` is the lever arm of the friction torque);
* the normal force law ``N(p, p')`` and its derivatives (:func:`.laws.normal_force`);
* :func:`contact_local`: friction ``mu N tanh(v_slide / v_reg)``, the force on the rotor and
  the local Jacobians, by the chain rule through the geometry;
* :func:`nonlinear_eval`: the sum over contacts plus the user force, mapped to the ``m`` DOF.

Nothing here allocates or calls back into Python.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .bundles import (
    O_FRICTION,
    O_NORMAL,
    O_PENETRATION,
    O_SLIDE,
    O_TORQUE,
    P_ARC_SPAN,
    P_ARC_START,
    P_CLEARANCE,
    P_CX,
    P_CY,
    P_LAW,
    P_LAW_CODE,
    P_MU,
    P_NX,
    P_NY,
    P_RADIUS,
    P_VREG,
)
from .laws import normal_force


@njit(cache=True)
def no_user_force(t, x, v, speed, f, dfdx, dfdv):  # pragma: no cover - compiled
    """The default user force: none (see :class:`~rubsim.integrate.specs.UserForce`)."""
    return


#: The user force called by :func:`nonlinear_eval`; a run with a
#: :class:`~rubsim.integrate.specs.UserForce` uses a specialised copy of the step loop in which
#: this name is bound to the user's function (:mod:`.specialise`).
user_force_hook = no_user_force


@njit(cache=True)
def contact_gap(kind, par, amap, c, u):  # pragma: no cover - compiled
    """Local relative displacement ``(dx, dy) = amap u - centre`` of contact ``c`` (rotor
    relative to the seal centre), its length ``rho`` (0 for a point contact) and the
    penetration ``p``; ``p <= 0`` (or ``rho == 0`` for an annular or arc seal) means no
    force. The single source of the gap for :func:`contact_geometry` and the quick
    out-of-contact test :func:`all_gaps_open`, so both decide alike, bit for bit."""
    dx = -par[c, P_CX]
    dy = -par[c, P_CY]
    for j in range(u.shape[0]):
        dx += amap[c, 0, j] * u[j]
        dy += amap[c, 1, j] * u[j]
    if kind == 0:
        return dx, dy, 0.0, par[c, P_NX] * dx + par[c, P_NY] * dy - par[c, P_CLEARANCE]
    rho = np.sqrt(dx * dx + dy * dy)
    return dx, dy, rho, rho - par[c, P_CLEARANCE]


@njit(cache=True)
def all_gaps_open(kind, par, amap, u):  # pragma: no cover - compiled
    """True if no contact can carry force at displacements ``u`` (every gap open), i.e.
    :func:`contact_local` would return False for each contact whatever the velocities."""
    for c in range(kind.shape[0]):
        _dx, _dy, rho, p = contact_gap(kind[c], par, amap, c, u)
        if not (p <= 0.0 or (kind[c] != 0 and rho == 0.0)):
            return False
    return True


@njit(cache=True)
def contact_geometry(kind, par, amap, bmap, c, u, vel, speed):  # pragma: no cover - compiled
    """Kinematics of contact ``c``: ``(touching, p, p', nx, ny, v_slide, rho, t . d')``.

    ``touching`` is False when the gap is open (or the rotor is outside an arc seal's
    extent). ``(d', w) = bmap vel`` are the relative velocity and spin rate, ``n`` is fixed
    (point) or ``d / rho`` (annular, arc), ``t = n`` turned by +90 degrees, ``p' = n . d'``
    and ``v_slide = R (Omega + w) + t . d'``.
    """
    dx, dy, rho, p = contact_gap(kind, par, amap, c, u)
    if p <= 0.0 or (kind != 0 and rho == 0.0):
        return False, p, 0.0, 0.0, 0.0, 0.0, rho, 0.0
    ddx = 0.0
    ddy = 0.0
    wr = 0.0
    for j in range(u.shape[0]):
        ddx += bmap[c, 0, j] * vel[j]
        ddy += bmap[c, 1, j] * vel[j]
        wr += bmap[c, 2, j] * vel[j]
    if kind == 0:
        nx = par[c, P_NX]
        ny = par[c, P_NY]
    else:
        if kind == 1:
            rel = (np.arctan2(dy, dx) - par[c, P_ARC_START]) % (2.0 * np.pi)
            if rel > par[c, P_ARC_SPAN]:
                return False, p, 0.0, 0.0, 0.0, 0.0, rho, 0.0
        nx = dx / rho
        ny = dy / rho
    tx = -ny
    ty = nx
    pd = nx * ddx + ny * ddy
    vs = par[c, P_RADIUS] * (speed + wr) + tx * ddx + ty * ddy
    td = tx * ddx + ty * ddy
    return True, p, pd, nx, ny, vs, rho, td


@njit(cache=True)
def contact_local(kind, par, amap, bmap, gmap, c, u, vel, speed, g, cout, loc):
    # pragma: no cover - compiled
    """Force of contact ``c`` of the stacked arrays (indexed in place, no views):
    ``g += gmap (Fx, Fy, T)``, ``cout[c]`` = N, mu N s, v_slide, T, p, and the local
    Jacobians ``loc[:, 0:2] = d(Fx, Fy, T)/d(d)``, ``loc[:, 2:5] = d(Fx, Fy, T)/d(d', w)``.
    Returns True while in contact (N > 0).
    """
    m = u.shape[0]
    for k in range(cout.shape[1]):
        cout[c, k] = 0.0
    hit, p, pd, nx, ny, vs, rho, td = contact_geometry(kind, par, amap, bmap, c, u, vel, speed)
    if not hit:
        return False
    nn, dn_dp, dn_dpd = normal_force(int(par[c, P_LAW_CODE]), p, pd, par[c, P_LAW:])
    if nn <= 0.0:  # never pulls (a NaN from an unknown law goes on to the state)
        return False
    tx = -ny
    ty = nx
    mu = par[c, P_MU]
    rr = par[c, P_RADIUS]
    vreg = par[c, P_VREG]
    s = np.tanh(vs / vreg)
    ff = mu * nn * s
    fx = -nn * nx - ff * tx
    fy = -nn * ny - ff * ty
    tq = -ff * rr
    for j in range(m):
        g[j] += gmap[c, j, 0] * fx + gmap[c, j, 1] * fy + gmap[c, j, 2] * tq
    cout[c, O_NORMAL] = nn
    cout[c, O_FRICTION] = ff
    cout[c, O_SLIDE] = vs
    cout[c, O_TORQUE] = tq
    cout[c, O_PENETRATION] = p
    dff_dvs = mu * nn * (1.0 - s * s) / vreg
    # d/d(d): dp/dd = n; for annular/arc dp'/dd = (t.d') t / rho, dv_slide/dd = -p' t / rho,
    # dn/dd = t t^T / rho, dt/dd = -n t^T / rho (n and t turn with d).
    for q in range(2):
        tc = tx if q == 0 else ty
        nc = nx if q == 0 else ny
        if kind == 0:
            dn_c = dn_dp * nc
            dvs_c = 0.0
            dnx = 0.0
            dny = 0.0
            dtx = 0.0
            dty = 0.0
        else:
            dn_c = dn_dp * nc + dn_dpd * td * tc / rho
            dvs_c = -pd * tc / rho
            dnx = tx * tc / rho
            dny = ty * tc / rho
            dtx = -nx * tc / rho
            dty = -ny * tc / rho
        dff = mu * s * dn_c + dff_dvs * dvs_c
        loc[0, q] = -nx * dn_c - nn * dnx - tx * dff - ff * dtx
        loc[1, q] = -ny * dn_c - nn * dny - ty * dff - ff * dty
        loc[2, q] = -rr * dff
    # d/d(d', w): dp'/dd' = n, dv_slide/d(d', w) = (t, R)
    for q in range(3):
        if q == 0:
            dn_c = dn_dpd * nx
            dvs_c = tx
        elif q == 1:
            dn_c = dn_dpd * ny
            dvs_c = ty
        else:
            dn_c = 0.0
            dvs_c = rr
        dff = mu * s * dn_c + dff_dvs * dvs_c
        loc[0, 2 + q] = -nx * dn_c - tx * dff
        loc[1, 2 + q] = -ny * dn_c - ty * dff
        loc[2, 2 + q] = -rr * dff
    return True


@njit(cache=True)
def accumulate_jacobian(amap, bmap, gmap, c, loc, ju, jv):  # pragma: no cover - compiled
    """``ju += gmap Lu amap``, ``jv += gmap Lv bmap`` from the local Jacobians ``loc``
    (``Lu = loc[0:3, 0:2]``, ``Lv = loc[0:3, 2:5]``; row 3 is scratch) of contact ``c``."""
    m = ju.shape[0]
    for i in range(m):
        for q in range(5):
            loc[3, q] = (
                gmap[c, i, 0] * loc[0, q] + gmap[c, i, 1] * loc[1, q] + gmap[c, i, 2] * loc[2, q]
            )
        for j in range(m):
            ju[i, j] += loc[3, 0] * amap[c, 0, j] + loc[3, 1] * amap[c, 1, j]
            jv[i, j] += (
                loc[3, 2] * bmap[c, 0, j] + loc[3, 3] * bmap[c, 1, j] + loc[3, 4] * bmap[c, 2, j]
            )


@njit(cache=True)
def contact_eval(kind, par, amap, bmap, gmap, u, vel, speed, g, ju, jv, out, loc):
    # pragma: no cover - compiled
    """Add one contact's generalised force and its Jacobians on the non-linear DOF.

    ``u``, ``vel``: displacements and velocities of the ``m`` non-linear DOF; ``g += force``,
    ``ju += dg/du``, ``jv += dg/dv``; ``out`` gets N, mu N s, v_slide, T, p;
    ``loc`` is (4, 5) scratch for the local Jacobians. Returns True while in contact.
    (Single-contact entry point for Python; the step loop uses the stacked forms.)
    """
    m = u.shape[0]
    par3 = par.reshape((1, par.shape[0]))
    am = amap.reshape((1, 2, m))
    bm = bmap.reshape((1, 3, m))
    gm = gmap.reshape((1, m, 3))
    co = out.reshape((1, out.shape[0]))
    hit = contact_local(kind, par3, am, bm, gm, 0, u, vel, speed, g, co, loc)
    if hit:
        accumulate_jacobian(am, bm, gm, 0, loc, ju, jv)
    return hit


@njit(cache=True)
def _clear_jacobians(ju, jv):  # pragma: no cover - compiled
    m = ju.shape[0]
    for i in range(m):
        for j in range(m):
            ju[i, j] = 0.0
            jv[i, j] = 0.0


@njit(cache=True)
def nonlinear_eval(nl, t, u, vel, speed, g, ju, jv, cout, flags, loc):
    # pragma: no cover - compiled
    """Sum of all contact forces and the user force at time ``t`` (the balancing motor is
    folded into ``gmap``).

    Returns True if any force is active; only then are ``ju``, ``jv`` (re)written, so the
    no-contact steps cost almost nothing (the Jacobian is then zero: the caller knows).
    """
    m = u.shape[0]
    for i in range(m):
        g[i] = 0.0
    any_hit = False
    for c in range(nl.kind.shape[0]):
        hit = contact_local(
            nl.kind[c], nl.par, nl.amap, nl.bmap, nl.gmap, c, u, vel, speed, g, cout, loc
        )
        flags[c] = 1 if hit else 0
        if hit:
            if not any_hit:
                _clear_jacobians(ju, jv)
            any_hit = True
            accumulate_jacobian(nl.amap, nl.bmap, nl.gmap, c, loc, ju, jv)
    if nl.has_user:
        if not any_hit:
            _clear_jacobians(ju, jv)
        any_hit = True
        mu = nl.user_local.shape[0]
        for i in range(mu):
            nl.user_x[i] = u[nl.user_local[i]]
            nl.user_v[i] = vel[nl.user_local[i]]
            nl.user_f[i] = 0.0
            for j in range(mu):
                nl.user_jx[i, j] = 0.0
                nl.user_jv[i, j] = 0.0
        user_force_hook(t, nl.user_x, nl.user_v, speed, nl.user_f, nl.user_jx, nl.user_jv)
        for i in range(mu):
            li = nl.user_local[i]
            g[li] += nl.user_f[i]
            for j in range(mu):
                ju[li, nl.user_local[j]] += nl.user_jx[i, j]
                jv[li, nl.user_local[j]] += nl.user_jv[i, j]
    return any_hit
