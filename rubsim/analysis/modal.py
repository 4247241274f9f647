"""Damped complex modes of the linear rotor system at one spin speed.

The equations ``M q'' + C(Omega) q' + K(Omega) q = 0`` (``docs/conventions.md``; C holds
``Omega G``) are written in state space with ``z = [q; q']``::

    A z = lambda B z,   A = [[0, I], [-K, -C]],   B = [[I, 0], [0, M]],

and the eigenvalues nearest the origin are found with ARPACK (``scipy.sparse.linalg.eigs``)
in shift-invert mode about a small negative real shift ``sigma``. ``(A - sigma B)^{-1}`` is
applied through the sparse LU of its ``n x n`` Schur complement
``D(sigma) = K + sigma C + sigma^2 M`` (the state matrix is never formed densely):

    (A - sigma B) [x; y] = [a; b]  =>  x = -D^{-1} (b + (C + sigma M) a),  y = a + sigma x.

``D(sigma)`` is regular even when ``K`` is singular (free rigid-body torsion), because
``sigma^2 M`` is positive definite.

A mode ``q(t) = Re(phi e^{lambda t})``, ``lambda = -zeta omega_n + i omega_d`` is reported once
(``omega_d >= 0``). Its whirl follows from the forward and backward circular components of the
orbit of every rotor node, ``x + i y = (phi_x + i phi_y)/2 e^{i omega t} +
conj(phi_x - i phi_y)/2 e^{-i omega t}`` (Friswell et al. 2010, §3.6 and §5.9).

References
----------
.. [1] M. I. Friswell, J. E. T. Penny, S. D. Garvey, A. W. Lees, *Dynamics of Rotating
   Machines*, Cambridge University Press, 2010, §2.5 (state space), §3.6 (forward and
   backward whirl), §5.9.
.. [2] R. B. Lehoucq, D. C. Sorensen, C. Yang, *ARPACK Users' Guide*, SIAM, 1998, §3.2
   (shift-invert spectral transformation).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from rubsim.analysis.condensation import condense_massless, expand_states, massless_dofs
from rubsim.analysis.mode_kinds import (
    GROUPS,
    _circular,
    _labels,
    energy_fractions,
)
from rubsim.assembly import SystemMatrices, assemble
from rubsim.dofs import DofMap
from rubsim.model.rig import Rig
from rubsim.units import RPM

if TYPE_CHECKING:
    import xarray as xr

_DEGENERATE = 1e-7  # relative eigenvalue distance below which two modes share one eigenspace


# -- the eigen-solution -----------------------------------------------------------------------


def _state_operators(
    system: SystemMatrices, sigma: float
) -> tuple[spla.LinearOperator, spla.LinearOperator, spla.LinearOperator]:
    """State-space operators A, B and OPinv = (A - sigma B)^{-1} (sparse LU of D(sigma))."""
    M, C, K = (sp.csr_array(a) for a in (system.M, system.C, system.K))
    n = M.shape[0]
    lu = spla.splu(sp.csc_matrix(K + sigma * C + sigma**2 * M))
    c_shift = C + sigma * M

    def a_mv(z):
        z = np.ravel(z)
        return np.concatenate([z[n:], -(K @ z[:n]) - C @ z[n:]])

    def b_mv(z):
        z = np.ravel(z)
        return np.concatenate([z[:n], M @ z[n:]])

    def inv_mv(w):
        w = np.ravel(w)
        x = -lu.solve(w[n:] + c_shift @ w[:n])
        return np.concatenate([x, w[:n] + sigma * x])

    shape, dt = (2 * n, 2 * n), np.float64
    return (
        spla.LinearOperator(shape, a_mv, dtype=dt),
        spla.LinearOperator(shape, b_mv, dtype=dt),
        spla.LinearOperator(shape, inv_mv, dtype=dt),
    )


def _dense_eig(system: SystemMatrices) -> tuple[np.ndarray, np.ndarray]:
    """All eigenpairs of a model too small for ARPACK (``k >= 2 n - 1``)."""
    M, C, K = (np.asarray(a.todense()) for a in (system.M, system.C, system.K))
    n = M.shape[0]
    eye, zero = np.eye(n), np.zeros((n, n))
    lam, z = sla.eig(np.block([[zero, eye], [-K, -C]]), np.block([[eye, zero], [zero, M]]))
    return lam, z


def _eigs_condensed(
    system: SystemMatrices, s: np.ndarray, k: int, sigma: float, v0, tol: float
) -> tuple[np.ndarray, np.ndarray]:
    """Eigenpairs with the massless DOF ``s`` condensed out (:mod:`.condensation`)."""
    n = system.M.shape[0]
    reduced, m, T = condense_massless(system, s)
    v0m = None if v0 is None else np.concatenate([v0[m], v0[n + m]])
    lam, Zm = _eigs(reduced, min(k, 2 * m.size - 2), sigma, v0m, tol)
    return lam, expand_states(Zm, m, s, T)


def _eigs(
    system: SystemMatrices, k: int, sigma: float, v0: np.ndarray | None, tol: float
) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` eigenpairs of the state problem nearest ``sigma`` (rad/s).

    ARPACK needs ``k < 2 n - 1``; a model too small for that is solved densely. Without a
    starting vector a fixed pseudo-random one is used, so results are reproducible. If
    ARPACK stops before convergence with all ``k`` pairs converged they are used; otherwise
    it is restarted once from another vector. Massless DOF are condensed out first.
    """
    massless = massless_dofs(system.M)
    if massless.size:
        return _eigs_condensed(system, massless, k, sigma, v0, tol)
    size = 2 * system.M.shape[0]
    if k >= size - 1:
        return _dense_eig(system)
    A, B, op_inv = _state_operators(system, sigma)
    for seed in (0, 1):
        if v0 is None or seed:
            v0 = np.random.default_rng(seed).standard_normal(size)
        try:
            return spla.eigs(A, k=k, M=B, sigma=sigma, OPinv=op_inv, v0=v0, tol=tol)
        except spla.ArpackNoConvergence as err:
            if err.eigenvalues.size >= k or seed:
                return err.eigenvalues, err.eigenvectors
    raise AssertionError("unreachable")


