"""Time-step advice for contact problems and the Newmark period error.

Newmark's method (average acceleration, beta = 1/4, gamma = 1/2) integrates an undamped
oscillator of frequency ``f`` without amplitude error but with a period elongation: the
apparent frequency is ``f' = atan(pi f dt) / (pi dt)`` (e.g. Hughes, *The Finite Element
Method*, 1987, sec. 9.3; Geradin & Rixen, *Mechanical Vibrations*, 2015, sec. 7.3). For
general constants :func:`newmark_apparent_frequency` takes the phase of the eigenvalues of the
one-step amplification matrix.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .contact import contact_maps
from .laws import law_of
from .specs import ContactSpec


def newmark_amplification(omega_dt: float, beta: float = 0.25, gamma: float = 0.5) -> np.ndarray:
    """One-step map ``(x, dt v)_{n+1} = A (x, dt v)_n`` of Newmark on ``x'' + w^2 x = 0``.

    Parameters
    ----------
    omega_dt : float
        ``w dt``, rad.
    beta, gamma : float
        Newmark constants.
    """
    o2 = omega_dt * omega_dt
    # x1 (1 + b o2) = x0 (1 - (1/2 - b) o2) + dt v0 ;  dt v1 = dt v0 - o2 ((1-g) x0 + g x1)
    row_x = np.array([1.0 - (0.5 - beta) * o2, 1.0]) / (1.0 + beta * o2)
    row_v = np.array([-o2 * (1.0 - gamma), 1.0]) - o2 * gamma * row_x
    return np.vstack([row_x, row_v])


def newmark_apparent_frequency(
    frequency: float, dt: float, beta: float = 0.25, gamma: float = 0.5
) -> float:
    """Frequency (Hz) with which Newmark reproduces an undamped oscillation of ``frequency``.

    For average acceleration this is ``atan(pi f dt) / (pi dt)``.

    Parameters
    ----------
    frequency : float
        Hz.
    dt : float
        s.
    beta, gamma : float
    """
    lam = np.linalg.eigvals(newmark_amplification(2 * np.pi * frequency * dt, beta, gamma))
    return float(np.abs(np.angle(lam)).max() / (2 * np.pi * dt))


@dataclass(frozen=True)
class TimeStepAdvice:
    """How well a time step resolves a contact.

    Attributes
    ----------
    effective_mass : float
        ``m_eff = 1 / lambda_max(A^T M^-1 A)`` at the contact (relative rotor-housing motion
        in the contact plane, or along ``n`` for a point contact), kg.
    contact_frequency : float
        ``sqrt(k_c / m_eff) / (2 pi)``, Hz, with ``k_c`` the law's linear stiffness
        (:attr:`rubsim.integrate.laws.ContactLaw.linear_stiffness`; 0 for a law without
        one, such as Hertz's, whose stiffness grows with the penetration).
    local_stiffness : float
        Static stiffness of the structure at the contact, ``1 / (a^T K^-1 a)`` (0 if ``K`` is
        singular there), N/m.
    coupled_frequency : float
        ``sqrt((k_c + local_stiffness) / m_eff) / (2 pi)``, Hz (the Jeffcott value
        ``sqrt((k + k_c)/m)``); used for the checks.
    dt : float
        s.
    steps_per_period : float
        ``1 / (coupled_frequency dt)``.
    omega_dt : float
        ``2 pi coupled_frequency dt`` (explicit contact is unstable above about 2).
    apparent_frequency : float
        Newmark's apparent frequency of that mode, Hz.
    period_error : float
        ``coupled_frequency / apparent_frequency - 1`` (relative period elongation).
    resolved : bool
        At least 10 steps per period.
    """

    effective_mass: float
    contact_frequency: float
    local_stiffness: float
    coupled_frequency: float
    dt: float
    steps_per_period: float
    omega_dt: float
    apparent_frequency: float
    period_error: float
    resolved: bool


def _contact_directions(contact: ContactSpec, n: int) -> np.ndarray:
    dofs = contact.dofs
    local = {d: i for i, d in enumerate(dofs)}
    amap, _b, _g = contact_maps(contact, local, len(dofs))
    a = np.zeros((n, 2))
    a[dofs, :] = amap.T
    if contact.kind == "point":
        nvec = np.array([np.cos(contact.direction), np.sin(contact.direction)])
        a = (a @ nvec)[:, None]
    return a


def time_step_advice(
    M: sp.sparray,
    K: sp.sparray | None,
    contact: ContactSpec,
    dt: float,
    beta: float = 0.25,
    gamma: float = 0.5,
    warn: bool = True,
) -> TimeStepAdvice:
    """Contact frequency and how well ``dt`` resolves it.

    Parameters
    ----------
    M : sparse array
        Mass matrix (kg, kg m^2), global ordering.
    K : sparse array or None
        Stiffness matrix (N/m, ...), for the structure's own stiffness at the contact.
    contact : ContactSpec
    dt : float
        Time step, s.
    beta, gamma : float
        Newmark constants.
    warn : bool
        Issue a ``UserWarning`` when fewer than 10 steps resolve the contact period.
    """
    n = M.shape[0]
    a = _contact_directions(contact, n)
    minv_a = spla.splu(sp.csc_matrix(M)).solve(a)
    m_eff = 1.0 / float(np.linalg.eigvalsh(0.5 * (a.T @ minv_a + (a.T @ minv_a).T)).max())
    k_loc = 0.0
    if K is not None:
        try:
            kinv_a = spla.splu(sp.csc_matrix(K)).solve(a)
            lam = np.linalg.eigvals(a.T @ kinv_a).real
            if np.all(np.isfinite(lam)) and lam.max() > 0:
                k_loc = 1.0 / float(lam.max())
        except RuntimeError:
            k_loc = 0.0
    k_c = law_of(contact.law).linear_stiffness(contact.law_row())
    k_c = 0.0 if k_c is None else k_c  # a law stiffening with the penetration: no one value
    f_c = np.sqrt(k_c / m_eff) / (2 * np.pi)
    f_cpl = np.sqrt((k_c + k_loc) / m_eff) / (2 * np.pi)
    f_app = newmark_apparent_frequency(f_cpl, dt, beta, gamma) if f_cpl > 0 else 0.0
    spp = 1.0 / (f_cpl * dt) if f_cpl > 0 else np.inf
    adv = TimeStepAdvice(
        m_eff,
        float(f_c),
        k_loc,
        float(f_cpl),
        float(dt),
        float(spp),
        float(2 * np.pi * f_cpl * dt),
        f_app,
        float(f_cpl / f_app - 1.0) if f_app > 0 else 0.0,
        bool(spp >= 10),
    )
    if warn and not adv.resolved:
        warnings.warn(
            f"dt = {dt:.3g} s resolves the contact mode ({f_cpl:.4g} Hz) with only {spp:.3g} "
            f"steps per period (period error {100 * adv.period_error:.2g} %); use dt <= "
            f"{1.0 / (10 * f_cpl):.3g} s for 10 steps",
            stacklevel=2,
        )
    return adv
