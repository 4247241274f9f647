"""Linearised bearing models: the contract, springs, tables and the pinned support.

A bearing model gives, for a spin speed ``Omega`` (rad/s), the 2 x 2 stiffness and damping
matrices in the rubsim axes (``docs/conventions.md``: x horizontal, y vertical up, spin about
+z turning +x towards +y)::

    K = [[kxx, kxy],        C = [[cxx, cxy],
         [kyx, kyy]]  N/m,       [cyx, cyy]]  N s/m,

and the force on the journal is ``f = -K q - C q'``, with ``q = (x, y)`` the journal
displacement relative to the bearing housing (pedestal). The short oil-film journal bearing
is in :mod:`rubsim.elements.short_journal`; the rig-file types are registered in
:mod:`rubsim.config.bearing_types`.

Models
------
``ConstantBearing``
    Speed-independent spring-damper.
``TabulatedBearing``
    Eight coefficients tabulated against speed, interpolated with a monotone cubic (PCHIP).
``PinnedSupport``
    A constraint: the journal's x and y held at zero (a simple support), no film.

References
----------
.. [4] F. N. Fritsch, R. E. Carlson, "Monotone piecewise cubic interpolation", SIAM J. Numer.
   Anal. 17 (1980) 238-246 (the PCHIP interpolant).
"""

from __future__ import annotations

import warnings
from abc import ABC, abstractmethod
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from rubsim.units import RPM

__all__ = [
    "BearingModel",
    "BearingTableRangeWarning",
    "ConstantBearing",
    "PinnedSupport",
    "TabulatedBearing",
]

#: Order of the eight coefficients wherever they are listed or stacked.
COEFFICIENT_NAMES = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")


class BearingTableRangeWarning(RuntimeWarning):
    """A tabulated bearing was evaluated outside its speed table and held its end value."""