# -- selection and canonical bases --------------------------------------------------------------


def _normalise(Q: np.ndarray) -> np.ndarray:
    """Scale each column so that its largest-magnitude entry is 1 (real)."""
    peak = Q[np.argmax(np.abs(Q), axis=0), np.arange(Q.shape[1])]
    return Q / np.where(peak == 0, 1.0, peak)


def _rigid_modes(Z: np.ndarray, n: int) -> np.ndarray:
    """Independent rigid-body state vectors among near-zero eigenvectors (a defective zero
    eigenvalue gives two nearly parallel vectors: one rigid mode)."""
    Q = _normalise(Z[:n])
    u, s, _ = np.linalg.svd(Q, full_matrices=False)
    rank = int(np.sum(s > 1e-4 * s[0]))
    return np.vstack([u[:, :rank], np.zeros((n, rank))])


def _select(
    lam: np.ndarray, Z: np.ndarray, rigid_tol: float, overdamped: bool
) -> tuple[np.ndarray, np.ndarray, int]:
    """Rigid modes first (lambda = 0), then one of each conjugate pair sorted by omega_d.

    Returns eigenvalues, state vectors and the number of rigid modes.
    """
    n = Z.shape[0] // 2
    scale = np.maximum(np.abs(lam), 1.0)
    rigid = np.abs(lam) < rigid_tol
    upper = (lam.imag > 1e-9 * scale) & ~rigid
    if overdamped:
        upper |= (np.abs(lam.imag) <= 1e-9 * scale) & ~rigid
    Zr = _rigid_modes(Z[:, rigid], n) if rigid.any() else np.zeros((2 * n, 0))
    order = np.argsort(lam[upper].imag + 1e-12 * np.abs(lam[upper]), kind="stable")
    lam_out = np.concatenate([np.zeros(Zr.shape[1], complex), lam[upper][order]])
    return lam_out, np.hstack([Zr, Z[:, upper][:, order]]), Zr.shape[1]


