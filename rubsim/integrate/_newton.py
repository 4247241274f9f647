"""Compiled Newton solve of the non-linear forces of one step on the ``m`` non-linear DOF.

With ``Z = K_eff^-1 E`` and ``S = E^T Z`` (``E`` selects the non-linear DOF) the step is
``x = x_lin + Z g(u, v(u))``, ``u = E^T x``, solved by Newton on
``R(u) = u - u_lin - S g(u, c1 u + w) = 0`` (``v`` at the end of the step is affine in ``u``).
"""

from __future__ import annotations

from numba import njit

from ._contact_kernel import nonlinear_eval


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
    nl, t, s, c1, u_lin, w, speed, g_prev, g, cout, flags, scratch, ju, jv, jac, loc
):  # pragma: no cover - compiled
    """Newton on the m non-linear DOF at the step's end time ``t``; returns (iterations,
    converged). ``g`` gets the force.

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
    hit = nonlinear_eval(nl, t, u, vel, speed, g, ju, jv, cout, flags, loc)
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
            hit = nonlinear_eval(nl, t, ut, vel, speed, gt, ju, jv, cout, flags, loc)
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
