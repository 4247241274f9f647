"""Newmark time integration of a rotor with few non-linear (contact, motor) DOF.

Contract (what the caller provides, what this module does)
----------------------------------------------------------
The caller gives the linear system ``M q'' + C q' + K q = f`` as ``scipy.sparse`` arrays in
any DOF order (``C`` already holds ``Omega G``, bearing damping, ...; the matrices need not be
symmetric), or a callable ``matrices_at(speed) -> (M, C, K)`` for speed-dependent runs, plus
the forcing (:class:`~rubsim.integrate.specs.Unbalance`, a constant ``f_static``), the
contacts (:class:`~rubsim.integrate.specs.ContactSpec`) and the drive
(:class:`~rubsim.integrate.specs.MotorSpec`).

This module

* permutes the DOF once (reverse Cuthill-McKee) to a small bandwidth;
* factorises ``K_eff = M/(beta dt^2) + gamma/(beta dt) C + K`` (seed paper eq. 27, its
  ``a_bar = beta``, ``b_bar = gamma``) in band storage once per speed bin and precomputes
  ``Z = K_eff^-1 E`` for the ``m`` non-linear DOF;
* runs the whole step loop in one compiled call per bin (:mod:`._kernels`), solving the
  non-linear forces implicitly by Newton on the ``m`` DOF (``scheme="implicit"``) or, as the
  paper does, from the state at the start of the step (``scheme="explicit"``);
* keeps counters (``steps``, ``newton_iterations``, ``factorisations``, ``assemblies``,
  ``contact_events``) in the returned :class:`NewmarkResult`.

Speed bins
----------
With a speed profile and ``matrices_at``, speeds are cut into bins of width ``w``; the
matrices are assembled at the bin edges (each edge once) and taken linear in speed inside a
bin, ``A(Omega) = A_c + s (A_hi - A_lo)``, ``s = (Omega - Omega_c)/w``. This is exact for the
gyroscopic term ``Omega G`` and second-order accurate for smooth bearing coefficients.
``K_eff`` is factorised with the centre matrices ``A_c``; the remainder
``-s (dM a + dC v + dK x)`` is applied as a force from the state at the start of the step (a
lag of one step on a perturbation of relative size ``w/Omega``; it vanishes at constant
speed). One factorisation per bin visited.
"""

from __future__ import annotations

import math
import warnings
from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import _kernels as kern
from .banded import band_lu, band_lu_rows, bandwidth_permutation, bandwidths, permute
from .contact import contact_maps, contact_parameters
from .specs import (
    CONTACT_KIND_CODES,
    MOTOR_KIND_CODES,
    ContactSpec,
    MotorSpec,
    SpeedProfile,
    Unbalance,
)

Matrices = tuple[sp.sparray, sp.sparray, sp.sparray]
MatricesAt = Callable[[float], Matrices]
_EMPTY_I = np.zeros(0, dtype=np.int64)
_EMPTY_F = np.zeros(0, dtype=np.float64)