def _split_degenerate(dofs: DofMap, lam: np.ndarray, Z: np.ndarray, lateral: np.ndarray) -> None:
    """Rotate each repeated lateral eigenvalue's basis into pure backward and forward modes.

    At zero speed an isotropic rotor has a two-fold eigenvalue whose eigenvectors ARPACK
    returns in an arbitrary basis; the backward (forward) mode is the combination with no
    forward (backward) component (least squares). Modified in place: backward first.
    """
    n = Z.shape[0] // 2
    i = 0
    while i < lam.size - 1:
        close = abs(lam[i + 1] - lam[i]) <= _DEGENERATE * max(abs(lam[i]), 1.0)
        if close and lateral[i] and lateral[i + 1] and lam[i] != 0:
            fwd, bwd = _circular(dofs, Z[:n, i : i + 2])
            c_b = np.linalg.svd(fwd)[2][-1].conj()  # no forward part
            c_f = np.linalg.svd(bwd)[2][-1].conj()  # no backward part
            Z[:, i : i + 2] = Z[:, i : i + 2] @ np.column_stack([c_b, c_f])
            lam[i + 1] = lam[i]
            i += 1
        i += 1


# -- classification -------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class ModeSet:
    """Eigen-solution of one system, before it is wrapped as a :class:`ModalResult`.

    Attributes
    ----------
    eigenvalues : numpy.ndarray, complex, shape (m,)
        rad/s (exactly 0 for rigid-body modes).
    shapes : numpy.ndarray, complex, shape (n_dof, m)
        Displacement mode shapes, largest entry 1.
    states : numpy.ndarray, complex, shape (2 n_dof, m)
        State eigenvectors (ARPACK starting vectors for the next speed).
    kind, whirl, direction : tuple
        Labels per mode (see :func:`modal`).
    energy : numpy.ndarray, shape (m, len(GROUPS))
        Kinetic-energy fractions.
    whirl_ratio : numpy.ndarray, shape (m,)
    """

    eigenvalues: np.ndarray
    shapes: np.ndarray
    states: np.ndarray
    kind: tuple
    whirl: tuple
    direction: tuple
    energy: np.ndarray
    whirl_ratio: np.ndarray


def solve_modes(
    system: SystemMatrices,
    n_modes: int,
    *,
    sigma: float = -1.0,
    v0: np.ndarray | None = None,
    rigid_tol: float = 1e-2,
    include_overdamped: bool = False,
    circular_ratio: float = 0.9,
    tol: float = 1e-10,
) -> ModeSet:
    """The ``n_modes`` lowest modes (omega_d >= 0) of assembled matrices.

    Asks ARPACK for ``2 n_modes + 6`` eigenvalues and doubles that until enough modes with
    omega_d >= 0 are found.

    Parameters
    ----------
    system : SystemMatrices
        Assembled matrices at one speed.
    n_modes : int
        Modes wanted.
    sigma : float
        Shift of the shift-invert solve, rad/s (as :func:`modal`).
    v0 : numpy.ndarray, optional
        Starting vector of ARPACK, length ``2 n_dof``.
    rigid_tol : float
        Eigenvalues below this magnitude, rad/s, are rigid-body modes (as :func:`modal`).
    include_overdamped : bool
        Keep real (overdamped) eigenvalues (as :func:`modal`).
    circular_ratio : float
        Whirl ratio above which an orbit counts as circular (as :func:`modal`).
    tol : float
        ARPACK's relative tolerance.

    Returns
    -------
    ModeSet
    """
    n, dofs = system.M.shape[0], system.dofs
    k = 2 * n_modes + 6
    while True:
        lam, Z = _eigs(system, min(k, 2 * n - 2), sigma, v0, tol)
        lam, Z, n_rigid = _select(lam, Z, rigid_tol, include_overdamped)
        if lam.size >= n_modes or k >= 2 * n - 2:
            break
        k *= 2
    lam, Z = lam[:n_modes].copy(), Z[:, :n_modes].copy()
    n_rigid = min(n_rigid, lam.size)
    energy = energy_fractions(system.M, dofs, Z[:n])
    _split_degenerate(dofs, lam, Z, np.argmax(energy, axis=1) == 0)
    scale = Z[np.argmax(np.abs(Z[:n]), axis=0), np.arange(Z.shape[1])]
    Z = Z / np.where(scale == 0, 1.0, scale)
    Q = Z[:n]
    kind, whirl, direction, ratio = _labels(dofs, Q, energy, n_rigid, circular_ratio)
    return ModeSet(lam, Q, Z, kind, whirl, direction, energy, ratio)


# -- the result --------------------------------------------------------------------------------