def _as_speeds(speeds: ArrayLike) -> np.ndarray:
    """Speeds as a finite 1-D float array (a scalar becomes length 1)."""
    arr = np.atleast_1d(np.asarray(speeds, dtype=float))
    if arr.ndim != 1:
        raise ValueError(f"speeds must be a scalar or a 1-D array, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("speeds must be finite")
    return arr


def _matrices(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split ``values[..., 8]`` (order ``COEFFICIENT_NAMES``) into K[..., 2, 2], C[..., 2, 2]."""
    shape = values.shape[:-1] + (2, 2)
    return values[..., :4].reshape(shape), values[..., 4:].reshape(shape)


class BearingModel(ABC):
    """Contract of a linearised bearing.

    A subclass implements :meth:`coefficients` and :meth:`describe`; the base class provides
    :meth:`coefficients_many` as a loop, which subclasses override when they can vectorise.

    All matrices are in the rubsim axes (x horizontal, y vertical up; spin turns +x towards
    +y) and the force on the journal is ``-K q - C q'`` for the journal displacement ``q``
    relative to the housing.
    """

    @abstractmethod
    def coefficients(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """Stiffness and damping at one spin speed.

        Parameters
        ----------
        speed : float
            Spin speed Omega, rad/s.

        Returns
        -------
        K : numpy.ndarray, shape (2, 2)
            Stiffness ``[[kxx, kxy], [kyx, kyy]]``, N/m.
        C : numpy.ndarray, shape (2, 2)
            Damping ``[[cxx, cxy], [cyx, cyy]]``, N s/m.
        """

    def coefficients_many(self, speeds: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Stiffness and damping at several spin speeds.

        Parameters
        ----------
        speeds : array_like, shape (n,)
            Spin speeds, rad/s (a scalar is treated as ``n = 1``).

        Returns
        -------
        K : numpy.ndarray, shape (n, 2, 2)
            Stiffness matrices, N/m.
        C : numpy.ndarray, shape (n, 2, 2)
            Damping matrices, N s/m.
        """
        arr = _as_speeds(speeds)
        K = np.empty((arr.size, 2, 2))
        C = np.empty((arr.size, 2, 2))
        for i, s in enumerate(arr):
            K[i], C[i] = self.coefficients(float(s))
        return K, C

    def support_stiffness(self) -> tuple[float, float]:
        """Smallest direct stiffness (kxx, kyy) over the model's speeds, N/m.

        Tells whether the bearing holds the rotor in x and in y (``rubsim.model.statics``).
        The default samples the speed range of a table (``speed_range``), else speed 0.
        """
        if hasattr(self, "speed_range"):
            K, _ = self.coefficients_many(np.linspace(*self.speed_range, 33))
        else:
            K, _ = self.coefficients_many([0.0])
        return float(K[:, 0, 0].min()), float(K[:, 1, 1].min())

    def speed_problem(self, speeds: np.ndarray, where: str) -> str | None:
        """Why the model is not defined at some of ``speeds``, or None.

        The default: defined at every speed.

        Parameters
        ----------
        speeds : numpy.ndarray
            Spin speeds, rad/s.
        where : str
            The bearing, for the message (``"bearing 1 (node 3)"``); the command line
            prefixes the option.

        Returns
        -------
        str or None
            The reason, or None when the model is defined at every speed given.
        """
        return None

    def default_modal_rpm(self) -> float:
        """The lowest speed a modal analysis without a given speed may take, rpm.

        Returns
        -------
        float
            0 when the model is defined at rest.
        """
        return 0.0

    @abstractmethod
    def describe(self) -> dict[str, Any]:
        """Metadata: at least ``{"type": str, "parameters": dict, "units": dict}``.

        ``parameters`` holds the constructor arguments (SI, plain Python types), so
        ``type(model)(**model.describe()["parameters"])`` rebuilds an equal model.
        """


class ConstantBearing(BearingModel):
    """A speed-independent linear spring-damper support.

    Parameters
    ----------
    kxx, kxy, kyx, kyy : float
        Stiffness coefficients, N/m (``kij`` is the force along -i per unit displacement j).
    cxx, cxy, cyx, cyy : float, optional
        Damping coefficients, N s/m; default 0.
    """

    def __init__(
        self,
        kxx: float,
        kxy: float,
        kyx: float,
        kyy: float,
        cxx: float = 0.0,
        cxy: float = 0.0,
        cyx: float = 0.0,
        cyy: float = 0.0,
    ) -> None:
        values = np.array([kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy], dtype=float)
        if not np.all(np.isfinite(values)):
            raise ValueError("bearing coefficients must be finite")
        self._values = values
        self._K, self._C = _matrices(values)

    def coefficients(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """See :meth:`BearingModel.coefficients`; ``speed`` (rad/s) is ignored."""
        return self._K.copy(), self._C.copy()

    def coefficients_many(self, speeds: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """See :meth:`BearingModel.coefficients_many`."""
        n = _as_speeds(speeds).size
        return np.tile(self._K, (n, 1, 1)), np.tile(self._C, (n, 1, 1))

    def describe(self) -> dict[str, Any]:
        """See :meth:`BearingModel.describe`."""
        params = {name: float(v) for name, v in zip(COEFFICIENT_NAMES, self._values)}
        units = {name: ("N/m" if name[0] == "k" else "N s/m") for name in COEFFICIENT_NAMES}
        return {"type": "constant", "parameters": params, "units": units}


class TabulatedBearing(BearingModel):
    """Bearing coefficients tabulated against spin speed.

    Each coefficient is interpolated with a piecewise-cubic Hermite interpolant whose slopes
    are chosen to preserve monotonicity (PCHIP, Fritsch & Carlson 1980, via
    :class:`scipy.interpolate.PchipInterpolator`): it passes through the table points, is
    C1-smooth, and does not overshoot between monotone data.

    Parameters
    ----------
    speeds : array_like, shape (n,)
        Table speeds, rad/s, strictly increasing, ``n >= 2``.
    kxx, kxy, kyx, kyy : array_like, shape (n,)
        Stiffness coefficients at ``speeds``, N/m.
    cxx, cxy, cyx, cyy : array_like, shape (n,), optional
        Damping coefficients at ``speeds``, N s/m; default zeros.
    extrapolate : {"error", "hold"}, optional
        Outside ``[speeds[0], speeds[-1]]``: ``"error"`` (default) raises ``ValueError``;
        ``"hold"`` returns the end-point value and warns once per instance with
        :class:`BearingTableRangeWarning`.
    """

    def __init__(
        self,
        speeds: ArrayLike,
        kxx: ArrayLike,
        kxy: ArrayLike,
        kyx: ArrayLike,
        kyy: ArrayLike,
        cxx: ArrayLike | None = None,
        cxy: ArrayLike | None = None,
        cyx: ArrayLike | None = None,
        cyy: ArrayLike | None = None,
        extrapolate: Literal["error", "hold"] = "error",
    ) -> None:
        s = np.asarray(speeds, dtype=float)
        if s.ndim != 1 or s.size < 2:
            raise ValueError(
                f"speeds must be a 1-D table of at least 2 values, got shape {s.shape}"
            )
        if not np.all(np.isfinite(s)):
            raise ValueError("speeds must be finite")
        bad = np.flatnonzero(np.diff(s) <= 0.0)
        if bad.size:
            i = int(bad[0])
            raise ValueError(
                "speeds must be strictly increasing: "
                f"speeds[{i + 1}] = {s[i + 1]!r} is not greater than speeds[{i}] = {s[i]!r}"
            )
        if extrapolate not in ("error", "hold"):
            raise ValueError(f"extrapolate must be 'error' or 'hold', got {extrapolate!r}")

        columns = []
        for name, col in zip(
            COEFFICIENT_NAMES, (kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy), strict=True
        ):
            arr = np.zeros_like(s) if col is None else np.asarray(col, dtype=float)
            if arr.shape != s.shape:
                raise ValueError(
                    f"{name} must have the same shape as speeds {s.shape}, got {arr.shape}"
                )
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"{name} must be finite")
            columns.append(arr)

        self._speeds = s
        self._table = np.column_stack(columns)  # (n, 8)
        self._extrapolate = extrapolate
        from scipy.interpolate import PchipInterpolator  # slow to import: only for tables

        self._interp = PchipInterpolator(s, self._table, axis=0, extrapolate=False)
        self._range_warned = False

    @property
    def speed_range(self) -> tuple[float, float]:
        """Lowest and highest table speed, rad/s."""
        return float(self._speeds[0]), float(self._speeds[-1])

    def speed_problem(self, speeds: np.ndarray, where: str) -> str | None:
        """Outside the table's speeds (unless told to hold the end values).

        Parameters
        ----------
        speeds : numpy.ndarray
            Spin speeds, rad/s.
        where : str
            The bearing, for the message.

        Returns
        -------
        str or None
            The table's speed range when a speed is outside it, else None.
        """
        if self._extrapolate != "error":
            return None
        rpm = np.atleast_1d(np.asarray(speeds, float)) / RPM
        lo, hi = (v / RPM for v in self.speed_range)
        if rpm.min() < lo * (1 - 1e-9) or rpm.max() > hi * (1 + 1e-9):
            return f"the table of {where} covers {lo:g}..{hi:g} rpm only"
        return None

    def default_modal_rpm(self) -> float:
        """The table's lowest speed, rpm."""
        return self.speed_range[0] / RPM

    def _evaluate(self, speeds: np.ndarray) -> np.ndarray:
        lo, hi = self.speed_range
        outside = (speeds < lo) | (speeds > hi)
        if np.any(outside):
            first = float(speeds[np.flatnonzero(outside)[0]])
            if self._extrapolate == "error":
                raise ValueError(
                    f"speed {first!r} rad/s is outside the bearing table range "
                    f"[{lo!r}, {hi!r}] rad/s (extrapolate='error')"
                )
            if not self._range_warned:
                self._range_warned = True
                warnings.warn(
                    f"speed {first!r} rad/s is outside the bearing table range "
                    f"[{lo!r}, {hi!r}] rad/s; holding the end-point coefficients "
                    "(warned once per bearing)",
                    BearingTableRangeWarning,
                    stacklevel=4,
                )
            speeds = np.clip(speeds, lo, hi)
        return self._interp(speeds)

    def coefficients(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """See :meth:`BearingModel.coefficients`."""
        K, C = _matrices(self._evaluate(_as_speeds(speed))[0])
        return K.copy(), C.copy()

    def coefficients_many(self, speeds: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """See :meth:`BearingModel.coefficients_many`."""
        return _matrices(self._evaluate(_as_speeds(speeds)))

    def describe(self) -> dict[str, Any]:
        """See :meth:`BearingModel.describe`."""
        params: dict[str, Any] = {"speeds": self._speeds.tolist()}
        for j, name in enumerate(COEFFICIENT_NAMES):
            params[name] = self._table[:, j].tolist()
        params["extrapolate"] = self._extrapolate
        units = {name: ("N/m" if name[0] == "k" else "N s/m") for name in COEFFICIENT_NAMES}
        units["speeds"] = "rad/s"
        return {"type": "tabulated", "parameters": params, "units": units}


class PinnedSupport(BearingModel):
    """A pinned (simple) support: the journal's x and y held at zero, rotations free.

    Not a stiff spring: the two DOF are constrained (eliminated from the system,
    ``constrained_dofs``), so the support is exactly rigid and adds no stiff mode. It has no
    coefficients (zero matrices).
    """

    #: Journal DOF the support holds.
    constrained_dofs: tuple[str, ...] = ("x", "y")

    def coefficients(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """Zero matrices: the support acts through its constraint."""
        return np.zeros((2, 2)), np.zeros((2, 2))

    def support_stiffness(self) -> tuple[float, float]:
        """Rigid in both directions."""
        return np.inf, np.inf

    def describe(self) -> dict[str, Any]:
        """See :meth:`BearingModel.describe`."""
        return {"type": "pinned", "parameters": {}, "units": {}}

    def __eq__(self, other: object) -> bool:
        return type(other) is PinnedSupport

    def __hash__(self) -> int:
        return hash(PinnedSupport)
