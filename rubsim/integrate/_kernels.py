"""Compiled (numba) parts of the Newmark integrator: the contact law and the step loop.

Nothing in this module allocates per time step or calls back into Python. All DOF indices
here are positions in the bandwidth-reduced (permuted) ordering. The Python side
(:mod:`rubsim.integrate.newmark`) builds the bundles below with fixed dtypes, so the kernels
compile once and the ``cache=True`` machine code is reused by later processes.

Newmark (seed paper eqs. 26-29; the paper's ``a_bar`` is the usual beta, ``b_bar`` gamma)
with the coefficients of :func:`newmark_coefficients`:

``K_eff x_{n+1} = f_{n+1} + M (c0 x + c2 v + c3 a)_n + C (c1 x + c4 v + c5 a)_n``,
``a_{n+1} = c0 (x_{n+1} - x_n) - c2 v_n - c3 a_n``,
``v_{n+1} = c1 (x_{n+1} - x_n) - c4 v_n - c5 a_n``,
``K_eff = c0 M + c1 C + K``.

Non-linear forces ``g`` act on ``m`` DOF only (selection ``E``): with ``Z = K_eff^-1 E`` and
``S = E^T Z`` the step is ``x = x_lin + Z g(u, v(u))``, ``u = E^T x`` solved by Newton on
``R(u) = u - u_lin - S g(u, c1 u + w) = 0`` (``v`` at the end of the step is affine in ``u``).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit

from .banded import band_solve_inplace

#: fast-math flags for the hot loops: re-association (vectorised reductions) and FMA
#: contraction, but no "no-NaN/no-Inf" assumption, so the divergence check stays valid.
FASTMATH = {"reassoc", "contract", "nsz", "arcp"}

# Layout of a contact's parameter row (ContactSpec -> float array).
P_CLEARANCE, P_STIFFNESS, P_DAMPING, P_MU, P_RADIUS = 0, 1, 2, 3, 4
P_NX, P_NY, P_ARC_START, P_ARC_SPAN, P_VREG = 5, 6, 7, 8, 9
P_CX, P_CY = 10, 11  # seal centre (the contact origin), subtracted from d = amap u
N_CONTACT_PARAMS = 12
# Layout of a contact's output row.
O_NORMAL, O_FRICTION, O_SLIDE, O_TORQUE, O_PENETRATION = 0, 1, 2, 3, 4
N_CONTACT_OUT = 5
# Counters.
C_NEWTON, C_NEWTON_MAX, C_NEWTON_FAIL, C_EVENTS = 0, 1, 2, 3
N_COUNTERS = 4

LinearOps = namedtuple(
    "LinearOps",
    [
        "pivoted",
        "lu_t",
        "ipiv",
        "kl",
        "kv",  # band LU of K_eff (LAPACK layout, fallback)
        "lrow",
        "urow",
        "invd",  # LU without row exchanges, row-wise (usual case)
        "klp",
        "pmat",  # right-hand-side operator on the interleaved state, below
        "q_ptr",
        "q_idx",
        "q_val",  # residual of the speed bin (CSR on the padded flat state), below
        "speed_centre",
        "bin_width",
        "has_residual",
        "zt",
        "s",  # Z^T (m, n) and S (m, m)
    ],
)
"""Linear part of one speed bin.

