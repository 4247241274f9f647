"""Speed bins: the system matrices of a speed-dependent run, assembled at bin edges and cached.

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
from collections import OrderedDict
from collections.abc import Callable

import numpy as np
import scipy.sparse as sp

from .specs import SpeedProfile

Matrices = tuple[sp.sparray, sp.sparray, sp.sparray]
MatricesAt = Callable[[float], Matrices]


class SpeedBins:
    """The matrices of a run by speed bin, with a small cache of bin-edge matrices.

    Set up in two stages: the constructor assembles the matrices that fix the DOF
    permutation (:attr:`raw`: the fixed matrices, or the bottom and top edges), then
    :meth:`start` takes the function that turns raw matrices into the integrator's (drive
    terms added, permuted) and every later edge goes through it.

    Parameters
    ----------
    matrices : (M, C, K) or callable
        As :class:`~rubsim.integrate.newmark.NewmarkIntegrator`.
    profile : SpeedProfile
    width : float, optional
        Bin width, rad/s (default 1 % of the largest speed of the profile).
    bins : int, optional
        Alternatively, the number of bins spanning the profile's speed range.
    max_cached : int
        Edge matrices kept in memory (the farthest from the current bin is dropped first).

    Attributes
    ----------
    speed_dependent : bool
        The matrices depend on the speed and the speed varies (else there is one bin).
    w_min, bin_width : float
        Lowest edge and bin width, rad/s (width 0 with one bin).
    n_bins : int
    assemblies : int
        Calls of ``matrices_at`` so far.
    """

    def __init__(
        self,
        matrices: Matrices | MatricesAt,
        profile: SpeedProfile,
        width: float | None = None,
        bins: int | None = None,
        max_cached: int = 4,
    ) -> None:
        self.profile = profile
        self._matrices_at = matrices if callable(matrices) else None
        self._fixed = None if callable(matrices) else tuple(sp.csr_array(a) for a in matrices)
        self.speed_dependent = self._matrices_at is not None and not profile.is_constant
        self._max_cached = max(2, int(max_cached))
        self.assemblies = 0
        self._setup(width, bins)
        self._finish: Callable[[Matrices], Matrices] | None = None
        self._edges: OrderedDict[int, Matrices] = OrderedDict()
        self._pending: dict[int, Matrices] = {}
        self.raw = self._raw_for_perm()

    def _setup(self, width: float | None, nbins: int | None) -> None:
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

    def _assemble(self, speed: float) -> Matrices:
        self.assemblies += 1
        mats = self._matrices_at(speed)  # type: ignore[misc]
        return tuple(sp.csr_array(a, dtype=np.float64) for a in mats)  # type: ignore[return-value]

    def _raw_for_perm(self) -> list[sp.csr_array]:
        """Raw matrices whose union pattern fixes the permutation (first and last edges)."""
        if self._fixed is not None:
            self._pending[0] = self._fixed
            return list(self._fixed)
        if not self.speed_dependent:
            self._pending[0] = self._assemble(float(self.profile.speeds[0]))
            return list(self._pending[0])
        lo = self._assemble(self.w_min)
        hi = self._assemble(self.w_min + self.n_bins * self.bin_width)
        self._pending[0], self._pending[self.n_bins] = lo, hi
        return list(lo) + list(hi)

    def start(self, finish: Callable[[Matrices], Matrices]) -> None:
        """Use ``finish`` on every edge (those assembled so far included)."""
        self._finish = finish
        for e, mats in self._pending.items():
            self._edges[e] = finish(mats)
        self._pending = {}
        self.raw = []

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
        mats = self._finish(self._assemble(self.w_min + e * self.bin_width))  # type: ignore
        self._edges[e] = mats
        while len(self._edges) > self._max_cached:  # drop the edge farthest from this one
            far = max(self._edges, key=lambda key: abs(key - e))
            del self._edges[far]
        return mats

    def bin_matrices(self, b: int) -> tuple[Matrices, Matrices, float]:
        """Centre matrices, (hi - lo) differences and centre speed of bin ``b``."""
        if not self.speed_dependent:
            mats = self._edge(0)
            n = mats[0].shape[0]
            zero = sp.csr_array((n, n))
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
        """The (finished) matrices at ``speed`` as the integrator uses them (bin
        interpolation)."""
        b = int(self.bin_of(speed)[0])
        (mc, cc, kc), (dm, dc, dk), wc = self.bin_matrices(b)
        if not self.speed_dependent:
            return mc, cc, kc
        s = (speed - wc) / self.bin_width
        return mc + s * dm, cc + s * dc, kc + s * dk

    def runs(self, t0: float, dt: float, n_steps: int) -> tuple[np.ndarray, ...]:
        """Consecutive step ranges ``[start, stop)`` sharing a speed bin, and their bins (the
        bin of a step is that of its end speed)."""
        if n_steps == 0:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty, empty
        if not self.speed_dependent:
            return np.array([0]), np.array([n_steps]), np.zeros(1, dtype=np.int64)
        bins = self.bin_of(self.profile(t0 + dt * np.arange(1, n_steps + 1)))
        cuts = np.flatnonzero(np.diff(bins)) + 1
        starts = np.concatenate([[0], cuts]).astype(np.int64)
        stops = np.concatenate([cuts, [n_steps]]).astype(np.int64)
        return starts, stops, bins[starts]