def _frequency_props(lam: np.ndarray) -> dict[str, np.ndarray]:
    """Damped and undamped frequency (Hz), damping ratio and log decrement of eigenvalues."""
    mag = np.abs(lam)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = np.where(mag > 0, -lam.real / np.where(mag > 0, mag, 1.0), 0.0)
        logdec = np.where(
            lam.imag > 0, -2 * np.pi * lam.real / np.where(lam.imag > 0, lam.imag, 1.0), np.inf
        )
    logdec = np.where(mag == 0, 0.0, logdec)
    return {
        "frequency_hz": lam.imag / (2 * np.pi),
        "natural_frequency_hz": mag / (2 * np.pi),
        "damping_ratio": zeta,
        "log_decrement": logdec,
    }


def _finite_or_none(value: float) -> float | None:
    """JSON has no infinity: an overdamped mode's log decrement becomes None."""
    return float(value) if np.isfinite(value) else None


def _str_or_empty(values) -> np.ndarray:
    return np.array(["" if v is None else v for v in values], dtype=object)


@dataclass(frozen=True, eq=False)
class ModalResult:
    """Damped modes of a rig at one spin speed.

    Attributes
    ----------
    speed : float
        Spin speed, rad/s.
    eigenvalues : numpy.ndarray, complex, shape (n_modes,)
        ``lambda = -zeta omega_n + i omega_d``, rad/s, sorted by omega_d (>= 0).
    mode_shapes : numpy.ndarray, complex, shape (n_modes, n_dof)
        Displacement part of each eigenvector, every DOF, largest entry 1; the motion is
        ``q(t) = Re(phi e^{lambda t})``.
    kind : tuple of str
        ``"lateral"``, ``"torsional"``, ``"foundation"``, ``"housing"`` (largest kinetic-energy
        fraction) or ``"rigid"`` (lambda = 0, reported with frequency 0).
    whirl : tuple of str or None
        ``"forward"``/``"backward"`` for lateral modes; None otherwise (and for planar orbits).
    direction : tuple of str or None
        Major axis of the orbit of a lateral mode at its largest node: ``"horizontal"``,
        ``"vertical"`` or None (nearly circular, or not lateral).
    energy_fractions : numpy.ndarray, shape (n_modes, 4)
        Kinetic-energy shares in ``GROUPS`` order.
    whirl_ratio : numpy.ndarray, shape (n_modes,)
        ``(F - B)/(F + B)`` of the summed forward/backward components (+1 forward).
    dofs : DofMap
    """

    speed: float
    eigenvalues: np.ndarray
    mode_shapes: np.ndarray
    kind: tuple
    whirl: tuple
    direction: tuple
    energy_fractions: np.ndarray
    whirl_ratio: np.ndarray
    dofs: DofMap

    @property
    def n_modes(self) -> int:
        """Number of modes."""
        return self.eigenvalues.size

    @property
    def frequency_hz(self) -> np.ndarray:
        """Damped natural frequencies omega_d / 2 pi, Hz."""
        return _frequency_props(self.eigenvalues)["frequency_hz"]

    @property
    def natural_frequency_hz(self) -> np.ndarray:
        """Undamped natural frequencies ``|lambda| / 2 pi``, Hz."""
        return _frequency_props(self.eigenvalues)["natural_frequency_hz"]

    @property
    def damping_ratio(self) -> np.ndarray:
        """Damping ratios ``-Re(lambda)/|lambda|`` (0 for rigid modes)."""
        return _frequency_props(self.eigenvalues)["damping_ratio"]

    @property
    def log_decrement(self) -> np.ndarray:
        """Logarithmic decrements ``-2 pi Re(lambda)/Im(lambda)`` (0 rigid, inf overdamped)."""
        return _frequency_props(self.eigenvalues)["log_decrement"]

    def select(self, kind: str) -> np.ndarray:
        """Indices of the modes of one kind.

        Parameters
        ----------
        kind : str
            E.g. ``"lateral"``, ``"torsional"``.

        Returns
        -------
        numpy.ndarray of int
        """
        return np.flatnonzero(np.asarray(self.kind) == kind)

    @property
    def plot(self):
        """Figure shortcut: ``result.plot(mode_index, rig)`` draws a mode shape (rubsim.plots)."""
        from rubsim.plots.accessors import ModalPlots

        return ModalPlots(self)

    def to_dict(self, shapes: bool = False) -> dict:
        """JSON-ready summary: speed in rpm, frequencies in Hz.

        Parameters
        ----------
        shapes : bool
            Add the mode shapes, as [re, im] pairs.

        Returns
        -------
        dict
        """
        props = _frequency_props(self.eigenvalues)
        modes = []
        for j in range(self.n_modes):
            mode = {
                "index": j,
                "frequency_hz": float(props["frequency_hz"][j]),
                "natural_frequency_hz": float(props["natural_frequency_hz"][j]),
                "damping_ratio": float(props["damping_ratio"][j]),
                "log_decrement": _finite_or_none(props["log_decrement"][j]),
                "kind": self.kind[j],
                "whirl": self.whirl[j],
                "direction": self.direction[j],
                "energy_fractions": dict(zip(GROUPS, map(float, self.energy_fractions[j]))),
            }
            if shapes:
                phi = self.mode_shapes[j]
                mode["shape"] = [phi.real.tolist(), phi.imag.tolist()]
            modes.append(mode)
        return {"speed_rpm": float(self.speed / RPM), "modes": modes, "dofs": self.dofs.names()}

    def to_dataset(self) -> xr.Dataset:
        """The modes as an :class:`xarray.Dataset` (dims ``mode``, ``dof``, ``group``)."""
        import xarray as xr

        props = _frequency_props(self.eigenvalues)
        mode = np.arange(self.n_modes)
        data = {name: ("mode", vals) for name, vals in props.items()}
        data |= {
            "kind": ("mode", np.array(self.kind, dtype=object)),
            "whirl": ("mode", _str_or_empty(self.whirl)),
            "direction": ("mode", _str_or_empty(self.direction)),
            "whirl_ratio": ("mode", self.whirl_ratio),
            "energy_fraction": (("mode", "group"), self.energy_fractions),
            "mode_shape_re": (("mode", "dof"), self.mode_shapes.real),
            "mode_shape_im": (("mode", "dof"), self.mode_shapes.imag),
        }
        coords = {"mode": mode, "dof": self.dofs.names(), "group": list(GROUPS)}
        attrs = {
            "speed_rad_s": self.speed,
            "speed_rpm": self.speed / RPM,
            "units": "frequency Hz; mode shapes normalised (largest entry 1)",
        }
        return xr.Dataset(data, coords=coords, attrs=attrs)


