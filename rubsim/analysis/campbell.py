"""Campbell diagram: damped natural frequencies against spin speed, modes tracked by shape.

At each speed the modes are solved as in :func:`rubsim.analysis.modal.modal` (sparse
shift-invert ARPACK, seeded with the previous speed's eigenvectors). Each tracked mode is
continued to the candidate whose shape is most alike, measured by the modal assurance
criterion ``MAC(a, b) = |a^H b|^2 / ((a^H a)(b^H b))`` (Allemang & Brown 1982) and assigned
one-to-one with the Hungarian algorithm (``scipy.optimize.linear_sum_assignment``), so that
crossing modes keep their identity instead of being re-sorted by frequency.

A critical speed of order k is a speed where a tracked mode's damped frequency equals
``k Omega / 2 pi`` (the k X line), located by linear interpolation between speeds.

References
----------
.. [1] M. I. Friswell et al., *Dynamics of Rotating Machines*, CUP 2010, §3.6 (Campbell
   diagrams and critical speeds).
.. [2] R. J. Allemang, D. L. Brown, "A correlation coefficient for modal vector analysis",
   Proc. 1st IMAC, 1982, 110-116.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr
from scipy.optimize import linear_sum_assignment

from rubsim.analysis.modal import ModeSet, _frequency_props, _str_or_empty, solve_modes
from rubsim.assembly import assemble
from rubsim.dofs import DofMap
from rubsim.errors import InputError
from rubsim.model.rig import Rig
from rubsim.units import RPM


def mac_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Modal assurance criterion between the columns of ``a`` and of ``b``.

    Parameters
    ----------
    a : numpy.ndarray, shape (n, p)
    b : numpy.ndarray, shape (n, q)
        Complex mode shapes (columns).

    Returns
    -------
    numpy.ndarray, shape (p, q)
        Values in [0, 1].
    """
    cross = np.abs(a.conj().T @ b) ** 2
    na = np.real(np.sum(a.conj() * a, axis=0))
    nb = np.real(np.sum(b.conj() * b, axis=0))
    return cross / np.outer(np.where(na == 0, 1, na), np.where(nb == 0, 1, nb))


@dataclass(frozen=True, eq=False)
class CampbellResult:
    """Tracked modes over a speed range.

    Attributes
    ----------
    speeds : numpy.ndarray, shape (n_speeds,)
        Spin speeds, rad/s.
    eigenvalues : numpy.ndarray, complex, shape (n_speeds, n_modes)
        rad/s; column j is tracked mode j.
    mode_shapes : numpy.ndarray, complex, shape (n_speeds, n_modes, n_dof)
        Displacement shapes (largest entry 1).
    kind, whirl, direction : numpy.ndarray of object, shape (n_speeds, n_modes)
        Labels as in :class:`rubsim.analysis.modal.ModalResult` (None where undefined).
    mac : numpy.ndarray, shape (n_speeds, n_modes)
        MAC of each tracked mode with itself at the previous speed (1 at the first speed).
    dofs : DofMap
    """

    speeds: np.ndarray
    eigenvalues: np.ndarray
    mode_shapes: np.ndarray
    kind: np.ndarray
    whirl: np.ndarray
    direction: np.ndarray
    mac: np.ndarray
    dofs: DofMap

    @property
    def speeds_rpm(self) -> np.ndarray:
        """Spin speeds, rpm."""
        return self.speeds / RPM

    @property
    def n_modes(self) -> int:
        """Number of tracked modes."""
        return self.eigenvalues.shape[1]

    @property
    def frequency_hz(self) -> np.ndarray:
        """Damped natural frequencies, Hz, shape (n_speeds, n_modes)."""
        return self.eigenvalues.imag / (2 * np.pi)

    @property
    def damping_ratio(self) -> np.ndarray:
        """Damping ratios, shape (n_speeds, n_modes)."""
        return _frequency_props(self.eigenvalues)["damping_ratio"]

    @property
    def log_decrement(self) -> np.ndarray:
        """Logarithmic decrements, shape (n_speeds, n_modes)."""
        return _frequency_props(self.eigenvalues)["log_decrement"]

    def mode_kind(self, mode: int) -> str:
        """The most frequent kind of a tracked mode over the speed range.

        Parameters
        ----------
        mode : int
            Tracked mode (column).

        Returns
        -------
        str
        """
        return Counter(self.kind[:, mode]).most_common(1)[0][0]

    def critical_speeds(
        self, orders: Sequence[float] = (1,), kinds: Sequence[str] = ("lateral",)
    ) -> list[dict]:
        """Speeds where a tracked mode crosses an order line ``f = k Omega / 2 pi``.

        Parameters
        ----------
        orders : sequence of float
            Excitation orders k (1 is synchronous, 1X).
        kinds : sequence of str
            Kinds of mode considered (at the speed nearer the crossing).

        Returns
        -------
        list of dict
            Sorted by speed, each ``{"rpm", "frequency_hz", "order", "mode", "kind",
            "whirl", "direction"}`` (rpm and Hz; labels from the nearer speed).
        """
        out = []
        f_rot = self.speeds / (2 * np.pi)
        for order in orders:
            g = self.frequency_hz - order * f_rot[:, None]
            for j in range(self.n_modes):
                a, b = g[:-1, j], g[1:, j]  # a zero sample ends a crossing, not starts one
                for i in np.flatnonzero(((a < 0) & (b >= 0)) | ((a > 0) & (b <= 0))):
                    out.append(self._crossing(i, j, g[:, j], order, kinds))
        return sorted((c for c in out if c is not None), key=lambda c: c["rpm"])

    def _crossing(self, i: int, j: int, g: np.ndarray, order: float, kinds) -> dict | None:
        t = g[i] / (g[i] - g[i + 1])
        near = i if t < 0.5 else i + 1
        if self.kind[near, j] not in kinds:
            return None
        speed = self.speeds[i] + t * (self.speeds[i + 1] - self.speeds[i])
        return {
            "rpm": float(speed / RPM),
            "frequency_hz": float(order * speed / (2 * np.pi)),
            "order": order,
            "mode": j,
            "kind": self.kind[near, j],
            "whirl": self.whirl[near, j],
            "direction": self.direction[near, j],
        }

    @property
    def plot(self):
        """Figure shortcuts: ``result.plot()`` draws the Campbell diagram (rubsim.plots)."""
        from rubsim.plots.accessors import CampbellPlots

        return CampbellPlots(self)

    def to_dict(self) -> dict:
        """JSON-ready data: speeds in rpm, frequencies in Hz, labels, 1X critical speeds."""
        lists = lambda a: [[None if v is None else v for v in row] for row in a.T]
        return {
            "speed_rpm": self.speeds_rpm.tolist(),
            "frequency_hz": self.frequency_hz.T.tolist(),
            "damping_ratio": self.damping_ratio.T.tolist(),
            "kind": lists(self.kind),
            "whirl": lists(self.whirl),
            "direction": lists(self.direction),
            "mac": self.mac.T.tolist(),
            "critical_speeds": self.critical_speeds(),
        }

    def to_dataset(self) -> xr.Dataset:
        """The diagram as an :class:`xarray.Dataset` (dims ``speed``, ``mode``)."""
        dims = ("speed", "mode")
        data = {name: (dims, v) for name, v in _frequency_props(self.eigenvalues).items()}
        for name in ("kind", "whirl", "direction"):
            arr = getattr(self, name)
            data[name] = (dims, _str_or_empty(arr.ravel()).reshape(arr.shape))
        data["mac"] = (dims, self.mac)
        coords = {"speed_rpm": ("speed", self.speeds_rpm), "mode": np.arange(self.n_modes)}
        return xr.Dataset(data, coords=coords, attrs={"units": "frequency Hz, speed rpm"})