class SimulationDiverged(RuntimeError):
    """The state became non-finite or a DOF left its bound.

    Attributes
    ----------
    time : float
        s.
    step : int
        Step index within the run (1 = first step).
    dof : int
        Global index of the offending DOF.
    dof_name : str
    cause : str
        Likely cause.
    """

    def __init__(
        self, time: float, step: int, dof: int, dof_name: str, value: float, cause: str
    ) -> None:
        self.time, self.step, self.dof, self.dof_name, self.cause = (
            time,
            step,
            dof,
            dof_name,
            cause,
        )
        super().__init__(
            f"simulation diverged at t = {time:.6g} s (step {step}): DOF {dof} ({dof_name}) = "
            f"{value:.4g}; likely cause: {cause}"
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
    factorisations, assemblies, contact_events, speed_bins_used : int
    dt, beta, gamma : float
    scheme : str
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
    factorisations: int
    assemblies: int
    contact_events: int
    speed_bins_used: int
    dt: float
    beta: float
    gamma: float
    scheme: str


def _as_profile(speed: float | SpeedProfile | tuple[np.ndarray, np.ndarray]) -> SpeedProfile:
    if isinstance(speed, SpeedProfile):
        return speed
    if isinstance(speed, tuple):
        return SpeedProfile(np.asarray(speed[0]), np.asarray(speed[1]))
    return SpeedProfile.constant(float(speed))


def _band_columns(width: int) -> int:
    """Columns of a row-wise factor of band ``width`` for the kernel (zero padded): at least
    3, and ``_kernels.FIXED_BAND`` (the fixed-length compiled case) when it fits."""
    return kern.FIXED_BAND if width <= kern.FIXED_BAND else max(3, width)


def _rhs_operators(
    mc: tuple[sp.csr_array, sp.csr_array], resid: tuple[sp.csr_array, ...], coef: np.ndarray
) -> tuple[int, np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Operators on the interleaved state (x, v, a): see ``_kernels.LinearOps``.

    Returns ``klp``, the dense band ``pmat`` of ``(c0 M + c1 C, c2 M + c4 C, c3 M + c5 C)``
    and the residual ``(dK, dC, dM)`` as CSR whose columns index the padded flat state
    (``3 (klp + j) + component``; it is usually very sparse, e.g. only ``dOmega G``).
    """
    mm, cc = mc
    bws = [bandwidths(a) for a in (mm, cc)]
    kl = max(b[0] for b in bws)
    ku = max(b[1] for b in bws)
    width = kl + ku + 1
    n = mm.shape[0]
    c0, c1, c2, c3, c4, c5 = coef
    # zero columns up to a multiple of 16: the kernel's vectorised row dot products then
    # need no scalar remainder loop
    pmat = np.zeros((n, -(-3 * width // 16) * 16))
    for mat, weights in ((mm, (c0, c2, c3)), (cc, (c1, c4, c5))):
        coo = sp.coo_array(mat)
        coo.sum_duplicates()  # unique (row, col): plain fancy-index accumulation is safe
        col = 3 * (coo.col.astype(np.int64) - coo.row + kl)
        for comp, wgt in enumerate(weights):
            pmat[coo.row, col + comp] += wgt * coo.data
    rows, cols, vals = [], [], []
    for comp, mat in enumerate(resid):  # (dK, dC, dM) on (x, v, a)
        coo = sp.coo_array(mat)
        rows.append(coo.row)
        cols.append(3 * (coo.col.astype(np.int64) + kl) + comp)
        vals.append(coo.data)
    q = sp.csr_array(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(n, 3 * (n + width)),
    )
    q.sort_indices()
    q_parts = (
        np.ascontiguousarray(q.indptr, dtype=np.int64),
        np.ascontiguousarray(q.indices, dtype=np.int64),
        np.ascontiguousarray(q.data, dtype=np.float64),
    )
    return kl, pmat, q_parts


class NewmarkIntegrator:
    """Set up once, then :meth:`run` (and continue) as often as needed.

    After set-up, ``perm`` is the DOF permutation (``x_banded = x[perm]``), ``pivoted`` tells
    whether the last factorisation needed row exchanges (then the LAPACK-order solve is used),
    ``hold_stiffness`` the drive spring of ``MotorSpec("none")``, and ``factorisations`` /
    ``assemblies`` count the work done so far.

    Parameters
    ----------
    matrices : (M, C, K) or callable
        Sparse n x n arrays (kg, N s/m, N/m and rotational counterparts), or
        ``matrices_at(speed_rad_s) -> (M, C, K)``.
    dt : float
        Time step, s.
    speed : float, SpeedProfile or (times, speeds)
        Nominal speed, rad/s (constant or tabulated, linear interpolation).
    f_static : numpy.ndarray, optional
        Constant force (weight, ...), N and N m.
    unbalances : sequence of Unbalance
    contacts : sequence of ContactSpec
    motor : MotorSpec, optional
        None applies no motor torque and adds no spring (only valid when the torsion is
        restrained otherwise or there is no friction torque on a free torsional mode).
    beta, gamma : float
        Newmark constants (paper's ``a_bar``, ``b_bar``); default average acceleration.
    scheme : {"implicit", "explicit"}
        Non-linear forces by Newton at the end of the step, or from the start state (paper).
    speed_bin_width : float, optional
        Bin width, rad/s. Default 1 % of the largest speed of the profile (bins of 0.25 %
        and 1 % differ by 5e-5 of the response on a 1500 -> 700 rpm coast-down of modarot).
    speed_bins : int, optional
        Alternatively, the number of bins spanning the profile's speed range.
    newton_tol : float
        Relative tolerance on the Newton residual (scaled by the clearance and |u|).
    newton_max_iter : int
    divergence_bound : float or numpy.ndarray, optional
        Bound on |x_i| (m, rad), scalar or per global DOF; non-finite values always stop.
    dof_names : sequence of str, optional
        Names used in :class:`SimulationDiverged` messages.
    max_cached_edges : int
        Speed-bin edge matrices kept in memory (the farthest from the current bin is dropped
        first). Each edge is assembled once per pass; the top edge is also assembled up front
        (with the bottom one it fixes the DOF permutation), so a long monotonic run-up costs
        ``bins + 2`` assemblies.
    """

    def __init__(
        self,
        matrices: Matrices | MatricesAt,
        *,
        dt: float,
        speed: float | SpeedProfile | tuple[np.ndarray, np.ndarray],
        f_static: np.ndarray | None = None,
        unbalances: Sequence[Unbalance] = (),
        contacts: Sequence[ContactSpec] = (),
        motor: MotorSpec | None = None,
        beta: float = 0.25,
        gamma: float = 0.5,
        scheme: Literal["implicit", "explicit"] = "implicit",
        speed_bin_width: float | None = None,
        speed_bins: int | None = None,
        newton_tol: float = 1e-10,
        newton_max_iter: int = 30,
        divergence_bound: float | np.ndarray | None = None,
        dof_names: Sequence[str] | None = None,
        max_cached_edges: int = 4,
    ) -> None:
        if dt <= 0:
            raise ValueError("dt must be > 0")
        if scheme not in ("implicit", "explicit"):
            raise ValueError("scheme must be 'implicit' or 'explicit'")
        self.dt, self.beta, self.gamma, self.scheme = float(dt), float(beta), float(gamma), scheme
        self.coef = kern.newmark_coefficients(self.dt, self.beta, self.gamma)
        self.profile = _as_profile(speed)
        self.contacts = list(contacts)
        self.unbalances = list(unbalances)
        self.motor = motor
        self.dof_names = list(dof_names) if dof_names is not None else None
        self.newton_tol, self.newton_max_iter = float(newton_tol), int(newton_max_iter)
        self._max_cached = max(2, int(max_cached_edges))
        self.assemblies = 0  # cumulative; each result reports those since the previous run
        self.factorisations = 0
        self._reported = (0, 0)
        self._matrices_at = matrices if callable(matrices) else None
        self._fixed = None if callable(matrices) else tuple(sp.csr_array(a) for a in matrices)
        self.speed_dependent = self._matrices_at is not None and not self.profile.is_constant
        self._setup_bins(speed_bin_width, speed_bins)
        raw = self._raw_for_perm()
        self.n = raw[0].shape[0]
        for a in raw:
            if a.shape != (self.n, self.n):
                raise ValueError("M, C, K must all be n x n")
        self._setup_motor(raw[2])
        self.perm = bandwidth_permutation(*raw)
        self.iperm = np.empty_like(self.perm)
        self.iperm[self.perm] = np.arange(self.n)
        self._edges: OrderedDict[int, Matrices] = OrderedDict()
        for e, mats in self._pending_edges.items():
            self._edges[e] = self._finish(mats)
        del self._pending_edges
        fs = np.zeros(self.n) if f_static is None else np.asarray(f_static, dtype=np.float64)
        if fs.shape != (self.n,):
            raise ValueError("f_static must have length n")
        self.f_static = fs
        bound = np.inf if divergence_bound is None else divergence_bound
        self.bound = np.ascontiguousarray(
            np.broadcast_to(np.asarray(bound, dtype=np.float64), (self.n,))[self.perm]
        )
        self._setup_nonlinear()
        if motor is None and any(
            c.rotor_dofs[2] is not None and c.friction > 0 for c in self.contacts
        ):
            warnings.warn(
                "friction torque acts on the rotor torsion but no MotorSpec is given: the "
                "rigid-body torsional mode is free and will drift (use 'balance', 'pi' or "
                "'none' to hold the drive)",
                stacklevel=2,
            )
        self._lin_key: int | None = None
        self.pivoted = False
        self._lin: kern.LinearOps | None = None

    # ----------------------------------------------------------------- set-up helpers
    def _setup_bins(self, width: float | None, nbins: int | None) -> None:
        w = self.profile.speeds
        self.w_min, w_max = float(w.min()), float(w.max())
        if not self.speed_dependent:
            self.bin_width, self.n_bins = 0.0, 1
            return
        if width is None:
            width = (
                (w_max - self.w_min) / nbins
                if nbins is not None
                else 0.01 * max(abs(w_max), abs(self.w_min))
            )
        if width <= 0:
            raise ValueError("speed bin width must be > 0")
        self.bin_width = float(width)
        self.n_bins = max(1, math.ceil((w_max - self.w_min) / self.bin_width - 1e-9))

    def _call_matrices(self, speed: float) -> Matrices:
        self.assemblies += 1
        mats = self._matrices_at(speed)  # type: ignore[misc]
        return tuple(sp.csr_array(a, dtype=np.float64) for a in mats)  # type: ignore[return-value]

    def _raw_for_perm(self) -> list[sp.csr_array]:
        """Raw matrices whose union pattern fixes the permutation (first and last edges)."""
        self._pending_edges: dict[int, Matrices] = {}
        if self._fixed is not None:
            self._pending_edges[0] = self._fixed
            return list(self._fixed)
        if not self.speed_dependent:
            self._pending_edges[0] = self._call_matrices(float(self.profile.speeds[0]))
            return list(self._pending_edges[0])
        lo = self._call_matrices(self.w_min)
        hi = self._call_matrices(self.w_min + self.n_bins * self.bin_width)
        self._pending_edges[0], self._pending_edges[self.n_bins] = lo, hi
        return list(lo) + list(hi)

    def _setup_motor(self, k_any: sp.csr_array) -> None:
        """Linear drive terms: hold spring ("none") or PI (damper kp, spring ki)."""
        self._extra_c = 0.0
        self._extra_k = 0.0
        self.hold_stiffness = 0.0
        mot = self.motor
        if mot is None:
            return
        d = int(mot.dof)
        if mot.kind == "none":
            k_hold = mot.hold_stiffness
            if k_hold is None:
                kd = abs(float(k_any[d, d]))
                k_hold = 1e3 * (kd if kd > 0 else float(np.abs(k_any.diagonal()).max()))
            self.hold_stiffness = float(k_hold)
            self._extra_k = self.hold_stiffness
        elif mot.kind == "pi":
            self._extra_c, self._extra_k = float(mot.kp), float(mot.ki)

    def _finish(self, mats: Matrices) -> Matrices:
        """Add the drive terms and permute."""
        m_, c_, k_ = mats
        if self.motor is not None and (self._extra_c or self._extra_k):
            d = int(self.motor.dof)
            unit = sp.csr_array(([1.0], ([d], [d])), shape=(self.n, self.n))
            c_ = c_ + self._extra_c * unit
            k_ = k_ + self._extra_k * unit
        return permute(m_, self.perm), permute(c_, self.perm), permute(k_, self.perm)

    def _setup_nonlinear(self) -> None:
        dofs: list[int] = []
        for c in self.contacts:
            dofs += [d for d in c.dofs if d not in dofs]
        mot = self.motor
        balance = mot is not None and mot.kind == "balance"
        if balance and self.contacts and int(mot.dof) not in dofs:  # type: ignore[union-attr]
            dofs.append(int(mot.dof))  # type: ignore[union-attr]
        self.nl_dofs = np.asarray(dofs, dtype=np.int64)
        m, nc = len(dofs), len(self.contacts)
        local = {d: i for i, d in enumerate(dofs)}
        amap, bmap, gmap = np.zeros((nc, 2, m)), np.zeros((nc, 3, m)), np.zeros((nc, m, 3))
        par = np.zeros((nc, kern.N_CONTACT_PARAMS))
        motor_local = local[int(mot.dof)] if balance and self.contacts else -1  # type: ignore
        for i, c in enumerate(self.contacts):
            amap[i], bmap[i], gmap[i] = contact_maps(c, local, m, motor_local)
            par[i] = contact_parameters(c)
        kinds = np.asarray([CONTACT_KIND_CODES[c.kind] for c in self.contacts], dtype=np.int64)
        tol_scale = max([abs(c.clearance) for c in self.contacts] + [1e-6])
        motor_kind = MOTOR_KIND_CODES[mot.kind] if mot is not None else 0
        motor_pos = int(self.iperm[int(mot.dof)]) if mot is not None else -1
        self._motor_par = np.array(
            [
                self._extra_c if motor_kind == 2 else 0.0,
                self._extra_k if motor_kind == 2 else 0.0,
                0.0,
                self.hold_stiffness,
            ]
        )
        self.nl = kern.NonlinearOps(
            np.ascontiguousarray(self.iperm[self.nl_dofs], dtype=np.int64),
            kinds,
            par,
            amap,
            bmap,
            gmap,
            np.int64(motor_kind),
            np.int64(motor_pos),
            self._motor_par,
            self.scheme == "explicit",
            np.int64(self.newton_max_iter),
            float(self.newton_tol),
            float(tol_scale),
        )

    # ----------------------------------------------------------------- speed bins
    def bin_of(self, speed: np.ndarray | float) -> np.ndarray:
        """Speed-bin index of each speed (0 when the matrices do not depend on speed)."""
        w = np.atleast_1d(np.asarray(speed, dtype=np.float64))
        if not self.speed_dependent:
            return np.zeros(w.shape, dtype=np.int64)
        b = np.floor((w - self.w_min) / self.bin_width).astype(np.int64)
        return np.clip(b, 0, self.n_bins - 1)

    def _edge(self, e: int) -> Matrices:
        if e in self._edges:
            self._edges.move_to_end(e)
            return self._edges[e]
        mats = self._finish(self._call_matrices(self.w_min + e * self.bin_width))
        self._edges[e] = mats
        while len(self._edges) > self._max_cached:  # drop the edge farthest from this one
            far = max(self._edges, key=lambda key: abs(key - e))
            del self._edges[far]
        return mats

    def _bin_matrices(self, b: int) -> tuple[Matrices, Matrices, float]:
        """Centre matrices, (hi - lo) differences and centre speed of bin ``b``."""
        if not self.speed_dependent:
            mats = self._edge(0)
            zero = sp.csr_array((self.n, self.n))
            return mats, (zero, zero, zero), float(self.profile.speeds[0])
        lo, hi = self._edge(b), self._edge(b + 1)
        centre = tuple(sp.csr_array(0.5 * (p + q)) for p, q in zip(lo, hi, strict=True))
        diff = []
        for p, q in zip(lo, hi, strict=True):
            dd = sp.csr_array(q - p)
            dd.eliminate_zeros()
            dd.sort_indices()
            diff.append(dd)
        return centre, tuple(diff), self.w_min + (b + 0.5) * self.bin_width  # type: ignore

    def matrices_at_speed(self, speed: float) -> Matrices:
        """The (permuted) matrices the integrator uses at ``speed`` (bin interpolation)."""
        b = int(self.bin_of(speed)[0])
        (mc, cc, kc), (dm, dc, dk), wc = self._bin_matrices(b)
        if not self.speed_dependent:
            return mc, cc, kc
        s = (speed - wc) / self.bin_width
        return mc + s * dm, cc + s * dc, kc + s * dk

    def _linear_ops(self, b: int) -> kern.LinearOps:
        if self._lin_key == b and self._lin is not None:
            return self._lin
        (mc, cc, kc), (dm, dc, dk), wc = self._bin_matrices(b)
        c0, c1 = self.coef[0], self.coef[1]
        keff = sp.csr_array(c0 * mc + c1 * cc + kc)
        rows = band_lu_rows(keff)
        if rows is not None:  # usual case: no pivoting needed, row-wise solves
            pivoted, invd = False, rows.invd
            lrow = np.zeros((self.n, _band_columns(rows.lrow.shape[1])))
            lrow[:, lrow.shape[1] - rows.lrow.shape[1] :] = rows.lrow
            urow = np.zeros((self.n, _band_columns(rows.urow.shape[1])))
            urow[:, : rows.urow.shape[1]] = rows.urow
            lu_t, ipiv, kl, kv = np.zeros((0, 1)), _EMPTY_I, 0, 0
            solver = rows
        else:
            lu = band_lu(keff)
            pivoted, invd = True, _EMPTY_F
            lrow, urow = np.zeros((self.n, 3)), np.zeros((self.n, 3))
            lu_t, ipiv, kl, kv = lu.lu_t, lu.ipiv, lu.kl, lu.kv
            solver = lu
        self.factorisations += 1
        self.pivoted = pivoted
        m = self.nl_dofs.size
        e = np.zeros((self.n, m))
        pos = self.nl.pos
        e[pos, np.arange(m)] = 1.0
        z = solver.solve(e)
        zt = np.ascontiguousarray(z.T)
        s_mat = np.ascontiguousarray(z[pos, :])
        has_res = self.speed_dependent and (dm.nnz + dc.nnz + dk.nnz) > 0
        klp, pmat, q_parts = _rhs_operators((mc, cc), (dk, dc, dm), self.coef)
        self._lin = kern.LinearOps(
            pivoted,
            lu_t,
            ipiv,
            np.int64(kl),
            np.int64(kv),
            lrow,
            urow,
            invd,
            np.int64(klp),
            pmat,
            *q_parts,
            float(wc),
            float(self.bin_width if self.speed_dependent else 1.0),
            bool(has_res),
            zt,
            s_mat,
        )
        self._lin_key = b
        return self._lin

    # ----------------------------------------------------------------- forces
    def _eval_nl(
        self, xp: np.ndarray, vp: np.ndarray, speed: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        m, nc = self.nl_dofs.size, len(self.contacts)
        g = np.zeros(m)
        dummy = np.zeros((m, m))
        cout = np.zeros((nc, kern.N_CONTACT_OUT))
        flags = np.zeros(nc, dtype=np.int64)
        if m:
            pos = self.nl.pos
            kern.nonlinear_eval(
                self.nl,
                np.ascontiguousarray(xp[pos]),
                np.ascontiguousarray(vp[pos]),
                float(speed),
                g,
                dummy,
                dummy.copy(),
                cout,
                flags,
                np.zeros((4, 5)),
            )
        return g, cout, flags

    def _forcing(self, state: NewmarkState) -> kern.Forcing:
        fs = self.f_static.copy()
        mot = self.motor
        if mot is not None and mot.kind == "pi":
            # T = kp e + ki I, e = -theta', I = I0 + theta0 - theta: constant part ki (I0 + theta0)
            torque0 = mot.ki * (state.integrator + state.x[mot.dof])
            fs[mot.dof] += torque0
            self._motor_par[2] = torque0
        ub = self.unbalances
        return kern.Forcing(
            np.ascontiguousarray(fs[self.perm]),
            np.asarray([self.iperm[u.dof_x] for u in ub], dtype=np.int64),
            np.asarray([self.iperm[u.dof_y] for u in ub], dtype=np.int64),
            np.asarray([u.me for u in ub], dtype=np.float64),
            np.asarray([u.phase for u in ub], dtype=np.float64),
            self.profile.times,
            self.profile.speeds,
            self.bound,
        )

    def initial_state(
        self,
        x0: np.ndarray | None = None,
        v0: np.ndarray | None = None,
        t0: float = 0.0,
        angle0: float = 0.0,
    ) -> NewmarkState:
        """Start state with ``a0`` from eq. 26 (contact and motor forces of ``x0, v0``).

        Parameters
        ----------
        x0, v0 : numpy.ndarray, optional
            Global displacements (m, rad) and velocities; zero if omitted.
        t0 : float
            Start time, s.
        angle0 : float
            Nominal shaft angle at ``t0``, rad.
        """
        n = self.n
        x = np.zeros(n) if x0 is None else np.asarray(x0, dtype=np.float64).copy()
        v = np.zeros(n) if v0 is None else np.asarray(v0, dtype=np.float64).copy()
        w0, wd0 = kern.speed_at(self.profile.times, self.profile.speeds, float(t0))
        integ = self.motor.integrator if self.motor is not None else 0.0
        probe = NewmarkState(x, v, np.zeros(n), float(t0), float(angle0), float(w0), integ)
        frc = self._forcing(probe)
        xp, vp = x[self.perm], v[self.perm]
        f = frc.f_static.copy()
        for q in range(frc.unb_x.size):
            phi = angle0 + frc.unb_phase[q]
            f[frc.unb_x[q]] += frc.unb_me[q] * (w0**2 * np.cos(phi) + wd0 * np.sin(phi))
            f[frc.unb_y[q]] += frc.unb_me[q] * (w0**2 * np.sin(phi) - wd0 * np.cos(phi))
        g, cout, flags = self._eval_nl(xp, vp, w0)
        f[self.nl.pos] += g
        mm, cc, kk = self.matrices_at_speed(w0)
        rhs = f - cc @ vp - kk @ xp
        try:
            ap = spla.splu(sp.csc_matrix(mm)).solve(rhs)
        except RuntimeError as err:  # singular M
            raise ValueError(
                "M is singular: eq. 26 cannot give a0 (pass initial_state with a)"
            ) from err
        a = np.empty(n)
        a[self.perm] = ap
        power = cout[:, kern.O_FRICTION] * cout[:, kern.O_SLIDE]
        integ = self.motor.integrator if self.motor is not None else 0.0
        return NewmarkState(
            x,
            v,
            a,
            float(t0),
            float(angle0),
            float(w0),
            float(integ),
            np.zeros(len(self.contacts)),
            power,
            flags,
        )

    # ----------------------------------------------------------------- running
    def _records(
        self,
        n_steps: int,
        probe_dofs: np.ndarray,
        record_every: int,
        state_every: int,
        record_nl: bool,
    ) -> kern.Records:
        """Zeroed output arrays of a run (per-step arrays have ``n_steps + 1`` rows)."""
        n, m, nc = self.n, self.nl_dofs.size, len(self.contacts)
        n_rec = n_steps // record_every + 1
        n_st = n_steps // state_every + 1 if state_every > 0 else 0
        per_step = (n_steps + 1, nc)
        return kern.Records(
            np.ascontiguousarray(self.iperm[probe_dofs], dtype=np.int64),
            np.int64(record_every),
            np.int64(state_every),
            bool(record_nl),
            np.zeros((n_rec, probe_dofs.size)),
            np.zeros((n_rec, probe_dofs.size)),
            np.zeros(per_step),
            np.zeros(per_step),
            np.zeros(per_step),
            np.zeros(per_step, dtype=np.int64),
            np.zeros(n_steps + 1),
            np.zeros(per_step),
            np.zeros(n_steps + 1),
            np.zeros(n_steps + 1),
            np.zeros((n_steps + 1 if record_nl else 0, m)),
            np.zeros((n_st, n)),
            np.zeros((n_st, n)),
        )

    def _record_start(
        self,
        rec: kern.Records,
        state: NewmarkState,
        xp: np.ndarray,
        vp: np.ndarray,
        g_nl: np.ndarray,
        cout0: np.ndarray,
        flags0: np.ndarray,
        energy: np.ndarray,
    ) -> None:
        """Record index 0: the start state."""
        rec.normal[0] = cout0[:, kern.O_NORMAL]
        rec.friction[0] = cout0[:, kern.O_FRICTION]
        rec.slide[0] = cout0[:, kern.O_SLIDE]
        rec.flag[0] = flags0
        rec.energy[0] = energy
        dpos = max(int(self.nl.motor_pos), 0)
        rec.torque[0] = kern.motor_torque(self.nl, float(xp[dpos]), float(vp[dpos]), cout0)
        rec.angle[0], rec.speed[0] = state.angle, state.speed
        if rec.record_nl:
            rec.nl_force[0] = g_nl
        rec.probe_x[0], rec.probe_v[0] = xp[rec.probe_pos], vp[rec.probe_pos]
        if rec.state_x.shape[0]:
            rec.state_x[0], rec.state_v[0] = xp, vp

    def _bin_runs(self, t0: float, n_steps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Consecutive step ranges ``[start, stop)`` sharing a speed bin, and their bins (the
        bin of a step is that of its end speed)."""
        if n_steps == 0:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty, empty
        if not self.speed_dependent:
            return np.array([0]), np.array([n_steps]), np.zeros(1, dtype=np.int64)
        bins = self.bin_of(self.profile(t0 + self.dt * np.arange(1, n_steps + 1)))
        cuts = np.flatnonzero(np.diff(bins)) + 1
        starts = np.concatenate([[0], cuts]).astype(np.int64)
        stops = np.concatenate([cuts, [n_steps]]).astype(np.int64)
        return starts, stops, bins[starts]

    def run(
        self,
        n_steps: int,
        state: NewmarkState,
        *,
        probes: Sequence[int] = (),
        record_every: int = 1,
        state_every: int = 0,
        record_nl_forces: bool = False,
    ) -> NewmarkResult:
        """Advance ``n_steps`` steps from ``state``.

        Parameters
        ----------
        n_steps : int
        state : NewmarkState
            From :meth:`initial_state` or a previous result's ``final_state``.
        probes : sequence of int
            Global DOF indices recorded every ``record_every`` steps.
        record_every : int
        state_every : int
            Record the full state every so many steps (0: never).
        record_nl_forces : bool
            Record the generalised non-linear force on ``nl_dofs`` every step.
        """
        n, nc, dt = self.n, len(self.contacts), self.dt
        record_every = max(1, int(record_every))
        fact0, asm0 = self._reported
        frc = self._forcing(state)
        xp = np.ascontiguousarray(state.x[self.perm], dtype=np.float64)
        vp = np.ascontiguousarray(state.v[self.perm], dtype=np.float64)
        ap = np.ascontiguousarray(state.a[self.perm], dtype=np.float64)
        scal = np.array([state.speed, state.angle])
        g_nl, cout0, flags0 = self._eval_nl(xp, vp, state.speed)
        energy = (
            np.array(state.friction_energy, dtype=np.float64)
            if np.size(state.friction_energy) == nc
            else np.zeros(nc)
        )
        power = cout0[:, kern.O_FRICTION] * cout0[:, kern.O_SLIDE]
        flags = flags0.copy()
        probe_dofs = np.asarray(probes, dtype=np.int64)
        n_rec = n_steps // record_every + 1
        n_st = n_steps // state_every + 1 if state_every > 0 else 0
        rec = self._records(n_steps, probe_dofs, record_every, state_every, record_nl_forces)
        self._record_start(rec, state, xp, vp, g_nl, cout0, flags0, energy)
        starts, stops, run_bins = self._bin_runs(state.time, n_steps)
        counters = np.zeros(kern.N_COUNTERS, dtype=np.int64)
        for k0, k1, b in zip(starts, stops, run_bins, strict=True):
            lin = self._linear_ops(int(b))
            status, step, pos = kern.newmark_run(
                lin,
                self.nl,
                frc,
                rec,
                self.coef,
                dt,
                float(state.time),
                np.int64(k0),
                np.int64(k1),
                xp,
                vp,
                ap,
                scal,
                g_nl,
                energy,
                flags,
                power,
                counters,
            )
            if status != 0:
                self._raise_diverged(int(step), int(pos), xp, state.time, counters)
        self._reported = (self.factorisations, self.assemblies)
        x, v, a = np.empty(n), np.empty(n), np.empty(n)
        x[self.perm], v[self.perm], a[self.perm] = xp, vp, ap
        integ = state.integrator
        if self.motor is not None and self.motor.kind == "pi":
            integ = state.integrator + state.x[self.motor.dof] - x[self.motor.dof]
        t_final = state.time + n_steps * dt
        final = NewmarkState(
            x,
            v,
            a,
            float(t_final),
            float(scal[1]),
            float(scal[0]),
            float(integ),
            energy.copy(),
            power.copy(),
            flags.copy(),
        )
        state_x, state_v = np.empty_like(rec.state_x), np.empty_like(rec.state_v)
        state_x[:, self.perm], state_v[:, self.perm] = rec.state_x, rec.state_v
        steps_idx = np.arange(n_steps + 1)
        return NewmarkResult(
            time=state.time + dt * steps_idx,
            speed=rec.speed,
            angle=rec.angle,
            normal_force=rec.normal,
            friction_force=rec.friction,
            slide_velocity=rec.slide,
            friction_energy=rec.energy,
            in_contact=rec.flag.astype(bool),
            motor_torque=rec.torque,
            probe_dofs=probe_dofs,
            probe_time=state.time + dt * record_every * np.arange(n_rec),
            probe_x=rec.probe_x,
            probe_v=rec.probe_v,
            state_time=(state.time + dt * state_every * np.arange(n_st)),
            state_x=state_x,
            state_v=state_v,
            nl_dofs=self.nl_dofs.copy(),
            nl_forces=rec.nl_force,
            final_state=final,
            steps=int(n_steps),
            newton_iterations=int(counters[kern.C_NEWTON]),
            max_newton_iterations=int(counters[kern.C_NEWTON_MAX]),
            newton_failures=int(counters[kern.C_NEWTON_FAIL]),
            factorisations=self.factorisations - fact0,
            assemblies=self.assemblies - asm0,
            contact_events=int(counters[kern.C_EVENTS]),
            speed_bins_used=int(np.unique(run_bins).size) if n_steps else 0,
            dt=dt,
            beta=self.beta,
            gamma=self.gamma,
            scheme=self.scheme,
        )

    def _raise_diverged(
        self, step: int, pos: int, xp: np.ndarray, t0: float, counters: np.ndarray
    ) -> None:
        dof = int(self.perm[pos])
        name = self.dof_names[dof] if self.dof_names is not None else f"dof {dof}"
        value = float(xp[pos])
        cause = self._likely_cause(counters, value)
        raise SimulationDiverged(t0 + step * self.dt, step, dof, name, value, cause)

    def _likely_cause(self, counters: np.ndarray, value: float) -> str:
        from .advice import time_step_advice

        hints = []
        if self.contacts:
            mm, _cc, kk = self.matrices_at_speed(float(self.profile.speeds[0]))
            mg = sp.csr_array(mm[self.iperm][:, self.iperm])
            kg = sp.csr_array(kk[self.iperm][:, self.iperm])
            adv = [
                time_step_advice(mg, kg, c, self.dt, self.beta, self.gamma, warn=False)
                for c in self.contacts
            ]
            worst = min(adv, key=lambda a: a.steps_per_period)
            if self.scheme == "explicit" and worst.omega_dt > 2.0:
                hints.append(
                    f"time step too long for the contact stiffness: explicit contact needs "
                    f"omega_c dt < 2, here {worst.omega_dt:.3g} (contact frequency "
                    f"{worst.contact_frequency:.4g} Hz); use scheme='implicit' or dt < "
                    f"{2.0 / (2 * np.pi * worst.contact_frequency):.3g} s"
                )
            elif worst.steps_per_period < 10:
                hints.append(
                    f"time step long for the contact stiffness ({worst.steps_per_period:.3g} "
                    f"steps per contact period, contact frequency "
                    f"{worst.contact_frequency:.4g} Hz)"
                )
        if counters[kern.C_NEWTON_FAIL] > 0:
            hints.append(f"Newton failed to converge on {counters[kern.C_NEWTON_FAIL]} steps")
        if not hints:
            hints.append(
                "the linear system may be unstable at this speed (negative effective "
                "damping, cross-coupled stiffness) or the divergence bound is too tight"
                if np.isfinite(value)
                else "non-finite state"
            )
        return "; ".join(hints)


def simulate_newmark(
    matrices: Matrices | MatricesAt,
    *,
    dt: float,
    n_steps: int,
    speed: float | SpeedProfile | tuple[np.ndarray, np.ndarray],
    x0: np.ndarray | None = None,
    v0: np.ndarray | None = None,
    initial_state: NewmarkState | None = None,
    probes: Sequence[int] = (),
    record_every: int = 1,
    state_every: int = 0,
    record_nl_forces: bool = False,
    **options: object,
) -> NewmarkResult:
    """Set up a :class:`NewmarkIntegrator` and run it once.

    Parameters
    ----------
    matrices, dt, speed
        As :class:`NewmarkIntegrator`.
    n_steps : int
        Number of time steps.
    x0, v0 : numpy.ndarray, optional
        Start state (m, rad; m/s, rad/s); ``a0`` from eq. 26. Ignored with ``initial_state``.
    initial_state : NewmarkState, optional
        Continue from a previous ``final_state`` (its time, angle and integrator).
    probes, record_every, state_every, record_nl_forces
        As :meth:`NewmarkIntegrator.run`.
    **options
        Further keyword arguments of :class:`NewmarkIntegrator`.
    """
    integ = NewmarkIntegrator(matrices, dt=dt, speed=speed, **options)  # type: ignore[arg-type]
    state = initial_state if initial_state is not None else integ.initial_state(x0, v0)
    return integ.run(
        n_steps,
        state,
        probes=probes,
        record_every=record_every,
        state_every=state_every,
        record_nl_forces=record_nl_forces,
    )