``pmat[i, 3 k + c]`` multiplies component ``c`` (0 x, 1 v, 2 a) of DOF ``i - klp + k``:
``(c0 M + c1 C, c2 M + c4 C, c3 M + c5 C)[i, j]``, so the right-hand side of eq. 27 is one
contiguous dot product per row over the interleaved state ``(x, v, a)`` (zero columns pad
the rows to a multiple of 16 for the vectorised dot product). ``lrow``/``urow`` are padded
with zeros to at least 3 columns, to :data:`FIXED_BAND` when they fit. The CSR
``q_*`` holds ``(dK, dC, dM)`` = (hi - lo) of the bin for the residual
``-s (dK x + dC v + dM a)``; its column ``3 (klp + j) + c`` indexes the padded flat state.
"""
NonlinearOps = namedtuple(
    "NonlinearOps",
    [
        "pos",  # (m,) permuted positions of the non-linear DOF
        "kind",
        "par",  # (nc,), (nc, N_CONTACT_PARAMS)
        "amap",
        "bmap",
        "gmap",  # (nc, 2, m), (nc, 3, m), (nc, m, 3)
        "motor_kind",
        "motor_pos",
        "motor_par",  # int, int, (4,) = kp, ki, torque0, k_hold
        "explicit",
        "newton_max",
        "newton_tol",
        "tol_scale",
    ],
)
Forcing = namedtuple(
    "Forcing",
    ["f_static", "unb_x", "unb_y", "unb_me", "unb_phase", "prof_t", "prof_w", "bound"],
)
Records = namedtuple(
    "Records",
    [
        "probe_pos",
        "record_every",
        "state_every",
        "record_nl",
        "probe_x",
        "probe_v",
        "normal",
        "friction",
        "slide",
        "flag",
        "torque",
        "energy",
        "angle",
        "speed",
        "nl_force",
        "state_x",
        "state_v",
    ],
)


@njit(cache=True)
def newmark_coefficients(dt, beta, gamma):  # pragma: no cover - compiled
    """``(c0, ..., c5)`` of eqs. 27-29: 1/(b dt^2), g/(b dt), 1/(b dt), 1/(2b) - 1,
    g/b - 1, dt (g/(2b) - 1)."""
    out = np.empty(6)
    out[0] = 1.0 / (beta * dt * dt)
    out[1] = gamma / (beta * dt)
    out[2] = 1.0 / (beta * dt)
    out[3] = 0.5 / beta - 1.0
    out[4] = gamma / beta - 1.0
    out[5] = dt * (0.5 * gamma / beta - 1.0)
    return out


@njit(cache=True)
def speed_at(prof_t, prof_w, t):  # pragma: no cover - compiled
    """Linearly interpolated speed (rad/s) and its slope (rad/s^2) at time ``t``."""
    n = prof_t.shape[0]
    if n == 1 or t <= prof_t[0]:
        return prof_w[0], 0.0
    if t >= prof_t[n - 1]:
        return prof_w[n - 1], 0.0
    i = np.searchsorted(prof_t, t) - 1
    slope = (prof_w[i + 1] - prof_w[i]) / (prof_t[i + 1] - prof_t[i])
    return prof_w[i] + slope * (t - prof_t[i]), slope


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
def contact_gap(kind, par, amap, c, u):  # pragma: no cover - compiled
    """Local relative displacement ``(dx, dy) = amap u - centre`` of contact ``c`` (rotor
    relative to the seal centre), its length ``rho`` (0 for a point contact) and the
    penetration ``p``; ``p <= 0`` (or ``rho == 0`` for an annular or arc seal) means no
    force. The single source of the gap for :func:`contact_local` and the quick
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
def contact_local(kind, par, amap, bmap, gmap, c, u, vel, speed, g, cout, loc):
    # pragma: no cover - compiled
    """Force part of :func:`contact_eval` for contact ``c`` of the stacked arrays (indexed
    in place, no views): ``g += force``, ``cout[c]``, and the local Jacobians
    ``loc[:, 0:2] = d(Fx, Fy, T)/d(d)``, ``loc[:, 2:5] = d(Fx, Fy, T)/d(d', w)``.
    Local kinematics ``d = amap u``, ``(d', w) = bmap vel``; force ``g = gmap (Fx, Fy, T)``.
    Returns True while in contact (N > 0).
    """
    m = u.shape[0]
    for k in range(cout.shape[1]):
        cout[c, k] = 0.0
    dx, dy, rho, p = contact_gap(kind, par, amap, c, u)
    if p <= 0.0 or (kind != 0 and rho == 0.0):
        return False
    ddx = 0.0
    ddy = 0.0
    wr = 0.0
    for j in range(m):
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
                return False
        nx = dx / rho
        ny = dy / rho
    tx = -ny
    ty = nx
    kc = par[c, P_STIFFNESS]
    cc = par[c, P_DAMPING]
    mu = par[c, P_MU]
    rr = par[c, P_RADIUS]
    vreg = par[c, P_VREG]
    pd = nx * ddx + ny * ddy
    nn = kc * p + cc * pd
    if nn <= 0.0:
        return False
    vs = rr * (speed + wr) + tx * ddx + ty * ddy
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
    # d/d(d): normal force, slide speed, and the turning of n and t (annular/arc only).
    for q in range(2):
        tc = tx if q == 0 else ty
        nc = nx if q == 0 else ny
        if kind == 0:
            dn_c = kc * nc
            dvs_c = 0.0
            dnx = 0.0
            dny = 0.0
            dtx = 0.0
            dty = 0.0
        else:
            td = tx * ddx + ty * ddy
            dn_c = kc * nc + cc * td * tc / rho
            dvs_c = -pd * tc / rho
            dnx = tx * tc / rho  # dn/dd = t t^T / rho
            dny = ty * tc / rho
            dtx = -nx * tc / rho  # dt/dd = -n t^T / rho
            dty = -ny * tc / rho
        dff = mu * s * dn_c + dff_dvs * dvs_c
        loc[0, q] = -nx * dn_c - nn * dnx - tx * dff - ff * dtx
        loc[1, q] = -ny * dn_c - nn * dny - ty * dff - ff * dty
        loc[2, q] = -rr * dff
    # d/d(d', w)
    for q in range(3):
        if q == 0:
            dn_c = cc * nx
            dvs_c = tx
        elif q == 1:
            dn_c = cc * ny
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
def nonlinear_eval(nl, u, vel, speed, g, ju, jv, cout, flags, loc):
    # pragma: no cover - compiled
    """Sum of all contact forces (the balancing motor is folded into ``gmap``).

    Returns True if any contact is active; only then are ``ju``, ``jv`` (re)written, so the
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
                for i in range(m):
                    for j in range(m):
                        ju[i, j] = 0.0
                        jv[i, j] = 0.0
            any_hit = True
            accumulate_jacobian(nl.amap, nl.bmap, nl.gmap, c, loc, ju, jv)
    return any_hit


@njit(cache=True)
def small_solve(a, b):  # pragma: no cover - compiled
    """Solve the small dense system ``a x = b`` in place (Gaussian elimination, partial
    pivoting); ``a`` is destroyed, ``b`` becomes ``x``."""
    m = b.shape[0]
    for k in range(m):
        piv = k
        big = abs(a[k, k])
        for i in range(k + 1, m):
            if abs(a[i, k]) > big:
                big = abs(a[i, k])
                piv = i
        if piv != k:
            for j in range(m):
                tmp = a[k, j]
                a[k, j] = a[piv, j]
                a[piv, j] = tmp
            tmp = b[k]
            b[k] = b[piv]
            b[piv] = tmp
        inv = 1.0 / a[k, k]
        for i in range(k + 1, m):
            f = a[i, k] * inv
            if f != 0.0:
                for j in range(k + 1, m):
                    a[i, j] -= f * a[k, j]
                b[i] -= f * b[k]
    for k in range(m - 1, -1, -1):
        acc = b[k]
        for j in range(k + 1, m):
            acc -= a[k, j] * b[j]
        b[k] = acc / a[k, k]


@njit(cache=True)
def _residual(u, u_lin, s, g, r):  # pragma: no cover - compiled
    """``r = u - u_lin - S g``; returns max |r|."""
    m = u.shape[0]
    big = 0.0
    for i in range(m):
        acc = u[i] - u_lin[i]
        for j in range(m):
            acc -= s[i, j] * g[j]
        r[i] = acc
        big = max(big, abs(acc))
    return big


@njit(cache=True)
def newton_contact(
    nl, s, c1, u_lin, w, speed, g_prev, g, cout, flags, scratch, ju, jv, jac, loc
):  # pragma: no cover - compiled
    """Newton on the m non-linear DOF; returns (iterations, converged). ``g`` gets the force.

    Start from ``u = u_lin + S g_prev``; Jacobian ``I - S (dg/du + c1 dg/dv)``; a halving
    line search on max|R| guards the kinks of the contact law (onset, separation).
    ``scratch`` is a tuple of six m-vectors (u, v, residual, step, trial u, trial g);
    ``ju``, ``jv``, ``jac`` are (m, m) scratch.
    """
    m = u_lin.shape[0]
    u, vel, r, du, ut, gt = scratch
    scale = 0.0
    had_force = False
    for i in range(m):
        acc = u_lin[i]
        for j in range(m):
            acc += s[i, j] * g_prev[j]
            if g_prev[j] != 0.0:
                had_force = True
        u[i] = acc
        vel[i] = c1 * acc + w[i]
        scale = max(scale, abs(u_lin[i]))
    tol = nl.newton_tol * (scale + nl.tol_scale)
    hit = nonlinear_eval(nl, u, vel, speed, g, ju, jv, cout, flags, loc)
    if not hit and not had_force:
        return 0, True  # u = u_lin and g = 0 solve R = 0 exactly
    rn = _residual(u, u_lin, s, g, r)
    its = 0
    while rn > tol and its < nl.newton_max:
        for i in range(m):
            for j in range(m):
                acc = 0.0
                if hit:
                    for k in range(m):
                        acc += s[i, k] * (ju[k, j] + c1 * jv[k, j])
                jac[i, j] = -acc
            jac[i, i] += 1.0
            du[i] = -r[i]
        small_solve(jac, du)
        lam = 1.0
        rt = rn
        for _ls in range(12):
            for i in range(m):
                ut[i] = u[i] + lam * du[i]
                vel[i] = c1 * ut[i] + w[i]
            hit = nonlinear_eval(nl, ut, vel, speed, gt, ju, jv, cout, flags, loc)
            rt = _residual(ut, u_lin, s, gt, r)
            if rt < rn or _ls == 11:
                break
            lam *= 0.5
        for i in range(m):
            u[i] = ut[i]
            g[i] = gt[i]
        rn = rt
        its += 1
    return its, rn <= tol


@njit(cache=True)
def motor_torque(nl, x_drive, v_drive, cout):  # pragma: no cover - compiled
    """Torque of the drive on its rz DOF, N m (balance: minus the total friction torque;
    PI: ``-kp v - ki x + T0``; none: the hold spring ``-k x``)."""
    return _motor_torque(nl.motor_kind, nl.motor_pos, nl.motor_par, x_drive, v_drive, cout)


@njit(cache=True)
def _motor_torque(kind, pos, par, x_drive, v_drive, cout):  # pragma: no cover - compiled
    """:func:`motor_torque` on the fields it needs (no bundle passed in the step loop)."""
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


@njit(cache=True, fastmath=FASTMATH, inline="always")
def _dot(mat, row, col0, vec, offset, count):  # pragma: no cover - compiled
    """``sum(mat[row, col0:col0 + count] * vec[offset:offset + count])`` (vectorised; no
    array views, which would cost reference counting in the hot loop)."""
    acc = 0.0
    for k in range(count):
        acc += mat[row, col0 + k] * vec[offset + k]
    return acc


#: Band widths (``lrow``/``urow`` columns) of the substitution compiled with fixed loop
#: lengths: the caller pads narrower factors to this with zeros (exact: ``acc - 0 z = acc``).
FIXED_BAND = 8
#: Flags of the substitutions: FMA contraction only. Re-association would turn each row's
#: sum into a tree and lengthen the row-to-row dependency chain through the newest results.
SUBST_FASTMATH = {"contract"}


@njit(cache=True, fastmath=FASTMATH)
def _rhs_rows(pmat, st_flat, rhs):  # pragma: no cover - compiled
    """``rhs += P s``, ``s`` the interleaved state (eq. 27 without ``g``)."""
    width = pmat.shape[1]
    for i in range(rhs.shape[0]):
        rhs[i] += _dot(pmat, i, 0, st_flat, 3 * i, width)


@njit(cache=True, fastmath=FASTMATH)
def _residual_rows(q_ptr, q_idx, q_val, st_flat, sres, rhs):  # pragma: no cover - compiled
    """``rhs -= sres Q s``: the speed-bin residual (CSR ``Q`` on the padded flat state)."""
    for i in range(rhs.shape[0]):
        racc = 0.0
        for k in range(q_ptr[i], q_ptr[i + 1]):
            racc += q_val[k] * st_flat[q_idx[k]]
        rhs[i] -= sres * racc


@njit(cache=True, fastmath=SUBST_FASTMATH, inline="always")
def _substitute(lrow, urow, invd, rhs, zbuf, kl, ku):  # pragma: no cover - compiled
    """``zbuf[kl:kl+n] = U^-1 L^-1 rhs`` row by row, ``zbuf`` padded with ``kl`` zeros in
    front and ``ku`` behind (``kl, ku >= 3``). Each row is a strict sum over the older
    entries (read back from ``zbuf``) and the three newest held in registers, which keeps
    the row-to-row dependency chain short. Inlined, so literal widths give fixed-length,
    fully unrolled row loops.
    """
    n = rhs.shape[0]
    z1 = 0.0
    z2 = 0.0
    z3 = 0.0
    for i in range(n):
        acc = rhs[i]
        for k in range(kl - 3):
            acc -= lrow[i, k] * zbuf[i + k]
        zi = ((acc - lrow[i, kl - 3] * z3) - lrow[i, kl - 2] * z2) - lrow[i, kl - 1] * z1
        zbuf[kl + i] = zi
        z3 = z2
        z2 = z1
        z1 = zi
    z1 = 0.0
    z2 = 0.0
    z3 = 0.0
    for i in range(n - 1, -1, -1):
        acc = zbuf[kl + i]
        for k in range(ku - 1, 2, -1):
            acc -= urow[i, k] * zbuf[kl + i + 1 + k]
        zi = (((acc - urow[i, 2] * z3) - urow[i, 1] * z2) - urow[i, 0] * z1) * invd[i]
        zbuf[kl + i] = zi
        z3 = z2
        z2 = z1
        z1 = zi


@njit(cache=True, fastmath=SUBST_FASTMATH)
def _solve_rows(lrow, urow, invd, rhs, zbuf):  # pragma: no cover - compiled
    """:func:`_substitute` with the factors' widths, literal when they are
    :data:`FIXED_BAND`."""
    kl = lrow.shape[1]
    ku = urow.shape[1]
    if kl == FIXED_BAND and ku == FIXED_BAND:
        _substitute(lrow, urow, invd, rhs, zbuf, FIXED_BAND, FIXED_BAND)
    else:
        _substitute(lrow, urow, invd, rhs, zbuf, kl, ku)


@njit(cache=True)
def linear_predictor(lin, st_flat, sres, rhs, zbuf):  # pragma: no cover - compiled
    """``zbuf[kl:kl+n] = K_eff^-1 (rhs + P s - sres Q s)``, ``s`` the interleaved state.

    ``rhs`` is overwritten. Without row exchanges the row-wise factors are used
    (:func:`_solve_rows`, ``zbuf`` has ``kl`` zeros in front and ``ku`` behind); with row
    exchanges LAPACK's ``dgbtrs`` order.
    """
    _rhs_rows(lin.pmat, st_flat, rhs)
    if lin.has_residual:
        _residual_rows(lin.q_ptr, lin.q_idx, lin.q_val, st_flat, sres, rhs)
    if not lin.pivoted:
        _solve_rows(lin.lrow, lin.urow, lin.invd, rhs, zbuf)
        return
    band_solve_inplace(lin.lu_t, lin.ipiv, lin.kl, lin.kv, rhs)
    kl = lin.lrow.shape[1]
    for i in range(rhs.shape[0]):
        zbuf[kl + i] = rhs[i]


@njit(cache=True)
def _clear_contacts(g, cout, flags):  # pragma: no cover - compiled
    """No contact force: ``g``, the outputs ``cout`` and the contact flags all zero."""
    for j in range(g.shape[0]):
        g[j] = 0.0
    for c in range(cout.shape[0]):
        flags[c] = 0
        for k in range(cout.shape[1]):
            cout[c, k] = 0.0


@njit(cache=True)
def _load_state(st, klp, x, v, a):  # pragma: no cover - compiled
    """Interleave ``x, v, a`` into rows ``klp ..`` of ``st``."""
    for i in range(x.shape[0]):
        st[klp + i, 0] = x[i]
        st[klp + i, 1] = v[i]
        st[klp + i, 2] = a[i]


@njit(cache=True)
def _store_state(st, klp, x, v, a):  # pragma: no cover - compiled
    """Inverse of :func:`_load_state`."""
    for i in range(x.shape[0]):
        x[i] = st[klp + i, 0]
        v[i] = st[klp + i, 1]
        a[i] = st[klp + i, 2]


@njit(cache=True, fastmath=FASTMATH)
def newmark_run(
    lin,
    nl,
    frc,
    rec,
    coef,
    dt,
    t_start,
    k0,
    k1,
    x,
    v,
    a,
    scal,
    g_nl,
    energy,
    flags,
    power,
    counters,
):  # pragma: no cover - compiled
    """Advance steps ``k0 .. k1-1`` of a run (step ``k`` goes from ``t_start + k dt`` to
    ``t_start + (k+1) dt``); ``x, v, a`` are updated on return; records go to index ``k+1``.

    ``scal = [speed, angle]`` at the current time. Returns ``(status, step, position)``:
    status 0 ok, 1 a DOF left its bound or became non-finite.
    """
    n = x.shape[0]
    m = nl.pos.shape[0]
    nc = nl.kind.shape[0]
    kl = lin.lrow.shape[1]
    ku = lin.urow.shape[1]
    klp = lin.klp
    wdt = (lin.pmat.shape[1] + 2) // 3  # DOF spanned by a row of pmat
    c0, c1, c2, c3, c4, c5 = coef[0], coef[1], coef[2], coef[3], coef[4], coef[5]
    # interleaved state (x, v, a) per DOF, padded by klp rows in front
    st = np.zeros((n + wdt - 1, 3))
    st_flat = st.ravel()
    _load_state(st, klp, x, v, a)
    rhs = np.empty(n)
    zbuf = np.zeros(kl + n + ku)
    xl = zbuf[kl : kl + n]
    u_lin = np.empty(m)
    w = np.empty(m)
    g = np.empty(m)
    gt = np.empty(m)
    ue = np.empty(m)
    ve = np.empty(m)
    scratch = (np.empty(m), np.empty(m), np.empty(m), np.empty(m), np.empty(m), np.empty(m))
    ju = np.empty((m, m))
    jv = np.empty((m, m))
    jac = np.empty((m, m))
    loc = np.empty((4, 5))
    cout = np.zeros((nc, N_CONTACT_OUT))
    newflags = np.zeros(nc, dtype=np.int64)
    n_unb = frc.unb_x.shape[0]
    n_probe = rec.probe_pos.shape[0]
    status, last, bad = 0, k1, -1
    for k in range(k0, k1):
        t_new = t_start + (k + 1) * dt
        w_new, wd_new = speed_at(frc.prof_t, frc.prof_w, t_new)
        ang_new = scal[1] + 0.5 * dt * (scal[0] + w_new)
        for i in range(n):
            rhs[i] = frc.f_static[i]
        w2 = w_new * w_new
        for q in range(n_unb):
            phi = ang_new + frc.unb_phase[q]
            cph = np.cos(phi)
            sph = np.sin(phi)
            rhs[frc.unb_x[q]] += frc.unb_me[q] * (w2 * cph + wd_new * sph)
            rhs[frc.unb_y[q]] += frc.unb_me[q] * (w2 * sph - wd_new * cph)
        sres = (w_new - lin.speed_centre) / lin.bin_width if lin.has_residual else 0.0
        linear_predictor(lin, st_flat, sres, rhs, zbuf)  # eq. 27 without g
        # non-linear DOF
        if m > 0:
            if nl.explicit:
                for j in range(m):
                    g[j] = g_nl[j]
            else:
                had_force = False
                for j in range(m):
                    u_lin[j] = xl[nl.pos[j]]
                    had_force = had_force or g_nl[j] != 0.0
                if not had_force and all_gaps_open(nl.kind, nl.par, nl.amap, u_lin):
                    # what newton_contact would find at once: u = u_lin, g = 0, 0 iterations
                    for j in range(m):
                        g[j] = 0.0
                    its, ok = 0, True
                else:
                    for j in range(m):
                        p = klp + nl.pos[j]
                        w[j] = -c1 * st[p, 0] - c4 * st[p, 1] - c5 * st[p, 2]
                    its, ok = newton_contact(
                        nl,
                        lin.s,
                        c1,
                        u_lin,
                        w,
                        w_new,
                        g_nl,
                        g,
                        cout,
                        newflags,
                        scratch,
                        ju,
                        jv,
                        jac,
                        loc,
                    )
                counters[C_NEWTON] += its
                counters[C_NEWTON_MAX] = max(counters[C_NEWTON_MAX], its)
                if not ok:
                    counters[C_NEWTON_FAIL] += 1
            for j in range(m):
                gj = g[j]
                if gj != 0.0:
                    for i in range(n):
                        xl[i] += lin.zt[j, i] * gj
        # eqs. 28-29 and the divergence check
        for i in range(n):
            xi = xl[i]
            r = klp + i
            dx = xi - st[r, 0]
            an = c0 * dx - c2 * st[r, 1] - c3 * st[r, 2]
            vn = c1 * dx - c4 * st[r, 1] - c5 * st[r, 2]
            st[r, 0] = xi
            st[r, 1] = vn
            st[r, 2] = an
            if not abs(xi) < frc.bound[i]:
                bad = i
        scal[0] = w_new
        scal[1] = ang_new
        if bad >= 0:
            status, last = 1, k + 1
            break
        # contact state at the end of the step (outputs; the explicit scheme's next force)
        if m > 0:
            for j in range(m):
                ue[j] = st[klp + nl.pos[j], 0]
                ve[j] = st[klp + nl.pos[j], 1]
            if all_gaps_open(nl.kind, nl.par, nl.amap, ue):
                _clear_contacts(g_nl, cout, newflags)  # what nonlinear_eval would give
            else:
                nonlinear_eval(nl, ue, ve, w_new, gt, ju, jv, cout, newflags, loc)
                for j in range(m):
                    g_nl[j] = gt[j]
        idx = k + 1
        for c in range(nc):
            pw = cout[c, O_FRICTION] * cout[c, O_SLIDE]
            energy[c] += 0.5 * dt * (power[c] + pw)
            power[c] = pw
            if newflags[c] == 1 and flags[c] == 0:
                counters[C_EVENTS] += 1
            flags[c] = newflags[c]
            rec.normal[idx, c] = cout[c, O_NORMAL]
            rec.friction[idx, c] = cout[c, O_FRICTION]
            rec.slide[idx, c] = cout[c, O_SLIDE]
            rec.flag[idx, c] = newflags[c]
            rec.energy[idx, c] = energy[c]
        mp = nl.motor_pos
        rec.torque[idx] = _motor_torque(
            nl.motor_kind, mp, nl.motor_par, st[klp + max(mp, 0), 0], st[klp + max(mp, 0), 1], cout
        )
        rec.angle[idx] = ang_new
        rec.speed[idx] = w_new
        if rec.record_nl:
            for j in range(m):
                rec.nl_force[idx, j] = g_nl[j]
        if idx % rec.record_every == 0:
            r = idx // rec.record_every
            for q in range(n_probe):
                rec.probe_x[r, q] = st[klp + rec.probe_pos[q], 0]
                rec.probe_v[r, q] = st[klp + rec.probe_pos[q], 1]
        if rec.state_every > 0 and idx % rec.state_every == 0:
            r = idx // rec.state_every
            for i in range(n):
                rec.state_x[r, i] = st[klp + i, 0]
                rec.state_v[r, i] = st[klp + i, 1]
    _store_state(st, klp, x, v, a)
    return status, last, bad