def modal(
    rig: Rig,
    speed: float,
    n_modes: int = 12,
    *,
    sigma: float = -1.0,
    rigid_tol: float = 1e-2,
    include_overdamped: bool = False,
    circular_ratio: float = 0.9,
    tol: float = 1e-10,
) -> ModalResult:
    """Damped natural frequencies, damping and complex mode shapes at one spin speed.

    Parameters
    ----------
    rig : Rig
    speed : float
        Spin speed Omega, rad/s.
    n_modes : int
        Number of modes returned (the lowest by damped frequency, one per conjugate pair).
    sigma : float
        Real shift of the shift-invert transformation, rad/s (small and negative, so that a
        singular K from free rigid-body torsion is harmless).
    rigid_tol : float
        ``|lambda|`` (rad/s) below which a mode is a rigid-body mode.
    include_overdamped : bool
        Also return real (overdamped, frequency 0) eigenvalues; they are dropped by default.
    circular_ratio : float
        Minor/major orbit axis ratio from which a lateral mode has no direction (None).
    tol : float
        ARPACK relative accuracy of the eigenvalues.

    Returns
    -------
    ModalResult

    Notes
    -----
    The lowest modes are taken among the eigenvalues nearest ``sigma``; a heavily damped
    mode (large ``|Re lambda|``) with a small omega_d may be missed.
    """
    system = assemble(rig, speed)
    ms = solve_modes(
        system,
        n_modes,
        sigma=sigma,
        rigid_tol=rigid_tol,
        include_overdamped=include_overdamped,
        circular_ratio=circular_ratio,
        tol=tol,
    )
    return ModalResult(
        speed=float(speed),
        eigenvalues=ms.eigenvalues,
        mode_shapes=ms.shapes.T.copy(),
        kind=ms.kind,
        whirl=ms.whirl,
        direction=ms.direction,
        energy_fractions=ms.energy,
        whirl_ratio=ms.whirl_ratio,
        dofs=system.dofs,
    )