def _seed(states: np.ndarray) -> np.ndarray:
    """A real ARPACK starting vector in the span of the previous eigenvectors."""
    v0 = np.sum(states.real + states.imag, axis=1)
    norm = np.linalg.norm(v0)
    return v0 / norm if norm > 0 else None


def _assign(previous: np.ndarray, candidates: ModeSet) -> tuple[np.ndarray, np.ndarray]:
    """Candidate index and MAC for each tracked mode (one-to-one, maximal total MAC)."""
    mac = mac_matrix(previous, candidates.shapes)
    rows, cols = linear_sum_assignment(1.0 - mac)
    order = cols[np.argsort(rows)]
    return order, mac[np.arange(previous.shape[1]), order]


def campbell(
    rig: Rig,
    speeds: Sequence[float] | np.ndarray,
    n_modes: int = 12,
    *,
    n_extra: int = 4,
    sigma: float = -1.0,
    rigid_tol: float = 1e-2,
    tol: float = 1e-10,
) -> CampbellResult:
    """Damped natural frequencies against spin speed, tracking modes by shape (MAC).

    Parameters
    ----------
    rig : Rig
    speeds : array_like
        Spin speeds, rad/s, in the order the modes are followed (normally increasing; > 0
        with oil-film bearing models, which have no film at rest).
    n_modes : int
        Number of tracked modes: the lowest ``n_modes`` at the first speed.
    n_extra : int
        Extra candidate modes solved at every speed, so that a tracked mode that rises
        above others is still found.
    sigma : float
        Shift of the shift-invert transformation, rad/s (see :func:`modal`).
    rigid_tol : float
        ``|lambda|`` below which a mode is rigid, rad/s.
    tol : float
        ARPACK relative tolerance on the eigenvalues.

    Returns
    -------
    CampbellResult
    """
    speeds = np.asarray(speeds, dtype=float)
    n_s, n_c = speeds.size, n_modes + n_extra
    lam = np.zeros((n_s, n_modes), complex)
    labels = {k: np.empty((n_s, n_modes), dtype=object) for k in ("kind", "whirl", "direction")}
    mac = np.ones((n_s, n_modes))
    shapes, v0, previous = None, None, None
    for i, speed in enumerate(speeds):
        system = assemble(rig, float(speed))
        ms = solve_modes(system, n_c, sigma=sigma, v0=v0, rigid_tol=rigid_tol, tol=tol)
        if ms.eigenvalues.size < n_modes:
            raise InputError(
                f"only {ms.eigenvalues.size} modes found at {speed / RPM:.4g} rpm; "
                f"ask for fewer than {n_modes} modes"
            )
        if previous is None:
            order = np.arange(n_modes)
            shapes = np.zeros((n_s, n_modes, ms.shapes.shape[0]), complex)
        else:
            order, mac[i] = _assign(previous, ms)
        lam[i], shapes[i] = ms.eigenvalues[order], ms.shapes[:, order].T
        for key, arr in labels.items():
            arr[i] = [getattr(ms, key)[c] for c in order]
        previous, v0 = ms.shapes[:, order], _seed(ms.states)
    return CampbellResult(speeds, lam, shapes, mac=mac, dofs=rig.dofs, **labels)
